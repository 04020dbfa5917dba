//! Heave-compensation controller (chapter 5): PD feedback on the crane-tip position error
//! (5.1), velocity feedforward from the motion reference unit through an inverse valve model
//! (5.5–5.7), and cable-tension feedback (5.8–5.9). Each part can be switched off.

pub mod filters;
pub mod inverse_valve;
pub mod prediction;
pub mod sampled;

pub use inverse_valve::InverseValve;

crate::state_block! {
    /// The controller's own state: the tension loop's velocity demand w (5.9).
    pub struct TensionLoopState {
        /// Velocity demand w, actuator units per s.
        w ["m/s or rad/s", 1e-6],
    }
}

/// Controller settings (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Controller {
    /// Proportional gain on the tip error, V/m.
    pub kp_v_per_m: f64,
    /// Derivative gain on the tip error rate, V·s/m.
    pub kd_v_s_per_m: f64,
    /// Velocity feedforward from the MRU (5.5–5.7) on or off.
    pub feedforward: bool,
    /// Tension feedback (5.8–5.9), when present.
    pub tension: Option<TensionFeedback>,
}

/// Tension feedback: the dynamic cable force ΔF = F − F_static accelerates a virtual actuator
/// of the real actuator's inertia (5.9); the velocity so obtained is added to the feedforward
/// demand, so the actuator yields to tension swings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TensionFeedback {
    /// Multiplier on the acceleration of (5.9); 1 is the report's law.
    pub gain: f64,
    /// Time constant in s of the leak that keeps the integrated velocity from drifting.
    pub leak_time_s: f64,
}

/// Inputs the controller sees at one instant.
#[derive(Debug, Clone, Copy, Default)]
pub struct Measurements {
    /// Crane-tip position error e (m): rise of the cable point at the tip above its target.
    pub tip_error_m: f64,
    /// Its rate ė in m/s.
    pub tip_error_rate_m_s: f64,
    /// Crane-tip vertical velocity from the MRU, m/s.
    pub tip_velocity_m_s: f64,
    /// Velocity demand from the tension loop, in actuator units per s.
    pub tension_velocity: f64,
    /// Crane-tip vertical acceleration from the MRU, m/s².
    pub tip_acceleration_m_s2: f64,
    /// Rate of the tension loop's velocity demand, actuator units per s².
    pub tension_acceleration: f64,
    /// Measured load on the actuator beyond the static one that the inverse valve should know
    /// of (the passive cylinder's force change), N or N·m.
    pub extra_force: f64,
}

/// Controller output.
#[derive(Debug, Clone, Copy, Default)]
pub struct Command {
    /// Valve command in V, saturated at ±10 V.
    pub valve_v: f64,
    /// Feedforward velocity demand in actuator units per s.
    pub feedforward_velocity: f64,
}

impl Controller {
    /// Valve command for ratio `ratio` (cable metres per actuator unit, i of 5.5) and inverse
    /// valve model `inv`.
    #[inline]
    pub fn command(&self, m: &Measurements, ratio: f64, inv: &InverseValve) -> Command {
        let pd = -self.kp_v_per_m * m.tip_error_m - self.kd_v_s_per_m * m.tip_error_rate_m_s; // (5.1)
        let (mut v, mut a) = (0.0, 0.0);
        if self.feedforward {
            v -= m.tip_velocity_m_s / ratio; // (5.5)
            a -= m.tip_acceleration_m_s2 / ratio;
        }
        if self.tension.is_some() {
            v += m.tension_velocity;
            a += m.tension_acceleration;
        }
        let ff = if self.feedforward || self.tension.is_some() { inv.command_v(v, a, m.extra_force) } else { 0.0 }; // (5.6)–(5.7)
        Command { valve_v: (pd + ff).clamp(-10.0, 10.0), feedforward_velocity: v }
    }

    /// Rate of the tension-loop velocity state w (actuator units/s²): ẇ = −g·i·ΔF/J − w/τ, for
    /// dynamic force `dyn_force_n`, ratio i and actuator inertia `inertia` (5.9).
    #[inline]
    pub fn tension_rate(&self, w: f64, dyn_force_n: f64, ratio: f64, inertia: f64) -> f64 {
        match self.tension {
            Some(t) => -t.gain * ratio * dyn_force_n / inertia - w / t.leak_time_s,
            None => 0.0,
        }
    }

    /// Loop gain K_v in 1/s of the PD's proportional path: tip velocity per metre of tip
    /// error, for `velocity_per_opening` actuator units/s per unit normalised spool opening.
    pub fn loop_gain_per_s(&self, velocity_per_opening: f64, ratio: f64) -> f64 {
        self.kp_v_per_m / crate::hydraulics::valve::FULL_COMMAND_V * velocity_per_opening * ratio
    }
}

//! What the systems need from an actuator: a generalised coordinate q (m for a cylinder, rad
//! for a motor) driven by two oil chambers.
//!
//! Chamber 1 grows with q at rate `displacement_1` (A₁ or D_m), chamber 2 shrinks at
//! `displacement_2` (A₂ or D_m). Mass balances (3.10–3.11, 3.25):
//! (V₁/β) ṗ₁ = q₁ − C_im(p₁ − p₂) − C_em(p₁ − p_t) − A₁ q̇ and
//! (V₂/β) ṗ₂ = q₂ + C_im(p₁ − p₂) − C_em(p₂ − p_t) + A₂ q̇.
//! Force or torque: A₁(p₁ − p_t) − A₂(p₂ − p_t) (3.12, 3.26), the tank pressure acting on the
//! outside of the rod.

crate::state_block! {
    /// The state an actuator owns: its coordinate, speed and chamber pressures, and the energy
    /// it has dissipated or stored in its oil.
    pub struct ActuatorState {
        /// Position q (m for a cylinder, rad for a motor).
        q ["m or rad", 1e-6],
        /// Speed q̇.
        q_dot ["m/s or rad/s", 1e-6],
        /// Chamber-1 pressure p₁ (absolute).
        p1_pa ["Pa", 1e2],
        /// Chamber-2 pressure p₂ (absolute).
        p2_pa ["Pa", 1e2],
        /// Leakage loss ∫(C_im Δp² + C_em Σ(p − p_t)²) dt.
        leakage_j ["J", f64::INFINITY],
        /// Energy into oil compression ∫Σ(p − p_t)(V/β)ṗ dt.
        compression_j ["J", f64::INFINITY],
        /// Friction loss ∫F_fric q̇ dt.
        friction_j ["J", f64::INFINITY],
        /// End-stop damping loss.
        end_stop_j ["J", f64::INFINITY],
    }
}

/// What acts on the actuator besides its own oil and friction.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ActuatorLoads {
    /// Force (N or N·m) pushing q up, added to the oil's (a passive cylinder on the same block).
    pub push: f64,
    /// Viscous or other friction of what the actuator drives, added to its own (N or N·m).
    pub extra_friction: f64,
    /// Force (N or N·m) holding q back (the cable, a rig's spring and load).
    pub pull: f64,
    /// Inertia moving with q (kg or kg·m²).
    pub inertia: f64,
}

/// The actuator's rates at one state, with the end-stop reaction behind them.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ActuatorMotion {
    pub rates: ActuatorState,
    pub end_stop: EndStop,
}

/// Rates of the actuator block: the chamber balances `ch` (3.10–3.11, 3.25) and Newton's law
/// (3.12, 3.26) with the oil's force `oil_force` (N or N·m): J q̈ = F_oil + push − F_fric +
/// F_stop − pull.
#[inline]
pub fn motion<A: Actuator + ?Sized>(
    a: &A,
    s: &ActuatorState,
    ch: &ChamberRates,
    oil_force: f64,
    loads: ActuatorLoads,
) -> ActuatorMotion {
    let fric = a.friction(s.q_dot) + loads.extra_friction;
    let stop = a.end_stop(s.q, s.q_dot);
    let rates = ActuatorState {
        q: s.q_dot,
        q_dot: (oil_force + loads.push - fric + stop.force - loads.pull) / loads.inertia, // (3.12), (3.26)
        p1_pa: ch.dp1_pa_s,
        p2_pa: ch.dp2_pa_s,
        leakage_j: ch.leakage_power_w,
        compression_j: ch.compression_power_w,
        friction_j: fric * s.q_dot,
        end_stop_j: stop.damping_power_w,
    };
    ActuatorMotion { rates, end_stop: stop }
}

impl ActuatorState {
    /// Adds the losses between `from` and `self` to the energy account.
    pub fn account(&self, from: &ActuatorState, acc: &mut crate::energy::EnergyAccount) {
        acc.leakage_j += self.leakage_j - from.leakage_j;
        acc.oil_compression_j += self.compression_j - from.compression_j;
        acc.friction_j += self.friction_j - from.friction_j;
        acc.end_stop_j += self.end_stop_j - from.end_stop_j;
    }
}

/// A hydraulic actuator with two chambers.
pub trait Actuator: Send + Sync {
    /// Chamber-1 volume per unit q (m² or m³/rad).
    fn displacement_1(&self) -> f64;
    /// Chamber-2 volume per unit q (m² or m³/rad).
    fn displacement_2(&self) -> f64;
    /// Chamber volumes (V₁, V₂) in m³ at position q.
    fn volumes_m3(&self, q: f64) -> (f64, f64);
    /// Internal (cross-port) leakage C_im in m³/(s·Pa).
    fn internal_leakage(&self) -> f64;
    /// External leakage C_em per chamber in m³/(s·Pa).
    fn external_leakage(&self) -> f64;
    /// Friction force/torque opposing motion at speed `qdot` (N or N·m).
    fn friction(&self, qdot: f64) -> f64;
    /// End-stop reaction (N) and its elastic energy (J) and damping power (W) at (q, q̇).
    fn end_stop(&self, q: f64, qdot: f64) -> EndStop;
    /// Moving inertia of the actuator itself (kg or kg·m²).
    fn inertia(&self) -> f64;
    /// Initial position (mid-stroke for a cylinder, 0 for a motor).
    fn initial_position(&self) -> f64;
    /// Usable stroke in m, when bounded.
    fn stroke(&self) -> Option<f64>;
}

/// End-stop contact.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EndStop {
    /// Reaction on the actuator, N (positive pushes q up).
    pub force: f64,
    /// Elastic energy stored in the stop, J.
    pub energy_j: f64,
    /// Power dissipated by the stop's damping, W.
    pub damping_power_w: f64,
    /// True when in contact.
    pub contact: bool,
}

/// Chamber pressure rates and the flows behind them.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ChamberRates {
    pub dp1_pa_s: f64,
    pub dp2_pa_s: f64,
    /// Leakage dissipation C_im Δp² + C_em Σ(p − p_t)², W.
    pub leakage_power_w: f64,
    /// Power stored in oil compression, Σ (p − p_t)·(V/β) ṗ, W.
    pub compression_power_w: f64,
}

/// Mass balances of both chambers. `q1`, `q2` are the net inflows from valve and relief valves.
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn chamber_rates<A: Actuator + ?Sized>(
    a: &A,
    fluid: &super::Fluid,
    q: f64,
    qdot: f64,
    p1: f64,
    p2: f64,
    p_t: f64,
    q1: f64,
    q2: f64,
) -> ChamberRates {
    let (v1, v2) = a.volumes_m3(q);
    let (cim, cem) = (a.internal_leakage(), a.external_leakage());
    let qi = cim * (p1 - p2);
    let n1 = q1 - qi - cem * (p1 - p_t) - a.displacement_1() * qdot; // (3.10)
    let n2 = q2 + qi - cem * (p2 - p_t) + a.displacement_2() * qdot; // (3.11)
    ChamberRates {
        dp1_pa_s: fluid.bulk_modulus_at(p1) / v1 * n1,
        dp2_pa_s: fluid.bulk_modulus_at(p2) / v2 * n2,
        leakage_power_w: qi * (p1 - p2) + cem * ((p1 - p_t).powi(2) + (p2 - p_t).powi(2)),
        compression_power_w: (p1 - p_t) * n1 + (p2 - p_t) * n2,
    }
}

/// Force (N) or torque (N·m) of the oil on the actuator (3.12, 3.26).
#[inline]
pub fn hydraulic_force<A: Actuator + ?Sized>(a: &A, p1: f64, p2: f64, p_t: f64) -> f64 {
    a.displacement_1() * (p1 - p_t) - a.displacement_2() * (p2 - p_t)
}

/// Hydraulic stiffness β(A₁²/V₁ + A₂²/V₂) at position q and pressures p1, p2 (N/m or N·m/rad).
pub fn hydraulic_stiffness<A: Actuator + ?Sized>(a: &A, fluid: &super::Fluid, q: f64, p1: f64, p2: f64) -> f64 {
    let (v1, v2) = a.volumes_m3(q);
    fluid.bulk_modulus_at(p1) * a.displacement_1().powi(2) / v1
        + fluid.bulk_modulus_at(p2) * a.displacement_2().powi(2) / v2
}

/// Viscous plus Coulomb friction opposing `speed`: B·v + F_c·tanh(v/v_s), the tanh smoothing the
/// sign change over `coulomb_speed` (N or N·m).
#[inline]
pub fn friction(viscous: f64, coulomb: f64, coulomb_speed: f64, speed: f64) -> f64 {
    let c = if coulomb > 0.0 { coulomb * (speed / coulomb_speed).tanh() } else { 0.0 };
    viscous * speed + c
}

//! Component test rig: a valve-controlled cylinder or motor driving a mass or inertia with
//! optional spring, viscous damping and constant load force, at a constant supply pressure,
//! under an open-loop spool command or a P/PD position or speed loop. Rigs check the hydraulic
//! components against the transfer functions of chapter 3 and against other simulators.

use super::stats::MinMaxRms;
use super::summary::{PlantFigures, RigFigures};
use super::{Divergence, Plant, StepCheck};
use crate::control::InverseValve;
use crate::energy::{EnergyAccount, Stored};
use crate::hydraulics::actuator::{self, ActuatorLoads, ActuatorState};
use crate::hydraulics::power::PowerUnitState;
use crate::hydraulics::{Actuator, PowerUnit};
use crate::solver::OdeSystem;
use std::f64::consts::TAU;

/// A test signal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Signal {
    Constant(f64),
    /// `initial` before `time_s`, `final_value` after.
    Step {
        time_s: f64,
        initial: f64,
        final_value: f64,
    },
    /// offset + amplitude·sin(2πf(t − start)) after `start_s`, offset before.
    Sine {
        offset: f64,
        amplitude: f64,
        frequency_hz: f64,
        start_s: f64,
    },
    /// Linear chirp from `f0_hz` to `f1_hz` over `duration_s`.
    Chirp {
        offset: f64,
        amplitude: f64,
        f0_hz: f64,
        f1_hz: f64,
        duration_s: f64,
    },
}

impl Signal {
    /// Value and time derivative at `t`.
    #[inline]
    pub fn at(&self, t: f64) -> (f64, f64) {
        match *self {
            Signal::Constant(v) => (v, 0.0),
            Signal::Step { time_s, initial, final_value } => (if t < time_s { initial } else { final_value }, 0.0),
            Signal::Sine { offset, amplitude, frequency_hz, start_s } => {
                if t < start_s {
                    (offset, 0.0)
                } else {
                    let w = TAU * frequency_hz;
                    let (s, c) = (w * (t - start_s)).sin_cos();
                    (offset + amplitude * s, amplitude * w * c)
                }
            }
            Signal::Chirp { offset, amplitude, f0_hz, f1_hz, duration_s } => {
                let tt = t.min(duration_s);
                let k = (f1_hz - f0_hz) / duration_s;
                let phase = TAU * (f0_hz * tt + 0.5 * k * tt * tt);
                let f = f0_hz + k * tt;
                (offset + amplitude * phase.sin(), amplitude * TAU * f * phase.cos())
            }
        }
    }
}

/// How the rig's valve is driven.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RigControl {
    /// Valve command in V follows the signal.
    OpenLoop(Signal),
    /// u = kp·(r − q) + kd·(ṙ − q̇), V per actuator unit.
    Position { kp: f64, kd: f64, reference: Signal },
    /// u = kp·(r − q̇), V per actuator unit/s.
    Speed { kp: f64, reference: Signal },
}

crate::state_layout! {
    /// The rig's state: the actuator's block and the power unit's.
    pub struct RigState {
        actuator: ActuatorState,
        power: PowerUnitState,
    }
}

/// Length of the rig's state vector.
pub const N: usize = RigState::LEN;

/// A test rig.
#[derive(Debug, Clone)]
pub struct Rig<A: Actuator> {
    pub actuator: A,
    /// Supply, oil, valve and relief valves.
    pub power: PowerUnit,
    /// Load inertia added to the actuator's own (kg or kg·m²).
    pub load_inertia: f64,
    /// Load viscous damping (N·s/m or N·m·s/rad).
    pub load_damping: f64,
    /// Load spring to the initial position (N/m or N·m/rad).
    pub load_stiffness: f64,
    /// Constant load force opposing positive motion, F_L of (3.12) (N or N·m).
    pub load_force: f64,
    pub control: RigControl,
    /// Initial chamber pressures (absolute), Pa.
    pub initial_pressures_pa: (f64, f64),
    /// Names of the position and velocity columns.
    pub position_names: (&'static str, &'static str),
}

/// Signals at an evaluation point.
#[derive(Debug, Clone, Copy, Default)]
pub struct RigProbe {
    pub reference: f64,
    pub q1_m3_s: f64,
    pub q2_m3_s: f64,
    pub pump_flow_m3_s: f64,
    pub valve_v: f64,
}

/// Rig statistics.
#[derive(Debug, Clone, Default)]
pub struct RigStats {
    position: MinMaxRms,
    velocity: MinMaxRms,
    pressure: MinMaxRms,
    tracking: MinMaxRms,
    pump_flow_max: f64,
}

impl<A: Actuator> Rig<A> {
    /// Initial pressures of a critically centred valve holding the constant load force.
    pub fn centred_pressures(actuator: &A, supply_pa: f64, tank_pa: f64, load_force: f64) -> (f64, f64) {
        InverseValve::centred_pressures(
            actuator.displacement_1(),
            actuator.displacement_2(),
            supply_pa,
            tank_pa,
            load_force,
        )
    }

    fn q0(&self) -> f64 {
        self.actuator.initial_position()
    }

    fn command(&self, t: f64, q: f64, qd: f64) -> (f64, f64) {
        match self.control {
            RigControl::OpenLoop(s) => {
                let (u, _) = s.at(t);
                (u, u)
            }
            RigControl::Position { kp, kd, reference } => {
                let (r, rd) = reference.at(t);
                (kp * (r - (q - self.q0())) + kd * (rd - qd), r)
            }
            RigControl::Speed { kp, reference } => {
                let (r, _) = reference.at(t);
                (kp * (r - qd), r)
            }
        }
    }
}

impl<A: Actuator> OdeSystem for Rig<A> {
    type State = [f64; N];
    type Probe = RigProbe;

    fn is_admissible(&self, y: &[f64; N]) -> bool {
        let a = RigState::read(y).actuator;
        a.p1_pa >= 0.0 && a.p2_pa >= 0.0
    }

    fn absolute_tolerances(&self) -> Option<[f64; N]> {
        let mut a = RigState::default_tolerances();
        a[0] = 1e-7; // rig actuators are small: the position to 0.1 µm (or µrad)
        Some(a)
    }

    #[inline]
    fn derivatives(&self, t: f64, y: &[f64; N], dy: &mut [f64; N], probe: Option<&mut RigProbe>) {
        let s = RigState::read(y);
        let a = &s.actuator;
        let (u, reference) = self.command(t, a.q, a.q_dot);
        let u = u.clamp(-10.0, 10.0);
        let drive = self.power.drive(&self.actuator, s.power.spool, a.q, a.q_dot, a.p1_pa, a.p2_pa);
        let loads = ActuatorLoads {
            push: 0.0,
            extra_friction: self.load_damping * a.q_dot,
            pull: self.load_stiffness * (a.q - self.q0()) + self.load_force,
            inertia: self.actuator.inertia() + self.load_inertia,
        };
        let motion = actuator::motion(&self.actuator, a, &drive.chambers, drive.force, loads); // (3.12), (3.26)
        RigState { actuator: motion.rates, power: self.power.rates(&s.power, u, &drive) }.write(dy);
        if let Some(p) = probe {
            let f = drive.flows;
            *p = RigProbe { reference, q1_m3_s: f.q_a, q2_m3_s: f.q_b, pump_flow_m3_s: f.q_p, valve_v: u };
        }
    }
}

impl<A: Actuator> Plant for Rig<A> {
    type Discrete = ();
    fn discrete_start(&self) {}
    type Stats = RigStats;

    fn observe(&self, st: &mut RigStats, _t: f64, dt: f64, y: &[f64; N], p: &RigProbe) {
        let a = RigState::read(y).actuator;
        st.position.add(a.q, dt);
        st.velocity.add(a.q_dot, dt);
        st.pressure.add(a.p1_pa.max(a.p2_pa), dt);
        st.pressure.add(a.p1_pa.min(a.p2_pa), 0.0);
        let measured = match self.control {
            RigControl::Speed { .. } => a.q_dot,
            _ => a.q - self.q0(),
        };
        if !matches!(self.control, RigControl::OpenLoop(_)) {
            st.tracking.add(p.reference - measured, dt);
        }
        st.pump_flow_max = st.pump_flow_max.max(p.pump_flow_m3_s);
    }

    fn summarize(&self, st: &RigStats) -> PlantFigures {
        let p = st.pressure.finish();
        PlantFigures::Rig(RigFigures {
            system: "rig",
            motion: [(self.position_names.0, st.position.finish()), (self.position_names.1, st.velocity.finish())]
                .into_iter()
                .collect(),
            tracking_error: st.tracking.finish(),
            peak_pressure_bar: p.max * 1e-5,
            min_pressure_bar: p.min * 1e-5,
            peak_flow_lpm: st.pump_flow_max * 6e4,
        })
    }

    fn initial_state(&self) -> [f64; N] {
        let mut s = RigState::default();
        s.actuator.q = self.q0();
        (s.actuator.p1_pa, s.actuator.p2_pa) = self.initial_pressures_pa;
        let mut y = [0.0; N];
        s.write(&mut y);
        y
    }

    fn columns(&self) -> Vec<&'static str> {
        vec![
            "time_s",
            "reference",
            self.position_names.0,
            self.position_names.1,
            "p1_bar",
            "p2_bar",
            "q1_lpm",
            "q2_lpm",
            "valve_command_v",
            "spool_position",
            "pump_power_kw",
        ]
    }

    fn row(&self, t: f64, y: &[f64; N], p: &RigProbe, out: &mut Vec<f64>) {
        let s = RigState::read(y);
        let a = &s.actuator;
        out.extend_from_slice(&[
            t,
            p.reference,
            a.q,
            a.q_dot,
            a.p1_pa * 1e-5,
            a.p2_pa * 1e-5,
            p.q1_m3_s * 6e4,
            p.q2_m3_s * 6e4,
            p.valve_v,
            s.power.spool.clamp(-1.0, 1.0),
            self.power.shaft_power_w(p.pump_flow_m3_s) * 1e-3,
        ]);
    }

    fn check(&self, t: f64, y: &[f64; N], limits: &StepCheck) -> Result<(), Divergence> {
        let a = RigState::read(y).actuator;
        limits.finite(t, y, &RigState::names)?;
        limits.pressures(t, [("p1", a.p1_pa), ("p2", a.p2_pa)])
    }

    fn energy(&self, _t0: f64, y0: &[f64; N], _t1: f64, y1: &[f64; N]) -> EnergyAccount {
        let (a, b) = (RigState::read(y0), RigState::read(y1));
        let mut acc = EnergyAccount::default();
        self.power.account(&a.power, &b.power, &mut acc);
        b.actuator.account(&a.actuator, &mut acc);
        acc.add_stored_change(&self.stored(&a.actuator), &self.stored(&b.actuator));
        acc
    }

    fn actuator_position(&self, y: &[f64; N]) -> f64 {
        RigState::read(y).actuator.q
    }

    fn state_names(&self) -> Vec<String> {
        RigState::names()
    }
}

impl<A: Actuator> Rig<A> {
    /// Kinetic energy of the moving inertia, elastic energy of the load spring and the end
    /// stops, and the potential of the constant load force, at actuator state `a`.
    fn stored(&self, a: &ActuatorState) -> Stored {
        let dq = a.q - self.q0();
        Stored {
            kinetic_j: 0.5 * (self.actuator.inertia() + self.load_inertia) * a.q_dot * a.q_dot,
            elastic_j: 0.5 * self.load_stiffness * dq.powi(2) + self.actuator.end_stop(a.q, 0.0).energy_j,
            potential_j: self.load_force * dq,
            gas_j: 0.0,
            bank_j: 0.0,
        }
    }
}

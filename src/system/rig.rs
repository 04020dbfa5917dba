//! Component test rig: a valve-controlled cylinder or motor driving a mass or inertia with
//! optional spring, viscous damping and constant load force, at a constant supply pressure,
//! under an open-loop spool command or a P/PD position or speed loop. Rigs check the hydraulic
//! components against the transfer functions of chapter 3 and against other simulators.

use super::energy::EnergyBreakdown;
use super::stats::MinMaxRms;
use super::{Plant, StepCheck};
use crate::control::InverseValve;
use crate::hydraulics::{Actuator, PowerUnit};
use crate::solver::OdeSystem;
use serde_json::{Map, Value, json};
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

/// State layout.
pub mod idx {
    pub const Q: usize = 0;
    pub const QD: usize = 1;
    pub const P1: usize = 2;
    pub const P2: usize = 3;
    pub const XS: usize = 4;
    pub const XSD: usize = 5;
    pub const E_PUMP: usize = 6;
    pub const E_THROTTLE: usize = 7;
    pub const E_LEAK: usize = 8;
    pub const E_RELIEF: usize = 9;
    pub const E_COMPRESS: usize = 10;
    pub const E_FRICTION: usize = 11;
    pub const E_STOP: usize = 12;
    pub const N: usize = 13;
}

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
    type State = [f64; idx::N];
    type Probe = RigProbe;

    fn is_admissible(&self, y: &[f64; idx::N]) -> bool {
        y[idx::P1] >= 0.0 && y[idx::P2] >= 0.0
    }

    fn absolute_tolerances(&self) -> Option<[f64; idx::N]> {
        use idx::*;
        let mut a = [f64::INFINITY; N];
        a[Q] = 1e-7;
        a[QD] = 1e-6;
        a[P1] = 1e2;
        a[P2] = 1e2;
        a[XS] = 1e-6;
        a[XSD] = 1e-4;
        Some(a)
    }

    #[inline]
    fn derivatives(&self, t: f64, y: &[f64; idx::N], dy: &mut [f64; idx::N], probe: Option<&mut RigProbe>) {
        use idx::*;
        let (q, qd, p1, p2) = (y[Q], y[QD], y[P1], y[P2]);
        let (u, reference) = self.command(t, q, qd);
        let u = u.clamp(-10.0, 10.0);
        let dr = self.power.drive(&self.actuator, y[XS], q, qd, p1, p2);
        let (f, ch) = (dr.flows, dr.chambers);
        let fh = dr.force;
        let fric = self.actuator.friction(qd) + self.load_damping * qd;
        let stop = self.actuator.end_stop(q, qd);
        let spring = self.load_stiffness * (q - self.q0());
        let inertia = self.actuator.inertia() + self.load_inertia;
        dy[Q] = qd;
        dy[QD] = (fh - fric + stop.force - spring - self.load_force) / inertia; // (3.12), (3.26)
        dy[P1] = ch.dp1_pa_s;
        dy[P2] = ch.dp2_pa_s;
        dy[XS] = y[XSD];
        dy[XSD] = self.power.valve.spool_acceleration(u, y[XS], y[XSD]);
        dy[E_PUMP] = dr.pump_power_w;
        dy[E_THROTTLE] = f.throttle_power_w;
        dy[E_LEAK] = ch.leakage_power_w;
        dy[E_RELIEF] = dr.relief_power_w;
        dy[E_COMPRESS] = ch.compression_power_w;
        dy[E_FRICTION] = fric * qd;
        dy[E_STOP] = stop.damping_power_w;
        if let Some(p) = probe {
            *p = RigProbe { reference, q1_m3_s: f.q_a, q2_m3_s: f.q_b, pump_flow_m3_s: f.q_p, valve_v: u };
        }
    }
}

impl<A: Actuator> Plant for Rig<A> {
    type Stats = RigStats;

    fn observe(&self, st: &mut RigStats, _t: f64, dt: f64, y: &[f64; idx::N], p: &RigProbe) {
        st.position.add(y[idx::Q], dt);
        st.velocity.add(y[idx::QD], dt);
        st.pressure.add(y[idx::P1].max(y[idx::P2]), dt);
        st.pressure.add(y[idx::P1].min(y[idx::P2]), 0.0);
        let measured = match self.control {
            RigControl::Speed { .. } => y[idx::QD],
            _ => y[idx::Q] - self.q0(),
        };
        if !matches!(self.control, RigControl::OpenLoop(_)) {
            st.tracking.add(p.reference - measured, dt);
        }
        st.pump_flow_max = st.pump_flow_max.max(p.pump_flow_m3_s);
    }

    fn summarize(&self, st: &RigStats) -> Map<String, Value> {
        let mut m = Map::new();
        let p = st.pressure.finish();
        m.insert("system".into(), json!("rig"));
        m.insert(self.position_names.0.into(), json!(st.position.finish()));
        m.insert(self.position_names.1.into(), json!(st.velocity.finish()));
        m.insert("tracking_error".into(), json!(st.tracking.finish()));
        m.insert("peak_pressure_bar".into(), json!(p.max * 1e-5));
        m.insert("min_pressure_bar".into(), json!(p.min * 1e-5));
        m.insert("peak_flow_lpm".into(), json!(st.pump_flow_max * 6e4));
        m
    }

    fn initial_state(&self) -> [f64; idx::N] {
        let mut y = [0.0; idx::N];
        y[idx::Q] = self.q0();
        y[idx::P1] = self.initial_pressures_pa.0;
        y[idx::P2] = self.initial_pressures_pa.1;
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

    fn row(&self, t: f64, y: &[f64; idx::N], p: &RigProbe, out: &mut Vec<f64>) {
        out.extend_from_slice(&[
            t,
            p.reference,
            y[idx::Q],
            y[idx::QD],
            y[idx::P1] * 1e-5,
            y[idx::P2] * 1e-5,
            p.q1_m3_s * 6e4,
            p.q2_m3_s * 6e4,
            p.valve_v,
            y[idx::XS].clamp(-1.0, 1.0),
            self.power.shaft_power_w(p.pump_flow_m3_s) * 1e-3,
        ]);
    }

    fn check(&self, t: f64, y: &[f64; idx::N], limits: &StepCheck) -> Result<(), String> {
        limits.state_and_pressures(t, y, [("p1", y[idx::P1]), ("p2", y[idx::P2])])?;
        Ok(())
    }

    fn energy(&self, t0: f64, y0: &[f64; idx::N], t1: f64, y1: &[f64; idx::N]) -> EnergyBreakdown {
        use idx::*;
        let _ = (t0, t1);
        let d = |k: usize| y1[k] - y0[k];
        let inertia = self.actuator.inertia() + self.load_inertia;
        let kin = |y: &[f64; N]| 0.5 * inertia * y[QD] * y[QD];
        let el = |y: &[f64; N]| {
            0.5 * self.load_stiffness * (y[Q] - self.q0()).powi(2) + self.actuator.end_stop(y[Q], 0.0).energy_j
        };
        let pot = |y: &[f64; N]| self.load_force * (y[Q] - self.q0());
        EnergyBreakdown {
            pump_hydraulic_j: d(E_PUMP),
            pump_shaft_j: d(E_PUMP) / self.power.pump_efficiency,
            valve_throttling_j: d(E_THROTTLE),
            leakage_j: d(E_LEAK),
            relief_j: d(E_RELIEF),
            friction_j: d(E_FRICTION),
            end_stop_j: d(E_STOP),
            oil_compression_j: d(E_COMPRESS),
            kinetic_change_j: kin(y1) - kin(y0),
            elastic_change_j: el(y1) - el(y0),
            potential_change_j: pot(y1) - pot(y0),
            ..Default::default()
        }
    }

    fn actuator_position(&self, y: &[f64; idx::N]) -> f64 {
        y[idx::Q]
    }
}

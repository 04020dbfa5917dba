//! The heave system as a [`Plant`] the run loop drives: its start, its sampled part, its step
//! statistics and figures, its output rows, its divergence checks and its energy account.

use super::heave::{HeaveProbe, HeaveState, HeaveSystem, N};
use super::heave_figures::HeaveStats;
use super::operation;
use super::summary::{PlantFigures, SystemKind};
use super::{Divergence, Plant, StepCheck};
use crate::control::InverseValve;
use crate::control::sampled::LoopState;
use crate::energy::{EnergyAccount, OperationEnergy};
use crate::hydraulics::Actuator;
use crate::hydraulics::actuator::ActuatorState;
use crate::hydraulics::mode::{HydraulicMode, mode};

impl<A: Actuator> Plant for HeaveSystem<A> {
    type Stats = HeaveStats;
    type Discrete = Option<LoopState>;

    fn discrete_start(&self) -> Option<LoopState> {
        self.sampled.as_ref().map(|l| l.start(&self.tip))
    }

    fn next_sample_s(&self, d: &Option<LoopState>) -> Option<f64> {
        Some(self.sampled.as_ref()?.next_instant(d.as_ref()?))
    }

    fn sample(&self, t_s: f64, y: &mut [f64; N], d: &mut Option<LoopState>, at: Option<&HeaveProbe>) {
        if let (Some(lp), Some(st)) = (&self.sampled, d) {
            self.take_samples(lp, t_s, y, st, at);
        }
    }

    fn after_sample(&self, y: &[f64; N], dy: &mut [f64; N], p: &mut HeaveProbe) -> bool {
        if self.sampled.is_none() {
            return false;
        }
        // the held command enters the rates only through the spool's acceleration (and the
        // signals through the command itself)
        let s = HeaveState::read(y);
        let mut rates = HeaveState::read(dy);
        rates.power.spool_rate = self.power.valve.spool_acceleration(s.held.valve_v, s.power.spool, s.power.spool_rate);
        rates.write(dy);
        p.valve_v = s.held.valve_v;
        true
    }

    #[inline]
    fn observe(&self, st: &mut HeaveStats, t: f64, dt: f64, y: &[f64; N], p: &HeaveProbe) {
        self.observe_step(st, dt, y, p);
        if let Some(op) = &self.operation {
            st.operation.observe(op, t, dt, &p.operation, p.tension_n);
        }
    }

    fn summarize(&self, st: &HeaveStats) -> PlantFigures {
        self.figures(st)
    }

    fn initial_state(&self) -> [f64; N] {
        let (a1, a2) = (self.actuator.displacement_1(), self.actuator.displacement_2());
        let (p1, p2) = InverseValve::centred_pressures(
            a1,
            a2,
            self.initial_supply_pa(),
            self.power.tank_pa,
            self.static_actuator_force(),
        );
        let mut s = HeaveState {
            actuator: ActuatorState { q: self.q0, p1_pa: p1, p2_pa: p2, ..Default::default() },
            ..Default::default()
        };
        if let Some(p) = &self.passive {
            s.passive.chamber_pa = p.initial_pressure_pa;
            s.passive.gas_volume_m3 = p.initial_gas_volume_m3;
            s.passive.gas_temperature_k = p.unit.ambient_k;
        }
        if let Some(p) = self.pumped() {
            s.supply = p.initial;
        }
        let mut y = [0.0; N];
        s.write(&mut y);
        y
    }

    fn columns(&self) -> Vec<&'static str> {
        let (pos, vel) = match self.kind {
            SystemKind::Translational => ("piston_position_m", "piston_velocity_m_s"),
            SystemKind::Rotational => ("drum_angle_rad", "drum_speed_rad_s"),
        };
        let mut c = vec![
            "time_s",
            "heave_m",
            "tip_position_m",
            "tip_error_m",
            "load_position_m",
            "load_error_m",
            "cable_tension_kn",
            pos,
            vel,
            "p1_bar",
            "p2_bar",
            "q1_lpm",
            "q2_lpm",
            "valve_command_v",
            "pump_power_kw",
        ];
        if self.passive.is_some() {
            c.extend_from_slice(&["gas_pressure_bar", "gas_temperature_k", "passive_force_kn"]);
        }
        if self.sampled.is_some() {
            c.push("estimated_tip_error_m");
        }
        if let Some(p) = self.pumped() {
            c.extend_from_slice(&["supply_pressure_bar", "pump_flow_lpm", "displacement_fraction", "oil_heat_kw"]);
            if p.bank.is_some() {
                c.extend_from_slice(&["bank_gas_pressure_bar", "bank_oil_volume_l"]);
            }
        }
        if let Some(op) = &self.operation {
            operation::columns(op, &mut c);
        }
        c
    }

    fn row(&self, t: f64, y: &[f64; N], p: &HeaveProbe, out: &mut Vec<f64>) {
        let s = HeaveState::read(y);
        let a = &s.actuator;
        let sp = &self.suspension;
        let load_z = self.tip.z0_m - sp.span.length_m - sp.static_stretch_m + s.suspension.z_m;
        out.extend_from_slice(&[
            t,
            self.tip.heave_at(t),
            self.tip.z0_m + p.tip_z_m,
            p.tip_error_m,
            load_z,
            p.load_error_m,
            p.tension_n * 1e-3,
            a.q,
            a.q_dot,
            a.p1_pa * 1e-5,
            a.p2_pa * 1e-5,
            p.q1_m3_s * 6e4,
            p.q2_m3_s * 6e4,
            p.valve_v,
            self.shaft_power_w(p) * 1e-3,
        ]);
        if self.passive.is_some() {
            out.extend_from_slice(&[p.gas_pressure_pa * 1e-5, s.passive.gas_temperature_k, p.passive_force_n * 1e-3]);
        }
        if self.sampled.is_some() {
            out.push(s.held.tip_error_estimate_m);
        }
        if let Some(pu) = self.pumped() {
            let f = &p.supply;
            out.extend_from_slice(&[
                s.supply.supply_pa * 1e-5,
                f.pumps.delivered_m3_s * 6e4,
                f.displacement,
                p.oil_heat_w * 1e-3,
            ]);
            if let Some(b) = &pu.bank {
                out.extend_from_slice(&[f.bank_gas_pa * 1e-5, b.oil_volume_m3(s.supply.gas_volume_m3) * 1e3]);
            }
        }
        if let Some(op) = &self.operation {
            operation::row(op, &p.operation, out);
        }
    }

    fn check(&self, t: f64, y: &[f64; N], limits: &StepCheck) -> Result<(), Divergence> {
        let s = HeaveState::read(y);
        let a = &s.actuator;
        limits.finite(t, y, &HeaveState::names)?;
        limits.pressures(t, [("p1", a.p1_pa), ("p2", a.p2_pa)])?;
        if self.passive.is_some() {
            limits
                .pressures(t, [("passive chamber", s.passive.chamber_pa), ("passive chamber", s.passive.chamber_pa)])?;
        }
        if self.pumped().is_some() {
            limits.pressures(t, [("supply", s.supply.supply_pa), ("supply", s.supply.supply_pa)])?;
        }
        let z = match &self.operation {
            None => s.suspension.z_m,
            Some(op) => op.load_error_m(&op.instant(t), s.suspension.z_m),
        };
        if z.abs() > limits.max_load_error_m {
            return Err(Divergence::LoadExcursion { z_m: z, t_s: t, limit_m: limits.max_load_error_m });
        }
        let v_top = self.geometry(self.operation.as_ref().map(|op| op.instant(t)).as_ref()).ratio * a.q_dot;
        if v_top.abs() > limits.max_cable_speed_m_s {
            return Err(Divergence::CableSpeed { v_m_s: v_top, t_s: t, limit_m_s: limits.max_cable_speed_m_s });
        }
        Ok(())
    }

    fn energy(&self, t0: f64, y0: &[f64; N], t1: f64, y1: &[f64; N]) -> EnergyAccount {
        let (a, b) = (HeaveState::read(y0), HeaveState::read(y1));
        let mut acc = EnergyAccount::default();
        self.power.account(&a.power, &b.power, &mut acc);
        if let Some(p) = self.pumped() {
            b.supply.account(&a.supply, p.pumps.motor_efficiency, &mut acc);
        }
        b.actuator.account(&a.actuator, &mut acc);
        b.suspension.account(&a.suspension, &mut acc);
        b.passive.account(&a.passive, &mut acc);
        if self.operation.is_some() {
            let (o0, o1) = (&a.operation, &b.operation);
            acc.operation = Some(OperationEnergy {
                winch_work_j: o1.winch_work_j - o0.winch_work_j,
                water_work_j: o1.water_work_j - o0.water_work_j,
                parametric_j: o1.parametric_j - o0.parametric_j,
            });
        }
        acc.add_stored_change(&self.stored(t0, y0), &self.stored(t1, y1));
        acc
    }

    fn actuator_position(&self, y: &[f64; N]) -> f64 {
        HeaveState::read(y).actuator.q
    }

    fn state_names(&self) -> Vec<String> {
        HeaveState::names()
    }
}

impl<A: Actuator> HeaveSystem<A> {
    /// The hydraulic mode (3.19, 3.29) at the initial state (valve centred, cable and load
    /// excluded: they form a much softer spring).
    pub fn hydraulic_mode(&self) -> HydraulicMode {
        let a0 = HeaveState::read(&self.initial_state()).actuator;
        let a = &self.actuator;
        mode(
            a,
            &self.power.fluid,
            &self.power.valve,
            self.power.supply_pa,
            self.power.tank_pa,
            a0.q,
            a0.p1_pa,
            a0.p2_pa,
            self.effective_inertia(),
            a.friction(1.0) - a.friction(0.0),
        )
    }

    /// Puts the digital controller's notch at the hydraulic mode (3.19, 3.29) of this plant
    /// (a controller with `notch_at_hydraulic_mode` and no `notch_hz`); a mode at or above
    /// 0.9 of the controller's Nyquist frequency gets none (the sampled notch cannot reach it).
    pub fn notch_at_hydraulic_mode(&mut self, width_hz: f64) {
        let f = self.hydraulic_mode().omega_rad_s / std::f64::consts::TAU;
        if let Some(s) = self.sampled.as_mut().filter(|s| f < 0.45 / s.timing.cycle_s) {
            s.timing.filters.command_notch =
                Some(crate::control::filters::Biquad::notch(f, width_hz, s.timing.cycle_s));
        }
    }
}

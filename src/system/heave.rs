//! Active heave compensation: a valve-controlled actuator paying cable out and in, the cable
//! and the submerged load (chapters 2, 3 and 5). The translational system (cylinder, sheave
//! ratio i = 2) and the rotational system (motor on the drum, i = D_dr/2) are this one model
//! with a different [`Actuator`] and ratio.
//!
//! Vertical coordinates, up positive, earth frame. With q the actuator coordinate (hauling in
//! for q̇ > 0) the cable paid out changes by −i·(q − q₀). The cable stretch is
//! δ = δ₀ + z_tip − z_l + i(q − q₀), the tension F_c = k_c δ + b_c δ̇ (2.1–2.4). Half the cable
//! mass hangs at the load (2.7). The other half, m_top, sits at the crane tip as in the report
//! (the vessel carries it; J q̈ = F_hyd − F_fric + F_stop − i F_c, 3.12/3.26 with the cable as
//! load force), or, when it moves with the cable at velocity v_tip + i q̇, the actuator also
//! feels its weight, inertia and the tip's acceleration:
//! (J + i² m_top) q̈ = F_hyd − F_fric + F_stop − i[F_c + m_top(g' + a_tip)].
//! The load: M_tot ẍ_l = F_c − (F_g − F_b) − b_l(ẋ_l)ẋ_l  (2.6).
//!
//! During a lowering or hoisting operation ([`Lowering`], [`super::operation`]) the cable length,
//! its halves, the drum's ratio and inertia and the water's forces on the load change with the
//! pay-out; the cable hauled in is then a state of its own.

use super::operation::{self, Geometry, OperationProbe, OperationState};
use super::summary::SystemKind;
use crate::control::sampled::SampledLoop;
use crate::control::{Controller, InverseValve, Measurements, TensionLoopState};
use crate::crane::tip_table::TipTable;
use crate::crane::tip_table::TipVertical;
use crate::energy::Stored;
use crate::hydraulics::accumulator::{PassiveRates, PassiveState, PassiveUnit};
use crate::hydraulics::actuator::{self, ActuatorLoads, ActuatorState};
use crate::hydraulics::power::PowerUnitState;
use crate::hydraulics::supply::{PumpedSupply, Supply, SupplyError, SupplyFlows, SupplyState};
use crate::hydraulics::{Actuator, PowerUnit};
use crate::mechanics::{CableForces, Suspension, SuspensionState};
use crate::operations::Lowering;
use crate::operations::lowering::{Instant, LoadForces};
use crate::solver::OdeSystem;
use std::sync::Arc;

crate::state_block! {
    /// What a digital controller holds between its cycles (zero-order hold): constant between
    /// sample instants, so no part of the integration's error control.
    pub struct HeldState {
        /// Valve command, V.
        valve_v ["V", f64::INFINITY],
        /// The controller's estimate of the crane-tip error at its last cycle, m.
        tip_error_estimate_m ["m", f64::INFINITY],
    }
}

crate::state_layout! {
    /// The heave system's state: one block per component, in this order.
    pub struct HeaveState {
        actuator: ActuatorState,
        suspension: SuspensionState,
        power: PowerUnitState,
        supply: SupplyState,
        tension: TensionLoopState,
        passive: PassiveState,
        held: HeldState,
        operation: OperationState,
    }
}

/// Length of the heave system's state vector.
pub const N: usize = HeaveState::LEN;

/// An assembled heave-compensation system.
#[derive(Clone)]
pub struct HeaveSystem<A: Actuator> {
    pub kind: SystemKind,
    pub actuator: A,
    /// Supply, oil, valve and relief valves.
    pub power: PowerUnit,
    pub controller: Controller,
    /// The controller's inverse valve (5.6–5.7), from what it believes about the plant.
    pub inverse: InverseValve,
    /// The actuator inertia J the controller assumes in (5.9), kg or kg·m².
    pub model_inertia: f64,
    /// Cable metres per actuator unit, i (5.5).
    pub ratio: f64,
    /// Extra inertia turning with the actuator (drum and wound cable), kg·m² (0 for a cylinder).
    pub extra_inertia: f64,
    /// The cable and the load on it.
    pub suspension: Suspension,
    /// Initial actuator position q₀.
    pub q0: f64,
    pub tip: TipTable,
    /// Passive cylinder with accumulator on the same sheave block (translational, section 7.3).
    pub passive: Option<Passive>,
    /// A digital controller with its sensors; `None`: the continuous controller on exact
    /// signals (the report's).
    pub sampled: Option<SampledLoop>,
    /// Lowering or hoisting during the run; `None`: the case's fixed depth. `suspension` then
    /// holds the start's statics.
    pub operation: Option<Arc<Lowering>>,
    /// The ratio the controller's drum model gives over the true one (1: exact).
    pub ratio_belief: f64,
}

/// A passive unit and its initial state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Passive {
    pub unit: PassiveUnit,
    /// Gas pressure (= chamber pressure) at the start, Pa.
    pub initial_pressure_pa: f64,
    /// Gas volume at the start (mid-stroke), m³.
    pub initial_gas_volume_m3: f64,
}

/// Signals at one evaluation point.
#[derive(Debug, Clone, Copy, Default)]
pub struct HeaveProbe {
    pub tip_z_m: f64,
    pub tip_error_m: f64,
    pub load_error_m: f64,
    pub tension_n: f64,
    pub q1_m3_s: f64,
    pub q2_m3_s: f64,
    pub pump_flow_m3_s: f64,
    pub valve_v: f64,
    pub end_stop_contact: bool,
    pub slack: bool,
    pub gas_pressure_pa: f64,
    pub passive_force_n: f64,
    /// The power unit at this point (a pumped supply).
    pub supply: SupplyFlows,
    /// Heat into the oil from the valve, the actuator's leakage, the relief valves, the pumps
    /// and the accumulator lines, W.
    pub oil_heat_w: f64,
    /// A lowering or hoisting operation at this point.
    pub operation: OperationProbe,
    /// Flow through the make-up check valves into both lines, m³/s.
    pub makeup_m3_s: f64,
}

impl<A: Actuator> HeaveSystem<A> {
    /// Actuator inertia J (without the reflected cable), used by the tension loop (5.9).
    pub fn actuator_inertia(&self) -> f64 {
        self.actuator.inertia() + self.extra_inertia
    }

    /// Inertia on the actuator coordinate including any reflected top cable mass.
    pub fn effective_inertia(&self) -> f64 {
        self.actuator_inertia() + self.ratio * self.ratio * self.suspension.top_mass_on_actuator()
    }

    /// Static force (N or N·m) on the sheave block or drum.
    pub fn static_load_force(&self) -> f64 {
        let s = &self.suspension;
        self.ratio * (s.static_tension_n + s.top_mass_on_actuator() * s.cable_gravity_m_s2)
    }

    /// Static force of the passive unit at the start, N.
    pub fn static_passive_force(&self) -> f64 {
        self.passive.map_or(0.0, |p| p.unit.area_m2 * (p.initial_pressure_pa - self.power.tank_pa))
    }

    /// Static force (N or N·m) the active actuator holds: the load less the passive unit's share.
    pub fn static_actuator_force(&self) -> f64 {
        self.static_load_force() - self.static_passive_force()
    }

    /// The power unit, when the supply is one (not the ideal source).
    #[inline]
    pub fn pumped(&self) -> Option<&PumpedSupply> {
        match &self.power.source {
            Supply::Pumped(p) => Some(p),
            Supply::Ideal => None,
        }
    }

    /// Supply pressure at the start, Pa.
    pub fn initial_supply_pa(&self) -> f64 {
        self.pumped().map_or(self.power.supply_pa, |p| p.initial.supply_pa)
    }

    /// Puts a power unit's starting state at rest with the valve centred: the supply pressure
    /// at which the pumps deliver what the centred valve leaks at the starting chamber pressures
    /// (a fixed point, settled in a few passes).
    pub fn settle_supply(&mut self) -> Result<(), SupplyError> {
        let Supply::Pumped(mut p) = self.power.source else { return Ok(()) };
        let (a1, a2) = (self.actuator.displacement_1(), self.actuator.displacement_2());
        for _ in 0..4 {
            let ps = p.initial.supply_pa;
            let (p1, p2) =
                InverseValve::centred_pressures(a1, a2, ps, self.power.tank_pa, self.static_actuator_force());
            let q = self.power.valve.flows(0.0, ps, self.power.tank_pa, p1, p2).q_p;
            p.initial = p.steady_state(q)?;
        }
        self.power.source = Supply::Pumped(p);
        Ok(())
    }

    /// Stored energies at (t, y).
    pub fn stored(&self, t: f64, y: &[f64; N]) -> Stored {
        let s = HeaveState::read(y);
        if let Some(op) = &self.operation {
            let (gas_j, bank_j) = self.stored_hydraulic(&s);
            return Stored { gas_j, bank_j, ..self.stored_in_operation(op, t, y) };
        }
        let (gas_j, bank_j) = self.stored_hydraulic(&s);
        let (a, l, sp) = (&s.actuator, &s.suspension, &self.suspension);
        let tip = self.tip.at(t);
        let i = self.ratio;
        let dq = a.q - self.q0;
        let (v_top, z_top) =
            if sp.top_moves_with_cable { (tip.v_m_s + i * a.q_dot, tip.z_m + i * dq) } else { (tip.v_m_s, tip.z_m) };
        let stretch = sp.static_stretch_m + tip.z_m - l.z_m + i * dq;
        Stored {
            kinetic_j: 0.5 * self.actuator_inertia() * a.q_dot.powi(2)
                + 0.5 * sp.top_mass_kg * v_top * v_top
                + 0.5 * sp.load_end_mass_kg * l.v_m_s.powi(2),
            elastic_j: sp.span.elastic_energy_j(stretch) + self.actuator.end_stop(a.q, 0.0).energy_j,
            potential_j: sp.top_mass_kg * sp.cable_gravity_m_s2 * z_top + sp.load_weight_n * l.z_m,
            gas_j,
            bank_j,
        }
    }

    /// Stored energies of the passive unit's gas and the power unit's bank, J.
    fn stored_hydraulic(&self, s: &HeaveState) -> (f64, f64) {
        let gas = self.passive.map_or(0.0, |p| {
            let g = &s.passive;
            p.unit.stored_energy_j(g.gas_volume_m3, g.gas_temperature_k, g.line_flow_m3_s, self.power.tank_pa)
        });
        (gas, self.pumped().map_or(0.0, |p| p.stored_energy_j(&s.supply)))
    }
}

impl<A: Actuator> HeaveSystem<A> {
    /// The actuator's ratio and inertia at the instant `c` of an operation (or the fixed ones).
    #[inline]
    pub fn geometry(&self, c: Option<&Instant>) -> Geometry {
        match c.and_then(|c| c.drum) {
            Some(d) => Geometry {
                ratio: d.ratio_m,
                inertia: self.actuator.inertia() + d.inertia_kg_m2,
                inertia_rate: d.inertia_rate_kg_m2_s,
            },
            None => Geometry { ratio: self.ratio, inertia: self.actuator_inertia(), inertia_rate: 0.0 },
        }
    }

    /// The inertia the controller assumes with the actuator's inertia `g` (it scales with the
    /// drum's wound cable as the real one does).
    #[inline]
    pub fn model_inertia_at(&self, g: &Geometry) -> f64 {
        // the same inertia gives the very bits (x·a/a need not be x)
        if g.inertia != self.actuator_inertia() {
            self.model_inertia * g.inertia / self.actuator_inertia()
        } else {
            self.model_inertia
        }
    }

    /// The operation's instant, the geometry and the cable and load forces at (t, y).
    #[inline]
    pub fn operation_at(
        &self,
        op: &Lowering,
        t: f64,
        tip: &TipVertical,
        y: &[f64; N],
    ) -> (Instant, Geometry, LoadForces) {
        let s = HeaveState::read(y);
        let c = op.instant(t);
        let g = self.geometry(Some(&c));
        let f = op.forces(
            &c,
            t,
            tip.z_m,
            tip.v_m_s,
            s.operation.hauled_m,
            g.ratio * s.actuator.q_dot,
            s.suspension.z_m,
            s.suspension.v_m_s,
        );
        (c, g, f)
    }

    /// Stored energies at (t, y) during an operation.
    fn stored_in_operation(&self, op: &Lowering, t: f64, y: &[f64; N]) -> Stored {
        let s = HeaveState::read(y);
        let tip = self.tip.at(t);
        let (c, g, f) = self.operation_at(op, t, &tip, y);
        let (a, l) = (&s.actuator, &s.suspension);
        let elastic = if f.stretch_m > 0.0 { 0.5 * c.stiffness_n_per_m * f.stretch_m * f.stretch_m } else { 0.0 };
        Stored {
            kinetic_j: 0.5 * g.inertia * a.q_dot * a.q_dot
                + 0.5 * c.top_mass_kg * tip.v_m_s * tip.v_m_s
                + 0.5 * c.end_mass_kg * l.v_m_s * l.v_m_s,
            elastic_j: elastic + self.actuator.end_stop(a.q, 0.0).energy_j,
            potential_j: c.top_weight_n * tip.z_m + c.end_weight_n * l.z_m,
            ..Default::default()
        }
    }
}

impl<A: Actuator + Clone> HeaveSystem<A> {
    /// The same system with the crane tip held still: the operating point of the linear
    /// analysis.
    pub fn with_still_tip(&self) -> Self {
        HeaveSystem { tip: TipTable::still(self.tip.z0_m), ..self.clone() }
    }

    /// The same system with its controller continuous on exact signals: what the linear
    /// analysis sees (it leaves out the sampling, the hold and the sensors).
    pub fn continuous(&self) -> Self {
        HeaveSystem { sampled: None, ..self.clone() }
    }
}

impl<A: Actuator> OdeSystem for HeaveSystem<A> {
    type State = [f64; N];
    type Probe = HeaveProbe;

    fn is_admissible(&self, y: &[f64; N]) -> bool {
        let s = HeaveState::read(y);
        s.actuator.p1_pa >= 0.0
            && s.actuator.p2_pa >= 0.0
            && s.passive.chamber_pa >= 0.0
            && s.passive.gas_volume_m3 >= 0.0
            && s.supply.supply_pa >= 0.0
            && s.supply.gas_volume_m3 >= 0.0
    }

    fn absolute_tolerances(&self) -> Option<[f64; N]> {
        let mut a = HeaveState::default_tolerances();
        // an absent component's states are not part of the system
        let mut absent = |block: &str| a[HeaveState::block_of(block).expect("a block").range()].fill(f64::INFINITY);
        if self.passive.is_none() {
            absent("passive");
        }
        if self.operation.is_none() {
            absent("operation");
        }
        if self.pumped().is_none() {
            absent("supply");
        }
        if self.controller.tension.is_none() || self.sampled.is_some() {
            // a digital controller integrates its tension loop itself
            absent("tension");
        }
        if let Some(p) = self.pumped() {
            let block = HeaveState::block_of("supply").expect("a block").range();
            for name in p.absent_states() {
                let k = SupplyState::NAMES.iter().position(|n| *n == name).expect("a supply state");
                a[block.start + k] = f64::INFINITY;
            }
        }
        Some(a)
    }

    fn changing_states(&self) -> Option<Vec<std::ops::Range<usize>>> {
        // the blocks of parts the design does not have have zero rates; the held block changes
        // only at sample instants, between steps
        let fixed = |block: &str| match block {
            "passive" => self.passive.is_none(),
            "operation" => self.operation.is_none(),
            "supply" => self.pumped().is_none(),
            "tension" => self.controller.tension.is_none() || self.sampled.is_some(),
            "held" => true,
            _ => false,
        };
        let mut out: Vec<std::ops::Range<usize>> = Vec::new();
        for name in HeaveState::FIELDS {
            if fixed(name) {
                continue;
            }
            let r = HeaveState::block_of(name).expect("a block").range();
            match out.last_mut() {
                Some(last) if last.end == r.start => last.end = r.end,
                _ => out.push(r),
            }
        }
        Some(out)
    }

    #[inline]
    fn derivatives(&self, t: f64, y: &[f64; N], dy: &mut [f64; N], probe: Option<&mut HeaveProbe>) {
        let s = HeaveState::read(y);
        let a = &s.actuator;
        let tip = self.tip.at(t);
        let dq = a.q - self.q0;

        // cable and load (2.1–2.8), at a fixed depth or on a changing length
        let op = self.operation.as_deref().map(|op| (op, self.operation_at(op, t, &tip, y)));
        let g = self.geometry(op.as_ref().map(|o| &o.1.0));
        let i = g.ratio;
        let quasi = op.as_ref().map(|(lw, (c, _, _))| lw.quasi_static(c));
        let (cable, hauled, static_tension) = match &op {
            None => (
                self.suspension.forces(tip.z_m, tip.v_m_s, i * dq, i * a.q_dot, &s.suspension),
                i * dq,
                self.suspension.static_tension_n,
            ),
            Some((lw, (_, _, f))) => (
                CableForces {
                    stretch_m: f.stretch_m,
                    stretch_rate_m_s: f.stretch_rate_m_s,
                    tension_n: f.tension_n,
                    drag_n: -f.water.drag_n,
                    acceleration_m_s2: f.acceleration_m_s2,
                },
                s.operation.hauled_m,
                quasi.map_or(lw.start.tension_n, |q| q.tension_n),
            ),
        };
        let model_inertia = self.model_inertia_at(&g);
        // the ratio as the controller's drum model has it (exact on a sheave block)
        let ib = i * self.ratio_belief;

        // passive cylinder and accumulator (4.1, 4.21)
        let pr = match &self.passive {
            Some(p) => p.unit.rates(&self.power.fluid, a.q, a.q_dot, &s.passive, self.power.tank_pa),
            None => PassiveRates::default(),
        };

        // controller (5.1–5.9): continuous on exact signals, or the held command of a digital one
        let dw = if self.sampled.is_some() {
            0.0
        } else {
            self.controller.tension_rate(s.tension.w, cable.tension_n - static_tension, ib, model_inertia)
        };
        let meas = Measurements {
            tip_error_m: tip.z_m + hauled * self.ratio_belief,
            tip_error_rate_m_s: tip.v_m_s + ib * a.q_dot,
            tip_velocity_m_s: tip.v_m_s,
            tension_velocity: s.tension.w,
            tip_acceleration_m_s2: tip.a_m_s2,
            tension_acceleration: dw,
            // the active cylinder carries what the passive one no longer does
            extra_force: if self.passive.is_some() { self.static_passive_force() - pr.force_n } else { 0.0 },
        };
        let valve_v = if self.sampled.is_some() {
            s.held.valve_v
        } else {
            self.controller.command(&meas, ib, &self.inverse).valve_v
        };

        // valve (3.2), chambers (3.10–3.11, 3.25) and actuator (3.12, 3.26): the actuator carries
        // the tension, and the upper half's weight and tip-driven inertia when that half moves
        // with the cable
        let pumped = self.pumped();
        let drive = match pumped {
            None => self.power.drive(&self.actuator, s.power.spool, a.q, a.q_dot, a.p1_pa, a.p2_pa),
            Some(_) => {
                self.power.drive_at(s.supply.supply_pa, &self.actuator, s.power.spool, a.q, a.q_dot, a.p1_pa, a.p2_pa)
            }
        };
        // the power unit feeding the valve's supply port
        let supply =
            pumped.map_or_else(SupplyFlows::default, |p| p.rates(&s.supply, drive.flows.q_p, &self.power.fluid));
        let loads = ActuatorLoads {
            push: pr.force_n,
            extra_friction: 0.0,
            pull: i * self.suspension.sheave_force_n(cable.tension_n, tip.a_m_s2),
            inertia: g.inertia + i * i * self.suspension.top_mass_on_actuator(),
        };
        let motion = actuator::motion(&self.actuator, a, &drive.chambers, drive.force, loads);
        // when the upper half moves with the cable its acceleration is a_tip + i q̈
        let top_a = if self.suspension.top_moves_with_cable { tip.a_m_s2 + i * motion.rates.q_dot } else { tip.a_m_s2 };

        let (suspension, operation, operation_probe) = match &op {
            None => (
                self.suspension.rates(&s.suspension, &cable, tip.v_m_s, top_a),
                OperationState::default(),
                OperationProbe::default(),
            ),
            Some((lw, (c, g, f))) => {
                let q = quasi.unwrap_or(lw.start);
                operation::rates(lw, c, g, f, &q, &s.suspension, &s.actuator, &tip)
            }
        };
        HeaveState {
            actuator: motion.rates,
            suspension,
            power: self.power.rates(&s.power, valve_v, &drive),
            supply: supply.rates,
            tension: TensionLoopState { w: dw },
            passive: pr.rates,
            held: HeldState::default(),
            operation,
        }
        .write(dy);

        if let Some(p) = probe {
            *p = HeaveProbe {
                tip_z_m: tip.z_m,
                tip_error_m: tip.z_m + hauled,
                load_error_m: match &op {
                    None => s.suspension.z_m,
                    Some((lw, _)) => lw.load_error_against(&quasi.unwrap_or(lw.start), s.suspension.z_m),
                },
                tension_n: cable.tension_n,
                q1_m3_s: drive.flows.q_a,
                q2_m3_s: drive.flows.q_b,
                pump_flow_m3_s: drive.flows.q_p,
                valve_v,
                end_stop_contact: motion.end_stop.contact,
                slack: cable.stretch_m <= 0.0,
                gas_pressure_pa: pr.gas_pressure_pa,
                passive_force_n: pr.force_n,
                supply,
                oil_heat_w: drive.flows.throttle_power_w
                    + motion.rates.leakage_j
                    + drive.relief_power_w
                    + pr.rates.line_loss_j
                    + supply.oil_heat_w
                    + if self.power.makeup.is_some() { drive.makeup.check_valve_w } else { 0.0 },
                operation: operation_probe,
                makeup_m3_s: drive.makeup.q1_m3_s + drive.makeup.q2_m3_s,
            };
        }
    }
}

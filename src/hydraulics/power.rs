//! The hydraulic power unit of a valve drive: constant-pressure supply, tank, pump efficiency,
//! oil, the four-way valve, the relief valves and the optional make-up check valves, shared by
//! every valve-driven system.

use super::actuator::{Actuator, ChamberRates, chamber_rates, hydraulic_force};
use super::makeup::MakeUpFlows;
use super::supply::Supply;
use super::{Fluid, MakeUp, Relief, Valve, ValveFlows};

crate::state_block! {
    /// The state the power unit owns: the valve spool and the energy through the unit.
    pub struct PowerUnitState {
        /// Normalised spool position x (±1 full stroke).
        spool ["-", 1e-6],
        /// Spool speed ẋ.
        spool_rate ["1/s", 1e-4],
        /// Hydraulic energy from the supply ∫(p_s − p_t) q_P dt.
        pump_hydraulic_j ["J", f64::INFINITY],
        /// Energy throttled in the valve's metering edges.
        throttling_j ["J", f64::INFINITY],
        /// Energy through the relief valves.
        relief_j ["J", f64::INFINITY],
        /// Hydraulic energy the boost line delivered through the make-up check valves,
        /// ∫(p_b − p_t) q_mk dt.
        makeup_j ["J", f64::INFINITY],
        /// Energy lost across the make-up check valves, ∫(p_b − p) q_mk dt.
        makeup_check_j ["J", f64::INFINITY],
    }
}

/// Supply, oil, valve and relief valves of one drive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowerUnit {
    pub valve: Valve,
    pub fluid: Fluid,
    /// Supply pressure (absolute) in Pa.
    pub supply_pa: f64,
    /// Tank pressure (absolute) in Pa.
    pub tank_pa: f64,
    /// Pump overall efficiency η (shaft power = (p_s − p_t) q_P / η).
    pub pump_efficiency: f64,
    pub relief: Relief,
    /// What holds the supply pressure: an ideal source at `supply_pa`, or a power unit whose
    /// pressure is a state.
    pub source: Supply,
    /// Anti-cavitation check valves from a boost line into both actuator lines (`None`: the
    /// report's circuit, a chamber may fall to the oil's vapour pressure).
    pub makeup: Option<MakeUp>,
}

/// The valve-controlled actuator at one state: valve flows (3.2), relief flows, chamber rates
/// (3.10–3.11, 3.25) and the oil force (3.12, 3.26).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Drive {
    pub flows: ValveFlows,
    pub chambers: ChamberRates,
    /// Force (N) or torque (N·m) of the oil on the actuator.
    pub force: f64,
    /// Power through the relief valves, W.
    pub relief_power_w: f64,
    /// Hydraulic power drawn from the supply, (p_s − p_t) q_P, W.
    pub pump_power_w: f64,
    /// Flows through the make-up check valves (zero without them).
    pub makeup: MakeUpFlows,
}

impl PowerUnit {
    /// Evaluates the drive of actuator `a` with normalised spool position `spool`.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub fn drive<A: Actuator + ?Sized>(&self, a: &A, spool: f64, q: f64, qdot: f64, p1: f64, p2: f64) -> Drive {
        self.drive_at(self.supply_pa, a, spool, q, qdot, p1, p2)
    }

    /// As [`Self::drive`] with the supply at `p_s` (Pa): a power unit's state.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub fn drive_at<A: Actuator + ?Sized>(
        &self,
        p_s: f64,
        a: &A,
        spool: f64,
        q: f64,
        qdot: f64,
        p1: f64,
        p2: f64,
    ) -> Drive {
        let p_t = self.tank_pa;
        let flows = self.valve.flows(spool, p_s, p_t, p1, p2);
        let (r1, r2) = (self.relief.flow(p1), self.relief.flow(p2));
        let (makeup, q1, q2) = match &self.makeup {
            None => (MakeUpFlows::default(), flows.q_a - r1, flows.q_b - r2),
            Some(m) => {
                let mk = m.flows(p1, p2, p_t);
                (mk, flows.q_a - r1 + mk.q1_m3_s, flows.q_b - r2 + mk.q2_m3_s)
            }
        };
        Drive {
            flows,
            chambers: chamber_rates(a, &self.fluid, q, qdot, p1, p2, p_t, q1, q2),
            force: hydraulic_force(a, p1, p2, p_t),
            relief_power_w: r1 * (p1 - p_t) + r2 * (p2 - p_t),
            pump_power_w: (p_s - p_t) * flows.q_p,
            makeup,
        }
    }

    /// Rates of the power unit's block for valve command `command_v` (V) and the drive
    /// evaluated at the same state.
    #[inline]
    pub fn rates(&self, s: &PowerUnitState, command_v: f64, drive: &Drive) -> PowerUnitState {
        PowerUnitState {
            spool: s.spool_rate,
            spool_rate: self.valve.spool_acceleration(command_v, s.spool, s.spool_rate),
            pump_hydraulic_j: drive.pump_power_w,
            throttling_j: drive.flows.throttle_power_w,
            relief_j: drive.relief_power_w,
            makeup_j: drive.makeup.delivered_w,
            makeup_check_j: drive.makeup.check_valve_w,
        }
    }

    /// Adds the energy through the unit between `from` and `to` to the account (an ideal
    /// source's pump energy is what the valve draws; a power unit accounts its pumps itself).
    pub fn account(&self, from: &PowerUnitState, to: &PowerUnitState, acc: &mut crate::energy::EnergyAccount) {
        if matches!(self.source, Supply::Ideal) {
            let pump = to.pump_hydraulic_j - from.pump_hydraulic_j;
            acc.pump_hydraulic_j += pump;
            acc.pump_shaft_j += pump / self.pump_efficiency;
        }
        acc.valve_throttling_j += to.throttling_j - from.throttling_j;
        acc.relief_j += to.relief_j - from.relief_j;
        if self.makeup.is_some() {
            let e = acc.makeup.get_or_insert_with(Default::default);
            e.delivered_j += to.makeup_j - from.makeup_j;
            e.check_valve_j += to.makeup_check_j - from.makeup_check_j;
        }
    }

    /// Pump shaft power in W for pump flow `q_p` m³/s.
    #[inline]
    pub fn shaft_power_w(&self, q_p: f64) -> f64 {
        (self.supply_pa - self.tank_pa) * q_p / self.pump_efficiency
    }
}

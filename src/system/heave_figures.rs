//! What a heave-compensation run observes at every step, and the figures it reports from that.

use super::heave::{HeaveProbe, HeaveState, HeaveSystem, N};
use super::stats::{Extremes, MeanStd, MinMax, MinMaxRms};
use super::summary::{
    BankFigures, Compensation, EndStopFigures, HeaveFigures, MakeUpFigures, PlantFigures, PowerUnitFigures, SystemKind,
    Travel,
};
use crate::gas::GasModel;
use crate::hydraulics::Actuator;
use crate::hydraulics::supply::{PumpControl, PumpedSupply};

/// Step statistics of a heave-compensation run.
#[derive(Debug, Clone, Default)]
pub struct HeaveStats {
    tip: MinMaxRms,
    load: MinMaxRms,
    tip_heave_spread: MeanStd,
    tip_error_spread: MeanStd,
    load_spread: MeanStd,
    tension: MinMaxRms,
    pressure: MinMaxRms,
    position: MinMaxRms,
    pump_flow_max: f64,
    pump_power_max: f64,
    relief_s: f64,
    duration_s: f64,
    q1_max: f64,
    q2_max: f64,
    saturated_s: f64,
    end_stop_s: f64,
    end_stop_hits: u64,
    in_contact: bool,
    slack_s: f64,
    gas_pressure: MinMaxRms,
    gas_temperature: MinMaxRms,
    gas_out_of_range_s: f64,
    gas_range_message: Option<String>,
    supply: SupplyStats,
    makeup: MakeUpStats,
    pub(super) operation: super::operation::OperationStats,
}

/// Step statistics of the make-up check valves.
#[derive(Debug, Clone, Default)]
struct MakeUpStats {
    events: u64,
    flowing: bool,
    open_s: f64,
    volume_m3: f64,
    peak_m3_s: f64,
}

/// Step statistics of a power unit.
#[derive(Debug, Clone, Default)]
struct SupplyStats {
    pressure: MinMaxRms,
    bank_gas: MinMaxRms,
    bank_oil: MinMaxRms,
    delivered_max: f64,
    shaft_max: f64,
    electric_max: f64,
    heat_max: f64,
    heat_j: f64,
    full_s: f64,
}

impl<A: Actuator> HeaveSystem<A> {
    #[inline]
    pub(super) fn observe_step(&self, st: &mut HeaveStats, dt: f64, y: &[f64; N], p: &HeaveProbe) {
        let s = HeaveState::read(y);
        let a = &s.actuator;
        st.tip.add(p.tip_error_m, dt);
        st.load.add(p.load_error_m, dt);
        st.tip_heave_spread.add(p.tip_z_m, dt);
        st.tip_error_spread.add(p.tip_error_m, dt);
        st.load_spread.add(p.load_error_m, dt);
        st.tension.add(p.tension_n, dt);
        st.pressure.add(a.p1_pa.max(a.p2_pa), dt);
        st.pressure.add(a.p1_pa.min(a.p2_pa), 0.0);
        st.position.add(a.q, dt);
        st.pump_flow_max = st.pump_flow_max.max(p.pump_flow_m3_s);
        st.pump_power_max = st.pump_power_max.max(self.shaft_power_w(p));
        st.q1_max = st.q1_max.max(p.q1_m3_s.abs());
        st.q2_max = st.q2_max.max(p.q2_m3_s.abs());
        if p.valve_v.abs() >= 10.0 {
            st.saturated_s += dt;
        }
        if p.end_stop_contact {
            st.end_stop_s += dt;
            if !st.in_contact {
                st.end_stop_hits += 1;
            }
        }
        st.in_contact = p.end_stop_contact;
        if self.power.makeup.is_some() {
            let m = &mut st.makeup;
            let flowing = p.makeup_m3_s > 0.0;
            if flowing {
                m.open_s += dt;
                m.events += u64::from(!m.flowing);
            }
            m.flowing = flowing;
            m.volume_m3 += p.makeup_m3_s * dt;
            m.peak_m3_s = m.peak_m3_s.max(p.makeup_m3_s);
        }
        if p.slack {
            st.slack_s += dt;
        }
        if let Some(pa) = &self.passive {
            let g = &s.passive;
            st.gas_pressure.add(p.gas_pressure_pa, dt);
            st.gas_temperature.add(g.gas_temperature_k, dt);
            if let Err(e) = pa.unit.gas.check_range(g.gas_temperature_k, pa.unit.gas_mass_kg / g.gas_volume_m3) {
                st.gas_out_of_range_s += dt;
                st.gas_range_message.get_or_insert_with(|| e.to_string());
            }
        }
        if a.p1_pa.max(a.p2_pa) > self.power.relief.set_pressure_pa {
            st.relief_s += dt;
        }
        if let Some(pu) = self.pumped() {
            let (ss, f) = (&mut st.supply, &p.supply);
            ss.pressure.add(s.supply.supply_pa, dt);
            if let Some(b) = &pu.bank {
                ss.bank_gas.add(f.bank_gas_pa, dt);
                ss.bank_oil.add(b.oil_volume_m3(s.supply.gas_volume_m3), dt);
            }
            ss.delivered_max = ss.delivered_max.max(f.pumps.delivered_m3_s);
            ss.shaft_max = ss.shaft_max.max(f.pumps.shaft_w);
            ss.electric_max = ss.electric_max.max(f.electric_w);
            ss.heat_max = ss.heat_max.max(p.oil_heat_w);
            ss.heat_j += p.oil_heat_w * dt;
            if f.at_limit {
                ss.full_s += dt;
            }
        }
        st.duration_s += dt;
    }
    pub(super) fn figures(&self, st: &HeaveStats) -> PlantFigures {
        let kn = |e: Extremes| Extremes { min: e.min * 1e-3, max: e.max * 1e-3, rms: e.rms * 1e-3 };
        let p = st.pressure.finish();
        let pos = st.position.finish();
        let travel = match self.kind {
            SystemKind::Translational => Travel::Stroke {
                stroke_used_m: pos.max - pos.min,
                piston_position_m: MinMax { min: pos.min, max: pos.max },
            },
            SystemKind::Rotational => Travel::Drum { drum_angle_range_rad: pos.max - pos.min },
        };
        let mut warnings = Vec::new();
        let frac = |x: f64| {
            if st.duration_s > 0.0 { 100.0 * x / st.duration_s } else { 0.0 }
        };
        if frac(st.saturated_s) > 5.0 {
            warnings.push(format!(
                "valve command saturated {:.0} % of the time: undersized valve or a limit cycle",
                frac(st.saturated_s)
            ));
        }
        if st.relief_s > 0.0 {
            warnings.push(format!("relief valve open {:.2} s", st.relief_s));
        }
        if st.end_stop_hits > 0 {
            warnings.push(format!(
                "cylinder hit its end stops {} times ({:.2} s in contact)",
                st.end_stop_hits, st.end_stop_s
            ));
        }
        if st.slack_s > 0.0 {
            warnings.push(format!("cable slack for {:.2} s", st.slack_s));
        }
        if let Some(msg) = &st.gas_range_message {
            warnings.push(format!("gas model outside its range for {:.2} s: {msg}", st.gas_out_of_range_s));
        }
        let makeup = self.power.makeup.map(|mk| {
            let m = &st.makeup;
            if m.peak_m3_s > mk.charge_flow_m3_s {
                warnings.push(format!(
                    "make-up flow peaked at {:.0} L/min, over the charge pump's {:.0} L/min: the boost line would need an accumulator to hold its pressure",
                    m.peak_m3_s * 6e4,
                    mk.charge_flow_m3_s * 6e4
                ));
            }
            MakeUpFigures {
                events: m.events,
                open_s: m.open_s,
                volume_l: m.volume_m3 * 1e3,
                peak_flow_lpm: m.peak_m3_s * 6e4,
                opening_pressure_bar: mk.opening_pa() * 1e-5,
                charge_pump_energy_kwh: mk.charge_shaft_power_w(self.power.tank_pa) * st.duration_s / 3.6e6,
            }
        });
        let operation = self.operation.as_ref().map(|op| st.operation.figures(op, &mut warnings));
        let power_unit = self.pumped().map(|pu| self.power_unit_figures(pu, &st.supply, st.duration_s, &mut warnings));
        let (gas_pressure_bar, gas_temperature_k) = if self.passive.is_some() {
            let (gp, gt) = (st.gas_pressure.finish(), st.gas_temperature.finish());
            (Some(MinMax { min: gp.min * 1e-5, max: gp.max * 1e-5 }), Some(MinMax { min: gt.min, max: gt.max }))
        } else {
            (None, None)
        };
        PlantFigures::Heave(HeaveFigures {
            system: self.kind,
            tip_error_m: st.tip.finish(),
            load_error_m: st.load.finish(),
            compensation: Compensation::of(st.tip_heave_spread.std(), st.load_spread.std(), st.tip_error_spread.std()),
            cable_tension_kn: kn(st.tension.finish()),
            peak_pressure_bar: p.max * 1e-5,
            min_pressure_bar: p.min * 1e-5,
            peak_flow_lpm: st.pump_flow_max * 6e4,
            peak_q1_lpm: st.q1_max * 6e4,
            peak_q2_lpm: st.q2_max * 6e4,
            peak_pump_power_kw: st.pump_power_max * 1e-3,
            travel,
            valve_saturated_s: st.saturated_s,
            end_stop: EndStopFigures { hits: st.end_stop_hits, contact_s: st.end_stop_s },
            slack_cable_s: st.slack_s,
            relief_open_s: st.relief_s,
            gas_pressure_bar,
            gas_temperature_k,
            power_unit,
            operation,
            makeup,
            warnings,
        })
    }
}

/// Oil left in a bank, as a fraction of its size, at which it counts as empty.
const BANK_EMPTY_FRACTION: f64 = 0.01;

/// How far below its set pressure a fixed-displacement unit may fall before it counts as
/// pump-limited (a fraction of the setting).
const FIXED_LIMIT_FRACTION: f64 = 0.02;

impl<A: Actuator> HeaveSystem<A> {
    /// Pump shaft power at a probe point, W: the power unit's, or the ideal source's
    /// (p_s − p_t) q_P/η.
    #[inline]
    pub(super) fn shaft_power_w(&self, p: &HeaveProbe) -> f64 {
        match self.pumped() {
            Some(_) => p.supply.pumps.shaft_w,
            None => self.power.shaft_power_w(p.pump_flow_m3_s),
        }
    }

    /// The power unit's figures from its step statistics over `duration_s`, with its warnings.
    fn power_unit_figures(
        &self,
        pu: &PumpedSupply,
        st: &SupplyStats,
        duration_s: f64,
        warnings: &mut Vec<String>,
    ) -> PowerUnitFigures {
        let frac = |x: f64| if duration_s > 0.0 { x / duration_s } else { 0.0 };
        let p = st.pressure.finish();
        let set = pu.set_pa();
        let full = frac(st.full_s);
        let limited = match (&pu.bank, &pu.control) {
            // with a bank the supply works down the bank's pressure band by design: the pumps are
            // short when the bank nearly empties
            (Some(b), _) => {
                let o = st.bank_oil.finish();
                o.min <= BANK_EMPTY_FRACTION * b.volume_m3
            }
            (None, PumpControl::Compensated(c)) => p.min < set - c.droop_pa * (1.0 + PUMP_LIMIT_MARGIN),
            (None, PumpControl::Fixed { .. }) => p.min < set * (1.0 - FIXED_LIMIT_FRACTION),
        };
        if limited && pu.bank.is_some() {
            warnings.push(format!(
                "pump-limited: the accumulator bank nearly emptied (the supply fell to {:.1} bar); the pumps were at their largest displacement {:.1} % of the time",
                p.min * 1e-5,
                100.0 * full
            ));
        } else if limited {
            warnings.push(format!(
                "pump-limited: the supply fell to {:.1} bar against a set pressure of {:.1} bar; the pumps were at their largest displacement {:.1} % of the time",
                p.min * 1e-5,
                set * 1e-5,
                100.0 * full
            ));
        }
        let bank = pu.bank.map(|b| {
            let (g, o) = (st.bank_gas.finish(), st.bank_oil.finish());
            BankFigures {
                gas_pressure_bar: MinMax { min: g.min * 1e-5, max: g.max * 1e-5 },
                oil_volume_l: MinMax { min: o.min * 1e3, max: o.max * 1e3 },
                size_l: b.volume_m3 * 1e3,
            }
        });
        PowerUnitFigures {
            pump_limited: limited,
            supply_pressure_bar: MinMax { min: p.min * 1e-5, max: p.max * 1e-5 },
            set_pressure_bar: set * 1e-5,
            full_displacement_fraction: full,
            pump_full_flow_lpm: pu.pumps.full_flow_m3_s() * 6e4,
            peak_pump_delivery_lpm: st.delivered_max * 6e4,
            peak_shaft_power_kw: st.shaft_max * 1e-3,
            power_limit_kw: match &pu.control {
                PumpControl::Compensated(c) if c.power_limit_w.is_finite() => Some(c.power_limit_w * 1e-3),
                _ => None,
            },
            peak_electric_power_kw: st.electric_max * 1e-3,
            heat_to_cooler_mean_kw: frac(st.heat_j) * 1e-3,
            heat_to_cooler_peak_kw: st.heat_max * 1e-3,
            bank,
        }
    }
}

/// How far below its droop band the supply may fall before a compensated unit counts as
/// pump-limited (a fraction of the droop).
const PUMP_LIMIT_MARGIN: f64 = 0.1;

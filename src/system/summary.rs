//! What a run reports: typed figures, serialised as `summary.json` (the keys are the field
//! names; units in the names).

use super::stats::{Extremes, MinMax};
use crate::energy::EnergyAccount;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Which physical system this is (names the outputs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SystemKind {
    Translational,
    Rotational,
}

/// End-stop contacts of a cylinder.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EndStopFigures {
    /// Times the piston entered an end stop.
    pub hits: u64,
    /// Time in contact, s.
    pub contact_s: f64,
}

/// How far the actuator travelled.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Travel {
    /// A cylinder: the stroke used and the piston's extremes, m.
    Stroke { stroke_used_m: f64, piston_position_m: MinMax },
    /// A motor: the range of drum angle, rad.
    Drum { drum_angle_range_rad: f64 },
}

/// Figures of a heave-compensation run, from every integration step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HeaveFigures {
    pub system: SystemKind,
    pub tip_error_m: Extremes,
    pub load_error_m: Extremes,
    pub compensation: Compensation,
    pub cable_tension_kn: Extremes,
    /// Highest chamber pressure (absolute), bar.
    pub peak_pressure_bar: f64,
    /// Lowest chamber pressure (absolute), bar.
    pub min_pressure_bar: f64,
    /// Peak pump flow, L/min.
    pub peak_flow_lpm: f64,
    pub peak_q1_lpm: f64,
    pub peak_q2_lpm: f64,
    /// Peak pump shaft power, kW.
    pub peak_pump_power_kw: f64,
    #[serde(flatten)]
    pub travel: Travel,
    /// Time at a saturated (±10 V) valve command, s.
    pub valve_saturated_s: f64,
    pub end_stop: EndStopFigures,
    /// Time with a slack cable, s.
    pub slack_cable_s: f64,
    /// Time with a relief valve open, s.
    pub relief_open_s: f64,
    /// Accumulator gas pressure range, bar (designs with an accumulator).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gas_pressure_bar: Option<MinMax>,
    /// Accumulator gas temperature range, K.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gas_temperature_k: Option<MinMax>,
    /// The hydraulic power unit (a pumped supply; absent for the ideal source).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub power_unit: Option<PowerUnitFigures>,
    /// A lowering or hoisting operation's figures per phase (absent at a fixed depth).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub operation: Option<super::operation::OperationFigures>,
    /// The make-up check valves (absent without them).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub makeup: Option<MakeUpFigures>,
    pub warnings: Vec<String>,
}

/// What the anti-cavitation make-up check valves did over a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MakeUpFigures {
    /// Times a check valve opened (both lines together).
    pub events: u64,
    /// Time with a check valve open, s.
    pub open_s: f64,
    /// Oil the boost line delivered, L.
    pub volume_l: f64,
    pub peak_flow_lpm: f64,
    /// Chamber pressure (absolute) below which a check valve opens: the boost less the
    /// cracking pressure, bar.
    pub opening_pressure_bar: f64,
    /// Shaft energy of the charge pump over the run (it runs whether the valves take its flow
    /// or its relief does), kWh.
    pub charge_pump_energy_kwh: f64,
}

/// Figures of a hydraulic power unit over a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PowerUnitFigures {
    /// The pumps could not keep up: the supply fell below the compensator's droop band (fixed
    /// pumps: 2 % below the relief setting), or, with an accumulator bank, the bank nearly
    /// emptied (below 1 % of its size in oil).
    pub pump_limited: bool,
    /// Supply pressure range (absolute), bar.
    pub supply_pressure_bar: MinMax,
    /// Compensator setting or relief cracking pressure, bar.
    pub set_pressure_bar: f64,
    /// Fraction of the time the pumps were at full displacement, or at the smaller one their
    /// power limiter allows (fixed pumps: the relief shut, all their flow taken).
    pub full_displacement_fraction: f64,
    /// Geometric flow of all pumps at full displacement, L/min.
    pub pump_full_flow_lpm: f64,
    /// Peak flow the pumps delivered, L/min.
    pub peak_pump_delivery_lpm: f64,
    pub peak_shaft_power_kw: f64,
    /// The power limiter's setting (ideal power Δp·n ε D ω), kW; absent without one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub power_limit_kw: Option<f64>,
    pub peak_electric_power_kw: f64,
    /// Heat into the oil (valve, leakage, reliefs, pumps, accumulator lines) over the run, kW.
    pub heat_to_cooler_mean_kw: f64,
    /// Highest instantaneous heat into the oil, kW.
    pub heat_to_cooler_peak_kw: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bank: Option<BankFigures>,
}

/// Figures of the power unit's accumulator bank.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BankFigures {
    /// Gas pressure range, bar.
    pub gas_pressure_bar: MinMax,
    /// Oil held, L.
    pub oil_volume_l: MinMax,
    /// Gas volume of the empty bank, L.
    pub size_l: f64,
}

/// Motion compensation as the industry quotes it: 1 − σ(compensated motion)/σ(crane-tip heave).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Compensation {
    /// 100·(1 − σ(load motion)/σ(crane-tip heave)), %.
    pub load_percent: f64,
    /// 100·(1 − σ(tip error)/σ(crane-tip heave)), %: the cable payout point.
    pub tip_percent: f64,
    /// σ of the crane tip's vertical motion, m.
    pub tip_heave_std_m: f64,
    /// σ of the load's motion about its target, m.
    pub load_motion_std_m: f64,
}

impl Compensation {
    /// From the standard deviations of the tip heave, the load motion and the tip error (m);
    /// 0 % each when the tip does not move.
    pub fn of(tip_heave_std_m: f64, load_motion_std_m: f64, tip_error_std_m: f64) -> Self {
        let pct = |s: f64| if tip_heave_std_m > 0.0 { 100.0 * (1.0 - s / tip_heave_std_m) } else { 0.0 };
        Compensation {
            load_percent: pct(load_motion_std_m),
            tip_percent: pct(tip_error_std_m),
            tip_heave_std_m,
            load_motion_std_m,
        }
    }
}

impl HeaveFigures {
    /// Largest load excursion either way, m.
    pub fn load_error_peak_m(&self) -> f64 {
        self.load_error_m.max.abs().max(self.load_error_m.min.abs())
    }

    /// Stroke used (m), for a cylinder.
    pub fn stroke_used_m(&self) -> Option<f64> {
        match self.travel {
            Travel::Stroke { stroke_used_m, .. } => Some(stroke_used_m),
            Travel::Drum { .. } => None,
        }
    }
}

/// Figures of a component-rig run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RigFigures {
    /// Always "rig".
    pub system: &'static str,
    /// The actuator's position and velocity, under their column names (units in the names).
    #[serde(flatten)]
    pub motion: BTreeMap<&'static str, Extremes>,
    /// Reference minus measurement in a closed loop (zeros open loop).
    pub tracking_error: Extremes,
    pub peak_pressure_bar: f64,
    pub min_pressure_bar: f64,
    pub peak_flow_lpm: f64,
}

/// The plant's own figures.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
// one summary per run: the size of the heave variant costs nothing worth a box
#[allow(clippy::large_enum_variant)]
pub enum PlantFigures {
    Heave(HeaveFigures),
    Rig(RigFigures),
}

/// Read back only as heave figures (the shards' parts carry heave runs; a rig's names are the
/// plant's own static strings).
impl<'de> Deserialize<'de> for PlantFigures {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        HeaveFigures::deserialize(d).map(PlantFigures::Heave)
    }
}

/// The energy account in kWh, under the keys of `summary.json`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EnergyKwh {
    pub pump_hydraulic: f64,
    pub vessel_work: f64,
    pub valve_throttling: f64,
    pub leakage: f64,
    pub relief: f64,
    pub friction: f64,
    pub end_stop: f64,
    pub cable_damping: f64,
    pub load_drag: f64,
    pub oil_compression: f64,
    pub kinetic_change: f64,
    pub elastic_change: f64,
    pub potential_change: f64,
    pub residual: f64,
    pub work_on_load: f64,
    pub gas_heat_loss: f64,
    pub accumulator_line: f64,
    pub gas_stored_change: f64,
    /// The power unit's entries (a pumped supply).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub power_unit: Option<PowerUnitKwh>,
    /// A lowering or hoisting operation's entries.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub operation: Option<OperationKwh>,
    /// The make-up check valves' entries.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub makeup: Option<MakeUpKwh>,
}

/// Energy through the make-up check valves, kWh ([`crate::energy::MakeUpEnergy`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MakeUpKwh {
    /// Hydraulic energy the boost line delivered (an input of the balance).
    pub delivered: f64,
    /// Lost across the check valves.
    pub check_valves: f64,
}

/// Energy through a lowering or hoisting operation, kWh ([`crate::energy::OperationEnergy`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OperationKwh {
    /// Work of the winch on the cable (negative lowering: it brakes).
    pub winch_work: f64,
    /// Work of buoyancy, slamming and the added-mass force on the load.
    pub water_work: f64,
    /// Energy of the changing masses, weights, stiffness and drum inertia at a fixed state.
    pub parametric: f64,
}

/// A power unit's energy, kWh.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PowerUnitKwh {
    pub electric: f64,
    pub motor_losses: f64,
    pub shaft: f64,
    pub pump_losses: f64,
    /// Hydraulic energy the pumps delivered into the pressure line.
    pub hydraulic: f64,
    pub standby: f64,
    pub relief: f64,
    pub line_compression: f64,
    pub bank_heat_loss: f64,
    pub bank_line: f64,
    pub bank_stored_change: f64,
    /// Valve throttling (the same as the account's `valve_throttling`).
    pub throttling: f64,
    /// Everything dissipated in the oil: throttling, leakage, both reliefs, pump losses,
    /// standby and the accumulator lines.
    pub heat_to_cooler: f64,
}

impl EnergyKwh {
    /// The account in kWh.
    pub fn of(e: &EnergyAccount) -> Self {
        let kwh = |j: f64| j / 3.6e6;
        EnergyKwh {
            pump_hydraulic: kwh(e.pump_hydraulic_j),
            vessel_work: kwh(e.vessel_work_j),
            valve_throttling: kwh(e.valve_throttling_j),
            leakage: kwh(e.leakage_j),
            relief: kwh(e.relief_j),
            friction: kwh(e.friction_j),
            end_stop: kwh(e.end_stop_j),
            cable_damping: kwh(e.cable_damping_j),
            load_drag: kwh(e.load_drag_j),
            oil_compression: kwh(e.oil_compression_j),
            kinetic_change: kwh(e.kinetic_change_j),
            elastic_change: kwh(e.elastic_change_j),
            potential_change: kwh(e.potential_change_j),
            residual: kwh(e.residual_j()),
            work_on_load: kwh(e.work_on_load_j),
            gas_heat_loss: kwh(e.gas_heat_loss_j),
            accumulator_line: kwh(e.line_loss_j),
            gas_stored_change: kwh(e.gas_stored_change_j),
            makeup: e.makeup.map(|m| MakeUpKwh { delivered: kwh(m.delivered_j), check_valves: kwh(m.check_valve_j) }),
            operation: e.operation.map(|o| OperationKwh {
                winch_work: kwh(o.winch_work_j),
                water_work: kwh(o.water_work_j),
                parametric: kwh(o.parametric_j),
            }),
            power_unit: e.power_unit.map(|u| PowerUnitKwh {
                electric: kwh(u.electric_j),
                motor_losses: kwh(u.electric_j - u.shaft_j),
                shaft: kwh(u.shaft_j),
                pump_losses: kwh(u.pump_loss_j),
                hydraulic: kwh(e.pump_hydraulic_j),
                standby: kwh(u.standby_j),
                relief: kwh(u.relief_j),
                line_compression: kwh(u.line_compression_j),
                bank_heat_loss: kwh(u.bank_heat_loss_j),
                bank_line: kwh(u.bank_line_loss_j),
                bank_stored_change: kwh(u.bank_stored_change_j),
                throttling: kwh(e.valve_throttling_j),
                heat_to_cooler: kwh(e.valve_throttling_j
                    + e.leakage_j
                    + e.relief_j
                    + e.line_loss_j
                    + u.pump_loss_j
                    + u.standby_j
                    + u.relief_j
                    + u.bank_line_loss_j),
            }),
        }
    }
}

/// `summary.json` of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    #[serde(flatten)]
    pub figures: PlantFigures,
    pub stable: bool,
    /// Why the run stopped early, when it did.
    pub reason: Option<String>,
    /// Simulated time reached, s.
    pub simulated_s: f64,
    /// The fixed step of RK4 (the study's `step_s`), s.
    pub step_s: f64,
    pub steps: u64,
    pub rejected_steps: u64,
    /// Sample instants of the sensors and the digital controller (absent when continuous).
    #[serde(skip_serializing_if = "is_zero", default)]
    pub sample_instants: u64,
    pub integrator: String,
    /// Pump shaft energy, kWh.
    pub pump_energy_kwh: f64,
    /// Hydraulic energy from the supply, kWh.
    pub pump_hydraulic_energy_kwh: f64,
    /// Mean pump shaft power, kW.
    pub mean_pump_power_kw: f64,
    pub energy_kwh: EnergyKwh,
    /// Energy residual over the gross energy flow.
    pub energy_closure_error: f64,
}

fn is_zero(n: &u64) -> bool {
    *n == 0
}

impl RunSummary {
    /// The heave figures, for a heave-compensation run.
    pub fn heave(&self) -> Option<&HeaveFigures> {
        match &self.figures {
            PlantFigures::Heave(h) => Some(h),
            PlantFigures::Rig(_) => None,
        }
    }

    /// Peak pressure of any run kind, bar.
    pub fn peak_pressure_bar(&self) -> f64 {
        match &self.figures {
            PlantFigures::Heave(h) => h.peak_pressure_bar,
            PlantFigures::Rig(r) => r.peak_pressure_bar,
        }
    }

    /// Peak pump flow of any run kind, L/min.
    pub fn peak_flow_lpm(&self) -> f64 {
        match &self.figures {
            PlantFigures::Heave(h) => h.peak_flow_lpm,
            PlantFigures::Rig(r) => r.peak_flow_lpm,
        }
    }

    /// The summary as JSON (keys sorted).
    pub fn to_value(&self) -> serde_json::Value {
        serde_json::to_value(self).expect("a summary of plain values")
    }
}

impl RunSummary {
    /// A summary of zeros with the keys a heave run of `kind` writes (with an accumulator's when
    /// `passive`): the figures a study may name before anything is run.
    pub fn heave_template(kind: SystemKind, passive: bool) -> Self {
        let z = Extremes { min: 0.0, max: 0.0, rms: 0.0 };
        let mm = MinMax { min: 0.0, max: 0.0 };
        let travel = match kind {
            SystemKind::Translational => Travel::Stroke { stroke_used_m: 0.0, piston_position_m: mm },
            SystemKind::Rotational => Travel::Drum { drum_angle_range_rad: 0.0 },
        };
        let figures = PlantFigures::Heave(HeaveFigures {
            system: kind,
            tip_error_m: z,
            load_error_m: z,
            compensation: Compensation::of(0.0, 0.0, 0.0),
            cable_tension_kn: z,
            peak_pressure_bar: 0.0,
            min_pressure_bar: 0.0,
            peak_flow_lpm: 0.0,
            peak_q1_lpm: 0.0,
            peak_q2_lpm: 0.0,
            peak_pump_power_kw: 0.0,
            travel,
            valve_saturated_s: 0.0,
            end_stop: EndStopFigures { hits: 0, contact_s: 0.0 },
            slack_cable_s: 0.0,
            relief_open_s: 0.0,
            gas_pressure_bar: passive.then_some(mm),
            gas_temperature_k: passive.then_some(mm),
            power_unit: None,
            operation: None,
            makeup: None,
            warnings: Vec::new(),
        });
        RunSummary {
            figures,
            stable: true,
            reason: None,
            simulated_s: 0.0,
            step_s: 0.0,
            steps: 0,
            rejected_steps: 0,
            sample_instants: 0,
            integrator: String::new(),
            pump_energy_kwh: 0.0,
            pump_hydraulic_energy_kwh: 0.0,
            mean_pump_power_kw: 0.0,
            energy_kwh: EnergyKwh::of(&EnergyAccount::default()),
            energy_closure_error: 0.0,
        }
    }
}

/// The key paths (`a.b.c`) of every number in `v`.
pub fn number_paths(v: &serde_json::Value) -> Vec<String> {
    fn walk(v: &serde_json::Value, prefix: &str, out: &mut Vec<String>) {
        match v {
            serde_json::Value::Object(m) => {
                for (k, x) in m {
                    let p = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
                    walk(x, &p, out);
                }
            }
            serde_json::Value::Number(_) => out.push(prefix.to_string()),
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(v, "", &mut out);
    out
}

/// The number at the dotted key path `path` (`load_error_m.rms`) of a summary serialised to JSON
/// (`summary.json`, a run's record): how a sweep, a criterion or a reference names a figure.
pub fn json_path(v: &serde_json::Value, path: &str) -> Option<f64> {
    let mut x = v;
    for k in path.split('.') {
        x = x.get(k)?;
    }
    x.as_f64()
}

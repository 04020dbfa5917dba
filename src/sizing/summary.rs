//! `sizing.json`: the sizing of every design as typed records (units in the key names).

use super::SizedDesign;
use super::convex::ConvexResult;
use crate::gas::GasModelKind;
use crate::study::schema::DesignKind;
use serde::Serialize;

const LPM: f64 = 60e3;

/// The design heave the sizing used.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HeaveRecord {
    pub velocity_m_s: f64,
    pub amplitude_m: f64,
    pub acceleration_m_s2: f64,
    /// The sea's own (velocity, amplitude, acceleration) before any override.
    pub from_sea: [f64; 3],
    pub source: String,
}

/// One load case as the sizing sees it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseRecord {
    pub case: String,
    pub static_tension_kn: f64,
    pub dynamic_tension_kn: f64,
    /// Ratio i (5.5).
    pub ratio: f64,
    pub drum_diameter_m: Option<f64>,
    /// Actuator inertia load at the design acceleration, N or N·m.
    pub inertia_load: f64,
    /// Largest actuator load, N or N·m.
    pub load_max: f64,
    /// Actuator speed, m/s or rad/s.
    pub speed: f64,
    pub displacement_l_per_rad: Option<f64>,
}

/// An active constraint of the convex sizing and its price.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Price {
    pub constraint: String,
    pub price: f64,
}

/// A sensitivity of the installed power, d log P / d log(value).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sensitivity {
    pub parameter: String,
    pub dlog_power_dlog_value: f64,
}

/// A convex sizing's answer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConvexRecord {
    pub supply_pressure_bar: f64,
    pub load_pressure_bar: f64,
    pub pump_flow_lpm: f64,
    pub installed_power_kw: f64,
    pub valve_area_mm2: f64,
    pub active_constraints: Vec<Price>,
    pub sensitivities: Vec<Sensitivity>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub motor_displacement_l_per_rad: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub piston_area_m2: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub piston_diameter_m: Option<f64>,
}

impl ConvexRecord {
    fn of(r: &ConvexResult, rot: bool) -> Self {
        ConvexRecord {
            supply_pressure_bar: r.supply_pressure_pa * 1e-5,
            load_pressure_bar: r.load_pressure_pa * 1e-5,
            pump_flow_lpm: r.flow_m3_s * LPM,
            installed_power_kw: r.power_w * 1e-3,
            valve_area_mm2: r.valve_area_m2 * 1e6,
            active_constraints: r.active.iter().map(|(n, z)| Price { constraint: n.clone(), price: *z }).collect(),
            sensitivities: r
                .sensitivities
                .iter()
                .map(|(n, x)| Sensitivity { parameter: n.clone(), dlog_power_dlog_value: *x })
                .collect(),
            motor_displacement_l_per_rad: rot.then_some(r.capacity * 1e3),
            piston_area_m2: (!rot).then_some(r.capacity),
            piston_diameter_m: (!rot).then(|| (4.0 * r.capacity / std::f64::consts::PI).sqrt()),
        }
    }
}

/// A sizing that found no design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Infeasible {
    pub infeasible: String,
}

/// The convex answer, or why there is none.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum ConvexOutcome {
    Solved(ConvexRecord),
    Infeasible(Infeasible),
}

/// The catalogue choice.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CatalogueRecord {
    #[serde(flatten)]
    pub convex: ConvexRecord,
    pub bore_m: Option<f64>,
    pub rod_m: Option<f64>,
    pub valve_rated_flow_lpm: Option<f64>,
    pub combinations_tried: usize,
    pub combinations_feasible: usize,
}

/// The catalogue choice, or why there is none.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum CatalogueOutcome {
    Chosen(CatalogueRecord),
    Infeasible(Infeasible),
}

/// The accumulator of a translational design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AccumulatorRecord {
    pub gas_model: GasModelKind,
    pub precharge_pressure_bar: f64,
    pub gas_volume_l: f64,
    pub gas_volume_mid_stroke_l: f64,
    pub gas_pressure_mid_bar: f64,
    pub gas_pressure_range_bar: [f64; 2],
    pub passive_bore_m: f64,
    pub load_force_total_kn: f64,
}

/// The actuator a cylinder design gets.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CylinderRecord {
    pub load_force_kn: f64,
    pub piston_area_m2: f64,
    pub piston_diameter_m: Option<f64>,
    pub rod_diameter_m: Option<f64>,
    pub stroke_m: Option<f64>,
}

/// The actuator a motor design gets.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MotorRecord {
    pub load_torque_knm: f64,
    pub motor_displacement_l_per_rad: f64,
}

/// The actuator of either kind.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum ActuatorRecord {
    Cylinder(CylinderRecord),
    Motor(MotorRecord),
}

/// One design's entry of `sizing.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SizingRecord {
    pub design: String,
    pub kind: DesignKind,
    pub supply_pressure_bar: f64,
    pub load_pressure_bar: f64,
    pub pump_flow_lpm: f64,
    /// In the report's convention, ⅔p_s·Q/η_p (3.1).
    pub pump_power_kw: f64,
    /// p_s·Q/η_p.
    pub pump_power_at_supply_pressure_kw: f64,
    pub valve_pressure_drop_per_edge_bar: f64,
    pub valve_area_mm2: f64,
    pub valve_area_gradient_mm: f64,
    pub valve_rated_flow_lpm: f64,
    pub sized_by: String,
    pub design_heave: HeaveRecord,
    pub cases: Vec<CaseRecord>,
    pub notes: Vec<String>,
    pub violations: Vec<String>,
    #[serde(flatten)]
    pub actuator: ActuatorRecord,
    #[serde(flatten)]
    pub accumulator: Option<AccumulatorRecord>,
    pub convex: ConvexOutcome,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub catalogue: Option<CatalogueOutcome>,
    /// The power unit sized for the peak flow and as pumps plus an accumulator bank.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub power_unit: Option<HpuOutcome>,
}

/// The power-unit sizing, or why it failed.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum HpuOutcome {
    Sized(super::hpu::HpuSizing),
    Infeasible(Infeasible),
}

impl SizingRecord {
    /// The record of one sized design.
    pub fn of(d: &SizedDesign) -> Self {
        let c = &d.classical;
        let rot = d.kind == DesignKind::Rotational;
        let actuator = if rot {
            ActuatorRecord::Motor(MotorRecord {
                load_torque_knm: c.design_load * 1e-3,
                motor_displacement_l_per_rad: c.capacity * 1e3,
            })
        } else {
            ActuatorRecord::Cylinder(CylinderRecord {
                load_force_kn: c.design_load * 1e-3,
                piston_area_m2: c.capacity,
                piston_diameter_m: c.bore_m,
                rod_diameter_m: c.rod_m,
                stroke_m: c.stroke_m,
            })
        };
        let h = &d.heave;
        SizingRecord {
            design: d.design.clone(),
            kind: d.kind,
            supply_pressure_bar: c.supply_pressure_pa * 1e-5,
            load_pressure_bar: c.load_pressure_pa * 1e-5,
            pump_flow_lpm: c.flow_m3_s * LPM,
            pump_power_kw: c.pump_power_w * 1e-3,
            pump_power_at_supply_pressure_kw: c.supply_power_w * 1e-3,
            valve_pressure_drop_per_edge_bar: c.valve_edge_drop_pa * 1e-5,
            valve_area_mm2: c.valve_area_m2 * 1e6,
            valve_area_gradient_mm: c.area_gradient_m * 1e3,
            valve_rated_flow_lpm: c.valve_rated_flow_m3_s * LPM,
            sized_by: c.governing.clone(),
            design_heave: HeaveRecord {
                velocity_m_s: h.velocity_m_s,
                amplitude_m: h.amplitude_m,
                acceleration_m_s2: h.acceleration_m_s2,
                from_sea: [h.from_sea.0, h.from_sea.1, h.from_sea.2],
                source: h.source.clone(),
            },
            cases: d
                .tensions
                .iter()
                .zip(&c.cases)
                .map(|(t, l)| CaseRecord {
                    case: t.case.clone(),
                    static_tension_kn: t.static_n * 1e-3,
                    dynamic_tension_kn: t.dynamic_n * 1e-3,
                    ratio: l.ratio,
                    drum_diameter_m: l.drum_diameter_m,
                    inertia_load: l.inertia,
                    load_max: l.load_max,
                    speed: l.speed,
                    displacement_l_per_rad: l.displacement_m3_per_rad.map(|x| x * 1e3),
                })
                .collect(),
            notes: c.notes.clone(),
            violations: d.violations.clone(),
            actuator,
            accumulator: c.accumulator.as_ref().map(|a| AccumulatorRecord {
                gas_model: a.gas_model,
                precharge_pressure_bar: a.precharge_pa * 1e-5,
                gas_volume_l: a.gas_volume_m3 * 1e3,
                gas_volume_mid_stroke_l: a.gas_volume_mid_m3 * 1e3,
                gas_pressure_mid_bar: a.pressure_mid_pa * 1e-5,
                gas_pressure_range_bar: [a.pressure_min_pa * 1e-5, a.pressure_max_pa * 1e-5],
                passive_bore_m: a.passive_bore_m,
                load_force_total_kn: c.cases.iter().map(|l| l.load_max).fold(0.0, f64::max) * 1e-3,
            }),
            convex: match &d.convex {
                Ok(r) => ConvexOutcome::Solved(ConvexRecord::of(r, rot)),
                Err(e) => ConvexOutcome::Infeasible(Infeasible { infeasible: e.to_string() }),
            },
            catalogue: d.snapped.as_ref().map(|sn| match sn {
                Ok(sn) => CatalogueOutcome::Chosen(CatalogueRecord {
                    convex: ConvexRecord::of(&sn.result, rot),
                    bore_m: sn.bore_m,
                    rod_m: sn.rod_m,
                    valve_rated_flow_lpm: sn.valve_rated_flow_m3_s.map(|q| q * LPM),
                    combinations_tried: sn.tried,
                    combinations_feasible: sn.feasible,
                }),
                Err(e) => CatalogueOutcome::Infeasible(Infeasible { infeasible: e.to_string() }),
            }),
            power_unit: d.hpu.as_ref().map(|h| match h {
                Ok(h) => HpuOutcome::Sized(h.clone()),
                Err(e) => HpuOutcome::Infeasible(Infeasible { infeasible: e.to_string() }),
            }),
        }
    }
}

/// `sizing.json`: one record per design.
pub fn records(sized: &[SizedDesign]) -> Vec<SizingRecord> {
    sized.iter().map(SizingRecord::of).collect()
}

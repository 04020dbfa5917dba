//! Classical static dimensioning as the report does it: the load pressure at the valve's
//! maximum-power point (3.1–3.4), the actuator from the largest load (3.5, 3.23), the flow from
//! the design speed (3.6, 3.24), the valve from the flow (3.7–3.9), and for section 7.3 the
//! accumulator or the variable motor.

use super::error::SizingError;
use super::requirements::{CaseTension, DesignHeave};
use crate::gas::GasModel;
use crate::hydraulics::accumulator::{balancing_pressure_pa, gas_volume_for_pressure_ratio, isentropic_temperature};
use crate::mechanics::Drum;
use crate::study::schema::{DesignKind, SizingSpec};
use crate::study::{Design, build};
use std::f64::consts::PI;

/// The actuator-side load of one case.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseLoad {
    pub case: String,
    /// Ratio i (5.5): cable metres per actuator metre or radian.
    pub ratio: f64,
    /// Drum diameter D_dr at this case (rotational), m.
    pub drum_diameter_m: Option<f64>,
    /// Inertia of drum, wound cable and motor (rotational), kg·m².
    pub drum_inertia_kg_m2: Option<f64>,
    /// Largest and smallest load on the actuator, N (cylinder) or N·m (motor), inertia included.
    pub load_max: f64,
    pub load_min: f64,
    /// Static load on the actuator, N or N·m.
    pub load_static: f64,
    /// The actuator's inertia load at the design acceleration, N or N·m (in `load_max` when
    /// `include_actuator_inertia`).
    pub inertia: f64,
    /// Actuator speed at the design heave velocity, m/s or rad/s.
    pub speed: f64,
    /// Displacement of a variable motor on this case, m³/rad.
    pub displacement_m3_per_rad: Option<f64>,
}

/// The accumulator of a translational design (chapter 4).
#[derive(Debug, Clone, PartialEq)]
pub struct AccumulatorSizing {
    pub gas_model: crate::gas::GasModelKind,
    /// Force the passive cylinder carries at mid stroke: the mean of the cases' static loads, N.
    pub balance_force_n: f64,
    pub passive_area_m2: f64,
    pub passive_bore_m: f64,
    /// Gas pressure at mid stroke, Pa (absolute).
    pub pressure_mid_pa: f64,
    /// Gas pressure at the stroke ends (isentropic from mid stroke), Pa.
    pub pressure_min_pa: f64,
    pub pressure_max_pa: f64,
    /// Gas volume at mid stroke, m³.
    pub gas_volume_mid_m3: f64,
    /// Gas volume with the passive cylinder at the end where the gas is largest, m³: the
    /// accumulator's gas volume.
    pub gas_volume_m3: f64,
    /// Precharge: the gas at `gas_volume_m3` and ambient temperature, Pa.
    pub precharge_pa: f64,
    /// Passive force at the stroke ends, N.
    pub passive_force_min_n: f64,
    pub passive_force_max_n: f64,
    /// What the active cylinder must push and pull, N.
    pub active_push_n: f64,
    pub active_pull_n: f64,
}

/// The classical sizing of one design.
#[derive(Debug, Clone, PartialEq)]
pub struct Classical {
    pub kind: DesignKind,
    pub supply_pressure_pa: f64,
    pub tank_pressure_pa: f64,
    /// p_L the actuator is sized at, Pa.
    pub load_pressure_pa: f64,
    pub cases: Vec<CaseLoad>,
    /// The load the actuator is sized for, N or N·m (after the accumulator's share).
    pub design_load: f64,
    /// Design actuator speed, m/s or rad/s.
    pub design_speed: f64,
    /// Piston area A_p (m²) or displacement D_m (m³/rad).
    pub capacity: f64,
    /// Cylinder bore, rod and stroke, m.
    pub bore_m: Option<f64>,
    pub rod_m: Option<f64>,
    pub stroke_m: Option<f64>,
    /// Q_max (3.6) or Q_m (3.24), m³/s.
    pub flow_m3_s: f64,
    /// Pressure drop per metering edge at the design point, (p_s − p_L)/2, Pa.
    pub valve_edge_drop_pa: f64,
    /// A_v (3.8), m².
    pub valve_area_m2: f64,
    /// b = A_v/x_v (3.9), m.
    pub area_gradient_m: f64,
    /// The valve's rated flow per edge at the catalogue rating drop, m³/s.
    pub valve_rated_flow_m3_s: f64,
    /// The catalogue rating drop per edge, Pa.
    pub valve_rating_drop_pa: f64,
    /// Pump power in the report's convention: the valve's maximum power p_L·Q at p_L = ⅔p_s
    /// (3.1–3.4) over the pump efficiency, W.
    pub pump_power_w: f64,
    /// p_s·Q over the pump efficiency: what a pump delivering Q_max at p_s draws, W.
    pub supply_power_w: f64,
    pub accumulator: Option<AccumulatorSizing>,
    /// Which requirement sets the actuator size.
    pub governing: String,
    /// The actuator inertia is part of the design load.
    pub inertia_included: bool,
    pub notes: Vec<String>,
}

/// Sizes `design` for `tensions` (one per case) under `heave`.
pub fn size(
    design: &Design,
    spec: &SizingSpec,
    cases: &[crate::study::Case],
    tensions: &[CaseTension],
    heave: &DesignHeave,
) -> Result<Classical, SizingError> {
    let p_s = design.supply.supply_pressure_bar * 1e5;
    let p_t = design.supply.tank_pressure_bar * 1e5;
    let p_l = spec.load_pressure_fraction * p_s; // (3.4): |p_L| ≤ ⅔ p_s
    let eta_m = spec.mechanical_efficiency;
    let eta_v = spec.volumetric_efficiency;
    let accel = heave.acceleration_m_s2;
    // the actuator's own inertia at the design acceleration, counted when asked
    let with = if spec.include_actuator_inertia { 1.0 } else { 0.0 };
    let mut notes = Vec::new();
    let (cases_out, design_load, speed, capacity, bore, rod, stroke, flow, acc, governing) = match design.head.kind {
        DesignKind::Translational => {
            let cyl = design
                .cylinder
                .as_ref()
                .ok_or(SizingError::MissingTable { kind: "translational", table: "cylinder" })?;
            let i = cyl.sheave_ratio;
            let m_t = cyl.moving_mass_kg;
            let loads: Vec<CaseLoad> = tensions
                .iter()
                .map(|t| {
                    // the piston moves 1/i of the cable: the sheave block's inertia m_t·a/i, and
                    // any upper cable half moving with the cable, i·m·a
                    let inertia = m_t * accel / i + i * t.top_moving_kg * accel;
                    CaseLoad {
                        case: t.case.clone(),
                        ratio: i,
                        drum_diameter_m: None,
                        drum_inertia_kg_m2: None,
                        load_max: i * t.max_n() + with * inertia,
                        load_min: i * t.min_n() - with * inertia,
                        load_static: i * (t.static_n + t.top_weight_n),
                        inertia,
                        speed: heave.velocity_m_s / i,
                        displacement_m3_per_rad: None,
                    }
                })
                .collect();
            let f_max = loads.iter().map(|l| l.load_max).fold(f64::NEG_INFINITY, f64::max);
            let v_p = heave.velocity_m_s / i;
            let stroke = 2.0 * heave.amplitude_m / i * (1.0 + spec.stroke_margin);
            let (area, acc, governing) = match &design.accumulator {
                None => (f_max / (p_l * eta_m), None, "largest load force (3.5)".to_string()), // (3.5)
                Some(a) => {
                    let acc = accumulator(a, spec, &loads, stroke, p_t)?;
                    let phi2 = spec.rod_ratio * spec.rod_ratio;
                    let push = acc.active_push_n.max(0.0) / (p_l * eta_m); // (3.5) on the push
                    let pull = acc.active_pull_n.max(0.0) / (p_l * eta_m * (1.0 - phi2)); // (3.5), annulus
                    let g = if push >= pull {
                        "active push: largest load less the smallest passive force (3.5)"
                    } else {
                        "active pull on the annulus: largest passive force less the smallest load (3.5)"
                    };
                    (push.max(pull), Some(acc), g.to_string())
                }
            };
            let bore = (4.0 * area / PI).sqrt();
            let flow = area * v_p / eta_v; // (3.6)
            let load = match &acc {
                Some(a) => a.active_push_n.max(a.active_pull_n),
                None => f_max,
            };
            (loads, load, v_p, area, Some(bore), Some(spec.rod_ratio * bore), Some(stroke), flow, acc, governing)
        }
        DesignKind::Rotational => {
            let ds = design.drum.as_ref().ok_or(SizingError::MissingTable { kind: "rotational", table: "drum" })?;
            let drum: Drum = build::drum(ds);
            let motor =
                design.motor.as_ref().ok_or(SizingError::MissingTable { kind: "rotational", table: "motor" })?;
            let mut loads = Vec::new();
            for (t, c) in tensions.iter().zip(cases) {
                if c.spec.depth_m > ds.cable_capacity_m {
                    return Err(SizingError::DepthBeyondDrum {
                        case: t.case.clone(),
                        depth_m: c.spec.depth_m,
                        capacity_m: ds.cable_capacity_m,
                    });
                }
                let st = drum.state(&t.statics.cable, ds.cable_capacity_m - c.spec.depth_m);
                let r = 0.5 * st.effective_diameter_m; // i = D_dr/2 (table 6)
                let j = st.inertia_kg_m2 + motor.inertia_kg_m2;
                let alpha = accel / r;
                let inertia = j * alpha + t.top_moving_kg * accel * r;
                loads.push(CaseLoad {
                    case: t.case.clone(),
                    ratio: r,
                    drum_diameter_m: Some(st.effective_diameter_m),
                    drum_inertia_kg_m2: Some(j),
                    load_max: t.max_n() * r + with * inertia,
                    load_min: t.min_n() * r - with * inertia,
                    load_static: (t.static_n + t.top_weight_n) * r,
                    inertia,
                    speed: heave.velocity_m_s / r,
                    displacement_m3_per_rad: None,
                });
            }
            let t_max = loads.iter().map(|l| l.load_max).fold(f64::NEG_INFINITY, f64::max);
            let w_max = loads.iter().map(|l| l.speed).fold(f64::NEG_INFINITY, f64::max);
            let d_m = t_max / (p_l * eta_m); // (3.23)
            let flow = if motor.variable_displacement {
                // section 7.3: each case at its own displacement, sized at the same p_L
                for l in &mut loads {
                    l.displacement_m3_per_rad = Some((l.load_max / (p_l * eta_m)).min(d_m));
                }
                loads.iter().map(|l| l.displacement_m3_per_rad.unwrap() * l.speed / eta_v).fold(0.0, f64::max) // (3.24)
            } else {
                d_m * w_max / eta_v // (3.24)
            };
            let worst_t = loads.iter().max_by(|a, b| a.load_max.total_cmp(&b.load_max)).unwrap().case.clone();
            let worst_w = loads.iter().max_by(|a, b| a.speed.total_cmp(&b.speed)).unwrap().case.clone();
            if worst_t != worst_w {
                notes.push(format!(
                    "the largest torque (case `{worst_t}`) and the highest speed (case `{worst_w}`) come from different drum states: a fixed motor is sized for both"
                ));
            }
            (loads, t_max, w_max, d_m, None, None, None, flow, None, format!("largest torque, case `{worst_t}` (3.23)"))
        }
    };
    // the valve: two metering edges share p_s − p_L (3.7)
    let rho = design.fluid.density_kg_m3;
    let dp_edge = 0.5 * (p_s - p_t - p_l);
    if dp_edge <= 0.0 {
        return Err(SizingError::NoValveDrop);
    }
    let a_v = crate::hydraulics::valve::flow_area_for_m2(flow, dp_edge, spec.discharge_coefficient, rho); // (3.8)
    let b = a_v / (spec.spool_stroke_mm * 1e-3); // (3.9)
    let rated = flow * (spec.valve_rating_pressure_drop_bar * 1e5 / dp_edge).sqrt();
    let eta_p = design.supply.pump_efficiency;
    Ok(Classical {
        kind: design.head.kind,
        supply_pressure_pa: p_s,
        tank_pressure_pa: p_t,
        load_pressure_pa: p_l,
        cases: cases_out,
        design_load,
        design_speed: speed,
        capacity,
        bore_m: bore,
        rod_m: rod,
        stroke_m: stroke,
        flow_m3_s: flow,
        valve_edge_drop_pa: dp_edge,
        valve_area_m2: a_v,
        area_gradient_m: b,
        valve_rated_flow_m3_s: rated,
        valve_rating_drop_pa: spec.valve_rating_pressure_drop_bar * 1e5,
        pump_power_w: 2.0 / 3.0 * p_s * flow / eta_p, // (3.1) at p_L = ⅔ p_s
        supply_power_w: p_s * flow / eta_p,
        accumulator: acc,
        governing,
        inertia_included: spec.include_actuator_inertia,
        notes,
    })
}

/// The passive cylinder and accumulator that carry the mean static load, and what is left for
/// the active cylinder over the stroke.
fn accumulator(
    a: &crate::study::schema::AccumulatorSpec,
    spec: &SizingSpec,
    loads: &[CaseLoad],
    stroke_m: f64,
    p_t: f64,
) -> Result<AccumulatorSizing, SizingError> {
    let gas = a.gas_model.model();
    let t_a = a.ambient_temperature_k;
    let (lo, hi) =
        loads.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |m, l| (m.0.min(l.load_static), m.1.max(l.load_static)));
    let balance = 0.5 * (lo + hi);
    let p_mid = spec.gas_pressure_mid_bar * 1e5;
    let area = balance / (p_mid - p_t);
    debug_assert!((balancing_pressure_pa(balance, area, p_t) - p_mid).abs() < 1e-6 * p_mid);
    let swept = area * stroke_m;
    let v_mid = gas_volume_for_pressure_ratio(&gas, swept, spec.gas_pressure_ratio, p_mid, t_a, false)?;
    let rho_mid = gas.density(t_a, p_mid)?;
    let m = rho_mid * v_mid;
    let (v_small, v_large) = (v_mid - 0.5 * swept, v_mid + 0.5 * swept);
    let p_at = |v: f64| gas.pressure_pa(isentropic_temperature(&gas, m, v_mid, t_a, v), m / v);
    let (p_max, p_min) = (p_at(v_small), p_at(v_large));
    gas.check_range(isentropic_temperature(&gas, m, v_mid, t_a, v_small), m / v_small)
        .map_err(SizingError::AccumulatorRange)?;
    let f_lo = area * (p_min - p_t);
    let f_hi = area * (p_max - p_t);
    let push = loads.iter().map(|l| l.load_max - f_lo).fold(f64::NEG_INFINITY, f64::max);
    let pull = loads.iter().map(|l| f_hi - l.load_min).fold(f64::NEG_INFINITY, f64::max);
    Ok(AccumulatorSizing {
        gas_model: a.gas_model,
        balance_force_n: balance,
        passive_area_m2: area,
        passive_bore_m: (4.0 * area / PI).sqrt(),
        pressure_mid_pa: p_mid,
        pressure_min_pa: p_min,
        pressure_max_pa: p_max,
        gas_volume_mid_m3: v_mid,
        gas_volume_m3: v_large,
        precharge_pa: gas.pressure_pa(t_a, m / v_large),
        passive_force_min_n: f_lo,
        passive_force_max_n: f_hi,
        active_push_n: push,
        active_pull_n: pull,
    })
}

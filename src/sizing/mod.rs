//! Static sizing from first principles (sections 3.1, 3.4 and 7.3): requirements from the load
//! cases and the sea, the report's classical dimensioning, a convex minimum-power sizing that
//! says which requirement drives the size, and snapping to a catalogue.

pub mod classical;
pub mod convex;
pub mod error;
pub mod gp;
pub mod hpu;
pub mod patch;
pub mod requirements;
pub mod summary;

use crate::study::schema::{DesignKind, SizingSpec};
use crate::study::{Design, Study};
use classical::Classical;
use convex::ConvexError;
use convex::{ConvexInput, ConvexResult, SupplyPressure};
pub use error::SizingError;
use requirements::{CaseTension, DesignHeave};
use std::f64::consts::PI;

/// A design snapped to catalogue sizes.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapped {
    /// Catalogue bore (m) or displacement (m³/rad).
    pub capacity: f64,
    pub bore_m: Option<f64>,
    pub rod_m: Option<f64>,
    /// Catalogue valve: rated flow per edge at the rating drop, m³/s.
    pub valve_rated_flow_m3_s: Option<f64>,
    /// The convex sizing re-solved with these sizes fixed.
    pub result: ConvexResult,
    /// Candidates tried and how many were feasible.
    pub tried: usize,
    pub feasible: usize,
}

/// Everything the sizing found for one design.
#[derive(Debug, Clone, PartialEq)]
pub struct SizedDesign {
    pub design: String,
    pub kind: DesignKind,
    pub heave: DesignHeave,
    pub tensions: Vec<CaseTension>,
    pub classical: Classical,
    /// The convex sizing, or why it has no answer.
    pub convex: Result<ConvexResult, ConvexError>,
    /// Catalogue snapping, when the study gives a catalogue; Err when no combination fits.
    pub snapped: Option<Result<Snapped, SizingError>>,
    /// Requirements that no design can meet (stroke beyond the space).
    pub violations: Vec<String>,
    /// The power unit sized both ways (`hpu_allowed_pressure_drop_bar`), or why not.
    pub hpu: Option<Result<hpu::HpuSizing, SizingError>>,
}

/// Sizes every design of the study that has a `[design.sizing]` table.
pub fn size_study(study: &Study) -> Result<Vec<SizedDesign>, SizingError> {
    let heave = requirements::design_heave(study);
    let residual = study.requirements.residual_motion_fraction;
    let tensions: Vec<CaseTension> =
        study.cases.iter().map(|c| requirements::case_tension(c, &heave, residual)).collect();
    let designs: Vec<&Design> = study.designs.iter().filter(|d| d.sizing.is_some()).collect();
    if designs.is_empty() {
        return Err(SizingError::NothingToSize);
    }
    designs.into_iter().map(|d| size_design(d, d.sizing.as_ref().unwrap(), study, &tensions, &heave)).collect()
}

fn size_design(
    d: &Design,
    spec: &SizingSpec,
    study: &Study,
    tensions: &[CaseTension],
    heave: &DesignHeave,
) -> Result<SizedDesign, SizingError> {
    let name = &d.head.name;
    let cl = classical::size(d, spec, &study.cases, tensions, heave)
        .map_err(|e| SizingError::Design { design: name.clone(), source: Box::new(e) })?;
    let mut violations = Vec::new();
    if let (Some(s), Some(max)) = (cl.stroke_m, spec.max_stroke_m)
        && s > max
    {
        violations.push(format!(
            "stroke: the heave amplitude {:.2} m needs {s:.2} m of stroke, more than the {max} m of space",
            heave.amplitude_m
        ));
    }
    let input = convex_input(d, spec, &cl);
    let convex = convex::solve(&input);
    let snapped = catalogue_present(d.head.kind, spec).then(|| snap(d, spec, &cl, &input));
    let hpu = hpu::size(study, d, spec, &cl, heave);
    Ok(SizedDesign {
        design: name.clone(),
        kind: d.head.kind,
        heave: heave.clone(),
        tensions: tensions.to_vec(),
        classical: cl,
        convex,
        snapped,
        violations,
        hpu,
    })
}

fn valve_area(q: f64, dp: f64, spec: &SizingSpec, rho: f64) -> f64 {
    crate::hydraulics::valve::flow_area_for_m2(q, dp, spec.discharge_coefficient, rho)
}

/// The convex problem of a design, from its classical requirements.
pub fn convex_input(d: &Design, spec: &SizingSpec, cl: &Classical) -> ConvexInput {
    let rotational = d.head.kind == DesignKind::Rotational;
    let rho = d.fluid.density_kg_m3;
    let capacity_range = if rotational {
        spec.displacement_range_l_per_rad.as_ref().map(|r| (r[0] * 1e-3, r[1] * 1e-3))
    } else {
        spec.bore_range_mm.as_ref().map(|r| (PI / 4.0 * (r[0] * 1e-3).powi(2), PI / 4.0 * (r[1] * 1e-3).powi(2)))
    };
    ConvexInput {
        rotational,
        load: cl.design_load,
        speed: cl.design_speed,
        mechanical_efficiency: spec.mechanical_efficiency,
        volumetric_efficiency: spec.volumetric_efficiency,
        pump_efficiency: d.supply.pump_efficiency,
        load_pressure_fraction: spec.load_pressure_fraction,
        oil_density_kg_m3: rho,
        discharge_coefficient: spec.discharge_coefficient,
        tank_pressure_pa: cl.tank_pressure_pa,
        supply: match (spec.min_supply_pressure_bar, spec.max_supply_pressure_bar) {
            (Some(lo), Some(hi)) => SupplyPressure::Range(lo * 1e5, hi * 1e5),
            _ => SupplyPressure::Fixed(cl.supply_pressure_pa),
        },
        actuator_rating_pa: spec.actuator_pressure_rating_bar.map(|b| b * 1e5),
        capacity_range,
        max_valve_area_m2: spec
            .max_valve_flow_lpm
            .map(|q| valve_area(q / 60e3, spec.valve_rating_pressure_drop_bar * 1e5, spec, rho)),
        max_pump_flow_m3_s: spec.max_pump_flow_lpm.map(|q| q / 60e3),
        fixed_capacity: None,
    }
}

fn catalogue_present(kind: DesignKind, spec: &SizingSpec) -> bool {
    match kind {
        DesignKind::Translational => spec.catalogue_bores_mm.is_some(),
        DesignKind::Rotational => spec.catalogue_displacements_l_per_rad.is_some(),
    }
}

/// Catalogue values around `x`: the two below and the two above.
fn around(list: &[f64], x: f64) -> Vec<f64> {
    let k = list.partition_point(|v| *v < x);
    list[k.saturating_sub(2)..(k + 2).min(list.len())].to_vec()
}

/// Mixed-discrete search around the continuous optimum: every combination of the catalogue
/// sizes next to it, each re-solved with the sizes fixed; the least power wins.
fn snap(d: &Design, spec: &SizingSpec, cl: &Classical, base: &ConvexInput) -> Result<Snapped, SizingError> {
    let rotational = d.head.kind == DesignKind::Rotational;
    let rho = d.fluid.density_kg_m3;
    let cont = convex::solve(base).map(|r| r.capacity).unwrap_or(cl.capacity);
    let caps: Vec<f64> = if rotational {
        let list: Vec<f64> =
            spec.catalogue_displacements_l_per_rad.as_ref().unwrap().iter().map(|v| v * 1e-3).collect();
        around(&list, cont)
    } else {
        let bores: Vec<f64> = spec.catalogue_bores_mm.as_ref().unwrap().iter().map(|v| v * 1e-3).collect();
        around(&bores, (4.0 * cont / PI).sqrt()).into_iter().map(|b| PI / 4.0 * b * b).collect()
    };
    let valves: Vec<Option<f64>> = match &spec.catalogue_valve_flows_lpm {
        None => vec![None],
        Some(list) => {
            let list: Vec<f64> = list.iter().map(|q| q / 60e3).collect();
            let need = cl.flow_m3_s * (spec.valve_rating_pressure_drop_bar * 1e5 / cl.valve_edge_drop_pa).sqrt();
            around(&list, need).into_iter().map(Some).collect()
        }
    };
    let mut best: Option<(f64, f64, Option<f64>, ConvexResult)> = None;
    let (mut tried, mut feasible) = (0, 0);
    for &c in &caps {
        for &v in &valves {
            tried += 1;
            let mut inp = base.clone();
            inp.fixed_capacity = Some(c);
            inp.capacity_range = None;
            if let Some(q) = v {
                inp.max_valve_area_m2 = Some(valve_area(q, spec.valve_rating_pressure_drop_bar * 1e5, spec, rho));
            }
            if let Ok(r) = convex::solve(&inp) {
                feasible += 1;
                // least power; on a tie (within 0.01 %) the smaller valve
                let better = match &best {
                    None => true,
                    Some((p, ..)) => r.power_w < p * (1.0 - 1e-4),
                };
                if better {
                    best = Some((r.power_w, c, v, r));
                }
            }
        }
    }
    let (_, c, v, result) = best.ok_or(SizingError::NoCatalogueFit { tried })?;
    let (bore, rod) = if rotational {
        (None, None)
    } else {
        let b = (4.0 * c / PI).sqrt();
        let target = spec.rod_ratio * b;
        let rod = match &spec.catalogue_rods_mm {
            Some(list) => list.iter().map(|r| r * 1e-3).filter(|r| *r <= target + 1e-9).fold(None, |_, r| Some(r)),
            None => Some(target),
        };
        (Some(b), rod)
    };
    Ok(Snapped { capacity: c, bore_m: bore, rod_m: rod, valve_rated_flow_m3_s: v, result, tried, feasible })
}

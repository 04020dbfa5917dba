//! The static operating point of a design on a load case: what the case hangs on the crane tip
//! (the cable span, the load, the static tension, 2.6–2.7) and what the design's actuator then
//! holds (its ratio (5.5), its force and load pressure, the passive cylinder's share).

use super::build::operation::lowering;
use super::build::*;
use super::model::{Case, Design};
use super::schema::*;
use crate::constants::GRAVITY_M_S2;
use crate::gas::GasModel;
use crate::hydraulics::accumulator::balancing_pressure_pa;
use crate::mechanics::{Cable, CableSpan, DrumState, Load, Suspension};
use std::f64::consts::PI;

/// Static quantities of one design on one load case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    /// Cable metres per actuator unit i (5.5): the sheave ratio, or D_dr/2.
    pub ratio: f64,
    /// The cable and load as the system carries them.
    pub suspension: Suspension,
    pub drum: Option<DrumState>,
    /// Static force (N) or torque (N·m) on the active actuator (the load less the passive share).
    pub static_force: f64,
    /// Static force on the active actuator over the chamber displacement it loads (negative
    /// when the active cylinder must pull), Pa.
    pub static_load_pressure_pa: f64,
    /// Displacement of the motor on this case (variable motors), m³/rad.
    pub motor_displacement_m3_per_rad: Option<f64>,
    /// Static force the passive cylinder carries, N.
    pub passive_force_n: f64,
}

/// What a load case hangs on the crane tip, independent of the design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaseStatics {
    pub cable: Cable,
    pub span: CableSpan,
    pub load: Load,
    /// Half the paid-out cable mass (2.7, n = 2), kg.
    pub half_cable_kg: f64,
    /// Gravity less buoyancy on the cable material, m/s².
    pub cable_gravity_m_s2: f64,
    /// Static tension at the tip: submerged load plus the lower cable half, N.
    pub static_tension_n: f64,
}

/// The case's cable span, load and static tension (2.6–2.7), in the study's sea water.
pub fn case_statics(c: &Case) -> CaseStatics {
    let cab = cable(&c.cable);
    let span = cab.span(c.spec.depth_m);
    let water = c.water_density_kg_m3;
    let l = &c.load;
    let load = Load {
        mass_kg: l.mass_t * 1e3,
        displaced_volume_m3: l.mass_t * 1e3 / l.density_kg_m3,
        added_mass_kg: l.added_mass_t * 1e3,
        drag_coefficient: l.drag_coefficient,
        projected_area_m2: l.projected_area_m2,
        water_density_kg_m3: water,
    };
    let cable_gravity = GRAVITY_M_S2 * (1.0 - water / cab.material_density_kg_m3);
    let half = 0.5 * span.mass_kg; // (2.7), n = 2
    // an operation starts with the load hanging still at its start length, perhaps in the air
    // or in the splash zone: its buoyancy and added mass those of its submerged fraction, the
    // cable's weight that of its wet and dry parts
    let (load, cable_gravity) = match lowering(c) {
        Some(Ok(lw)) => {
            let f = lw.start.submerged_fraction;
            let scaled = Load {
                displaced_volume_m3: load.displaced_volume_m3 * f,
                added_mass_kg: load.added_mass_kg * f,
                ..load
            };
            (scaled, lw.instant(0.0).top_weight_n / half)
        }
        _ => (load, cable_gravity),
    };
    CaseStatics {
        cable: cab,
        span,
        load,
        half_cable_kg: half,
        cable_gravity_m_s2: cable_gravity,
        static_tension_n: load.submerged_weight_n() + half * cable_gravity,
    }
}

impl CaseStatics {
    /// The suspension the actuator carries: the lower cable half at the load (2.7), the upper
    /// half at the tip or moving with the cable.
    pub fn suspension(&self, top_moves_with_cable: bool) -> Suspension {
        let weight = self.load.submerged_weight_n() + self.half_cable_kg * self.cable_gravity_m_s2;
        Suspension {
            span: self.span,
            load: self.load,
            load_end_mass_kg: self.load.mass_kg + self.load.added_mass_kg + self.half_cable_kg,
            load_weight_n: weight,
            top_mass_kg: self.half_cable_kg,
            top_moves_with_cable,
            cable_gravity_m_s2: self.cable_gravity_m_s2,
            static_tension_n: weight,
            static_stretch_m: weight / self.span.stiffness_n_per_m,
        }
    }
}

/// The operating point; Err when the case does not fit the design (depth beyond the cable on
/// the drum, too many layers, a gas outside its model's range).
pub fn operating_point(d: &Design, c: &Case) -> Result<OperatingPoint, BuildError> {
    let statics = case_statics(c);
    let suspension = statics.suspension(c.cable.top_half_mass == TopHalfMass::MovesWithCable);
    let depth = c.spec.depth_m;
    let block_force = |ratio: f64| {
        ratio * (suspension.static_tension_n + suspension.top_mass_on_actuator() * suspension.cable_gravity_m_s2)
    };
    let p_t = d.supply.tank_pressure_bar * 1e5;
    let (ratio, drum_state, displacements, motor_displacement, passive) = match d.head.kind {
        DesignKind::Translational => {
            let spec = d.cylinder.as_ref().ok_or(BuildError::Missing("cylinder"))?;
            let cy = cylinder(spec, 0.0);
            let passive = match &d.accumulator {
                None => None,
                Some(a) => {
                    let gas = a.gas_model.model();
                    let area = PI / 4.0 * (a.passive_bore_mm * 1e-3).powi(2);
                    let f = block_force(spec.sheave_ratio);
                    let p_mid = a.gas_pressure_mid_bar.map_or(balancing_pressure_pa(f, area, p_t), |b| b * 1e5);
                    let rho = gas.density(a.ambient_temperature_k, p_mid)?;
                    gas.check_range(a.ambient_temperature_k, rho).map_err(BuildError::AccumulatorRange)?;
                    Some((area, p_mid))
                }
            };
            (spec.sheave_ratio, None, (cy.area_piston_m2, cy.area_rod_side_m2), None, passive)
        }
        DesignKind::Rotational => {
            let ds = d.drum.as_ref().ok_or(BuildError::Missing("drum"))?;
            let dr = drum(ds);
            if depth > ds.cable_capacity_m {
                return Err(BuildError::DepthBeyondDrum { depth_m: depth, capacity_m: ds.cable_capacity_m });
            }
            let full = dr.state(&statics.cable, ds.cable_capacity_m);
            if full.layers as u64 > ds.max_layers {
                return Err(BuildError::TooManyLayers {
                    capacity_m: ds.cable_capacity_m,
                    diameter_mm: c.cable.diameter_mm,
                    layers: full.layers,
                    max_layers: ds.max_layers,
                });
            }
            let st = dr.state(&statics.cable, ds.cable_capacity_m - depth);
            let ratio = 0.5 * st.effective_diameter_m;
            let m = d.motor.as_ref().ok_or(BuildError::Missing("motor"))?;
            let d_max = m.displacement_l_per_rad * 1e-3;
            // variable displacement (section 7.3): the case's own value, or the static torque at
            // the target load pressure, within the motor's range
            let d_eff = match c.spec.motor_displacement_l_per_rad {
                Some(v) => v * 1e-3,
                None if m.variable_displacement => {
                    let d_min = m.min_displacement_l_per_rad.map_or(0.25 * d_max, |v| v * 1e-3);
                    let target = m.target_load_pressure_fraction
                        * (d.supply.supply_pressure_bar - d.supply.tank_pressure_bar)
                        * 1e5;
                    (block_force(ratio) / target).clamp(d_min, d_max)
                }
                None => d_max,
            };
            if d_eff > d_max * (1.0 + 1e-12) {
                return Err(BuildError::Displacement { case_m3_per_rad: d_eff, motor_m3_per_rad: d_max });
            }
            (ratio, Some(st), (d_eff, d_eff), Some(d_eff), None)
        }
    };
    let load_force = block_force(ratio);
    let passive_force = passive.map_or(0.0, |(area, p_mid)| area * (p_mid - p_t));
    let static_force = load_force - passive_force;
    Ok(OperatingPoint {
        ratio,
        suspension,
        drum: drum_state,
        static_force,
        static_load_pressure_pa: if static_force >= 0.0 {
            static_force / displacements.0
        } else {
            static_force / displacements.1
        },
        motor_displacement_m3_per_rad: motor_displacement,
        passive_force_n: passive_force,
    })
}

//! From a case's `[case.operation]` to the [`Lowering`] a heave system follows.

use crate::mechanics::SplashBody;
use crate::operations::payout::PayoutError;
use crate::operations::{Lowering, PayoutProfile, PayoutSpec, WinchDrum};
use crate::sea::surface::SurfaceTable;
use crate::study::build::{cable, crane, drum, vessel_motion};
use crate::study::model::{Case, Design, Study};
use crate::study::schema::*;

/// The pay-out profile of case `c`'s operation, from its `depth_m`.
pub fn payout_spec(c: &Case, op: &OperationSpec) -> PayoutSpec {
    PayoutSpec {
        start_length_m: c.spec.depth_m,
        target_length_m: op.target_length_m,
        max_speed_m_s: op.max_speed_m_s,
        max_acceleration_m_s2: op.max_acceleration_m_s2,
        start_s: op.start_s,
        holds: op.hold_lengths_m.iter().copied().zip(op.hold_times_s.iter().copied()).collect(),
    }
}

/// The operation of case `c` on still water, without a drum; `None` at a fixed depth.
pub fn lowering(c: &Case) -> Option<Result<Lowering, PayoutError>> {
    let co = c.operation.as_ref()?;
    let op = &co.spec;
    Some(PayoutProfile::new(&payout_spec(c, op)).map(|profile| {
        let l = &c.load;
        let body = SplashBody {
            height_m: op.load_height_m,
            plan_area_m2: l.projected_area_m2,
            displaced_volume_m3: l.mass_t * 1e3 / l.density_kg_m3,
            added_mass_kg: l.added_mass_t * 1e3,
            drag_coefficient: l.drag_coefficient,
            slamming_coefficient: op.slamming_coefficient,
            water_density_kg_m3: c.water_density_kg_m3,
        };
        let mut lw = Lowering::new(profile, cable(&c.cable), l.mass_t * 1e3, body, co.tip_height_m);
        lw.slack_limit = op.slack_limit;
        lw
    }))
}

/// Depth below which the waves no longer reach the load: e^{kz} = 1e-3 for the peak wave number, m.
fn wave_depth_m(k_per_m: f64) -> f64 {
    if k_per_m > 0.0 { 1e-3f64.ln().abs() / k_per_m } else { 0.0 }
}

/// The operation of design `d` on case `c` of `study`: with the design's drum when the
/// actuator turns it, and the wave elevation at the load from the study's own realisation over
/// the time the load is within reach of the waves.
pub fn lowering_in_study(study: &Study, d: &Design, c: &Case) -> Option<Result<Lowering, PayoutError>> {
    let mut lw = match lowering(c)? {
        Ok(l) => l,
        Err(e) => return Some(Err(e)),
    };
    let co = c.operation.as_ref()?;
    if d.head.kind == DesignKind::Rotational
        && let Some(ds) = &d.drum
    {
        lw.drum = Some(WinchDrum { drum: drum(ds), capacity_m: ds.cable_capacity_m });
    }
    let motion = vessel_motion(study);
    if let Some(elevation) = motion.wave_elevation() {
        let tip = crane(&study.crane).tip_in_base_m();
        let dt = co.spec.surface_table_step_s;
        let duration = study.simulation.duration_s;
        // the table over the time the commanded load is above the depth the waves reach (in the
        // air too, so that the rows show the sea the load meets)
        let reach = wave_depth_m(SurfaceTable::peak_wave_number_per_m(elevation));
        let near = |t: f64| lw.quasi_static(&lw.instant(t)).top_z_m > -reach;
        let step = 1.0;
        let n = (duration / step).ceil() as usize;
        let times: Vec<f64> = (0..=n).map(|k| k as f64 * step).filter(|&t| near(t)).collect();
        if let (Some(&a), Some(&b)) = (times.first(), times.last()) {
            let window = ((a - 5.0).max(0.0), (b + 5.0).min(duration + dt));
            // on a vessel with RAOs the elevation is the wave at the crane base, travelling at
            // the vessel's heading
            let direction = study.vessel.as_ref().map_or(co.spec.wave_direction_deg, |v| v.spec.wave_heading_deg);
            lw.surface = SurfaceTable::at_point(elevation, tip.x, tip.y, direction.to_radians(), window, dt);
        }
    }
    Some(Ok(lw))
}

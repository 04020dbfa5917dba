//! Rules of a case's `[case.operation]` against the run, the designs and the sea, checked
//! before any work.

use crate::operations::PayoutProfile;
use crate::operations::payout::PayoutError;
use crate::study::model::{Case, Design};
use crate::study::params::KeyError;
use crate::study::params::number;
use crate::study::schema::*;

/// The operation of case `ci` (`c`): its holds, its profile within the run, its target within
/// every drum's cable, and a sea that knows the waves where the load crosses them.
pub fn check_operation(
    ci: usize,
    c: &Case,
    designs: &[Design],
    sim: &Simulation,
    sea: Option<&Sea>,
    errs: &mut Vec<KeyError>,
) {
    let Some(co) = &c.operation else { return };
    let p = format!("case[{ci}]({}).operation", c.spec.name);
    let op = &co.spec;
    if op.hold_lengths_m.len() != op.hold_times_s.len() {
        errs.push(KeyError::new(
            format!("{p}.hold_times_s"),
            format!(
                "{} hold times for {} hold lengths: give one time per hold",
                op.hold_times_s.len(),
                op.hold_lengths_m.len()
            ),
        ));
        return;
    }
    // a lowering or hoisting that does not move the cable is a held case
    if op.target_length_m == c.spec.depth_m && op.hold_lengths_m.is_empty() {
        errs.push(KeyError::value(
            format!("{p}.target_length_m"),
            format!(
                "{} m is the start (depth_m): the operation would pay out nothing; for a load held at its depth leave out [case.operation]",
                op.target_length_m
            ),
        ));
        return;
    }
    if c.cable.top_half_mass == TopHalfMass::MovesWithCable {
        errs.push(KeyError::new(
            format!("case[{ci}]({}).cable.top_half_mass", c.spec.name),
            "an operation keeps the upper cable half at the crane tip (`crane-tip`); `moves-with-cable` is not modelled with a changing length",
        ));
    }
    let profile = match PayoutProfile::new(&crate::study::build::operation::payout_spec(c, op)) {
        Ok(p) => p,
        Err(e) => {
            let key = match e {
                PayoutError::HoldOutside { .. } | PayoutError::HoldTime { .. } => "hold_lengths_m",
                PayoutError::Acceleration(_) => "max_acceleration_m_s2",
                PayoutError::Start(_) => "start_s",
                PayoutError::Speed(_) => "max_speed_m_s",
            };
            errs.push(KeyError::new(format!("{p}.{key}"), e.to_string()));
            return;
        }
    };
    if profile.end_s > sim.duration_s {
        errs.push(KeyError::new(
            format!("{p}.target_length_m"),
            format!(
                "the pay-out from {} m (depth_m) cannot reach {} m within the run: at {} m/s and {} m/s² it arrives at {} s, after simulation.duration_s = {} s; lengthen the run to at least {} s, raise max_speed_m_s or max_acceleration_m_s2, or shorten the holds",
                number(c.spec.depth_m),
                number(op.target_length_m),
                number(op.max_speed_m_s),
                number(op.max_acceleration_m_s2),
                number((profile.end_s * 10.0).round() / 10.0),
                number(sim.duration_s),
                number(profile.end_s.ceil())
            ),
        ));
    }
    for d in designs.iter().filter(|d| d.head.kind == DesignKind::Rotational) {
        if let Some(ds) = &d.drum
            && op.target_length_m > ds.cable_capacity_m
        {
            errs.push(KeyError::new(
                format!("{p}.target_length_m"),
                format!(
                    "{} m is beyond the {} m of cable on the drum of design `{}` (design.drum.cable_capacity_m)",
                    op.target_length_m, ds.cable_capacity_m, d.head.name
                ),
            ));
        }
    }
    if let Some(sea) = sea
        && sea.kind == SeaKind::MruFile
        && let Some(Ok(lw)) = crate::study::build::operation::lowering(c)
    {
        // the load's top at the start and at the end against the mean water level
        let top = |t: f64| lw.quasi_static(&lw.instant(t)).top_z_m;
        let (a, b) = (top(0.0), top(profile.end_s));
        let touches = |z: f64| z > -lw.body.height_m - 10.0;
        if touches(a) || touches(b) {
            errs.push(KeyError::new(
                &p,
                "the load comes within 10 m of the surface, but an `mru-file` sea has no wave elevation at the load: use a spectral or regular sea (or keep the operation deeper)",
            ));
        }
    }
}

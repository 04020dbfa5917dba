//! Unstable designs and numerics are reported with a reason, never a panic or a silent NaN.

mod common;
use common::Edit;

#[test]
fn a_diverging_integration_is_reported_as_unstable() {
    // RK4 at 10 ms is outside its stability region for a 100 Hz spool (|λ|h ≈ 6 > 2.8)
    let text = std::fs::read_to_string(common::root().join("studies/tms_rotational.toml"))
        .unwrap()
        .edit("integrator = \"dormand-prince\"", "integrator = \"rk4\"")
        .edit("step_s = 1e-4", "step_s = 1e-2")
        .edit("spool_natural_frequency_hz = 30.0", "spool_natural_frequency_hz = 100.0");
    let s = common::study("diverge.toml", &text);
    let r = common::run_design(&s, "pd-ff-tension", "3000m-30t");
    assert!(!r.stable);
    let reason = r.reason.clone().unwrap();
    use heavecomp::system::Divergence as D;
    assert!(
        matches!(
            reason,
            D::NonFinite { .. } | D::RunawayPressure { .. } | D::NegativePressure { .. } | D::LoadExcursion { .. }
        ),
        "{reason}"
    );
    assert!(!r.summary.stable);
    assert_eq!(r.summary.reason.as_deref(), Some(reason.to_string().as_str()));
    assert!(r.summary.simulated_s < 300.0);
    assert!(r.rows.to_vec().unwrap().iter().all(|v| v.is_finite()), "no NaN reaches the outputs");
}

#[test]
fn a_limit_cycle_is_flagged() {
    // (5.9) with the 1 t piston on a 100 m cable: the tension loop saturates the valve
    let text = std::fs::read_to_string(common::root().join("studies/compare_table6.toml"))
        .unwrap()
        .edit("tension_gain = 0.2", "tension_gain = 1.0")
        .edit("duration_s = 300.0", "duration_s = 60.0");
    let s = common::study("cycle.toml", &text);
    let r = common::run_design(&s, "cylinder", "lc2-100m");
    let w = &common::heave(&r).warnings;
    assert!(w.iter().any(|x| x.contains("saturated")), "{w:?}");
    // the same design with the study's gain has no warning
    let good = common::run_design(
        &common::study("good.toml", &text.edit("tension_gain = 1.0", "tension_gain = 0.2")),
        "cylinder",
        "lc2-100m",
    );
    assert!(common::heave(&good).warnings.is_empty());
}

#[test]
fn end_stops_are_hit_counted_and_survived() {
    // a 0.6 m stroke gives ±0.6 m of cable: the 1.5 m sea drives the piston into its stops
    let text = std::fs::read_to_string(common::root().join("studies/compare_table6.toml"))
        .unwrap()
        .edit("stroke_m = 3.0", "stroke_m = 0.6")
        .edit("duration_s = 300.0", "duration_s = 120.0");
    let s = common::study("stops.toml", &text);
    let r = common::run_design(&s, "cylinder", "lc1-3000m");
    assert!(r.stable, "{:?}", r.reason);
    let hits = common::heave(&r).end_stop.hits;
    assert!(hits > 0);
    let w = &common::heave(&r).warnings;
    assert!(w.iter().any(|x| x.contains("end stops")), "{w:?}");
    // the piston stays within 2 cm of its stroke (1 MN on the 100 MN/m stops), and the energy
    // still closes
    let heavecomp::system::summary::Travel::Stroke { piston_position_m: pos, .. } = common::heave(&r).travel else {
        panic!("a cylinder")
    };
    assert!(pos.min > -0.02 && pos.max < 0.62);
    assert!(r.energy.end_stop_j > 0.0);
    assert!(r.energy.closure_error_fraction() < common::MAX_CLOSURE);
    // and the load error grows: the stops cut the compensation
    assert!(common::heave(&r).load_error_m.max - common::heave(&r).load_error_m.min > 0.1);
}

//! Unstable designs and numerics are reported with a reason, never a panic or a silent NaN.

mod common;

#[test]
fn a_diverging_integration_is_reported_as_unstable() {
    // RK4 at 10 ms is outside its stability region for a 100 Hz spool (|λ|h ≈ 6 > 2.8)
    let text = std::fs::read_to_string(common::root().join("studies/tms_rotational.toml"))
        .unwrap()
        .replace("integrator = \"dormand-prince\"", "integrator = \"rk4\"")
        .replace("step_s = 1e-4", "step_s = 1e-2")
        .replace("spool_natural_frequency_hz = 30.0", "spool_natural_frequency_hz = 100.0");
    let s = common::study("diverge.toml", &text);
    let r = common::run_design(&s, "pd-ff-tension", "3000m-30t");
    assert!(!r.stable);
    let reason = r.reason.clone().unwrap();
    assert!(
        ["non-finite", "runaway", "negative absolute pressure", "excursion"].iter().any(|k| reason.contains(k)),
        "{reason}"
    );
    assert_eq!(r.summary["stable"], false);
    assert_eq!(r.summary["reason"], reason.as_str());
    assert!(r.summary_f64(&["simulated_s"]) < 300.0);
    assert!(r.rows.iter().all(|v| v.is_finite()), "no NaN reaches the outputs");
}

#[test]
fn a_limit_cycle_is_flagged() {
    // (5.9) with the 1 t piston on a 100 m cable: the tension loop saturates the valve
    let text = std::fs::read_to_string(common::root().join("studies/compare_table6.toml"))
        .unwrap()
        .replace("tension_gain = 0.2", "tension_gain = 1.0")
        .replace("duration_s = 300.0", "duration_s = 60.0");
    let s = common::study("cycle.toml", &text);
    let r = common::run_design(&s, "cylinder", "lc2-100m");
    let w = r.summary["warnings"].as_array().unwrap();
    assert!(w.iter().any(|x| x.as_str().unwrap().contains("saturated")), "{w:?}");
    // the same design with the study's gain has no warning
    let good = common::run_design(
        &common::study("good.toml", &text.replace("tension_gain = 1.0", "tension_gain = 0.2")),
        "cylinder",
        "lc2-100m",
    );
    assert!(good.summary["warnings"].as_array().unwrap().is_empty());
}

#[test]
fn end_stops_are_hit_counted_and_survived() {
    // a 0.6 m stroke gives ±0.6 m of cable: the 1.5 m sea drives the piston into its stops
    let text = std::fs::read_to_string(common::root().join("studies/compare_table6.toml"))
        .unwrap()
        .replace("stroke_m = 3.0", "stroke_m = 0.6")
        .replace("duration_s = 300.0", "duration_s = 120.0");
    let s = common::study("stops.toml", &text);
    let r = common::run_design(&s, "cylinder", "lc1-3000m");
    assert!(r.stable, "{:?}", r.reason);
    let hits = r.summary["end_stop"]["hits"].as_u64().unwrap();
    assert!(hits > 0);
    let w = r.summary["warnings"].as_array().unwrap();
    assert!(w.iter().any(|x| x.as_str().unwrap().contains("end stops")), "{w:?}");
    // the piston stays within 2 cm of its stroke (1 MN on the 100 MN/m stops), and the energy
    // still closes
    let pos = &r.summary["piston_position_m"];
    assert!(pos["min"].as_f64().unwrap() > -0.02 && pos["max"].as_f64().unwrap() < 0.62);
    assert!(r.energy.end_stop_j > 0.0);
    assert!(r.energy.closure_error_fraction() < 0.01);
    // and the load error grows: the stops cut the compensation
    assert!(r.summary_f64(&["load_error_m", "max"]) - r.summary_f64(&["load_error_m", "min"]) > 0.1);
}

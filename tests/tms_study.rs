//! The shipped TMS study (chapter 6) and the table 6 comparison (chapter 7): errors against the
//! report, stability, energy bookkeeping and step-size convergence.

mod common;

fn p2p(r: &heavecomp::system::RunResult) -> f64 {
    r.summary_f64(&["load_error_m", "max"]) - r.summary_f64(&["load_error_m", "min"])
}

#[test]
fn tms_three_controllers_against_the_report() {
    let s = common::shipped("tms_rotational.toml");
    let case = "3000m-30t";
    let pd = common::run_design(&s, "pd", case);
    let ff = common::run_design(&s, "pd-ff", case);
    let full = common::run_design(&s, "pd-ff-tension", case);
    for (n, r) in [("pd", &pd), ("pd-ff", &ff), ("pd-ff-tension", &full)] {
        assert!(r.stable, "{n}: {:?}", r.reason);
        let closure = r.energy.closure_error_fraction();
        eprintln!(
            "{n}: load {:+.3}/{:+.3} m, tip {:+.3}/{:+.3} m, pump {:.2} kWh, closure {:.2e}",
            r.summary_f64(&["load_error_m", "max"]),
            r.summary_f64(&["load_error_m", "min"]),
            r.summary_f64(&["tip_error_m", "max"]),
            r.summary_f64(&["tip_error_m", "min"]),
            r.summary_f64(&["pump_energy_kwh"]),
            closure
        );
        assert!(closure < 0.01, "{n}: energy closes to {closure}");
    }
    // PD only: the report's figure 24 has +0.40 / −0.20 m; "of the same order"
    let (hi, lo) = (pd.summary_f64(&["load_error_m", "max"]), pd.summary_f64(&["load_error_m", "min"]));
    assert!((0.15..=0.9).contains(&hi) && (-0.9..=-0.08).contains(&lo), "PD-only load error {hi}/{lo}");
    // feedforward + tension cuts the peak-to-peak load error by at least 60 % (report: ~75 %)
    let cut = 1.0 - p2p(&full) / p2p(&pd);
    assert!(cut >= 0.6, "reduction {cut}");
    // and feedforward alone already cuts the tip error (figure 27: ±0.03 m)
    assert!(ff.summary_f64(&["tip_error_m", "rms"]) < 0.2 * pd.summary_f64(&["tip_error_m", "rms"]));
}

#[test]
fn table6_designs_are_stable_and_close_their_energy() {
    let s = common::shipped("compare_table6.toml");
    for d in ["cylinder", "motor"] {
        for c in ["lc1-3000m", "lc2-100m"] {
            let r = common::run_design(&s, d, c);
            assert!(r.stable, "{d}/{c}: {:?}", r.reason);
            assert!(r.energy.closure_error_fraction() < 0.01);
            assert_eq!(r.summary["warnings"].as_array().unwrap().len(), 0, "{d}/{c}: {:?}", r.summary["warnings"]);
        }
    }
}

fn rk4(text: &str, step: &str) -> String {
    text.replace("integrator = \"dormand-prince\"", "integrator = \"rk4\"")
        .replace("step_s = 1e-4", &format!("step_s = {step}"))
        .replace("duration_s = 300.0", "duration_s = 120.0")
}

#[test]
fn halving_the_step_changes_the_load_error_rms_by_less_than_one_percent() {
    for (file, design, case) in [
        ("tms_rotational.toml", "pd", "3000m-30t"),
        ("tms_rotational.toml", "pd-ff-tension", "3000m-30t"),
        ("compare_table6.toml", "cylinder", "lc2-100m"),
        ("compare_table6.toml", "motor", "lc2-100m"),
    ] {
        let text = std::fs::read_to_string(common::root().join("studies").join(file)).unwrap();
        let coarse = common::study(file, &rk4(&text, "1e-4"));
        let fine = common::study(file, &rk4(&text, "5e-5"));
        assert_eq!(fine.simulation.step_s, 5e-5);
        assert_eq!(fine.simulation.integrator, heavecomp::study::schema::IntegratorKind::Rk4);
        let a = common::run_design(&coarse, design, case).summary_f64(&["load_error_m", "rms"]);
        let b = common::run_design(&fine, design, case).summary_f64(&["load_error_m", "rms"]);
        let change = (a - b).abs() / b;
        eprintln!(
            "{file} {design}/{case}: load-error RMS {a:.6} m at 1e-4 s, {b:.6} m at 5e-5 s: {:.4} %",
            100.0 * change
        );
        assert!(change < 0.01, "{design}/{case}: {change}");
    }
}

#[test]
fn energy_closes_with_the_upper_cable_half_moving_with_the_cable() {
    // the literal two-lump kinematics: the actuator carries the upper half's weight and inertia
    let text = std::fs::read_to_string(common::root().join("studies/tms_rotational.toml")).unwrap();
    let text = text
        .replace("damping_ratio = 0.1", "damping_ratio = 0.1\ntop_half_mass = \"moves-with-cable\"")
        .replace("duration_s = 300.0", "duration_s = 100.0");
    let s = common::study("moves.toml", &text);
    for d in ["pd", "pd-ff-tension"] {
        let r = common::run_design(&s, d, "3000m-30t");
        assert!(r.stable);
        let e = r.energy;
        assert!(e.closure_error_fraction() < 0.01, "{d}: {}", e.closure_error_fraction());
        // the vessel does work on the upper half: a real entry, not a rounding residue
        assert!(e.vessel_work_j.abs() > 1e3);
    }
}

#[test]
fn adaptive_integrator_matches_rk4_and_converges() {
    for (file, design, case) in [
        ("tms_rotational.toml", "pd", "3000m-30t"),
        ("tms_rotational.toml", "pd-ff-tension", "3000m-30t"),
        ("compare_table6.toml", "cylinder", "lc1-3000m"),
        ("compare_table6.toml", "motor", "lc2-100m"),
    ] {
        let text = std::fs::read_to_string(common::root().join("studies").join(file))
            .unwrap()
            .replace("duration_s = 300.0", "duration_s = 120.0");
        assert!(text.contains("integrator = \"dormand-prince\""));
        let reference = common::run_design(&common::study(file, &rk4(&text, "1e-4")), design, case);
        let dp = common::run_design(&common::study(file, &text), design, case);
        let tight = common::run_design(
            &common::study(file, &text.replace("relative_tolerance = 1e-6", "relative_tolerance = 1e-7")),
            design,
            case,
        );
        let rms = |r: &heavecomp::system::RunResult| r.summary_f64(&["load_error_m", "rms"]);
        let (a, b, c) = (rms(&reference), rms(&dp), rms(&tight));
        eprintln!(
            "{design}/{case}: load-error RMS rk4 1e-4 {a:.6} m, dopri 1e-6 {b:.6} m ({} steps), dopri 1e-7 {c:.6} m",
            dp.steps
        );
        assert!((a - b).abs() / a < 0.01, "{design}/{case}: {a} vs {b}");
        assert!((c - b).abs() / c < 0.01);
        let e = |r: &heavecomp::system::RunResult| r.summary_f64(&["pump_energy_kwh"]);
        assert!((e(&reference) - e(&dp)).abs() / e(&reference) < 0.01);
        assert!(dp.steps * 10 < reference.steps, "adaptive took {} steps", dp.steps);
        assert!(dp.energy.closure_error_fraction() < 0.01);
    }
}

//! The shipped TMS study (chapter 6) and the table 6 comparison (chapter 7): errors against the
//! report, stability, energy bookkeeping and step-size convergence.

mod common;
use common::Edit;

fn p2p(r: &heavecomp::system::RunResult) -> f64 {
    common::heave(r).load_error_m.max - common::heave(r).load_error_m.min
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
            common::heave(r).load_error_m.max,
            common::heave(r).load_error_m.min,
            common::heave(r).tip_error_m.max,
            common::heave(r).tip_error_m.min,
            r.summary.pump_energy_kwh,
            closure
        );
        assert!(closure < 0.01, "{n}: energy closes to {closure}");
    }
    // PD only: the report's figure 24 has +0.40 / −0.20 m; "of the same order"
    let (hi, lo) = (common::heave(&pd).load_error_m.max, common::heave(&pd).load_error_m.min);
    assert!((0.15..=0.9).contains(&hi) && (-0.9..=-0.08).contains(&lo), "PD-only load error {hi}/{lo}");
    // feedforward + tension cuts the peak-to-peak load error by at least 60 % (report: ~75 %)
    let cut = 1.0 - p2p(&full) / p2p(&pd);
    assert!(cut >= 0.6, "reduction {cut}");
    // and feedforward alone already cuts the tip error (figure 27: ±0.03 m)
    assert!(common::heave(&ff).tip_error_m.rms < 0.2 * common::heave(&pd).tip_error_m.rms);
}

#[test]
fn table6_designs_are_stable_and_close_their_energy() {
    let s = common::shipped("compare_table6.toml");
    for d in ["cylinder", "motor"] {
        for c in ["lc1-3000m", "lc2-100m"] {
            let r = common::run_design(&s, d, c);
            assert!(r.stable, "{d}/{c}: {:?}", r.reason);
            assert!(r.energy.closure_error_fraction() < common::MAX_CLOSURE);
            assert!(common::heave(&r).warnings.is_empty(), "{d}/{c}: {:?}", common::heave(&r).warnings);
        }
    }
}

/// The study text shortened to 120 s.
fn short(file: &str) -> String {
    std::fs::read_to_string(common::root().join("studies").join(file))
        .unwrap()
        .edit("duration_s = 300.0", "duration_s = 120.0")
}

/// The study text with RK4 at `step`.
fn rk4(text: &str, step: &str) -> String {
    text.edit("integrator = \"dormand-prince\"", "integrator = \"rk4\"")
        .edit("step_s = 1e-4", &format!("step_s = {step}"))
}

#[test]
fn halving_the_step_changes_the_load_error_rms_by_less_than_five_parts_per_million() {
    for (file, design, case) in [
        ("tms_rotational.toml", "pd", "3000m-30t"),
        ("tms_rotational.toml", "pd-ff-tension", "3000m-30t"),
        ("compare_table6.toml", "cylinder", "lc2-100m"),
        ("compare_table6.toml", "motor", "lc2-100m"),
    ] {
        let text = short(file);
        let coarse = common::study(file, &rk4(&text, "1e-4"));
        let fine = common::study(file, &rk4(&text, "5e-5"));
        assert_eq!(fine.simulation.step_s, 5e-5);
        assert_eq!(fine.simulation.integrator, heavecomp::study::schema::IntegratorKind::Rk4);
        let a = common::heave(&common::run_design(&coarse, design, case)).load_error_m.rms;
        let b = common::heave(&common::run_design(&fine, design, case)).load_error_m.rms;
        let change = (a - b).abs() / b;
        eprintln!("{file} {design}/{case}: load-error RMS {a:.6} m at 1e-4 s, {b:.6} m at 5e-5 s: {change:.2e}");
        // measured: at most 8.8e-7 (the motor on the 100 m case)
        assert!(change < 5e-6, "{design}/{case}: {change}");
    }
}

#[test]
fn energy_closes_with_the_upper_cable_half_moving_with_the_cable() {
    // the literal two-lump kinematics: the actuator carries the upper half's weight and inertia
    let text = std::fs::read_to_string(common::root().join("studies/tms_rotational.toml")).unwrap();
    let text = text
        .edit("damping_ratio = 0.1", "damping_ratio = 0.1\ntop_half_mass = \"moves-with-cable\"")
        .edit("duration_s = 300.0", "duration_s = 100.0");
    let s = common::study("moves.toml", &text);
    for d in ["pd", "pd-ff-tension"] {
        let r = common::run_design(&s, d, "3000m-30t");
        assert!(r.stable);
        let e = r.energy;
        assert!(e.closure_error_fraction() < common::MAX_CLOSURE, "{d}: {}", e.closure_error_fraction());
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
        let text = short(file);
        let reference = common::run_design(&common::study(file, &rk4(&text, "1e-4")), design, case);
        let dp = common::run_design(&common::study(file, &text), design, case);
        let tight = common::run_design(
            &common::study(file, &text.edit("relative_tolerance = 1e-6", "relative_tolerance = 1e-7")),
            design,
            case,
        );
        let rms = |r: &heavecomp::system::RunResult| common::heave(r).load_error_m.rms;
        let (a, b, c) = (rms(&reference), rms(&dp), rms(&tight));
        let e = |r: &heavecomp::system::RunResult| r.summary.pump_energy_kwh;
        eprintln!(
            "{design}/{case}: load-error RMS rk4 1e-4 {a:.6} m, dopri 1e-6 {b:.6} m ({} steps), dopri 1e-7 {c:.6} m: {:.2e} / {:.2e}; energy {:.2e}",
            dp.steps,
            (a - b).abs() / a,
            (c - b).abs() / c,
            (e(&reference) - e(&dp)).abs() / e(&reference)
        );
        // measured: up to 8.7e-5 against RK4 and 4.5e-6 from rtol 1e-6 to 1e-7; energy 1.1e-7
        assert!((a - b).abs() / a < 3e-4, "{design}/{case}: {a} vs {b}");
        assert!((c - b).abs() / c < 2e-5, "{design}/{case}: {c} vs {b}");
        assert!((e(&reference) - e(&dp)).abs() / e(&reference) < 5e-7);
        assert!(dp.steps * 10 < reference.steps, "adaptive took {} steps", dp.steps);
        assert!(dp.energy.closure_error_fraction() < common::MAX_CLOSURE);
    }
}

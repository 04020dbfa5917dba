//! The phase-corrected MRU heave: its gain and phase on regular heave against its own transfer
//! function (the heave filter's high-pass times the all-pass correction), and its heave error
//! and the TMS load error on the shipped sea against the raw filter's.

mod common;

use heavecomp::sensors::phase_correction::PhaseCorrection;
use heavecomp::sensors::{HeaveFilter, Mru, MruSpec};
use heavecomp::study::Study;
use heavecomp::study::assemble;
use heavecomp::study::build;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

/// Gain and phase (rad) of the corrected heave on z = sin ωt, fitted by least squares over ten
/// periods after 2500 s of settling, sampled every `h`.
fn measured(f: &mut HeaveFilter, c: &mut PhaseCorrection, period_s: f64, h: f64) -> (f64, f64) {
    let w = 2.0 * PI / period_s;
    let (n_settle, n_fit) = ((2500.0 / h).round() as usize, ((10.0 * period_s) / h).round() as usize);
    let (mut ss, mut sc, mut cc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for k in 0..n_settle + n_fit {
        let t = k as f64 * h;
        let y = c.update(f.update(-w * w * (w * t).sin()).heave_m);
        if k >= n_settle {
            let (s, co) = (w * t).sin_cos();
            ss += s * s;
            sc += s * co;
            cc += co * co;
            ys += y * s;
            yc += y * co;
        }
    }
    let det = ss * cc - sc * sc;
    let (alpha, beta) = ((ys * cc - yc * sc) / det, (yc * ss - ys * sc) / det);
    (alpha.hypot(beta), beta.atan2(alpha))
}

#[test]
fn the_corrected_heave_follows_its_transfer_function_and_is_exact_at_the_heave_period() {
    // the typical unit's 3rd-order filter at 200 s, corrected at 8 s, at 100 Hz; six periods
    let (order, corner, h, tuned) = (3, 200.0, 0.01, 8.0);
    let w0 = 2.0 * PI / tuned;
    let probe = HeaveFilter::new(order, corner, h);
    let (g0, lead0) = probe.response(w0);
    eprintln!("raw filter at {tuned} s: gain {g0:.5}, lead {:.3}°", lead0.to_degrees());
    for sections in 1..=3 {
        for period in [4.0, 6.0, 8.0, 10.0, 14.0, 20.0] {
            let (mut f, mut c) = (HeaveFilter::new(order, corner, h), PhaseCorrection::new(sections, w0, lead0, g0, h));
            let (g, ph) = measured(&mut f, &mut c, period, h);
            let w = 2.0 * PI / period;
            let (gh, phh) = probe.response(w);
            let want = nalgebra::Complex::from_polar(gh, phh) * c.discrete_response(w, h);
            let dp = (ph - want.arg() + PI).rem_euclid(2.0 * PI) - PI;
            eprintln!(
                "{sections} section(s), {period:4.1} s: gain {g:.5} (model {:.5}), phase {:+.4}° (model {:+.4}°; raw {:+.3}°)",
                want.norm(),
                ph.to_degrees(),
                want.arg().to_degrees(),
                phh.to_degrees()
            );
            // the Tustin filter against its continuous model at 100 Hz: 4e-5 and 2e-3° (tests in
            // heave_filter.rs); the correction is discrete and exact
            assert!((g / want.norm() - 1.0).abs() < 1e-4 && dp.to_degrees().abs() < 0.01, "{period} s");
            if period == tuned {
                // exact at the heave period: unit gain, no phase
                assert!((g - 1.0).abs() < 1e-4 && ph.to_degrees().abs() < 0.01, "{g} {}", ph.to_degrees());
            } else if period >= 6.0 {
                // from 6 s to 20 s the corrected phase error is smaller than the raw lead; below,
                // the all-pass's lag (growing with ω) exceeds the lead it cancels (falling as
                // 1/ω): at 4 s −6.9° against the raw +2.3° (docs/sensors.md)
                assert!(ph.abs() < phh.abs(), "{sections}, {period} s: {ph} against the raw {phh}");
            }
        }
    }
}

/// The TMS study with typical sensors (tests/sensors.rs) and `sections` of heave correction.
fn tms(sections: u32) -> Study {
    common::shipped("tms_rotational.toml")
        .edited(|d| {
            let mut t = toml::Table::new();
            t.insert("preset".into(), "typical".into());
            t.insert("mru_heave_correction_sections".into(), i64::from(sections).into());
            d.insert("sensors".into(), toml::Value::Table(t));
            for design in d["design"].as_array_mut().unwrap() {
                design["controller"].as_table_mut().unwrap().insert("cycle_time_s".into(), 0.01.into());
            }
        })
        .unwrap_or_else(|e| panic!("{e}"))
}

/// RMS of the reported crane-tip heave against the true one over the run, m (as tests/sensors.rs).
fn heave_error(s: &Study) -> f64 {
    let spec: MruSpec = assemble::sampled_loop(s, &s.designs[0], &s.cases[0]).unwrap().sensors.mru.unwrap();
    let tip = build::tip_table(s, s.simulation.duration_s);
    let mut mru = Mru::new(spec, build::crane(&s.crane).tip_in_base_m());
    mru.settle_on(tip.mru_harmonics().expect("a spectral sea"));
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let n = (s.simulation.duration_s * spec.sample_rate_hz) as usize;
    let mut e2 = 0.0;
    for k in 0..n {
        let t = k as f64 / spec.sample_rate_hz;
        mru.measure(t, &tip.mru_at(t), &mut rng);
        e2 += mru.reading(t + spec.latency_s).unwrap().heave_error_m.powi(2);
    }
    (e2 / n as f64).sqrt()
}

#[test]
fn on_the_shipped_sea_the_corrected_heave_and_the_load_error_beat_the_raw_filter() {
    let raw = tms(0);
    let err_raw = heave_error(&raw);
    let mut rows = vec![(0, err_raw, common::heave(&common::run_design(&raw, "pd-ff-tension", "3000m-30t")).clone())];
    for sections in 1..=2 {
        let s = tms(sections);
        assert_eq!(
            assemble::sampled_loop(&s, &s.designs[0], &s.cases[0]).unwrap().sensors.mru.unwrap().correction_period_s,
            8.0,
            "tuned to the sea's T_p"
        );
        rows.push((
            sections,
            heave_error(&s),
            common::heave(&common::run_design(&s, "pd-ff-tension", "3000m-30t")).clone(),
        ));
    }
    for (n, e, f) in &rows {
        eprintln!(
            "{n} section(s): MRU heave error {:.2} cm RMS; full controller load error {:+.3}/{:+.3} m, RMS {:.4} m, compensation {:.1} %",
            100.0 * e,
            f.load_error_m.max,
            f.load_error_m.min,
            f.load_error_m.rms,
            f.compensation.load_percent
        );
    }
    let (_, e0, f0) = &rows[0];
    for (n, e, f) in &rows[1..] {
        // measured: 2.34 against 3.13 cm, 23.9 against 41.3 mm
        assert!(*e < 0.8 * e0, "{n}: heave error {e} against the raw {e0}");
        assert!(
            f.load_error_m.rms < 0.65 * f0.load_error_m.rms,
            "{n}: load error {} against {}",
            f.load_error_m.rms,
            f0.load_error_m.rms
        );
    }
}

#[test]
fn a_correction_without_a_heave_filter_is_refused() {
    let text = std::fs::read_to_string(common::root().join("studies/tms_sensors.toml"))
        .unwrap()
        .replace("data/", &format!("{}/studies/data/", common::root().display()));
    let bad = common::Edit::edit(
        &text,
        "[sensors]\npreset = \"typical\"",
        "[sensors]\npreset = \"typical\"\nmru_heave_filter_order = 0\nmru_heave_correction_sections = 1",
    );
    common::refused("no_filter", &bad, &["sensors.mru_heave_correction_sections", "no heave filter"]);
    let bad = common::Edit::edit(
        &text,
        "[sensors]\npreset = \"typical\"",
        "[sensors]\npreset = \"typical\"\nmru_heave_correction_sections = 4",
    );
    common::refused("too_many", &bad, &["sensors.mru_heave_correction_sections", "0 … 3"]);
}

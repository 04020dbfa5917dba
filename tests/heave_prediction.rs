//! The short-horizon heave predictor (an AR model fitted online by RLS) on the crane tip's true
//! heave: its error against the horizon on a swell-like sea (γ 10, 10 components), the shipped
//! sea (JONSWAP γ 3.3, the report's 38 components) and a broad one (γ 1, 200 components); then
//! in the feedforward of the tuned TMS: the load and tip errors against the horizon, and the
//! predictor's keys refused where it cannot run.

mod common;

use common::{Edit, refused};
use heavecomp::sensors::predictor::HeavePredictor;
use heavecomp::study::{Study, build};

/// RMS prediction error over 1200 s after 600 s of learning, as a fraction of the heave's σ, at
/// each horizon; the crane tip's true heave on the TMS study's sea with `gamma`, `components`.
fn errors(gamma: f64, components: i64, horizons: &[f64]) -> Vec<f64> {
    let s = common::shipped("tms_rotational.toml")
        .edited(|d| {
            let sea = d["sea"].as_table_mut().unwrap();
            sea.insert("gamma".into(), gamma.into());
            sea.insert("components".into(), components.into());
            d["simulation"].as_table_mut().unwrap().insert("duration_s".into(), 1800.0.into());
            let mut t = toml::Table::new();
            t.insert("preset".into(), "typical".into());
            d.insert("sensors".into(), toml::Value::Table(t));
            for design in d["design"].as_array_mut().unwrap() {
                design["controller"].as_table_mut().unwrap().insert("cycle_time_s".into(), 0.01.into());
            }
        })
        .unwrap_or_else(|e| panic!("{e}"));
    let tip = build::tip_table(&s, 1800.0);
    let z = |t: f64| tip.mru_at(t).tip_z_m;
    let mut p = HeavePredictor::new(24, 0.25, 300.0);
    let (mut e2, mut z2, mut n) = (vec![0.0; horizons.len()], 0.0, 0);
    let mut k = 0;
    loop {
        let t = k as f64 * 0.25;
        if t + 2.0 > 1800.0 {
            break;
        }
        p.add(t, z(t));
        if t >= 600.0 {
            for (e, h) in e2.iter_mut().zip(horizons) {
                *e += (p.predict(t + h) - z(t + h)).powi(2);
            }
            z2 += z(t).powi(2);
            n += 1;
        }
        k += 1;
    }
    let sigma = (z2 / n as f64).sqrt();
    e2.iter().map(|e| (e / n as f64).sqrt() / sigma).collect()
}

#[test]
fn the_prediction_error_grows_with_the_horizon() {
    let horizons = [0.05, 0.1, 0.2, 0.5, 1.0, 2.0];
    let swell = errors(10.0, 10, &horizons);
    let shipped = errors(3.3, 38, &horizons);
    let broad = errors(1.0, 200, &horizons);
    for (i, h) in horizons.iter().enumerate() {
        eprintln!(
            "{h:4.2} s ahead: {:.4} % of σ (γ 10, 10 components), {:.4} % (γ 3.3, 38: the shipped sea), {:.4} % (γ 1, 200)",
            100.0 * swell[i],
            100.0 * shipped[i],
            100.0 * broad[i]
        );
    }
    for e in [&swell, &shipped, &broad] {
        // from 0.1 s on (below, the cubic between samples 0.25 s apart sets the error)
        assert!(e[1..].windows(2).all(|w| w[0] <= w[1]), "the error should grow with the horizon: {e:?}");
    }
    // the loop's own latency (tens of ms) is predicted to under 0.1 % of σ on every sea;
    // measured at 1 s 3.5–3.9 %, at 2 s 27–30 %: about the same on the three seas, so what
    // limits the AR(24) on samples 0.25 s apart there is its own conditioning (its roots crowd
    // round z = 1), not the width of the spectrum (docs/sensors.md)
    for e in [&swell, &shipped, &broad] {
        assert!(e[1] < 1e-3 && e[4] < 0.05 && e[5] < 0.35, "{e:?}");
    }
}

/// The controller `tune` fitted to the TMS (`reports/tms_tuned/tuned.toml`).
fn set_tuned_controller(c: &mut toml::Table) {
    for (k, v) in [
        ("kp_v_per_m", 22.326110186741783),
        ("kd_v_s_per_m", 0.0),
        ("tension_gain", 2.1105274056505907),
        ("tension_leak_time_s", 11.225165559507309),
        ("acceleration_low_pass_hz", 17.47217307075774),
        ("force_low_pass_hz", 20.239088942998514),
    ] {
        c.insert(k.into(), v.into());
    }
}

/// The TMS of `studies/tms_tuned.toml` with the controller `tune` fitted
/// (`reports/tms_tuned/tuned.toml`), a heave predictor at `horizon_s` in its feedforward, and
/// the typical sensors' noise, bias and roll/pitch error off when `clean` (their latency, rates,
/// filters and the controller's cycle stay).
fn tuned_tms(horizon_s: f64, clean: bool) -> Study {
    common::shipped("tms_tuned.toml")
        .edited(|d| {
            let tuned = d["design"].as_array_mut().unwrap()[1].as_table_mut().unwrap();
            set_tuned_controller(tuned["controller"].as_table_mut().unwrap());
            let mut p = toml::Table::new();
            p.insert("horizon_s".into(), horizon_s.into());
            tuned.insert("heave_predictor".into(), toml::Value::Table(p));
            let study = d["study"].as_table_mut().unwrap();
            study.insert("tasks".into(), toml::Value::Array(vec!["simulate".into()]));
            if clean {
                let sensors = d["sensors"].as_table_mut().unwrap();
                for k in [
                    "mru_angle_noise_deg",
                    "mru_accel_noise_ug_per_sqrt_hz",
                    "mru_accel_bias_ug",
                    "load_cell_noise_kn",
                    "encoder_resolution_mm",
                    "encoder_counts_per_rev",
                ] {
                    sensors.insert(k.into(), 0.0.into());
                }
            }
        })
        .unwrap_or_else(|e| panic!("{e}"))
}

/// Load-error and tip-error RMS (m) of the tuned TMS at each horizon.
fn errors_against_horizon(horizons: &[f64], clean: bool) -> Vec<(f64, f64)> {
    horizons
        .iter()
        .map(|&h| {
            let r = common::run_design(&tuned_tms(h, clean), "tuned", "3000m-30t");
            let f = common::heave(&r);
            (f.load_error_m.rms, f.tip_error_m.rms)
        })
        .collect()
}

#[test]
fn the_feedforward_predicted_over_the_loop_latency_lowers_the_error() {
    let horizons = [0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.07, 0.1, 0.15, 0.2, 0.3];
    let clean = errors_against_horizon(&horizons, true);
    let typical = errors_against_horizon(&horizons, false);
    for (i, h) in horizons.iter().enumerate() {
        eprintln!(
            "{h:4.2} s: clean sensors load {:.3} mm tip {:.3} mm; typical sensors load {:.3} mm tip {:.3} mm",
            1e3 * clean[i].0,
            1e3 * clean[i].1,
            1e3 * typical[i].0,
            1e3 * typical[i].1
        );
    }
    let best = |e: &[(f64, f64)], pick: fn(&(f64, f64)) -> f64| {
        let (i, _) =
            e.iter().map(pick).enumerate().fold((0, f64::INFINITY), |b, (i, x)| if x < b.1 { (i, x) } else { b });
        i
    };
    // with the noise off, the load error is least at 30 ms: the loop's latency (MRU 5 ms, a
    // reading up to one 10 ms sample old, the 10 ms hold, the 30 Hz spool's lag 2ζ/ω ≈ 8 ms),
    // and the tip error at 70 ms (the actuator's own velocity lag adds to it). Measured
    // (docs/sensors.md): load 12.155 → 12.086 mm, tip 20.657 → 19.703 mm
    let (load_best, tip_best) = (best(&clean, |e| e.0), best(&clean, |e| e.1));
    assert!((0.02..=0.04).contains(&horizons[load_best]), "clean load optimum at {} s", horizons[load_best]);
    assert!((0.05..=0.1).contains(&horizons[tip_best]), "clean tip optimum at {} s", horizons[tip_best]);
    assert!(clean[load_best].0 < clean[0].0 * (1.0 - 4e-3), "{clean:?}");
    assert!(clean[tip_best].1 < clean[0].1 * (1.0 - 0.04), "{clean:?}");
    // with the typical sensors the gain is 0.04 % (the load error is set by
    // the MRU's roll/pitch error, docs/sensors.md), at a shorter horizon: the prediction's
    // increment carries the MRU's noise
    let typical_best = best(&typical, |e| e.0);
    assert!(horizons[typical_best] <= 0.03, "typical optimum at {} s", horizons[typical_best]);
    assert!(typical[typical_best].0 < typical[0].0 && typical[typical_best].0 > typical[0].0 * 0.99, "{typical:?}");
    // a horizon far past the latency costs: at 0.3 s, 15 % or more
    for e in [&clean, &typical] {
        assert!(e[10].0 > e[0].0 * 1.15, "{e:?}");
    }
    // horizon 0 is the feedforward without a predictor, to the bit
    let without = common::shipped("tms_tuned.toml")
        .edited(|d| {
            let tuned = d["design"].as_array_mut().unwrap()[1].as_table_mut().unwrap();
            set_tuned_controller(tuned["controller"].as_table_mut().unwrap());
        })
        .unwrap();
    let r = common::run_design(&without, "tuned", "3000m-30t");
    assert_eq!(common::heave(&r).load_error_m.rms, typical[0].0);
}

/// A calm study with a digital controller and `keys` in its design's heave predictor.
fn with_predictor(keys: &str) -> String {
    std::fs::read_to_string(common::root().join("studies/tms_tuned.toml")).unwrap().edit_once(
        "[[design]]\nname = \"tuned\"\nbased_on = \"pd-ff-tension\"\n",
        &format!("[[design]]\nname = \"tuned\"\nbased_on = \"pd-ff-tension\"\n[design.heave_predictor]\n{keys}\n"),
    )
}

#[test]
fn a_predictor_that_cannot_run_is_refused() {
    let key = "design[1](tuned).heave_predictor";
    // the record it predicts from is 24 × 0.25 = 6 s
    refused("horizon_past_record", &with_predictor("horizon_s = 8.0"), &[&format!("{key}.horizon_s"), "record", "6 s"]);
    refused(
        "short_memory",
        &with_predictor("horizon_s = 0.03\nmemory_s = 10.0"),
        &[&format!("{key}.memory_s"), "4 records"],
    );
    refused(
        "uneven_samples",
        &with_predictor("horizon_s = 0.03\nsample_spacing_s = 0.255"),
        &[&format!("{key}.sample_spacing_s"), "whole number", "0.01 s"],
    );
    refused("order", &with_predictor("horizon_s = 0.03\norder = 40"), &[&format!("{key}.order")]);
    let continuous = with_predictor("horizon_s = 0.03")
        .edit("[sensors]\npreset = \"typical\"", "[sensors]\npreset = \"ideal\"")
        .edit("mru_heave_correction_sections = 1", "")
        .edit("cycle_time_s = 0.01", "cycle_time_s = 0.0");
    refused("continuous", &continuous, &[key, "cycle_time_s"]);
    let no_feedforward = with_predictor("horizon_s = 0.03").edit("feedforward = true", "feedforward = false");
    refused("no_feedforward", &no_feedforward, &[key, "feedforward"]);
}

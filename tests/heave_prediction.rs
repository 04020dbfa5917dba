//! The short-horizon heave predictor (an AR model fitted online by RLS) on the crane tip's true
//! heave: its error against the horizon on a swell-like sea (γ 10, 10 components), the shipped
//! sea (JONSWAP γ 3.3, the report's 38 components) and a broad one (γ 1, 200 components).

mod common;

use heavecomp::sensors::predictor::HeavePredictor;
use heavecomp::study::build;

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

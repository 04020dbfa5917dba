//! Real sensors and a digital controller on the TMS crane (chapter 6): the MRU meets its
//! datasheet accuracy on the shipped sea, the sampled controller converges to the continuous
//! one, each imperfection alone makes the load error grow, and results do not depend on the
//! thread count.

mod common;

use heavecomp::sensors::{Mru, MruSpec};
use heavecomp::study::Study;
use heavecomp::study::assemble::{self, AnySystem};
use heavecomp::study::build;
use heavecomp::system::RunResult;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use toml::Value;

/// The TMS study with `sensors` as its `[sensors]` table and `controller` keys set in every
/// design.
fn tms(sensors: &[(&str, Value)], controller: &[(&str, Value)], model: &[(&str, Value)]) -> Study {
    common::shipped("tms_rotational.toml")
        .edited(|d| {
            let mut t = toml::Table::new();
            for (k, v) in sensors {
                t.insert(k.to_string(), v.clone());
            }
            d.insert("sensors".into(), Value::Table(t));
            for design in d["design"].as_array_mut().expect("designs") {
                let c = design["controller"].as_table_mut().expect("a controller table");
                for (k, v) in controller {
                    c.insert(k.to_string(), v.clone());
                }
                if !model.is_empty() {
                    let mut m = toml::Table::new();
                    for (k, v) in model {
                        m.insert(k.to_string(), v.clone());
                    }
                    design.as_table_mut().unwrap().insert("controller_model".into(), Value::Table(m));
                }
            }
        })
        .unwrap_or_else(|e| panic!("{e}"))
}

fn typical() -> Vec<(&'static str, Value)> {
    vec![("preset", "typical".into())]
}

fn cycle(t: f64) -> Vec<(&'static str, Value)> {
    vec![("cycle_time_s", t.into()), ("derivative_filter_time_s", 0.0.into())]
}

/// Load-error RMS (m) of `design` on the study's case.
fn load_rms(s: &Study, design: &str) -> f64 {
    let r = common::run_design(s, design, "3000m-30t");
    assert!(r.stable, "{design}: {:?}", r.reason);
    r.summary.heave().unwrap().load_error_m.rms
}

/// RMS of the crane-tip heave the study's MRU reports against the true one, at each sample
/// instant before its latency (the unit's own accuracy), and the RMS of the true tip heave, m;
/// noise drawn from `seed`.
fn mru_heave_error(s: &Study, seed: u64) -> (f64, f64) {
    let spec: MruSpec = assemble::sampled_loop(s, &s.designs[0], &s.cases[0]).unwrap().sensors.mru.unwrap();
    let tip = build::tip_table(s, s.simulation.duration_s);
    let mut mru = Mru::new(spec, build::crane(&s.crane).tip_in_base_m());
    mru.settle_on(tip.mru_harmonics().expect("a spectral sea"));
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = (s.simulation.duration_s * spec.sample_rate_hz) as usize;
    let (mut e2, mut z2) = (0.0, 0.0);
    for k in 0..n {
        let t = k as f64 / spec.sample_rate_hz;
        let truth = tip.mru_at(t);
        mru.measure(t, &truth, &mut rng);
        let r = mru.reading(t + spec.latency_s).unwrap();
        assert!((r.time_s - t).abs() < 1e-9);
        e2 += r.heave_error_m.powi(2);
        z2 += truth.tip_z_m.powi(2);
    }
    ((e2 / n as f64).sqrt(), (z2 / n as f64).sqrt())
}

#[test]
fn the_typical_mru_meets_its_datasheet_accuracy_on_the_shipped_sea() {
    // "5 cm or 5 %, whichever is larger": the RMS of the reported crane-tip heave against the
    // true one over the 300 s JONSWAP sea of the TMS study (Hs 1.5 m, σ 0.40 m: 5 cm binds).
    // Measured: 3.13 cm on σ 0.40 m; the heave filter's phase lead in the wave band gives most of
    // it, the double-integrated accelerometer noise about 1 cm.
    let s = tms(&typical(), &cycle(0.01), &[]);
    let (err, sigma) = mru_heave_error(&s, 1);
    assert!(err <= 0.05f64.max(0.05 * sigma), "heave error {err} m RMS on σ {sigma} m");
    assert!(err > 0.02, "{err}: the filter's lead and the noise are missing");
}

#[test]
fn with_roll_pitch_and_a_lever_arm_the_mru_still_meets_its_accuracy() {
    // the unit 12 m forward and 4 m to port of the crane base, the vessel rolling 3° and
    // pitching 2° (significant amplitudes): the lever term uses the measured angles. Measured:
    // 3.57 cm on σ 0.90 m (5 % = 4.5 cm binds)
    let mut sensors = typical();
    sensors.push(("mru_lever_arm_m", Value::Array(vec![12.0.into(), 4.0.into(), (-2.0).into()])));
    let s = tms(&sensors, &cycle(0.01), &[])
        .edited(|d| {
            let sea = d["sea"].as_table_mut().unwrap();
            sea.insert("roll_significant_amplitude_deg".into(), 3.0.into());
            sea.insert("pitch_significant_amplitude_deg".into(), 2.0.into());
        })
        .unwrap();
    let (err, sigma) = mru_heave_error(&s, 2);
    assert!(err <= 0.05f64.max(0.05 * sigma), "heave error {err} m RMS on σ {sigma} m");
}

#[test]
fn the_sampled_controller_converges_to_the_continuous_one() {
    // exact sensors, plain difference quotient: the load error of the full controller differs
    // from the continuous controller's by the zero-order hold's half-cycle delay, which halves
    // with the cycle time. Measured (PD + feedforward + tension, load-error RMS, continuous
    // 0.839 mm): +0.44 mm at 10 ms, +0.22 at 5 ms, +0.09 at 2 ms, +0.043 at 1 ms.
    let cont = load_rms(&common::shipped("tms_rotational.toml"), "pd-ff-tension");
    let diff = |t: f64| load_rms(&tms(&[], &cycle(t), &[]), "pd-ff-tension") - cont;
    let (d10, d5, d1) = (diff(0.01), diff(0.005), diff(0.001));
    assert!(d10 > d5 && d5 > d1 && d1 > 0.0, "{d10} {d5} {d1}");
    assert!((d10 / d5 - 2.0).abs() < 0.25, "first order in the cycle time: {}", d10 / d5);
    assert!(d1 < 0.06 * cont, "1 ms: {d1} m against {cont} m");
}

#[test]
fn the_load_error_grows_with_mru_latency_alone() {
    // an otherwise exact MRU at 100 Hz, 10 ms controller. Measured (PD + feedforward, RMS):
    // 2.4, 8.9, 16.5, 39.6 mm at 0, 10, 20, 50 ms
    let rms: Vec<f64> = [0.0, 0.01, 0.02, 0.05]
        .iter()
        .map(|&l| {
            let s = tms(&[("mru_latency_s", l.into()), ("mru_sample_rate_hz", 100.0.into())], &cycle(0.01), &[]);
            load_rms(&s, "pd-ff")
        })
        .collect();
    assert!(rms.windows(2).all(|w| w[1] > 1.5 * w[0]), "{rms:?}");
    assert!(rms[3] > 0.03 && rms[3] < 0.05, "{rms:?}");
}

#[test]
fn the_load_error_grows_with_the_feedforward_gain_error_alone() {
    // exact sensors, 10 ms controller, the controller believing the valve 0, 5, 10 and 20 %
    // stronger than it is. Measured (PD + feedforward, RMS): 2.4, 11.1, 20.5, 37.2 mm
    let rms: Vec<f64> = [1.0, 1.05, 1.1, 1.2]
        .iter()
        .map(|&g| load_rms(&tms(&[], &cycle(0.01), &[("flow_gain_factor", g.into())]), "pd-ff"))
        .collect();
    assert!(rms.windows(2).all(|w| w[1] > 1.5 * w[0]), "{rms:?}");
    assert!(rms[1] > 0.009 && rms[1] < 0.013, "5 %: {}", rms[1]);
}

/// Every byte of a run: rows and summary.
fn bits(r: &RunResult) -> (Vec<u64>, String) {
    (r.rows.to_vec().unwrap().iter().map(|v| v.to_bits()).collect(), serde_json::to_string(&r.summary).unwrap())
}

#[test]
fn noisy_runs_are_the_same_bits_with_one_or_two_threads_and_run_to_run() {
    let s = tms(&typical(), &cycle(0.01), &[])
        .edited(|d| {
            d["simulation"]["duration_s"] = 60.0.into();
        })
        .unwrap();
    let go = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| heavecomp::runs::simulate(&s, &Default::default(), false).unwrap())
    };
    let (a, b, c) = (go(1), go(2), go(2));
    assert_eq!(a.len(), 3);
    for ((x, y), z) in a.iter().zip(&b).zip(&c) {
        assert_eq!(bits(&x.result), bits(&y.result), "{}", x.design);
        assert_eq!(bits(&y.result), bits(&z.result), "{}", x.design);
    }
    // with as-built samples too: the statistics and every sample the same bytes
    let u = s
        .edited(|d| {
            let mut t = toml::Table::new();
            t.insert("samples".into(), 3.into());
            t.insert("valve_flow_gain_percent".into(), 10.0.into());
            t.insert("mru_bias_ug".into(), 100.0.into());
            d.insert("uncertainty".into(), Value::Table(t));
        })
        .unwrap();
    let go_u = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| heavecomp::runs::simulate(&u, &Default::default(), false).unwrap())
    };
    let (x, y) = (go_u(1), go_u(2));
    for (a, b) in x.iter().zip(&y) {
        assert_eq!(a.summary_json().to_string(), b.summary_json().to_string());
        assert_eq!(a.spread.as_ref().unwrap().csv(), b.spread.as_ref().unwrap().csv());
    }
    // the designs meet the same noise: the same seed for every design on a case
    let seeds: Vec<u64> =
        s.designs.iter().map(|d| assemble::sampled_loop(&s, d, &s.cases[0]).unwrap().noise_seed).collect();
    assert!(seeds.windows(2).all(|w| w[0] == w[1]));
}

#[test]
fn ideal_sensors_with_a_continuous_controller_are_todays_model() {
    // an explicit `[sensors] preset = "ideal"` builds no digital loop and runs the very bits of
    // the study without the table
    let plain = common::shipped("tms_rotational.toml");
    let ideal = tms(&[("preset", "ideal".into())], &[], &[]);
    for d in &ideal.designs {
        assert!(assemble::sampled_loop(&ideal, d, &ideal.cases[0]).is_none());
    }
    let (a, b) = (
        common::run_design(&plain, "pd-ff-tension", "3000m-30t"),
        common::run_design(&ideal, "pd-ff-tension", "3000m-30t"),
    );
    assert_eq!(bits(&a), bits(&b));
    let sys = assemble::system(&ideal, &ideal.designs[2], &ideal.cases[0], build::tip_table(&ideal, 1.0)).unwrap();
    assert!(matches!(sys, AnySystem::Rotational(ref p) if p.sampled.is_none()));
}

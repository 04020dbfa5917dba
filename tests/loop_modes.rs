//! The whole-loop linear analysis against a linear model derived by hand, and against the
//! simulation of the nonlinear model.

mod common;
use heavecomp::analysis::modes::{LoopModes, heave_modes, modes_of};
use heavecomp::constants::GRAVITY_M_S2;
use heavecomp::study::assemble::{self, AnySystem};
use heavecomp::study::build;
use heavecomp::system::Plant;
use heavecomp::system::heave::HeaveState;
use nalgebra::DMatrix;

/// A double-rod cylinder (A₁ = A₂) with a PD loop on the crane-tip error, no feedforward or
/// tension feedback, no leakage or Coulomb friction, a zero-lap valve, a calm sea.
fn study(kp: f64, kd: f64, depth: f64) -> heavecomp::study::Study {
    study_leaking(kp, kd, depth, 0.0)
}

/// As [`study`], with internal (cross-piston) leakage in L/min/bar.
fn study_leaking(kp: f64, kd: f64, depth: f64, leakage: f64) -> heavecomp::study::Study {
    common::study(
        "hand.toml",
        &format!(
            r#"
[study]
name = "hand-derived loop"
[simulation]
duration_s = 1.0
[sea]
kind = "calm"
[cable]
diameter_mm = 34.0
axial_stiffness_mn = 51.0
linear_mass_kg_per_m = 4.0
[[case]]
name = "c"
depth_m = {depth}
[case.load]
mass_t = 30.0
[[design]]
name = "d"
kind = "translational"
[design.supply]
supply_pressure_bar = 350.0
[design.valve]
rated_flow_lpm = 1400.0
rated_pressure_drop_bar = 58.0
spool_natural_frequency_hz = 30.0
spool_damping_ratio = 0.8
[design.cylinder]
bore_mm = 250.0
rod_mm = 130.0
second_rod_mm = 130.0
stroke_m = 3.0
dead_volume_piston_l = 20.0
dead_volume_rod_l = 20.0
viscous_friction_kn_s_per_m = 20.0
internal_leakage_lpm_per_bar = {leakage}
moving_mass_kg = 1000.0
[design.controller]
kp_v_per_m = {kp}
kd_v_s_per_m = {kd}
"#
        ),
    )
}

/// The linear model of `study(kp, kd, depth)` written out from the equations (2.1–2.8, 3.2,
/// 3.10–3.12, 5.1), with states q, q̇, p₁, p₂, z, ż, x, ẋ (the spool normalised).
fn hand_model(kp: f64, kd: f64, depth: f64) -> DMatrix<f64> {
    let pi = std::f64::consts::PI;
    let (ps, pt) = (350e5, 1e5);
    let a = pi / 4.0 * (0.25f64.powi(2) - 0.13f64.powi(2));
    let (i, m_t, b_p) = (2.0, 1000.0, 20e3);
    let beta = 1400e6;
    let (v1, v2) = (20e-3 + a * 1.5, 20e-3 + a * 1.5);
    // cable and load: k = EA/L, c = 2ζ√(k m_c), M = M_l + ½ m_c (2.1–2.3, 2.7)
    let k = 51e6 / depth;
    let m_c = 4.0 * depth;
    let c = 2.0 * 0.1 * (k * m_c).sqrt();
    let m = 30e3 + 0.5 * m_c;
    // static tension: the load and the lower cable half, submerged (2.6)
    let g_cable = GRAVITY_M_S2 * (1.0 - 1025.0 / 7850.0);
    let tension = 30e3 * GRAVITY_M_S2 * (1.0 - 1025.0 / 7850.0) + 0.5 * m_c * g_cable;
    // the valve centred holding i·T (the chamber pressures of a critically centred valve)
    let cc = (a * (ps - pt) - i * tension) / (2.0 * a.powi(3));
    let (p1, p2) = (ps - a * a * cc, pt + a * a * cc);
    // flow gains per unit spool: the mean of the two sides of the spool's zero (3.2)
    let kv = 1400.0 / 6e4 / (58e5f64).sqrt();
    let kq1 = kv * ((ps - p1).sqrt() + (p1 - pt).sqrt()) / 2.0;
    let kq2 = kv * ((p2 - pt).sqrt() + (ps - p2).sqrt()) / 2.0;
    let w = 2.0 * pi * 30.0;
    let z = 0.8;
    #[rustfmt::skip]
    let rows = [
        // q      q̇                         p₁         p₂          z         ż         x                  ẋ
        [0.0,    1.0,                       0.0,       0.0,        0.0,      0.0,      0.0,               0.0],
        [-i * i * k / m_t, -(b_p + i * i * c) / m_t, a / m_t, -a / m_t, i * k / m_t, i * c / m_t, 0.0, 0.0],
        [0.0,    -beta / v1 * a,            0.0,       0.0,        0.0,      0.0,      beta / v1 * kq1,   0.0],
        [0.0,    beta / v2 * a,             0.0,       0.0,        0.0,      0.0,      -beta / v2 * kq2,  0.0],
        [0.0,    0.0,                       0.0,       0.0,        0.0,      1.0,      0.0,               0.0],
        [i * k / m, i * c / m,              0.0,       0.0,        -k / m,   -c / m,   0.0,               0.0],
        [0.0,    0.0,                       0.0,       0.0,        0.0,      0.0,      0.0,               1.0],
        [-w * w * kp * i / 10.0, -w * w * kd * i / 10.0, 0.0, 0.0, 0.0,     0.0,      -w * w,            -2.0 * z * w],
    ];
    DMatrix::from_fn(8, 8, |r, col| rows[r][col])
}

fn modes(kp: f64, kd: f64, depth: f64) -> LoopModes {
    let s = study(kp, kd, depth);
    let tip = build::tip_table(&s, 1.0);
    let AnySystem::Translational(sys) = assemble::system(&s, &s.designs[0], &s.cases[0], tip).unwrap() else {
        panic!("a cylinder")
    };
    heave_modes(&sys).unwrap()
}

#[test]
fn the_linearised_loop_has_the_modes_of_the_hand_derived_model() {
    let names: Vec<String> =
        ["q", "q_dot", "p1", "p2", "z", "z_dot", "x", "x_dot"].iter().map(|s| s.to_string()).collect();
    for (kp, kd, depth) in [(12.0, 0.3, 3000.0), (40.0, 0.0, 100.0), (8.0, 1.0, 1000.0)] {
        let ours = modes(kp, kd, depth);
        let hand = modes_of(&hand_model(kp, kd, depth), &names);
        assert_eq!(ours.modes.len(), hand.modes.len(), "{kp} {kd} {depth}");
        for (a, b) in ours.modes.iter().zip(&hand.modes) {
            eprintln!(
                "kp {kp}, kd {kd}, {depth} m: {:.5} Hz ζ {:.6} (hand {:.5} Hz ζ {:.6})",
                a.frequency_hz, a.damping_ratio, b.frequency_hz, b.damping_ratio
            );
            let wn = b.natural_frequency_rad_s;
            assert!((a.natural_frequency_rad_s - wn).abs() < 1e-6 * wn, "ω_n {} vs {wn}", a.natural_frequency_rad_s);
            assert!((a.damping_ratio - b.damping_ratio).abs() < 1e-6, "ζ {} vs {}", a.damping_ratio, b.damping_ratio);
        }
        assert_eq!(ours.stable, hand.stable);
    }
}

/// The least-damped mode's decay rate and frequency in the nonlinear simulation (a small kick
/// from the equilibrium, RK4), against the analysis, with `leakage` L/min/bar across the piston.
fn kicked(leakage: f64) -> (f64, f64, f64, f64) {
    kicked_study(&study_leaking(8.0, 1.0, 1000.0, leakage), 1e-5)
}

/// As [`kicked`] for any study of one design on one case: its digital controller's modes when
/// it has one (the sampled analysis), else the continuous ones; RK4 at `step_s`. The two fit
/// windows of eight periods lie about one decay time apart (at most 0.7 s).
fn kicked_study(s: &heavecomp::study::Study, step_s: f64) -> (f64, f64, f64, f64) {
    let tip = build::tip_table(s, 2.0);
    match assemble::system(s, &s.designs[0], &s.cases[0], tip).unwrap() {
        AnySystem::Translational(sys) => kick(s, &sys, step_s, "piston_velocity_m_s"),
        AnySystem::Rotational(sys) => kick(s, &sys, step_s, "drum_speed_rad_s"),
    }
}

fn kick<A: heavecomp::hydraulics::Actuator + Clone>(
    s: &heavecomp::study::Study,
    sys: &heavecomp::system::HeaveSystem<A>,
    step_s: f64,
    column: &str,
) -> (f64, f64, f64, f64) {
    let modes = match heavecomp::analysis::sampled_modes::sampled_heave_modes(sys).unwrap() {
        Some(m) => m,
        None => heave_modes(sys).unwrap(),
    };
    // the least-damped mode the actuator leads (under a digital controller the cable–load mode
    // can be lighter still, and the actuator hardly moves in it)
    let mode = modes.modes.iter().find(|m| m.dominant_states[0].state == "actuator.q_dot").unwrap().clone();
    let period = 1.0 / mode.frequency_hz;
    let (t0, width) = (0.1, 8.0 * period);
    let gap = (1.0 / mode.real_per_s.abs()).clamp(width, 0.7);
    let mut settings = build::run_settings(s, t0 + gap + width + 0.05);
    settings.integrator = heavecomp::system::Integrator::Rk4;
    settings.step_s = step_s;
    settings.output_interval_s = 1e-4;
    let y0 =
        heavecomp::analysis::modes::equilibrium(&sys.with_still_tip().continuous(), 0.0, &sys.initial_state()).unwrap();
    let mut st = HeaveState::read(&y0);
    // a fast-decaying mode of a sampled loop needs a larger kick to stay above the rounding of
    // the late window (still microscopic: a micrometre per second)
    st.actuator.q_dot = if sys.sampled.is_some() { 1e-6 } else { 1e-8 };
    let mut y = y0;
    st.write(&mut y);
    let r = heavecomp::system::run_from(sys, &settings, y);
    let (mut t, mut v) = (r.column("time_s"), r.column(column));
    // a sampled loop's response between its instants holds images of each mode at ω ± 2πk/T
    // (the held command's steps), which a fit window leaks; at the instants they all alias onto
    // ω, and the response is the map's μᵏ exactly
    if let Some(lp) = &sys.sampled {
        let cycle = lp.timing.cycle_s;
        let on: Vec<usize> = (0..t.len()).filter(|&i| ((t[i] / cycle) - (t[i] / cycle).round()).abs() < 1e-6).collect();
        t = on.iter().map(|&i| t[i]).collect();
        v = on.iter().map(|&i| v[i]).collect();
    }
    let sampled = sys.sampled.is_some();
    let fit = |a: f64, b: f64| {
        let (i0, i1) = (t.iter().position(|&x| x >= a).unwrap(), t.iter().position(|&x| x >= b).unwrap());
        if !sampled {
            return heavecomp::analysis::frequency::harmonic(&t[i0..i1], &v[i0..i1], mode.imag_rad_s).unwrap();
        }
        // cos, sin and a quadratic that takes up the slow cable–load mode the kick also starts
        let w = mode.imag_rad_s;
        let m = DMatrix::from_fn(i1 - i0, 5, |r, c| {
            let x = t[i0 + r] - a;
            [(w * t[i0 + r]).cos(), (w * t[i0 + r]).sin(), 1.0, x, x * x][c]
        });
        let rhs = nalgebra::DVector::from_fn(i1 - i0, |r, _| v[i0 + r]);
        let c = m.svd(true, true).solve(&rhs, 1e-14).unwrap();
        (c[0], c[1])
    };
    let amp = |z: (f64, f64)| (z.0 * z.0 + z.1 * z.1).sqrt();
    let (early, late) = (fit(t0, t0 + width), fit(t0 + gap, t0 + gap + width));
    let rate = (amp(late) / amp(early)).ln() / gap;
    // a fit at the right frequency keeps its phase from one window to the next
    let dphi = (late.1.atan2(late.0) - early.1.atan2(early.0)).rem_euclid(std::f64::consts::TAU);
    let drift = dphi.min(std::f64::consts::TAU - dphi) / (gap * mode.imag_rad_s);
    eprintln!(
        "{:.4} Hz ζ {:.5}: decay {rate:.4} 1/s simulated, {:.4} 1/s linear; frequency off by {drift:.1e}",
        mode.frequency_hz, mode.damping_ratio, mode.real_per_s
    );
    (rate, mode.real_per_s, drift, mode.damping_ratio)
}

/// With leakage across the piston the valve stands open at the operating point and the kicked
/// loop rings down at the analysis's rate (measured: 0.08 %) and frequency (2e-4).
#[test]
fn a_kicked_loop_rings_down_at_the_rate_the_analysis_gives() {
    let (rate, linear, drift, _) = kicked(0.5);
    assert!((rate - linear).abs() < 0.005 * linear.abs(), "{rate} vs {linear}");
    assert!(drift < 1e-3, "{drift}");
}

/// Without any leakage the centred spool sits on the kink between its two sides' flow gains
/// (different under load) and the analysis, with their mean, is conservative: the loop rings
/// down faster than it says (measured 3.91 against 2.77 1/s).
#[test]
fn without_leakage_the_analysis_is_conservative() {
    let (rate, linear, _, zeta) = kicked(0.0);
    assert!(zeta > 0.0 && rate < linear && rate > 2.0 * linear, "{rate} vs {linear}");
}

/// The hand-derived loop with leakage under a digital controller at 10 ms: the sampled analysis
/// (the one-cycle map) gives the kicked run's decay rate and frequency; the continuous analysis,
/// which leaves out the sampling and the hold, gives a third of that decay.
#[test]
fn a_kicked_digital_loop_rings_down_at_the_rate_the_sampled_analysis_gives() {
    let continuous = kicked(0.5);
    let s = digital("cycle_time_s = 0.01\n");
    let (rate, linear, drift, zeta) = kicked_study(&s, 1e-5);
    assert!((rate - linear).abs() < 0.01 * linear.abs(), "{rate} vs {linear}");
    assert!(drift < 2e-3, "{drift}");
    assert!(zeta > 0.0);
    // the hold changes this loop's hydraulic mode beyond what the continuous law shows
    assert!(linear < 2.0 * continuous.1, "{linear} against the continuous {}", continuous.1);
}

/// The hand-derived loop with leakage with a digital controller's settings `extra`.
fn digital(extra: &str) -> heavecomp::study::Study {
    let base = study_leaking(8.0, 1.0, 1000.0, 0.5);
    // a `[sensors]` line goes before the designs, the rest into the controller
    let (sensors, controller): (Vec<&str>, Vec<&str>) = extra.lines().partition(|l| l.starts_with("load_cell"));
    let mut t =
        base.source.replace("[design.controller]\n", &format!("[design.controller]\n{}\n", controller.join("\n")));
    if !sensors.is_empty() {
        t = t.replace("[[design]]\n", &format!("[sensors]\n{}\n[[design]]\n", sensors.join("\n")));
    }
    common::study("hand_digital.toml", &t)
}

/// With the notch at the hydraulic mode two modes lie 0.2 Hz apart near 35 Hz (the notch's own
/// poles and the actuator's), which no fit window of a ringing-down run separates. Instead the
/// linearised one-cycle map is iterated from a kick and compared with the nonlinear run at the
/// controller's instants over 60 cycles: it must give the run's piston velocity to a small part
/// of its largest swing, for the plain loop, with the notch, with the computation delay, with
/// the feedforward, and with a tension loop with and without a load-cell low-pass. The kick is
/// to the piston-side pressure, which no sensor reads at once (a velocity kick would reach the
/// cable force through its damping before the first sample, where the map starts after it).
#[test]
fn the_linearised_cycle_map_follows_a_kicked_digital_run() {
    for (what, extra) in [
        ("10 ms", "cycle_time_s = 0.01\n"),
        ("10 ms, notch", "cycle_time_s = 0.01\nnotch_at_hydraulic_mode = true\n"),
        ("10 ms, delay", "cycle_time_s = 0.01\ncomputation_delay = true\n"),
        ("10 ms, feedforward", "cycle_time_s = 0.01\nfeedforward = true\n"),
        ("10 ms, tension loop", "cycle_time_s = 0.01\ntension_feedback = true\ntension_gain = 0.5\n"),
        (
            "10 ms, tension loop, force low-pass",
            "cycle_time_s = 0.01\ntension_feedback = true\ntension_gain = 0.5\nforce_low_pass_hz = 5.0\n",
        ),
        (
            "10 ms, tension loop, a 1 kHz load cell with its filter",
            "cycle_time_s = 0.01\ntension_feedback = true\ntension_gain = 0.5\nload_cell_sample_rate_hz = 1000.0\nload_cell_filter_time_s = 0.005\n",
        ),
    ] {
        let s = digital(extra);
        assert_eq!(s.sensors.load_cell_sample_rate_hz.is_some(), what.contains("load cell"));
        let tip = build::tip_table(&s, 2.0);
        let AnySystem::Translational(sys) = assemble::system(&s, &s.designs[0], &s.cases[0], tip).unwrap() else {
            panic!()
        };
        let map = heavecomp::analysis::sampled_modes::cycle_map(&sys).unwrap().unwrap();
        let at = |name: &str| map.names.iter().position(|n| n == name).unwrap();
        let (kp, kv) = (at("actuator.p1_pa"), at("actuator.q_dot"));
        let kick = 1e3;
        // the linear prediction at the instants
        let mut dz = nalgebra::DVector::zeros(map.names.len());
        dz[kp] = kick / map.sizes[kp];
        let mut linear = vec![0.0];
        for _ in 0..60 {
            dz = &map.jacobian * dz;
            linear.push(dz[kv] * map.sizes[kv]);
        }
        // the run kicked less the run not kicked: what the kick alone does (the digital loop's
        // rest differs from the continuous law's equilibrium by its tension loop's leak)
        let mut settings = build::run_settings(&s, 0.61);
        settings.integrator = heavecomp::system::Integrator::Rk4;
        settings.step_s = 1e-5;
        settings.output_interval_s = 1e-3;
        let y0 = heavecomp::analysis::modes::equilibrium(&sys.with_still_tip().continuous(), 0.0, &sys.initial_state())
            .unwrap();
        let velocity = |kick: f64| {
            let mut st = HeaveState::read(&y0);
            st.actuator.p1_pa += kick;
            let mut y = y0;
            st.write(&mut y);
            let r = heavecomp::system::run_from(&sys, &settings, y);
            let (t, v) = (r.column("time_s"), r.column("piston_velocity_m_s"));
            (0..=60)
                .map(|j| v[t.iter().position(|&x| (x - j as f64 * 0.01).abs() < 1e-9).unwrap()])
                .collect::<Vec<f64>>()
        };
        let (kicked, rest) = (velocity(kick), velocity(0.0));
        let swing = linear.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let worst = (0..=60).map(|j| (kicked[j] - rest[j] - linear[j]).abs()).fold(0.0, f64::max);
        eprintln!(
            "{what}: largest difference {:.2e} of the largest swing {swing:.3e} m/s over 60 cycles",
            worst / swing
        );
        assert!(swing > 1e-7 && worst < 3e-5 * swing, "{what}: {worst} of {swing}");
        let modes = heavecomp::analysis::sampled_modes::discrete_modes(&map.jacobian, map.cycle_s, &map.names);
        assert!(modes.stable, "{what}");
    }
}

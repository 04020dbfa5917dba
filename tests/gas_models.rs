//! Nitrogen models against the reference equation of state (Span et al. 2000 via CoolProp 8.0.0,
//! tests/data/README.md), the printed table 4 pinned as printed, and the thermal model's limits.

mod common;
use heavecomp::gas::thermal::{GasCharge, HeatExchange};
use heavecomp::gas::{Bender, GasModel, Ideal, R_N2, bender::TABLE_4};

struct Point {
    t: f64,
    rho: f64,
    p: f64,
    dpdt: f64,
    cv: f64,
    u: f64,
}

fn grid() -> Vec<Point> {
    let (h, c) = common::read_csv(&common::root().join("tests/data/nitrogen_span2000_grid.csv"));
    assert_eq!(h, ["T_K", "rho_kg_m3", "p_Pa", "dpdT_v_Pa_K", "cv_J_kgK", "u_J_kg"]);
    (0..c[0].len())
        .map(|i| Point { t: c[0][i], rho: c[1][i], p: c[2][i], dpdt: c[3][i], cv: c[4][i], u: c[5][i] })
        .collect()
}

#[test]
fn refit_matches_the_reference_everywhere_on_the_grid() {
    let g = Bender::refit();
    let (mut ep, mut ed, mut ec): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let pts = grid();
    assert!(pts.len() >= 70);
    for p in &pts {
        ep = ep.max((g.pressure_pa(p.t, p.rho) - p.p).abs() / p.p);
        ed = ed.max((g.dpdt_v(p.t, p.rho) - p.dpdt).abs() / p.dpdt);
        ec = ec.max((g.cv(p.t, p.rho) - p.cv).abs() / p.cv);
        // the inverse: density from pressure
        let rho = g.density(p.t, p.p).unwrap();
        assert!((rho - p.rho).abs() / p.rho < 1e-3);
    }
    eprintln!(
        "bender-refit: max |Δp|/p {:.4} %, |Δ(∂p/∂T)_v| {:.4} %, |Δc_v| {:.3} %",
        100.0 * ep,
        100.0 * ed,
        100.0 * ec
    );
    assert!(ep < 1e-3, "pressure {ep}");
    assert!(ed < 5e-3, "dp/dT {ed}");
    assert!(ec < 0.01, "c_v {ec}");
}

#[test]
fn internal_energy_differences_match_the_reference() {
    let g = Bender::refit();
    let pts = grid();
    let base = &pts[0];
    let mut worst: f64 = 0.0;
    for p in &pts[1..] {
        let du_ref = p.u - base.u;
        let du = g.internal_energy(p.t, p.rho) - g.internal_energy(base.t, base.rho);
        worst = worst.max((du - du_ref).abs() / (p.cv * 150.0));
    }
    eprintln!("bender-refit: worst internal-energy difference {:.3} % of c_v·150 K", 100.0 * worst);
    assert!(worst < 0.01);
}

/// Table 4 evaluated independently of the library's loop: (4.8) written out term by term.
fn table4_by_hand(t: f64, rho: f64) -> f64 {
    let b = [
        5.1564398e-1,
        -1.2350862e0,
        -3.3660701e-2,
        -4.3693391e-1,
        6.1598645e-2,
        5.2599330e-2,
        2.0756488e-1,
        2.0273530e-1,
        2.3974975e-1,
        -4.7905077e-1,
        -2.7239453e-2,
        1.2113829e-1,
        1.2924526e-2,
        -3.2495834e-1,
        5.3924336e-1,
        -2.0692385e-1,
        -1.5625825e-1,
        5.2222667e-1,
        -3.8027769e-2,
    ];
    let w = rho / 311.6;
    let tau = 126.2 / t;
    let e = (-0.9641 * w * w).exp();
    let y = [
        w,
        w * tau,
        w * tau * tau,
        w * tau.powi(3),
        w * tau.powi(4),
        w * w,
        w * w * tau,
        w * w * tau * tau,
        w.powi(3),
        w.powi(3) * tau,
        w.powi(4),
        w.powi(4) * tau,
        w.powi(5) * tau,
        w * w * tau.powi(3) * e,
        w * w * tau.powi(4) * e,
        w * w * tau.powi(5) * e,
        w.powi(4) * tau.powi(3) * e,
        w.powi(4) * tau.powi(4) * e,
        w.powi(4) * tau.powi(5) * e,
    ];
    let s: f64 = b.iter().zip(&y).map(|(b, y)| b * y).sum();
    rho * (8.314 / 0.028013) * t * (1.0 + s)
}

#[test]
fn bender_report_is_table_4_as_printed() {
    let g = Bender::report();
    assert_eq!(g.b, TABLE_4);
    assert_eq!(TABLE_4[0], 5.1564398e-1);
    assert_eq!(TABLE_4[18], -3.8027769e-2);
    for (t, rho) in [(250.0, 50.0), (293.15, 150.0), (350.0, 280.0), (400.0, 20.0)] {
        let a = g.pressure_pa(t, rho);
        let b = table4_by_hand(t, rho);
        assert!((a - b).abs() / b < 1e-13, "{t} K {rho}: {a} vs {b}");
    }
    // (4.9) by central difference of the printed form
    let (t, rho) = (293.15, 200.0);
    let fd = (table4_by_hand(t + 1e-3, rho) - table4_by_hand(t - 1e-3, rho)) / 2e-3;
    assert!((g.dpdt_v(t, rho) - fd).abs() / fd < 1e-7);
}

#[test]
fn printed_table_reads_four_to_five_percent_high_at_350_bar() {
    // pins the model as printed: a silent "fix" of table 4 fails here
    let g = Bender::report();
    let pts = grid();
    let dev = |t: f64, bar: f64| {
        let p = pts.iter().find(|p| p.t == t && p.p == bar * 1e5).unwrap();
        g.pressure_pa(p.t, p.rho) / p.p - 1.0
    };
    for t in [250.0, 273.15, 293.15, 400.0] {
        for bar in [100.0, 350.0, 500.0] {
            eprintln!("bender-report at {bar} bar, {t} K: {:+.2} % against the reference", 100.0 * dev(t, bar));
        }
    }
    let d = dev(250.0, 350.0);
    assert!(d > 0.04 && d < 0.05, "350 bar, 250 K: {d}");
    assert!(dev(273.15, 350.0) > 0.035 && dev(293.15, 350.0) > 0.03);
    assert!(dev(250.0, 100.0).abs() < 0.01);
}

#[test]
fn ideal_gas_is_4_2() {
    let g = Ideal::nitrogen();
    assert!((g.pressure_pa(300.0, 100.0) - 100.0 * R_N2 * 300.0).abs() < 1e-6);
    assert!((g.cv(300.0, 1.0) - 2.5 * R_N2).abs() < 1e-9);
}

#[test]
fn models_refuse_outside_their_range() {
    let g = Bender::refit();
    assert!(g.check_range(293.15, 150.0).is_ok());
    let e = g.check_range(200.0, 150.0).unwrap_err();
    assert!(matches!(e, heavecomp::gas::GasError::TemperatureOutOfRange { .. }), "{e}");
    assert!(e.to_string().contains("outside"), "{e}");
    let rho = g.density(300.0, 600e5).unwrap();
    let e = g.check_range(300.0, rho).unwrap_err();
    assert!(matches!(e, heavecomp::gas::GasError::PressureOutOfRange { .. }), "{e}");
    assert!(e.to_string().contains("bar"), "{e}");
}

/// Compresses a closed charge from 100 bar, 293.15 K to 1.25 × its density in `t_c` seconds at
/// a constant volume rate (and back, for a cycle); returns the end (p, T) and the first-law
/// residual (Q − W − ΔU) over the gross work ∫|p dV|.
fn compress(model: &dyn GasModel, heat: HeatExchange, t_c: f64, cycle: bool) -> (f64, f64, f64) {
    let v0 = 0.1;
    let g = GasCharge::precharged(model, v0, 100e5, 293.15, 293.15, heat).unwrap();
    let v1 = v0 / 1.25;
    let n = 20_000;
    let total = if cycle { 2.0 * t_c } else { t_c };
    let dt = total / n as f64;
    // the volume falls linearly for t_c, then (cycle) rises back; the phase is the step's, so no
    // RK4 stage straddles the kink
    let vol = |t: f64, back: bool| if back { v1 + (v0 - v1) * (t - t_c) / t_c } else { v0 + (v1 - v0) * t / t_c };
    // RK4 on (T, W, Q): dW/dt = p dV/dt, dQ/dt = heat flow
    let mut back = false;
    let f = |t: f64, s: [f64; 4], back: bool| {
        let (v, dv) = (vol(t, back), if back { (v0 - v1) / t_c } else { (v1 - v0) / t_c });
        [
            g.temperature_rate(s[0], v, dv),
            g.pressure_pa(s[0], v) * dv,
            g.heat_flow_w(s[0], v, dv),
            (g.pressure_pa(s[0], v) * dv).abs(),
        ]
    };
    let mut s = [293.15, 0.0, 0.0, 0.0];
    for k in 0..n {
        let t = k as f64 * dt;
        back = cycle && k >= n / 2;
        let f = |t: f64, s: [f64; 4]| f(t, s, back);
        let k1 = f(t, s);
        let a = |k: [f64; 4], h: f64| [s[0] + h * k[0], s[1] + h * k[1], s[2] + h * k[2], s[3] + h * k[3]];
        let k2 = f(t + dt / 2.0, a(k1, dt / 2.0));
        let k3 = f(t + dt / 2.0, a(k2, dt / 2.0));
        let k4 = f(t + dt, a(k3, dt));
        for i in 0..4 {
            s[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    let v_end = vol(total, back);
    let du = g.internal_energy_j(s[0], v_end) - g.internal_energy_j(293.15, v0);
    // first law (4.10): Q − W = ΔU with W = ∫p dV the work done by the gas
    let balance = (s[2] - s[1]) - du;
    // relative to the gross work ∫|p dV| (a closed cycle nets almost nothing)
    let scale = s[3];
    (g.pressure_pa(s[0], v_end), s[0], balance / scale)
}

#[test]
fn fast_compression_is_isentropic_and_slow_is_isothermal() {
    let (h, c) = common::read_csv(&common::root().join("tests/data/compression_reference.csv"));
    assert_eq!(h[3], "p_isentropic_bar");
    let (p_s, t_s, p_t) = (c[3][0] * 1e5, c[4][0], c[5][0] * 1e5);
    let g = Bender::refit();
    // τ = 1000 s, compressed in 0.1 s
    let (p, t, bal) = compress(&g, HeatExchange::TimeConstant(1000.0), 0.1, false);
    eprintln!("fast: {:.3} bar, {:.3} K (reference {:.3} bar, {:.3} K)", p * 1e-5, t, p_s * 1e-5, t_s);
    assert!((p - p_s).abs() / p_s < 0.005 && (t - t_s).abs() / t_s < 0.005);
    assert!(bal.abs() < 0.005);
    // τ = 1 s, compressed in 1000 s
    let (p, t, bal) = compress(&g, HeatExchange::TimeConstant(1.0), 1000.0, false);
    eprintln!("slow: {:.3} bar, {:.3} K (reference {:.3} bar)", p * 1e-5, t, p_t * 1e-5);
    assert!((p - p_t).abs() / p_t < 0.005);
    assert!(bal.abs() < 0.005);
    // the limits themselves
    let (p, _, _) = compress(&g, HeatExchange::Adiabatic, 1.0, false);
    assert!((p - p_s).abs() / p_s < 0.005);
    let (p, t, _) = compress(&g, HeatExchange::Isothermal, 1.0, false);
    assert!((p - p_t).abs() / p_t < 0.005 && t == 293.15);
    // the ideal gas misses the isentropic pressure by about 5.5 % (reference README: 136.67 bar)
    let (p, _, _) = compress(&Ideal::nitrogen(), HeatExchange::Adiabatic, 1.0, false);
    assert!((p * 1e-5 - 136.67).abs() < 0.2, "{}", p * 1e-5);
}

#[test]
fn temperature_relaxes_with_the_time_constant() {
    // after a quick compression the temperature decays to ambient as e^{−t/τ}
    let g = Bender::refit();
    let tau = 20.0;
    let v = 0.08;
    let c = GasCharge::precharged(&g, 0.1, 100e5, 293.15, 293.15, HeatExchange::TimeConstant(tau)).unwrap();
    let t0 = 326.0;
    let (mut t, dt) = (t0, 1e-3);
    for _ in 0..(tau / dt) as usize {
        t += dt * c.temperature_rate(t, v, 0.0);
    }
    // one time constant: excess down to 1/e (c_v varies a little with T, hence 3 %)
    let ratio = (t - 293.15) / (t0 - 293.15);
    eprintln!("after τ: excess temperature ratio {ratio:.4} (e⁻¹ = 0.3679)");
    assert!((ratio - (-1f64).exp()).abs() < 0.03 * (-1f64).exp());
}

#[test]
fn an_adiabatic_cycle_returns_to_its_start_and_a_cycle_balances_energy() {
    let g = Bender::refit();
    let (p, t, bal) = compress(&g, HeatExchange::Adiabatic, 0.5, true);
    assert!((p - 100e5).abs() / 100e5 < 1e-6 && (t - 293.15).abs() < 1e-4, "{p} {t}");
    assert!(bal.abs() < 1e-6);
    let (_, _, bal) = compress(&g, HeatExchange::TimeConstant(2.0), 5.0, true);
    assert!(bal.abs() < 0.005, "{bal}");
}

#[test]
fn gas_command_prints_the_model_and_refuses_bad_input() {
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_heavecomp")).arg("gas").args(args).output().unwrap()
    };
    let o = run(&["--temperature-k", "293.15", "--pressure-bar", "350", "--json"]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["model"], "bender-refit");
    for k in ["temperature_k", "pressure_bar", "density_kg_m3", "dpdt_v_pa_per_k", "cv_j_per_kg_k"] {
        assert!(v[k].is_number(), "{k}");
    }
    // reference: 337.2661 kg/m³ at 350 bar, 293.15 K
    assert!((v["density_kg_m3"].as_f64().unwrap() - 337.2661).abs() < 0.05);
    let o = run(&["--model", "ideal", "--temperature-k", "300", "--density-kg-m3", "100", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!((v["pressure_bar"].as_f64().unwrap() - 100.0 * R_N2 * 300.0 * 1e-5).abs() < 1e-9);
    for bad in [
        &["--temperature-k", "200", "--pressure-bar", "350"][..],
        &["--temperature-k", "300"],
        &["--temperature-k", "300", "--pressure-bar", "-5"],
        &["--model", "vdw", "--temperature-k", "300", "--pressure-bar", "100"],
        &["--temperature-k", "300", "--pressure-bar", "100", "--density-kg-m3", "10"],
    ] {
        let o = run(bad);
        assert!(!o.status.success(), "{bad:?} accepted");
        assert!(!o.stderr.is_empty());
    }
}

#[test]
fn built_in_refit_coefficients_are_the_reference_file() {
    let (h, c) = common::read_csv(&common::root().join("tests/data/bender_refit_span2000.csv"));
    assert_eq!(h, ["i", "B_i"]);
    assert_eq!(c[1].len(), 19);
    for (i, b) in c[1].iter().enumerate() {
        assert_eq!(*b, heavecomp::gas::bender::REFIT_SPAN2000[i], "B_{}", i + 1);
    }
}

#[test]
fn combined_state_equals_the_separate_properties() {
    for g in [
        heavecomp::gas::GasModelKind::BenderRefit.model(),
        heavecomp::gas::GasModelKind::BenderReport.model(),
        heavecomp::gas::GasModelKind::Ideal.model(),
    ] {
        for (t, rho) in [(250.0, 20.0), (293.15, 250.0), (400.0, 120.0)] {
            let (p, d, c) = g.state(t, rho);
            assert!((p - g.pressure_pa(t, rho)).abs() <= 1e-9 * p);
            assert!((d - g.dpdt_v(t, rho)).abs() <= 1e-9 * d.abs());
            assert!((c - g.cv(t, rho)).abs() <= 1e-9 * c);
        }
    }
}

//! Small-signal frequency response of the nonlinear valve–cylinder and valve–motor models at
//! mid-stroke against the transfer functions (3.18) and (3.28):
//! x_p/x_v = (K_q/A_p) / (s (1 + 2ζ_h s/ω_h + s²/ω_h²)), ω_h and ζ_h from (3.19)/(3.29) as
//! computed by `inspect` (K_c = 0 at a centred zero-lap valve).

mod common;
use heavecomp::analysis::frequency as bode;
use heavecomp::study::build;

fn rig_text(kind: &str, omega: f64) -> String {
    let (actuator, load) = match kind {
        // symmetric double-rod cylinder: A = π/4 (0.1² − 0.05²) = 5.890e-3 m²
        "cylinder" => (
            "[rig.cylinder]\nbore_mm = 100.0\nrod_mm = 50.0\nsecond_rod_mm = 50.0\nstroke_m = 1.0\ndead_volume_piston_l = 2.0\ndead_volume_rod_l = 2.0\nviscous_friction_kn_s_per_m = 0.0\nmoving_mass_kg = 1000.0",
            "[rig.load]\nmass_kg = 1537.0\ndamping_n_s_per_m = 44650.0",
        ),
        _ => (
            "[rig.motor]\ndisplacement_l_per_rad = 0.05\nvolume_a_l = 5.0\nvolume_b_l = 5.0",
            "[rig.load]\ninertia_kg_m2 = 0.18\ndamping_n_m_s_per_rad = 3.2",
        ),
    };
    let f = omega / std::f64::consts::TAU;
    let periods = 20.0;
    let duration = 1.5 + periods / f;
    format!(
        r#"
[study]
name = "sweep"
tasks = ["simulate"]
[simulation]
duration_s = {duration}
integrator = "rk4"
step_s = 2e-5
output_interval_s = 4e-4
[[rig]]
name = "r"
kind = "{kind}"
[rig.supply]
supply_pressure_bar = 200.0
tank_pressure_bar = 1.0
[rig.fluid]
bulk_modulus_mpa = 1400.0
[rig.valve]
rated_flow_lpm = 100.0
rated_pressure_drop_bar = 35.0
spool_natural_frequency_hz = 100.0
spool_damping_ratio = 0.7
{actuator}
{load}
[rig.control]
mode = "open-loop"
signal = "sine"
amplitude = 0.05
frequency_hz = {f}
"#
    )
}

/// Measured x_p/x_v (per unit normalised spool opening) and the analytic (3.18) at `omega`,
/// with ω_h and ζ_h of the rig, from the library's sweep (`heavecomp::analysis::frequency`).
fn response(kind: &str, omega: f64) -> ((f64, f64), (f64, f64), f64, f64) {
    let s = common::study("sweep.toml", &rig_text(kind, omega));
    let spec = heavecomp::study::schema::BodeSpec {
        omega_rad_s: vec![omega],
        amplitude: 0.05,
        settle_s: 1.5,
        periods: 20.0,
        step_s: 2e-5,
    };
    let base = build::run_settings(&s, 1.0);
    let p = bode::response(&s.rigs[0], &base, omega, &spec).unwrap();
    (p.measured, p.analytic, p.omega_h_rad_s, p.zeta_h)
}

use bode::db;

fn check(kind: &str, wh_expect: f64) {
    let (_, _, wh, zh) = response(kind, 10.0);
    eprintln!("{kind}: ω_h {wh} rad/s against the hand value {wh_expect}: {:.2e}", (wh - wh_expect) / wh_expect);
    assert!((wh - wh_expect).abs() / wh_expect < 1e-12, "{kind}: ω_h {wh}");
    assert!(zh > 0.05 && zh < 0.2, "{kind}: ζ_h {zh}");
    // magnitude within 0.02 dB below ω_h/2 (measured: 0.006 dB)
    for frac in [0.1, 0.2, 0.3, 0.4, 0.5] {
        let (m, a, _, _) = response(kind, frac * wh);
        let err = db(m) - db(a);
        eprintln!("{kind}: {frac:.1} ω_h: measured {:.3} dB, (3.18) {:.3} dB", db(m), db(a));
        assert!(err.abs() < 0.02, "{kind} at {frac} ω_h: {:.2} dB measured vs {:.2} dB (3.18)", db(m), db(a));
    }
    // resonance: peak of |jω · x_p/x_v| (velocity response) at ω_h √(1 − 2ζ²), within 0.03 %
    // (measured: −0.006 %)
    let grid: Vec<f64> = (0..=12).map(|k| (0.85 + 0.025 * k as f64) * wh).collect();
    let mags: Vec<f64> = grid.iter().map(|&w| db(response(kind, w).0) + 20.0 * w.log10()).collect();
    let k = (1..grid.len() - 1).max_by(|&i, &j| mags[i].partial_cmp(&mags[j]).unwrap()).unwrap();
    // parabolic refinement
    let (y0, y1, y2) = (mags[k - 1], mags[k], mags[k + 1]);
    let shift = 0.5 * (y0 - y2) / (y0 - 2.0 * y1 + y2);
    let w_peak = grid[k] + shift * (grid[1] - grid[0]);
    let w_expect = wh * (1.0 - 2.0 * zh * zh).sqrt();
    eprintln!(
        "{kind}: ω_h = {wh:.2} rad/s, ζ_h = {zh:.3}; simulated velocity peak at {w_peak:.3} rad/s, expected {w_expect:.3}: {:.2e}",
        (w_peak - w_expect) / w_expect
    );
    assert!(
        (w_peak - w_expect).abs() / w_expect < 3e-4,
        "{kind}: resonance at {w_peak} rad/s, (3.19) gives {w_expect}"
    );
}

#[test]
fn valve_cylinder_reproduces_3_18() {
    // k_h = 2βA²/V with V = 2 L + A·0.5 m; m = 2537 kg → ω_h ≈ 88 rad/s (figure 8)
    let a: f64 = std::f64::consts::PI / 4.0 * (0.1f64.powi(2) - 0.05f64.powi(2));
    let v = 2e-3 + a * 0.5;
    let expect = (2.0 * 1.4e9 * a * a / v / 2537.0).sqrt();
    check("cylinder", expect);
}

#[test]
fn valve_motor_reproduces_3_28() {
    let expect = (1.4e9 * 2.5e-9 * 2.0 / 5e-3 / 0.18f64).sqrt();
    check("motor", expect);
}

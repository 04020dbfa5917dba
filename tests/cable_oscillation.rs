//! Free oscillation of the load on the cable against (2.5) as `inspect` reports it.

mod common;
use heavecomp::analysis::inspect;
use heavecomp::study::assemble::{self, AnySystem};
use heavecomp::study::build;
use heavecomp::system::heave::HeaveState;
use heavecomp::system::{Plant, run_from};

fn study_text(kind: &str) -> String {
    let hardware = match kind {
        "rotational" => {
            "[design.motor]\ndisplacement_l_per_rad = 23.0\n[design.drum]\ncore_diameter_m = 2.6\nwidth_m = 1.47\nempty_inertia_kg_m2 = 3.0e4\ncable_capacity_m = 3050.0"
        }
        _ => "[design.cylinder]\nbore_mm = 190.0\nrod_mm = 130.0\nstroke_m = 3.0",
    };
    format!(
        r#"
[study]
name = "free oscillation"
[simulation]
duration_s = 60.0
step_s = 1e-4
output_interval_s = 0.01
[sea]
kind = "calm"
[cable]
diameter_mm = 34.0
axial_stiffness_mn = 51.0
linear_mass_kg_per_m = 4.0
[[case]]
name = "500m"
depth_m = 500.0
[case.load]
mass_t = 30.0
drag_coefficient = 0.0
[[case]]
name = "3000m"
depth_m = 3000.0
[case.load]
mass_t = 30.0
drag_coefficient = 0.0
[[design]]
name = "d"
kind = "{kind}"
[design.supply]
supply_pressure_bar = 350.0
[design.valve]
rated_flow_lpm = 2000.0
rated_pressure_drop_bar = 58.0
{hardware}
[design.controller]
kp_v_per_m = 10.0
"#
    )
}

/// The initial state with the load lifted 0.2 m off its static position.
fn displaced(y: [f64; heavecomp::system::heave::N]) -> [f64; heavecomp::system::heave::N] {
    let mut s = HeaveState::read(&y);
    s.suspension.z_m = 0.2;
    let mut out = y;
    s.write(&mut out);
    out
}

/// Measured −0.07 % / −0.10 % at 500 m and −0.24 % / −0.22 % at 3000 m (rotational /
/// translational): the lumped two-mass model against (2.5), within 0.5 %.
#[test]
fn load_oscillates_at_the_cable_natural_frequency() {
    for kind in ["rotational", "translational"] {
        let s = common::study("free.toml", &study_text(kind));
        let report = inspect(&s).unwrap();
        let tip = build::tip_table(&s, s.simulation.duration_s);
        let settings = build::run_settings(&s, s.simulation.duration_s);
        for (ci, c) in s.cases.iter().enumerate() {
            let expect = report[ci].cable_natural_frequency_hz;
            // (2.5) with the load-end mass M_tot of (2.7)
            let k = 51e6 / c.spec.depth_m;
            let m = 30e3 + 0.5 * 4.0 * c.spec.depth_m;
            assert!((expect - (k / m).sqrt() / std::f64::consts::TAU).abs() < 1e-12);
            let r = match assemble::system(&s, &s.designs[0], c, tip.clone()).unwrap() {
                AnySystem::Translational(p) => run_from(&p, &settings, displaced(p.initial_state())),
                AnySystem::Rotational(p) => run_from(&p, &settings, displaced(p.initial_state())),
            };
            assert!(r.stable, "{:?}", r.reason);
            let f = common::frequency_hz(&r.column("time_s"), &r.column("load_error_m"));
            let err = (f - expect) / expect;
            eprintln!("{kind} {}: simulated {f:.5} Hz, (2.5) {expect:.5} Hz, {:+.2} %", c.spec.name, 100.0 * err);
            assert!(err.abs() < 0.005, "{kind} {}: {f} Hz vs {expect} Hz", c.spec.name);
        }
    }
}

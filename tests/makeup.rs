//! The anti-cavitation make-up circuit: a chamber the load drives to suction bottoms at the
//! boost pressure less the cracking pressure instead of at vacuum, the energy account still
//! closes with the boost line's energy in it, and bad make-up input is refused with its key.

mod common;
use common::{Edit, MAX_CLOSURE, heave, refused, run_design};

/// [`common::site_a_calm`] with `makeup` put into the table 6 motor, which the variable motor
/// is based on.
fn calm(makeup: Option<&str>) -> String {
    let mut text = common::site_a_calm();
    if let Some(m) = makeup {
        text = text.edit_once("[design.drum]", &format!("[design.makeup]\n{m}\n\n[design.drum]"));
    }
    text
}

#[test]
fn a_chamber_driven_to_suction_bottoms_at_the_boost_less_the_cracking_pressure() {
    let without = common::study("makeup_off.toml", &calm(None));
    let with = common::study("makeup_on.toml", &calm(Some("boost_pressure_bar = 21.0\ncracking_pressure_bar = 0.5")));
    for case in ["lc1-3000m", "lc2-100m"] {
        let (a, b) = (run_design(&without, "improved-motor", case), run_design(&with, "improved-motor", case));
        let (fa, fb) = (heave(&a), heave(&b));
        let m = fb.makeup.expect("make-up figures");
        eprintln!(
            "{case}: lowest chamber {:.3} bar without, {:.3} bar with make-up ({} openings, {:.2} s open, {:.2} L, peak {:.1} L/min); closure {:.1e} and {:.1e}; load error RMS {:.4} and {:.4} m",
            fa.min_pressure_bar,
            fb.min_pressure_bar,
            m.events,
            m.open_s,
            m.volume_l,
            m.peak_flow_lpm,
            a.energy.closure_error_fraction(),
            b.energy.closure_error_fraction(),
            fa.load_error_m.rms,
            fb.load_error_m.rms
        );
        assert!(fa.min_pressure_bar < 0.1, "{case}: without make-up the chamber should empty: {}", fa.min_pressure_bar);
        assert!(fa.makeup.is_none() && a.energy.makeup.is_none());
        // at the opening pressure 20.5 bar, less the linear drop the peak flow needs through a
        // valve rated 1000 L/min at 5 bar
        assert_eq!(m.opening_pressure_bar, 20.5);
        let drop = m.peak_flow_lpm / 1000.0 * 5.0;
        assert!(
            fb.min_pressure_bar <= 20.5 && fb.min_pressure_bar >= 20.5 - drop - 1e-3,
            "{case}: lowest chamber {} bar against 20.5 − {drop:.3}",
            fb.min_pressure_bar
        );
        assert!(m.events > 10 && m.volume_l > 0.1, "{case}: {m:?}");
        // the account closes with the boost line in it, as tightly as without
        let e = b.energy.makeup.expect("make-up energy");
        assert!(e.delivered_j > e.check_valve_j && e.check_valve_j > 0.0, "{e:?}");
        assert!(b.energy.closure_error_fraction() < MAX_CLOSURE, "{}", b.energy.closure_error_fraction());
        // the charge pump runs the whole time at (p_b − p_t) Q_c / η
        let charge = (21.0 - 1.0) * 1e5 * (100.0 / 6e4) / 0.85 * 200.0 / 3.6e6;
        assert!((m.charge_pump_energy_kwh - charge).abs() < 1e-12 * charge, "{}", m.charge_pump_energy_kwh);
        // the peak make-up flow is over the 100 L/min charge pump on load case 1: said
        let warned = fb.warnings.iter().any(|w| w.contains("over the charge pump's 100 L/min"));
        assert_eq!(warned, m.peak_flow_lpm > 100.0, "{:?}", fb.warnings);
    }
    // a design the chamber of which never falls to the opening is not touched: the same bits
    let (a, b) = (run_design(&without, "cylinder", "lc1-3000m"), run_design(&with, "cylinder", "lc1-3000m"));
    assert_eq!(serde_json::to_string(&a.summary).unwrap(), serde_json::to_string(&b.summary).unwrap());
}

#[test]
fn bad_makeup_input_is_refused_with_its_key() {
    let key = "design[1](motor).makeup";
    refused(
        "boost_over_supply",
        &calm(Some("boost_pressure_bar = 360.0")),
        &[&format!("{key}.boost_pressure_bar"), "not below the supply pressure 350 bar"],
    );
    refused(
        "negative_cracking",
        &calm(Some("cracking_pressure_bar = -0.5")),
        &[&format!("{key}.cracking_pressure_bar"), "-0.5"],
    );
    refused(
        "never_opens",
        &calm(Some("boost_pressure_bar = 1.2\ncracking_pressure_bar = 0.5")),
        &[&format!("{key}.boost_pressure_bar"), "never open"],
    );
    refused("unknown_key", &calm(Some("boost_bar = 21.0")), &["design[1].makeup.boost_bar", "boost_pressure_bar"]);
}

//! The digital controller's filters: a notch on the valve command at the table 6 motor's
//! motor–drum mode stops the sensors' noise ringing it (the chamber pressures swing less), and
//! filters the controller cannot run are refused with their key.

mod common;
use common::{Edit, heave, refused, run_design};

/// [`common::site_a_calm`] with `keys` in the table 6 motor's `[design.controller]`.
fn calm(keys: &str) -> String {
    let text = common::site_a_calm();
    let motor = text.find("name = \"motor\"").unwrap();
    let at = motor + text[motor..].find("[design.controller]\n").unwrap() + "[design.controller]\n".len();
    format!("{}{keys}\n{}", &text[..at], &text[at..])
}

#[test]
fn a_notch_at_the_motor_drum_mode_calms_the_chamber_pressures() {
    let plain = common::study("filters_off.toml", &calm(""));
    let notched = common::study("filters_notch.toml", &calm("notch_at_hydraulic_mode = true"));
    for case in ["lc1-3000m", "lc2-100m"] {
        let (a, b) = (run_design(&plain, "motor", case), run_design(&notched, "motor", case));
        let (d, c) = (&notched.designs[1], notched.cases.iter().find(|c| c.spec.name == case).unwrap());
        let tip = heavecomp::study::build::tip_table(&notched, 1.0);
        let f_notch = match heavecomp::study::assemble::system(&notched, d, c, tip).unwrap() {
            heavecomp::study::assemble::AnySystem::Rotational(s) => {
                s.hydraulic_mode().omega_rad_s / std::f64::consts::TAU
            }
            _ => unreachable!(),
        };
        let (fa, fb) = (heave(&a), heave(&b));
        let (swing_a, swing_b) =
            (fa.peak_pressure_bar - fa.min_pressure_bar, fb.peak_pressure_bar - fb.min_pressure_bar);
        eprintln!(
            "{case}: notch at {f_notch:.2} Hz; chambers {:.1}–{:.1} bar without the notch, {:.1}–{:.1} bar with it; load error RMS {:.4} and {:.4} m",
            fa.min_pressure_bar,
            fa.peak_pressure_bar,
            fb.min_pressure_bar,
            fb.peak_pressure_bar,
            fa.load_error_m.rms,
            fb.load_error_m.rms
        );
        assert!(a.stable && b.stable);
        assert!(swing_b < 0.9 * swing_a, "{case}: swing {swing_b} against {swing_a} bar");
        // the wave band is not touched: the load error within 2 %
        assert!((fb.load_error_m.rms / fa.load_error_m.rms - 1.0).abs() < 0.02, "{case}");
    }
}

#[test]
fn filters_the_controller_cannot_run_are_refused() {
    let key = "design[1](motor).controller";
    refused("notch_above_nyquist", &calm("notch_hz = 60.0"), &[&format!("{key}.notch_hz"), "Nyquist frequency, 50 Hz"]);
    refused(
        "low_pass_above_nyquist",
        &calm("force_low_pass_hz = 50.0"),
        &[&format!("{key}.force_low_pass_hz"), "Nyquist"],
    );
    refused(
        "wide_notch",
        &calm("notch_hz = 8.8\nnotch_width_hz = 20.0"),
        &[&format!("{key}.notch_width_hz"), "twice the notch's centre"],
    );
    // a notch at the waves' peak (T_p 6 s: 0.17 Hz; the sea realised up to 4 ω_p, 0.667 Hz)
    refused(
        "notch_at_the_wave_peak",
        &calm("notch_hz = 0.2\nnotch_width_hz = 0.1"),
        &[&format!("{key}.notch_hz"), "lower edge at 0.150 Hz", "lies in the band of the sea's waves, up to 0.667 Hz"],
    );
    let continuous = calm("notch_hz = 8.8").edit("cycle_time_s = 0.01\n", "cycle_time_s = 0.0\n");
    refused("continuous", &continuous, &["notch_hz", "has no effect: it acts only when `cycle_time_s` is above 0"]);
    refused(
        "both",
        &calm("notch_hz = 8.8\nnotch_at_hydraulic_mode = true"),
        &[&format!("{key}.notch_at_hydraulic_mode"), "keep one"],
    );
}

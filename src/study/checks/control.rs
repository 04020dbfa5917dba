//! Rules across the sensors, the controllers and the integrator, and the controller's model
//! of the plant, checked before any work.

use crate::study::model::Design;
use crate::study::params::{KeyError, number};
use crate::study::schema::*;

/// The sensors against the controllers and the integrator: non-ideal sensors need a digital
/// controller, every sample period must be one the integration can stop at (a whole number of
/// RK4 steps, never shorter than `step_s`), a heave filter needs order 2 or more, and a heave
/// correction a filter to correct and a period (its own, or the sea's `sea_period_s`).
pub fn check_sensors(
    sensors: &SensorSpec,
    sim: &Simulation,
    designs: &[Design],
    sea_period_s: Option<f64>,
    errs: &mut Vec<KeyError>,
) {
    if sensors.mru_heave_filter_order == Some(1) {
        errs.push(KeyError::value(
            "sensors.mru_heave_filter_order",
            "1 is not allowed: heave from acceleration needs a high-pass of order 2 or more (0: no filter)",
        ));
    }
    if let Some(a) = &sensors.mru_lever_arm_m
        && a.len() != 3
    {
        errs.push(KeyError::value("sensors.mru_lever_arm_m", format!("{} values; give [x, y, z]", a.len())));
    }
    let values = sensors.values();
    if values.mru_heave_correction_sections > 0 {
        if values.mru_heave_filter_order == 0 {
            errs.push(KeyError::new(
                "sensors.mru_heave_correction_sections",
                "corrects the heave filter's phase, and the MRU has no heave filter (`mru_heave_filter_order` 0): set an order, or remove it",
            ));
        }
        if values.mru_heave_correction_period_s.is_none() && sea_period_s.is_none() {
            errs.push(KeyError::new(
                "sensors.mru_heave_correction_period_s",
                "missing value: the sea gives no peak period to tune the heave correction to; give the heave period",
            ));
        }
    }
    let honour = |key: &str, period_s: f64, errs: &mut Vec<KeyError>| {
        if period_s < sim.step_s * (1.0 - 1e-9) {
            errs.push(KeyError::value(
                key,
                format!(
                    "a sample every {} s is shorter than the simulation step {} s: the simulation cannot honour it",
                    number(period_s),
                    number(sim.step_s)
                ),
            ));
        } else if sim.integrator == IntegratorKind::Rk4 {
            let n = period_s / sim.step_s;
            if (n - n.round()).abs() > 1e-6 * n {
                errs.push(KeyError::value(
                    key,
                    format!(
                        "a sample every {} s is not a whole number of RK4 steps of {} s: the integrator could not stop at each instant",
                        number(period_s),
                        number(sim.step_s)
                    ),
                ));
            }
        }
    };
    if let Some(r) = values.mru_sample_rate_hz {
        honour("sensors.mru_sample_rate_hz", 1.0 / r, errs);
    }
    if let Some(r) = values.load_cell_sample_rate_hz {
        honour("sensors.load_cell_sample_rate_hz", 1.0 / r, errs);
    }
    // what can only be meant otherwise: a latency that holds the run's whole heave back, a
    // fraction of an encoder count
    if values.mru_latency_s >= sim.duration_s {
        errs.push(KeyError::value(
            "sensors.mru_latency_s",
            format!(
                "{} s is not shorter than the run ({} s): the controller would never read a heave",
                number(values.mru_latency_s),
                number(sim.duration_s)
            ),
        ));
    }
    if values.encoder_counts_per_rev.fract() != 0.0 {
        errs.push(KeyError::value(
            "sensors.encoder_counts_per_rev",
            format!("{}: an encoder counts whole steps per revolution", values.encoder_counts_per_rev),
        ));
    }
    let ideal = values.sensors(1.0, false).is_ideal() && values.sensors(1.0, true).is_ideal();
    for (di, d) in designs.iter().enumerate() {
        let ct = d.controller.cycle_time_s;
        // a sensor sampled more slowly than the controller reads it: the controller reads the
        // same sample several times (legal; a slow MRU or fieldbus may be what is studied)
        for (key, rate) in [
            ("sensors.mru_sample_rate_hz", values.mru_sample_rate_hz),
            ("sensors.load_cell_sample_rate_hz", values.load_cell_sample_rate_hz),
        ] {
            if let Some(r) = rate
                && ct > 0.0
                && r * ct < 0.5
            {
                crate::study::params::warn(
                    key,
                    &format!(
                        "{} Hz under a {} Hz controller (`design[{di}]({}).controller.cycle_time_s`): each sample is read {:.0} times",
                        number(r),
                        number(1.0 / ct),
                        d.head.name,
                        1.0 / (r * ct)
                    ),
                );
            }
        }
        if let Some(hp) = &d.heave_predictor
            && ct > 0.0
        {
            // the readings the model learns from come at the MRU's rate, or the controller's
            let exact_mru = values.sensors(ct, false).mru.is_none();
            let period = if exact_mru { ct } else { values.mru_sample_rate_hz.map_or(ct, |r| 1.0 / r) };
            let n = hp.sample_spacing_s / period;
            if (n - n.round()).abs() > 1e-6 * n.max(1.0) || n.round() < 1.0 {
                errs.push(KeyError::value(
                    format!("design[{di}]({}).heave_predictor.sample_spacing_s", d.head.name),
                    format!(
                        "{} s is not a whole number of the readings' period {} s ({}): the model's samples would not be evenly spaced",
                        number(hp.sample_spacing_s),
                        number(period),
                        if exact_mru { "the controller's cycle" } else { "the MRU's" }
                    ),
                ));
            }
            if hp.horizon_s >= sim.duration_s {
                errs.push(KeyError::value(
                    format!("design[{di}]({}).heave_predictor.horizon_s", d.head.name),
                    format!("{} s is not shorter than the run ({} s)", number(hp.horizon_s), number(sim.duration_s)),
                ));
            }
        }
        let key = format!("design[{di}]({}).controller.cycle_time_s", d.head.name);
        if ct == 0.0 {
            if !ideal {
                errs.push(KeyError::value(
                    &key,
                    format!(
                        "0 (continuous on exact signals) with `sensors.preset = \"{}\"` or sensor keys set: a controller that reads real sensors runs in cycles; give the cycle time (e.g. 0.01 s)",
                        serde_json::to_value(sensors.preset).ok().and_then(|v| v.as_str().map(String::from)).unwrap_or_default()
                    ),
                ));
            }
        } else {
            honour(&key, ct, errs);
        }
    }
}

/// Controller-model keys that fit the actuator, a valve rating the controller can form, and a
/// believed rod inside its bore.
pub fn check_controller_model(
    p: &str,
    m: &ControllerModelSpec,
    actuators: (bool, bool),
    valve: Option<&RawValve>,
    errs: &mut Vec<KeyError>,
) {
    let k = |key: &str| format!("{p}.controller_model.{key}");
    let (cylinder, motor) = actuators;
    if !cylinder && (m.bore_mm.is_some() || m.rod_mm.is_some()) {
        errs.push(KeyError::value(
            k(if m.bore_mm.is_some() { "bore_mm" } else { "rod_mm" }),
            "the design has no cylinder",
        ));
    }
    if !motor && m.displacement_l_per_rad.is_some() {
        errs.push(KeyError::value(k("displacement_l_per_rad"), "the design has no motor"));
    }
    if !motor && m.drum_radius_factor != 1.0 {
        errs.push(KeyError::value(
            k("drum_radius_factor"),
            "the design has no drum for the controller to model (a sheave block's ratio is exact)",
        ));
    }
    if let (Some(b), Some(r)) = (m.bore_mm, m.rod_mm)
        && r >= b
    {
        errs.push(KeyError::value(k("rod_mm"), format!("{r} mm is not inside the bore of {b} mm")));
    }
    // a rating needs both halves: from this table or from the valve's own
    let rated = valve.is_some_and(|v| v.rated_flow_lpm.is_some() && v.rated_pressure_drop_bar.is_some());
    if !rated && (m.valve_rated_flow_lpm.is_some() != m.valve_rated_pressure_drop_bar.is_some()) {
        let missing =
            if m.valve_rated_flow_lpm.is_some() { "valve_rated_pressure_drop_bar" } else { "valve_rated_flow_lpm" };
        errs.push(KeyError::value(
            k(missing),
            "missing: the valve is given by its geometry, so the controller's rating needs both the flow and its pressure drop",
        ));
    }
}

/// The heave predictor `hp` (at key path `p`) against its design's controller `c`: it predicts
/// what a digital controller's feedforward reads, from a record longer than its horizon.
pub fn check_heave_predictor(p: &str, hp: &HeavePredictorSpec, c: &ControllerSpec, errs: &mut Vec<KeyError>) {
    if c.cycle_time_s <= 0.0 {
        errs.push(KeyError::new(
            p,
            "predicts what the digital controller reads, and `controller.cycle_time_s` is 0 (the continuous controller on exact signals, which has no latency to cancel): set a cycle time, or remove the table",
        ));
    }
    if !c.feedforward {
        errs.push(KeyError::new(
            p,
            "predicts the feedforward's heave velocity, and `controller.feedforward` is false: turn the feedforward on, or remove the table",
        ));
    }
    let record_s = hp.order as f64 * hp.sample_spacing_s;
    if hp.horizon_s > record_s {
        errs.push(KeyError::value(
            format!("{p}.horizon_s"),
            format!(
                "{} s is longer than the record the model predicts from, its last `order` × `sample_spacing_s` = {} s of heave: a prediction past it extrapolates beyond anything it has seen; shorten the horizon (the loop's latency is tens of ms), or raise the order or the spacing",
                number(hp.horizon_s),
                number(record_s)
            ),
        ));
    }
    if hp.memory_s < 4.0 * record_s {
        errs.push(KeyError::value(
            format!("{p}.memory_s"),
            format!(
                "{} s is shorter than 4 records of the model ({} × {} s): its {} coefficients would be fitted to fewer than 4 samples each",
                number(hp.memory_s),
                hp.order,
                number(hp.sample_spacing_s),
                hp.order
            ),
        ));
    }
    if c.cycle_time_s > 0.0 && hp.sample_spacing_s < c.cycle_time_s * (1.0 - 1e-9) {
        errs.push(KeyError::value(
            format!("{p}.sample_spacing_s"),
            format!(
                "{} s is shorter than the controller's cycle {} s: the model learns from the readings the controller takes",
                number(hp.sample_spacing_s),
                number(c.cycle_time_s)
            ),
        ));
    }
}

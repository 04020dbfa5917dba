//! Every check of a study before any work, one file per table where a table's checks are many:
//! the keys that act only where their condition holds (`acts`), the names one table gives
//! another (`given_names`), the controller and its sensors (`control`), `[operability]`,
//! `[case.operation]`, `[tune]` and `[vessel]`; the rules across the other keys and tables here.

pub mod acts;
pub mod control;
pub mod given_names;
pub mod operability;
pub mod operation;
pub mod tune;
pub mod vessel;

use crate::hydraulics::supply::SupplyError;
use crate::study::model::{Case, Design};
use crate::study::params::KeyError;
use crate::study::schema::*;
pub use control::{check_controller_model, check_heave_predictor, check_sensors};
use given_names::{GivenNames, Named};
use std::path::Path;

pub fn check_supply(p: &str, s: &SupplySpec, errs: &mut Vec<KeyError>) {
    if s.tank_pressure_bar >= s.supply_pressure_bar {
        errs.push(KeyError::new(format!("{p}.tank_pressure_bar"), "must be below the supply pressure"));
    }
    if let Some(r) = s.relief_pressure_bar
        && r <= s.supply_pressure_bar
    {
        errs.push(KeyError::new(
            format!("{p}.relief_pressure_bar"),
            format!("{r} bar must be above the supply pressure {} bar", s.supply_pressure_bar),
        ));
    }
}

/// The make-up circuit `m` (at key path `p`) against the design's supply `s`: the boost line
/// sits between the tank and the supply, and its check valves open above the tank pressure.
pub fn check_makeup(p: &str, m: &MakeUpSpec, s: &SupplySpec, errs: &mut Vec<KeyError>) {
    if m.boost_pressure_bar >= s.supply_pressure_bar {
        errs.push(KeyError::new(
            format!("{p}.boost_pressure_bar"),
            format!(
                "{} bar is not below the supply pressure {} bar: the boost line would feed the actuator instead of the valve",
                m.boost_pressure_bar, s.supply_pressure_bar
            ),
        ));
    }
    if m.boost_pressure_bar - m.cracking_pressure_bar <= s.tank_pressure_bar {
        errs.push(KeyError::new(
            format!("{p}.boost_pressure_bar"),
            format!(
                "{} bar less the cracking pressure {} bar does not rise above the tank pressure {} bar: the check valves would never open before the chamber drains to tank",
                m.boost_pressure_bar, m.cracking_pressure_bar, s.tank_pressure_bar
            ),
        ));
    }
}

/// The filters of controller `c` (at key path `p`): only a digital controller has them, and
/// each frequency lies below its Nyquist frequency 1/(2T).
pub fn check_controller_filters(p: &str, c: &ControllerSpec, errs: &mut Vec<KeyError>) {
    let keys = [
        ("force_low_pass_hz", c.force_low_pass_hz),
        ("acceleration_low_pass_hz", c.acceleration_low_pass_hz),
        ("notch_hz", c.notch_hz),
    ];
    for (key, f) in keys {
        // without a cycle time: its `acts` declaration (study/checks/acts.rs)
        let Some(f) = f.filter(|_| c.cycle_time_s > 0.0) else { continue };
        if f >= 0.5 / c.cycle_time_s {
            errs.push(KeyError::value(
                format!("{p}.{key}"),
                format!(
                    "{f} Hz is not below the controller's Nyquist frequency, {} Hz (a cycle of {} s): a sampled filter cannot act there",
                    crate::study::params::number(0.5 / c.cycle_time_s),
                    crate::study::params::number(c.cycle_time_s)
                ),
            ));
        }
    }
    // `notch_at_hydraulic_mode` with `notch_hz`: its declaration (study/checks/acts.rs)
    if let Some(f) = c.notch_hz
        && c.notch_width_hz >= 2.0 * f
    {
        errs.push(KeyError::value(
            format!("{p}.notch_width_hz"),
            format!(
                "{} Hz is not below twice the notch's centre {f} Hz: it would notch the wave band",
                c.notch_width_hz
            ),
        ));
    }
}

/// Each design's notch (`controller.notch_hz`) above the band of the sea's waves: its lower
/// −3 dB edge above the highest wave frequency the sea is realised with (a notch there would take
/// out the compensating motion itself, which follows the waves).
pub fn check_notches_off_the_waves(sea: &Sea, designs: &[Design], errs: &mut Vec<KeyError>) {
    let top_hz = match sea.kind {
        SeaKind::Jonswap | SeaKind::PiersonMoskowitz => {
            crate::study::build::sea_spectrum(sea).map(|(_, _, hi)| hi / std::f64::consts::TAU)
        }
        SeaKind::Regular => sea.period_s.map(|t| 1.0 / t),
        SeaKind::MruFile | SeaKind::Calm => None,
    };
    let Some(top_hz) = top_hz else { return };
    for (i, d) in designs.iter().enumerate() {
        let c = &d.controller;
        let Some(f) = c.notch_hz.filter(|_| c.cycle_time_s > 0.0) else { continue };
        let edge = f - 0.5 * c.notch_width_hz;
        if edge <= top_hz {
            errs.push(KeyError::new(
                format!("design[{i}]({}).controller.notch_hz", d.head.name),
                format!(
                    "{f} Hz, its lower edge at {edge:.3} Hz (less half of `notch_width_hz`), lies in the band of the sea's waves, up to {top_hz:.3} Hz: it would take out the motion the compensator follows; put it at the actuator's hydraulic mode (`inspect` gives it, or set `notch_at_hydraulic_mode`)"
                ),
            ));
        }
    }
}

/// A count that must be a whole number.
pub fn check_whole(key: &str, v: f64, errs: &mut Vec<KeyError>) {
    if v.fract() != 0.0 {
        errs.push(KeyError::value(key, format!("{v} is not a whole number")));
    }
}

/// The pumps `pu` of design path `p` against its supply `s`.
pub fn check_pump(p: &str, s: &SupplySpec, pu: &PumpSpec, errs: &mut Vec<KeyError>) {
    check_whole(&format!("{p}.pump.count"), pu.count, errs);
    if s.supply_pressure_bar > pu.rated_pressure_bar {
        errs.push(KeyError::new(
            format!("{p}.pump.rated_pressure_bar"),
            format!(
                "the pumps are rated for {} bar and cannot reach the set pressure of {} bar (supply.supply_pressure_bar); choose a pump rated for it or lower the set pressure",
                pu.rated_pressure_bar, s.supply_pressure_bar
            ),
        ));
    }
    if s.kind == SupplyKind::PressureCompensated && pu.droop_bar >= s.supply_pressure_bar - s.tank_pressure_bar {
        errs.push(KeyError::new(
            format!("{p}.pump.droop_bar"),
            format!("{} bar must be below the set pressure over tank", pu.droop_bar),
        ));
    }
}

pub fn check_valve(p: &str, v: &ValveSpec, errs: &mut Vec<KeyError>) {
    let rating = v.rated_flow_lpm.is_some() || v.rated_pressure_drop_bar.is_some();
    let geometry = v.discharge_coefficient.is_some() || v.area_gradient_mm.is_some() || v.spool_stroke_mm.is_some();
    if rating && geometry {
        errs.push(KeyError::new(p, "give either the rating (rated_flow_lpm, rated_pressure_drop_bar) or the geometry (discharge_coefficient, area_gradient_mm, spool_stroke_mm), not both"));
    } else if rating {
        if v.rated_flow_lpm.is_none() || v.rated_pressure_drop_bar.is_none() {
            errs.push(KeyError::new(p, "the rating needs both rated_flow_lpm and rated_pressure_drop_bar"));
        }
    } else if geometry {
        if v.discharge_coefficient.is_none() || v.area_gradient_mm.is_none() || v.spool_stroke_mm.is_none() {
            errs.push(KeyError::new(
                p,
                "the geometry needs discharge_coefficient, area_gradient_mm and spool_stroke_mm",
            ));
        }
    } else {
        errs.push(KeyError::new(format!("{p}.rated_flow_lpm"), "missing value: give the valve rating or its geometry"));
    }
}

pub fn check_cylinder(p: &str, c: &CylinderSpec, errs: &mut Vec<KeyError>) {
    if c.rod_mm >= c.bore_mm {
        errs.push(KeyError::new(
            format!("{p}.rod_mm"),
            format!("{} mm rod does not fit a {} mm bore", c.rod_mm, c.bore_mm),
        ));
    }
    if let Some(r2) = c.second_rod_mm
        && r2 >= c.bore_mm
    {
        errs.push(KeyError::new(format!("{p}.second_rod_mm"), "does not fit the bore"));
    }
}

pub fn check_sea(
    path: &Path,
    sea: &Sea,
    sim: &Simulation,
    errs: &mut Vec<KeyError>,
) -> Option<crate::vessel::MruRecord> {
    // keys the sea's kind does not read: their `acts` declarations (study/checks/acts.rs)
    match sea.kind {
        SeaKind::Jonswap | SeaKind::PiersonMoskowitz => {
            for (k, v) in [("hs_m", sea.hs_m), ("tp_s", sea.tp_s)] {
                if v.is_none() {
                    errs.push(KeyError::new(format!("sea.{k}"), "missing value: a spectral sea needs hs_m and tp_s"));
                }
            }
            if let (Some(lo), Some(hi)) = (sea.omega_min_rad_s, sea.omega_max_rad_s)
                && lo >= hi
            {
                errs.push(KeyError::new("sea.omega_max_rad_s", "must be above omega_min_rad_s"));
            }
        }
        SeaKind::Regular => {
            for (k, v) in [("amplitude_m", sea.amplitude_m), ("period_s", sea.period_s)] {
                if v.is_none() {
                    errs.push(KeyError::new(
                        format!("sea.{k}"),
                        "missing value: a regular sea needs amplitude_m and period_s",
                    ));
                }
            }
        }
        SeaKind::MruFile => match &sea.file {
            None => errs.push(KeyError::new("sea.file", "missing value: path of the MRU record")),
            Some(f) => {
                let p = path.parent().unwrap_or(Path::new(".")).join(f);
                match crate::vessel::MruRecord::read(&p) {
                    Err(e) => errs.push(KeyError::new("sea.file", e.to_string())),
                    Ok(r) => {
                        if r.end_time_s() < sim.duration_s {
                            errs.push(KeyError::new(
                                "sea.file",
                                format!(
                                    "the record ends at {} s, before the simulated {} s",
                                    r.end_time_s(),
                                    sim.duration_s
                                ),
                            ));
                        }
                        return Some(r);
                    }
                }
            }
        },
        SeaKind::Calm => {}
    }
    None
}

pub fn check_design_case(di: usize, d: &Design, c: &Case, errs: &mut Vec<KeyError>) {
    let p = format!("design[{di}]({})", d.head.name);
    let derived = match crate::study::statics::operating_point(d, c) {
        Ok(op) => op,
        Err(e) => {
            errs.push(KeyError::new(&p, format!("with case `{}`: {e}", c.spec.name)));
            return;
        }
    };
    if let Some(a) = &d.accumulator
        && let Err(e) = crate::study::assemble::passive_unit(d, a, &derived)
    {
        let key = if a.precharge_bar.is_some() { "accumulator.precharge_bar" } else { "accumulator" };
        errs.push(KeyError::new(format!("{p}.{key}"), format!("with case `{}`: {e}", c.spec.name)));
    }
    if let Err(e) = crate::study::build::power::supply(d, 0.0) {
        let key = match e {
            SupplyError::BankHoldsNoOil { .. } | SupplyError::Gas(_) => "hpu_accumulator.precharge_bar",
            _ => "pump",
        };
        errs.push(KeyError::new(format!("{p}.{key}"), e.to_string()));
    }
    let available = (d.supply.supply_pressure_bar - d.supply.tank_pressure_bar) * 1e5;
    if derived.static_load_pressure_pa.abs() >= available {
        errs.push(KeyError::new(
            &p,
            format!(
                "with case `{}` ({} t at {} m) the actuator needs a static load pressure of {:.1} bar, at or above the available {:.1} bar (p_s − p_t): it cannot hold the load; lighten the load, enlarge the actuator or raise `supply.supply_pressure_bar`",
                c.spec.name,
                c.load.mass_t,
                c.spec.depth_m,
                derived.static_load_pressure_pa * 1e-5,
                available * 1e-5
            ),
        ));
    }
}

/// Rig-load keys of the other actuator kind are errors.
pub fn check_rig_load(p: &str, cylinder: bool, l: &RawRigLoad, errs: &mut Vec<KeyError>) {
    let wrong: &[(&str, Option<f64>)] = if cylinder {
        &[
            ("inertia_kg_m2", l.inertia_kg_m2),
            ("damping_n_m_s_per_rad", l.damping_n_m_s_per_rad),
            ("stiffness_n_m_per_rad", l.stiffness_n_m_per_rad),
            ("torque_n_m", l.torque_n_m),
        ]
    } else {
        &[
            ("mass_kg", l.mass_kg),
            ("damping_n_s_per_m", l.damping_n_s_per_m),
            ("stiffness_n_per_m", l.stiffness_n_per_m),
            ("force_n", l.force_n),
        ]
    };
    for (k, v) in wrong {
        if v.is_some() {
            errs.push(KeyError::new(
                format!("{p}.load.{k}"),
                format!("does not apply to a {} rig", if cylinder { "cylinder" } else { "motor" }),
            ));
        }
    }
}

/// The actuator's and the load's inertia together: a rig that moves (next to) no mass has no
/// equation of motion. The smallest industrial hydraulic motors have about 1e-4 kg·m² of rotor
/// inertia; a cylinder's piston and rod weigh more than 0.1 kg.
pub fn check_rig_inertia(
    p: &str,
    cylinder: Option<&CylinderSpec>,
    motor: Option<&MotorSpec>,
    l: &RigLoadSpec,
    errs: &mut Vec<KeyError>,
) {
    let (own, least, key, unit) = match (cylinder, motor) {
        (Some(c), _) => (c.moving_mass_kg + l.mass_kg, 0.1, "load.mass_kg", "kg"),
        (None, Some(m)) => (m.inertia_kg_m2 + l.inertia_kg_m2, 1e-4, "load.inertia_kg_m2", "kg·m²"),
        _ => return,
    };
    if own < least {
        errs.push(KeyError::value(
            format!("{p}.{key}"),
            format!(
                "the rig moves {} {unit} with its actuator, less than the {} {unit} any hydraulic actuator has: give the load its mass or inertia",
                crate::study::params::number(own),
                crate::study::params::number(least)
            ),
        ));
    }
}

/// Pairs and ordering in `[design.sizing]`.
pub fn check_sizing(p: &str, s: &SizingSpec, errs: &mut Vec<KeyError>) {
    for (k, v) in
        [("bore_range_mm", &s.bore_range_mm), ("displacement_range_l_per_rad", &s.displacement_range_l_per_rad)]
    {
        if let Some(r) = v
            && (r.len() != 2 || r[0] >= r[1])
        {
            errs.push(KeyError::new(format!("{p}.{k}"), "needs [min, max] with min < max"));
        }
    }
    if let (Some(lo), Some(hi)) = (s.min_supply_pressure_bar, s.max_supply_pressure_bar)
        && lo >= hi
    {
        errs.push(KeyError::new(format!("{p}.max_supply_pressure_bar"), "must be above min_supply_pressure_bar"));
    }
    if s.min_supply_pressure_bar.is_some() != s.max_supply_pressure_bar.is_some() {
        errs.push(KeyError::new(
            format!("{p}.max_supply_pressure_bar"),
            "give both min_supply_pressure_bar and max_supply_pressure_bar (a free supply pressure), or neither (p_s fixed)",
        ));
    }
    for (k, v) in [
        ("catalogue_bores_mm", &s.catalogue_bores_mm),
        ("catalogue_rods_mm", &s.catalogue_rods_mm),
        ("catalogue_displacements_l_per_rad", &s.catalogue_displacements_l_per_rad),
        ("catalogue_valve_flows_lpm", &s.catalogue_valve_flows_lpm),
    ] {
        if let Some(c) = v
            && (c.is_empty() || c.windows(2).any(|w| w[0] >= w[1]))
        {
            errs.push(KeyError::new(format!("{p}.{k}"), "needs at least one size, in increasing order"));
        }
    }
}

/// Bounds and catalogue of one `[[variable]]`.
pub fn check_variable(p: &str, v: &VariableSpec, errs: &mut Vec<KeyError>) {
    if !(v.min.is_finite() && v.max.is_finite() && v.min < v.max) {
        errs.push(KeyError::new(format!("{p}.max"), format!("needs min < max (min {}, max {})", v.min, v.max)));
    }
    // `step` with `values`: the declaration of `values` (study/checks/acts.rs)
    if let Some(step) = v.step
        && v.min < v.max
        && step > v.max - v.min
    {
        errs.push(KeyError::value(
            format!("{p}.step"),
            format!("{step} is longer than the range {} … {}: the variable could only be `min`", v.min, v.max),
        ));
    }
    if let Some(vals) = &v.values
        && (vals.is_empty() || vals.windows(2).any(|w| w[0] >= w[1]) || vals.iter().any(|x| *x < v.min || *x > v.max))
    {
        errs.push(KeyError::new(format!("{p}.values"), "needs at least one value, increasing, within [min, max]"));
    }
}

/// Errs at `key` for every value of `values` that is there twice.
pub(crate) fn unique<T: PartialEq + std::fmt::Debug>(key: &str, values: &[T], errs: &mut Vec<KeyError>) {
    for (i, v) in values.iter().enumerate() {
        if values[..i].contains(v) {
            errs.push(KeyError::value(format!("{key}[{i}]"), format!("{v:?} is listed twice")));
        }
    }
}

/// A search's seas (`<table>.seeds`, `hs_factors`, `tp_factors`): none empty, none twice.
pub(crate) fn check_search_seas(table: &str, seeds: &[u64], hs: &[f64], tp: &[f64], errs: &mut Vec<KeyError>) {
    for (key, n, what) in [
        ("seeds", seeds.len(), "sea seed"),
        ("hs_factors", hs.len(), "H_s factor (1.0 for the study's sea)"),
        ("tp_factors", tp.len(), "T_p factor (1.0 for the study's sea)"),
    ] {
        if n == 0 {
            errs.push(KeyError::value(format!("{table}.{key}"), format!("is empty: give at least one {what}")));
        }
    }
    unique(&format!("{table}.seeds"), seeds, errs);
    unique(&format!("{table}.hs_factors"), hs, errs);
    unique(&format!("{table}.tp_factors"), tp, errs);
}

/// The seas a search scales from `[sea]` (`hs_factors` × `hs_m`, `tp_factors` × `tp_s`) must be
/// seas `[sea]` itself admits: each scaled value inside the declared range of its key.
pub(crate) fn check_scaled_seas(
    table: &str,
    sea: Option<&crate::study::schema::Sea>,
    hs: &[f64],
    tp: &[f64],
    errs: &mut Vec<KeyError>,
) {
    let Some(sea) = sea else { return };
    // the declared ranges of `sea.hs_m` and `sea.tp_s` (schema/tables.rs)
    for (key, base, factors, (lo, hi), unit) in
        [("hs_factors", sea.hs_m, hs, (0.01, 30.0), "m"), ("tp_factors", sea.tp_s, tp, (1.0, 40.0), "s")]
    {
        let Some(base) = base else { continue };
        for (k, f) in factors.iter().enumerate() {
            let v = base * f;
            if !(lo..=hi).contains(&v) {
                errs.push(KeyError::value(
                    format!("{table}.{key}[{k}]"),
                    format!(
                        "{f} × `sea.{}` ({base} {unit}) is {v} {unit}, outside the {lo}–{hi} {unit} a sea may have",
                        if key == "hs_factors" { "hs_m" } else { "tp_s" }
                    ),
                ));
            }
        }
    }
}

/// `[[variable]]` keys that must be distinct.
pub(crate) fn check_variable_keys(variables: &[VariableSpec], errs: &mut Vec<KeyError>) {
    // a key twice in one search: two variables of the same key whose designs overlap (one names
    // no design, or both name the same)
    for (i, v) in variables.iter().enumerate() {
        let overlaps = |w: &VariableSpec| match (&v.design, &w.design) {
            (Some(a), Some(b)) => a == b,
            _ => true,
        };
        if variables[..i].iter().any(|w| w.key == v.key && overlaps(w)) {
            errs.push(KeyError::value(format!("variable[{i}].key"), format!("`{}` is already a variable", v.key)));
        }
    }
}

/// `[optimise] design` or `designs`, one of them; each `[[variable]] design` one of `designs`.
fn check_searched_designs(o: &OptimiseSpec, variables: &[VariableSpec], errs: &mut Vec<KeyError>) {
    // both given: the declaration of `designs` (study/checks/acts.rs)
    if o.design.is_empty() && o.designs.is_empty() {
        errs.push(KeyError::new(
            "optimise.design",
            "missing: name the design to optimise (`design = \"…\"`), or several with `designs = [\"…\", …]`",
        ));
    }
    unique("optimise.designs", &o.designs, errs);
    for (i, v) in variables.iter().enumerate() {
        let Some(d) = &v.design else { continue };
        if o.designs.is_empty() {
            errs.push(KeyError::value(
                format!("variable[{i}].design"),
                "names the design of one search among several: it needs `[optimise] designs`; with one `design` every variable is its",
            ));
        } else if !o.designs.contains(d) {
            errs.push(KeyError::value(
                format!("variable[{i}].design"),
                format!(
                    "`{d}` is not one of `[optimise] designs` ({})",
                    o.designs.iter().map(|d| format!("`{d}`")).collect::<Vec<_>>().join(", ")
                ),
            ));
        }
    }
    // every searched design has a variable
    for d in &o.designs {
        if !variables.iter().any(|v| v.design.as_ref().is_none_or(|own| own == d)) {
            errs.push(KeyError::value("optimise.designs", format!("`{d}` has no [[variable]] to search")));
        }
    }
}

/// Lists of `[optimise]` that must not be empty or hold a value twice, and `[[variable]]` keys
/// that must be distinct.
pub fn check_optimise(o: &OptimiseSpec, variables: &[VariableSpec], errs: &mut Vec<KeyError>) {
    let nonempty = |key: &str, n: usize, what: &str, errs: &mut Vec<KeyError>| {
        if n == 0 {
            errs.push(KeyError::value(format!("optimise.{key}"), format!("is empty: give at least one {what}")));
        }
    };
    check_search_seas("optimise", &o.seeds, &o.hs_factors, &o.tp_factors, errs);
    nonempty("error_levels", o.error_levels.len(), "load-error level (1.0: the start design's)", errs);
    unique("optimise.error_levels", &o.error_levels, errs);
    if let Some(c) = &o.cases {
        nonempty("cases", c.len(), "case (or leave `cases` out for all)", errs);
        unique("optimise.cases", c, errs);
    }
    if let Some(l) = &o.error_limits_m {
        nonempty("error_limits_m", l.len(), "limit", errs);
        unique("optimise.error_limits_m", l, errs);
    }
    if let (Some(w), Some(c)) = (&o.case_weights, &o.cases)
        && w.len() != c.len()
    {
        errs.push(KeyError::value("optimise.case_weights", format!("{} weights for {} cases", w.len(), c.len())));
    }
    if variables.is_empty() {
        errs.push(KeyError::value("variable", "no [[variable]] to optimise: give at least one"));
    }
    check_variable_keys(variables, errs);
    check_searched_designs(o, variables, errs);
}

/// The task list: not empty, no task twice, and each task's table present.
pub fn check_tasks(tasks: &[Task], has: impl Fn(Task) -> bool, errs: &mut Vec<KeyError>) {
    if tasks.is_empty() {
        errs.push(KeyError::value(
            "study.tasks",
            "is empty: give at least one of `simulate`, `inspect`, `size`, `optimise`, `tune`, `bode`, `sweep`, `operability`",
        ));
    }
    unique("study.tasks", tasks, errs);
    for t in tasks {
        if !has(*t) {
            let need = match t {
                Task::Optimise => "an [optimise] table and [[variable]]s",
                Task::Tune => "a [tune] table and [[variable]]s of the controller",
                Task::Bode => "a [bode] table and a [[rig]]",
                Task::Size => "a [design.sizing] table in some design",
                Task::Simulate | Task::Inspect => "a [[design]] (or a [[rig]] for simulate)",
                Task::Sweep => "a [[sweep]]",
                Task::Operability => "an [operability] table",
            };
            errs.push(KeyError::value("study.tasks", format!("`{}` needs {need}", t.name())));
        }
    }
}

/// A scatter's lists: not empty, no sea twice, factors only on a spectral sea.
pub fn check_scatter(sc: &Scatter, sea: Option<&Sea>, errs: &mut Vec<KeyError>) {
    for (k, n) in [("seeds", sc.seeds.len()), ("hs_factors", sc.hs_factors.len()), ("tp_factors", sc.tp_factors.len())]
    {
        if n == 0 {
            errs.push(KeyError::value(format!("scatter.{k}"), "is empty: give at least one"));
        }
    }
    unique("scatter.seeds", &sc.seeds, errs);
    unique("scatter.hs_factors", &sc.hs_factors, errs);
    unique("scatter.tp_factors", &sc.tp_factors, errs);
    let spectral = sea.is_some_and(|s| matches!(s.kind, SeaKind::Jonswap | SeaKind::PiersonMoskowitz));
    if !spectral && (sc.hs_factors.iter().chain(&sc.tp_factors).any(|f| *f != 1.0)) {
        errs.push(KeyError::new(
            "scatter",
            "H_s and T_p factors need a spectral sea (`jonswap` or `pierson-moskowitz`)",
        ));
    }
}

/// A sweep names a design and a case of the study, a key a variable could be, and values.
pub fn check_sweep(p: &str, sw: &SweepSpec, names: &GivenNames, errs: &mut Vec<KeyError>) {
    names.check(Named::Design, format!("{p}.design"), &sw.design, errs);
    names.check(Named::Case, format!("{p}.case"), &sw.case, errs);
    if let Err(e) = crate::study::keypath::KeyPath::parse(&sw.key) {
        errs.push(KeyError::value(format!("{p}.key"), e.to_string()));
    }
    if sw.values.is_empty() {
        errs.push(KeyError::value(format!("{p}.values"), "is empty: give the values to run"));
    }
    if sw.values.iter().any(|v| !v.is_finite()) {
        errs.push(KeyError::value(format!("{p}.values"), "every value must be a finite number"));
    }
    check_name(&format!("{p}.name"), &sw.name, errs);
}

/// A name that becomes an output folder: no slashes, no leading dot.
pub fn check_name(key: &str, name: &str, errs: &mut Vec<KeyError>) {
    if name.is_empty() || name.contains(['/', '\\']) || name == "." || name == ".." || name.starts_with('.') {
        errs.push(KeyError::new(key, format!("`{name}` cannot name an output folder (no slashes, no leading dot)")));
    }
}

/// Warns when the accumulator's gas at mid-stroke is less than the passive cylinder sweeps over
/// the stroke (`stroke_m`, the active cylinder's: the two move together): the gas pressure then
/// changes more than 4.7-fold from one end of the stroke to the other (adiabatic, ((V+S/2)/(V−S/2))^1.4
/// at V = S), or the gas would be compressed to nothing before the end. The report sizes the gas
/// at 5 × the swept volume. With the precharge form, the accumulator's size bounds the gas.
pub fn warn_small_gas(p: &str, a: &AccumulatorSpec, stroke_m: f64) {
    let swept_l = std::f64::consts::PI / 4.0 * (a.passive_bore_mm * 1e-3).powi(2) * stroke_m * 1e3;
    let (key, gas_l, what) = match (a.gas_volume_l, a.accumulator_volume_l) {
        (Some(v), _) => ("gas_volume_l", v, "of gas at mid-stroke"),
        (None, Some(v)) => ("accumulator_volume_l", v, "of accumulator (the gas at mid-stroke is less)"),
        _ => return,
    };
    if gas_l >= swept_l {
        return;
    }
    let consequence = if gas_l <= 0.5 * swept_l {
        "the gas would be compressed to nothing before the end of the stroke".to_string()
    } else {
        // adiabatic pressure ratio between the stroke's ends
        let ratio = ((gas_l + 0.5 * swept_l) / (gas_l - 0.5 * swept_l)).powf(1.4);
        format!("the gas pressure changes {ratio:.1}-fold from one end of the stroke to the other (adiabatic)")
    };
    crate::study::params::warn(
        &format!("{p}.accumulator.{key}"),
        &format!(
            "{gas_l} L {what} against the {swept_l:.1} L the passive cylinder sweeps ({} mm bore × {stroke_m} m stroke): {consequence}; the report sizes the gas at 5 × the swept volume",
            a.passive_bore_mm
        ),
    );
}

/// An accumulator is given by its mid-stroke gas volume or by its precharge and size, not both.
pub fn check_accumulator(p: &str, a: &AccumulatorSpec, errs: &mut Vec<KeyError>) {
    let k = |key: &str| format!("{p}.accumulator.{key}");
    match (a.gas_volume_l, a.precharge_bar, a.accumulator_volume_l) {
        (Some(_), None, None) | (None, Some(_), Some(_)) => {}
        (None, None, None) => errs.push(KeyError::value(
            k("gas_volume_l"),
            "missing: give `gas_volume_l` (at mid-stroke) or `precharge_bar` with `accumulator_volume_l`",
        )),
        // the gas given twice: the declaration of `gas_volume_l` (study/checks/acts.rs)
        (Some(_), _, _) => {}
        (None, Some(_), None) => {
            errs.push(KeyError::value(k("accumulator_volume_l"), "missing: the precharge needs the accumulator's size"))
        }
        (None, None, Some(_)) => {
            errs.push(KeyError::value(k("precharge_bar"), "missing: the accumulator's size needs its precharge"))
        }
    }
    if a.precharge_temperature_k.is_some() && a.precharge_bar.is_none() {
        errs.push(KeyError::value(k("precharge_temperature_k"), "without `precharge_bar`"));
    }
}

//! Checks of the `tune` task: its `[tune]` table and its controller `[[variable]]`s.

use crate::study::checks::{check_search_seas, check_variable_keys, unique};
use crate::study::model::{Case, Design};
use crate::study::params::KeyError;
use crate::study::schema::{CONTROLLER_HARDWARE_KEYS, TUNABLE_PREFIXES, Task, TuneSpec, UncertaintySpec, VariableSpec};

/// What the tune task is given, checked before any work.
pub struct TuneInputs<'a> {
    pub tune: &'a TuneSpec,
    pub variables: &'a [VariableSpec],
    pub designs: &'a [Design],
    pub cases: &'a [Case],
    pub tasks: &'a [Task],
    pub uncertainty: Option<&'a UncertaintySpec>,
    /// Whether the study has an `[operability]` table (a tune on the site needs it).
    pub has_operability: bool,
}

/// The designs `tune` fits: `[tune] designs`, or every design.
pub fn tuned_designs(t: &TuneSpec, designs: &[Design]) -> Vec<String> {
    t.designs.clone().unwrap_or_else(|| designs.iter().map(|d| d.head.name.clone()).collect())
}

/// Refuses a `[tune]` that cannot fit a controller: no controller variable, a hardware key, a
/// design or case that is not there, empty lists, robust tuning without as-built plants.
pub fn check_tune(i: &TuneInputs, errs: &mut Vec<KeyError>) {
    let t = i.tune;
    if i.tasks.contains(&Task::Optimise) && i.tasks.contains(&Task::Tune) {
        errs.push(KeyError::value(
            "study.tasks",
            "`optimise` and `tune` both read the [[variable]]s (hardware and controller, or the controller alone): run them as two studies",
        ));
    }
    // the variables are the tune task's only when it runs (a study may keep its [tune] table
    // while it optimises hardware)
    let runs = i.tasks.contains(&Task::Tune);
    if runs && i.variables.is_empty() {
        errs.push(KeyError::value(
            "variable",
            "`tune` needs at least one [[variable]] of the controller (e.g. `controller.kp_v_per_m`, `controller.kd_v_s_per_m`, `controller.tension_gain`, `controller.acceleration_low_pass_hz`)",
        ));
    }
    for (k, v) in i.variables.iter().enumerate().filter(|_| runs) {
        if let Some((_, why)) = CONTROLLER_HARDWARE_KEYS.iter().find(|(key, _)| *key == v.key) {
            errs.push(KeyError::value(format!("variable[{k}].key"), format!("`{}`: {why}", v.key)));
            continue;
        }
        if !TUNABLE_PREFIXES.iter().any(|p| v.key.starts_with(p)) {
            errs.push(KeyError::value(
                format!("variable[{k}].key"),
                format!(
                    "`{}` is not a controller key: `tune` fits the controller only (keys {}), the hardware stays fixed; the `optimise` task changes hardware",
                    v.key,
                    TUNABLE_PREFIXES.iter().map(|p| format!("`{p}*`")).collect::<Vec<_>>().join(", ")
                ),
            ));
        }
    }
    for (k, v) in i.variables.iter().enumerate() {
        if v.design.is_some() {
            errs.push(KeyError::value(
                format!("variable[{k}].design"),
                "`tune` fits every tuned design's controller with the same variables (`tune.designs` chooses the designs); a variable of one design belongs to `[optimise] designs`",
            ));
        }
    }
    check_variable_keys(i.variables, errs);
    check_search_seas("tune", &t.seeds, &t.hs_factors, &t.tp_factors, errs);
    match t.objective {
        crate::study::schema::OptimiseObjective::Energy => errs.push(KeyError::value(
            "tune.objective",
            "`tune` fits the controller for the load error (`load-error`) or the site's operability (`operability`); the energy is the `optimise` task's",
        )),
        crate::study::schema::OptimiseObjective::Operability if !i.has_operability => errs.push(KeyError::value(
            "tune.objective",
            "judges every candidate on the site's record: the study needs an [operability] table (a `record` or `occurrences`, and its criteria)",
        )),
        crate::study::schema::OptimiseObjective::Operability if is_robust(t, i.uncertainty) => errs.push(KeyError::value(
            "tune.robust",
            "a tune on the site judges the nominal plant in the frequency domain; set `robust = false`, or tune for the load error",
        )),
        _ => {}
    }
    let have_designs: Vec<String> = i.designs.iter().map(|d| d.head.name.clone()).collect();
    let have_cases: Vec<String> = i.cases.iter().map(|c| c.spec.name.clone()).collect();
    for (key, what, given, have) in
        [("designs", "design", &t.designs, &have_designs), ("cases", "case", &t.cases, &have_cases)]
    {
        let Some(list) = given else { continue };
        if list.is_empty() {
            errs.push(KeyError::value(
                format!("tune.{key}"),
                format!("is empty: name a {what}, or leave `{key}` out for all"),
            ));
        }
        unique(&format!("tune.{key}"), list, errs);
        for (k, n) in list.iter().enumerate().filter(|(_, n)| !have.contains(n)) {
            let known = have.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ");
            errs.push(KeyError::value(
                format!("tune.{key}[{k}]"),
                format!("no {what} named `{n}`; the study has {known}"),
            ));
        }
    }
    if t.keep_untuned {
        for d in tuned_designs(t, i.designs) {
            let twin = untuned_name(&d);
            if i.designs.iter().any(|x| x.head.name == twin) {
                errs.push(KeyError::value(
                    "tune.keep_untuned",
                    format!("the design given to `{d}` would be kept as `{twin}`, a name the study already uses"),
                ));
            }
        }
    }
    match (t.robust, i.uncertainty) {
        (Some(true), None) => errs.push(KeyError::value(
            "tune.robust",
            "needs an [uncertainty] table: the as-built plants to judge each controller on",
        )),
        (_, Some(u)) if t.validation_samples > 0 && t.validation_seed == u.seed => errs.push(KeyError::value(
            "tune.validation_seed",
            format!("{} is `[uncertainty] seed`: the validation must draw plants the search never saw", u.seed),
        )),
        _ => {}
    }
    if t.validation_samples > 0 && (i.uncertainty.is_none() || t.robust == Some(false)) {
        errs.push(KeyError::value(
            "tune.validation_samples",
            "re-evaluates a robust tuning on fresh as-built plants: it needs an [uncertainty] table and a robust tune",
        ));
    }
}

/// Whether the tuning judges candidates on the as-built plants.
pub fn is_robust(t: &TuneSpec, uncertainty: Option<&UncertaintySpec>) -> bool {
    t.robust.unwrap_or(uncertainty.is_some())
}

/// The name the design as given keeps beside its tuned copy (`keep_untuned`).
pub fn untuned_name(design: &str) -> String {
    format!("{design}-as-given")
}

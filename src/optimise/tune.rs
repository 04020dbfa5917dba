//! Fitting each design's controller: the optimiser on controller keys only, one design at a
//! time, the hardware fixed; and the study with the fitted controllers (`tuned.toml`).

use super::OptimiseError;
use super::variables::Variable;
use crate::study::Study;
use crate::study::checks::tune::{is_robust, tuned_designs, untuned_name};

/// The study the optimiser is given to tune `design`: the study itself with an `[optimise]`
/// of that design, objective the load error (robust when `[tune]` asks).
pub fn study_for(study: &Study, design: &str) -> Result<Study, OptimiseError> {
    let t = study.tune.as_ref().ok_or_else(|| OptimiseError::Setting {
        file: study.path.clone(),
        key: "tune".into(),
        message: "the `tune` task needs a [tune] table".into(),
    })?;
    let mut s = study.clone();
    s.optimise = Some(t.optimise_spec(design, is_robust(t, study.uncertainty.as_ref())));
    Ok(s)
}

/// The designs the `tune` task fits, in order.
pub fn designs(study: &Study) -> Vec<String> {
    study.tune.as_ref().map(|t| tuned_designs(t, &study.designs)).unwrap_or_default()
}

/// The study document with each design's controller set to its fitted values `fitted` (design,
/// values of the study's variables in order): the `tune` task removed from the task list (a
/// study of `tune` alone becomes a `simulate`), `[tune]` and the variables dropped, and with
/// `keep_untuned` each design as given kept beside its tuned copy as `<name>-as-given`.
pub fn tuned_document(study: &Study, fitted: &[(String, Vec<f64>)]) -> Result<toml::Table, OptimiseError> {
    let bad = |key: String, message: String| OptimiseError::Setting { file: study.path.clone(), key, message };
    let keep = study.tune.as_ref().is_some_and(|t| t.keep_untuned);
    let vars: Vec<Variable> = study
        .variables
        .iter()
        .enumerate()
        .map(|(i, v)| {
            Variable::of(v, study.catalogues.get(i).and_then(Option::as_ref))
                .map_err(|e| bad(format!("variable[{i}].key"), e.to_string()))
        })
        .collect::<Result<_, _>>()?;
    let mut doc = study.document.clone();
    for (design, x) in fitted {
        if keep && let Some(toml::Value::Array(entries)) = doc.get_mut("design") {
            let at = entries
                .iter()
                .position(|e| e.get("name").and_then(|n| n.as_str()) == Some(design.as_str()))
                .ok_or_else(|| bad("tune.designs".into(), format!("no design named `{design}`")))?;
            let mut given = entries[at].clone();
            if let Some(t) = given.as_table_mut() {
                t.insert("name".into(), toml::Value::String(untuned_name(design)));
            }
            entries.insert(at, given);
        }
        for (v, &value) in vars.iter().zip(x) {
            v.set(&mut doc, design, value).map_err(|e| bad("variable".into(), e.to_string()))?;
        }
    }
    doc.remove("tune");
    doc.remove("variable");
    if let Some(toml::Value::Table(meta)) = doc.get_mut("study")
        && let Some(toml::Value::Array(tasks)) = meta.get_mut("tasks")
    {
        tasks.retain(|t| t.as_str() != Some("tune"));
        if tasks.is_empty() {
            tasks.push("simulate".into());
        }
    }
    Ok(doc)
}

/// One design's tuning: the optimiser's outcome and the controller it chose.
#[derive(Debug, Clone)]
pub struct TunedDesign {
    pub design: String,
    pub outcome: super::Outcome,
    /// The chosen values of the study's variables, in order: the search's best feasible
    /// candidate; when none is feasible, the best of those that meet every constraint some
    /// candidate meets (the ones no candidate meets, [`Self::relaxed`], set aside), and when
    /// none does either, the one that violates the constraints least (never worse than the
    /// controller as given, which is a candidate).
    pub chosen: Vec<f64>,
    /// The row of the outcome chosen (`None`: the start, when nothing was evaluated).
    pub chosen_row: Option<usize>,
    /// Whether the chosen controller meets every constraint.
    pub feasible: bool,
    /// The constraints no candidate met, set aside to choose among the rest (empty when a
    /// candidate is feasible).
    pub relaxed: Vec<String>,
}

impl TunedDesign {
    /// From an optimisation of the design's controller.
    pub fn from_outcome(design: &str, outcome: super::Outcome) -> Self {
        let level = outcome.levels.first();
        let feasible = level.is_some_and(|l| l.feasible);
        let mut chosen_row = level.and_then(|l| l.best);
        let mut relaxed = Vec::new();
        if !feasible && let Some(l) = level {
            if let Some((row, names)) = best_meeting_the_meetable(&outcome.rows, &l.level) {
                chosen_row = Some(row);
                relaxed = names;
            }
        }
        let chosen = match chosen_row {
            Some(b) => outcome.rows[b].eval.x.clone(),
            None => outcome.rows.first().map(|r| r.eval.x.clone()).unwrap_or_default(),
        };
        TunedDesign { design: design.to_string(), outcome, chosen, chosen_row, feasible, relaxed }
    }

    /// The evaluation of the controller as given (the search's start).
    pub fn start(&self) -> Option<&super::evaluate::Evaluation> {
        self.outcome.rows.first().map(|r| &r.eval)
    }

    /// The evaluation of the chosen controller.
    pub fn best(&self) -> Option<&super::evaluate::Evaluation> {
        match self.chosen_row {
            Some(b) => Some(&self.outcome.rows[b].eval),
            None => self.start(),
        }
    }
}

/// Where no candidate is feasible: the constraints that no evaluated candidate meets, and the
/// row of least objective among those that meet every other constraint (and the load-error
/// limit); `None` when no candidate has figures or none meets the others. A constraint nobody
/// meets then does not decide between candidates that differ in what they can meet.
fn best_meeting_the_meetable(rows: &[super::Row], level: &super::search::Level) -> Option<(usize, Vec<String>)> {
    use super::evaluate::Status;
    let judged: Vec<(usize, &super::evaluate::Evaluation)> = rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r.eval.status != Status::Failed && r.eval.metrics.is_some())
        .map(|(i, r)| (i, &r.eval))
        .collect();
    let (_, first) = judged.first()?;
    // violated by every judged candidate (a checkpoint without the names gives none)
    let unmet: Vec<String> = first
        .violations
        .iter()
        .map(|(n, _)| n.clone())
        .filter(|n| judged.iter().all(|(_, e)| e.violations.iter().any(|(m, _)| m == n)))
        .collect();
    if unmet.is_empty() {
        return None;
    }
    let within_limit =
        |e: &super::evaluate::Evaluation| level.limit_m.is_none_or(|l| e.metrics.is_some_and(|m| m.load_error_m <= l));
    judged
        .iter()
        .filter(|(_, e)| e.violations.iter().all(|(n, _)| unmet.contains(n)) && within_limit(e))
        .filter_map(|(i, e)| level.objective(e).map(|o| (*i, o)))
        .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
        .map(|(i, _)| (i, unmet))
}

#[cfg(test)]
mod tests {
    use super::best_meeting_the_meetable;
    use crate::optimise::evaluate::{Evaluation, Metrics, Status};
    use crate::optimise::search::{Level, Row};
    use crate::study::schema::OptimiseObjective;

    fn row(load_error_m: f64, violations: &[(&str, f64)]) -> Row {
        let m = Metrics {
            load_error_m,
            load_error_rms_m: load_error_m,
            load_error_peak_m: 3.0 * load_error_m,
            tip_error_rms_m: 0.0,
            pump_energy_kwh: 1.0,
            installed_power_kw: 1.0,
            peak_pressure_bar: 300.0,
            min_pressure_bar: 20.0,
            stroke_fraction: 0.0,
            peak_pump_flow_lpm: 100.0,
            stability_margin: 1.0,
            loop_damping_ratio: -0.05,
            min_supply_pressure_bar: None,
            precharge_ratio: None,
            site: None,
        };
        Row {
            eval: Evaluation {
                x: vec![load_error_m],
                status: if violations.is_empty() { Status::Ok } else { Status::Constraint },
                reason: String::new(),
                metrics: Some(m),
                violation: violations.iter().map(|v| v.1).sum(),
                violations: violations.iter().map(|(n, v)| (n.to_string(), *v)).collect(),
                site_cases: Vec::new(),
            },
            level: 0,
            phase: "swarm",
        }
    }

    fn level() -> Level {
        Level {
            index: 0,
            objective: OptimiseObjective::LoadError,
            limit_m: None,
            min_operability: None,
            energy_ref: 1.0,
            error_ref: 1.0,
            penalty: 10.0,
        }
    }

    /// Every candidate breaks the loop-damping constraint; the least violation belongs to a
    /// candidate that also breaks the pressure limit with a poor load error. The rule sets the
    /// constraint nobody meets aside and takes the best of those meeting every other.
    #[test]
    fn a_constraint_no_candidate_meets_does_not_decide() {
        let rows = vec![
            row(0.50, &[("loop stability", 0.09)]),
            row(0.11, &[("loop stability", 0.001), ("pressure", 0.002)]),
            row(0.03, &[("loop stability", 0.08)]),
            row(0.02, &[("loop stability", 0.07), ("cavitation", 0.5)]),
        ];
        let least_violating =
            rows.iter().enumerate().min_by(|a, b| a.1.eval.violation.total_cmp(&b.1.eval.violation)).map(|(i, _)| i);
        assert_eq!(least_violating, Some(1), "the old rule's choice");
        let (chosen, relaxed) = best_meeting_the_meetable(&rows, &level()).unwrap();
        assert_eq!(chosen, 2);
        assert_eq!(relaxed, vec!["loop stability".to_string()]);
        // a constraint one candidate meets is not set aside: nothing is relaxed then
        let mut met = rows.clone();
        met.push(row(0.9, &[("pressure", 0.1)]));
        assert_eq!(best_meeting_the_meetable(&met, &level()), None);
    }
}

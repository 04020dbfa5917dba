//! Fitting each design's controller: the optimiser on controller keys only, one design at a
//! time, the hardware fixed; and the study with the fitted controllers (`tuned.toml`).

use super::OptimiseError;
use super::variables::Variable;
use crate::study::Study;
use crate::study::check_tune::{is_robust, tuned_designs, untuned_name};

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
        .map(|(i, v)| Variable::new(v).map_err(|e| bad(format!("variable[{i}].key"), e.to_string())))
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
    /// The chosen values of the study's variables, in order: the search's best candidate — the
    /// best feasible one, or when none is feasible the one that violates the constraints least
    /// (never worse than the controller as given, which is a candidate).
    pub chosen: Vec<f64>,
    /// Whether the chosen controller meets every constraint.
    pub feasible: bool,
}

impl TunedDesign {
    /// From an optimisation of the design's controller.
    pub fn from_outcome(design: &str, outcome: super::Outcome) -> Self {
        let level = outcome.levels.first();
        let feasible = level.is_some_and(|l| l.feasible);
        let chosen = match level.and_then(|l| l.best) {
            Some(b) => outcome.rows[b].eval.x.clone(),
            None => outcome.rows.first().map(|r| r.eval.x.clone()).unwrap_or_default(),
        };
        TunedDesign { design: design.to_string(), outcome, chosen, feasible }
    }

    /// The evaluation of the controller as given (the search's start).
    pub fn start(&self) -> Option<&super::evaluate::Evaluation> {
        self.outcome.rows.first().map(|r| &r.eval)
    }

    /// The evaluation of the chosen controller.
    pub fn best(&self) -> Option<&super::evaluate::Evaluation> {
        match self.outcome.levels.first().and_then(|l| l.best) {
            Some(b) => Some(&self.outcome.rows[b].eval),
            None => self.start(),
        }
    }
}

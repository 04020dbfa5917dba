//! `sweep`: one key of a study set to each of a list of values, one run of a design on a case
//! per value, and the figure a sweep is for (`sweeps.csv`, `sweeps.json`, a plot per sweep).

use super::{Selection, simulate};
use crate::study::Study;
use crate::study::keypath::KeyPath;
use crate::study::schema::SweepSpec;
use crate::system::summary::json_path;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// One point of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepPoint {
    /// The key's value.
    pub value: f64,
    /// The metric (unscaled, the unit of `summary.json`), mean over the seas; `None` when a run
    /// diverged or the value was refused.
    pub metric: Option<f64>,
    pub stable: bool,
    /// Why the point has no metric.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

/// A finished sweep.
#[derive(Debug, Clone, Serialize)]
pub struct Sweep {
    pub name: String,
    pub design: String,
    pub case: String,
    pub key: String,
    pub metric: String,
    #[serde(skip)]
    pub spec: SweepSpec,
    pub points: Vec<SweepPoint>,
}

/// The point of `value`: the study with the key set, run; a refused value or a diverged run
/// is recorded, not raised.
fn point(study: &Study, sw: &SweepSpec, key: &KeyPath, value: f64) -> SweepPoint {
    let failed = |reason: String| SweepPoint { value, metric: None, stable: false, reason: Some(reason) };
    let mut doc = study.document.clone();
    if let Err(e) = key.set(&mut doc, &sw.design, value) {
        return failed(e.to_string());
    }
    let edited = match crate::study::from_document(&study.path, doc) {
        Ok(s) => s,
        Err(e) => return failed(format!("the value is refused: {}", e.brief())),
    };
    let sel = Selection { design: Some(sw.design.clone()), case: Some(sw.case.clone()) };
    let runs = match simulate(&edited, &sel, false) {
        Ok(r) => r,
        Err(e) => return failed(e.to_string()),
    };
    if let Some(bad) = runs.iter().find(|f| !f.result.stable) {
        return failed(bad.result.reason.as_ref().map_or_else(|| "unstable".into(), ToString::to_string));
    }
    let values: Vec<f64> = runs.iter().filter_map(|f| json_path(&f.summary_json(), &sw.metric)).collect();
    if values.len() != runs.len() || values.is_empty() {
        return failed(format!("`{}` is not a number of the summary", sw.metric));
    }
    SweepPoint { value, metric: Some(values.iter().sum::<f64>() / values.len() as f64), stable: true, reason: None }
}

/// Checks every `[[sweep]]` before any work: each value set into its key must keep to the
/// key's own declaration (the key exists, is a number and the value is in its range; a rule
/// across keys that a value breaks fails only that point), and the metric must
/// be a number of the summary that design on that case writes (found from a run of a few
/// output rows). The first failure of each sweep is reported with its key.
pub fn check(study: &Study) -> Result<(), crate::study::StudyError> {
    use crate::study::params::KeyError;
    let mut errors = Vec::new();
    for (i, sw) in study.sweeps.iter().enumerate() {
        let Ok(key) = KeyPath::parse(&sw.key) else { continue };
        let mut first: Option<Study> = None;
        for &v in &sw.values {
            let mut doc = study.document.clone();
            if let Err(e) = key.set(&mut doc, &sw.design, v) {
                errors.push(KeyError::value(format!("sweep[{i}]({}).key", sw.name), e.to_string()));
                break;
            }
            match crate::study::from_document(&study.path, doc) {
                Ok(s) => {
                    first.get_or_insert(s);
                }
                Err(e) => {
                    if let Err(own) = e.own_value_errors() {
                        errors.push(KeyError::value(
                            format!("sweep[{i}]({}).values", sw.name),
                            format!("{v} set into `{}` is refused: {own}", sw.key),
                        ));
                        break;
                    }
                }
            }
        }
        // a run of a few rows gives the summary's shape for this design and case
        if let Some(s) = first
            && let Some(f) = super::short_run(&s, &sw.design, &sw.case)
            && json_path(&f.summary_json(), &sw.metric).is_none()
        {
            errors.push(KeyError::value(
                format!("sweep[{i}]({}).metric", sw.name),
                format!(
                    "`{}` is not a number of the summary.json of `{}` on `{}` (e.g. `load_error_m.rms`, `pump_energy_kwh`; see a run's summary.json)",
                    sw.metric, sw.design, sw.case
                ),
            ));
        }
    }
    if errors.is_empty() { Ok(()) } else { Err(crate::study::StudyError { file: study.path.clone(), errors }) }
}

/// Runs every `[[sweep]]` of the study, its points in parallel.
///
/// # Errors
/// A key that cannot be followed, or [`super::RunsError::Interrupted`] after a stop request.
pub fn sweep(study: &Study) -> Result<Vec<Sweep>, super::RunsError> {
    let points = sweep_points(study, &|_| true)?;
    Ok(assemble(study, points.into_iter().map(|p| p.point).collect()))
}

/// One point of one sweep, numbered over every point of every sweep (the unit a shard runs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UnitPoint {
    /// Position over every point of every sweep, in study order.
    pub index: usize,
    /// The sweep's name.
    pub sweep: String,
    pub point: SweepPoint,
}

/// The (sweep, value) of every point of every sweep, in order.
pub fn units(study: &Study) -> Vec<(usize, f64)> {
    study.sweeps.iter().enumerate().flat_map(|(i, sw)| sw.values.iter().map(move |&v| (i, v))).collect()
}

/// Runs the points whose unit index `keep` accepts, in parallel; in unit order.
///
/// # Errors
/// As [`sweep`].
pub fn sweep_points(study: &Study, keep: &(dyn Fn(usize) -> bool + Sync)) -> Result<Vec<UnitPoint>, super::RunsError> {
    let keys: Vec<KeyPath> = study.sweeps.iter().map(|sw| KeyPath::parse(&sw.key)).collect::<Result<_, _>>()?;
    let todo: Vec<(usize, (usize, f64))> = units(study).into_iter().enumerate().filter(|(k, _)| keep(*k)).collect();
    let points = todo
        .into_par_iter()
        .map(|(index, (i, v))| {
            let sw = &study.sweeps[i];
            UnitPoint { index, sweep: sw.name.clone(), point: point(study, sw, &keys[i], v) }
        })
        .collect();
    if crate::interrupt::requested() {
        return Err(super::RunsError::Interrupted);
    }
    Ok(points)
}

/// The sweeps from every point of every sweep, in unit order.
///
/// # Panics
/// When `points` is not one per unit.
pub fn assemble(study: &Study, points: Vec<SweepPoint>) -> Vec<Sweep> {
    assert_eq!(points.len(), units(study).len(), "one point per unit");
    let mut points = points.into_iter();
    study
        .sweeps
        .iter()
        .map(|sw| Sweep {
            name: sw.name.clone(),
            design: sw.design.clone(),
            case: sw.case.clone(),
            key: sw.key.clone(),
            metric: sw.metric.clone(),
            spec: sw.clone(),
            points: points.by_ref().take(sw.values.len()).collect(),
        })
        .collect()
}

/// `sweeps.csv`: one row per point of every sweep.
pub fn csv(sweeps: &[Sweep]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["sweep", "design", "case", "key", "value", "metric", "metric_value", "stable", "reason"])
        .expect("in-memory");
    for s in sweeps {
        for p in &s.points {
            w.write_record([
                s.name.as_str(),
                &s.design,
                &s.case,
                &s.key,
                &p.value.to_string(),
                &s.metric,
                &p.metric.map(|m| m.to_string()).unwrap_or_default(),
                if p.stable { "true" } else { "false" },
                p.reason.as_deref().unwrap_or(""),
            ])
            .expect("in-memory");
        }
    }
    w.into_inner().expect("in-memory")
}

//! `tune`: fits each design's controller with the optimiser (the hardware fixed) and writes
//! `tune/<design>/` (the optimiser's outputs), `tune.csv`, `tune.json` and `tuned.toml`, the
//! study with the fitted controllers, which the study's later tasks then run.

use crate::optimise::tune::{self, TunedDesign};
use crate::optimise::{self, RunOptions};
use crate::output::{format_number, json_bytes, write_atomic};
use crate::study::Study;
use serde_json::json;
use std::path::Path;

/// What `tune` found, and the study with the fitted controllers.
pub struct Tuned {
    pub designs: Vec<TunedDesign>,
    pub study: Study,
}

/// Where a design's tuning writes its optimiser outputs (and its checkpoint).
pub fn design_folder(out: &Path, design: &str) -> std::path::PathBuf {
    out.join("tune").join(design)
}

/// Tunes every design of the study in turn, writes the outputs into `out`, and gives the tuned
/// study (checked as any study is). Returns the lines to print.
pub fn tune_study(study: &Study, out: &Path, opts: &RunOptions) -> crate::Result<(Tuned, Vec<String>)> {
    let mut lines = Vec::new();
    let mut designs = Vec::new();
    for d in tune::designs(study) {
        let s = tune::study_for(study, &d)?;
        let folder = design_folder(out, &d);
        let (o, l) = super::optimise::optimise_study(&s, &folder, opts)?;
        if o.interrupted {
            return Err(crate::Error::Interrupted(format!("while tuning `{d}`: {}", l.join("; "))));
        }
        let t = TunedDesign::from_outcome(&d, o);
        // a tune that could judge no candidate has nothing to keep: the reasons, and nothing written
        if t.outcome.rows.iter().all(|r| r.eval.metrics.is_none()) {
            let mut reasons: Vec<String> = Vec::new();
            for r in &t.outcome.rows {
                if !reasons.contains(&r.eval.reason) {
                    reasons.push(r.eval.reason.clone());
                }
            }
            let shown: Vec<String> = reasons.iter().take(3).cloned().collect();
            return Err(crate::Error::Failed(format!(
                "tuning `{d}`: every one of its {} candidates failed, the design as given among them, so no controller was fitted and nothing was written; {}{}",
                t.outcome.rows.len(),
                shown.join("; "),
                if reasons.len() > 3 { format!(" (and {} other reasons)", reasons.len() - 3) } else { String::new() }
            )));
        }
        lines.push(describe(&t, &study.variables.iter().map(|v| v.key.clone()).collect::<Vec<_>>()));
        designs.push(t);
    }
    let fitted: Vec<(String, Vec<f64>)> = designs.iter().map(|t| (t.design.clone(), t.chosen.clone())).collect();
    let doc = tune::tuned_document(study, &fitted)?;
    let mut tuned = crate::study::from_document(&study.path, doc.clone())?;
    // the report of the run is of the study as written (its text and its task list), with the
    // tuned values in its parameter tables
    tuned.source = study.source.clone();
    tuned.meta.tasks = study.meta.tasks.clone();
    let head = format!(
        "# Written by `heavecomp tune` from {}: the study with each design's controller as `tune`\n# fitted it (tune.json, tune/<design>/), the hardware as given. `heavecomp run` runs its tasks.\n",
        study.file_name()
    );
    // its data files found from where it is written
    let mut written = doc.clone();
    crate::study::relocate::relocate(&mut written, &study.path, out);
    let text = toml::to_string(&written).map_err(|e| crate::Error::Failed(e.to_string()))?;
    write_atomic(&out.join("tuned.toml"), format!("{head}{text}").as_bytes())?;
    write_atomic(&out.join("tune.csv"), &csv(study, &designs))?;
    write_atomic(&out.join("tune.json"), &json_bytes(&summary(study, &designs)))?;
    lines.push(format!("tuned study: {}", out.join("tuned.toml").display()));
    Ok((Tuned { designs, study: tuned }, lines))
}

fn describe(t: &TunedDesign, keys: &[String]) -> String {
    let vars: Vec<String> = keys.iter().zip(&t.chosen).map(|(k, v)| format!("{k} = {}", format_number(*v))).collect();
    let Some((s, b)) = t.start().and_then(|e| e.metrics).zip(t.best().and_then(|e| e.metrics)) else {
        return format!("tuned {}: no candidate could be evaluated; kept as given ({})", t.design, vars.join(", "));
    };
    let reason = t.best().map_or("", |e| e.reason.as_str());
    let verdict = if t.feasible {
        String::new()
    } else if t.relaxed.is_empty() {
        format!(" — NO FEASIBLE CONTROLLER: the least-violating one ({reason})")
    } else {
        format!(
            " — NO FEASIBLE CONTROLLER: no candidate meets the {} constraint; the best meeting every other ({reason})",
            t.relaxed.join(", ")
        )
    };
    if let (Some(a), Some(z)) = (s.site, b.site) {
        return format!(
            "tuned {} on the site: operability (cells the screening decides) {:.1} % → {:.1} %, pump energy {:.2} → {:.2} kWh per operating hour, least loop damping {:.3} → {:.3}{verdict}; {}",
            t.design,
            100.0 * a.operability,
            100.0 * z.operability,
            s.pump_energy_kwh,
            b.pump_energy_kwh,
            s.loop_damping_ratio,
            b.loop_damping_ratio,
            vars.join(", ")
        );
    }
    format!(
        "tuned {}: load error {:.4} m → {:.4} m ({:+.1} %), least loop damping {:.3} → {:.3}{verdict}; {}",
        t.design,
        s.load_error_m,
        b.load_error_m,
        (b.load_error_m / s.load_error_m - 1.0) * 100.0,
        s.loop_damping_ratio,
        b.loop_damping_ratio,
        vars.join(", ")
    )
}

/// One row per design and variable: as given, tuned, bounds; then the figures of both.
fn csv(study: &Study, designs: &[TunedDesign]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["design", "key", "as_given", "tuned", "min", "max", "feasible"]).expect("in-memory");
    for t in designs {
        let start = t.start().map(|e| e.x.clone()).unwrap_or_default();
        for (i, v) in study.variables.iter().enumerate() {
            w.write_record([
                t.design.clone(),
                v.key.clone(),
                start.get(i).map(|x| format_number(*x)).unwrap_or_default(),
                format_number(t.chosen[i]),
                format_number(v.min),
                format_number(v.max),
                t.feasible.to_string(),
            ])
            .expect("in-memory");
        }
    }
    w.into_inner().expect("in-memory")
}

fn summary(study: &Study, designs: &[TunedDesign]) -> serde_json::Value {
    let keys: Vec<String> = study.variables.iter().map(|v| v.key.clone()).collect();
    let vars = |x: &[f64]| -> serde_json::Map<String, serde_json::Value> {
        keys.iter().cloned().zip(x.iter().map(|v| json!(v))).collect()
    };
    json!({
        "study": study.file_name(),
        "robust": study.tune.as_ref().map(|t| crate::study::checks::tune::is_robust(t, study.uncertainty.as_ref())),
        "designs": designs.iter().map(|t| {
            let mut d = json!({
                "design": t.design,
                "feasible": t.feasible,
                "evaluations": t.outcome.rows.len(),
                "runs_per_evaluation": t.outcome.runs_per_evaluation,
                "as_given": t.start().map(|e| json!({"variables": vars(&e.x), "metrics": e.metrics, "status": e.status, "reason": e.reason})),
                "tuned": t.best().map(|e| json!({"variables": vars(&e.x), "metrics": e.metrics, "status": e.status, "reason": e.reason})),
                "validation": t.outcome.validation,
                "folder": format!("tune/{}", t.design),
            });
            // the constraints no candidate met, set aside to choose the tuned controller
            if !t.relaxed.is_empty() {
                d["relaxed_constraints"] = json!(t.relaxed);
            }
            d
        }).collect::<Vec<_>>(),
    })
}

/// The checkpoint of `design`'s tuning (kept when a run is interrupted).
pub fn checkpoint(out: &Path, design: &str) -> std::path::PathBuf {
    optimise::checkpoint_path(&design_folder(out, design))
}

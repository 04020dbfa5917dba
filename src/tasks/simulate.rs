//! `simulate`: every design × load case (and every rig), in parallel, with outputs per run.

use crate::output::{csv_bytes, json_bytes, write_atomic};
use crate::study::Study;
use crate::study::build::{self, AnyRig, AnySystem};
use crate::system::{RunResult, run};
use rayon::prelude::*;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

/// One finished run.
#[derive(Debug, Clone)]
pub struct Finished {
    pub design: String,
    /// Load case; `None` for a rig.
    pub case: Option<String>,
    pub result: RunResult,
}

impl Finished {
    /// Output folder relative to the study output.
    pub fn folder(&self) -> PathBuf {
        match &self.case {
            Some(c) => Path::new(&self.design).join(c),
            None => PathBuf::from(&self.design),
        }
    }
}

/// Which runs to do.
#[derive(Debug, Clone, Default)]
pub struct Selection {
    pub design: Option<String>,
    pub case: Option<String>,
}

#[allow(clippy::large_enum_variant)] // a few jobs per study, moved once
enum Job<'a> {
    Heave { design: &'a str, case: &'a str, sys: AnySystem },
    Rig { name: &'a str, rig: AnyRig, duration_s: f64 },
}

/// Runs the selected design × case combinations and rigs. Errors only for a bad selection.
pub fn simulate(study: &Study, sel: &Selection, progress: bool) -> Result<Vec<Finished>, String> {
    let duration = study.simulation.duration_s;
    let mut jobs = Vec::new();
    let tip = build::tip_table(study, duration);
    for d in &study.designs {
        if sel.design.as_ref().is_some_and(|n| n != &d.head.name) {
            continue;
        }
        for c in &study.cases {
            if sel.case.as_ref().is_some_and(|n| n != &c.spec.name) {
                continue;
            }
            jobs.push(Job::Heave { design: &d.head.name, case: &c.spec.name, sys: build::system(d, c, tip.clone())? });
        }
    }
    for r in &study.rigs {
        if sel.design.as_ref().is_some_and(|n| n != &r.head.name) || sel.case.is_some() {
            continue;
        }
        jobs.push(Job::Rig {
            name: &r.head.name,
            rig: build::rig(r),
            duration_s: r.head.duration_s.unwrap_or(duration),
        });
    }
    if jobs.is_empty() {
        return Err(format!(
            "nothing selected: designs {:?}, cases {:?}, rigs {:?}",
            study.designs.iter().map(|d| &d.head.name).collect::<Vec<_>>(),
            study.cases.iter().map(|c| &c.spec.name).collect::<Vec<_>>(),
            study.rigs.iter().map(|r| &r.head.name).collect::<Vec<_>>()
        ));
    }
    let bar = if progress { indicatif::ProgressBar::new(jobs.len() as u64) } else { indicatif::ProgressBar::hidden() };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{spinner} simulating {pos}/{len} runs [{elapsed_precise}] {wide_bar}")
            .unwrap(),
    );
    let out: Vec<Finished> = jobs
        .into_par_iter()
        .map(|job| {
            let f = match job {
                Job::Heave { design, case, sys } => {
                    let s = build::run_settings(study, duration);
                    let result = match &sys {
                        AnySystem::Translational(p) => run(p, &s),
                        AnySystem::Rotational(p) => run(p, &s),
                    };
                    Finished { design: design.into(), case: Some(case.into()), result }
                }
                Job::Rig { name, rig, duration_s } => {
                    let s = build::run_settings(study, duration_s);
                    let result = match &rig {
                        AnyRig::Cylinder(p) => run(p, &s),
                        AnyRig::Motor(p) => run(p, &s),
                    };
                    Finished { design: name.into(), case: None, result }
                }
            };
            bar.inc(1);
            f
        })
        .collect();
    bar.finish_and_clear();
    Ok(out)
}

/// `summary.json` of a run, with its names.
pub fn summary_value(f: &Finished) -> Value {
    let mut m = serde_json::Map::new();
    m.insert("design".into(), json!(f.design));
    if let Some(c) = &f.case {
        m.insert("case".into(), json!(c));
    }
    for (k, v) in &f.result.summary {
        m.insert(k.clone(), v.clone());
    }
    Value::Object(m)
}

/// Writes `timeseries.csv` and `summary.json` of every run, and `runs.csv` with one line per
/// run, under `out`.
pub fn write(out: &Path, runs: &[Finished]) -> std::io::Result<()> {
    for f in runs {
        let dir = out.join(f.folder());
        write_atomic(&dir.join("timeseries.csv"), &csv_bytes(&f.result.columns, &f.result.rows))?;
        write_atomic(&dir.join("summary.json"), &json_bytes(&summary_value(f)))?;
    }
    let cols = [
        "design",
        "case",
        "stable",
        "tip_error_rms_m",
        "tip_error_min_m",
        "tip_error_max_m",
        "load_error_rms_m",
        "load_error_min_m",
        "load_error_max_m",
        "pump_energy_kwh",
        "mean_pump_power_kw",
        "peak_pressure_bar",
        "peak_flow_lpm",
        "energy_closure_error",
    ];
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(cols).expect("in-memory");
    for f in runs {
        let s = &f.result;
        let g = |p: &[&str]| {
            s.summary.get(p[0]).map(|_| crate::output::format_number(s.summary_f64(p))).unwrap_or_default()
        };
        w.write_record([
            f.design.clone(),
            f.case.clone().unwrap_or_default(),
            s.stable.to_string(),
            g(&["tip_error_m", "rms"]),
            g(&["tip_error_m", "min"]),
            g(&["tip_error_m", "max"]),
            g(&["load_error_m", "rms"]),
            g(&["load_error_m", "min"]),
            g(&["load_error_m", "max"]),
            g(&["pump_energy_kwh"]),
            g(&["mean_pump_power_kw"]),
            g(&["peak_pressure_bar"]),
            g(&["peak_flow_lpm"]),
            g(&["energy_closure_error"]),
        ])
        .expect("in-memory");
    }
    write_atomic(&out.join("runs.csv"), &w.into_inner().expect("in-memory"))
}

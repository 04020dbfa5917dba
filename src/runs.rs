//! Every design × load case of a study (and every rig), run in parallel: the batch behind
//! `simulate`, `compare` and `run`.

use crate::study::Study;
use crate::study::build::{self, AnyRig, AnySystem};
use crate::system::{RunResult, run};
use rayon::prelude::*;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// One finished run.
#[derive(Debug, Clone)]
pub struct Finished {
    pub design: String,
    /// Load case; `None` for a rig.
    pub case: Option<String>,
    pub result: RunResult,
}

/// `summary.json` of a run: its names and its summary.
#[derive(Serialize)]
struct Record<'a> {
    design: &'a str,
    #[serde(skip_serializing_if = "Option::is_none")]
    case: Option<&'a str>,
    #[serde(flatten)]
    summary: &'a crate::system::RunSummary,
}

impl Finished {
    /// `summary.json` of the run (keys sorted).
    pub fn summary_json(&self) -> serde_json::Value {
        let r = Record { design: &self.design, case: self.case.as_deref(), summary: &self.result.summary };
        serde_json::to_value(r).expect("a summary of plain values")
    }

    /// The heave figures, for a heave-compensation run.
    pub fn heave(&self) -> Option<&crate::system::HeaveFigures> {
        self.result.summary.heave()
    }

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

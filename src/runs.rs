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
pub fn simulate(study: &Study, sel: &Selection, progress: bool) -> crate::Result<Vec<Finished>> {
    let names = |v: Vec<&String>| v.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ");
    let designs =
        || names(study.designs.iter().map(|d| &d.head.name).chain(study.rigs.iter().map(|r| &r.head.name)).collect());
    if let Some(n) = &sel.design
        && study.design(n).is_none()
        && !study.rigs.iter().any(|r| &r.head.name == n)
    {
        return Err(crate::Error::Invalid(format!(
            "{}: no design or rig named `{n}`; the study has {}",
            study.path.display(),
            designs()
        )));
    }
    if let Some(n) = &sel.case
        && study.case(n).is_none()
    {
        return Err(crate::Error::Invalid(format!(
            "{}: no case named `{n}`; the study has {}",
            study.path.display(),
            names(study.cases.iter().map(|c| &c.spec.name).collect())
        )));
    }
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
            let sys = build::system(d, c, tip.clone()).map_err(crate::Error::Failed)?;
            jobs.push(Job::Heave { design: &d.head.name, case: &c.spec.name, sys });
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
        return Err(crate::Error::Invalid(format!(
            "{}: nothing to simulate for this selection: designs and rigs {}; a rig has no case",
            study.path.display(),
            designs()
        )));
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
                    let band = sea_band_hz(study);
                    let result = match &sys {
                        AnySystem::Translational(p) => run_heave(p, &s, band),
                        AnySystem::Rotational(p) => run_heave(p, &s, band),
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

/// Frequencies (Hz) where the response to the study's sea is narrow-band enough to look like a
/// sustained oscillation: half to twice the peak frequency of a spectral sea, ±25 % around a
/// regular wave; `None` for a calm sea or a measured record.
fn sea_band_hz(study: &Study) -> Option<(f64, f64)> {
    use crate::study::schema::SeaKind;
    let sea = study.sea.as_ref()?;
    match sea.kind {
        SeaKind::Jonswap | SeaKind::PiersonMoskowitz => sea.tp_s.map(|tp| (0.5 / tp, 2.0 / tp)),
        SeaKind::Regular => sea.period_s.map(|t| (0.8 / t, 1.25 / t)),
        SeaKind::Calm | SeaKind::MruFile => None,
    }
}

/// Runs a heave system and adds what the run says about the closed loop's linear modes (see
/// [`crate::analysis::oscillation::oscillation_warnings`]) to its warnings.
fn run_heave<A: crate::hydraulics::Actuator + Clone>(
    sys: &crate::system::HeaveSystem<A>,
    settings: &crate::system::RunSettings,
    sea_band_hz: Option<(f64, f64)>,
) -> RunResult {
    use crate::analysis::modes;
    let mut r = run(sys, settings);
    let extra = match modes::heave_modes(sys) {
        Err(e) => vec![format!("linear analysis: {e}")],
        Ok(m) => {
            let velocity = r.columns[8];
            let column = |state: &str| -> Option<(&'static str, Vec<f64>)> {
                let name = match state.split('.').next()? {
                    "suspension" | "tension" => "cable_tension_kn",
                    "actuator" => velocity,
                    "power" => "valve_command_v",
                    "passive" => "gas_pressure_bar",
                    _ => return None,
                };
                r.try_column(name).map(|x| (name, x))
            };
            crate::analysis::oscillation::oscillation_warnings(&m, &r.column("time_s"), &column, sea_band_hz)
        }
    };
    if let crate::system::PlantFigures::Heave(h) = &mut r.summary.figures {
        h.warnings.extend(extra);
    }
    r
}

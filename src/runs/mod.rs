//! Every design × load case of a study (and every rig), run in parallel: the batch behind
//! `simulate`, `compare` and `run`.

pub mod shard;
pub mod sweep;

use crate::crane::tip_table::TipTable;
use crate::study::Study;
use crate::study::assemble;
use crate::study::assemble::AnySystem;
use crate::study::build::BuildError;
use crate::study::build::{self, AnyRig};
use crate::system::{Plant, RunResult, run_observed};
use rayon::prelude::*;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// One finished run.
#[derive(Debug)]
pub struct Finished {
    pub design: String,
    /// Load case; `None` for a rig.
    pub case: Option<String>,
    /// The sea of the study's `[scatter]` (its label); `None`: the study's one sea.
    pub sea: Option<String>,
    pub result: RunResult,
    /// The figures over the as-built samples of `[uncertainty]`, when the study has one.
    pub spread: Option<crate::analysis::spread::Spread>,
}

/// `summary.json` of a run: its names and its summary.
#[derive(Serialize)]
struct Record<'a> {
    design: &'a str,
    #[serde(skip_serializing_if = "Option::is_none")]
    case: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    sea: Option<&'a str>,
    #[serde(flatten)]
    summary: &'a crate::system::RunSummary,
    #[serde(skip_serializing_if = "Option::is_none")]
    uncertainty: Option<&'a crate::analysis::spread::Spread>,
}

impl Finished {
    /// `summary.json` of the run (keys sorted).
    pub fn summary_json(&self) -> serde_json::Value {
        let r = Record {
            design: &self.design,
            case: self.case.as_deref(),
            sea: self.sea.as_deref(),
            summary: &self.result.summary,
            uncertainty: self.spread.as_ref(),
        };
        serde_json::to_value(r).expect("a summary of plain values")
    }

    /// The heave figures, for a heave-compensation run.
    pub fn heave(&self) -> Option<&crate::system::HeaveFigures> {
        self.result.summary.heave()
    }

    /// Output folder relative to the study output.
    pub fn folder(&self) -> PathBuf {
        let base = match &self.case {
            Some(c) => Path::new(&self.design).join(c),
            None => PathBuf::from(&self.design),
        };
        match &self.sea {
            Some(s) => base.join(s),
            None => base,
        }
    }

    /// `design/case` or `design/case/sea`, for messages.
    pub fn label(&self) -> String {
        self.folder().display().to_string()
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
    Heave {
        design: &'a str,
        case: &'a str,
        sea: Option<String>,
        sys: AnySystem,
    },
    /// As-built sample `sample` of the heave run `of` (an index into the jobs).
    Sample {
        of: usize,
        sample: usize,
        sys: AnySystem,
    },
    Rig {
        name: &'a str,
        rig: AnyRig,
        duration_s: f64,
    },
}

/// Why a selection of runs cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunsError {
    #[error("{}: no design or rig named `{name}`; the study has {known}", file.display())]
    NoSuchDesign { file: PathBuf, name: String, known: String },
    #[error("{}: no case named `{name}`; the study has {known}", file.display())]
    NoSuchCase { file: PathBuf, name: String, known: String },
    #[error("{}: nothing to simulate for this selection: designs and rigs {known}; a rig has no case", file.display())]
    NothingSelected { file: PathBuf, known: String },
    /// A design cannot be built on a case (the nominal plant; a failing as-built sample is a
    /// failed sample, not an error).
    #[error(transparent)]
    Build(#[from] BuildError),
    /// A sweep's key that cannot be followed.
    #[error(transparent)]
    KeyPath(#[from] crate::study::keypath::KeyPathError),
    /// A stop request ([`crate::interrupt`]) cut the runs short: nothing of them is returned.
    #[error("the runs were stopped before they ended (Ctrl-C); nothing of them was written")]
    Interrupted,
}

impl RunsError {
    /// Whether the selection (the input) is at fault, not the work.
    pub fn is_invalid_input(&self) -> bool {
        !matches!(self, RunsError::Build(_) | RunsError::Interrupted)
    }
}

/// A run of a few output rows of `design` on `case`, on the study's one sea (and one as-built
/// plant when it has `[uncertainty]`):
/// what a summary of that design and case holds, for checking a metric before any work.
/// `None` when the design or case cannot be run.
pub fn short_run(study: &Study, design: &str, case: &str) -> Option<Finished> {
    let mut s = study.clone();
    s.simulation.duration_s = (5.0 * s.simulation.output_interval_s).max(0.05);
    s.scatter = None;
    s.operability = None;
    // one as-built plant keeps the summary's `uncertainty` figures in its shape
    if let Some(u) = &mut s.uncertainty {
        u.samples = 1;
    }
    let sel = Selection { design: Some(design.to_string()), case: Some(case.to_string()) };
    simulate(&s, &sel, false).ok()?.into_iter().next()
}

/// Runs the selected design × case combinations and rigs. Errors only for a bad selection.
pub fn simulate(study: &Study, sel: &Selection, progress: bool) -> Result<Vec<Finished>, RunsError> {
    let mut plan = plan(study, sel)?;
    let (ids, failed) = (plan.ids(), std::mem::take(&mut plan.failed_samples));
    let done = run_jobs(study, plan, &|_| true, progress)?;
    Ok(join(study, &ids, &failed, done.into_iter().map(|(_, d)| d).collect()))
}

/// The runs of a selection, built and in order: each heave run followed by its as-built
/// samples, then the rigs; and the samples whose plant cannot be built.
pub struct Plan<'a> {
    jobs: Vec<Job<'a>>,
    /// (job index of the nominal run, sample, why it cannot be built).
    pub failed_samples: Vec<(usize, usize, String)>,
}

/// What one planned job is: how a shard's result is matched to the plan.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, serde::Deserialize)]
pub struct JobId {
    /// Position in the plan.
    pub index: usize,
    pub design: String,
    /// Load case; `None` for a rig.
    pub case: Option<String>,
    /// The sea of the `[scatter]`, by its label.
    pub sea: Option<String>,
    /// For an as-built sample: the sample's number and the job index of its nominal run.
    pub sample: Option<(usize, usize)>,
}

impl Plan<'_> {
    /// Every job's identity, in plan order.
    pub fn ids(&self) -> Vec<JobId> {
        let mut ids: Vec<JobId> = Vec::with_capacity(self.jobs.len());
        for (index, j) in self.jobs.iter().enumerate() {
            let id = match j {
                Job::Heave { design, case, sea, .. } => JobId {
                    index,
                    design: design.to_string(),
                    case: Some(case.to_string()),
                    sea: sea.clone(),
                    sample: None,
                },
                Job::Sample { of, sample, .. } => {
                    let nominal = &ids[*of];
                    JobId { index, sample: Some((*sample, *of)), ..nominal.clone() }
                }
                Job::Rig { name, .. } => JobId { index, design: name.to_string(), case: None, sea: None, sample: None },
            };
            ids.push(id);
        }
        ids
    }

    /// Whether the plan holds a component rig (its runs are not divided into shards).
    pub fn has_rigs(&self) -> bool {
        self.jobs.iter().any(|j| matches!(j, Job::Rig { .. }))
    }
}

/// Plans the selected design × case combinations (on every sea of the scatter, with every
/// as-built sample) and rigs: every system built, nothing run. Errors only for a bad selection
/// or a nominal plant that cannot be built.
pub fn plan<'a>(study: &'a Study, sel: &Selection) -> Result<Plan<'a>, RunsError> {
    let names = |v: Vec<&String>| v.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ");
    let designs =
        || names(study.designs.iter().map(|d| &d.head.name).chain(study.rigs.iter().map(|r| &r.head.name)).collect());
    if let Some(n) = &sel.design
        && study.design(n).is_none()
        && !study.rigs.iter().any(|r| &r.head.name == n)
    {
        return Err(RunsError::NoSuchDesign { file: study.path.clone(), name: n.clone(), known: designs() });
    }
    if let Some(n) = &sel.case
        && study.case(n).is_none()
    {
        return Err(RunsError::NoSuchCase {
            file: study.path.clone(),
            name: n.clone(),
            known: names(study.cases.iter().map(|c| &c.spec.name).collect()),
        });
    }
    let duration = study.simulation.duration_s;
    let mut jobs = Vec::new();
    let mut failed_samples: Vec<(usize, usize, String)> = Vec::new();
    // one crane-tip table per sea of the scatter (or the study's one sea)
    let seas: Vec<(Option<String>, Study, TipTable)> = study
        .seas()
        .into_iter()
        .map(|sc| match sc {
            Some(sc) => {
                let on = study.on_sea(&sc);
                let tip = build::tip_table(&on, duration);
                (Some(sc.label()), on, tip)
            }
            None => (None, study.clone(), build::tip_table(study, duration)),
        })
        .collect();
    for d in &study.designs {
        if sel.design.as_ref().is_some_and(|n| n != &d.head.name) {
            continue;
        }
        for c in &study.cases {
            if sel.case.as_ref().is_some_and(|n| n != &c.spec.name) {
                continue;
            }
            for (sea, on_sea, tip) in &seas {
                if crate::interrupt::requested() {
                    return Err(RunsError::Interrupted);
                }
                let sys = assemble::system(on_sea, d, c, tip.clone())?;
                let of = jobs.len();
                jobs.push(Job::Heave { design: &d.head.name, case: &c.spec.name, sea: sea.clone(), sys });
                if let Some(u) = &study.uncertainty {
                    for draw in u.draws() {
                        let (db, cb, sb) = u.as_built(&draw, d, c, &study.sensors);
                        // a sample that cannot be built is a sample that failed, not an error
                        match assemble::system_as_built(on_sea, (&db, &cb, &sb), (d, c), tip.clone()) {
                            Ok(sys) => jobs.push(Job::Sample { of, sample: draw.index, sys }),
                            Err(e) => failed_samples.push((of, draw.index, e.to_string())),
                        }
                    }
                }
            }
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
        return Err(RunsError::NothingSelected { file: study.path.clone(), known: designs() });
    }
    Ok(Plan { jobs, failed_samples })
}

/// Runs the jobs of `plan` whose index `keep` accepts, in parallel; their outcomes in plan
/// order with their indices.
pub fn run_jobs(
    study: &Study,
    plan: Plan<'_>,
    keep: &(dyn Fn(usize) -> bool + Sync),
    progress: bool,
) -> Result<Vec<(usize, JobOutcome)>, RunsError> {
    let duration = study.simulation.duration_s;
    let jobs: Vec<(usize, Job)> = plan.jobs.into_iter().enumerate().filter(|(i, _)| keep(*i)).collect();
    // progress in simulated time over all runs, milliseconds
    let total_ms: f64 = jobs
        .iter()
        .map(|(_, j)| match j {
            Job::Heave { .. } | Job::Sample { .. } => duration,
            Job::Rig { duration_s, .. } => *duration_s,
        })
        .sum::<f64>()
        * 1e3;
    let n_runs = jobs.len();
    let bar = if progress { indicatif::ProgressBar::new(total_ms as u64) } else { indicatif::ProgressBar::hidden() };
    bar.set_style(
        indicatif::ProgressStyle::with_template(&format!(
            "{{spinner}} simulating {n_runs} runs: {{msg}} [{{elapsed_precise}}, {{eta}} left] {{wide_bar}}"
        ))
        .unwrap(),
    );
    let tick = |dt_s: f64| {
        bar.inc((dt_s * 1e3) as u64);
        bar.set_message(format!("{:.0} of {:.0} simulated s", bar.position() as f64 * 1e-3, total_ms * 1e-3));
    };
    let done: Vec<(usize, JobOutcome)> = jobs
        .into_par_iter()
        .map(|(index, job)| {
            let outcome = match job {
                Job::Heave { design, case, sea, sys } => {
                    let s = build::run_settings(study, duration);
                    let band = sea_band_hz(study);
                    let result = match &sys {
                        AnySystem::Translational(p) => run_heave(p, &s, band, &tick),
                        AnySystem::Rotational(p) => run_heave(p, &s, band, &tick),
                    };
                    JobOutcome::Run(Finished {
                        design: design.into(),
                        case: Some(case.into()),
                        sea,
                        result,
                        spread: None,
                    })
                }
                Job::Sample { of, sample, sys } => {
                    let s = build::run_settings(study, duration);
                    let r = match &sys {
                        AnySystem::Translational(p) => run_observed(p, &s, p.initial_state(), &tick),
                        AnySystem::Rotational(p) => run_observed(p, &s, p.initial_state(), &tick),
                    };
                    JobOutcome::Sample { of, figures: crate::analysis::spread::SampleFigures::of(sample, &r.summary) }
                }
                Job::Rig { name, rig, duration_s } => {
                    let s = build::run_settings(study, duration_s);
                    let result = match &rig {
                        AnyRig::Cylinder(p) => run_observed(p, &s, p.initial_state(), &tick),
                        AnyRig::Motor(p) => run_observed(p, &s, p.initial_state(), &tick),
                    };
                    JobOutcome::Run(Finished { design: name.into(), case: None, sea: None, result, spread: None })
                }
            };
            (index, outcome)
        })
        .collect();
    bar.finish_and_clear();
    if crate::interrupt::requested() {
        return Err(RunsError::Interrupted);
    }
    Ok(done)
}

/// The finished runs from every job's outcome (`done`, in plan order: the plan `ids`), the
/// samples joined to their nominal run in sample order with those that could not be built
/// (`failed_samples`), and each run's spread over them.
///
/// # Panics
/// When `done` is not one outcome per id of the kind the id names.
pub fn join(
    study: &Study,
    ids: &[JobId],
    failed_samples: &[(usize, usize, String)],
    done: Vec<JobOutcome>,
) -> Vec<Finished> {
    assert_eq!(ids.len(), done.len(), "one outcome per planned job");
    let mut out: Vec<Finished> = Vec::new();
    let mut index_of_job = Vec::new();
    let mut samples: Vec<Vec<crate::analysis::spread::SampleFigures>> = Vec::new();
    for d in done {
        match d {
            JobOutcome::Run(f) => {
                index_of_job.push(Some(out.len()));
                out.push(f);
                samples.push(Vec::new());
            }
            JobOutcome::Sample { of, figures } => {
                index_of_job.push(None);
                let k = index_of_job[of].expect("a sample follows its run");
                samples[k].push(figures);
            }
        }
    }
    for (of, sample, e) in failed_samples {
        let k = index_of_job[*of].expect("a sample follows its run");
        samples[k].push(crate::analysis::spread::SampleFigures::failed(
            *sample,
            format!("the as-built plant cannot be built: {e}"),
        ));
    }
    if let Some(u) = &study.uncertainty {
        for (f, mut s) in out.iter_mut().zip(samples) {
            if f.case.is_some() {
                s.sort_by_key(|x| x.sample);
                f.spread = Some(crate::analysis::spread::Spread::of(s, u.statistic));
            }
        }
    }
    out
}

/// What one job gave.
#[allow(clippy::large_enum_variant)] // one per job, moved once
pub enum JobOutcome {
    Run(Finished),
    /// An as-built sample's figures; `of` is the job index of its nominal run.
    Sample {
        of: usize,
        figures: crate::analysis::spread::SampleFigures,
    },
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
    tick: &(dyn Fn(f64) + Sync),
) -> RunResult {
    use crate::analysis::oscillation::oscillation_warnings;
    let mut r = run_observed(sys, settings, sys.initial_state(), tick);
    let extra = match crate::analysis::sampled_modes::running_loop_modes(sys) {
        Err(e) => vec![format!("linear analysis: {e}")],
        Ok(m) => {
            let velocity = r.columns[8];
            // the check looks at the last 30 % of the run: read only that (a long run's rows
            // live in a file)
            let from = (0.69 * r.rows.len() as f64) as usize;
            let column = |state: &str| -> Option<(&'static str, Vec<f64>)> {
                let name = match state.split('.').next()? {
                    "suspension" | "tension" => "cable_tension_kn",
                    "actuator" => velocity,
                    "power" => "valve_command_v",
                    "passive" => "gas_pressure_bar",
                    _ => return None,
                };
                r.read_column(name, from).and_then(|x| x.ok()).map(|x| (name, x))
            };
            match r.read_column("time_s", from) {
                // rows start at t = 0
                Some(Ok(t)) => {
                    oscillation_warnings(&m, (0.0, t.last().copied().unwrap_or(0.0)), &t, &column, sea_band_hz)
                }
                Some(Err(e)) => vec![format!("oscillation check skipped: cannot read back the rows: {e}")],
                None => Vec::new(),
            }
        }
    };
    if let crate::system::PlantFigures::Heave(h) = &mut r.summary.figures {
        h.warnings.extend(extra);
    }
    r
}

/// One design on one case over the seas it ran on: means over the seas of the errors and the
/// energy, the largest power, pressure and stroke (as the optimiser combines a candidate's
/// runs).
#[derive(Debug, Clone)]
pub struct CaseMean<'a> {
    pub design: &'a str,
    pub case: &'a str,
    pub runs: Vec<&'a Finished>,
    /// Every run stable.
    pub stable: bool,
    pub load_error_rms_m: f64,
    pub load_error_peak_m: f64,
    pub tip_error_rms_m: f64,
    pub pump_energy_kwh: f64,
    pub peak_pump_power_kw: f64,
    pub peak_pressure_bar: f64,
    pub stroke_used_m: Option<f64>,
}

/// The heave runs grouped by design and case (in the order they first appear), each group
/// combined over its seas.
pub fn case_means(runs: &[Finished]) -> Vec<CaseMean<'_>> {
    let mut groups: Vec<(&str, &str, Vec<&Finished>)> = Vec::new();
    for f in runs {
        let (Some(c), Some(_)) = (f.case.as_deref(), f.heave()) else { continue };
        match groups.iter_mut().find(|(d, k, _)| *d == f.design && *k == c) {
            Some(g) => g.2.push(f),
            None => groups.push((&f.design, c, vec![f])),
        }
    }
    groups
        .into_iter()
        .map(|(design, case, runs)| {
            let h: Vec<&crate::system::HeaveFigures> = runs.iter().filter_map(|f| f.heave()).collect();
            let n = h.len() as f64;
            let mean = |f: fn(&crate::system::HeaveFigures) -> f64| h.iter().map(|x| f(x)).sum::<f64>() / n;
            let max =
                |f: fn(&crate::system::HeaveFigures) -> f64| h.iter().map(|x| f(x)).fold(f64::NEG_INFINITY, f64::max);
            let strokes: Vec<f64> = h.iter().filter_map(|x| x.stroke_used_m()).collect();
            CaseMean {
                design,
                case,
                stable: runs.iter().all(|f| f.result.stable),
                load_error_rms_m: mean(|x| x.load_error_m.rms),
                load_error_peak_m: mean(|x| x.load_error_peak_m()),
                tip_error_rms_m: mean(|x| x.tip_error_m.rms),
                pump_energy_kwh: runs.iter().map(|f| f.result.summary.pump_energy_kwh).sum::<f64>() / n,
                peak_pump_power_kw: max(|x| x.peak_pump_power_kw),
                peak_pressure_bar: max(|x| x.peak_pressure_bar),
                stroke_used_m: (!strokes.is_empty()).then(|| strokes.iter().copied().fold(f64::NEG_INFINITY, f64::max)),
                runs,
            }
        })
        .collect()
}

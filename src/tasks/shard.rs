//! Shards: the independent runs of a study divided for a batch engine. `run --shard K/N` (and
//! `compare` and `simulate` with `--shard`) runs every K-th of the operability units, of the
//! simulated runs (every design × case × sea and every as-built sample) and of the sweep points,
//! and writes only its part: `part-K-of-N.json` and, for the runs' time series,
//! `part-K-of-N.rows`. `merge` ([`super::merge`]) checks the parts and writes exactly the files
//! the unsharded command writes.

use super::operability;
use crate::Error;
use crate::analysis::spread::SampleFigures;
use crate::energy::EnergyAccount;
use crate::numerics::digest::Fnv1a;
use crate::operability::assess::UnitResult;
use crate::output::{json_bytes, write_atomic, write_atomic_with};
use crate::runs::sweep::{Sweep, UnitPoint};
use crate::runs::{Finished, JobId, JobOutcome, Selection};
use crate::study::Study;
use crate::study::schema::{Task, TimeseriesFormat};
use crate::system::{Divergence, RunSummary};
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};

pub use crate::runs::shard::{NotAShard, Shard};

/// The version of the part format this heavecomp writes and reads.
pub const PART_FORMAT: u32 = 4;

/// The command a part was run by: what `merge` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PartCommand {
    /// `run`: the study's tasks, figures and report.
    Run,
    /// `compare`: the runs, `compare.md`, `compare.csv` and the comparison figure.
    Compare,
    /// `simulate`: the runs of the selection.
    Simulate,
}

/// A shard's partial result: the study it belongs to (its text and where it was), what it was
/// run on (digests of the hourly record and of the whole resolved study), which shard, and
/// its share of each task's units.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Part {
    /// Format marker: [`PART_FORMAT`].
    pub heavecomp_part: u32,
    pub command: PartCommand,
    /// `simulate --design/--case`.
    pub selection: (Option<String>, Option<String>),
    /// The time series' format the command ran with (the study's or `--format`).
    pub timeseries_format: TimeseriesFormat,
    /// The study file as given, and its absolute path (relative paths in it resolve from there).
    pub study: PathBuf,
    pub study_absolute: PathBuf,
    /// The study text as read: every part of one run holds the same.
    pub source: String,
    /// The FNV-1a digest of the hourly record's bytes (a study with a `record`).
    pub record_digest: Option<String>,
    /// The FNV-1a digest of the resolved study (every value, table and file it read).
    pub work_digest: String,
    pub shard: usize,
    pub shards: usize,
    /// The operability units of the whole study, and this shard's results.
    pub units: usize,
    pub results: Vec<UnitResult>,
    /// This shard's simulated runs.
    pub runs: Option<RunsShare>,
    /// This shard's sweep points.
    pub sweeps: Option<SweepsShare>,
}

/// A shard's simulated runs: their records, and their rows in a file beside the part.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RunsShare {
    /// Jobs of the whole plan.
    pub jobs: usize,
    /// The rows file's name, in the part's folder: little-endian f64, the runs' rows one after
    /// the other in record order.
    pub rows_file: String,
    pub rows_bytes: u64,
    pub rows_digest: String,
    pub records: Vec<JobRecord>,
}

/// One job's result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
#[allow(clippy::large_enum_variant)] // one per job, read once
pub enum JobRecord {
    /// A nominal run: everything of its [`crate::system::RunResult`] but the rows.
    Run {
        id: JobId,
        columns: Vec<String>,
        rows: usize,
        summary: RunSummary,
        stable: bool,
        reason: Option<Divergence>,
        energy: EnergyAccount,
        steps: u64,
    },
    /// An as-built sample's figures (non-finite values as text).
    Sample { id: JobId, figures: ExactSample },
}

impl JobRecord {
    pub(super) fn id(&self) -> &JobId {
        match self {
            JobRecord::Run { id, .. } | JobRecord::Sample { id, .. } => id,
        }
    }
}

/// A float that JSON carries exactly, non-finite ones included ("NaN", "inf", "-inf").
#[derive(Debug, Clone, Copy)]
pub struct ExactF64(pub f64);

impl PartialEq for ExactF64 {
    fn eq(&self, other: &Self) -> bool {
        self.0.to_bits() == other.0.to_bits() || (self.0.is_nan() && other.0.is_nan())
    }
}

impl Serialize for ExactF64 {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self.0 {
            v if v.is_finite() => s.serialize_f64(v),
            v if v.is_nan() => s.serialize_str("NaN"),
            v if v > 0.0 => s.serialize_str("inf"),
            _ => s.serialize_str("-inf"),
        }
    }
}

impl<'de> Deserialize<'de> for ExactF64 {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Either {
            Number(f64),
            Text(String),
        }
        match Either::deserialize(d)? {
            Either::Number(v) => Ok(ExactF64(v)),
            Either::Text(t) => match t.as_str() {
                "NaN" => Ok(ExactF64(f64::NAN)),
                "inf" => Ok(ExactF64(f64::INFINITY)),
                "-inf" => Ok(ExactF64(f64::NEG_INFINITY)),
                _ => Err(serde::de::Error::custom(format!("`{t}` is not a number"))),
            },
        }
    }
}

/// [`SampleFigures`] with its floats carried exactly.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExactSample {
    pub sample: usize,
    pub stable: bool,
    pub reason: Option<String>,
    /// load error RMS, load error peak, tip error RMS (m), load compensation (%), pump energy
    /// (kWh), peak and least pressure (bar), as in [`SampleFigures`].
    pub values: [ExactF64; 7],
}

impl From<&SampleFigures> for ExactSample {
    fn from(s: &SampleFigures) -> Self {
        let e = ExactF64;
        ExactSample {
            sample: s.sample,
            stable: s.stable,
            reason: s.reason.clone(),
            values: [
                e(s.load_error_rms_m),
                e(s.load_error_peak_m),
                e(s.tip_error_rms_m),
                e(s.compensation_load_percent),
                e(s.pump_energy_kwh),
                e(s.peak_pressure_bar),
                e(s.min_pressure_bar),
            ],
        }
    }
}

impl From<&ExactSample> for SampleFigures {
    fn from(s: &ExactSample) -> Self {
        let v = s.values.map(|x| x.0);
        SampleFigures {
            sample: s.sample,
            stable: s.stable,
            reason: s.reason.clone(),
            load_error_rms_m: v[0],
            load_error_peak_m: v[1],
            tip_error_rms_m: v[2],
            compensation_load_percent: v[3],
            pump_energy_kwh: v[4],
            peak_pressure_bar: v[5],
            min_pressure_bar: v[6],
        }
    }
}

/// A shard's sweep points.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SweepsShare {
    /// Points of every sweep of the study.
    pub units: usize,
    pub points: Vec<UnitPoint>,
}

/// What the parts computed, handed to the tasks instead of running them again.
#[derive(Default)]
pub struct Merged {
    pub operability: Option<Vec<UnitResult>>,
    pub runs: Option<Vec<Finished>>,
    pub sweeps: Option<Vec<Sweep>>,
}

/// The tasks a shard divides.
const DIVIDED: [Task; 3] = [Task::Operability, Task::Simulate, Task::Sweep];
/// The tasks `merge` runs again itself (cheap and deterministic).
const MERGE_RUNS: [Task; 3] = [Task::Inspect, Task::Size, Task::Bode];

/// The digest of everything the resolved study holds (its values, tables and the files it
/// read), streamed through its `Debug`.
pub(super) fn work_digest(study: &Study) -> String {
    let mut h = Fnv1a::default();
    std::fmt::Write::write_fmt(&mut h, format_args!("{study:?}")).expect("a digest takes any text");
    h.hex()
}

/// What a command's shard runs: operability, simulated runs, sweep points.
pub(super) fn shares(study: &Study, command: PartCommand) -> crate::Result<(bool, bool, bool)> {
    if command != PartCommand::Run {
        return Ok((false, true, false));
    }
    if let Some(t) = study.meta.tasks.iter().find(|t| !DIVIDED.contains(t) && !MERGE_RUNS.contains(t)) {
        let advice = if *t == Task::Tune {
            "; run the study without --shard up to its `tune` task, then shard the `tuned.toml` it writes"
        } else {
            ""
        };
        return Err(Error::Invalid(format!(
            "{}: --shard divides the `operability`, `simulate` and `sweep` runs; the `{}` task cannot be sharded (its evaluations depend on the ones before){advice}",
            study.path.display(),
            t.name()
        )));
    }
    let has = |t: Task| study.meta.tasks.contains(&t);
    Ok((has(Task::Operability), has(Task::Simulate), has(Task::Sweep)))
}

/// The study a shard runs and `merge` reads: parsed from its text at its absolute path, with
/// the command's time-series format.
pub(super) fn canonical(path: &Path, source: &str, format: TimeseriesFormat) -> Result<Study, String> {
    let mut s = crate::study::parse(path, source).map_err(|e| e.to_string())?;
    s.simulation.timeseries_format = format;
    Ok(s)
}

/// Runs shard `shard` of the study's divided work under `command` (with `sel` for
/// `simulate`) and writes its part into `out`.
pub fn run_shard(
    given: &Study,
    out: &Path,
    shard: Shard,
    command: PartCommand,
    sel: &Selection,
    progress: bool,
) -> crate::Result<Vec<String>> {
    let (operability, runs, sweeps) = shares(given, command)?;
    let absolute =
        std::path::absolute(&given.path).map_err(|e| Error::Failed(format!("{}: {e}", given.path.display())))?;
    let format = given.simulation.timeseries_format;
    let study = canonical(&absolute, &given.source, format).map_err(Error::Invalid)?;
    let mut part = Part {
        heavecomp_part: PART_FORMAT,
        command,
        selection: (sel.design.clone(), sel.case.clone()),
        timeseries_format: format,
        study: given.path.clone(),
        study_absolute: absolute,
        source: given.source.clone(),
        record_digest: study.operability.as_ref().and_then(|d| d.record_digest.clone()),
        work_digest: work_digest(&study),
        shard: shard.index,
        shards: shard.count,
        units: 0,
        results: Vec::new(),
        runs: None,
        sweeps: None,
    };
    let mut lines = Vec::new();
    let path = out.join(shard.file_name());
    if operability {
        part.units = operability::unit_count(&study)?;
        part.results = operability::run_units(&study, Some(shard), progress)?;
        lines.push(format!(
            "shard {}/{}: {} of {} operability runs",
            shard.index,
            shard.count,
            part.results.len(),
            part.units
        ));
    }
    if runs {
        let plan = crate::runs::plan(&study, sel)?;
        if plan.has_rigs() {
            return Err(Error::Invalid(format!(
                "{}: --shard divides the heave runs; this selection holds a component rig (a few seconds each): run it without --shard",
                study.path.display()
            )));
        }
        let ids = plan.ids();
        let owners = owners(&ids, shard.count);
        let done = crate::runs::run_jobs(&study, plan, &|i| owners[i] == shard.index - 1, progress)?;
        let rows_file = format!("part-{}-of-{}.rows", shard.index, shard.count);
        let share = write_runs(&out.join(&rows_file), rows_file, &ids, done)?;
        lines.push(format!("shard {}/{}: {} of {} runs", shard.index, shard.count, share.records.len(), ids.len()));
        part.runs = Some(share);
    }
    if sweeps {
        let points = crate::runs::sweep::sweep_points(&study, &|i| shard.holds(i))?;
        let units = crate::runs::sweep::units(&study).len();
        lines.push(format!("shard {}/{}: {} of {units} sweep points", shard.index, shard.count, points.len()));
        part.sweeps = Some(SweepsShare { units, points });
    }
    let v = serde_json::to_value(&part).expect("plain values");
    write_atomic(&path, &json_bytes(&v))?;
    lines.push(format!("part: {}", path.display()));
    Ok(lines)
}

/// Writes the rows of the runs in `done` to `rows_path` and gives their records (`ids`: the
/// plan's); refuses a record that JSON would not carry back exactly (a summary value that is
/// not finite).
fn write_runs(
    rows_path: &Path,
    rows_file: String,
    ids: &[JobId],
    done: Vec<(usize, JobOutcome)>,
) -> crate::Result<RunsShare> {
    let mut records = Vec::with_capacity(done.len());
    let mut runs: Vec<Finished> = Vec::new();
    for (i, d) in done {
        let id = ids[i].clone();
        match d {
            JobOutcome::Run(f) => {
                let r = &f.result;
                records.push(JobRecord::Run {
                    id,
                    columns: r.columns.iter().map(|c| c.to_string()).collect(),
                    rows: r.rows.len(),
                    summary: r.summary.clone(),
                    stable: r.stable,
                    reason: r.reason.clone(),
                    energy: r.energy,
                    steps: r.steps,
                });
                runs.push(f);
            }
            JobOutcome::Sample { figures, .. } => {
                records.push(JobRecord::Sample { id, figures: ExactSample::from(&figures) })
            }
        }
    }
    // what merge will read must be what ran, to the bit
    for r in &records {
        let v = serde_json::to_value(r).expect("plain values");
        let back: Result<JobRecord, _> = serde_json::from_value(v);
        if !back.as_ref().is_ok_and(|b| format!("{b:?}") == format!("{r:?}")) {
            return Err(Error::Failed(format!(
                "{}: the summary of this run holds a value that a part cannot carry exactly (one that is not finite); run it without --shard",
                label(r.id())
            )));
        }
    }
    let mut digest = Fnv1a::default();
    let mut bytes = 0u64;
    write_atomic_with(rows_path, |w| {
        let mut buf = Vec::new();
        for f in &runs {
            let mut failed = None;
            f.result.rows.for_each_chunk(|c| {
                if failed.is_some() {
                    return;
                }
                buf.clear();
                buf.extend(c.iter().flat_map(|v| v.to_le_bytes()));
                digest.update(&buf);
                bytes += buf.len() as u64;
                if let Err(e) = w.write_all(&buf) {
                    failed = Some(e);
                }
            })?;
            if let Some(e) = failed {
                return Err(e);
            }
        }
        Ok(())
    })?;
    Ok(RunsShare { jobs: ids.len(), rows_file, rows_bytes: bytes, rows_digest: digest.hex(), records })
}

/// The shard (0-based) of each planned job: the nominal runs dealt out in turn, and the
/// as-built samples in turn, so that every shard gets its share of both (a nominal run also
/// writes its rows and checks its loop's modes).
pub(super) fn owners(ids: &[JobId], count: usize) -> Vec<usize> {
    let (mut runs, mut samples) = (0, 0);
    ids.iter()
        .map(|id| {
            let k = if id.sample.is_some() { &mut samples } else { &mut runs };
            *k += 1;
            (*k - 1) % count.max(1)
        })
        .collect()
}

/// `design/case/sea`, or `… sample S`, of a job.
pub(super) fn label(id: &JobId) -> String {
    let mut l = id.design.clone();
    for p in [&id.case, &id.sea].into_iter().flatten() {
        l = format!("{l}/{p}");
    }
    match id.sample {
        Some((s, _)) => format!("{l}, as-built sample {s}"),
        None => l,
    }
}

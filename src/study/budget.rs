//! What a study's runs will cost, estimated before any work from the study alone: integration
//! steps, memory and output bytes per run. Work beyond [`Limits`] is refused with the estimate
//! in the message (the command line's `--allow-large` lifts the limits).

use super::model::{Design, Study};
use super::schema::{IntegratorKind, Task};
use crate::crane::tip_table::TipTable;
use crate::sea::surface::SurfaceTable;
use crate::system::rows::MEMORY_LIMIT_VALUES;
use std::path::PathBuf;

/// The largest work a run may ask for without `--allow-large`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Integration steps of one run (RK4: about 0.4 µs each for a heave system).
    pub steps_per_run: f64,
    /// Memory one run holds: the crane-tip table (or its window) and the output rows held in
    /// memory, bytes.
    pub memory_per_run_bytes: f64,
    /// `timeseries.csv` of one run, bytes.
    pub output_per_run_bytes: f64,
    /// Integration steps of all the runs of a study's tasks together.
    pub steps_per_study: f64,
}

impl Default for Limits {
    fn default() -> Self {
        // 1e9 RK4 steps: about 7 minutes a run; 4 GB of a 24 GB machine with two runs at once;
        // a 2 GB CSV is beyond what pandas or Excel open comfortably; 5e9 estimated steps of a
        // study are about two hours of one core (a heave run takes about 1.3 µs per step of
        // this estimate, ideal or sampled; see docs/performance.md)
        Limits { steps_per_run: 1e9, memory_per_run_bytes: 4e9, output_per_run_bytes: 2e9, steps_per_study: 5e9 }
    }
}

/// The estimate for one run of `duration_s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    pub duration_s: f64,
    /// RK4: exact; Dormand–Prince: the fewest its largest step allows (every shipped run takes
    /// about 100 steps per simulated second).
    pub steps: f64,
    /// Output rows of `timeseries.csv`.
    pub rows: f64,
    pub memory_bytes: f64,
    pub output_bytes: f64,
}

/// Columns of a heave run's timeseries with an accumulator (the most).
const COLUMNS: f64 = 18.0;
/// Bytes of one CSV number (10 significant digits and a separator).
const CSV_NUMBER_BYTES: f64 = 13.0;

impl Budget {
    /// The estimate for a run of `duration_s` under the study's `[simulation]` settings.
    pub fn of(study: &Study, duration_s: f64) -> Self {
        let s = &study.simulation;
        let steps = match s.integrator {
            IntegratorKind::Rk4 => duration_s / s.step_s,
            IntegratorKind::DormandPrince => duration_s / s.max_step_s.min(s.output_interval_s),
        };
        let rows = duration_s / s.output_interval_s + 1.0;
        // the crane-tip table held whole up to its limit, beyond that a window (streamed)
        let tip = TipTable::held_bytes(duration_s, s.tip_table_step_s);
        // rows in memory up to their limit (the rest spill to a temporary file; the CSV is
        // streamed), and the last 30 % of two columns for the oscillation check
        let held = (rows * COLUMNS).min(MEMORY_LIMIT_VALUES as f64) * 8.0;
        let memory = tip + held + 0.31 * rows * 2.0 * 8.0;
        Budget { duration_s, steps, rows, memory_bytes: memory, output_bytes: rows * COLUMNS * CSV_NUMBER_BYTES }
    }

    /// Err with the estimate when a run would exceed `limits`.
    pub fn check(&self, limits: &Limits, study: &Study) -> Result<(), OverBudget> {
        let file = study.path.clone();
        if self.steps > limits.steps_per_run {
            return Err(OverBudget::Steps {
                file,
                duration_s: self.duration_s,
                steps: self.steps,
                limit: limits.steps_per_run,
            });
        }
        if self.memory_bytes > limits.memory_per_run_bytes {
            return Err(OverBudget::Memory {
                file,
                duration_s: self.duration_s,
                bytes: self.memory_bytes,
                rows: self.rows,
                limit_bytes: limits.memory_per_run_bytes,
            });
        }
        if self.output_bytes > limits.output_per_run_bytes {
            return Err(OverBudget::Output {
                file,
                duration_s: self.duration_s,
                bytes: self.output_bytes,
                limit_bytes: limits.output_per_run_bytes,
            });
        }
        Ok(())
    }
}

/// Work beyond the limits (`--allow-large` lifts them), with the estimate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OverBudget {
    /// One point of a `[[sweep]]` (its key set to one of its values) beyond a limit.
    #[error("{}: `sweep[{index}]({name}).values`: the point {key} = {}: {}", file.display(), crate::study::params::number(*value), without_file(inner, file))]
    SweepPoint { file: PathBuf, index: usize, name: String, key: String, value: f64, inner: Box<OverBudget> },
    #[error(
        "{}: a run of {duration_s:.3e} s takes at least {steps:.2e} integration steps (about {}), above the limit of {limit:.0e}: shorten `simulation.duration_s`, take a larger `step_s` or the `dormand-prince` integrator, or pass --allow-large",
        file.display(),
        human_seconds(steps * 0.4e-6)
    )]
    Steps { file: PathBuf, duration_s: f64, steps: f64, limit: f64 },
    #[error(
        "{}: a run of {duration_s:.3e} s needs about {:.1} GB of memory ({rows:.2e} output rows: the part held in memory and the last 30 % the oscillation check reads), above the limit of {:.1} GB: shorten `simulation.duration_s`, lengthen `output_interval_s`, or pass --allow-large",
        file.display(),
        bytes / 1e9,
        limit_bytes / 1e9
    )]
    Memory { file: PathBuf, duration_s: f64, bytes: f64, rows: f64, limit_bytes: f64 },
    #[error(
        "{}: a run of {duration_s:.3e} s writes about {:.1} GB of timeseries.csv, above the limit of {:.1} GB: lengthen `simulation.output_interval_s`, or pass --allow-large",
        file.display(),
        bytes / 1e9,
        limit_bytes / 1e9
    )]
    Output { file: PathBuf, duration_s: f64, bytes: f64, limit_bytes: f64 },
    #[error(
        "{}: the `bode` sweep takes {steps:.2e} integration steps (about {}), above the limit of {limit:.0e}: take a larger `bode.step_s`, fewer or higher `bode.omega_rad_s`, or pass --allow-large",
        file.display(),
        human_seconds(steps * 0.4e-6)
    )]
    Bode { file: PathBuf, steps: f64, limit: f64 },
    #[error(
        "{}: `{key}` = {step_s:e} s tabulates the run on a grid that needs about {} GB, above the limit of {} GB: take a step of a few hundredths of a second (the default is 0.05 s), or pass --allow-large",
        file.display(),
        crate::study::params::number((bytes / 1e8).round() / 10.0),
        crate::study::params::number((limit_bytes / 1e8).round() / 10.0)
    )]
    Table { file: PathBuf, key: String, step_s: f64, bytes: f64, limit_bytes: f64 },
    #[error(
        "{}: the study's tasks make {runs:.0} runs of at least {steps:.2e} integration steps in all (about {} on one core), above the limit of {limit:.0e}; most of it is {most}: fewer samples, values, seeds, cells or a shorter duration, or pass --allow-large",
        file.display(),
        human_seconds(steps * 1.5e-6)
    )]
    Study { file: PathBuf, runs: f64, steps: f64, most: String, limit: f64 },
}

/// Adaptive steps per controller cycle of a sampled run: the step restarts after every jump of
/// the held command (measured: 2.8 accepted and rejected steps per 10 ms cycle on the TMS with
/// typical sensors; the estimate keeps below it).
const SAMPLED_STEPS_PER_CYCLE: f64 = 2.5;

/// The fewest integration steps of one run of `design` over `duration_s`, with the heave
/// predictor's training before t = 0 counted as steps of equal cost.
fn run_steps(study: &Study, design: Option<&Design>, duration_s: f64) -> f64 {
    let steps = Budget::of(study, duration_s).steps;
    let steps = match design.map(|d| d.controller.cycle_time_s) {
        Some(ct) if ct > 0.0 => steps.max(duration_s * SAMPLED_STEPS_PER_CYCLE / ct),
        _ => steps,
    };
    steps + design.map_or(0.0, |d| predictor_training_steps(study, d))
}

/// The heave predictor's training before t = 0 (`control::sampled`: 2 × memory + order ×
/// spacing of samples, each an RLS update of O(order²) and the sea's velocity, a sine per
/// component) as integration steps of equal cost: by operation count, 3·order² flops and a
/// sine per component per sample against about 1.5 µs per step (one step ≈ 1500 order² flops
/// or 100 sines).
fn predictor_training_steps(study: &Study, d: &Design) -> f64 {
    let Some(p) = &d.heave_predictor else { return 0.0 };
    let samples = (2.0 * p.memory_s + p.order as f64 * p.sample_spacing_s) / p.sample_spacing_s;
    let components = study.sea.as_ref().map_or(0.0, |s| s.components as f64);
    samples * ((p.order as f64).powi(2) / 1500.0 + components / 100.0)
}

/// The runs a study's tasks make and their integration steps, with where they come from.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyWork {
    /// Runs of every task.
    pub runs: f64,
    /// Their integration steps together (the fewest the settings allow).
    pub steps: f64,
    /// The share of each task: (what, runs, steps), e.g. ("simulate: 3 designs × 1 case × 1 sea
    /// × 10001 plants", 30003, 9e8).
    pub parts: Vec<(String, f64, f64)>,
}

/// Every run the study's tasks will make: designs × cases × seas × as-built plants for
/// `simulate`, values × seas × plants per `[[sweep]]`, units for `operability`, and for
/// `optimise` the most evaluations its search settings allow times the runs of each, plus the
/// validation draws. A bound of the optimiser's work, not its count: repeated candidates are
/// looked up.
pub fn study_work(study: &Study) -> StudyWork {
    let has = |t: Task| study.meta.tasks.contains(&t);
    let seas = study.seas().len() as f64;
    let plants = 1.0 + study.uncertainty.as_ref().map_or(0.0, |u| u.samples as f64);
    let duration = study.simulation.duration_s;
    let mut parts = Vec::new();
    if has(Task::Simulate) {
        let cases = study.cases.len() as f64;
        let steps: f64 = study.designs.iter().map(|d| run_steps(study, Some(d), duration)).sum();
        let runs = study.designs.len() as f64 * cases * seas * plants;
        parts.push((
            format!("simulate: {} designs × {cases} cases × {seas} seas × {plants} plants", study.designs.len()),
            runs,
            steps * cases * seas * plants,
        ));
    }
    if has(Task::Sweep) {
        for sw in &study.sweeps {
            let n = sw.values.len() as f64 * seas * plants;
            // a key that sets the work (a duration, a step, the samples) is estimated at each
            // of its values; any other key leaves each point's work at the study's
            let steps = match sweep_points(study, sw) {
                Some(points) => points
                    .iter()
                    .flatten()
                    .map(|p| {
                        let plants = 1.0 + p.uncertainty.as_ref().map_or(0.0, |u| u.samples as f64);
                        seas * plants * run_steps(p, p.design(&sw.design), p.simulation.duration_s)
                    })
                    .sum(),
                None => n * run_steps(study, study.design(&sw.design), duration),
            };
            parts.push((
                format!("sweep `{}`: {} values × {seas} seas × {plants} plants", sw.name, sw.values.len()),
                n,
                steps,
            ));
        }
    }
    if has(Task::Operability)
        && let Some(o) = &study.operability
    {
        use super::schema::OperabilityMethod;
        let per_design =
            o.cases.len() as f64 * o.cells.len() as f64 * o.headings.len() as f64 * o.spec.seeds.len() as f64;
        let run_s = o.spec.start_up_s + o.spec.duration_s;
        let steps: f64 = o.designs.iter().map(|d| per_design * run_steps(study, study.design(d), run_s)).sum();
        let headings = if o.at_headings() { format!(" × {} headings", o.headings.len()) } else { String::new() };
        let what = format!(
            "{} designs × {} cases × {} cells{headings} × {} seeds",
            o.designs.len(),
            o.cases.len(),
            o.cells.len(),
            o.spec.seeds.len()
        );
        match o.spec.method {
            OperabilityMethod::TimeDomain => {
                parts.push((format!("operability: {what}"), per_design * o.designs.len() as f64, steps))
            }
            // no run: the linearisation's few thousand cycles are not counted
            OperabilityMethod::FrequencyDomain => {
                parts.push((format!("operability (frequency-domain): {what}, no runs"), 0.0, 0.0))
            }
            // at most every unit: the screening decides how many before any runs
            OperabilityMethod::Hybrid => parts.push((
                format!("operability (hybrid): at most {what}"),
                per_design * o.designs.len() as f64,
                steps,
            )),
        }
    }
    if has(Task::Optimise)
        && let Some(o) = &study.optimise
    {
        parts.push(optimise_part(study, o, "optimise"));
    }
    if has(Task::Tune)
        && let Some(t) = &study.tune
    {
        let robust = super::checks::tune::is_robust(t, study.uncertainty.as_ref());
        for d in super::checks::tune::tuned_designs(t, &study.designs) {
            parts.push(optimise_part(study, &t.optimise_spec(&d, robust), &format!("tune {d}")));
        }
    }
    if has(Task::Simulate) && !study.rigs.is_empty() {
        let steps = study.rigs.iter().map(|r| run_steps(study, None, r.head.duration_s.unwrap_or(duration))).sum();
        parts.push((format!("simulate: {} rigs", study.rigs.len()), study.rigs.len() as f64, steps));
    }
    let runs = parts.iter().fold(0.0, |a, p| a + p.1);
    let steps = parts.iter().fold(0.0, |a, p| a + p.2);
    StudyWork { runs, steps, parts }
}

/// The most runs (and steps) an optimisation `o` of the study can make: its evaluations times
/// the runs of each, plus the validation draws; `what` names it.
fn optimise_part(study: &Study, o: &super::schema::OptimiseSpec, what: &str) -> (String, f64, f64) {
    if o.on_the_site()
        && let Some(op) = &study.operability
    {
        return site_part(study, o, op, what);
    }
    let seas = study.seas().len() as f64;
    let plants = 1.0 + study.uncertainty.as_ref().map_or(0.0, |u| u.samples as f64);
    let duration = study.simulation.duration_s;
    let d = o.duration_s.unwrap_or(duration);
    let cases = o.cases.as_ref().map_or(study.cases.len(), Vec::len) as f64;
    let per_evaluation = cases * o.seeds.len() as f64 * seas * if o.robust { plants - 1.0 } else { 1.0 };
    let levels = o.error_limits_m.as_ref().map_or(o.error_levels.len(), Vec::len) as f64;
    let vars = study.variables.len() as f64;
    // the swarm, then Nelder–Mead (a shrink evaluates every vertex), per level and search
    let per_search =
        o.swarm_size as f64 * (o.swarm_iterations as f64 + 1.0) + o.polish_iterations as f64 * (vars + 1.0);
    let searches = levels * (1.0 + o.restarts as f64) * if o.robust && o.compare_nominal { 2.0 } else { 1.0 };
    let evaluations = per_search * searches;
    let validation = o.validation_samples as f64 * 3.0 * cases * o.seeds.len() as f64 * seas;
    // each searched design on its own
    let designs = o.searched();
    let n = designs.len() as f64;
    let runs = evaluations * per_evaluation + validation;
    let steps: f64 = designs.iter().map(|name| runs * run_steps(study, study.design(name), d)).sum();
    (
        format!(
            "{what}: at most {} evaluations × {per_evaluation} runs, {} validation runs",
            n * evaluations,
            n * validation
        ),
        n * runs,
        steps,
    )
}

/// A search on the site: its candidates are screened in the frequency domain (no runs); the
/// verification of the start, each level's best and `verify_front` points of the front runs at
/// most every unit of the site in the time domain.
fn site_part(
    study: &Study,
    o: &super::schema::OptimiseSpec,
    op: &super::model::OperabilityDef,
    what: &str,
) -> (String, f64, f64) {
    let vars = study.variables.len() as f64;
    let per_search =
        o.swarm_size as f64 * (o.swarm_iterations as f64 + 1.0) + o.polish_iterations as f64 * (vars + 1.0);
    // each searched design on its own
    let designs = o.searched();
    let n = designs.len() as f64;
    let evaluations = n * per_search * (1.0 + o.restarts as f64);
    let cases = o.cases.as_ref().map_or(study.cases.len(), Vec::len) as f64;
    let verified = n * (2.0 + o.verify_front as f64);
    let per_design = cases * op.cells.len() as f64 * op.headings.len() as f64 * op.spec.seeds.len() as f64;
    let runs = verified * per_design;
    let run_s = op.spec.start_up_s + op.spec.duration_s;
    let steps: f64 = designs.iter().map(|name| runs / n * run_steps(study, study.design(name), run_s)).sum();
    (
        format!(
            "{what}: at most {evaluations} evaluations on the site in the frequency domain (no runs), {verified} designs verified by the hybrid method: at most {runs} runs"
        ),
        runs,
        steps,
    )
}

/// The message of `e` without the file it starts with.
fn without_file(e: &OverBudget, file: &std::path::Path) -> String {
    let m = e.to_string();
    m.strip_prefix(&format!("{}: ", file.display())).map_or(m.clone(), str::to_string)
}

/// Whether a sweep of `key` changes how much work each point is: its run's duration, step or
/// output interval, the controller cycle, the as-built samples, the seas or a table's grid step.
fn sets_work(key: &str) -> bool {
    ["simulation.", "uncertainty.", "scatter."].iter().any(|p| key.starts_with(p))
        || ["cycle_time_s", "surface_table_step_s"].iter().any(|s| key.ends_with(s))
}

/// The study of each point of a sweep whose key sets the work (see [`sets_work`]), in the order
/// of its values (`None` for a value the study refuses: the sweep check reports it); `None` for
/// any other key.
fn sweep_points(study: &Study, sw: &super::schema::SweepSpec) -> Option<Vec<Option<Study>>> {
    if !sets_work(&sw.key) {
        return None;
    }
    let key = super::keypath::KeyPath::parse(&sw.key).ok()?;
    let points = sw
        .values
        .iter()
        .map(|&v| {
            let mut doc = study.document.clone();
            key.set(&mut doc, &sw.design, v).ok()?;
            super::load::from_document(&study.path, doc).ok()
        })
        .collect();
    Some(points)
}

/// Every run the study's tasks will make, checked against `limits`.
pub fn check_study(study: &Study, limits: &Limits) -> Result<(), OverBudget> {
    Budget::of(study, study.simulation.duration_s).check(limits, study)?;
    if study.meta.tasks.contains(&Task::Sweep) {
        // each point of a sweep over the duration or the step is a run of its own size
        for (index, sw) in study.sweeps.iter().enumerate() {
            for (p, &value) in sweep_points(study, sw).into_iter().flatten().zip(&sw.values) {
                let Some(p) = p else { continue };
                Budget::of(&p, p.simulation.duration_s).check(limits, study).map_err(|e| OverBudget::SweepPoint {
                    file: study.path.clone(),
                    index,
                    name: sw.name.clone(),
                    key: sw.key.clone(),
                    value,
                    inner: Box::new(e),
                })?;
            }
        }
    }
    if let Some(o) = &study.optimise
        && let Some(d) = o.duration_s
    {
        Budget::of(study, d).check(limits, study)?;
    }
    if let Some(t) = &study.tune
        && let Some(d) = t.duration_s
    {
        Budget::of(study, d).check(limits, study)?;
    }
    if let Some(o) = &study.operability {
        Budget::of(study, o.spec.start_up_s + o.spec.duration_s).check(limits, study)?;
    }
    if let Some(b) = &study.bode {
        // one RK4 run per frequency: settling and the fitted periods
        let steps: f64 =
            b.omega_rad_s.iter().map(|w| (b.settle_s + b.periods * std::f64::consts::TAU / w) / b.step_s).sum();
        if steps > limits.steps_per_run {
            return Err(OverBudget::Bode { file: study.path.clone(), steps, limit: limits.steps_per_run });
        }
    }
    // the wave surface at the load of a lowering or hoisting case, held for the whole run
    for (i, c) in study.cases.iter().enumerate() {
        if let Some(op) = &c.operation {
            let bytes = SurfaceTable::held_bytes(study.simulation.duration_s, op.spec.surface_table_step_s);
            if bytes > limits.memory_per_run_bytes {
                return Err(OverBudget::Table {
                    file: study.path.clone(),
                    key: format!("case[{i}].operation.surface_table_step_s"),
                    step_s: op.spec.surface_table_step_s,
                    bytes,
                    limit_bytes: limits.memory_per_run_bytes,
                });
            }
        }
    }
    for r in &study.rigs {
        if let Some(d) = r.head.duration_s {
            Budget::of(study, d).check(limits, study)?;
        }
    }
    // then the runs together
    let work = study_work(study);
    if work.steps > limits.steps_per_study {
        let (what, _, _) = work.parts.iter().max_by(|a, b| a.2.total_cmp(&b.2)).expect("steps come from a part");
        return Err(OverBudget::Study {
            file: study.path.clone(),
            runs: work.runs,
            steps: work.steps,
            most: what.clone(),
            limit: limits.steps_per_study,
        });
    }
    Ok(())
}

impl StudyWork {
    /// Seconds of one core the steps take at about 1.5 µs each.
    pub fn core_seconds(&self) -> f64 {
        self.steps * 1.5e-6
    }

    /// "1890 runs, at least 5.67e8 integration steps: about 14.2 min of one core".
    pub fn describe(&self) -> String {
        format!(
            "{:.0} runs, at least {:.2e} integration steps: about {} of one core",
            self.runs,
            self.steps,
            human_seconds(self.core_seconds())
        )
    }
}

/// "3.2 s", "4.1 min", "2.5 h", "3.0 days".
pub fn human_seconds(s: f64) -> String {
    if s < 120.0 {
        format!("{s:.1} s")
    } else if s < 7200.0 {
        format!("{:.1} min", s / 60.0)
    } else if s < 172_800.0 {
        format!("{:.1} h", s / 3600.0)
    } else {
        format!("{:.1} days", s / 86_400.0)
    }
}

#[cfg(test)]
mod tests {
    use super::human_seconds;

    #[test]
    fn durations_read_in_their_unit() {
        assert_eq!(human_seconds(3.2), "3.2 s");
        assert_eq!(human_seconds(246.0), "4.1 min");
        assert_eq!(human_seconds(9000.0), "2.5 h");
        assert_eq!(human_seconds(259_200.0), "3.0 days");
    }
}

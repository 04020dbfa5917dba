//! The design optimiser: hardware and controller tuned together over load cases and seas.
//!
//! - [`variables`]: key paths into the study, bounds, catalogue steps, the unit box;
//! - [`evaluate`]: one candidate's runs (every candidate sees the same seas) and its figures;
//! - [`search`]: argmin's particle swarm then Nelder–Mead per load-error level, with the
//!   evaluation book and its checkpoint journal;
//! - [`site`]: a candidate judged on the site's record in the frequency domain (operability,
//!   energy per operating hour), and the returned designs verified by the `hybrid` method;
//! - this module: preparing a study, the levels (ε-constraint sweep), the Pareto front.

pub mod concepts;
pub mod error;
pub mod evaluate;
pub mod search;
pub mod site;
pub mod tune;
pub mod variables;

use crate::study::Study;
use crate::study::schema::OptimiseObjective;
pub use error::OptimiseError;
use evaluate::{Evaluation, Evaluator, Status};
use search::{Book, Level, Progress, Row, Stopped};
use serde::Serialize;
use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};
use variables::Variable;

/// How to run.
#[derive(Clone, Default)]
pub struct RunOptions {
    /// Checkpoint journal: appended as evaluations finish.
    pub checkpoint: Option<std::path::PathBuf>,
    /// Reuse the evaluations in the checkpoint.
    pub resume: bool,
    /// Stop after this many new evaluations (as if interrupted).
    pub stop_after: Option<usize>,
    /// Set to stop between evaluations (Ctrl-C).
    pub stop: Option<Arc<AtomicBool>>,
    pub progress: bool,
    /// Designs evaluated with the start, so that the search's best is never worse than they are
    /// (a robust search is given the nominal optimum).
    pub also_start_from: Vec<Vec<f64>>,
    /// A bar of the caller's that counts the evaluations (a host that shows progress its own
    /// way, the Python package, reads its position); `None`: the optimiser's own.
    pub evaluation_counter: Option<indicatif::ProgressBar>,
}

/// A level's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct LevelResult {
    pub level: Level,
    /// Best row (feasible if any).
    pub best: Option<usize>,
    pub feasible: bool,
    /// What each search of the level (the first and its restarts) found on its own.
    pub searches: Vec<SearchResult>,
}

/// One search of a level: its seed and the least cost it found (a feasible design's objective
/// relative to the start's; [`search::INFEASIBLE`] and more when it found none feasible).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SearchResult {
    pub seed: u64,
    pub cost: f64,
    pub feasible: bool,
}

impl LevelResult {
    /// The spread of the searches' results: (worst − best)/best over the feasible ones.
    pub fn spread(&self) -> Option<f64> {
        let c: Vec<f64> = self.searches.iter().filter(|s| s.feasible).map(|s| s.cost).collect();
        if c.len() < 2 {
            return None;
        }
        let (lo, hi) = c.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
        Some((hi - lo) / lo)
    }
}

/// Everything an optimisation found.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The optimised design.
    pub design: String,
    pub variable_keys: Vec<String>,
    pub rows: Vec<Row>,
    pub levels: Vec<LevelResult>,
    /// Rows on the Pareto front of load error against pump energy.
    pub pareto: Vec<usize>,
    pub convergence: Vec<Progress>,
    pub interrupted: bool,
    /// Evaluations simulated in this session (the rest came from the checkpoint).
    pub fresh_evaluations: usize,
    pub runs_per_evaluation: usize,
    /// The study of the chosen design (level 1's best), ready for `simulate`.
    pub best_study: Option<toml::Table>,
    pub solver_notes: Vec<String>,
    /// A robust optimum re-evaluated on fresh as-built plants (with the start and the nominal
    /// optimum), when `validation_samples` asks for it.
    pub validation: Option<Validation>,
    /// A site search's returned designs verified by the `hybrid` method.
    pub site_verification: Vec<SiteVerified>,
    /// In a search of several designs: the verified design chosen for this one, and its
    /// robustness.
    pub chosen: Option<Chosen>,
}

/// The design a search of several designs chooses for one of them among its verified designs
/// ([`choose`]), with its figures over the as-built plants.
#[derive(Debug, Clone, Serialize)]
pub struct Chosen {
    /// Its entry in `site_verification`, and the baseline's.
    pub verified: usize,
    pub baseline: usize,
    /// Whether it meets the rule of [`choose`]; otherwise it is the design counted on for the
    /// most operability, and `kept` says whether that is at least the baseline's (if not, the
    /// search found nothing to put in the baseline's place: the design is set aside).
    pub meets_the_rule: bool,
    pub kept: bool,
    /// Its screening over the `[uncertainty]` as-built plants (without that table: none).
    pub as_built: Option<site::AsBuilt>,
}

/// A design a site search returned, verified on the site.
#[derive(Debug, Clone, Serialize)]
pub struct SiteVerified {
    /// "start design", "level 1 best", "Pareto front 2 of 5", …
    pub label: String,
    /// Its row in the evaluations.
    pub evaluation: usize,
    pub verified: site::Verified,
    /// Its screening over the `[uncertainty]` as-built plants (a search of several designs).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub as_built: Option<site::AsBuilt>,
}

/// Designs re-evaluated on as-built plants the search never saw.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Validation {
    pub samples: usize,
    pub seed: u64,
    pub statistic: crate::study::schema::Statistic,
    /// (what the design is, its variable values, its evaluation on the fresh plants).
    pub designs: Vec<ValidatedDesign>,
}

/// One validated design.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ValidatedDesign {
    pub label: String,
    pub x: Vec<f64>,
    pub evaluation: Evaluation,
    /// Its figures where the search found it (on the training plants, or the nominal one).
    pub found: Option<Evaluation>,
}

/// The optimiser's evaluator for `study`, checked before any work.
pub fn prepare(study: &Study) -> Result<Evaluator, OptimiseError> {
    let spec = study.optimise.clone().ok_or_else(|| OptimiseError::NoTable { file: study.path.clone() })?;
    let at = |key: String, message: String| OptimiseError::Setting { file: study.path.clone(), key, message };
    let here = |k: &str, m: String| at(format!("optimise.{k}"), m);
    if !study.designs.iter().any(|d| d.head.name == spec.design) {
        return Err(here("design", format!("no design named `{}`", spec.design)));
    }
    let cases: Vec<String> = match &spec.cases {
        Some(c) => c.clone(),
        None => study.cases.iter().map(|c| c.spec.name.clone()).collect(),
    };
    if let Some(c) = cases.iter().find(|c| !study.cases.iter().any(|k| &k.spec.name == *c)) {
        return Err(here("cases", format!("no case named `{c}`")));
    }
    let weights = spec.case_weights.clone().unwrap_or_else(|| vec![1.0; cases.len()]);
    if weights.len() != cases.len() {
        return Err(here("case_weights", format!("{} weights for {} cases", weights.len(), cases.len())));
    }
    if study.variables.is_empty() {
        return Err(at("variable".into(), "no [[variable]] to optimise".into()));
    }
    if spec.robust && study.uncertainty.is_none() {
        return Err(here(
            "robust",
            "needs an [uncertainty] table: the as-built plants to judge each candidate on".into(),
        ));
    }
    if let Some(u) = &study.uncertainty
        && spec.validation_samples > 0
        && spec.validation_seed == u.seed
    {
        return Err(here(
            "validation_seed",
            format!("{} is `[uncertainty] seed`: the validation must draw plants the search never saw", u.seed),
        ));
    }
    if spec.on_the_site() {
        let key = if spec.objective.on_the_site() { "objective" } else { "min_operability" };
        if study.operability.is_none() {
            return Err(here(
                key,
                "judges candidates on the site's record: the study needs an [operability] table (its record or occurrences, and its criteria)".into(),
            ));
        }
        if spec.robust {
            return Err(here(
                "robust",
                "a site search judges each candidate on the nominal plant in the frequency domain; verify the chosen design on the as-built plants with `uncertainty` instead".into(),
            ));
        }
    }
    let mut vars = Vec::new();
    for (i, v) in study.variables.iter().enumerate() {
        let cat = study.catalogues.get(i).and_then(Option::as_ref);
        vars.push(Variable::of(v, cat).map_err(|e| at(format!("variable[{i}].key"), e.to_string()))?);
    }
    let mut doc = study.document.clone();
    if spec.start_from_sizing {
        let d = study.designs.iter().find(|d| d.head.name == spec.design).unwrap();
        if d.sizing.is_none() {
            return Err(here("start_from_sizing", format!("design `{}` has no [design.sizing] table", spec.design)));
        }
        let sized = crate::sizing::size_study(study)?;
        let sd = sized.iter().find(|s| s.design == spec.design).unwrap();
        let entry = doc
            .get_mut("design")
            .and_then(|a| a.as_array_mut())
            .and_then(|a| a.iter_mut().find(|e| e.get("name").and_then(|n| n.as_str()) == Some(&spec.design)))
            .and_then(|e| e.as_table_mut())
            .unwrap();
        crate::sizing::patch::patch_design(entry, sd);
    }
    // the candidate document: the optimised design only, no optimiser tables
    if let Some(toml::Value::Array(designs)) = doc.get_mut("design") {
        designs.retain(|e| e.get("name").and_then(|n| n.as_str()) == Some(&spec.design));
    }
    doc.remove("optimise");
    doc.remove("tune");
    doc.remove("variable");
    doc.remove("reference"); // they name designs the candidate no longer has
    // the site is read once (its record can hold years of hours) and judged by the evaluator
    doc.remove("operability");
    if let Some(toml::Value::Table(meta)) = doc.get_mut("study") {
        meta.insert("tasks".into(), toml::Value::Array(vec!["inspect".into(), "simulate".into()]));
    }
    if let Some(d) = spec.duration_s
        && let Some(toml::Value::Table(sim)) = doc.get_mut("simulation")
    {
        sim.insert("duration_s".into(), toml::Value::Float(d));
    }
    let cw = cases.into_iter().zip(weights).collect();
    let mut ev = Evaluator::new(study.path.clone(), doc, spec.design.clone(), vars, cw, spec, study);
    ev.fingerprint = fingerprint(study, &ev.design);
    // every key must be set, and both corners of the box must be valid studies
    for (i, v) in ev.variables.iter().enumerate() {
        if v.get_or_default(&ev.doc, &ev.design).is_none() {
            return Err(OptimiseError::Setting {
                file: study.path.clone(),
                key: format!("variable[{i}].key"),
                message: format!("`{}` is not set in design `{}`; give it a starting value", v.spec.key, ev.design),
            });
        }
    }
    // the start must be a valid design; each bound must be a value its key admits (a design
    // that cannot work there is only a failed candidate)
    let x0 = start_point(&ev);
    ev.study(&x0).map_err(|e| OptimiseError::StartDesign { file: study.path.clone(), brief: e.brief() })?;
    for (i, v) in ev.variables.iter().enumerate() {
        for (bound, val) in [("min", v.spec.min), ("max", v.spec.max)] {
            let mut x = x0.clone();
            x[i] = val;
            if let Err(e) = ev.study(&x)
                && e.has_value_error()
            {
                return Err(OptimiseError::Setting {
                    file: study.path.clone(),
                    key: format!("variable[{i}].{bound}"),
                    message: format!("{val} for `{}`: {}", v.spec.key, e.brief()),
                });
            }
        }
    }
    Ok(ev)
}

/// The study of design `name`'s own search in a study that searches several (`[optimise]
/// designs`): its `design`, and only the `[[variable]]`s that name it or no design, in the
/// merged document too (what its checkpoint's fingerprint reads).
pub fn concept_study(study: &Study, name: &str) -> Study {
    let mut s = study.clone();
    let keep: Vec<bool> = study.variables.iter().map(|v| v.design.as_ref().is_none_or(|own| own == name)).collect();
    let pick = |i: usize| keep.get(i).copied().unwrap_or(false);
    s.variables = study.variables.iter().enumerate().filter(|(i, _)| pick(*i)).map(|(_, v)| v.clone()).collect();
    s.catalogues = study.catalogues.iter().enumerate().filter(|(i, _)| pick(*i)).map(|(_, c)| c.clone()).collect();
    if let Some(o) = &mut s.optimise {
        o.design = name.to_string();
        o.designs.clear();
    }
    if let Some(toml::Value::Table(o)) = s.document.get_mut("optimise") {
        o.remove("designs");
        o.insert("design".into(), toml::Value::String(name.to_string()));
    }
    if let Some(toml::Value::Array(vars)) = s.document.get_mut("variable") {
        let mut i = 0;
        vars.retain(|_| {
            i += 1;
            pick(i - 1)
        });
        for v in vars.iter_mut() {
            if let Some(t) = v.as_table_mut() {
                t.remove("design");
            }
        }
    }
    s
}

/// The keys of `[optimise]` and `[tune]` that say how the search walks or what follows it, not
/// what a candidate's evaluation is: a resumed run may search longer, from other seeds, at other
/// load-error levels, validate otherwise, or fit other designs beside this one.
const NOT_IN_AN_EVALUATION: [&str; 14] = [
    "swarm_size",
    "swarm_iterations",
    "polish_iterations",
    "search_seed",
    "restarts",
    "error_levels",
    "error_limits_m",
    "penalty",
    "validation_samples",
    "validation_seed",
    "verify_front",
    "compare_nominal",
    "designs",
    "keep_untuned",
];

/// What determines an optimisation's evaluations, the same for `optimise` and `tune`: the
/// program's version, the design searched, and the study as merged without what does not reach
/// a candidate (its name, description and task list, the report's references, rigs and the
/// frequency sweep, and [`NOT_IN_AN_EVALUATION`] of the search's table).
fn fingerprint(study: &Study, design: &str) -> serde_json::Value {
    let mut doc = study.document.clone();
    for k in ["study", "reference", "rig", "bode"] {
        doc.remove(k);
    }
    // the other designs (each searched on its own, with its own checkpoint) and their variables
    let of_this = |e: &toml::Value, key: &str| e.get(key).and_then(|n| n.as_str()).is_none_or(|n| n == design);
    if let Some(toml::Value::Array(designs)) = doc.get_mut("design") {
        designs.retain(|e| of_this(e, "name"));
    }
    if let Some(toml::Value::Array(vars)) = doc.get_mut("variable") {
        vars.retain(|e| of_this(e, "design"));
    }
    for table in ["optimise", "tune"] {
        if let Some(toml::Value::Table(o)) = doc.get_mut(table) {
            for k in NOT_IN_AN_EVALUATION.iter().chain(&["design"]) {
                o.remove(*k);
            }
        }
    }
    serde_json::json!({
        "heavecomp": env!("CARGO_PKG_VERSION"),
        "design": design,
        "study": serde_json::to_value(&doc).expect("a TOML table is JSON"),
    })
}

/// The start point: the design's own values, snapped.
pub fn start_point(ev: &Evaluator) -> Vec<f64> {
    ev.variables.iter().map(|v| v.snap(v.get_or_default(&ev.doc, &ev.design).expect("checked in prepare"))).collect()
}

/// Runs the optimisation of a prepared study.
pub fn run(ev: &Evaluator, opts: &RunOptions) -> Result<Outcome, OptimiseError> {
    let io = |p: &Path, e: std::io::Error| OptimiseError::Io { file: p.to_path_buf(), source: e };
    let spec = &ev.spec;
    let mut preload: Vec<Evaluation> = Vec::new();
    let mut fresh_journal = true;
    if let Some(cp) = &opts.checkpoint {
        if opts.resume && cp.exists() {
            let text = std::fs::read_to_string(cp).map_err(|e| io(cp, e))?;
            let mut lines = text.lines();
            check_fingerprint(cp, lines.next(), &ev.fingerprint)?;
            let n_lines = text.lines().count();
            for (n, line) in lines.enumerate() {
                // a line cut short by the interruption is dropped
                match serde_json::from_str::<Evaluation>(line) {
                    Ok(e) if e.x.len() == ev.variables.len() => preload.push(e),
                    _ if n + 2 == n_lines => {}
                    _ => {
                        return Err(OptimiseError::CorruptCheckpoint { file: cp.to_path_buf(), line: n + 2 });
                    }
                }
            }
            fresh_journal = false;
        } else if cp.exists() {
            std::fs::remove_file(cp).map_err(|e| io(cp, e))?;
        }
    }
    let file = match &opts.checkpoint {
        Some(cp) => {
            if let Some(dir) = cp.parent() {
                std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
            }
            let mut f = std::fs::OpenOptions::new().create(true).append(true).open(cp).map_err(|e| io(cp, e))?;
            if fresh_journal {
                use std::io::Write as _;
                let head = serde_json::json!({ "checkpoint": ev.fingerprint });
                writeln!(f, "{head}").map_err(|e| io(cp, e))?;
            }
            Some(f)
        }
        None => None,
    };
    let bar = match &opts.evaluation_counter {
        Some(b) => b.clone(),
        None if opts.progress => indicatif::ProgressBar::new_spinner(),
        None => indicatif::ProgressBar::hidden(),
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{spinner} optimising: {pos} evaluations [{elapsed_precise}] {msg}")
            .unwrap(),
    );
    let stop = opts.stop.clone().unwrap_or_else(|| Arc::new(AtomicBool::new(false)));
    let book = Arc::new(Book::new(preload, file, opts.stop_after, stop, bar.clone()));
    let log = Arc::new(Mutex::new(Vec::new()));
    let mut interrupted = false;
    let mut notes = Vec::new();
    let x0 = start_point(ev);
    let start = match book.evaluate(ev, &[x0], 0, "start") {
        Ok(e) => Some(e[0].clone()),
        Err(_) => {
            interrupted = true;
            None
        }
    };
    if !interrupted
        && !opts.also_start_from.is_empty()
        && book.evaluate(ev, &opts.also_start_from, 0, "given start").is_err()
    {
        interrupted = true;
    }
    let (e_ref, err_ref) = match start.as_ref().and_then(|s| s.metrics) {
        Some(m) => (m.pump_energy_kwh.max(1e-12), m.load_error_m.max(1e-12)),
        None => (1.0, 1.0),
    };
    let limits: Vec<Option<f64>> = match spec.objective {
        OptimiseObjective::LoadError | OptimiseObjective::Operability => vec![None],
        // on the site the energy is held to the operability, not to a load error
        OptimiseObjective::Energy if spec.on_the_site() => vec![None],
        OptimiseObjective::Energy => match &spec.error_limits_m {
            Some(l) => l.iter().map(|v| Some(*v)).collect(),
            None => spec.error_levels.iter().map(|f| Some(f * err_ref)).collect(),
        },
    };
    let levels: Vec<Level> = limits
        .iter()
        .enumerate()
        .map(|(i, l)| Level {
            index: i + 1,
            objective: spec.objective,
            limit_m: *l,
            min_operability: spec.min_operability,
            energy_ref: e_ref,
            error_ref: err_ref,
            penalty: spec.penalty,
        })
        .collect();
    let mut spreads: Vec<Vec<(u64, f64)>> = vec![Vec::new(); levels.len()];
    if !interrupted {
        'levels: for (li, level) in levels.iter().enumerate() {
            // the search, and its restarts from other search seeds; every evaluation is kept
            for k in 0..=spec.restarts {
                let seed = spec.search_seed.wrapping_add(k.wrapping_mul(0x2545_F491_4F6C_DD1D));
                match search::search_level(ev, &book, *level, spec, seed, &log) {
                    Ok(found) => spreads[li].push((seed, found)),
                    Err(Stopped::Interrupted) => {
                        interrupted = true;
                        break 'levels;
                    }
                    Err(Stopped::Solver(m)) => {
                        notes.push(format!("level {} (search seed {seed}): the solver stopped: {m}", level.index))
                    }
                }
            }
            if let Some(b) = search::best_row(&book.rows(), level) {
                let rows = book.rows();
                if let Some(m) = rows[b].eval.metrics {
                    bar.set_message(format!(
                        "level {}: best {:.3} kWh, load error {:.4} m",
                        level.index, m.pump_energy_kwh, m.load_error_m
                    ));
                }
            }
        }
    }
    // the sizes round inside the swarm; around each level's best the neighbouring sizes of
    // every catalogue variable are tried together (the rounding may have stepped past a better
    // combination), the continuous variables held
    if !interrupted {
        for level in &levels {
            let Some(b) = search::best_row(&book.rows(), level) else { continue };
            let xs = neighbours(ev, &book.rows()[b].eval.x);
            if !xs.is_empty() && book.evaluate(ev, &xs, level.index, "catalogue neighbours").is_err() {
                interrupted = true;
                break;
            }
        }
    }
    bar.finish_and_clear();
    let rows = book.rows();
    let results: Vec<LevelResult> = levels
        .iter()
        .map(|l| {
            let best = search::best_row(&rows, l);
            let searches = spreads[l.index - 1]
                .iter()
                .map(|&(seed, cost)| SearchResult { seed, cost, feasible: cost < search::INFEASIBLE })
                .collect();
            LevelResult { level: *l, best, feasible: best.is_some_and(|b| l.feasible(&rows[b].eval)), searches }
        })
        .collect();
    let best_study = results.first().and_then(|r| r.best).map(|b| {
        let mut doc = ev.document(&rows[b].eval.x).expect("simulated before");
        if let Some(toml::Value::Table(meta)) = doc.get_mut("study") {
            let name = meta.get("name").and_then(|n| n.as_str()).unwrap_or("study").to_string();
            meta.insert("name".into(), toml::Value::String(format!("{name}: optimised `{}`", ev.design)));
        }
        // what reproduces the figures: the optimiser's cases and seas (the duration is the
        // candidates' already)
        if let Some(toml::Value::Array(cases)) = doc.get_mut("case") {
            cases.retain(|c| c.get("name").and_then(|n| n.as_str()).is_some_and(|n| ev.cases.iter().any(|k| k == n)));
        }
        let scatter = spec.scatter();
        let mut sc = toml::Table::new();
        sc.insert(
            "seeds".into(),
            toml::Value::Array(scatter.seeds.iter().map(|v| toml::Value::Integer(*v as i64)).collect()),
        );
        let floats = |v: &[f64]| toml::Value::Array(v.iter().map(|x| toml::Value::Float(*x)).collect());
        sc.insert("hs_factors".into(), floats(&scatter.hs_factors));
        sc.insert("tp_factors".into(), floats(&scatter.tp_factors));
        doc.insert("scatter".into(), toml::Value::Table(sc));
        doc
    });
    Ok(Outcome {
        design: ev.design.clone(),
        variable_keys: ev.variables.iter().map(|v| v.spec.key.clone()).collect(),
        pareto: if ev.site.is_some() { site_pareto(&rows) } else { pareto(&rows) },
        rows,
        levels: results,
        convergence: log.lock().unwrap().clone(),
        interrupted,
        fresh_evaluations: book.fresh(),
        runs_per_evaluation: ev.cases.len() * ev.scenarios.len() * ev.samples(),
        best_study,
        solver_notes: notes,
        validation: None,
        site_verification: Vec::new(),
        chosen: None,
    })
}

/// Every combination of each catalogue variable's size in `x` and its neighbours one size down
/// and up (the other variables as in `x`), without `x` itself; none when no variable has a
/// catalogue, and at most 3⁵ − 1 (the first five catalogue variables).
pub fn neighbours(ev: &Evaluator, x: &[f64]) -> Vec<Vec<f64>> {
    let mut out: Vec<Vec<f64>> = vec![x.to_vec()];
    for (i, v) in ev.variables.iter().enumerate().filter(|(_, v)| v.catalogue.is_some()).take(5) {
        let sizes = v.spec.values.as_deref().unwrap_or_default();
        let Some(k) = sizes.iter().position(|s| *s == x[i]) else { continue };
        let near: Vec<f64> = [k.checked_sub(1), Some(k), Some(k + 1)]
            .into_iter()
            .flatten()
            .filter_map(|j| sizes.get(j).copied())
            .collect();
        out = out
            .into_iter()
            .flat_map(|p| {
                near.iter().map(move |s| {
                    let mut q = p.clone();
                    q[i] = *s;
                    q
                })
            })
            .collect();
    }
    out.retain(|p| p != x);
    out
}

/// The operability the search ranked row `r` by (0 for a candidate without site figures).
fn site_operability(o: &Outcome, r: usize) -> f64 {
    o.rows[r].eval.metrics.and_then(|m| m.site).map_or(0.0, |s| s.operability)
}

/// The rows a site search verifies: the start design, each level's best, and up to
/// `verify_front` points of the Pareto front at or above `min_operability` (the start's
/// operability without it) spread evenly along it (each row once).
pub fn rows_to_verify(ev: &Evaluator, o: &Outcome) -> Vec<(String, usize)> {
    let mut out: Vec<(String, usize)> = Vec::new();
    let mut push = |label: String, row: usize| {
        if !out.iter().any(|(_, r)| *r == row) {
            out.push((label, row));
        }
    };
    if !o.rows.is_empty() {
        push("start design".into(), 0);
    }
    for l in &o.levels {
        if let Some(b) = l.best.filter(|_| l.feasible) {
            push(format!("level {} best", l.level.index), b);
        }
    }
    // the front where it is of use: at or above the operability asked for (the start's, for
    // `objective = "operability"`); below it lies only cheaper and worse
    let op = |r: usize| site_operability(o, r);
    let floor = ev.spec.min_operability.unwrap_or_else(|| op(0));
    let front: Vec<usize> = o.pareto.iter().copied().filter(|&r| op(r) >= floor).collect();
    let n = front.len();
    let k = (ev.spec.verify_front as usize).min(n);
    for j in 0..k {
        // evenly along that part of the front, its two ends first
        let at = if k == 1 { 0 } else { j * (n - 1) / (k - 1) };
        let on = o.pareto.iter().position(|&r| r == front[at]).unwrap_or(0);
        push(format!("Pareto front {} of {}", on + 1, o.pareto.len()), front[at]);
    }
    out
}

/// Verifies the rows of [`rows_to_verify`] by the `hybrid` method, one after another (each
/// runs its time-domain cells in parallel). `Err`: interrupted, or a candidate whose study the
/// verification could not build (the message).
/// `of_several`: one design's search among several, whose verification also gives the
/// operability at limits 20 % tighter and looser, and which verifies the design as given
/// instead of the start when a catalogue rounded the start ([`verify_baseline`]).
pub fn verify_site(ev: &Evaluator, o: &Outcome, of_several: bool) -> Result<Vec<SiteVerified>, String> {
    let site = ev.site.as_ref().expect("a site search");
    let mut out = Vec::new();
    let rounded = o.rows.first().is_some_and(|r| r.eval.x != given_point(ev));
    let mut rows = rows_to_verify(ev, o);
    // a search of several designs keeps one design per design: when no point of the front
    // reaches the operability asked for (nor a level's best), its most operable point is
    // verified, so that the choice has a candidate beside the baseline
    if of_several && !rows.iter().any(|(_, r)| *r != 0) {
        let op = |r: usize| site_operability(o, r);
        if let Some(&top) = o.pareto.iter().max_by(|a, b| op(**a).total_cmp(&op(**b)).then(b.cmp(a))) {
            rows.push(("most operable of the front".into(), top));
        }
    }
    for (label, row) in rows {
        if of_several && rounded && row == 0 {
            continue;
        }
        let e = &o.rows[row].eval;
        let doc = ev.document(&e.x).map_err(|m| m.to_string())?;
        let st = site.verification_study(&ev.path, doc)?;
        let verified = site::verify(&st, &e.site_cases, of_several).ok_or_else(|| "interrupted".to_string())?;
        out.push(SiteVerified { label, evaluation: row, verified, as_built: None });
    }
    Ok(out)
}

/// The variables' values as the study gives them (not rounded to a catalogue).
fn given_point(ev: &Evaluator) -> Vec<f64> {
    ev.variables.iter().map(|v| v.get_or_default(&ev.doc, &ev.design).expect("checked in prepare")).collect()
}

/// The label of a baseline evaluated as given (off the catalogue sizes the start was rounded to).
pub const BASELINE_AS_GIVEN: &str = "baseline (as given)";

/// The baseline of a search of several designs: the design as the study gives it. When a
/// catalogue rounded the start (a bore of 190 mm to 180 or 200), the design as given is judged
/// on the site, added as a row of its own (phase "baseline") and verified by the `hybrid`
/// method like the others. Returns its entry in `site_verification`. `Err`: interrupted, or a
/// study that could not be built.
pub fn verify_baseline(ev: &Evaluator, o: &mut Outcome) -> Result<usize, String> {
    let given = given_point(ev);
    if let Some(k) = o.site_verification.iter().position(|v| v.evaluation == 0)
        && o.rows.first().is_some_and(|r| r.eval.x == given)
    {
        return Ok(k);
    }
    let site = ev.site.as_ref().expect("a site search");
    let e = ev.evaluate_all(std::slice::from_ref(&given)).pop().flatten().ok_or_else(|| "interrupted".to_string())?;
    let doc = ev.document(&e.x).map_err(|m| m.to_string())?;
    let st = site.verification_study(&ev.path, doc)?;
    let verified = site::verify(&st, &e.site_cases, true).ok_or_else(|| "interrupted".to_string())?;
    o.rows.push(Row { eval: e, level: 0, phase: "baseline" });
    o.site_verification.push(SiteVerified {
        label: BASELINE_AS_GIVEN.into(),
        evaluation: o.rows.len() - 1,
        verified,
        as_built: None,
    });
    Ok(o.site_verification.len() - 1)
}

/// The verified design a search of several designs keeps for this one: the least pump energy
/// per operating hour among the verified designs at least as operable (verified) as the
/// baseline (entry `baseline` of `site_verification`) on every case, at `min_operability` on
/// the worst case, and — where they were screened over the as-built plants — with a P10 over
/// them no lower than the baseline's; when none is, the design whose lesser of the worst case's
/// verified and as-built P10 operability is greatest (the lesser energy on a tie), kept only if
/// that and its worst case's verified operability are no lower than the baseline's. Only designs that meet every constraint of the search,
/// of catalogue parts. Returns (entry, meets the rule, kept); `None`: none verified is such.
pub fn choose(ev: &Evaluator, o: &Outcome, baseline: usize) -> Option<(usize, bool, bool)> {
    let v = &o.site_verification;
    let start = v.get(baseline)?;
    let energy = |s: &SiteVerified| o.rows[s.evaluation].eval.metrics.map_or(f64::INFINITY, |m| m.pump_energy_kwh);
    let worst = |s: &SiteVerified| s.verified.cases.iter().map(|c| c.operability).fold(f64::INFINITY, f64::min);
    let floor = ev.spec.min_operability.unwrap_or(0.0);
    // over the as-built plants (when screened): the worst case's P10 by the screening's
    // verdict, no lower than the baseline's
    let as_built = |s: &SiteVerified| s.as_built.as_ref().map(|a| a.p10_operability);
    let meets = |s: &SiteVerified| {
        worst(s) >= floor
            && s.verified.cases.iter().zip(&start.verified.cases).all(|(c, b)| c.operability >= b.operability)
            && match (as_built(s), as_built(start)) {
                (Some(a), Some(b)) => a >= b,
                _ => true,
            }
    };
    let by_energy =
        |a: &&SiteVerified, b: &&SiteVerified| energy(a).total_cmp(&energy(b)).then(a.evaluation.cmp(&b.evaluation));
    // only a design that met every constraint (a start whose loop grows from rest is a
    // baseline), and never the design as given off the catalogues (not a part one can buy)
    let ok = |s: &&SiteVerified| o.rows[s.evaluation].eval.status == Status::Ok && s.label != BASELINE_AS_GIVEN;
    if let Some(best) = v.iter().filter(ok).filter(|s| meets(s)).min_by(by_energy) {
        return Some((v.iter().position(|s| std::ptr::eq(s, best))?, true, true));
    }
    // else the most operable, nominal or as built, whichever is the lesser
    let robust = |s: &SiteVerified| as_built(s).map_or(worst(s), |a| a.min(worst(s)));
    let best =
        v.iter().filter(ok).max_by(|a, b| robust(a).total_cmp(&robust(b)).then(energy(b).total_cmp(&energy(a))))?;
    // kept only when it is as operable as the baseline on the worst case and can be counted on
    // for as much (nominal and as built)
    let kept = worst(best) >= worst(start) && robust(best) >= robust(start);
    Some((v.iter().position(|s| std::ptr::eq(s, best))?, false, kept))
}

/// Screens every verified design of a site search over its study's as-built plants (none
/// without an `[uncertainty]` table). `Err`: interrupted, or a study that could not be built.
pub fn as_built_all(ev: &Evaluator, o: &mut Outcome) -> Result<(), String> {
    for k in 0..o.site_verification.len() {
        let row = o.site_verification[k].evaluation;
        o.site_verification[k].as_built = as_built(ev, o, row)?;
    }
    Ok(())
}

/// The as-built screening of row `row` of a site search (its study's `[uncertainty]`); `None`
/// without that table. `Err`: interrupted, or a study that could not be built.
pub fn as_built(ev: &Evaluator, o: &Outcome, row: usize) -> Result<Option<site::AsBuilt>, String> {
    let site = ev.site.as_ref().expect("a site search");
    let st = ev.study(&o.rows[row].eval.x).map_err(|e| e.brief())?;
    if st.uncertainty.is_none() {
        return Ok(None);
    }
    site::as_built(site, &st, &ev.design).map(Some).ok_or_else(|| "interrupted".to_string())
}

/// The best feasible row of an outcome's first level.
pub fn best_evaluation(o: &Outcome) -> Option<&Evaluation> {
    o.levels.first().and_then(|l| l.best).map(|b| &o.rows[b].eval)
}

/// Re-evaluates on `samples` fresh as-built plants (seed `seed`) the robust optimum `robust`,
/// the start design, and `nominal` (the optimum of the nominal plant) when given.
///
/// # Errors
/// [`search::Interrupted`] when a stop request cut a validation run short.
pub fn validate(
    ev: &Evaluator,
    robust: &Outcome,
    nominal: Option<&Outcome>,
    samples: u64,
    seed: u64,
) -> Result<Validation, search::Interrupted> {
    let u = ev.uncertainty.as_ref().expect("a robust evaluator has an [uncertainty]");
    let mut fresh = u.clone();
    fresh.samples = samples;
    fresh.seed = seed;
    let val = ev.on_draws(fresh.draws());
    let mut designs: Vec<(String, Vec<f64>, Option<Evaluation>)> = Vec::new();
    if let Some(e) = best_evaluation(robust) {
        designs.push(("robust optimum".into(), e.x.clone(), Some(e.clone())));
    }
    if let Some(e) = nominal.and_then(best_evaluation) {
        designs.push(("nominal optimum".into(), e.x.clone(), Some(e.clone())));
    }
    let x0 = start_point(ev);
    let start = robust.rows.iter().find(|r| r.eval.x == x0).map(|r| r.eval.clone());
    designs.push(("start design".into(), x0, start));
    let xs: Vec<Vec<f64>> = designs.iter().map(|d| d.1.clone()).collect();
    let evals: Vec<Evaluation> = val.evaluate_all(&xs).into_iter().collect::<Option<_>>().ok_or(search::Interrupted)?;
    Ok(Validation {
        samples: samples as usize,
        seed,
        statistic: u.statistic,
        designs: designs
            .into_iter()
            .zip(evals)
            .map(|((label, x, found), evaluation)| ValidatedDesign { label, x, evaluation, found })
            .collect(),
    })
}

/// Rows not dominated in (load error, pump energy) among the stable candidates that meet every
/// constraint other than the load-error limit; sorted by load error.
pub fn pareto(rows: &[Row]) -> Vec<usize> {
    let ok: Vec<(usize, f64, f64)> = rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r.eval.status == Status::Ok)
        .filter_map(|(i, r)| r.eval.metrics.map(|m| (i, m.load_error_m, m.pump_energy_kwh)))
        .collect();
    let mut front: Vec<(usize, f64, f64)> = ok
        .iter()
        .filter(|a| !ok.iter().any(|b| b.1 <= a.1 && b.2 <= a.2 && (b.1 < a.1 || b.2 < a.2)))
        .copied()
        .collect();
    front.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.2.total_cmp(&b.2)).then(a.0.cmp(&b.0)));
    front.dedup_by(|a, b| a.1 == b.1 && a.2 == b.2);
    front.into_iter().map(|f| f.0).collect()
}

/// Rows not dominated in (operability, energy per operating hour) among the stable candidates
/// that meet every constraint other than the operability level; sorted by operability, highest
/// first.
pub fn site_pareto(rows: &[Row]) -> Vec<usize> {
    let ok: Vec<(usize, f64, f64)> = rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r.eval.status == Status::Ok)
        .filter_map(|(i, r)| r.eval.metrics.and_then(|m| Some((i, -m.site?.operability, m.pump_energy_kwh))))
        .collect();
    let mut front: Vec<(usize, f64, f64)> = ok
        .iter()
        .filter(|a| !ok.iter().any(|b| b.1 <= a.1 && b.2 <= a.2 && (b.1 < a.1 || b.2 < a.2)))
        .copied()
        .collect();
    front.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.2.total_cmp(&b.2)).then(a.0.cmp(&b.0)));
    front.dedup_by(|a, b| a.1 == b.1 && a.2 == b.2);
    front.into_iter().map(|f| f.0).collect()
}

/// Whether `path` looks like a checkpoint of this optimiser.
pub fn checkpoint_path(out: &Path) -> std::path::PathBuf {
    out.join("checkpoint.jsonl")
}

/// Refuses a checkpoint whose first line is not the fingerprint `want` of this optimisation,
/// naming what differs.
fn check_fingerprint(cp: &Path, head: Option<&str>, want: &serde_json::Value) -> Result<(), OptimiseError> {
    let got =
        head.and_then(|h| serde_json::from_str::<serde_json::Value>(h).ok()).and_then(|v| v.get("checkpoint").cloned());
    let Some(got) = got else {
        return Err(OptimiseError::NotACheckpoint { file: cp.to_path_buf() });
    };
    if &got == want {
        return Ok(());
    }
    let mut diffs = Vec::new();
    differences(&got, want, "", &mut diffs);
    let shown: Vec<String> = diffs.iter().take(8).map(|d| format!("`{d}`")).collect();
    Err(OptimiseError::OtherOptimisation {
        file: cp.to_path_buf(),
        changed: format!(
            "{}{}",
            shown.join(", "),
            if diffs.len() > 8 { format!(" and {} more", diffs.len() - 8) } else { String::new() }
        ),
    })
}

/// Key paths where `a` and `b` differ.
fn differences(a: &serde_json::Value, b: &serde_json::Value, path: &str, out: &mut Vec<String>) {
    use serde_json::Value;
    let join = |k: &str| if path.is_empty() { k.to_string() } else { format!("{path}.{k}") };
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
            keys.sort();
            keys.dedup();
            for k in keys {
                match (x.get(k), y.get(k)) {
                    (Some(u), Some(v)) => differences(u, v, &join(k), out),
                    _ => out.push(join(k)),
                }
            }
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            for (i, (u, v)) in x.iter().zip(y).enumerate() {
                // name array entries by their `name` where they have one
                let label = u.get("name").and_then(|n| n.as_str()).map_or(i.to_string(), |n| n.to_string());
                differences(u, v, &join(&label), out);
            }
        }
        _ if a != b => out.push(if path.is_empty() { "the study".into() } else { path.to_string() }),
        _ => {}
    }
}

/// For each line of the convergence log, the best feasible objective (relative to the start
/// design's) its level had found by then, over all its searches; `None` before any.
pub fn best_feasible(log: &[Progress]) -> Vec<Option<f64>> {
    let mut best: std::collections::HashMap<usize, f64> = std::collections::HashMap::new();
    log.iter()
        .map(|p| {
            if p.best_cost < search::INFEASIBLE {
                let b = best.entry(p.level).or_insert(f64::INFINITY);
                *b = b.min(p.best_cost);
            }
            best.get(&p.level).copied()
        })
        .collect()
}

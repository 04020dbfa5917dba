//! The design optimiser: a known optimum, determinism over thread counts, interruption and
//! resume, failed candidates, and the chosen design as a runnable study.

mod common;
use common::Edit;

use heavecomp::optimise::{self, RunOptions};
use heavecomp::study;
use std::path::{Path, PathBuf};
use std::process::Command;

fn studies() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("studies")
}

fn run_cli(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_heavecomp")).args(args).output().unwrap()
}

const OUTPUTS: [&str; 5] = ["evaluations.csv", "pareto.csv", "convergence.csv", "optimise.json", "best.toml"];

#[test]
fn same_bytes_with_one_and_two_threads_and_after_an_interruption() {
    let dir = tempfile::tempdir().unwrap();
    let quick = studies().join("optimise_quick.toml");
    let q = quick.to_str().unwrap();
    let out = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let (one, two, cut) = (out("one"), out("two"), out("cut"));
    assert!(run_cli(&["optimise", q, "--out", &one, "--threads", "1"]).status.success());
    assert!(run_cli(&["optimise", q, "--out", &two, "--threads", "2"]).status.success());
    // stopped after 20 new evaluations, as Ctrl-C would, then resumed
    let o = run_cli(&["optimise", q, "--out", &cut, "--threads", "2", "--stop-after", "20"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).contains("--resume"), "{}", String::from_utf8_lossy(&o.stdout));
    let journal = std::fs::read_to_string(Path::new(&cut).join("checkpoint.jsonl")).unwrap();
    assert_eq!(journal.lines().count(), 21, "the fingerprint and 20 evaluations");
    assert!(!Path::new(&cut).join("best.toml").exists());
    // an interrupted run writes its table under its own name: evaluations.csv is always whole
    assert!(!Path::new(&cut).join("evaluations.csv").exists());
    let so_far = std::fs::read_to_string(Path::new(&cut).join("evaluations-so-far.csv")).unwrap();
    assert!(so_far.lines().count() > 10, "{}", so_far.lines().count());
    let o = run_cli(&["optimise", q, "--out", &cut, "--threads", "1", "--resume"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("new"), "{}", String::from_utf8_lossy(&o.stderr));
    for f in OUTPUTS {
        let a = std::fs::read(Path::new(&one).join(f)).unwrap();
        assert_eq!(a, std::fs::read(Path::new(&two).join(f)).unwrap(), "{f}: 1 vs 2 threads");
        assert_eq!(a, std::fs::read(Path::new(&cut).join(f)).unwrap(), "{f}: interrupted and resumed");
    }
    assert!(!Path::new(&cut).join("checkpoint.jsonl").exists(), "checkpoint left after completion");
    assert!(!Path::new(&cut).join("evaluations-so-far.csv").exists());
    // the search improved on the start: less energy at no more load error
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(Path::new(&one).join("optimise.json")).unwrap()).unwrap();
    let start = &s["start"]["metrics"];
    let best = &s["levels"][0]["best"]["metrics"];
    assert!(s["levels"][0]["feasible"].as_bool().unwrap());
    assert!(best["pump_energy_kwh"].as_f64().unwrap() < start["pump_energy_kwh"].as_f64().unwrap());
    assert!(best["load_error_m"].as_f64().unwrap() <= start["load_error_m"].as_f64().unwrap());
    // failed and constrained candidates are rows with a reason, and the run went on
    let ev = std::fs::read_to_string(Path::new(&one).join("evaluations.csv")).unwrap();
    let constrained: Vec<&str> = ev.lines().filter(|l| l.split(',').nth(3) == Some("constraint")).collect();
    assert!(!constrained.is_empty());
    assert!(
        constrained.iter().all(|l| l.contains("bar >") || l.contains("bar <") || l.contains("closed-loop mode")),
        "{constrained:?}"
    );
}

#[test]
fn the_chosen_design_is_a_study_that_simulates_to_the_same_figures() {
    let dir = tempfile::tempdir().unwrap();
    let s = study::load(&studies().join("optimise_quick.toml")).unwrap();
    let (o, _) = heavecomp::tasks::optimise::optimise_study(&s, dir.path(), &RunOptions::default()).unwrap();
    let best = o.levels[0].best.unwrap();
    let m = o.rows[best].eval.metrics.unwrap();
    let path = dir.path().join("best.toml");
    let b = study::load(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(b.designs.len(), 1);
    assert!(b.optimise.is_none() && b.variables.is_empty());
    let cyl = b.designs[0].cylinder.as_ref().unwrap();
    assert_eq!(cyl.bore_mm, o.rows[best].eval.x[1]);
    // simulated as written (its cases and its seas in [scatter]), it gives the reported figures:
    // the mean over the seas per case, energy averaged and the load error the worst over cases
    let runs = heavecomp::runs::simulate(&b, &Default::default(), false).unwrap();
    assert_eq!(runs.len(), 2 * 2, "two cases × two seeds");
    let means = heavecomp::runs::case_means(&runs);
    let energy = means.iter().map(|c| c.pump_energy_kwh).sum::<f64>() / means.len() as f64;
    let error = means.iter().map(|c| c.load_error_rms_m).fold(f64::NEG_INFINITY, f64::max);
    let power = means.iter().map(|c| c.peak_pump_power_kw).fold(f64::NEG_INFINITY, f64::max);
    for (what, got, want) in [
        ("energy", energy, m.pump_energy_kwh),
        ("load error", error, m.load_error_m),
        ("power", power, m.installed_power_kw),
    ] {
        assert!((got - want).abs() < 1e-12 * want, "{what}: {got} simulated, {want} in optimise.json");
    }
    // and `run` of it writes the mean per case in its comparison table
    let out = dir.path().join("best");
    let o = run_cli(&["run", path.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    assert!(csv.starts_with("design,case,sea,stable") && csv.contains("seed11") && csv.contains("seed12"), "{csv}");
}

/// One gain, minimising the load error of a PD controller (feedforward and tension feedback
/// off in the study the optimiser is given, in memory): the error falls with the gain, so the
/// optimum sits on the stability limit (5.4) (margin 1), here at K_p ≈ 62 V/m with a load-error
/// RMS of about 60.6 mm. Brute force against the search.
#[test]
fn a_one_variable_gain_optimum_is_found_within_one_percent() {
    let path = studies().join("optimise_quick.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let cut = text.find("[optimise]").unwrap();
    let mut t = text[..cut]
        .edit("feedforward = true", "feedforward = false")
        .edit("tension_feedback = true", "tension_feedback = false")
        .edit("tension_gain = 0.2\n", "");
    t.push_str(
        r#"
[optimise]
design = "cylinder"
cases = ["lc1-3000m"]
duration_s = 40.0
seeds = [5]
objective = "load-error"
min_pressure_bar = 0.0
min_stability_margin = 1.0
min_loop_damping_ratio = -1.0
swarm_size = 8
swarm_iterations = 6
polish_iterations = 25
search_seed = 3

[[variable]]
key = "controller.kp_v_per_m"
min = 1.0
max = 120.0
"#,
    );
    let s = study::parse(&path, &t).unwrap_or_else(|e| panic!("{e}"));
    let ev = optimise::prepare(&s).unwrap();
    // brute force on a fine grid, then refined around its best
    let grid: Vec<Vec<f64>> = (0..=119).map(|k| vec![1.0 + k as f64]).collect();
    let evals: Vec<_> = ev.evaluate_all(&grid).into_iter().flatten().collect();
    let err = |e: &heavecomp::optimise::evaluate::Evaluation| {
        if e.status == heavecomp::optimise::evaluate::Status::Ok {
            e.metrics.map_or(f64::INFINITY, |m| m.load_error_m)
        } else {
            f64::INFINITY
        }
    };
    let (k, _) = evals.iter().enumerate().min_by(|a, b| err(a.1).total_cmp(&err(b.1))).unwrap();
    let fine: Vec<Vec<f64>> = (0..=100).map(|j| vec![(grid[k][0] - 1.0 + 0.02 * j as f64).clamp(1.0, 120.0)]).collect();
    let fine_e: Vec<_> = ev.evaluate_all(&fine).into_iter().flatten().collect();
    let (j, brute) = fine_e.iter().enumerate().map(|(j, e)| (j, err(e))).min_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
    let kp_brute = fine[j][0];
    let o = optimise::run(&ev, &RunOptions::default()).unwrap();
    let best = &o.rows[o.levels[0].best.unwrap()].eval;
    let found = best.metrics.unwrap().load_error_m;
    eprintln!(
        "search: {found} at kp {:?} ({} evaluations); brute force: {brute} at kp {kp_brute}",
        best.x,
        o.rows.len()
    );
    assert!(found <= brute * 1.01, "search {found} at kp {:?}, brute force {brute} at kp {kp_brute}", best.x);
    assert!(
        (best.x[0] - kp_brute).abs() <= 0.01 * kp_brute.max(1.0) || found <= brute,
        "kp {} vs {kp_brute}",
        best.x[0]
    );
    // the optimum is the stability limit, inside the bounds
    assert!(kp_brute > 1.5 && kp_brute < 119.0, "{kp_brute}");
    let m = fine_e[j].metrics.unwrap();
    assert!((1.0..1.01).contains(&m.stability_margin), "{}", m.stability_margin);
    // PD only: tens of millimetres, not the fraction of a millimetre the full controller gets
    assert!((0.0595..0.0615).contains(&m.load_error_m), "{}", m.load_error_m);
    // the whole loop is linearly stable there, lightly damped (the cable–load mode)
    assert!(m.loop_damping_ratio > 0.0 && m.loop_damping_ratio < 0.01, "{}", m.loop_damping_ratio);
}

#[test]
fn bad_optimiser_settings_fail_before_any_work() {
    let path = studies().join("optimise_quick.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    for (from, to, want) in [
        ("key = \"cylinder.bore_mm\"", "key = \"cylinder.bore_in\"", "`cylinder.bore_in` is not set in design"),
        ("key = \"cylinder.bore_mm\"", "key = \"cylinder.bore_mm.x\"", "`cylinder.bore_mm.x` is not set in design"),
        ("design = \"cylinder\"\nduration_s", "design = \"cylindre\"\nduration_s", "no design named `cylindre`"),
        ("min = 170.0", "min = 270.0", "min < max"),
        ("min = 260.0", "min = -10.0", "variable[0].min"),
    ] {
        assert!(text.contains(from), "{from}");
        let t = text.edit_once(from, to);
        let msg = match study::parse(&path, &t) {
            Err(e) => e.to_string(),
            Ok(s) => optimise::prepare(&s).err().expect("refused").to_string(),
        };
        assert!(msg.contains(want), "`{want}` not in: {msg}");
        eprintln!("{msg}");
        assert!(msg.contains("optimise_quick.toml"), "{msg}");
    }
}

#[test]
fn the_search_can_start_from_the_sizing() {
    let path = studies().join("sizing_table6.toml");
    let mut t = std::fs::read_to_string(&path).unwrap();
    t.push_str(
        r#"
[optimise]
design = "cylinder"
cases = ["lc1-3000m"]
duration_s = 20.0
seeds = [1]
start_from_sizing = true
swarm_iterations = 0
polish_iterations = 0

[[variable]]
key = "cylinder.bore_mm"
min = 150.0
max = 250.0
"#,
    );
    let s = study::parse(&path, &t).unwrap_or_else(|e| panic!("{e}"));
    let sized = heavecomp::sizing::size_study(&s).unwrap();
    let ev = optimise::prepare(&s).unwrap();
    let x0 = optimise::start_point(&ev);
    // the sized bore (189.9 mm), rounded to 0.1 mm in the sized design
    let bore = sized[0].classical.bore_m.unwrap() * 1e3;
    assert!((x0[0] - bore).abs() < 0.06, "{} vs {bore}", x0[0]);
    let o = optimise::run(&ev, &RunOptions::default()).unwrap();
    assert_eq!(o.rows.len(), 1);
    assert_eq!(o.rows[0].phase, "start");
}

/// A checkpoint written for another study is refused with what changed, never mixed in.
#[test]
fn a_checkpoint_of_another_study_is_refused_naming_what_changed() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(studies().join("optimise_quick.toml")).unwrap();
    let study = dir.path().join("q.toml");
    let out = dir.path().join("out");
    let (s, o) = (study.to_str().unwrap(), out.to_str().unwrap());
    std::fs::write(&study, &text).unwrap();
    let first = run_cli(&["optimise", s, "--out", o, "--stop-after", "3"]);
    assert_eq!(first.status.code(), Some(130));
    for (from, to, changed) in [
        ("seeds = [11, 12]", "seeds = [11, 13]", "optimise.seeds"),
        ("min = 260.0", "min = 265.0", "variable.0.min"),
        ("kp_v_per_m = 12.0", "kp_v_per_m = 12.5", "design.cylinder.controller.kp_v_per_m"),
    ] {
        std::fs::write(&study, text.edit(from, to)).unwrap();
        let r = run_cli(&["optimise", s, "--out", o, "--resume"]);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{err}");
        assert!(err.contains("different optimisation") && err.contains(changed), "`{changed}` not in: {err}");
        assert!(!out.join("best.toml").exists());
    }
    // the same study resumes; a name or description change is not a change of the evaluations
    std::fs::write(&study, text.edit("name = \"Quick optimisation check\"", "name = \"renamed\"")).unwrap();
    let r = run_cli(&["optimise", s, "--out", o, "--resume"]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    // and without --resume an old checkpoint is started afresh
    let r = run_cli(&["optimise", s, "--out", o, "--stop-after", "2"]);
    assert_eq!(r.status.code(), Some(130));
    assert_eq!(std::fs::read_to_string(out.join("checkpoint.jsonl")).unwrap().lines().count(), 3);
}

/// The accumulator's compression-ratio constraint: the start of `optimise_accumulator.toml`
/// (600 L precharged to 130 bar) has its highest gas pressure over its precharge as a figure,
/// and a limit below that figure makes it a constraint row naming the ratio; above it, not.
#[test]
fn the_precharge_ratio_is_a_figure_and_a_constraint() {
    let path = studies().join("optimise_accumulator.toml");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .edit("seeds = [1, 2, 3]", "seeds = [1]")
        .edit("duration_s = 300.0\nseeds", "duration_s = 30.0\nseeds");
    let ratio_of = |limit: f64| {
        let t = text.edit("max_precharge_ratio = 4.0", &format!("max_precharge_ratio = {limit}"));
        let s = study::parse(&path, &t).unwrap_or_else(|e| panic!("{e}"));
        let ev = optimise::prepare(&s).unwrap();
        let e = ev.evaluate_all(&[optimise::start_point(&ev)]).pop().flatten().unwrap();
        (e.metrics.unwrap().precharge_ratio.unwrap(), e.reason)
    };
    let (r, reason) = ratio_of(50.0);
    // the gas is precharged below the working pressure and compressed further by the stroke
    assert!(r > 1.0 && r < 4.0, "{r}");
    assert!(!reason.contains("precharge"), "{reason}");
    let (r2, reason) = ratio_of(0.99 * r);
    assert_eq!(r, r2);
    assert!(reason.contains("× the precharge >"), "{reason}");
}

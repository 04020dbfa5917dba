//! The `tune` task: a controller optimum that can be derived, the tuned study as a runnable
//! study that the later tasks run, and the refusals.

mod common;
use common::{Edit, refused};

use heavecomp::optimise::RunOptions;
use heavecomp::tasks::tune::tune_study;

/// The table 6 cylinder of `studies/optimise_quick.toml` with a PD controller only (no
/// feedforward, no tension feedback), on load case 1, tuned on K_p alone.
fn pd_cylinder(tune: &str) -> String {
    let text = std::fs::read_to_string(common::root().join("studies/optimise_quick.toml")).unwrap();
    let cut = text.find("[optimise]").unwrap();
    let mut t = text[..cut]
        .edit("tasks = [\"optimise\"]", "tasks = [\"tune\", \"simulate\"]")
        .edit("feedforward = true", "feedforward = false")
        .edit("tension_feedback = true", "tension_feedback = false")
        .edit("tension_gain = 0.2\n", "");
    t.push_str(tune);
    t
}

const KP_ONLY: &str = r#"
[tune]
cases = ["lc1-3000m"]
duration_s = 40.0
seeds = [5]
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
"#;

/// The PD controller's load error falls as K_p rises, so the best K_p is the largest that the
/// stability criterion (5.4) admits. Its margin 2ζ_hω_h/K_v is inversely proportional to the
/// loop gain K_v, itself proportional to K_p (the valve, the actuator and the sheave do not
/// change): margin(K_p) = margin(K_p0)·K_p0/K_p, so the limit margin 1 lies at
/// K_p* = K_p0·margin(K_p0). `tune` must find that K_p; the evaluations it journalled must show
/// the proportionality it rests on and the error falling with the gain.
#[test]
fn tune_finds_the_gain_that_the_stability_criterion_gives() {
    let dir = tempfile::tempdir().unwrap();
    let s = common::study("tune_pd.toml", &pd_cylinder(KP_ONLY));
    let (tuned, _) = tune_study(&s, dir.path(), &RunOptions::default()).unwrap();
    let t = &tuned.designs[0];
    assert!(t.feasible);
    let start = t.start().unwrap();
    let m0 = start.metrics.unwrap();
    let kp0 = start.x[0];
    let derived = kp0 * m0.stability_margin;
    // the derivation's premise: margin × K_p is the same for every candidate
    let products: Vec<(f64, f64)> = t
        .outcome
        .rows
        .iter()
        .filter_map(|r| r.eval.metrics.map(|m| (r.eval.x[0], m.stability_margin * r.eval.x[0])))
        .collect();
    for (kp, p) in &products {
        assert!((p / derived - 1.0).abs() < 1e-9, "margin × K_p at {kp}: {p} against {derived}");
    }
    // and the error falls with the gain below the limit
    let mut below: Vec<(f64, f64)> = t
        .outcome
        .rows
        .iter()
        .filter(|r| r.eval.x[0] <= derived)
        .filter_map(|r| r.eval.metrics.map(|m| (r.eval.x[0], m.load_error_m)))
        .collect();
    below.sort_by(|a, b| a.0.total_cmp(&b.0));
    below.dedup_by(|a, b| a.0 == b.0);
    assert!(below.len() >= 3, "{below:?}");
    for w in below.windows(2) {
        assert!(w[1].1 < w[0].1, "the error rises from K_p {} to {}: {below:?}", w[0].0, w[1].0);
    }
    let found = t.chosen[0];
    eprintln!("K_p0 {kp0}, margin {}, derived K_p* {derived}, tune {found}", m0.stability_margin);
    assert!(derived > 1.5 && derived < 119.0, "{derived}");
    // the search ends just inside the limit
    assert!(found <= derived * (1.0 + 1e-12), "{found} beyond the limit {derived}");
    // measured 9e-6 inside; the polish stops within 1e-4 of it
    assert!(found > derived * (1.0 - 1e-4), "{found} against the derived {derived}");
    // the tuned study holds the tuned gain and is what the later task ran
    let text = std::fs::read_to_string(dir.path().join("tuned.toml")).unwrap();
    let back = heavecomp::study::parse(&dir.path().join("tuned.toml"), &text).unwrap();
    let d = back.designs.iter().find(|d| d.head.name == "cylinder").unwrap();
    assert_eq!(d.controller.kp_v_per_m, found);
    assert!(!back.meta.tasks.contains(&heavecomp::study::schema::Task::Tune));
    assert!(back.tune.is_none() && back.variables.is_empty());
}

/// `tune` then `simulate` in one run gives the same runs as `simulate` of the `tuned.toml` it
/// wrote; `keep_untuned` runs the design as given beside it, identical to the study untuned.
#[test]
fn the_later_tasks_run_the_tuned_study() {
    let dir = tempfile::tempdir().unwrap();
    let tune = KP_ONLY
        .edit("search_seed = 3", "search_seed = 3\nkeep_untuned = true")
        .edit("swarm_iterations = 6\npolish_iterations = 25", "swarm_iterations = 2\npolish_iterations = 4");
    let text = pd_cylinder(&tune).edit("duration_s = 300.0", "duration_s = 30.0");
    let study = dir.path().join("study.toml");
    std::fs::write(&study, &text).unwrap();
    let run = |args: &[&std::path::Path]| {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_heavecomp")).arg("run").args(args).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    run(&[&study, std::path::Path::new("--out"), &a]);
    run(&[&a.join("tuned.toml"), std::path::Path::new("--out"), &b]);
    let runs = std::fs::read_to_string(a.join("runs.csv")).unwrap();
    assert_eq!(runs, std::fs::read_to_string(b.join("runs.csv")).unwrap());
    assert!(runs.contains("\ncylinder-as-given,") && runs.contains("\ncylinder,"), "{runs}");
    // the design as given runs as the untuned study does
    let plain = dir.path().join("plain.toml");
    std::fs::write(&plain, text.edit("tasks = [\"tune\", \"simulate\"]", "tasks = [\"simulate\"]")).unwrap();
    let c = dir.path().join("c");
    run(&[&plain, std::path::Path::new("--out"), &c]);
    let given: Vec<String> =
        runs.lines().filter(|l| l.starts_with("cylinder-as-given,")).map(|l| l[17..].to_string()).collect();
    let untuned: Vec<String> = std::fs::read_to_string(c.join("runs.csv"))
        .unwrap()
        .lines()
        .filter(|l| l.starts_with("cylinder,"))
        .map(|l| l[8..].to_string())
        .collect();
    assert_eq!(given, untuned);
    let report = std::fs::read_to_string(a.join("report.md")).unwrap();
    assert!(report.contains("## Tuned controllers"), "{report}");
    for f in ["tune.csv", "tune.json", "tune/cylinder/evaluations.csv", "tune/cylinder/convergence.csv"] {
        assert!(a.join(f).exists(), "{f}");
    }
    assert!(!a.join("tune/cylinder/checkpoint.jsonl").exists());
}

#[test]
fn tune_without_a_controller_variable_is_refused() {
    let no_var = KP_ONLY.split("[[variable]]").next().unwrap().to_string();
    refused("tune_no_variable", &pd_cylinder(&no_var), &["`variable`", "at least one [[variable]] of the controller"]);
    let hardware = KP_ONLY
        .edit("controller.kp_v_per_m", "cylinder.bore_mm")
        .edit("min = 1.0\nmax = 120.0", "min = 150.0\nmax = 250.0");
    refused(
        "tune_hardware",
        &pd_cylinder(&hardware),
        &["variable[0].key", "`cylinder.bore_mm` is not a controller key"],
    );
    refused(
        "tune_robust_nominal",
        &pd_cylinder(&KP_ONLY.edit("[tune]\n", "[tune]\nrobust = true\n")),
        &["tune.robust", "[uncertainty]"],
    );
    refused(
        "tune_unknown_design",
        &pd_cylinder(&KP_ONLY.edit("[tune]\n", "[tune]\ndesigns = [\"motor\"]\n")),
        &["tune.designs[0]", "no design named `motor`"],
    );
    refused(
        "tune_unset_filter",
        &pd_cylinder(
            &KP_ONLY.edit("controller.kp_v_per_m", "controller.force_low_pass_hz").edit("max = 120.0", "max = 40.0"),
        ),
        // on the continuous PD controller without the tension loop the filter cannot act
        &["variable[0].key", "`controller.force_low_pass_hz` in design `cylinder` has no effect"],
    );
    // where it can act (a digital controller with the tension loop) it needs a starting value
    refused(
        "tune_unset_filter_digital",
        &pd_cylinder(
            &KP_ONLY.edit("controller.kp_v_per_m", "controller.force_low_pass_hz").edit("max = 120.0", "max = 40.0"),
        )
        .edit_once("tension_feedback = false", "tension_feedback = true\ncycle_time_s = 0.01"),
        &["variable[0].key", "not set in design `cylinder`"],
    );
    refused(
        "tune_and_optimise",
        &(pd_cylinder(KP_ONLY).edit("tasks = [\"tune\", \"simulate\"]", "tasks = [\"tune\", \"optimise\"]")
            + "\n[optimise]\ndesign = \"cylinder\"\n"),
        &["study.tasks", "`optimise` and `tune`"],
    );
    refused("tune_table_missing", &pd_cylinder(""), &["study.tasks", "`tune` needs a [tune] table"]);
}

/// The controller's cycle time is the hardware's: `tune` refuses it as a variable with the
/// reason, before any work.
#[test]
fn tune_refuses_the_controllers_cycle_time_as_hardware() {
    let text = pd_cylinder(KP_ONLY).edit(
        "key = \"controller.kp_v_per_m\"\nmin = 1.0\nmax = 120.0",
        "key = \"controller.kp_v_per_m\"\nmin = 1.0\nmax = 120.0\n\n[[variable]]\nkey = \"controller.cycle_time_s\"\nmin = 0.005\nmax = 0.02",
    );
    refused("tune_cycle_time", &text, &["variable[1].key", "controller.cycle_time_s", "computer and bus"]);
}

/// `tuned.toml` is written beside the outputs, not beside the study: its data paths (the
/// operability record, the RAO file) are rewritten to resolve from there, so the shipped
/// `reports/decide_site_A/tuned.toml` — and every `best.toml` and `tuned.toml` of the
/// reports — loads where it lies (issue 36).
#[test]
fn a_tuned_study_loads_where_it_is_written() {
    let path = common::root().join("reports/decide_site_A/tuned.toml");
    let s = heavecomp::study::load(&path).unwrap_or_else(|e| panic!("{e}"));
    assert!(s.operability.is_some() && s.vessel.is_some());
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("record = \"../../studies/data/sea_states_hourly_A.csv\""), "{text}");
    // and so does every tuned or best study the reports hold
    let mut stack = vec![common::root().join("reports")];
    let mut n = 0;
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.file_name().is_some_and(|f| f == "best.toml" || f == "tuned.toml") {
                heavecomp::study::load(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
                n += 1;
            }
        }
    }
    assert!(n >= 18, "{n} written studies found");
}

/// The heave predictor's order is a whole number: `tune` searches it over whole numbers (the
/// swarm's values rounded, written as integers), so a study with it as a variable loads and its
/// candidates are valid designs (issue 36: it was refused for a fractional value).
#[test]
fn an_integer_key_is_tuned_over_whole_numbers() {
    let text = std::fs::read_to_string(common::root().join("studies/tms_tuned.toml")).unwrap();
    let text = text
        .edit(
            "based_on = \"pd-ff-tension\"\n[design.controller]",
            "based_on = \"pd-ff-tension\"\n[design.heave_predictor]\nhorizon_s = 0.1\n[design.controller]",
        )
        .edit("[[variable]]\nkey = \"controller.kp_v_per_m\"", "[[variable]]\nkey = \"heave_predictor.order\"\nmin = 8.0\nmax = 24.0\n\n[[variable]]\nkey = \"controller.kp_v_per_m\"");
    let study = heavecomp::study::parse(&common::root().join("studies/_integer_tune.toml"), &text)
        .unwrap_or_else(|e| panic!("{e}"));
    let v = heavecomp::optimise::variables::Variable::new(&study.variables[0]).unwrap();
    assert!(v.integer);
    for u in [0.0, 0.31, 0.5, 0.77, 1.0] {
        let x = v.snap(v.from_unit(u));
        assert_eq!(x.fract(), 0.0, "{x}");
        let mut doc = study.document.clone();
        v.set(&mut doc, "tuned", x).unwrap();
        let s = heavecomp::study::from_document(&study.path, doc).unwrap_or_else(|e| panic!("order {x}: {e}"));
        assert_eq!(s.design("tuned").unwrap().heave_predictor.as_ref().unwrap().order, x as u64);
    }
}

/// The seas `tune` scales from `[sea]` must be seas `[sea]` admits: a factor that takes H_s or
/// T_p outside its declared range is refused at load with the factor's key (issue 36).
#[test]
fn tuning_seas_beyond_what_a_sea_may_be_are_refused() {
    let text = std::fs::read_to_string(common::root().join("studies/tms_tuned.toml")).unwrap();
    refused(
        "tune_hs_beyond",
        &text.edit("[tune]\n", "[tune]\nhs_factors = [1.0, 25.0]\n"),
        &["tune.hs_factors[1]", "outside the 0.01–30 m"],
    );
    refused(
        "tune_tp_beyond",
        &text.edit("[tune]\n", "[tune]\ntp_factors = [0.05, 1.0]\n"),
        &["tune.tp_factors[0]", "outside the 1–40 s"],
    );
}

/// `--resume` of a tune fingerprints what `optimise` does: a longer search or another design
/// beside it resumes; a change of what a candidate's evaluation is (the tuning's duration, the
/// design's hardware) is refused naming it.
#[test]
fn a_tune_resumes_as_an_optimisation_does() {
    let dir = tempfile::tempdir().unwrap();
    let text = pd_cylinder(KP_ONLY);
    let stop = RunOptions { stop_after: Some(3), ..Default::default() };
    let first = tune_study(&common::study("tune_resume.toml", &text), dir.path(), &stop);
    assert!(first.is_err(), "stopped after 3 evaluations");
    let resume = RunOptions { resume: true, stop_after: Some(2), ..Default::default() };
    // how the search walks is not what an evaluation is
    let longer = text.edit("swarm_iterations = 6", "swarm_iterations = 9").edit("search_seed = 3", "search_seed = 4");
    let r = tune_study(&common::study("tune_resume.toml", &longer), dir.path(), &resume);
    let e = r.err().map(|e| e.to_string()).unwrap_or_default();
    assert!(!e.contains("different optimisation"), "{e}");
    for (from, to, changed) in [
        ("duration_s = 40.0", "duration_s = 45.0", "tune.duration_s"),
        ("bore_mm = 190.0", "bore_mm = 200.0", "cylinder.bore_mm"),
    ] {
        let r = tune_study(&common::study("tune_resume.toml", &text.edit_once(from, to)), dir.path(), &resume);
        let e = r.err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e.contains("different optimisation") && e.contains(changed), "`{changed}` not in: {e}");
    }
}

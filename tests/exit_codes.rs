//! The command line's exit codes (README, "Exit codes"): 0 done, 1 the work failed, 2 usage
//! errors and invalid input, 130 interrupted; and every argument has a help text.

mod common;
use common::Edit;
use std::path::Path;
use std::process::{Command, Output};

fn heavecomp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_heavecomp")).args(args).current_dir(common::root()).output().unwrap()
}

fn code(o: &Output) -> i32 {
    o.status.code().expect("exited, not killed")
}

/// A shipped study shortened to `seconds`, written into `dir`.
fn short(dir: &Path, file: &str, seconds: &str, edits: &[(&str, &str)]) -> String {
    let mut text = std::fs::read_to_string(common::root().join("studies").join(file)).unwrap();
    text = text.edit("duration_s = 300.0", &format!("duration_s = {seconds}"));
    for (a, b) in edits {
        text = text.edit(a, b);
    }
    let p = dir.join(file);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn usage_errors_and_invalid_input_exit_2() {
    for args in [&["run"][..], &["frobnicate"], &["simulate"], &["spectrum", "--kind", "jonswap"]] {
        let o = heavecomp(args);
        assert_eq!(code(&o), 2, "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    }
    let dir = tempfile::tempdir().unwrap();
    let bad = short(dir.path(), "tms_rotational.toml", "10.0", &[("mass_t = 30.0", "mass_t = -30.0")]);
    let o = heavecomp(&["run", &bad, "--out", dir.path().join("o").to_str().unwrap()]);
    assert_eq!(code(&o), 2);
    assert!(String::from_utf8_lossy(&o.stderr).contains("mass_t"));
    // a design the study does not have: named, with the ones it has
    let o = heavecomp(&["simulate", "studies/tms_rotational.toml", "--design", "nope", "--out", "/nonexistent"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(code(&o), 2, "{err}");
    assert!(err.contains("`nope`") && err.contains("`pd`") && err.contains("`pd-ff-tension`"), "{err}");
    let o = heavecomp(&["simulate", "studies/tms_rotational.toml", "--case", "deep", "--out", "/nonexistent"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(code(&o), 2, "{err}");
    assert!(err.contains("`deep`") && err.contains("`3000m-30t`"), "{err}");
    // a study without sizing tables has nothing to size
    assert_eq!(code(&heavecomp(&["size", "studies/tms_rotational.toml", "--out", "/nonexistent"])), 2);
}

#[test]
fn a_run_that_diverges_exits_1_with_the_reason_and_keeps_its_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let study = short(
        dir.path(),
        "tms_rotational.toml",
        "20.0",
        &[
            ("integrator = \"dormand-prince\"", "integrator = \"rk4\""),
            ("step_s = 1e-4", "step_s = 1e-2"),
            ("spool_natural_frequency_hz = 30.0", "spool_natural_frequency_hz = 100.0"),
        ],
    );
    let out = dir.path().join("out");
    let o = heavecomp(&["simulate", &study, "--design", "pd-ff-tension", "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(code(&o), 1, "{err}");
    assert!(err.contains("ended unstable") && err.contains("pd-ff-tension"), "{err}");
    assert!(out.join("pd-ff-tension/3000m-30t/summary.json").exists(), "the outputs of the failed run are kept");
    // a stable study exits 0
    let ok = short(dir.path(), "compare_table6.toml", "5.0", &[]);
    let o = heavecomp(&["simulate", &ok, "--out", dir.path().join("ok").to_str().unwrap()]);
    assert_eq!(code(&o), 0, "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn an_output_that_cannot_be_written_exits_1_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let study = short(dir.path(), "compare_table6.toml", "2.0", &[]);
    // a file where the output folder should be
    let blocker = dir.path().join("blocked");
    std::fs::write(&blocker, "not a folder").unwrap();
    let o = heavecomp(&["simulate", &study, "--out", blocker.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(code(&o), 1, "{err}");
    assert!(err.contains("cannot write") && err.contains("timeseries.csv"), "{err}");
}

#[test]
fn an_interrupted_optimisation_exits_130_and_keeps_its_checkpoint() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let o =
        heavecomp(&["optimise", "studies/optimise_quick.toml", "--out", out.to_str().unwrap(), "--stop-after", "5"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(code(&o), 130, "{err}");
    assert!(err.contains("--resume"), "{err}");
    assert_eq!(std::fs::read_to_string(out.join("checkpoint.jsonl")).unwrap().lines().count(), 6);
    // a real Ctrl-C (SIGINT) on a long optimisation: it stops between evaluations
    let out2 = dir.path().join("o2");
    let child = Command::new(env!("CARGO_BIN_EXE_heavecomp"))
        .args(["optimise", "studies/optimise_translational.toml", "--out", out2.to_str().unwrap()])
        .current_dir(common::root())
        .stderr(std::process::Stdio::piped())
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // wait until the first evaluations are journalled
    let journal = out2.join("checkpoint.jsonl");
    let t0 = std::time::Instant::now();
    while std::fs::read_to_string(&journal).map_or(0, |t| t.lines().count()) < 2 {
        assert!(t0.elapsed().as_secs() < 120, "no evaluation journalled");
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    let kill = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(kill.success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(code(&o), 130, "{}", String::from_utf8_lossy(&o.stderr));
    assert!(journal.exists() && !out2.join("best.toml").exists());
}

#[test]
fn every_argument_has_a_help_text() {
    for cmd in ["run", "simulate", "inspect", "size", "optimise", "compare", "spectrum", "gas", "reference"] {
        let o = heavecomp(&[cmd, "-h"]);
        assert_eq!(code(&o), 0);
        let text = String::from_utf8_lossy(&o.stdout);
        let mut section = "";
        for line in text.lines() {
            if line.ends_with(':') && !line.starts_with(' ') {
                section = line;
                continue;
            }
            if (section == "Arguments:" || section == "Options:") && line.starts_with("  ") && !line.trim().is_empty() {
                // `  --out <DIR>  Output folder …`: the argument, two spaces, its help
                let arg_end = line.trim_start().find("  ");
                let help = arg_end.map(|k| line.trim_start()[k..].trim()).unwrap_or("");
                assert!(!help.is_empty(), "`heavecomp {cmd}`: no help for `{}`", line.trim());
            }
        }
    }
}

#[test]
fn a_closed_pipe_ends_the_output_quietly() {
    use std::io::Read;
    let omegas: Vec<String> = (1..=5_000).map(|i| format!("{:.4}", 0.1 + 5e-4 * i as f64)).collect();
    let mut child = Command::new(env!("CARGO_BIN_EXE_heavecomp"))
        .args(["spectrum", "--kind", "pm", "--hs-m", "2", "--tp-s", "8", "--omega-rad-s", &omegas.join(",")])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 64];
    child.stdout.as_mut().unwrap().read_exact(&mut first).unwrap();
    drop(child.stdout.take()); // as `| head -c 64` does
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(code(&o), 0, "{err}");
    assert!(String::from_utf8_lossy(&first).starts_with("omega_rad_s,s_m2s_per_rad"));
}

/// `run` with the optimise task stops on Ctrl-C with its checkpoint and goes on with --resume
/// (here with fewer restarts: the search settings are not part of what an evaluation is).
#[test]
fn run_stops_on_ctrl_c_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(common::root().join("studies/optimise_quick.toml")).unwrap();
    let study = dir.path().join("q.toml");
    std::fs::write(&study, text.edit("restarts = 4", "restarts = 60")).unwrap();
    let out = dir.path().join("out");
    let child = Command::new(env!("CARGO_BIN_EXE_heavecomp"))
        .args(["run", study.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .stderr(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let journal = out.join("checkpoint.jsonl");
    let t0 = std::time::Instant::now();
    while std::fs::read_to_string(&journal).map_or(0, |t| t.lines().count()) < 6 {
        assert!(t0.elapsed().as_secs() < 120, "no evaluation journalled");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    assert!(Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap().success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(code(&o), 130, "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--resume"));
    assert!(!out.join("report.md").exists() && journal.exists());
    let kept = std::fs::read_to_string(&journal).unwrap().lines().count() - 1;
    std::fs::write(&study, &text).unwrap();
    let o = heavecomp(&["run", study.to_str().unwrap(), "--out", out.to_str().unwrap(), "--resume"]);
    assert_eq!(code(&o), 0, "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("report.md").exists() && out.join("best.toml").exists() && !journal.exists());
    assert!(kept >= 5, "{kept} evaluations kept");
}

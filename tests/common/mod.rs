#![allow(dead_code)]
//! Helpers shared by the integration tests.

use heavecomp::study::assemble::{self, AnySystem};
use heavecomp::study::build::{self, AnyRig};
use heavecomp::study::{Study, parse};
use heavecomp::system::{RunResult, run};
use std::path::{Path, PathBuf};

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Parses study text as if it were `tests/<name>`.
pub fn study(name: &str, text: &str) -> Study {
    parse(&root().join("tests").join(name), text).unwrap_or_else(|e| panic!("{e}"))
}

/// Loads a shipped study.
pub fn shipped(name: &str) -> Study {
    heavecomp::study::load(&root().join("studies").join(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// Runs design `design` on case `case`.
pub fn run_design(s: &Study, design: &str, case: &str) -> RunResult {
    let d = s.designs.iter().find(|d| d.head.name == design).expect("design");
    let c = s.cases.iter().find(|c| c.spec.name == case).expect("case");
    let tip = build::tip_table(s, s.simulation.duration_s);
    let settings = build::run_settings(s, s.simulation.duration_s);
    match assemble::system(s, d, c, tip).unwrap() {
        AnySystem::Translational(p) => run(&p, &settings),
        AnySystem::Rotational(p) => run(&p, &settings),
    }
}

/// Runs rig `name`.
pub fn run_rig(s: &Study, name: &str) -> RunResult {
    let r = s.rigs.iter().find(|r| r.head.name == name).expect("rig");
    let settings = build::run_settings(s, r.head.duration_s.unwrap_or(s.simulation.duration_s));
    match build::rig(r) {
        AnyRig::Cylinder(p) => run(&p, &settings),
        AnyRig::Motor(p) => run(&p, &settings),
    }
}

/// Reads a CSV file into named columns.
pub fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let h: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let mut cols = vec![Vec::new(); h.len()];
    for rec in r.records() {
        for (i, v) in rec.unwrap().iter().enumerate() {
            cols[i].push(v.parse().unwrap());
        }
    }
    (h, cols)
}

/// The heave figures of a heave-compensation run.
pub fn heave(r: &RunResult) -> &heavecomp::system::HeaveFigures {
    r.summary.heave().expect("a heave-compensation run")
}

/// Largest energy residual a run may leave, as a fraction of the gross energy flow: every
/// shipped run closes to 5e-10 or better with Dormand–Prince at rtol 1e-6 (about 1e-14 with RK4).
pub const MAX_CLOSURE: f64 = 1e-8;

/// Edits of study text that fail loudly when the text to replace is not there (a shipped study
/// changed under the test).
pub trait Edit {
    /// Every `from` replaced by `to`.
    fn edit(&self, from: &str, to: &str) -> String;
    /// The first `from` replaced by `to`.
    fn edit_once(&self, from: &str, to: &str) -> String;
}

impl<T: AsRef<str> + ?Sized> Edit for T {
    fn edit(&self, from: &str, to: &str) -> String {
        let s = self.as_ref();
        assert!(s.contains(from), "the study text has no `{from}`");
        s.replace(from, to)
    }
    fn edit_once(&self, from: &str, to: &str) -> String {
        let s = self.as_ref();
        assert!(s.contains(from), "the study text has no `{from}`");
        s.replacen(from, to, 1)
    }
}

/// Asserts that two CSV or JSON files hold the same text with every number equal within `rtol`
/// (relative, or absolutely for numbers below 1e-12).
pub fn same_numbers(expected: &Path, actual: &Path, rtol: f64) {
    let read = |p: &Path| std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    let (a, b) = (read(expected), read(actual));
    // split into numbers and the text between them
    fn tokens(s: &str) -> Vec<String> {
        let mut out = Vec::new();
        let mut cur = String::new();
        let mut number = false;
        for c in s.chars() {
            let starts = c.is_ascii_digit() || ((c == '-' || c == '+' || c == '.') && !number);
            let continues = c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '-' | '+');
            let is_num = if number { continues } else { starts };
            if is_num != number && !cur.is_empty() {
                out.push(std::mem::take(&mut cur));
            }
            number = is_num;
            cur.push(c);
        }
        out.push(cur);
        out
    }
    let (ta, tb) = (tokens(&a), tokens(&b));
    assert_eq!(ta.len(), tb.len(), "{}: different shape from {}", actual.display(), expected.display());
    for (x, y) in ta.iter().zip(&tb) {
        match (x.parse::<f64>(), y.parse::<f64>()) {
            (Ok(u), Ok(v)) => {
                let ok = (u - v).abs() <= rtol * u.abs().max(v.abs()) || (u - v).abs() < 1e-12;
                assert!(ok, "{}: {v} where {} has {u}", actual.display(), expected.display());
            }
            _ => assert_eq!(x, y, "{}: text differs from {}", actual.display(), expected.display()),
        }
    }
}

/// Writes `text` as `<name>.toml` and runs `heavecomp run` on it: it must be refused as invalid
/// input (exit 2) with the file name and every one of `expect` in its message, and write nothing.
pub fn refused(name: &str, text: &str, expect: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join(format!("{name}.toml"));
    std::fs::write(&study, text).unwrap();
    let out = dir.path().join("out");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_heavecomp"))
        .arg("run")
        .arg(&study)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{name}: accepted or not refused as invalid input: {err}");
    assert!(err.contains(&format!("{name}.toml")), "{name}: no file name in: {err}");
    for e in expect {
        assert!(err.contains(e), "{name}: `{e}` not in: {err}");
    }
    assert!(!out.exists(), "{name}: output written");
}

/// Every file under `dir` by its path relative to `dir`, with its bytes, sorted by path.
pub fn output_files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push((p.strip_prefix(dir).unwrap().display().to_string(), std::fs::read(&p).unwrap()));
            }
        }
    }
    out.sort();
    out
}

/// Mean frequency of `x` (its mean removed) from its upward zero crossings, linearly
/// interpolated between samples at times `t`, Hz.
pub fn frequency_hz(t: &[f64], x: &[f64]) -> f64 {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let mut crossings = Vec::new();
    for i in 1..x.len() {
        let (a, b) = (x[i - 1] - mean, x[i] - mean);
        if a < 0.0 && b >= 0.0 {
            crossings.push(t[i - 1] + (t[i] - t[i - 1]) * (-a) / (b - a));
        }
    }
    assert!(crossings.len() >= 4, "too few oscillations");
    (crossings.len() - 1) as f64 / (crossings.last().unwrap() - crossings[0])
}

/// Site A's study (typical sensors, the 10 ms controller) as a 200 s `simulate` in a calm sea
/// (H_s 0.5 m, T_p 6 s): where the table 6 motor's sensors' noise rings its motor–drum mode
/// and the table 7 variable motor's low chamber empties (docs/operability.md).
pub fn site_a_calm() -> String {
    let text = std::fs::read_to_string(root().join("studies/operability_site_A.toml")).unwrap();
    let (i, j) = (text.find("[operability]").unwrap(), text.find("[cable]").unwrap());
    format!("{}{}", &text[..i], &text[j..])
        .edit("tasks = [\"operability\"]", "tasks = [\"simulate\"]")
        .edit("hs_m = 1.5", "hs_m = 0.5")
        .edit("tp_s = 8.0", "tp_s = 6.0")
        .edit_once("duration_s = 1200.0", "duration_s = 200.0")
}

#![allow(dead_code)]
//! Helpers shared by the integration tests.

use heavecomp::study::build::{self, AnyRig, AnySystem};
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
    match build::system(d, c, tip).unwrap() {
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

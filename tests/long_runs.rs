//! A long run needs bounded memory: the crane-tip table streams a window at a time and the
//! output rows spill to a temporary file, with the very bits of a run held whole in memory.

mod common;

use heavecomp::crane::tip_table::{FULL_TABLE_LIMIT_BYTES, TipTable, WINDOW_POINTS};
use heavecomp::output::write_csv;
use heavecomp::study::assemble::{self, AnySystem};
use heavecomp::study::build;
use heavecomp::system::{RunResult, RunSettings, run};
use std::sync::Arc;

fn run_with(study: &heavecomp::study::Study, tip: TipTable, settings: &RunSettings) -> RunResult {
    let d = study.design("pd-ff-tension").expect("design");
    let c = &study.cases[0];
    match assemble::system(study, d, c, tip).unwrap() {
        AnySystem::Rotational(p) => run(&p, settings),
        AnySystem::Translational(p) => run(&p, settings),
    }
}

#[test]
fn streamed_table_and_spilled_rows_give_the_bits_of_a_run_held_in_memory() {
    // the TMS crane for 20 minutes: 60 000 tip points (eight windows), 12 000 rows of 15 values
    let study = common::shipped("tms_rotational.toml")
        .edited(|d| {
            d["simulation"]["duration_s"] = 1200.0.into();
        })
        .unwrap();
    let duration = study.simulation.duration_s;
    let dt = study.simulation.tip_table_step_s;
    let crane = build::crane(&study.crane);
    let whole = TipTable::whole(&crane, build::vessel_motion(&study).as_ref(), duration, dt);
    let streamed = TipTable::streamed(&crane, Arc::from(build::vessel_motion(&study)), duration, dt);
    assert!(!whole.is_streamed() && streamed.is_streamed());
    let held = build::run_settings(&study, duration);
    let spilling = RunSettings { rows_in_memory_values: 15 * 500, ..held };

    let a = run_with(&study, whole, &held);
    let b = run_with(&study, streamed, &spilling);
    assert!(a.stable && b.stable);
    assert!(!a.rows.is_spilled() && b.rows.is_spilled());
    assert_eq!(a.rows.len(), 12_001);
    // memory: the streamed run holds a window of the tip table and at most the limit of rows
    assert!(b.rows.memory_bytes() <= 8 * 2 * 15 * 501, "{} bytes of rows in memory", b.rows.memory_bytes());
    assert!(TipTable::streamed(&crane, Arc::from(build::vessel_motion(&study)), 1e6, dt).bytes() == 40 * WINDOW_POINTS);

    // the same bits: every row, the summary, the energy account, the CSV
    let (ra, rb) = (a.rows.to_vec().unwrap(), b.rows.to_vec().unwrap());
    assert_eq!(ra.len(), rb.len());
    assert!(ra.iter().zip(&rb).all(|(x, y)| x.to_bits() == y.to_bits()), "rows differ");
    assert_eq!(serde_json::to_string(&a.summary).unwrap(), serde_json::to_string(&b.summary).unwrap());
    assert_eq!(a.steps, b.steps);
    let dir = std::env::temp_dir().join(format!("heavecomp-long-runs-{}", std::process::id()));
    write_csv(&dir.join("a.csv"), &a.columns, &a.rows).unwrap();
    write_csv(&dir.join("b.csv"), &b.columns, &b.rows).unwrap();
    let (fa, fb) = (std::fs::read(dir.join("a.csv")).unwrap(), std::fs::read(dir.join("b.csv")).unwrap());
    assert!(fa == fb && fa.len() > 1_000_000, "CSV of {} and {} bytes", fa.len(), fb.len());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_table_streams_beyond_its_limit() {
    // the study's own choice: whole up to the limit (4.7 h at 20 ms), streamed beyond
    let study = common::shipped("tms_rotational.toml");
    let dt = study.simulation.tip_table_step_s;
    let limit_s = (FULL_TABLE_LIMIT_BYTES / 40) as f64 * dt;
    assert!(!build::tip_table(&study, 0.9 * limit_s).is_streamed());
    let day = build::tip_table(&study, 86_400.0);
    assert!(day.is_streamed() && day.bytes() == 40 * WINDOW_POINTS);
}

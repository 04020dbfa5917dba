//! Shards of the simulated runs, the as-built samples and the sweep points: three shards run as
//! separate processes (on different thread counts) and merged give the unsharded command's
//! files byte for byte — `run` of `compare_sensors.toml` (as-built draws), `compare` of
//! `vessel_tms.toml` (a `[scatter]` of headings), `run` of `tms_sensors.toml` (runs and a
//! sweep), `simulate --design` with Parquet time series, and runs that diverge; and `merge`
//! refuses parts it cannot trust, naming the part and writing nothing.

mod common;

use common::{Edit, output_files, root};
use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_heavecomp"))
}

/// Runs `args` with `--out out` (the study's folder as working directory); its exit code and
/// stderr.
fn run(args: &[&str], out: &Path, threads: Option<usize>) -> (Option<i32>, String) {
    let mut c = bin();
    c.current_dir(root()).args(args).arg("--out").arg(out);
    if let Some(t) = threads {
        c.env("RAYON_NUM_THREADS", t.to_string());
    }
    let o = c.output().unwrap();
    (o.status.code(), String::from_utf8_lossy(&o.stderr).into_owned())
}

/// The command `args` unsharded into `whole`, then as `count` shards into `parts` (the first
/// on one thread) merged into `merged`: every file of `merged` is `whole`'s, byte for byte, and
/// the exit codes agree. Gives the part files.
fn sharded_equals_whole(args: &[&str], dir: &Path, count: usize) -> Vec<PathBuf> {
    let (whole, parts, merged) = (dir.join("whole"), dir.join("parts"), dir.join("merged"));
    let (code, err) = run(args, &whole, None);
    for k in 1..=count {
        let shard = format!("{k}/{count}");
        let mut a = args.to_vec();
        a.extend(["--shard", &shard]);
        let (c, e) = run(&a, &parts, (k == 1).then_some(1));
        assert_eq!(c, Some(0), "shard {shard}: {e}");
    }
    // a shard writes only its part
    let written: Vec<String> = output_files(&parts).into_iter().map(|(n, _)| n).collect();
    let files: Vec<PathBuf> = (1..=count).map(|k| parts.join(format!("part-{k}-of-{count}.json"))).collect();
    for f in &files {
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        assert!(written.contains(&name), "{name} not in {written:?}");
    }
    assert!(
        written.iter().all(|n| n.starts_with("part-") && (n.ends_with(".json") || n.ends_with(".rows"))),
        "{written:?}"
    );
    let o = bin().arg("merge").arg(&merged).args(&files).output().unwrap();
    assert_eq!(o.status.code(), code, "merge: {}\nunsharded: {err}", String::from_utf8_lossy(&o.stderr));
    let (a, b) = (output_files(&whole), output_files(&merged));
    assert_eq!(a.iter().map(|x| &x.0).collect::<Vec<_>>(), b.iter().map(|x| &x.0).collect::<Vec<_>>());
    assert!(a.len() > 3, "{a:?}");
    for ((k, x), (_, y)) in a.iter().zip(&b) {
        assert!(x == y, "{k} differs between the unsharded and the merged run");
    }
    files
}

#[test]
fn three_shards_of_the_as_built_draws_merge_into_the_unsharded_files() {
    let dir = tempfile::tempdir().unwrap();
    // 4 designs × 2 cases, 8 as-built plants each: 72 runs of 300 s
    sharded_equals_whole(&["run", "studies/compare_sensors.toml"], dir.path(), 3);
    let uncertainty = dir.path().join("merged/cylinder/lc1-3000m/uncertainty.csv");
    assert_eq!(std::fs::read_to_string(uncertainty).unwrap().lines().count(), 9, "8 samples and the header");
}

#[test]
fn three_shards_of_a_scatter_of_seas_merge_into_the_unsharded_comparison() {
    let dir = tempfile::tempdir().unwrap();
    sharded_equals_whole(&["compare", "studies/vessel_tms.toml"], dir.path(), 3);
    assert!(dir.path().join("merged/compare.md").exists());
    assert!(dir.path().join("merged/compare.svg").exists());
}

#[test]
fn three_shards_of_runs_and_a_sweep_merge_into_the_unsharded_report() {
    let dir = tempfile::tempdir().unwrap();
    sharded_equals_whole(&["run", "studies/tms_sensors.toml"], dir.path(), 3);
    assert!(dir.path().join("merged/sweeps.csv").exists() && dir.path().join("merged/report.md").exists());
}

#[test]
fn shards_of_a_selection_in_parquet_and_of_diverging_runs_merge_exactly() {
    let dir = tempfile::tempdir().unwrap();
    sharded_equals_whole(
        &["simulate", "studies/compare_sensors.toml", "--design", "cylinder", "--format", "parquet"],
        &dir.path().join("parquet"),
        2,
    );
    assert!(dir.path().join("parquet/merged/cylinder/lc2-100m/timeseries.parquet").exists());
    // RK4 at 10 ms on a 100 Hz spool diverges (tests/stability.rs): merge exits 1 as simulate
    // does, with the same files (the reasons and the rows up to the divergence)
    let text = std::fs::read_to_string(root().join("studies/tms_rotational.toml"))
        .unwrap()
        .edit("integrator = \"dormand-prince\"", "integrator = \"rk4\"")
        .edit("step_s = 1e-4", "step_s = 1e-2")
        .edit("spool_natural_frequency_hz = 30.0", "spool_natural_frequency_hz = 100.0");
    let study = dir.path().join("diverge.toml");
    std::fs::write(&study, text).unwrap();
    let s = study.to_str().unwrap();
    sharded_equals_whole(&["simulate", s], &dir.path().join("diverge"), 2);
    let summary = std::fs::read_to_string(dir.path().join("diverge/merged/pd/3000m-30t/summary.json")).unwrap();
    assert!(summary.contains("negative absolute pressure"), "{summary}");
}

/// `merge` trusts nothing in a runs part: a result moved to another run, one left out, a rows
/// file altered, cut short or missing, parts of different commands, and a study whose work
/// changed are each refused naming the part, with nothing written; work that cannot be divided
/// is refused before any run.
#[test]
fn merge_refuses_runs_parts_it_cannot_trust_naming_the_part() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("studies/compare_sensors.toml"))
        .unwrap()
        .edit("duration_s = 300.0", "duration_s = 20.0")
        .edit("samples = 8", "samples = 2");
    let study = dir.path().join("short.toml");
    std::fs::write(&study, &text).unwrap();
    let s = study.to_str().unwrap();
    let parts = sharded_equals_whole(&["run", s], &dir.path().join("good"), 2);
    let read =
        |k: usize| -> serde_json::Value { serde_json::from_str(&std::fs::read_to_string(&parts[k]).unwrap()).unwrap() };
    let forged = dir.path().join("good/parts/forged.json");
    let merge = |first: &Path, second: &Path, expect: &str| {
        let out = dir.path().join("merged-bad");
        let o = bin().arg("merge").arg(&out).arg(first).arg(second).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{expect}: {err}");
        assert!(
            err.contains(&second.display().to_string()) || err.contains(&first.display().to_string()),
            "no part named: {err}"
        );
        assert!(err.contains(expect), "`{expect}` not in: {err}");
        assert!(!err.contains("panicked"), "{err}");
        assert!(!out.exists(), "{expect}: output written");
    };
    let forge = |edit: &dyn Fn(&mut serde_json::Value)| {
        let mut v = read(1);
        edit(&mut v);
        std::fs::write(&forged, serde_json::to_string(&v).unwrap()).unwrap();
    };
    // a result moved to another run, and a run's record turned into a sample's
    forge(&|v| v["runs"]["records"][0]["id"]["design"] = "motor".into());
    merge(&parts[0], &forged, "is not the run this shard holds there");
    forge(&|v| {
        let records = v["runs"]["records"].as_array_mut().unwrap();
        let run = records.iter_mut().find(|r| r["kind"] == "run").expect("a nominal run in the part");
        run["kind"] = "sample".into();
    });
    merge(&parts[0], &forged, "not a heavecomp part");
    // a result left out
    forge(&|v| {
        v["runs"]["records"].as_array_mut().unwrap().pop();
    });
    merge(&parts[0], &forged, "shard 2 of 2 has");
    // a part of `compare` beside a part of `run`
    forge(&|v| v["command"] = "compare".into());
    merge(&parts[0], &forged, "from another run than");
    // the rows: one bit flipped, cut short, gone
    let rows = parts[1].with_extension("rows");
    let good = std::fs::read(&rows).unwrap();
    let mut flipped = good.clone();
    flipped[good.len() / 2] ^= 1;
    std::fs::write(&rows, &flipped).unwrap();
    merge(&parts[0], &parts[1], "is not the one it was written with");
    std::fs::write(&rows, &good[..good.len() - 8]).unwrap();
    merge(&parts[0], &parts[1], "bytes; its runs have");
    std::fs::remove_file(&rows).unwrap();
    merge(&parts[0], &parts[1], "cannot read its rows file");
    std::fs::write(&rows, &good).unwrap();
    // both parts carry a study whose work is not the shards' (the as-built seed changed)
    let changed: Vec<PathBuf> = (0..2)
        .map(|k| {
            let mut v = read(k);
            v["source"] = v["source"].as_str().unwrap().replace("seed = 7", "seed = 8").into();
            let p = parts[k].with_file_name(format!("changed-{}-of-2.json", k + 1));
            std::fs::write(&p, serde_json::to_string(&v).unwrap()).unwrap();
            p
        })
        .collect();
    merge(&changed[0], &changed[1], "is not the work the shards ran");
    // the parts as written still merge
    let o = bin().arg("merge").arg(dir.path().join("again")).args(&parts).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // what a shard cannot divide is refused before any run, nothing written
    for (args, expect) in [
        (vec!["run", "studies/optimise_quick.toml", "--shard", "1/2"], "the `optimise` task cannot be sharded"),
        (vec!["simulate", "studies/rig_hopsan_motor.toml", "--shard", "1/2"], "component rig"),
        (vec!["compare", "studies/compare_sensors.toml", "--shard", "3/2"], "is not a shard"),
    ] {
        let out = dir.path().join("refused");
        let (code, err) = run(&args, &out, None);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(err.contains(expect), "`{expect}` not in: {err}");
        assert!(!out.exists(), "{args:?}: output written");
    }
}

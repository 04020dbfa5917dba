//! `timeseries.parquet` (`--format parquet`, `[simulation] timeseries_format`): read back with
//! the Arrow project's own Parquet reader it holds the CSV's columns, values to the bit and
//! units; every other output is the CSV run's byte for byte; a write that fails (the disk
//! full) or is killed leaves nothing under the final name.

mod common;

use common::Edit;
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::record::Field;
use std::path::Path;
use std::process::Command;

/// `tms_rotational.toml` cut to `seconds`, written into `dir` as `tms.toml`.
fn short_tms(dir: &Path, seconds: f64) -> std::path::PathBuf {
    let text = std::fs::read_to_string(common::root().join("studies/tms_rotational.toml"))
        .unwrap()
        .edit_once("duration_s = 300.0", &format!("duration_s = {seconds:.1}"));
    let path = dir.join("tms.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn heavecomp(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_heavecomp")).args(args).output().unwrap()
}

/// Column names, units (from the metadata) and values of a Parquet file.
fn read_parquet(path: &Path) -> (Vec<String>, serde_json::Value, Vec<Vec<f64>>) {
    let r = SerializedFileReader::new(std::fs::File::open(path).unwrap()).unwrap();
    let meta = r.metadata().file_metadata();
    let names: Vec<String> = meta.schema_descr().columns().iter().map(|c| c.name().to_string()).collect();
    let units = meta
        .key_value_metadata()
        .and_then(|kv| kv.iter().find(|k| k.key == "heavecomp.units").and_then(|k| k.value.clone()))
        .expect("units in the metadata");
    let mut cols = vec![Vec::new(); names.len()];
    for row in r.get_row_iter(None).unwrap() {
        for (i, (_, f)) in row.unwrap().get_column_iter().enumerate() {
            let Field::Double(v) = f else { panic!("{f:?} is not a double") };
            cols[i].push(*v);
        }
    }
    (names, serde_json::from_str(&units).unwrap(), cols)
}

#[test]
fn parquet_holds_the_csv_values_to_the_bit_and_the_other_outputs_are_unchanged() {
    let dir = tempfile::tempdir().unwrap();
    let study = short_tms(dir.path(), 60.0);
    let (csv_out, pq_out) = (dir.path().join("csv"), dir.path().join("pq"));
    for (out, format) in [(&csv_out, "csv"), (&pq_out, "parquet")] {
        let o = heavecomp(&["simulate", study.to_str().unwrap(), "--out", out.to_str().unwrap(), "--format", format]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let mut compared = 0;
    for design in ["pd", "pd-ff", "pd-ff-tension"] {
        let run = |out: &Path| out.join(design).join("3000m-30t");
        let (h, csv) = common::read_csv(&run(&csv_out).join("timeseries.csv"));
        let (names, units, pq) = read_parquet(&run(&pq_out).join("timeseries.parquet"));
        assert!(!run(&pq_out).join("timeseries.csv").exists() && !run(&csv_out).join("timeseries.parquet").exists());
        assert_eq!(names, h);
        assert_eq!(pq.len(), csv.len());
        for (k, (a, b)) in csv.iter().zip(&pq).enumerate() {
            assert_eq!(a.len(), 601, "{}", h[k]);
            for (x, y) in a.iter().zip(b) {
                assert_eq!(x.to_bits(), y.to_bits(), "{design} {}: {x} vs {y}", h[k]);
                compared += 1;
            }
        }
        for (c, u) in [("time_s", "s"), ("p1_bar", "bar"), ("drum_speed_rad_s", "rad/s"), ("cable_tension_kn", "kN")] {
            assert_eq!(units[c], u, "{c}");
        }
        assert_eq!(units.as_object().unwrap().len(), h.len());
        assert_eq!(
            std::fs::read(run(&csv_out).join("summary.json")).unwrap(),
            std::fs::read(run(&pq_out).join("summary.json")).unwrap()
        );
    }
    assert_eq!(compared, 3 * 601 * 15);
    assert_eq!(std::fs::read(csv_out.join("runs.csv")).unwrap(), std::fs::read(pq_out.join("runs.csv")).unwrap());
    // the same study and seed give the same bytes
    let again = dir.path().join("again");
    let o = heavecomp(&["simulate", study.to_str().unwrap(), "--out", again.to_str().unwrap(), "--format", "parquet"]);
    assert!(o.status.success());
    let f = |d: &Path| std::fs::read(d.join("pd-ff-tension/3000m-30t/timeseries.parquet")).unwrap();
    assert_eq!(f(&pq_out), f(&again));
}

#[test]
fn the_study_key_chooses_parquet_and_a_bad_format_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let study = short_tms(dir.path(), 20.0);
    let text = std::fs::read_to_string(&study)
        .unwrap()
        .edit_once("[simulation]\n", "[simulation]\ntimeseries_format = \"parquet\"\n");
    std::fs::write(&study, &text).unwrap();
    let out = dir.path().join("out");
    let o = heavecomp(&["run", study.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("pd/3000m-30t/timeseries.parquet").exists() && !out.join("pd/3000m-30t/timeseries.csv").exists());
    // the command line overrides the study
    let out2 = dir.path().join("out2");
    let o = heavecomp(&["simulate", study.to_str().unwrap(), "--out", out2.to_str().unwrap(), "--format", "csv"]);
    assert!(o.status.success());
    assert!(out2.join("pd/3000m-30t/timeseries.csv").exists());
    common::refused(
        "bad_format",
        &text.edit_once("timeseries_format = \"parquet\"", "timeseries_format = \"hdf5\""),
        &["simulation.timeseries_format", "parquet"],
    );
}

/// Runs `heavecomp simulate --format parquet` under a file-size limit of `kib` KiB, with the
/// SIGXFSZ the kernel sends at the limit ignored (the write fails: the disk is full) or left to
/// kill the process.
fn under_size_limit(study: &Path, out: &Path, kib: u32, killed: bool) -> std::process::Output {
    let trap = if killed { "" } else { "trap '' XFSZ; " };
    Command::new("bash")
        .arg("-c")
        .arg(format!(
            "{trap}ulimit -f {kib}; exec '{}' simulate '{}' --out '{}' --format parquet",
            env!("CARGO_BIN_EXE_heavecomp"),
            study.display(),
            out.display()
        ))
        .output()
        .unwrap()
}

#[test]
fn a_parquet_write_that_fails_or_is_killed_leaves_nothing_under_the_final_name() {
    let dir = tempfile::tempdir().unwrap();
    // 1800 s: about 18 000 rows of 16 columns, 2 MB of Parquet per run
    let study = short_tms(dir.path(), 1800.0);
    for killed in [false, true] {
        let out = dir.path().join(if killed { "killed" } else { "full" });
        let o = under_size_limit(&study, &out, 256, killed);
        assert!(!o.status.success());
        let err = String::from_utf8_lossy(&o.stderr);
        if killed {
            use std::os::unix::process::ExitStatusExt;
            assert_eq!(o.status.signal(), Some(25), "SIGXFSZ: {err}");
        } else {
            assert!(err.contains("timeseries.parquet") && err.contains("File too large"), "{err}");
        }
        let mut finals = Vec::new();
        for design in ["pd", "pd-ff", "pd-ff-tension"] {
            let p = out.join(design).join("3000m-30t").join("timeseries.parquet");
            if p.exists() {
                // a file under the final name is a whole one
                let (names, _, cols) = read_parquet(&p);
                assert_eq!(cols[0].len(), 18001, "{}", p.display());
                assert_eq!(names[0], "time_s");
                finals.push(design);
            }
        }
        // the first run's file is the one that breaks the limit
        assert!(finals.is_empty(), "{finals:?}");
        let partial = walk(&out).into_iter().filter(|p| p.ends_with(".partial")).count();
        // a failed write removes its temporary file; a killed one cannot
        assert_eq!(partial > 0, killed, "{:?}", walk(&out));
    }
}

fn walk(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    if let Ok(rd) = std::fs::read_dir(dir) {
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                out.extend(walk(&p));
            } else {
                out.push(p.display().to_string());
            }
        }
    }
    out
}

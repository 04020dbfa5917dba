//! What a user waits for: the whole `heavecomp simulate` process on the 600 s TMS (PD + ff +
//! tension), from the study file to `timeseries.csv`, `summary.json` and `runs.csv` on disk, on
//! one thread. Beside the run alone (`benches/simulate.rs`, `tms_rotational/run_600s_…`) it shows
//! what parsing, the crane-tip table, the linear analysis behind the warnings and writing the
//! outputs add.

use criterion::{Criterion, criterion_group, criterion_main};
use std::path::Path;
use std::process::Command;

/// `studies/<stem>.toml` run for 600 s, written into `dir`.
fn study_600s(stem: &str, dir: &Path) -> std::path::PathBuf {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies").join(format!("{stem}.toml"));
    let text = std::fs::read_to_string(&src).unwrap().replace("duration_s = 300.0", "duration_s = 600.0");
    let path = dir.join(format!("{stem}_600s.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

fn simulate(study: &Path, out: &Path) {
    let status = Command::new(env!("CARGO_BIN_EXE_heavecomp"))
        .args(["simulate", study.to_str().unwrap(), "--design", "pd-ff-tension", "--out", out.to_str().unwrap()])
        .env("RAYON_NUM_THREADS", "1")
        .stdout(std::process::Stdio::null())
        .status()
        .unwrap();
    assert!(status.success());
}

fn process(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let mut g = c.benchmark_group("process_simulate_600s");
    g.sample_size(10);
    let study = study_600s("tms_rotational", dir.path());
    let out = dir.path().join("out");
    g.bench_function("tms_rotational_pd_ff_tension", |b| b.iter(|| simulate(&study, &out)));
    g.finish();
}

criterion_group!(benches, process);
criterion_main!(benches);

//! The shards on a real Slurm cluster (issue 35): a one-node cluster of this machine from
//! Debian's packages (`scripts/slurm/local-cluster.sh`: installed when absent, its own
//! `slurm.conf`, munge key and ports in a temporary folder; the daemons it started stopped by
//! their PIDs whatever the test's outcome), `scripts/slurm/run-sharded.sbatch submit` on an
//! operability study and on a study of as-built draws, the merge job waited for, and the merged
//! folder compared byte for byte with the unsharded run; a cancelled shard cancels the merge
//! instead of leaving it pending. Where the cluster cannot be made here (not root, no apt) the
//! test says so and passes as skipped. Its summary (Slurm's version, the times) goes to
//! `target/slurm-test.log`, which `.ci/run` prints.

mod common;
use common::{Edit, output_files, root};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

/// The cluster `local-cluster.sh start` made in `dir`; dropping it stops those daemons.
struct Cluster {
    dir: PathBuf,
    conf: PathBuf,
    version: String,
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let _ = Command::new("bash").arg(script("local-cluster.sh")).arg("stop").arg(&self.dir).status();
    }
}

fn script(name: &str) -> PathBuf {
    root().join("scripts/slurm").join(name)
}

/// The summary line of this test in `target/slurm-test.log`.
fn log(line: &str) {
    eprintln!("{line}");
    let path = root().join("target/slurm-test.log");
    let mut text = std::fs::read_to_string(&path).unwrap_or_default();
    text.push_str(line);
    text.push('\n');
    let _ = std::fs::write(path, text);
}

/// Starts the cluster in `dir`, or `None` with the reason logged when it cannot be made here.
fn start(dir: &Path) -> Option<Cluster> {
    let t0 = Instant::now();
    let o = Command::new("bash").arg(script("local-cluster.sh")).arg("start").arg(dir).output().unwrap();
    let (stdout, stderr) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    match o.status.code() {
        Some(0) => {}
        Some(3) => {
            log(&format!("slurm test SKIPPED: {}", stderr.trim()));
            return None;
        }
        c => panic!("local-cluster.sh start exited {c:?}: {stdout}{stderr}"),
    }
    let version = stdout.split_whitespace().nth(2).unwrap_or("?").to_string();
    log(&format!("slurm test: {} ({:.1} s to start)", stdout.trim(), t0.elapsed().as_secs_f64()));
    Some(Cluster { dir: dir.to_path_buf(), conf: dir.join("slurm.conf"), version })
}

/// A Slurm command against the cluster's configuration; its standard output.
fn slurm(c: &Cluster, cmd: &str, args: &[&str]) -> String {
    let o = Command::new(cmd).args(args).env("SLURM_CONF", &c.conf).output().unwrap();
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The state of job `id` (`COMPLETED`, `PENDING`, …) as the controller keeps it.
fn state(c: &Cluster, id: &str) -> String {
    let text = slurm(c, "scontrol", &["show", "job", id]);
    text.split_whitespace().find_map(|w| w.strip_prefix("JobState=")).unwrap_or("UNKNOWN").to_string()
}

/// Waits until job `id` leaves PENDING and RUNNING (at most `limit`); its last state.
fn wait(c: &Cluster, id: &str, limit: Duration) -> String {
    let t0 = Instant::now();
    loop {
        let s = state(c, id);
        if !matches!(s.as_str(), "PENDING" | "RUNNING" | "CONFIGURING" | "COMPLETING") || t0.elapsed() > limit {
            return s;
        }
        std::thread::sleep(Duration::from_millis(200));
    }
}

/// `run-sharded.sbatch MODE STUDY OUT N -- --cpus-per-task=1 --mem=1G` on the cluster, from
/// `dir` (where the jobs' logs go).
fn sharded(c: &Cluster, dir: &Path, mode: &str, study: &Path, out: &Path, n: usize) -> std::process::Output {
    Command::new("bash")
        .arg(script("run-sharded.sbatch"))
        .arg(mode)
        .arg(study)
        .arg(out)
        .arg(n.to_string())
        .args(["--", "--cpus-per-task=1", "--mem=1G"])
        .env("SLURM_CONF", &c.conf)
        .env("HEAVECOMP", env!("CARGO_BIN_EXE_heavecomp"))
        .current_dir(dir)
        .output()
        .unwrap()
}

/// Submits `study` as `n` shards and a merge into `out` (logs in `dir`); (array id, merge id).
fn submit(c: &Cluster, dir: &Path, study: &Path, out: &Path, n: usize) -> (String, String) {
    let o = sharded(c, dir, "submit", study, out, n);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "submit: {stdout}{}", String::from_utf8_lossy(&o.stderr));
    // "submitted: shards <array> (array 1-N), merge <merge> after them; …"
    let words: Vec<&str> = stdout.split_whitespace().collect();
    let after = |w: &str| words[words.iter().position(|x| *x == w).unwrap() + 1].trim_end_matches(',').to_string();
    (after("shards"), after("merge"))
}

/// The operability study of tests/data with its record at an absolute path.
fn operability_study(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(root().join("tests/data/operability_small.toml")).unwrap();
    let record = root().join("tests/data/sea_states_A_first2000h.csv");
    let path = dir.join("operability.toml");
    std::fs::write(&path, text.edit("record = \"sea_states_A_first2000h.csv\"", &format!("record = {record:?}")))
        .unwrap();
    path
}

/// `studies/compare_sensors.toml` (as-built draws of the table 6 and 7 designs) cut to 20 s.
fn draws_study(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(root().join("studies/compare_sensors.toml")).unwrap();
    let path = dir.join("draws.toml");
    std::fs::write(&path, text.edit("duration_s = 300.0", "duration_s = 20.0")).unwrap();
    path
}

/// The unsharded run, from the folder the shards are submitted from (the report names the
/// study as it is given there).
fn unsharded(study: &Path, out: &Path) {
    let o = Command::new(env!("CARGO_BIN_EXE_heavecomp"))
        .arg("run")
        .arg(study)
        .arg("--out")
        .arg(out)
        .current_dir(study.parent().unwrap())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn shards_on_a_real_slurm_cluster_merge_into_the_unsharded_run_and_a_cancelled_shard_cancels_the_merge() {
    let dir = tempfile::tempdir().unwrap();
    let Some(c) = start(&dir.path().join("cluster")) else { return };
    for (name, study) in [("operability", operability_study(dir.path())), ("as-built draws", draws_study(dir.path()))] {
        let t0 = Instant::now();
        let whole = dir.path().join(format!("{name}-whole"));
        unsharded(&study, &whole);
        let t_whole = t0.elapsed().as_secs_f64();
        let out = dir.path().join(format!("{name}-sharded"));
        let t1 = Instant::now();
        let (array, merge) = submit(&c, dir.path(), &study, &out, 3);
        let s = wait(&c, &merge, Duration::from_secs(600));
        assert_eq!(s, "COMPLETED", "{name}: merge job {merge} ended {s}");
        let t_sharded = t1.elapsed().as_secs_f64();
        // the merge logs under its own name, the shards under the array's
        assert!(dir.path().join(format!("heavecomp-merge-{merge}.out")).exists(), "{name}: no merge log");
        for k in 1..=3 {
            assert!(dir.path().join(format!("heavecomp-{array}_{k}.out")).exists(), "{name}: no log of shard {k}");
        }
        let merged: Vec<(String, Vec<u8>)> =
            output_files(&out).into_iter().filter(|(n, _)| !n.starts_with("parts/")).collect();
        let reference = output_files(&whole);
        assert_eq!(
            merged.iter().map(|f| &f.0).collect::<Vec<_>>(),
            reference.iter().map(|f| &f.0).collect::<Vec<_>>(),
            "{name}: other files"
        );
        for ((n, a), (_, b)) in merged.iter().zip(&reference) {
            assert!(a == b, "{name}: {n} differs from the unsharded run");
        }
        log(&format!(
            "slurm test: {name}: 3 shards and the merge on Slurm {} in {t_sharded:.1} s (unsharded {t_whole:.1} s), {} files equal to the unsharded run",
            c.version,
            reference.len()
        ));
    }
    // a shard cancelled: the merge is cancelled with it, not left pending for ever
    let study = draws_study(dir.path());
    let out = dir.path().join("cancelled");
    let (array, merge) = submit(&c, dir.path(), &study, &out, 3);
    slurm(&c, "scancel", &[&format!("{array}_2")]);
    let t0 = Instant::now();
    let s = wait(&c, &merge, Duration::from_secs(120));
    assert_eq!(s, "CANCELLED", "the merge after a cancelled shard ended {s}");
    log(&format!("slurm test: a cancelled shard cancelled the merge in {:.1} s", t0.elapsed().as_secs_f64()));
    let _ = wait(&c, &array, Duration::from_secs(120));
    let whole = dir.path().join("as-built draws-whole");
    resume_and_compare(&c, dir.path(), &study, &out, &whole, "the cancelled shard");
    // a shard that fails: its part cannot be written (a folder stands at its path, which no
    // rename replaces, whoever runs it); the merge is cancelled, and once the path is free
    // `resume` runs that shard alone again
    let out = dir.path().join("unwritable");
    let blocked = out.join("parts").join("part-3-of-3.json");
    std::fs::create_dir_all(blocked.join("in-the-way")).unwrap();
    let (array, merge) = submit(&c, dir.path(), &study, &out, 3);
    let s = wait(&c, &merge, Duration::from_secs(120));
    assert_eq!(s, "CANCELLED", "the merge after a shard that could not write its part ended {s}");
    let _ = wait(&c, &array, Duration::from_secs(120));
    let shard3 = state(&c, &format!("{array}_3"));
    assert_eq!(shard3, "FAILED", "the shard that could not write its part ended {shard3}");
    let log3 = std::fs::read_to_string(dir.path().join(format!("heavecomp-{array}_3.out"))).unwrap_or_default();
    assert!(log3.contains("part-3-of-3.json"), "shard 3's log does not name its part: {log3}");
    log(&format!(
        "slurm test: a shard that could not write its part failed ({}) and cancelled the merge",
        log3.lines().last().unwrap_or("").trim()
    ));
    std::fs::remove_dir_all(&blocked).unwrap();
    resume_and_compare(&c, dir.path(), &study, &out, &whole, "the shard that could not write its part");
    // a shard's process killed (SIGKILL) while it runs: its shard fails, the merge is cancelled,
    // and `resume` runs that shard alone again
    // (runs of 200 s, so that the shard is caught running)
    let long = dir.path().join("draws-long.toml");
    std::fs::write(&long, std::fs::read_to_string(&study).unwrap().edit("duration_s = 20.0", "duration_s = 200.0"))
        .unwrap();
    let whole = dir.path().join("draws-long-whole");
    unsharded(&long, &whole);
    let study = long;
    let out = dir.path().join("killed");
    let (array, merge) = submit(&c, dir.path(), &study, &out, 3);
    let pattern = format!("--shard 1/3 --out {}", out.join("parts").display());
    let t0 = Instant::now();
    let pid = loop {
        let o = Command::new("pgrep").args(["-f", "--", &pattern]).output().unwrap();
        let pids = String::from_utf8_lossy(&o.stdout).trim().to_string();
        if !pids.is_empty() {
            break pids.lines().next().unwrap().to_string();
        }
        assert!(t0.elapsed() < Duration::from_secs(120), "shard 1 never ran");
        std::thread::sleep(Duration::from_millis(50));
    };
    Command::new("kill").args(["-KILL", &pid]).status().unwrap();
    let s = wait(&c, &merge, Duration::from_secs(120));
    assert_eq!(s, "CANCELLED", "the merge after a killed shard ended {s}");
    let _ = wait(&c, &array, Duration::from_secs(120));
    resume_and_compare(&c, dir.path(), &study, &out, &whole, "the killed shard");
}

/// `run-sharded.sbatch resume`: only the shards whose parts are missing or refused run again,
/// and the merged folder equals the unsharded run `whole`.
fn resume_and_compare(c: &Cluster, dir: &Path, study: &Path, out: &Path, whole: &Path, what: &str) {
    let t0 = Instant::now();
    let o = sharded(c, dir, "resume", study, out, 3);
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(o.status.success(), "resume after {what}: {stdout}{}", String::from_utf8_lossy(&o.stderr));
    let rerun = stdout.lines().find_map(|l| l.strip_prefix("rerun: ")).unwrap_or("").to_string();
    assert!(!rerun.is_empty() && rerun != "1,2,3", "after {what} resume reran `{rerun}`: {stdout}");
    let words: Vec<&str> = stdout.split_whitespace().collect();
    let merge = words[words.iter().position(|x| *x == "merge").unwrap() + 1].trim_end_matches([',', ';']).to_string();
    let s = wait(c, &merge, Duration::from_secs(600));
    assert_eq!(s, "COMPLETED", "the merge after resuming {what} ended {s}: {stdout}");
    let merged: Vec<(String, Vec<u8>)> =
        output_files(out).into_iter().filter(|(n, _)| !n.starts_with("parts/")).collect();
    let reference = output_files(whole);
    assert_eq!(merged.len(), reference.len(), "after {what}");
    for ((n, a), (m, b)) in merged.iter().zip(&reference) {
        assert!(n == m && a == b, "after {what}: {n} differs from the unsharded run");
    }
    log(&format!(
        "slurm test: after {what}, resume reran shard(s) {rerun} and merged in {:.1} s, {} files equal to the unsharded run",
        t0.elapsed().as_secs_f64(),
        reference.len()
    ));
}

/// `merge --check` without a cluster: a missing part and a part cut short (as no complete
/// shard writes one) are named, `rerun:` lists their shards, exit 4; all ready, exit 0.
#[test]
fn merge_check_names_the_shards_to_run_again() {
    let dir = tempfile::tempdir().unwrap();
    let study = operability_study(dir.path());
    let parts = dir.path().join("parts");
    for k in 1..=3 {
        let o = Command::new(env!("CARGO_BIN_EXE_heavecomp"))
            .arg("run")
            .arg(&study)
            .args(["--shard", &format!("{k}/3"), "--out"])
            .arg(&parts)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let paths: Vec<PathBuf> = (1..=3).map(|k| parts.join(format!("part-{k}-of-3.json"))).collect();
    let check = || {
        let o = Command::new(env!("CARGO_BIN_EXE_heavecomp"))
            .args(["merge", "--check"])
            .arg(dir.path().join("out"))
            .args(&paths)
            .output()
            .unwrap();
        (o.status.code(), String::from_utf8_lossy(&o.stdout).into_owned())
    };
    let (code, text) = check();
    assert_eq!(code, Some(0), "{text}");
    assert!(text.ends_with("rerun: \n"), "{text}");
    // shard 3's part gone, shard 1's cut short
    std::fs::remove_file(&paths[2]).unwrap();
    let t = std::fs::read(&paths[0]).unwrap();
    std::fs::write(&paths[0], &t[..t.len() / 2]).unwrap();
    let (code, text) = check();
    assert_eq!(code, Some(4), "{text}");
    assert!(text.contains("shard 3 of 3: missing"), "{text}");
    assert!(text.contains("shard 1 of 3: refused"), "{text}");
    assert!(text.contains("shard 2 of 3: ready"), "{text}");
    assert!(text.ends_with("rerun: 1,3\n"), "{text}");
    assert!(!dir.path().join("out").exists(), "--check wrote outputs");
}

/// The script's checks that need no cluster: N is a plain positive whole number, and options
/// after `--` only for `submit`.
#[test]
fn the_script_refuses_a_count_it_would_misname_the_parts_by() {
    for n in ["007", "00", "0", "-1", "3x", ""] {
        let o = Command::new("bash")
            .arg(script("run-sharded.sbatch"))
            .args(["submit", "s.toml", "out", n])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "N = '{n}' accepted");
        assert!(String::from_utf8_lossy(&o.stderr).contains("plain whole number"), "N = '{n}'");
    }
    let o = Command::new("bash")
        .arg(script("run-sharded.sbatch"))
        .args(["shard", "s.toml", "out", "3", "--", "--partition=x"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "sbatch options accepted outside submit");
}

//! The Python package (`python/`): built by maturin into a fresh virtual environment, then its
//! pytest suite (`python/tests/`) against the CLI this `cargo test` built. Needs `python3` with
//! `venv` and pip's registry (PyPI: maturin, pytest, numpy, pyarrow, pandas, polars); the wheel builds
//! into `target/python/` so that it never waits on this test's own build lock.

mod common;

use std::path::Path;
use std::process::Command;

fn step(what: &str, cmd: &mut Command) {
    let o = cmd.output().unwrap_or_else(|e| panic!("{what}: cannot start: {e}"));
    let text = format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert!(o.status.success(), "{what} failed:\n{text}");
    // pytest's summary line, for the test's own output
    if let Some(l) = text.lines().rev().find(|l| l.contains("passed") || l.contains("Built wheel")) {
        eprintln!("{what}: {l}");
    }
}

#[test]
fn the_python_package_builds_in_a_fresh_environment_and_its_tests_pass() {
    let root = common::root();
    let python = std::env::var("HEAVECOMP_PYTHON").unwrap_or_else(|_| "python3".into());
    let env = tempfile::tempdir().unwrap();
    let venv = env.path().join("venv");
    step("python -m venv", Command::new(&python).args(["-m", "venv"]).arg(&venv));
    let bin = |name: &str| venv.join("bin").join(name);
    step(
        "pip install maturin pytest numpy pyarrow pandas polars",
        Command::new(bin("python")).args([
            "-m",
            "pip",
            "install",
            "--quiet",
            "--disable-pip-version-check",
            "maturin>=1.7,<2",
            "pytest",
            "numpy",
            "pyarrow",
            "pandas",
            "polars",
        ]),
    );
    let wheels = env.path().join("wheels");
    step(
        "maturin build",
        Command::new(bin("maturin"))
            .args(["build", "--release", "--quiet", "-m"])
            .arg(root.join("python/Cargo.toml"))
            .arg("-o")
            .arg(&wheels)
            .env("CARGO_TARGET_DIR", root.join("target/python"))
            .current_dir(&root),
    );
    let wheel = std::fs::read_dir(&wheels)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.extension().is_some_and(|x| x == "whl"))
        .expect("a wheel");
    assert!(wheel.file_name().unwrap().to_string_lossy().contains("abi3"), "{}", wheel.display());
    step(
        "pip install the wheel",
        Command::new(bin("python")).args(["-m", "pip", "install", "--quiet", "--no-deps"]).arg(&wheel),
    );
    step(
        "pytest python/tests",
        Command::new(bin("python"))
            .args(["-m", "pytest", "-q", "-p", "no:cacheprovider"])
            .arg(root.join("python/tests"))
            .env("HEAVECOMP_BIN", env!("CARGO_BIN_EXE_heavecomp"))
            .current_dir(Path::new(&root)),
    );
}

//! Reports: every figure kind is a valid PNG and SVG with text in it, the report documents are
//! complete and self-contained, and a committed report regenerates (numbers within 1e-9).

mod common;
use common::Edit;

use std::path::{Path, PathBuf};

fn studies() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("studies")
}

/// Runs a shipped study (with text edits) into `out` with `heavecomp run`'s task list.
fn run(file: &str, edits: &[(&str, &str)], out: &Path) {
    let path = studies().join(file);
    let mut text = std::fs::read_to_string(&path).unwrap();
    for (a, b) in edits {
        assert!(text.contains(a), "`{a}` not in {file}");
        text = text.edit_once(a, b);
    }
    let s = heavecomp::study::parse(&path, &text).unwrap_or_else(|e| panic!("{e}"));
    heavecomp::tasks::run_all(&s, out, &Default::default()).unwrap();
}

/// The PNG decodes to the figure's size with more than a few colours; the SVG has text
/// elements with `label` in them.
fn check_figure(stem: &Path, panels: u32, label: &str) {
    let png = stem.with_extension("png");
    let img = image::open(&png).unwrap_or_else(|e| panic!("{}: {e}", png.display())).to_rgb8();
    assert_eq!(img.dimensions(), (1000, 320 * panels), "{}", png.display());
    let mut colours: Vec<[u8; 3]> = img.pixels().step_by(7).map(|p| p.0).collect();
    colours.sort_unstable();
    colours.dedup();
    assert!(colours.len() > 20, "{}: only {} colours", png.display(), colours.len());
    let bytes = std::fs::metadata(&png).unwrap().len();
    assert!(bytes > 10_000 && bytes < 2_000_000, "{}: {bytes} bytes", png.display());
    let svg = std::fs::read_to_string(stem.with_extension("svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"), "{}", stem.display());
    assert!(svg.contains("<text"), "{}: no text", stem.display());
    assert!(svg.contains(label), "{}: `{label}` not in the SVG", stem.display());
}

#[test]
fn every_figure_kind_is_a_valid_png_and_svg_with_text() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // two designs on two cases: heave, errors, pressures and flows, power and energy, the
    // spectrum, the comparison bars
    run("compare_table6.toml", &[("duration_s = 300.0", "duration_s = 20.0")], &d.join("c"));
    let run_dir = d.join("c/cylinder/lc1-3000m");
    check_figure(&run_dir.join("heave"), 2, "velocity (m/s)");
    check_figure(&run_dir.join("errors"), 2, "error (m)");
    check_figure(&run_dir.join("hydraulics"), 2, "pressure (bar)");
    check_figure(&run_dir.join("power"), 2, "energy (kWh)");
    check_figure(&d.join("c/spectrum"), 1, "S(ω) (m²·s/rad)");
    check_figure(&d.join("c/compare"), 3, "lc2-100m");
    // the accumulator against stroke
    run("accumulator_fig17.toml", &[], &d.join("a"));
    let acc =
        std::fs::read_dir(d.join("a")).unwrap().filter_map(|e| e.ok()).find(|e| e.path().is_dir()).unwrap().path();
    let case = std::fs::read_dir(&acc).unwrap().filter_map(|e| e.ok()).find(|e| e.path().is_dir()).unwrap().path();
    check_figure(&case.join("accumulator"), 2, "temperature (K)");
    // Bode plots on three frequencies
    run(
        "bode_valve_actuators.toml",
        &[(
            "omega_rad_s = [8.8, 13.2, 17.6, 26.4, 35.2, 44.0, 52.8, 61.6, 70.4, 74.8, 79.2, 83.6, 88.0, 92.4, 96.8, 105.6, 123.2, 140.8, 176.0, 220.0, 264.0]",
            "omega_rad_s = [20.0, 88.0, 200.0]",
        )],
        &d.join("b"),
    );
    check_figure(&d.join("b/bode-cylinder"), 2, "magnitude (dB)");
    check_figure(&d.join("b/bode-motor"), 2, "phase (°)");
    // the optimiser's Pareto front and convergence
    run("optimise_quick.toml", &[], &d.join("o"));
    check_figure(&d.join("o/pareto"), 1, "pump energy per run (kWh)");
    check_figure(&d.join("o/convergence"), 1, "evaluations");
}

#[test]
fn the_report_documents_are_complete_and_self_contained() {
    let dir = tempfile::tempdir().unwrap();
    run("compare_table6.toml", &[("duration_s = 300.0", "duration_s = 10.0")], dir.path());
    let md = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    for want in [
        "# Table 6: translational vs rotational",
        concat!("heavecomp ", env!("CARGO_PKG_VERSION")),
        "seed 2026",
        "## Runs",
        "## Comparison",
        "pump energy than",
        "![Heave at the MRU",
        "cylinder/lc1-3000m/errors.png",
        "| `design.cylinder` | `bore_mm` | 190.0 | mm | study file |",
        "| `design.cylinder` | `coulomb_friction_kn` | 0.0 | kN | default |",
        "## The study file",
        "[[design]]",
    ] {
        assert!(md.contains(want), "`{want}` not in report.md");
    }
    let html = std::fs::read_to_string(dir.path().join("report.html")).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    let images = html.matches("<img src=\"data:image/svg+xml;base64,").count();
    assert_eq!(images, md.matches("![").count(), "every figure inlined");
    assert!(images >= 10);
    assert!(!html.contains("http://") && !html.contains("https://"), "a network reference in report.html");
    assert!(html.contains("<table>") && html.contains("<td>cylinder</td>"));
}

/// The committed showcase cannot drift from the code: these reports regenerate with every CSV
/// and JSON number within 1e-9 (relative) of the committed one, the text documents identical,
/// and every figure present. Figures are not compared byte for byte here, so that a plotters or
/// font upgrade does not fail the physics; byte identity is the test for thread counts and
/// resume (`tests/cli.rs`, `tests/optimise.rs`).
#[test]
fn committed_reports_regenerate() {
    for stem in ["optimise_quick", "sizing_table7"] {
        let committed = Path::new(env!("CARGO_MANIFEST_DIR")).join("reports").join(stem);
        let dir = tempfile::tempdir().unwrap();
        run(&format!("{stem}.toml"), &[], dir.path());
        let mut files: Vec<PathBuf> = Vec::new();
        let mut stack = vec![committed.clone()];
        while let Some(p) = stack.pop() {
            for e in std::fs::read_dir(&p).unwrap() {
                let e = e.unwrap().path();
                if e.is_dir() { stack.push(e) } else { files.push(e) }
            }
        }
        assert!(files.len() >= 5, "{stem}: {} files committed", files.len());
        for f in files {
            let rel = f.strip_prefix(&committed).unwrap();
            let fresh = dir.path().join(rel);
            let what = format!("reports/{stem}/{}", rel.display());
            match f.extension().and_then(|e| e.to_str()) {
                Some("csv") | Some("json") => common::same_numbers(&f, &fresh, 1e-9),
                Some("png") | Some("svg") => assert!(fresh.exists(), "{what}: not written"),
                _ => assert!(
                    std::fs::read(&fresh).unwrap_or_else(|e| panic!("{what}: {e}")) == std::fs::read(&f).unwrap(),
                    "{what} differs from a fresh run"
                ),
            }
        }
    }
}

/// A study with a megabyte of comments: the report quotes the first 100 000 characters.
#[test]
fn a_huge_study_is_quoted_in_part_in_the_report() {
    let path = studies().join("tms_rotational.toml");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .edit("duration_s = 300.0", "duration_s = 2.0")
        .edit("tasks = [\"inspect\", \"simulate\"]", "tasks = [\"simulate\"]");
    let text = format!("{text}\n{}", "# a comment line of forty characters....\n".repeat(25_000));
    let s = heavecomp::study::parse(&path, &text).unwrap();
    let dir = tempfile::tempdir().unwrap();
    heavecomp::tasks::run_all(&s, dir.path(), &Default::default()).unwrap();
    let md = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(md.len() < 250_000, "{} bytes", md.len());
    assert!(md.contains("cut here: the study has"), "no note of the cut");
}

/// A report names its study as it was given: a study outside `studies/` by its own path, and
/// a shipped one, however its path was written, as `studies/<file>` (the working folder is the
/// repository's), so that the command it prints runs it again.
#[test]
fn the_report_names_the_study_as_it_was_given() {
    let dir = tempfile::tempdir().unwrap();
    let own = dir.path().join("my_rig.toml");
    std::fs::copy(studies().join("rig_hopsan_motor.toml"), &own).unwrap();
    for (study, named) in [
        (own.clone(), own.display().to_string()),
        (studies().join("rig_hopsan_motor.toml"), "studies/rig_hopsan_motor.toml".to_string()),
    ] {
        let out = dir.path().join("out");
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_heavecomp"))
            .arg("run")
            .arg(&study)
            .arg("--out")
            .arg(&out)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let md = std::fs::read_to_string(out.join("report.md")).unwrap();
        assert!(
            md.contains(&format!("study file `{named}`"))
                && md.contains(&format!("regenerate with `heavecomp run {named}`")),
            "{named}: {}",
            md.lines().take(4).collect::<Vec<_>>().join("\n")
        );
    }
}

//! The command line end to end: determinism across thread counts, `inspect --json`, MRU records,
//! and the study-file reference kept in step with the parameter declarations.

mod common;
use common::Edit;
use std::process::Command;

fn heavecomp() -> Command {
    Command::new(env!("CARGO_BIN_EXE_heavecomp"))
}

#[test]
fn same_study_same_bytes_whatever_the_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(common::root().join("studies/compare_table6.toml"))
        .unwrap()
        .edit("duration_s = 300.0", "duration_s = 20.0");
    let study = dir.path().join("det.toml");
    std::fs::write(&study, text).unwrap();
    let mut outs = Vec::new();
    for threads in ["1", "2", "2"] {
        let out = dir.path().join(format!("out{}", outs.len()));
        let o = heavecomp()
            .env("RAYON_NUM_THREADS", threads)
            .arg("run")
            .arg(&study)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        outs.push(common::output_files(&out));
    }
    let names: Vec<&String> = outs[0].iter().map(|(n, _)| n).collect();
    assert!(names.iter().any(|n| n.ends_with("timeseries.csv")) && names.iter().any(|n| n.ends_with("summary.json")));
    assert!(names.iter().any(|n| n.as_str() == "inspect.json") && names.iter().any(|n| n.as_str() == "runs.csv"));
    assert!(!names.iter().any(|n| n.contains(".partial")));
    // inspect.json, runs.csv, per run timeseries.csv and summary.json; the figures (spectrum,
    // comparison, four per run, SVG and PNG each) and report.md and report.html
    assert_eq!(names.len(), 2 + 2 * 4 + 2 * (2 + 4 * 4) + 2);
    assert!(names.iter().any(|n| n.ends_with("errors.png")) && names.iter().any(|n| n.as_str() == "report.html"));
    assert_eq!(outs[0], outs[1]);
    assert_eq!(outs[1], outs[2]);
    // a 20 s run sampled every 0.1 s: 201 rows plus the header, not one per step
    let ts = &outs[0].iter().find(|(n, _)| n.ends_with("cylinder/lc1-3000m/timeseries.csv")).unwrap().1;
    assert_eq!(String::from_utf8_lossy(ts).lines().count(), 202);
}

#[test]
fn inspect_prints_one_object_per_design_and_case() {
    let o = heavecomp()
        .args(["inspect", "studies/compare_table6.toml", "--json"])
        .current_dir(common::root())
        .output()
        .unwrap();
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let a = v.as_array().unwrap();
    assert_eq!(a.len(), 4);
    for e in a {
        for k in [
            "design",
            "case",
            "cable_stiffness_n_per_m",
            "cable_natural_frequency_hz",
            "hydraulic_natural_frequency_rad_s",
            "hydraulic_damping_ratio",
            "stability_limit_per_s",
            "loop_gain_per_s",
        ] {
            assert!(e.get(k).is_some(), "missing {k}");
        }
        let limit = e["stability_limit_per_s"].as_f64().unwrap();
        let (z, w) =
            (e["hydraulic_damping_ratio"].as_f64().unwrap(), e["hydraulic_natural_frequency_rad_s"].as_f64().unwrap());
        assert!((limit - 2.0 * z * w).abs() < 1e-9); // (5.4)
        // (2.1): k_c = EA/L
        let k = e["cable_stiffness_n_per_m"].as_f64().unwrap();
        assert!((k - 51e6 / e["depth_m"].as_f64().unwrap()).abs() < 1e-6);
        match e["kind"].as_str().unwrap() {
            "rotational" => {
                assert!(
                    e.get("drum_layers").is_some()
                        && e.get("drum_effective_diameter_m").is_some()
                        && e.get("moving_inertia_kg_m2").is_some()
                );
            }
            _ => assert!(e.get("moving_mass_kg").is_some()),
        }
    }
    // the drum fills up as the depth shrinks: 1 layer at 3000 m, 8 at 100 m (D ≈ 3 m)
    let motor: Vec<&serde_json::Value> = a.iter().filter(|e| e["design"] == "motor").collect();
    assert_eq!(motor[0]["drum_layers"], 1);
    assert_eq!(motor[1]["drum_layers"], 8);
    assert!((motor[1]["drum_effective_diameter_m"].as_f64().unwrap() - 3.0).abs() < 0.05);
}

#[test]
fn a_measured_mru_record_drives_the_simulation() {
    let dir = tempfile::tempdir().unwrap();
    // a record with heave, roll and pitch, 0.1 s apart
    let mut csv = String::from("time_s,heave_m,roll_deg,pitch_deg\n");
    for i in 0..=700 {
        let t = i as f64 * 0.1;
        csv.push_str(&format!("{t},{},{},{}\n", 0.8 * (0.7 * t).sin(), 2.0 * (0.5 * t).sin(), 0.5 * (0.9 * t).cos()));
    }
    std::fs::write(dir.path().join("mru.csv"), csv).unwrap();
    let text = std::fs::read_to_string(common::root().join("studies/tms_rotational.toml"))
        .unwrap()
        .edit("kind = \"jonswap\"", "kind = \"mru-file\"\nfile = \"mru.csv\"")
        .edit("hs_m = 1.5\n", "")
        .edit("tp_s = 8.0\n", "")
        .edit("duration_s = 300.0", "duration_s = 60.0");
    let study = dir.path().join("mru.toml");
    std::fs::write(&study, &text).unwrap();
    let out = dir.path().join("out");
    let o =
        heavecomp().arg("simulate").arg(&study).arg("--design").arg("pd-ff").arg("--out").arg(&out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (h, cols) = common::read_csv(&out.join("pd-ff/3000m-30t/timeseries.csv"));
    let heave = &cols[h.iter().position(|c| c == "heave_m").unwrap()];
    let tip = &cols[h.iter().position(|c| c == "tip_position_m").unwrap()];
    // the record's heave at the MRU, and a tip that also moves with roll and pitch (22 m reach)
    let t = &cols[0];
    for i in (0..t.len()).step_by(97) {
        assert!((heave[i] - 0.8 * (0.7 * t[i]).sin()).abs() < 2e-3);
    }
    let spread = |x: &Vec<f64>| x.iter().cloned().fold(f64::MIN, f64::max) - x.iter().cloned().fold(f64::MAX, f64::min);
    assert!(spread(tip) > spread(heave) + 0.5, "roll must move the tip: {} vs {}", spread(tip), spread(heave));
    // the record is shorter than asked: refused before any work
    let long = dir.path().join("long.toml");
    std::fs::write(&long, text.edit("duration_s = 60.0", "duration_s = 100.0")).unwrap();
    let o = heavecomp().arg("run").arg(&long).arg("--out").arg(dir.path().join("o2")).output().unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("the record ends at 70 s"));
}

#[test]
fn study_reference_in_docs_matches_the_declarations() {
    let doc = std::fs::read_to_string(common::root().join("docs/study-reference.md")).unwrap();
    assert!(
        doc == heavecomp::study::reference_document(),
        "docs/study-reference.md is stale: run `heavecomp reference > docs/study-reference.md`"
    );
}

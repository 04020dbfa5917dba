//! The study in memory is the single source for everything downstream: an edit made in memory
//! (not in the file) reaches the optimiser, the sizing, the sized study, the best study and the
//! report, and the file on disk plays no part.

mod common;
use heavecomp::optimise::{self, RunOptions};
use heavecomp::study::Study;

/// `study` with the `key` of design `design`'s table `table` set to `value`.
fn with_design_value(study: &Study, design: &str, table: &str, key: &str, value: toml::Value) -> Study {
    study
        .edited(|doc| {
            let d = doc["design"]
                .as_array_mut()
                .unwrap()
                .iter_mut()
                .find(|d| d["name"].as_str() == Some(design))
                .expect("the design");
            d[table].as_table_mut().unwrap().insert(key.into(), value);
        })
        .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn an_edit_in_memory_reaches_the_sizing_and_the_sized_study() {
    let s = common::shipped("sizing_table6.toml");
    let file = s.file_name();
    let edited = with_design_value(&s, "cylinder", "supply", "supply_pressure_bar", 300.0.into());
    let (a, b) = (heavecomp::sizing::size_study(&s).unwrap(), heavecomp::sizing::size_study(&edited).unwrap());
    assert!((a[0].classical.supply_pressure_pa - 350e5).abs() < 1e-6);
    assert!((b[0].classical.supply_pressure_pa - 300e5).abs() < 1e-6);
    // the same force on a lower pressure: a larger piston, A ∝ 1/p_s (3.5)
    let ratio = b[0].classical.capacity / a[0].classical.capacity;
    assert!((ratio - 350.0 / 300.0).abs() < 1e-9, "{ratio}");
    let dir = tempfile::tempdir().unwrap();
    heavecomp::tasks::size::write(dir.path(), &edited, &b).unwrap();
    let sized = heavecomp::study::load(&dir.path().join("sized_study.toml")).unwrap();
    assert_eq!(sized.designs[0].supply.supply_pressure_bar, 300.0);
    let bore = sized.designs[0].cylinder.as_ref().unwrap().bore_mm;
    assert!((bore - b[0].classical.bore_m.unwrap() * 1e3).abs() < 0.06, "{bore}");
    // the file on disk is untouched
    assert_eq!(common::shipped(&file).designs[0].supply.supply_pressure_bar, 350.0);
}

#[test]
fn an_edit_in_memory_reaches_the_optimiser_the_best_study_and_the_report() {
    let s = common::shipped("optimise_quick.toml");
    let full = optimise::prepare(&s).unwrap();
    // PD only, in memory: the optimiser's candidates must be PD only
    let pd = with_design_value(&s, "cylinder", "controller", "feedforward", false.into());
    let pd = pd
        .edited(|doc| {
            let d = doc["design"].as_array_mut().unwrap().iter_mut().next().unwrap();
            let c = d["controller"].as_table_mut().unwrap();
            c.insert("tension_feedback".into(), false.into());
            // without the tension loop its gain has no effect (and is refused)
            c.remove("tension_gain");
            let o = doc["optimise"].as_table_mut().unwrap();
            o.insert("swarm_iterations".into(), 0.into());
            o.insert("polish_iterations".into(), 0.into());
        })
        .unwrap();
    let ev = optimise::prepare(&pd).unwrap();
    let x0 = optimise::start_point(&ev);
    let with = full.evaluate_all(std::slice::from_ref(&x0))[0].as_ref().unwrap().metrics.unwrap().load_error_m;
    let without = ev.evaluate_all(&[x0])[0].as_ref().unwrap().metrics.unwrap().load_error_m;
    eprintln!("start design: load error {with:.5} m with feedforward and tension feedback, {without:.5} m PD only");
    assert!(with < 1e-3 && without > 30.0 * with, "{with} vs {without}");
    let dir = tempfile::tempdir().unwrap();
    let (o, _) = heavecomp::tasks::optimise::optimise_study(&pd, dir.path(), &RunOptions::default()).unwrap();
    assert_eq!(o.rows.len(), 1);
    let best = heavecomp::study::load(&dir.path().join("best.toml")).unwrap();
    let c = &best.designs[0].controller;
    assert!(!c.feedforward && !c.tension_feedback);
    // the report of the edited study shows the edit, in its parameter table and its study text
    let sim = pd
        .edited(|doc| {
            let st = doc["study"].as_table_mut().unwrap();
            st.insert("tasks".into(), toml::Value::Array(vec!["simulate".into()]));
            doc["simulation"].as_table_mut().unwrap().insert("duration_s".into(), 10.0.into());
        })
        .unwrap();
    let out = dir.path().join("report");
    heavecomp::tasks::run_all(&sim, &out, &RunOptions::default()).unwrap();
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("| `design.controller` | `feedforward` | false | - | study file |"), "parameter table");
    assert!(md.contains("feedforward = false") && md.contains("duration_s = 10.0"), "study text");
    assert!(!md.contains("feedforward = true"));
}

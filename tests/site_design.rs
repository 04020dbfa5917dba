//! Design for the site: candidates judged on the site's record in the frequency domain
//! (`objective = "operability"`, `min_operability`), the search against an enumeration whose
//! best is known, the refusals of the new keys.

mod common;
use common::{Edit, refused, root};

use heavecomp::optimise::search::{Level, best_row};
use heavecomp::optimise::{self, RunOptions};

/// Site A's hybrid study with only the tuned table 6 motor, its `[operability]` coarsened to
/// four H_s bins × three period bins (fewer cells: the test's time), and an `[optimise]` table
/// (`optimise`) with its variables (`variables`) in place of the task.
fn site_study(optimise: &str, variables: &str) -> String {
    let text = std::fs::read_to_string(root().join("studies/operability_site_A_hybrid.toml")).unwrap();
    let (i, j) = (text.find("[[design]]").unwrap(), text.find("[[design]]\nkind = \"rotational\"").unwrap());
    let k = text[j + 10..].find("[[design]]").map_or(text.len(), |k| j + 10 + k);
    let record = root().join("studies/data/sea_states_hourly_A.csv");
    let raos = root().join("studies/data/vessel/box100_rao.csv");
    format!("{}{}\n[optimise]\n{optimise}\n{variables}", &text[..i], &text[j..k])
        .edit("tasks = [\"operability\"]", "tasks = [\"optimise\"]")
        .edit("record = \"data/sea_states_hourly_A.csv\"", &format!("record = {:?}", record.to_str().unwrap()))
        .edit("file = \"data/vessel/box100_rao.csv\"", &format!("file = {:?}", raos.to_str().unwrap()))
        .edit(
            "hs_edges_m = [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 7.5]",
            "hs_edges_m = [0.0, 1.0, 2.0, 3.0, 7.5]",
        )
        .edit(
            "period_edges_s = [2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 14.0]",
            "period_edges_s = [2.0, 5.0, 8.0, 14.0]",
        )
}

const CATALOGUE: &str = "\
[[variable]]
key = \"motor.displacement_l_per_rad\"
min = 14.0
max = 22.0
values = [14.0, 18.0, 22.0]

[[variable]]
key = \"controller.tension_gain\"
min = 0.5
max = 4.0
values = [0.5, 1.5, 2.5, 4.0]
";

fn parse(text: &str) -> heavecomp::study::Study {
    heavecomp::study::parse(&root().join("studies/_site_design_test.toml"), text).unwrap_or_else(|e| panic!("{e}"))
}

/// A catalogue of 3 motors × 4 tension gains, 12 designs: the swarm and the polish over them
/// return the design an enumeration of all twelve ranks best, and every candidate's figures are
/// the frequency domain's operability of the site.
#[test]
fn the_search_returns_the_enumerations_best_of_a_small_catalogue() {
    let text = site_study(
        "design = \"tuned-motor\"\nobjective = \"operability\"\nswarm_size = 8\nswarm_iterations = 4\npolish_iterations = 8\nverify_front = 0\n",
        CATALOGUE,
    );
    let study = parse(&text);
    let ev = optimise::prepare(&study).unwrap();
    let mut all = Vec::new();
    for d in [14.0, 18.0, 22.0] {
        for g in [0.5, 1.5, 2.5, 4.0] {
            all.push(vec![d, g]);
        }
    }
    let evals: Vec<_> = ev.evaluate_all(&all).into_iter().map(Option::unwrap).collect();
    for e in &evals {
        let site = e.metrics.and_then(|m| m.site);
        assert!(site.is_some() || e.status == optimise::evaluate::Status::Failed, "{e:?}");
        if let Some(s) = site {
            assert!((0.0..=1.0).contains(&s.operability), "{s:?}");
            assert_eq!(e.site_cases.len(), 2);
            // the worst case's operability, as `aggregate = "worst"` says
            let worst = e.site_cases.iter().map(|c| c.sure_operability).fold(1.0, f64::min);
            assert_eq!(s.operability, worst);
        }
    }
    // the designs differ: the catalogue is not flat
    let ops: Vec<f64> = evals.iter().filter_map(|e| e.metrics.and_then(|m| m.site)).map(|s| s.operability).collect();
    let (lo, hi) = ops.iter().fold((1.0f64, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(hi - lo > 0.01, "operability {lo}..{hi}");
    let o = optimise::run(&ev, &RunOptions::default()).unwrap();
    let level: Level = o.levels[0].level;
    let rows: Vec<_> =
        evals.iter().map(|e| optimise::search::Row { eval: e.clone(), level: 1, phase: "enumeration" }).collect();
    let best = &rows[best_row(&rows, &level).unwrap()].eval;
    let found = optimise::best_evaluation(&o).unwrap();
    assert_eq!(found.x, best.x, "search {:?} against the enumeration's {:?}", found.metrics, best.metrics);
    assert_eq!(found.metrics, best.metrics);
    // the same candidate gives the same figures whichever batch it is judged in
    let again = ev.evaluate_all(std::slice::from_ref(&found.x));
    assert_eq!(again[0].as_ref().unwrap(), found);
}

/// `objective = "energy"` with `min_operability`: the best is the least energy per operating
/// hour among the candidates that reach the operability, and the Pareto front runs from the
/// most operable design down in energy.
#[test]
fn the_energy_is_held_to_the_sites_operability() {
    let text = site_study(
        "design = \"tuned-motor\"\nobjective = \"energy\"\nmin_operability = 0.9\nswarm_size = 8\nswarm_iterations = 4\npolish_iterations = 8\nverify_front = 0\n",
        CATALOGUE,
    );
    let study = parse(&text);
    let ev = optimise::prepare(&study).unwrap();
    let o = optimise::run(&ev, &RunOptions::default()).unwrap();
    let best = optimise::best_evaluation(&o).unwrap();
    let m = best.metrics.unwrap();
    assert!(o.levels[0].feasible);
    assert!(m.site.unwrap().operability >= 0.9, "{m:?}");
    for r in &o.rows {
        if let Some(x) = r.eval.metrics.filter(|_| o.levels[0].level.feasible(&r.eval)) {
            assert!(x.pump_energy_kwh >= m.pump_energy_kwh, "a feasible row uses less energy: {x:?}");
        }
    }
    // the front: operability falls as the energy falls, and no row dominates a point of it
    let front: Vec<_> = o.pareto.iter().map(|&i| o.rows[i].eval.metrics.unwrap()).collect();
    assert!(!front.is_empty());
    for w in front.windows(2) {
        let (a, b) = (w[0].site.unwrap().operability, w[1].site.unwrap().operability);
        assert!(a > b && w[0].pump_energy_kwh > w[1].pump_energy_kwh, "{w:?}");
    }
}

#[test]
fn the_site_keys_are_refused_where_they_cannot_act() {
    let base = site_study("design = \"tuned-motor\"\nobjective = \"operability\"\n", CATALOGUE);
    // no site to judge on
    let i = base.find("[operability]").unwrap();
    let j = base.find("[vessel]").unwrap();
    let without = format!("{}{}", &base[..i], &base[j..]);
    refused("no_site", &without, &["optimise.objective", "[operability]"]);
    refused(
        "min_operability_above_one",
        &base.edit("objective = \"operability\"", "objective = \"energy\"\nmin_operability = 1.5"),
        &["optimise.min_operability"],
    );
    refused(
        "min_operability_without_site",
        &without.edit("objective = \"operability\"", "objective = \"energy\"\nmin_operability = 0.9"),
        &["optimise.min_operability", "[operability]"],
    );
    refused(
        "both_objectives",
        &base.edit("objective = \"operability\"", "objective = \"operability\"\nmin_operability = 0.9"),
        &["optimise.min_operability", "maximises it already"],
    );
    refused(
        "a_load_error_limit_on_the_site",
        &base.edit("objective = \"operability\"", "objective = \"operability\"\nerror_limits_m = [0.1]"),
        &["optimise.error_limits_m", "min_operability"],
    );
    refused(
        "robust_on_the_site",
        &base.edit("objective = \"operability\"", "objective = \"operability\"\nrobust = true"),
        &["optimise.robust"],
    );
}

/// `studies/optimise_quick.toml` with its bore searched over the catalogue `file` instead of
/// its bounds and step.
fn quick_with_bore_catalogue(file: &str) -> String {
    std::fs::read_to_string(root().join("studies/optimise_quick.toml")).unwrap().edit(
        "key = \"cylinder.bore_mm\"\nmin = 170.0\nmax = 240.0\nstep = 10.0",
        &format!("key = \"cylinder.bore_mm\"\ncatalogue = {file:?}"),
    )
}

/// A catalogue of bores with their rods: the variable takes only its sizes (rounding to the
/// nearest), each size sets its rod with it, and the neighbouring sizes of a design are the one
/// below and the one above.
#[test]
fn a_catalogue_variable_takes_its_sizes_and_sets_the_columns_that_come_with_them() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("bores.csv");
    std::fs::write(&file, "# a test series\nbore_mm,rod_mm\n160,110\n180,125\n200,140\n").unwrap();
    let text = quick_with_bore_catalogue(file.to_str().unwrap());
    let study = heavecomp::study::parse(&root().join("studies/_catalogue_test.toml"), &text).unwrap();
    let ev = optimise::prepare(&study).unwrap();
    let bore = ev.variables.iter().position(|v| v.spec.key == "cylinder.bore_mm").unwrap();
    let v = &ev.variables[bore];
    assert_eq!((v.spec.min, v.spec.max), (160.0, 200.0));
    assert_eq!(v.spec.values.as_deref(), Some(&[160.0, 180.0, 200.0][..]));
    assert_eq!(v.snap(171.0), 180.0);
    assert_eq!(v.snap(150.0), 160.0);
    let mut x = optimise::start_point(&ev);
    x[bore] = 180.0;
    let doc = ev.document(&x).unwrap();
    let cyl = doc["design"].as_array().unwrap()[0]["cylinder"].as_table().unwrap().clone();
    assert_eq!(cyl["bore_mm"].as_float(), Some(180.0));
    assert_eq!(cyl["rod_mm"].as_float(), Some(125.0));
    let near = optimise::neighbours(&ev, &x);
    let bores: Vec<f64> = near.iter().map(|n| n[bore]).collect();
    assert_eq!(bores, vec![160.0, 200.0]);
    assert!(near.iter().all(|n| n.iter().enumerate().all(|(i, y)| i == bore || *y == x[i])));
    // the shipped series read as they are
    for (key, file, n) in [
        ("cylinder.bore_mm", "data/catalogues/cylinder_bores_iso3320.csv", 14),
        ("cylinder.rod_mm", "data/catalogues/piston_rods_iso3320.csv", 17),
    ] {
        let c = heavecomp::study::catalogue::read(&root().join("studies/x.toml"), "variable[0]", key, file).unwrap();
        assert_eq!(c.rows.len(), n, "{file}");
        assert!(c.source[0].contains("ISO 3320"), "{file}");
    }
}

#[test]
fn a_catalogue_that_is_missing_empty_unsorted_or_in_another_unit_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let cases = [
        ("catalogue_missing", dir.path().join("none.csv").to_str().unwrap().to_string(), "cannot read"),
        ("catalogue_empty", write("empty.csv", "# a source\nbore_mm\n"), "no sizes"),
        ("catalogue_unsorted", write("unsorted.csv", "# a source\nbore_mm\n200\n180\n"), "does not increase"),
        ("catalogue_in_inches", write("inches.csv", "# a source\nbore_in\n7\n8\n"), "not the variable's own key"),
        ("catalogue_foreign_column", write("foreign.csv", "# a source\nbore_mm,gain\n180,1\n200,2\n"), "not a key of"),
        ("catalogue_without_source", write("nosource.csv", "bore_mm\n180\n200\n"), "where the sizes come from"),
    ];
    for (name, file, why) in cases {
        refused(name, &quick_with_bore_catalogue(&file), &["variable[1].catalogue", why]);
    }
    let ok = write("ok.csv", "# a source\nbore_mm\n180\n200\n");
    refused(
        "catalogue_and_bounds",
        &quick_with_bore_catalogue(&ok)
            .edit(&format!("catalogue = {ok:?}"), &format!("catalogue = {ok:?}\nmin = 170.0")),
        &["variable[1].min", "contradicts `catalogue`"],
    );
}

/// The whole site search from the command line on a short site (260 s runs, one seed): the
/// start, the best and a point of the front verified by the hybrid method, each verified figure
/// no lower than the screening's sure share by more than its wrong-where-sure hours (measured
/// 0.03 % at site A), and the outputs a designer reads.
#[test]
fn a_site_search_is_verified_by_the_hybrid_method() {
    let text = site_study(
        "design = \"tuned-motor\"\nobjective = \"energy\"\nmin_operability = 0.9\nswarm_size = 6\nswarm_iterations = 2\npolish_iterations = 4\nverify_front = 1\n",
        CATALOGUE,
    )
    .edit("seeds = [1, 2, 3]\nduration_s = 1200.0", "seeds = [1]\nduration_s = 200.0");
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("site.toml");
    std::fs::write(&study, text).unwrap();
    let out = dir.path().join("out");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_heavecomp"))
        .args(["optimise", study.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{stdout}{}", String::from_utf8_lossy(&o.stderr));
    assert!(stdout.contains("start design (evaluation 0)"), "{stdout}");
    assert!(stdout.contains("units in the time domain"), "{stdout}");
    let csv = std::fs::read_to_string(out.join("site_verification.csv")).unwrap();
    let mut rows = csv.lines();
    let head: Vec<&str> = rows.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let (v, sure, runs) = (col("verified_operability"), col("sure_operability"), col("time_domain_runs"));
    let rows: Vec<Vec<String>> = rows.map(|l| l.split(',').map(String::from).collect()).collect();
    assert!(rows.len() >= 4, "the start and at least one more design, two cases each: {csv}");
    for r in &rows {
        let (verified, sure): (f64, f64) = (r[v].parse().unwrap(), r[sure].parse().unwrap());
        assert!((0.0..=1.0).contains(&verified), "{r:?}");
        assert!(verified >= sure - 0.005, "verified {verified} below the screening's sure {sure}: {r:?}");
        assert!(r[runs].parse::<usize>().unwrap() > 0, "nothing ran in the time domain: {r:?}");
    }
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("optimise.json")).unwrap()).unwrap();
    assert!(summary["site_verification"].as_array().is_some_and(|a| a.len() * 2 == rows.len()));
}

/// `[tune] objective = "operability"`: the controller fitted on the site's record (the
/// hardware fixed), never worse there than the controller as given, both verified by the hybrid
/// method; refused without an `[operability]` table and for the energy.
#[test]
fn tune_fits_the_controller_on_the_site() {
    let text = site_study("design = \"tuned-motor\"\n", CATALOGUE);
    let i = text.find("\n[optimise]").unwrap();
    let variables = "\n[[variable]]\nkey = \"controller.tension_gain\"\nmin = 0.5\nmax = 4.0\n";
    let text = format!(
        "{}\n[tune]\nobjective = \"operability\"\nrobust = false\nswarm_size = 6\nswarm_iterations = 2\npolish_iterations = 6\n{variables}",
        &text[..i]
    )
    .edit("tasks = [\"optimise\"]", "tasks = [\"tune\"]")
    .edit("seeds = [1, 2, 3]\nduration_s = 1200.0", "seeds = [1]\nduration_s = 200.0");
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("tune_site.toml");
    std::fs::write(&study, &text).unwrap();
    let out = dir.path().join("out");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_heavecomp"))
        .args(["run", study.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{stdout}{}", String::from_utf8_lossy(&o.stderr));
    assert!(stdout.contains("tuned tuned-motor on the site"), "{stdout}");
    let j: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("tune.json")).unwrap()).unwrap();
    let d = &j["designs"][0];
    let op = |k: &str| d[k]["metrics"]["site"]["operability"].as_f64().unwrap();
    assert!(op("tuned") >= op("as_given"), "{d}");
    assert!(out.join("tune/tuned-motor/site_verification.csv").exists());
    refused(
        "tune_for_energy",
        &text.edit("objective = \"operability\"", "objective = \"energy\""),
        &["tune.objective", "optimise"],
    );
    let (a, b) = (text.find("[operability]").unwrap(), text.find("[vessel]").unwrap());
    refused("tune_on_no_site", &format!("{}{}", &text[..a], &text[b..]), &["tune.objective", "[operability]"]);
}

/// A catalogue as a spreadsheet in a decimal-comma locale writes it (a byte-order mark, CRLF,
/// quoted fields, `;` and decimal commas) reads as the shipped one.
#[test]
fn a_catalogue_reads_as_spreadsheets_write_it() {
    let dir = tempfile::tempdir().unwrap();
    let shipped = common::root().join("studies/data/catalogues/drum_motors_hagglunds_cb.csv");
    let text = std::fs::read_to_string(&shipped).unwrap();
    let sheet: Vec<String> = text
        .lines()
        .map(|l| {
            if l.starts_with('#') {
                l.to_string()
            } else {
                l.split(',').map(|c| format!("\"{}\"", c.replace('.', ","))).collect::<Vec<_>>().join(";")
            }
        })
        .collect();
    std::fs::write(dir.path().join("sheet.csv"), format!("\u{feff}{}\r\n", sheet.join("\r\n"))).unwrap();
    let study = dir.path().join("x.toml");
    let key = "motor.displacement_l_per_rad";
    let a = heavecomp::study::catalogue::read(
        &common::root().join("studies/x.toml"),
        "variable[0]",
        key,
        "data/catalogues/drum_motors_hagglunds_cb.csv",
    )
    .unwrap();
    let b = heavecomp::study::catalogue::read(&study, "variable[0]", key, "sheet.csv").unwrap();
    assert_eq!((&a.columns, &a.rows, &a.source), (&b.columns, &b.rows, &b.source));
    assert!(a.rows.len() >= 6, "{} sizes", a.rows.len());
}

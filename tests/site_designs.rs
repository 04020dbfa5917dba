//! A search of several designs for the site (`[optimise] designs`, `[[variable]] design`): each
//! design searched as it would be alone, its baseline as given verified beside its start, the
//! design chosen for it by the rule, its as-built screening and limit margins, the comparison
//! files and report; and the refusals of the new keys.

mod common;
use common::{Edit, refused, root};

/// Site A's hybrid study with the tuned table 6 motor twice (`tuned-motor` and `motor-b`), its
/// `[operability]` coarsened to 4 × 3 cells and its runs to one seed of 200 s (the test's time),
/// two as-built draws, and `optimise` and `variables` in place of the task.
fn two_motors(optimise: &str, variables: &str) -> String {
    let text = std::fs::read_to_string(root().join("studies/operability_site_A_hybrid.toml")).unwrap();
    let (i, j) = (text.find("[[design]]").unwrap(), text.find("[[design]]\nkind = \"rotational\"").unwrap());
    let k = text[j + 10..].find("[[design]]").map_or(text.len(), |k| j + 10 + k);
    let motor = &text[j..k];
    assert!(motor.contains("name = \"tuned-motor\""));
    let record = root().join("studies/data/sea_states_hourly_A.csv");
    let raos = root().join("studies/data/vessel/box100_rao.csv");
    let catalogue = root().join("studies/data/catalogues/drum_motors_hagglunds_cb.csv");
    format!(
        "{}[uncertainty]\nsamples = 2\nseed = 7\nvalve_flow_gain_percent = 10.0\nbulk_modulus_percent = 20.0\n\n{motor}\n{}\n[optimise]\n{optimise}\n{variables}",
        &text[..i],
        motor.edit("name = \"tuned-motor\"", "name = \"motor-b\"")
    )
    .edit("tasks = [\"operability\"]", "tasks = [\"optimise\"]")
    .edit("record = \"data/sea_states_hourly_A.csv\"", &format!("record = {:?}", record.to_str().unwrap()))
    .edit("file = \"data/vessel/box100_rao.csv\"", &format!("file = {:?}", raos.to_str().unwrap()))
    .edit("hs_edges_m = [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 7.5]", "hs_edges_m = [0.0, 1.0, 2.0, 3.0, 7.5]")
    .edit(
        "period_edges_s = [2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 14.0]",
        "period_edges_s = [2.0, 5.0, 8.0, 14.0]",
    )
    .edit("seeds = [1, 2, 3]\nduration_s = 1200.0", "seeds = [1]\nduration_s = 200.0")
    .replace("__CATALOGUE__", catalogue.to_str().unwrap())
}

const SEARCH: &str = "objective = \"energy\"\nmin_operability = 0.9\nswarm_size = 4\nswarm_iterations = 1\npolish_iterations = 3\nsearch_seed = 3\nverify_front = 1\n";

/// `tuned-motor`: its displacement from three values (its own 18 L/rad among them); `motor-b`:
/// from the Hägglunds catalogue (18 L/rad is not a size: its start is 16.8); the tension gain
/// of each, searched on its own.
const VARIABLES: &str = "\
[[variable]]
design = \"tuned-motor\"
key = \"motor.displacement_l_per_rad\"
min = 14.0
max = 22.0
values = [14.0, 18.0, 22.0]

[[variable]]
design = \"motor-b\"
key = \"motor.displacement_l_per_rad\"
catalogue = \"__CATALOGUE__\"

[[variable]]
key = \"controller.tension_gain\"
min = 0.5
max = 4.0
";

fn json(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))).unwrap()
}

fn run(dir: &std::path::Path, name: &str, text: &str) -> std::path::PathBuf {
    let study = dir.join(format!("{name}.toml"));
    std::fs::write(&study, text).unwrap();
    let out = dir.join(name);
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_heavecomp"))
        .args(["run", study.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .env("RAYON_NUM_THREADS", "2")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    out
}

#[test]
fn each_design_is_searched_as_alone_and_the_rule_chooses_among_the_verified() {
    let dir = tempfile::tempdir().unwrap();
    let both =
        run(dir.path(), "both", &two_motors(&format!("designs = [\"tuned-motor\", \"motor-b\"]\n{SEARCH}"), VARIABLES));
    // tuned-motor's search is the one it has alone: the same candidates, the same bytes
    let alone_vars = VARIABLES.replace("design = \"tuned-motor\"\n", "");
    let alone_vars = &alone_vars[..alone_vars.find("[[variable]]\ndesign = \"motor-b\"").unwrap()].to_string();
    let alone = run(
        dir.path(),
        "alone",
        &two_motors(
            &format!("design = \"tuned-motor\"\n{SEARCH}"),
            &format!("{alone_vars}[[variable]]\nkey = \"controller.tension_gain\"\nmin = 0.5\nmax = 4.0\n"),
        ),
    );
    for f in ["evaluations.csv", "pareto.csv", "convergence.csv"] {
        assert!(
            std::fs::read(both.join("optimise/tuned-motor").join(f)).unwrap() == std::fs::read(alone.join(f)).unwrap(),
            "{f} of tuned-motor differs from its search alone"
        );
    }
    for d in ["tuned-motor", "motor-b"] {
        assert!(!both.join("optimise").join(d).join("checkpoint.jsonl").exists(), "{d}: journal left behind");
        assert!(both.join("optimise").join(d).join("pareto.svg").exists(), "{d}: no Pareto figure");
    }
    assert!(both.join("site_designs.svg").exists());
    let report = std::fs::read_to_string(both.join("report.md")).unwrap();
    for want in ["## Design for the site", "### The answer", "### Each design", "optimise/motor-b/pareto.png"] {
        assert!(report.contains(want), "`{want}` not in the report");
    }
    for d in ["tuned-motor", "motor-b"] {
        let o = json(&both.join("optimise").join(d).join("optimise.json"));
        let v = o["site_verification"].as_array().unwrap();
        let chosen = &o["chosen"];
        let b = &v[chosen["baseline"].as_u64().unwrap() as usize];
        let label = b["label"].as_str().unwrap();
        // motor-b's start was rounded to the catalogue: its baseline is the design as given
        if d == "motor-b" {
            assert_eq!(label, "baseline (as given)", "{d}");
        } else {
            assert_eq!(label, "start design", "{d}");
        }
        let ops = |x: &serde_json::Value| -> Vec<f64> {
            x["verified"]["cases"].as_array().unwrap().iter().map(|c| c["operability"].as_f64().unwrap()).collect()
        };
        // every verified design of this search also gives the operability at ±20 % limits
        for x in v {
            for c in x["verified"]["cases"].as_array().unwrap() {
                let (t, l, op) = (
                    c["limits"]["tighter_20"].as_f64().unwrap(),
                    c["limits"]["looser_20"].as_f64().unwrap(),
                    c["operability"].as_f64().unwrap(),
                );
                assert!(t <= op + 1e-12 && op <= l + 1e-12, "{d}: {t} / {op} / {l}");
            }
        }
        // the rule, recomputed: the least energy among the feasible verified designs of
        // catalogue parts at least as operable as the baseline on every case and at
        // min_operability on the worst, and over the as-built plants no worse than it
        let evals = std::fs::read_to_string(both.join("optimise").join(d).join("evaluations.csv")).unwrap();
        let mut r = csv::Reader::from_reader(evals.as_bytes());
        let head = r.headers().unwrap().clone();
        let at = |n: &str| head.iter().position(|h| h == n).unwrap();
        let rows: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
        let energy = |e: u64| rows[e as usize][at("pump_energy_kwh")].parse::<f64>().unwrap();
        let ok = |e: u64| &rows[e as usize][at("status")] == "ok";
        let meets = |x: &serde_json::Value| {
            let o = ops(x);
            ok(x["evaluation"].as_u64().unwrap())
                && x["label"] != "baseline (as given)"
                && o.iter().cloned().fold(1.0, f64::min) >= 0.9
                && o.iter().zip(ops(b)).all(|(a, b)| *a >= b)
                && x["as_built"]["p10_operability"].as_f64().unwrap()
                    >= b["as_built"]["p10_operability"].as_f64().unwrap()
        };
        let want = v.iter().enumerate().filter(|(_, x)| meets(x)).min_by(|a, b| {
            energy(a.1["evaluation"].as_u64().unwrap()).total_cmp(&energy(b.1["evaluation"].as_u64().unwrap()))
        });
        if let Some((k, _)) = want {
            assert_eq!(chosen["verified"].as_u64().unwrap() as usize, k, "{d}: {chosen}");
            assert_eq!(chosen["meets_the_rule"], true);
        } else {
            assert_eq!(chosen["meets_the_rule"], false, "{d}: {chosen}");
        }
        let ab = &chosen["as_built"];
        assert_eq!(ab["draws"], 2, "{d}: {ab}");
        for c in ab["cases"].as_array().unwrap() {
            let (p10, worst) =
                (c["p10_sure_operability"].as_f64().unwrap(), c["worst_sure_operability"].as_f64().unwrap());
            assert!((0.0..=1.0).contains(&p10) && worst <= p10, "{d}: {c}");
        }
    }
    let s = json(&both.join("site_designs.json"));
    assert_eq!(s["designs"].as_array().unwrap().len(), 2);
    assert!(s["best"].is_string());
    let csv = std::fs::read_to_string(both.join("site_designs.csv")).unwrap();
    // per design its baseline and its chosen (or nearest) design, per case
    assert_eq!(csv.lines().count(), 1 + 2 * 2 * 2, "designs × (baseline, chosen or nearest) × cases: {csv}");
    assert!(csv.contains("motor-b,rotational,baseline,baseline (as given)"), "{csv}");
}

#[test]
fn the_keys_of_a_search_of_several_designs_are_refused_where_they_cannot_act() {
    let base = two_motors(&format!("designs = [\"tuned-motor\", \"motor-b\"]\n{SEARCH}"), VARIABLES);
    refused(
        "design_and_designs",
        &base.edit("designs = [", "design = \"motor-b\"\ndesigns = ["),
        &["optimise.designs", "contradicts `design`"],
    );
    refused("neither", &base.edit("designs = [\"tuned-motor\", \"motor-b\"]\n", ""), &["optimise.design", "missing"]);
    refused(
        "unknown_design",
        &base.edit("designs = [\"tuned-motor\", \"motor-b\"]", "designs = [\"tuned-motor\", \"motor-c\"]"),
        &["optimise.designs[1]", "motor-c"],
    );
    refused(
        "a_variable_of_another_design",
        &base.edit("design = \"motor-b\"\nkey", "design = \"motor-z\"\nkey"),
        &["variable[1].design", "motor-z"],
    );
    refused(
        "a_variable_of_one_design_with_one_design",
        &base.edit("designs = [\"tuned-motor\", \"motor-b\"]", "design = \"tuned-motor\""),
        &["variable[0].design", "`[optimise] designs`"],
    );
    refused(
        "a_design_without_a_variable",
        &base
            .edit("[[variable]]\nkey = \"controller.tension_gain\"\nmin = 0.5\nmax = 4.0\n", "")
            .edit("design = \"motor-b\"\nkey", "design = \"tuned-motor\"\nkey"),
        &["optimise.designs", "`motor-b` has no [[variable]]"],
    );
    refused(
        "twice_in_one_search",
        &base.edit("[[variable]]\nkey = \"controller.tension_gain\"", "[[variable]]\ndesign = \"motor-b\"\nkey = \"motor.displacement_l_per_rad\"\nmin = 14.0\nmax = 22.0\n\n[[variable]]\nkey = \"controller.tension_gain\""),
        &["variable[2].key", "already a variable"],
    );
}

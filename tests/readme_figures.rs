//! The figures the README and the documents in `docs/` quote are the ones the committed reports
//! hold: each is formatted here from `reports/` as the text writes it, and must appear in the
//! document that quotes it.

mod common;
use std::collections::HashMap;

/// The documents `names` (paths from the repository root) as one text.
fn docs(names: &[&str]) -> String {
    names.iter().map(|n| std::fs::read_to_string(common::root().join(n)).unwrap()).collect::<Vec<_>>().join("\n")
}

/// `reports/<study>/runs.csv` as rows of named values, keyed by `design/case`.
fn runs(study: &str) -> HashMap<String, HashMap<String, f64>> {
    let mut r = csv::Reader::from_path(common::root().join("reports").join(study).join("runs.csv")).unwrap();
    let h: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let mut out = HashMap::new();
    for rec in r.records() {
        let rec = rec.unwrap();
        let key = format!("{}/{}", &rec[0], &rec[1]);
        let vals = h.iter().zip(rec.iter()).filter_map(|(k, v)| v.parse().ok().map(|x| (k.clone(), x))).collect();
        out.insert(key, vals);
    }
    out
}

fn json(path: &str) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(common::root().join("reports").join(path)).unwrap()).unwrap()
}

/// A signed number as the documents write it: `+0.45`, `−0.52` (a minus sign, not a hyphen).
fn signed(v: f64, decimals: usize) -> String {
    let s = format!("{:.decimals$}", v.abs());
    if v < 0.0 { format!("−{s}") } else { format!("+{s}") }
}

/// A change in per cent as the documents write it: `−39.1 %`.
fn change(new: f64, old: f64) -> String {
    format!("{} %", signed(100.0 * (new / old - 1.0), 1))
}

/// Three significant digits: `0.557`, `1.30`.
fn sig3(v: f64) -> String {
    let d = (2 - v.abs().log10().floor() as i32).max(0) as usize;
    format!("{v:.d$}")
}

fn assert_quoted(text: &str, quotes: &[String]) {
    let missing: Vec<&String> = quotes.iter().filter(|q| !text.contains(q.as_str())).collect();
    assert!(missing.is_empty(), "the documents do not quote these figures of the committed reports: {missing:?}");
}

#[test]
fn the_validation_quotes_the_committed_runs() {
    let r = docs(&["docs/validation.md"]);
    let tms = runs("tms_rotational");
    let pd = &tms["pd/3000m-30t"];
    let full = &tms["pd-ff-tension/3000m-30t"];
    let mut quotes = vec![
        format!(
            "| PD | {} / {} (rms {:.2}) |",
            signed(pd["load_error_max_m"], 2),
            signed(pd["load_error_min_m"], 2),
            pd["load_error_rms_m"]
        ),
        format!("{:.1} kWh ({:.0} kW mean)", pd["pump_energy_kwh"], pd["mean_pump_power_kw"]),
        format!("{} / {}", signed(full["load_error_max_m"], 3), signed(full["load_error_min_m"], 3)),
        format!("{:.1} kWh ({:.0} kW)", full["pump_energy_kwh"], full["mean_pump_power_kw"]),
    ];
    let t6 = runs("compare_table6");
    for (d, c) in [("cylinder", "lc1-3000m"), ("cylinder", "lc2-100m"), ("motor", "lc1-3000m"), ("motor", "lc2-100m")] {
        let x = &t6[&format!("{d}/{c}")];
        quotes.push(format!("(rms {:.2} mm), {:.2} kWh", x["load_error_rms_m"] * 1e3, x["pump_energy_kwh"]));
    }
    for (study, case) in [("improved_lc1", "lc1-3000m"), ("improved_lc2", "lc2-100m")] {
        let x = runs(study);
        for (base, better) in [("cylinder", "improved-cylinder"), ("motor", "improved-motor")] {
            let (a, b) = (&x[&format!("{base}/{case}")], &x[&format!("{better}/{case}")]);
            quotes.push(format!(
                "{:.2} kWh, {}",
                b["pump_energy_kwh"],
                change(b["pump_energy_kwh"], a["pump_energy_kwh"])
            ));
        }
    }
    assert_quoted(&r, &quotes);
}

#[test]
fn the_docs_quote_the_committed_optimisations_modes_and_sizing() {
    let r = docs(&["docs/optimisation.md", "docs/validation.md", "docs/sizing.md"]);
    let mut quotes = Vec::new();
    for study in ["optimise_translational", "optimise_rotational"] {
        let o = json(&format!("{study}/optimise.json"));
        let (start, best) = (&o["start"]["metrics"], &o["levels"][0]["best"]["metrics"]);
        let e = |m: &serde_json::Value| m["pump_energy_kwh"].as_f64().unwrap();
        let l = |m: &serde_json::Value| m["load_error_m"].as_f64().unwrap();
        quotes.push(format!("**{:.2} kWh ({})**", e(best), change(e(best), e(start))));
        quotes.push(format!("{:.2} kWh | {} mm", e(start), sig3(l(start) * 1e3)));
    }
    let inspect = json("tms_rotational/inspect.json");
    let m = &inspect[0]["loop_modes"]["modes"][0];
    quotes.push(format!(
        "hydraulic, {:.1} Hz | {:.3}",
        m["frequency_hz"].as_f64().unwrap(),
        m["damping_ratio"].as_f64().unwrap()
    ));
    let s6 = json("sizing_table6/sizing.json");
    quotes.push(format!("| table 6 F_l | {:.1} kN |", s6[0]["load_force_kn"].as_f64().unwrap()));
    quotes.push(format!("| table 6 cylinder Ø | {:.1} mm |", s6[0]["piston_diameter_m"].as_f64().unwrap() * 1e3));
    assert_quoted(&r, &quotes);
}

#[test]
fn the_sensors_doc_quotes_the_committed_runs_with_real_sensors() {
    let md = docs(&["docs/sensors.md"]);
    let has = |s: String| assert!(md.contains(&s), "docs/sensors.md lacks `{s}`");
    // chapter 6 with typical sensors: load errors, RMS over the samples, compensation
    for d in ["pd", "pd-ff", "pd-ff-tension"] {
        let j = json(&format!("tms_sensors/{d}/3000m-30t/summary.json"));
        let (max, min) = (j["load_error_m"]["max"].as_f64().unwrap(), j["load_error_m"]["min"].as_f64().unwrap());
        has(format!("{} / {}", signed(max, 2), signed(min, 2)));
        let u = &j["uncertainty"]["load_error_rms_m"];
        let mm = |v: &serde_json::Value| format!("{:.0}", v.as_f64().unwrap() * 1e3);
        let rms = j["load_error_m"]["rms"].as_f64().unwrap() * 1e3;
        has(format!("{rms:.0} / {} / {} mm", mm(&u["p90"]), mm(&u["worst"])));
        has(format!(
            "{:.0} % / {:.0} %",
            j["compensation"]["load_percent"].as_f64().unwrap(),
            j["compensation"]["tip_percent"].as_f64().unwrap()
        ));
    }
    // the table 6 and 7 designs with real sensors: P90 of the load-error RMS and energy
    for (d, c) in [("motor", "lc1-3000m"), ("motor", "lc2-100m"), ("improved-motor", "lc1-3000m")] {
        let j = json(&format!("compare_sensors/{d}/{c}/summary.json"));
        has(format!(
            "{:.1} mm, {:.0} %",
            j["uncertainty"]["load_error_rms_m"]["p90"].as_f64().unwrap() * 1e3,
            j["compensation"]["load_percent"].as_f64().unwrap()
        ));
    }
    // the robust design's validation
    let v = json("optimise_translational_robust/validation.json");
    for d in v["designs"].as_array().unwrap().iter().take(2) {
        has(format!("{:.5}", d["evaluation"]["metrics"]["load_error_m"].as_f64().unwrap()));
    }
}

#[test]
fn the_power_unit_doc_quotes_the_power_unit_runs() {
    let r = docs(&["docs/power-unit.md"]);
    let s = |p: &str| json(p);
    let mut quotes = Vec::new();
    // the TMS table: load-error RMS, supply minimum and electric energy of each power unit
    for design in ["table5-unit", "half-pump", "half-pump-bank"] {
        let j = s(&format!("tms_power_unit/{design}/3000m-30t/summary.json"));
        let pu = &j["power_unit"];
        let e = &j["energy_kwh"]["power_unit"];
        quotes.push(
            format!(
                "{:.1} | {:.1} | {:.1} |",
                pu["supply_pressure_bar"]["min"].as_f64().unwrap(),
                1e3 * j["load_error_m"]["rms"].as_f64().unwrap(),
                1e3 * j["tip_error_m"]["min"].as_f64().unwrap(),
            )
            .replace('-', "−"),
        );
        quotes.push(format!("| {:.2} | {:.2} |", e["electric"].as_f64().unwrap(), e["pump_losses"].as_f64().unwrap()));
    }
    // the table 6 comparison: load-error RMS on both cases
    for d in ["cylinder-peak", "cylinder-bank", "motor-peak", "motor-bank"] {
        let rms = |c: &str| {
            1e3 * s(&format!("compare_power_unit/{d}/{c}/summary.json"))["load_error_m"]["rms"].as_f64().unwrap()
        };
        quotes.push(format!("| {:.3} | {:.3} |", rms("lc1-3000m"), rms("lc2-100m")));
    }
    assert_quoted(&r, &quotes);
}

#[test]
fn the_operability_doc_quotes_the_site_operability() {
    let r = docs(&["docs/operability.md"]);
    let o = json("operability_site_A/operability.json");
    let a = |d: &str, c: &str| {
        o["assessments"].as_array().unwrap().iter().find(|a| a["design"] == d && a["case"] == c).unwrap().clone()
    };
    let pct = |v: &serde_json::Value| format!("{:.1} %", 100.0 * v.as_f64().unwrap());
    let (lc1, lc2) = ("lc1-3000m", "lc2-100m");
    let robust = a("robust-cylinder", lc1);
    // a design's row: its label and the operability on both cases
    let row = |label: &str, d: &str, bold: bool| {
        let (x, y) = (pct(&a(d, lc1)["operability"]), pct(&a(d, lc2)["operability"]));
        if bold { format!("| {label} | **{x}** | **{y}** |") } else { format!("| {label} | {x} | {y} |") }
    };
    let quotes = vec![
        row("cylinder (table 6, report's gains)", "cylinder", false),
        row("motor (table 6)", "motor", false),
        row("improved cylinder (table 7)", "improved-cylinder", false),
        row("variable motor (table 7)", "improved-motor", false),
        row("robust cylinder (optimised)", "robust-cylinder", true),
        format!(
            "{} of the time in windows of 24 h or more, with a mean wait of\n{:.1} h",
            pct(&robust["windows"][2]["fraction_in_windows"]),
            robust["windows"][2]["mean_wait_h"].as_f64().unwrap()
        ),
        format!("{} runs of 1200 s", o["runs"]),
    ];
    assert_quoted(&r, &quotes);
    // the notch and the make-up valves
    let f = json("operability_site_A_fitted/operability.json");
    let fa = |d: &str, c: &str| {
        let a = f["assessments"].as_array().unwrap().iter().find(|a| a["design"] == d && a["case"] == c).unwrap();
        pct(&a["operability"])
    };
    assert_quoted(
        &r,
        &[
            format!("| both | **{}** | **{}** |", fa("motor", lc1), fa("motor", lc2)),
            format!("The table 6 cylinder stays at {} / {}", fa("cylinder", lc1), fa("cylinder", lc2)),
        ],
    );
    // the decision study: each tuned design's operability, and the answer it opens with
    let d = json("decide_site_A/operability.json");
    let da = |x: &str, c: &str| {
        let a = d["assessments"].as_array().unwrap().iter().find(|a| a["design"] == x && a["case"] == c).unwrap();
        pct(&a["operability"])
    };
    let mut quotes = Vec::new();
    for x in ["cylinder", "motor", "improved-cylinder", "improved-motor"] {
        quotes.push(format!("{} / {}", da(x, lc1), da(x, lc2)));
    }
    assert_quoted(&r, &quotes);
    let report = std::fs::read_to_string(common::root().join("reports/decide_site_A/report.md")).unwrap();
    assert!(
        report.contains("## The answer\n\n**Translational: `cylinder`.**"),
        "the decision changed: update docs/operability.md"
    );
    // the table 7 cylinder ranks first on the criteria, but its loop grows from rest
    assert!(
        report.contains("Set aside: `improved-cylinder`") && r.contains("**set aside**: its loop grows from rest"),
        "the set-aside design changed: update docs/operability.md"
    );
}

#[test]
fn the_lowering_doc_quotes_the_lowering_runs() {
    let r = docs(&["docs/lowering.md"]);
    let mut quotes = Vec::new();
    for (design, case, short) in [
        ("cylinder", "lower-10-3000m", "lower"),
        ("cylinder", "hoist-3000-10m", "hoist"),
        ("motor", "lower-10-3000m", "lower"),
        ("motor", "hoist-3000-10m", "hoist"),
    ] {
        let s = json(&format!("lowering_3000m/{design}/{case}/summary.json"));
        let comp = s["compensation"]["load_percent"].as_f64().unwrap();
        let rms = 1e3 * s["load_error_m"]["rms"].as_f64().unwrap();
        let closure = s["energy_closure_error"].as_f64().unwrap();
        let exp = closure.log10().floor() as i32;
        let residual = format!("{:.1}e{exp}", closure / 10f64.powi(exp));
        quotes.push(format!("| {design} | {short} | {comp:.1} | {} |", sig3(rms)));
        quotes.push(format!("| {residual} |"));
        let least = s["operation"]["phases"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["min_tension_fraction"].as_f64().unwrap())
            .fold(f64::INFINITY, f64::min);
        if design == "motor" {
            quotes.push(format!("least {least:.2}"));
        }
    }
    let s = json("lowering_3000m/motor/lower-10-3000m/summary.json");
    quotes.push(format!("Its largest load error, {:.2} m", s["load_error_m"]["max"].as_f64().unwrap()));
    assert_quoted(&r, &quotes);
}

#[test]
fn the_vessel_doc_quotes_the_vessel_runs() {
    let text = docs(&["docs/vessel.md"]);
    let mut quotes = Vec::new();
    let s = |path: &str| json(path);
    for design in ["cylinder", "motor"] {
        let wf = s(&format!("compare_table6/{design}/lc1-3000m/summary.json"));
        let head = s(&format!("vessel_tms/{design}/lc1-3000m/seed2026-heading180/summary.json"));
        let beam = s(&format!("vessel_tms/{design}/lc1-3000m/seed2026-heading90/summary.json"));
        for v in [&wf, &head, &beam] {
            quotes.push(format!("{:.3} m", v["compensation"]["tip_heave_std_m"].as_f64().unwrap()));
            quotes.push(format!(
                "{:.2} kWh, {:.0} L/min",
                v["pump_energy_kwh"].as_f64().unwrap(),
                v["peak_flow_lpm"].as_f64().unwrap()
            ));
        }
    }
    // the operability at every heading and at each alone
    let o = s("operability_site_A_headings/operability.json");
    let pct = |v: &serde_json::Value| format!("{:.1} %", 100.0 * v.as_f64().unwrap());
    for (label, design) in [("variable motor (table 7)", "improved-motor"), ("robust cylinder", "robust-cylinder")] {
        for (case, depth) in [("lc1-3000m", "3000 m"), ("lc2-100m", "100 m")] {
            let a = o["assessments"]
                .as_array()
                .unwrap()
                .iter()
                .find(|a| a["design"] == design && a["case"] == case)
                .unwrap();
            let each: Vec<String> =
                a["by_heading"].as_array().unwrap().iter().map(|h| pct(&h["operability"])).collect();
            quotes.push(format!("| {label} | {depth} | {} | {} |", pct(&a["operability"]), each.join(" | ")));
        }
    }
    quotes.push(format!("{} runs of 1200 s", o["runs"]));
    assert_quoted(&text, &quotes);
}

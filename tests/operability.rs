//! The operability task: the scatter table and the operability recomputed from the outputs with
//! the test's own code, a stricter criterion never more operable, three shards in separate
//! processes merged byte for byte into the unsharded run's files, bad input refused, and the
//! shipped site study's optimised design against the designs it came from.

mod common;

use common::{Edit, output_files, refused, root};
use heavecomp::operability::assess::assess;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::Command;

fn small_path() -> PathBuf {
    root().join("tests/data/operability_small.toml")
}

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_heavecomp"))
}

/// Runs every shard of `count` of `study` one after the other into `parts`.
fn run_shards(study: &std::path::Path, parts: &std::path::Path, count: usize) {
    for k in 1..=count {
        let o = bin()
            .arg("run")
            .arg(study)
            .arg("--shard")
            .arg(format!("{k}/{count}"))
            .arg("--out")
            .arg(parts)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
}

#[test]
fn three_shards_in_separate_processes_merge_into_the_unsharded_files() {
    let dir = tempfile::tempdir().unwrap();
    let (whole, parts, merged) = (dir.path().join("whole"), dir.path().join("parts"), dir.path().join("merged"));
    let o = bin().arg("run").arg(small_path()).arg("--out").arg(&whole).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut children = Vec::new();
    for k in 1..=3 {
        // one shard on one thread, the others on two: the bytes do not depend on it
        let threads = if k == 1 { "1" } else { "2" };
        children.push(
            bin()
                .arg("run")
                .arg(small_path())
                .arg("--shard")
                .arg(format!("{k}/3"))
                .arg("--out")
                .arg(&parts)
                .env("RAYON_NUM_THREADS", threads)
                .spawn()
                .unwrap(),
        );
    }
    for mut c in children {
        assert!(c.wait().unwrap().success());
    }
    // a shard writes its part only
    let written: Vec<String> = output_files(&parts).into_iter().map(|(n, _)| n).collect();
    assert_eq!(written, (1..=3).map(|k| format!("part-{k}-of-3.json")).collect::<Vec<_>>());
    let part = |k: usize| parts.join(format!("part-{k}-of-3.json"));
    let o = bin().arg("merge").arg(&merged).args([part(1), part(2), part(3)]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (a, b) = (output_files(&whole), output_files(&merged));
    let names = |v: &[(String, Vec<u8>)]| v.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
    assert_eq!(names(&a), names(&b), "different files");
    assert!(a.len() > 10, "{} files", a.len());
    for ((k, x), (_, y)) in a.iter().zip(&b) {
        assert!(x == y, "{k} differs between the unsharded and the merged run");
    }
    // a missing or repeated part is refused, and nothing is written
    for (args, expect) in
        [(vec![part(1), part(2)], "shard(s) 3 of 3 missing"), (vec![part(1), part(2), part(2), part(3)], "given twice")]
    {
        let out = dir.path().join("refused");
        let o = bin().arg("merge").arg(&out).args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(expect), "{err}");
        assert!(!out.exists());
    }
    // operability and simulated runs in one study: both divided, merged into the unsharded files
    let text = std::fs::read_to_string(small_path())
        .unwrap()
        .edit("tasks = [\"operability\"]", "tasks = [\"operability\", \"simulate\"]");
    let study = dir.path().join("mixed.toml");
    std::fs::write(
        &study,
        text.edit(
            "record = \"sea_states_A_first2000h.csv\"",
            &format!("record = {:?}", root().join("tests/data/sea_states_A_first2000h.csv")),
        ),
    )
    .unwrap();
    let (mixed_whole, mixed_parts, mixed_merged) =
        (dir.path().join("mixed-whole"), dir.path().join("mixed-parts"), dir.path().join("mixed-merged"));
    let o = bin().arg("run").arg(&study).arg("--out").arg(&mixed_whole).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    run_shards(&study, &mixed_parts, 2);
    let o = bin()
        .arg("merge")
        .arg(&mixed_merged)
        .args([mixed_parts.join("part-1-of-2.json"), mixed_parts.join("part-2-of-2.json")])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (a, b) = (output_files(&mixed_whole), output_files(&mixed_merged));
    assert!(a.iter().any(|(n, _)| n == "runs.csv") && a.iter().any(|(n, _)| n == "operability.json"), "{a:?}");
    assert_eq!(a.len(), b.len());
    for ((k, x), (_, y)) in a.iter().zip(&b) {
        assert!(x == y, "{k} differs between the unsharded and the merged mixed run");
    }
    let o = bin().arg("run").arg(small_path()).arg("--shard").arg("4/3").output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    // a shard has no checkpoint to resume from
    let out = dir.path().join("resumed");
    let o = bin()
        .arg("run")
        .arg(small_path())
        .arg("--shard")
        .arg("1/3")
        .arg("--resume")
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("a shard has none"));
    assert!(!out.exists());
}

/// `merge` trusts nothing in the parts: a result of the wrong shape, a result moved to another
/// unit, an unknown format, a study text that no longer loads, and a record edited between the
/// shards and the merge are each refused naming the part file, with nothing written.
#[test]
fn merge_refuses_parts_it_cannot_trust_naming_the_part() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(small_path()).unwrap().edit("seeds = [1, 2]", "seeds = [1]");
    let study = dir.path().join("small.toml");
    std::fs::write(&study, text).unwrap();
    let record = dir.path().join("sea_states_A_first2000h.csv");
    std::fs::copy(root().join("tests/data/sea_states_A_first2000h.csv"), &record).unwrap();
    let parts = dir.path().join("parts");
    run_shards(&study, &parts, 2);
    let part = |k: usize| parts.join(format!("part-{k}-of-2.json"));
    let read =
        |k: usize| -> serde_json::Value { serde_json::from_str(&std::fs::read_to_string(part(k)).unwrap()).unwrap() };
    let merge = |second: &std::path::Path, expect: &str| {
        let out = dir.path().join("merged");
        let o = bin().arg("merge").arg(&out).arg(part(1)).arg(second).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{expect}: {err}");
        assert!(
            err.contains(&second.display().to_string()) || err.contains(&part(1).display().to_string()),
            "no part named: {err}"
        );
        assert!(err.contains(expect), "`{expect}` not in: {err}");
        assert!(!err.contains("panicked"), "{err}");
        assert!(!out.exists(), "{expect}: output written");
    };
    let forged = dir.path().join("forged.json");
    let forge = |edit: &dyn Fn(&mut serde_json::Value)| {
        let mut v = read(2);
        edit(&mut v);
        std::fs::write(&forged, serde_json::to_string(&v).unwrap()).unwrap();
    };
    // valid JSON of the wrong shape: one figure short (this panicked in the assessment)
    forge(&|v| {
        v["results"][0]["figures"].as_array_mut().unwrap().pop();
    });
    merge(&forged, "figures for 4 criteria");
    // a result moved to another unit
    forge(&|v| v["results"][1]["seed"] = 7.into());
    merge(&forged, "is not the run this shard holds there");
    // a result left out
    forge(&|v| {
        v["results"].as_array_mut().unwrap().pop();
    });
    merge(&forged, "shard 2 of 2 has");
    // an unknown format marker, and none
    forge(&|v| v["heavecomp_part"] = 99.into());
    merge(&forged, "a part of format 99");
    forge(&|v| {
        v.as_object_mut().unwrap().remove("heavecomp_part");
    });
    merge(&forged, "no `heavecomp_part` format marker");
    // both parts carry a study text that no longer loads: the error names the part
    let mut a = read(1);
    let mut b = read(2);
    for v in [&mut a, &mut b] {
        v["source"] = v["source"].as_str().unwrap().replace("seeds = [1]", "seeds = [1]\nnot_a_key = 1").into();
    }
    let (pa, pb) = (dir.path().join("a.json"), dir.path().join("b.json"));
    std::fs::write(&pa, serde_json::to_string(&a).unwrap()).unwrap();
    std::fs::write(&pb, serde_json::to_string(&b).unwrap()).unwrap();
    let o = bin().arg("merge").arg(dir.path().join("m2")).arg(&pa).arg(&pb).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains(&pa.display().to_string()) && err.contains("does not load now"), "{err}");
    // the parts as written merge; after the record is edited they do not
    let o = bin().arg("merge").arg(dir.path().join("good")).arg(part(1)).arg(part(2)).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(&record).unwrap();
    std::fs::write(&record, csv.replacen("1996-01-01T00:00Z,0.2845,4.7252", "1996-01-01T00:00Z,3.2845,4.7252", 1))
        .unwrap();
    merge(&part(2), "the record changed since the shards ran");
}

#[test]
fn the_table_and_the_operability_recomputed_from_the_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let study = heavecomp::study::load(&small_path())
        .unwrap()
        .edited(|d| {
            d["operability"].as_table_mut().unwrap().insert("answer".into(), true.into());
        })
        .unwrap();
    heavecomp::tasks::run_all(&study, dir.path(), &Default::default()).unwrap();
    // the cell counts, by the test's own binning of the record
    let hs_edges = [0.0, 1.0, 2.0, 3.0, 4.0, 6.0];
    let tz_edges = [2.0, 4.0, 6.0, 8.0, 10.0, 14.0];
    let bin = |e: &[f64], v: f64| (0..e.len() - 1).find(|&k| e[k] <= v && v < e[k + 1]);
    let mut counts: BTreeMap<(usize, usize), u64> = BTreeMap::new();
    let mut r = csv::Reader::from_path(root().join("tests/data/sea_states_A_first2000h.csv")).unwrap();
    let mut outside = 0;
    for rec in r.records() {
        let rec = rec.unwrap();
        let (h, t): (f64, f64) = (rec[1].parse().unwrap(), rec[2].parse().unwrap());
        match (bin(&hs_edges, h), bin(&tz_edges, t)) {
            (Some(i), Some(j)) => *counts.entry((i, j)).or_default() += 1,
            _ => outside += 1,
        }
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("operability.json")).unwrap()).unwrap();
    let table = &json["table"];
    assert_eq!(table["outside"], outside);
    assert_eq!(table["occupied_cells"], counts.len());
    for (&(i, j), &n) in &counts {
        assert_eq!(table["counts"][i][j], n, "cell ({i}, {j})");
    }
    let total: u64 = counts.values().sum();
    assert_eq!(table["hours"], total);
    // operability: the hours of the passing cells (the cells file) over all the hours
    let mut passed: BTreeMap<(String, String), u64> = BTreeMap::new();
    let mut r = csv::Reader::from_path(dir.path().join("operability_cells.csv")).unwrap();
    let head = r.headers().unwrap().clone();
    let col = |n: &str| head.iter().position(|h| h == n).unwrap();
    let (cd, cc, ch, cp, cu) = (col("design"), col("case"), col("hours"), col("pass"), col("utilisation"));
    let mut cells = 0;
    for rec in r.records() {
        let rec = rec.unwrap();
        cells += 1;
        let e = passed.entry((rec[cd].to_string(), rec[cc].to_string())).or_default();
        let pass = &rec[cp] == "true";
        // a cell passes exactly when its limiting utilisation is at most 1
        let u: f64 = rec[cu].parse().unwrap_or(f64::INFINITY);
        assert_eq!(pass, u <= 1.0, "{rec:?}");
        if pass {
            *e += rec[ch].parse::<u64>().unwrap();
        }
    }
    assert_eq!(cells, 2 * counts.len());
    let mut ops = Vec::new();
    for a in json["assessments"].as_array().unwrap() {
        let key = (a["design"].as_str().unwrap().to_string(), a["case"].as_str().unwrap().to_string());
        let expect = passed[&key] as f64 / total as f64;
        let got = a["operability"].as_f64().unwrap();
        assert!((got - expect).abs() < 1e-15, "{key:?}: {got} against {expect}");
        ops.push(got);
    }
    // the criteria split the table: neither design passes everything nor nothing
    assert!(ops.iter().all(|&o| o > 0.0 && o < 1.0), "{ops:?}");
    // the answer at the top of the report: the kind of the more operable design, both
    // operabilities as the assessments give them, and what would change it
    let report = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    let answer = report.split("## The answer\n\n").nth(1).and_then(|t| t.split("\n\n").next()).expect("an answer");
    let by: BTreeMap<String, f64> = json["assessments"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| (a["design"].as_str().unwrap().to_string(), a["operability"].as_f64().unwrap()))
        .collect();
    let (win, lose) = if by["motor"] >= by["cylinder"] { ("motor", "cylinder") } else { ("cylinder", "motor") };
    let kind = if win == "motor" { "Rotational" } else { "Translational" };
    assert!(answer.starts_with(&format!("**{kind}: `{win}`.**")), "{answer}");
    for d in [win, lose] {
        assert!(answer.contains(&format!("{:.1} %", 100.0 * by[d])), "{d}: {answer}");
    }
    assert!(answer.contains("What would change it:") && answer.contains("Why:"), "{answer}");
}

#[test]
fn a_stricter_criterion_never_raises_operability() {
    let study = heavecomp::study::load(&small_path()).unwrap();
    let results = heavecomp::tasks::operability::run_units(&study, None, false).unwrap();
    let def = study.operability.as_ref().unwrap();
    let base = assess(def, &results);
    let mut strictly_lower = 0;
    for (k, factor) in [(0usize, 0.5), (1, 0.5), (3, 0.9)] {
        // the same runs judged against a tighter limit of criterion k
        let mut d = def.clone();
        d.criteria[k].limit *= factor;
        let tight = assess(&d, &results);
        for (a, b) in base.iter().zip(&tight) {
            assert!(b.operability <= a.operability, "{} {}: {} > {}", a.design, a.case, b.operability, a.operability);
            strictly_lower += usize::from(b.operability < a.operability);
            for (x, y) in a.by_criterion.iter().zip(&b.by_criterion) {
                assert!(y.operability <= x.operability);
            }
        }
    }
    assert!(strictly_lower > 0, "no tighter limit changed anything: the test cannot fail");
    // and the windows: a workable spell of 24 h is rarer than one of 6 h
    for a in &base {
        assert_eq!(a.windows.len(), 2);
        assert!(a.windows[1].fraction_in_windows <= a.windows[0].fraction_in_windows);
        assert!(a.windows[0].fraction_in_windows <= a.operability + 1e-12);
    }
}

#[test]
fn bad_operability_input_is_refused_with_its_key_or_file_and_line() {
    let text = std::fs::read_to_string(small_path()).unwrap();
    let record = root().join("tests/data/sea_states_A_first2000h.csv");
    let text = text.edit("record = \"sea_states_A_first2000h.csv\"", &format!("record = {record:?}"));
    refused(
        "edges_not_increasing",
        &text.edit("hs_edges_m = [0.0, 1.0, 2.0, 3.0, 4.0, 6.0]", "hs_edges_m = [0.0, 1.0, 3.0, 2.0, 6.0]"),
        &["operability.hs_edges_m", "edges must increase"],
    );
    let dir = tempfile::tempdir().unwrap();
    let csv = |name: &str, body: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, body).unwrap();
        text.edit(&format!("record = {record:?}"), &format!("record = {p:?}"))
    };
    refused(
        "no_period_column",
        &csv("no_period.csv", "time_utc,hs_m\n1996-01-01T00:00Z,1.0\n"),
        &["operability.record", "no_period.csv:1", "needs the columns `hs_m` and `tz_s` or `tp_s`"],
    );
    refused(
        "nan_hs",
        &csv("nan.csv", "time_utc,hs_m,tz_s\n1996-01-01T00:00Z,1.0,5.0\n1996-01-01T01:00Z,NaN,5.0\n"),
        &["nan.csv:3", "`hs_m` = NaN"],
    );
    refused(
        "negative_hs",
        &csv("neg.csv", "time_utc,hs_m,tz_s\n1996-01-01T00:00Z,-0.5,5.0\n"),
        &["neg.csv:2", "`hs_m` = -0.5"],
    );
    refused(
        "column_twice",
        &csv("twice.csv", "time_utc,hs_m,tz_s,hs_m\n1996-01-01T00:00Z,1.0,5.0,2.0\n"),
        &["twice.csv:1", "the column `hs_m` is named twice"],
    );
    // hours outside the bins are not counted, and the study is told how many
    let outside = csv(
        "outside.csv",
        "time_utc,hs_m,tz_s\n1996-01-01T00:00Z,1.5,5.0\n1996-01-01T01:00Z,7.5,5.0\n1996-01-01T02:00Z,1.5,15.0\n",
    );
    let s = heavecomp::study::parse(&small_path(), &outside).unwrap();
    let w = s.warning_lines();
    assert!(w.iter().any(|l| l.starts_with("operability.record: 2 of the 3 hours")), "{w:?}");
    refused(
        "summary_without_metric",
        &text.edit_once("kind = \"load-motion-max\"", "kind = \"summary\""),
        &["operability.criterion[0].metric", "operability.criterion[0].bound"],
    );
    refused("slack_limit", &text.edit("limit = 0.1", "limit = 1.5"), &["operability.criterion[2].limit"]);
    refused(
        "wave_band_without_cutoff",
        &text.edit_once("kind = \"load-motion-max\"", "kind = \"load-motion-wave-band\""),
        &["operability.criterion[0].cutoff_hz", "missing value"],
    );
    refused(
        "cutoff_above_the_rows",
        &text.edit_once("kind = \"load-motion-max\"", "kind = \"load-motion-wave-band\"\ncutoff_hz = 3.0"),
        &["operability.criterion[0].cutoff_hz", "Nyquist"],
    );
    // a summary metric that no summary holds
    refused(
        "summary_metric_typo",
        &text.edit_once(
            "kind = \"load-motion-max\"",
            "kind = \"summary\"\nmetric = \"min_presure_bar\"\nbound = \"min\"",
        ),
        &[
            "operability.criterion[0].metric",
            "`min_presure_bar` is not a number of the summary.json",
            "every cell would fail",
        ],
    );
    // a corner whose filter needs longer runs than the study's: every cell would fail
    refused(
        "wave_band_longer_than_the_runs",
        &text.edit_once("kind = \"load-motion-max\"", "kind = \"load-motion-wave-band\"\ncutoff_hz = 0.02"),
        &["operability.criterion[0].cutoff_hz", "needs runs of at least 151 s", "every cell would fail"],
    );
    refused(
        "cutoff_on_another_kind",
        &text.edit_once("kind = \"load-motion-max\"", "kind = \"load-motion-max\"\ncutoff_hz = 0.02"),
        &[
            "operability.criterion[0].cutoff_hz",
            "acts only when `kind` is `load-motion-wave-band`, and `kind` is `load-motion-max`",
        ],
    );
    refused(
        "supply_pressure_on_ideal",
        &text.edit("kind = \"peak-pressure\"", "kind = \"supply-pressure\""),
        &["operability.criterion[3].kind", "ideal supply"],
    );
    refused(
        "unknown_design",
        &text.edit("seeds = [1, 2]", "seeds = [1, 2]\ndesigns = [\"motor\", \"winch\"]"),
        &["operability.designs[1]", "no design named `winch`"],
    );
    let (a, b) = (text.find("[[operability.criterion]]").unwrap(), text.find("[cable]").unwrap());
    refused("no_criterion", &format!("{}{}", &text[..a], &text[b..]), &["operability.criterion", "give at least one"]);
    refused(
        "both_tables",
        &text.edit("seeds = [1, 2]", "seeds = [1, 2]\noccurrences = [[1.0]]"),
        &["operability.occurrences", "contradicts `record`, which is given too"],
    );
    refused(
        "regular_sea",
        &text.edit(
            "kind = \"jonswap\"\nhs_m = 1.5\ntp_s = 8.0\ngamma = 3.3\ncomponents = 38",
            "kind = \"regular\"\namplitude_m = 1.0\nperiod_s = 8.0",
        ),
        &["needs a spectral `[sea]`"],
    );
    // an inline table of the wrong shape, and one with a fraction of an hour
    let inline = text
        .edit(&format!("record = {record:?}"), "occurrences = [[10.0, 20.0, 0.0, 0.0, 0.0], [5.0, 5.0, 1.0, 0.0, 0.0]]")
        .edit("window_hours = [6.0, 24.0]\n", "");
    refused("inline_shape", &inline, &["operability.occurrences", "2 rows for 5 H_s bins"]);
    let inline = inline.edit(
        "[5.0, 5.0, 1.0, 0.0, 0.0]]",
        "[5.0, 5.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 0.5]]",
    );
    refused("inline_fraction", &inline, &["operability.occurrences[4][4]", "whole numbers"]);
    refused(
        "operation_case",
        &text.edit(
            "name = \"lc2-100m\"\ndepth_m = 100.0\n[case.load]\nmass_t = 30.0\n",
            "name = \"lc2-100m\"\ndepth_m = 100.0\n[case.load]\nmass_t = 30.0\n[case.operation]\ntarget_length_m = 110.0\nstart_s = 0.0\n",
        ),
        &["operability.cases", "case `lc2-100m` lowers or hoists"],
    );
}

#[test]
fn the_shipped_site_study_and_its_optimised_design() {
    let study = common::shipped("operability_site_A.toml");
    let def = study.operability.as_ref().unwrap();
    assert_eq!(def.table.total(), 82_805);
    assert_eq!(def.table.outside, 0);
    assert_eq!(def.cells.len(), 63);
    assert_eq!(def.designs.len(), 5);
    // T_p = T_z / 0.7774 for γ 3.3 (DNV-RP-C205's fit: 0.7777)
    assert!((def.tz_over_tp - 0.7774).abs() < 1e-4, "{}", def.tz_over_tp);
    // the committed report: the optimised cylinder is at least as operable as the table 6
    // cylinder it came from on each case, or the report says which criterion it trades
    let out = root().join("reports/operability_site_A");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("operability.json")).unwrap()).unwrap();
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    let op = |d: &str, c: &str| {
        json["assessments"].as_array().unwrap().iter().find(|a| a["design"] == d && a["case"] == c).unwrap()["operability"]
            .as_f64()
            .unwrap()
    };
    for c in &def.cases {
        let (robust, start) = (op("robust-cylinder", c), op("cylinder", c));
        assert!(
            robust >= start || report.contains(&format!("On {c}, cylinder is more operable than robust-cylinder")),
            "{c}: {robust} < {start} without the trade in the report"
        );
    }
}

#[test]
fn the_slurm_script_submits_an_array_and_a_dependent_merge_and_runs_both_roles() {
    let dir = tempfile::tempdir().unwrap();
    let script = root().join("scripts/slurm/run-sharded.sbatch");
    let out = dir.path().join("out");
    // a stand-in `sbatch` that logs its arguments and answers with a job id
    let fake = dir.path().join("bin");
    std::fs::create_dir_all(&fake).unwrap();
    let log = dir.path().join("sbatch.log");
    std::fs::write(fake.join("sbatch"), format!("#!/bin/sh\necho \"$@\" >> {log:?}\necho 4242\n")).unwrap();
    Command::new("chmod").arg("+x").arg(fake.join("sbatch")).status().unwrap();
    let path = format!("{}:{}", fake.display(), std::env::var("PATH").unwrap_or_default());
    let o = Command::new("bash")
        .arg(&script)
        .args(["submit"])
        .arg(small_path())
        .arg(&out)
        .arg("3")
        .env("PATH", &path)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let calls = std::fs::read_to_string(&log).unwrap();
    let lines: Vec<&str> = calls.lines().collect();
    assert_eq!(lines.len(), 2, "{calls}");
    assert!(lines[0].contains("--array=1-3") && lines[0].contains(" shard "), "{}", lines[0]);
    assert!(lines[1].contains("--dependency=afterok:4242") && lines[1].contains(" merge "), "{}", lines[1]);
    // a failed or cancelled shard cancels the merge; the merge logs under its own name
    assert!(lines[1].contains("--kill-on-invalid-dep=yes"), "{}", lines[1]);
    assert!(lines[1].contains("--output=heavecomp-merge-%j.out"), "{}", lines[1]);
    // options after `--` go to both sbatch calls
    let o = Command::new("bash")
        .arg(&script)
        .args(["submit"])
        .arg(small_path())
        .arg(&out)
        .args(["2", "--", "--partition=short", "--cpus-per-task=1"])
        .env("PATH", &path)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let calls = std::fs::read_to_string(&log).unwrap();
    let passed: Vec<&str> = calls.lines().skip(2).collect();
    assert_eq!(passed.len(), 2, "{calls}");
    for l in &passed {
        assert!(l.contains("--partition=short --cpus-per-task=1"), "options not passed: {l}");
    }
    // the roles Slurm runs: each task from its array index alone, then the merge
    let role = |mode: &str, task: Option<usize>| {
        let mut c = Command::new("bash");
        c.arg(&script).arg(mode).arg(small_path()).arg(&out).arg("3");
        c.env("HEAVECOMP", env!("CARGO_BIN_EXE_heavecomp")).env_remove("SLURM_ARRAY_TASK_ID");
        if let Some(k) = task {
            c.env("SLURM_ARRAY_TASK_ID", k.to_string());
        }
        c.output().unwrap()
    };
    for k in 1..=3 {
        let o = role("shard", Some(k));
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let o = role("merge", None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("operability.json").exists() && out.join("report.md").exists());
    // outside an array, shard mode says so
    let o = role("shard", None);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("SLURM_ARRAY_TASK_ID"));
}

/// The small study on the default vessel (its crane base as in studies/vessel_tms.toml), each
/// cell at the headings `headings` (a TOML list), or at the vessel's `heading` alone.
fn small_on_vessel(heading: f64, headings: Option<&str>) -> heavecomp::study::Study {
    let mut text = std::fs::read_to_string(small_path()).unwrap().edit(
        "[cable]",
        &format!(
            "[vessel]\nkind = \"rao-table\"\nfile = \"../../studies/data/vessel/box100_rao.csv\"\nwave_heading_deg = {heading}\ncrane_base_m = [-30.0, -8.0, 6.0]\n\n[cable]"
        ),
    );
    if let Some(h) = headings {
        text = text.edit("window_hours = [6.0, 24.0]", &format!("window_hours = [6.0, 24.0]\nwave_headings_deg = {h}"));
    }
    heavecomp::study::parse(&small_path(), &text).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_cell_at_several_headings_is_judged_at_each_and_by_the_rule() {
    let headings = [180.0, 135.0, 90.0];
    let study = small_on_vessel(180.0, Some("[180.0, 135.0, 90.0]"));
    let def = study.operability.as_ref().unwrap();
    assert_eq!(heavecomp::operability::assess::units(def).len(), 2 * 17 * 3 * 2);
    let results = heavecomp::tasks::operability::run_units(&study, None, false).unwrap();
    let every = assess(def, &results);
    let mut d = def.clone();
    d.spec.heading_rule = heavecomp::study::schema::HeadingRule::Best;
    let best = assess(&d, &results);
    // each heading's runs are the runs of the study at that heading alone, bit for bit, and its
    // operability is that study's
    for (h, &deg) in headings.iter().enumerate() {
        let alone = small_on_vessel(deg, None);
        let alone_results = heavecomp::tasks::operability::run_units(&alone, None, false).unwrap();
        let mine: Vec<_> = results.iter().filter(|r| r.heading_deg == Some(deg)).collect();
        assert_eq!(mine.len(), alone_results.len());
        for (a, b) in mine.iter().zip(&alone_results) {
            assert_eq!(
                (a.design.as_str(), a.hs_bin, a.period_bin, a.seed),
                (b.design.as_str(), b.hs_bin, b.period_bin, b.seed)
            );
            assert_eq!(a.figures, b.figures, "heading {deg}: run {} differs from the study at {deg}° alone", a.index);
        }
        let alone_def = alone.operability.as_ref().unwrap();
        for (a, b) in every.iter().zip(assess(alone_def, &alone_results)) {
            assert_eq!(a.by_heading[h].heading_deg, deg);
            assert_eq!(a.by_heading[h].operability, b.operability, "{} at {deg}°", a.design);
        }
    }
    let mut differ = false;
    for (e, b) in every.iter().zip(&best) {
        let ops: Vec<f64> = e.by_heading.iter().map(|h| h.operability).collect();
        let (lo, hi) = (ops.iter().cloned().fold(1.0, f64::min), ops.iter().cloned().fold(0.0, f64::max));
        differ |= hi > lo;
        println!("{} {}: every {:.4}, best {:.4}, by heading {ops:?}", e.design, e.case, e.operability, b.operability);
        // every heading: no better than the worst heading alone; best: no worse than the best
        assert!(
            e.operability <= lo + 1e-15 && b.operability >= hi - 1e-15,
            "{}: {} {} {ops:?}",
            e.design,
            e.operability,
            b.operability
        );
        for (ce, cb) in e.cells.iter().zip(&b.cells) {
            assert_eq!(ce.pass, ce.pass_by_heading.iter().all(|&p| p));
            assert_eq!(cb.pass, cb.pass_by_heading.iter().any(|&p| p));
            assert!(headings.contains(&ce.heading_deg.unwrap()));
        }
    }
    assert!(differ, "the headings give the same operability: the test cannot tell them apart");
}

#[test]
fn bad_headings_are_refused_with_their_key() {
    let abs = |p: &str| format!("{:?}", root().join(p).to_str().unwrap());
    let text = std::fs::read_to_string(small_path())
        .unwrap()
        .edit("\"sea_states_A_first2000h.csv\"", &abs("tests/data/sea_states_A_first2000h.csv"));
    let vessel = text.edit(
        "[cable]",
        &format!(
            "[vessel]\nkind = \"rao-table\"\nfile = {}\ncrane_base_m = [-30.0, -8.0, 6.0]\n\n[cable]",
            abs("studies/data/vessel/box100_rao.csv")
        ),
    );
    let with =
        |t: &str, keys: &str| t.edit("window_hours = [6.0, 24.0]", &format!("window_hours = [6.0, 24.0]\n{keys}"));
    refused(
        "no_vessel",
        &with(&text, "wave_headings_deg = [180.0, 90.0]"),
        &["operability.wave_headings_deg", "needs a `[vessel]` with RAOs"],
    );
    refused("empty", &with(&vessel, "wave_headings_deg = []"), &["operability.wave_headings_deg", "is empty"]);
    refused(
        "twice",
        &with(&vessel, "wave_headings_deg = [180.0, 90.0, 180.0]"),
        &["operability.wave_headings_deg[2]", "given twice"],
    );
    refused("beyond", &with(&vessel, "wave_headings_deg = [180.0, 400.0]"), &["operability.wave_headings_deg", "400"]);
    refused(
        "rule_alone",
        &with(&vessel, "heading_rule = \"best\""),
        &["operability.heading_rule", "acts only when `wave_headings_deg` is set, and `wave_headings_deg` is unset"],
    );
    refused(
        "rule_unknown",
        &with(&vessel, "wave_headings_deg = [180.0]\nheading_rule = \"worst\""),
        &["operability.heading_rule", "every", "best"],
    );
}

#[test]
fn a_study_at_several_headings_shards_and_merges_into_the_unsharded_files() {
    let dir = tempfile::tempdir().unwrap();
    let abs = |p: &str| format!("{:?}", root().join(p).to_str().unwrap());
    let text = std::fs::read_to_string(small_path())
        .unwrap()
        .edit("\"sea_states_A_first2000h.csv\"", &abs("tests/data/sea_states_A_first2000h.csv"))
        .edit(
            "[cable]",
            &format!(
                "[vessel]\nkind = \"rao-table\"\nfile = {}\ncrane_base_m = [-30.0, -8.0, 6.0]\n\n[cable]",
                abs("studies/data/vessel/box100_rao.csv")
            ),
        )
        .edit(
            "window_hours = [6.0, 24.0]",
            "window_hours = [6.0, 24.0]\nwave_headings_deg = [180.0, 90.0]\nheading_rule = \"best\"",
        );
    let study = dir.path().join("headings.toml");
    std::fs::write(&study, text).unwrap();
    let (whole, parts, merged) = (dir.path().join("whole"), dir.path().join("parts"), dir.path().join("merged"));
    let o = bin().arg("run").arg(&study).arg("--out").arg(&whole).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    run_shards(&study, &parts, 2);
    let o = bin()
        .arg("merge")
        .arg(&merged)
        .args([parts.join("part-1-of-2.json"), parts.join("part-2-of-2.json")])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (a, b) = (output_files(&whole), output_files(&merged));
    assert_eq!(a.len(), b.len());
    for ((k, x), (_, y)) in a.iter().zip(&b) {
        assert!(x == y, "{k} differs between the unsharded and the merged run");
    }
    let runs = String::from_utf8(a.iter().find(|(n, _)| n == "operability_runs.csv").unwrap().1.clone()).unwrap();
    assert!(runs.lines().next().unwrap().contains(",heading_deg,seed,"), "{}", runs.lines().next().unwrap());
    let json: serde_json::Value =
        serde_json::from_slice(&a.iter().find(|(n, _)| n == "operability.json").unwrap().1).unwrap();
    assert_eq!(json["heading_rule"], "best");
    assert_eq!(json["assessments"][0]["by_heading"].as_array().unwrap().len(), 2);
}

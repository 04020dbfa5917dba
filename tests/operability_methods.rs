//! The `frequency-domain` and `hybrid` operability methods: the sensors' noise through the
//! linearised loop against runs with one noise source each; site A cell by cell against the
//! time domain (the committed reports/operability_site_A_time_domain/, which is
//! studies/operability_site_A_time_domain.toml's) and the hybrid's verdicts against it; the
//! same bytes on any number of threads and in shards; bad input refused.

mod common;

use common::{Edit, output_files, refused, root};
use heavecomp::analysis::spectral::Source;
use heavecomp::operability::criteria::utilisation;
use heavecomp::operability::hybrid::{needs_time_domain, screen};
use heavecomp::operability::spectral::SpectralModel;
use heavecomp::study::model::CellSea;
use std::collections::BTreeMap;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_heavecomp"))
}

fn site_study() -> heavecomp::study::Study {
    common::shipped("operability_site_A_time_domain.toml")
}

/// A cell of a design on a case: (design, case, H_s bin, period bin).
type CellKey = (String, String, usize, usize);

/// The committed time-domain reference's cells: their hours, pass, worst figure of each
/// criterion.
fn reference_cells() -> BTreeMap<CellKey, (u64, bool, Vec<Option<f64>>)> {
    let path = root().join("reports/operability_site_A_time_domain/operability_cells.csv");
    let mut r = csv::Reader::from_path(&path).unwrap();
    let head: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let at = |name: &str| head.iter().position(|h| h == name).unwrap();
    let worst: Vec<usize> = (0..head.len()).filter(|&i| head[i].starts_with("worst ")).collect();
    let s = site_study();
    let def = s.operability.as_ref().unwrap();
    let bins = &def.table.bins;
    let mut out = BTreeMap::new();
    for rec in r.records() {
        let rec = rec.unwrap();
        let f = |i: usize| rec[i].parse::<f64>().unwrap();
        let (hs, per) = (f(at("hs_lo_m")), f(at("tz_lo_s")));
        let i = bins.hs_edges_m.iter().position(|e| *e == hs).unwrap();
        let j = bins.period_edges_s.iter().position(|e| *e == per).unwrap();
        out.insert(
            (rec[at("design")].to_string(), rec[at("case")].to_string(), i, j),
            (
                rec[at("hours")].parse().unwrap(),
                &rec[at("pass")] == "true",
                worst.iter().map(|&k| rec[k].parse().ok()).collect(),
            ),
        );
    }
    out
}

#[test]
fn each_noise_source_through_the_loop_matches_runs_with_that_source_alone() {
    // the tuned table 6 motor at 3000 m in head seas at H_s 0.25 m and T_p 3.2 s, where the crane
    // tip barely moves: each sensor's noise alone, two runs of 3600 s, against the frequency
    // domain's σ of that source (measured: MRU accelerometer 10.4 mm against 9.7 and 10.3, roll
    // and pitch 12.3 mm against 11.6 and 12.7 and 72 N against 73 and 72, load cell 15.7 mm
    // against 13.1 and 14.6 and 107 N against 97 and 99: a slow noise's σ over an hour varies
    // by ±10 % from run to run)
    let text = std::fs::read_to_string(root().join("studies/operability_site_A_time_domain.toml")).unwrap();
    let s0 = site_study();
    let def = s0.operability.clone().unwrap();
    let m = SpectralModel::new(&s0, &def, "tuned-motor", "lc1-3000m").unwrap();
    let cell = CellSea { cell: (0, 0), hours: 0, hs_m: 0.25, period_s: 3.2, tp_s: 3.2 };
    let sc = m.cell(&s0, &def, &cell, None).unwrap();
    let quiet = |keep: &str| {
        ["mru_accel_noise_ug_per_sqrt_hz", "mru_angle_noise_deg", "load_cell_noise_kn"]
            .iter()
            .filter(|k| **k != keep)
            .map(|k| format!("{k} = 0.0"))
            .chain([
                "mru_accel_bias_ug = 0.0".into(),
                "encoder_resolution_mm = 0.0".into(),
                "encoder_counts_per_rev = 0.0".into(),
            ])
            .collect::<Vec<_>>()
            .join("\n")
    };
    for (k, keep) in [(1, "mru_accel_noise_ug_per_sqrt_hz"), (2, "mru_angle_noise_deg"), (3, "load_cell_noise_kn")] {
        assert_eq!(Source::ALL[k], [Source::Sea, Source::MruAccelerometer, Source::MruAngles, Source::LoadCell][k]);
        let edited = text.edit("preset = \"typical\"", &format!("preset = \"typical\"\n{}", quiet(keep)));
        let mut s =
            heavecomp::study::parse(&root().join("studies/operability_site_A_time_domain.toml"), &edited).unwrap();
        if let Some(sea) = &mut s.sea {
            sea.hs_m = Some(0.25);
            sea.tp_s = Some(3.2);
        }
        let mut sd = [0.0; 2];
        for seed in [1u64, 2] {
            s.simulation.duration_s = 3660.0;
            s.simulation.output_interval_s = 0.05;
            s.simulation.seed = seed;
            let r = common::run_design(&s, "tuned-motor", "lc1-3000m");
            let (t, l, ten) = (r.column("time_s"), r.column("load_error_m"), r.column("cable_tension_kn"));
            let k0 = t.iter().position(|&x| x >= 60.0).unwrap();
            let sigma = |x: &[f64]| {
                let x = &x[k0..];
                let m = x.iter().sum::<f64>() / x.len() as f64;
                (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / x.len() as f64).sqrt()
            };
            sd[0] += 0.5 * sigma(&l);
            sd[1] += 0.5 * sigma(&ten) * 1e3;
        }
        let (fd_load, fd_tension) = (sc.budget[0][k], sc.budget[2][k]);
        println!(
            "{keep}: load σ {fd_load:.5} against {:.5} m, tension σ {fd_tension:.0} against {:.0} N",
            sd[0], sd[1]
        );
        assert!((fd_load / sd[0] - 1.0).abs() < 0.2, "{keep}: load σ {fd_load} against {}", sd[0]);
        if k > 1 {
            assert!((fd_tension / sd[1] - 1.0).abs() < 0.2, "{keep}: tension σ {fd_tension} against {}", sd[1]);
        }
    }
}

#[test]
fn site_a_in_the_frequency_domain_against_the_time_domain() {
    let s = site_study();
    let def = s.operability.clone().unwrap();
    let reference = reference_cells();
    let screened = screen(&s, &def);
    // hours: all, frequency domain passes, time domain passes, they agree, they disagree where
    // the frequency domain does not call the cell unsure
    let mut by_design: BTreeMap<(String, String), [u64; 5]> = BTreeMap::new();
    // per criterion, the ratio of the spectral utilisation to the time domain's on the cells of
    // the well-posed designs where the linearisation holds and the time domain's is 0.5 … 2
    let mut ratios: Vec<Vec<f64>> = vec![Vec::new(); def.criteria.len()];
    let well_posed = ["tuned-cylinder", "tuned-motor", "robust-cylinder"];
    let mut by_authority = 0;
    for sd in &screened {
        let cells = sd.cells.as_ref().unwrap();
        for (k, cs) in def.cells.iter().enumerate() {
            let sc = &cells[k][0];
            let (hours, td_pass, worst) = &reference[&(sd.design.clone(), sd.case.clone(), cs.cell.0, cs.cell.1)];
            let u: Vec<f64> = def.criteria.iter().zip(&sc.figures).map(|(c, f)| utilisation(c, *f)).collect();
            let fd_pass = sc.stable && u.iter().all(|x| *x <= 1.0);
            let e = by_design.entry((sd.design.clone(), sd.case.clone())).or_default();
            e[0] += hours;
            e[1] += if fd_pass { *hours } else { 0 };
            e[2] += if *td_pass { *hours } else { 0 };
            e[3] += if fd_pass == *td_pass { *hours } else { 0 };
            // the authority rule: outside the validity only where the actuator runs out of
            // authority, and failing on the motion beyond the band, a cell is decided failed
            if !sc.outside.is_empty() && needs_time_domain(&def, sc).is_none() {
                assert!(sc.only_authority && !fd_pass);
                assert!(
                    !td_pass,
                    "{} on {} at {:?}: decided failed, passes in the time domain",
                    sd.design, sd.case, cs.cell
                );
                by_authority += 1;
            }
            let sure = cells[k].iter().all(|h| needs_time_domain(&def, h).is_none());
            e[4] += if fd_pass != *td_pass && sure { *hours } else { 0 };
            if well_posed.contains(&sd.design.as_str()) && sc.outside.is_empty() {
                for (j, c) in def.criteria.iter().enumerate() {
                    let ut = utilisation(c, worst[j]);
                    if (0.5..=2.0).contains(&ut) && u[j].is_finite() {
                        ratios[j].push(u[j] / ut);
                    }
                }
            }
        }
    }
    // measured: 41 cells (the tuned cylinder 19, the robust cylinder 15, the tuned motor 7)
    println!("{by_authority} cells decided failed by the authority rule");
    assert!(by_authority >= 30, "{by_authority} cells by the authority rule");
    let unsure: BTreeMap<(String, String), f64> = screened
        .iter()
        .zip(heavecomp::operability::hybrid::unsure_fraction(&def, &screened))
        .map(|(sd, f)| ((sd.design.clone(), sd.case.clone()), 100.0 * f))
        .collect();
    for ((d, c), [h, fd, td, agree, wrong_sure]) in &by_design {
        let (fd, td, agree) =
            (100.0 * *fd as f64 / *h as f64, 100.0 * *td as f64 / *h as f64, 100.0 * *agree as f64 / *h as f64);
        let (doubt, wrong_sure) = (unsure[&(d.clone(), c.clone())], 100.0 * *wrong_sure as f64 / *h as f64);
        println!(
            "{d} / {c}: frequency domain {fd:.1} %, time domain {td:.1} %, verdicts agree on {agree:.1} % of the hours, {doubt:.1} % of the hours unsure, {wrong_sure:.2} % wrong outside them"
        );
        // what the frequency domain alone reports as unsure (the hours in the cells the hybrid
        // would run in the time domain) covers its errors: measured, the well-posed designs
        // 0.4–3.7 % unsure and 0.0–0.5 point off; the cylinder with the report's gains 100 %
        // unsure on load case 1, where it says 100 % and the time domain 0 %; the hours it gets
        // wrong outside them are the hybrid's residue (below)
        assert!(
            wrong_sure <= 0.05,
            "{d} on {c}: {wrong_sure:.3} % of the hours wrong where the frequency domain is sure"
        );
        assert!(
            100.0 - agree <= doubt + 1e-9,
            "{d} on {c}: {:.2} % of the hours wrong, {doubt:.2} % unsure",
            100.0 - agree
        );
        if well_posed.contains(&d.as_str()) {
            // measured: 97.0/96.9, 99.7/99.3, 99.2/99.2, 99.7/99.6, 99.3/99.2, 99.8/99.3 %
            assert!((fd - td).abs() <= 2.0, "{d} on {c}: {fd:.2} against {td:.2} %");
            assert!((fd - td).abs() <= 0.6, "{d} on {c}: {fd:.2} against {td:.2} % (measured within 0.5)");
            assert!(agree >= 99.4, "{d} on {c}: verdicts agree on {agree:.2} % of the hours");
        }
    }
    let quantile = |v: &mut Vec<f64>, p: f64| {
        v.sort_by(f64::total_cmp);
        v[((p * v.len() as f64) as usize).min(v.len() - 1)]
    };
    for (j, c) in def.criteria.iter().enumerate() {
        if ratios[j].is_empty() {
            continue;
        }
        let (med, p90, n) = (quantile(&mut ratios[j], 0.5), quantile(&mut ratios[j], 0.9), ratios[j].len());
        println!(
            "{}: {n} cells near the limit, spectral/time-domain utilisation median {med:.3}, 90th percentile {p90:.3}",
            c.label()
        );
    }
    // the 2σ figure and the pressures' bounds hold within a few per cent (measured: significant
    // load heave median 0.96, 90th percentile 1.01; peak pressure 1.00 and 1.01)
    for (j, lo, hi) in [(0usize, 0.9, 1.05), (4, 0.97, 1.03)] {
        let (med, p90) = (quantile(&mut ratios[j], 0.5), quantile(&mut ratios[j], 0.9));
        assert!((lo..hi).contains(&med) && p90 < hi + 0.02, "{}: median {med}, P90 {p90}", def.criteria[j].label());
    }
    // what the frequency domain cannot judge it says: the designs with the report's gains are
    // outside the linearisation's validity in most cells (the cylinder and the table 7 cylinder
    // grow from rest at 100 m, the motors' loops are barely damped at the valve's centre, where
    // they burst), so the hybrid runs them in the time domain
    for sd in
        screened.iter().filter(|sd| ["motor", "improved-motor", "improved-cylinder"].contains(&sd.design.as_str()))
    {
        let cells = sd.cells.as_ref().unwrap();
        let routed = cells.iter().filter(|h| needs_time_domain(&def, &h[0]).is_some()).count();
        assert!(
            routed * 10 >= cells.len() * 9,
            "{} on {}: {routed} of {} cells to the time domain",
            sd.design,
            sd.case,
            cells.len()
        );
    }
}

#[test]
fn the_hybrid_gives_the_time_domain_verdicts() {
    // the committed reports of the hybrid study and of the same study in the time domain
    let read = |name: &str| -> serde_json::Value {
        serde_json::from_slice(&std::fs::read(root().join("reports").join(name).join("operability.json")).unwrap())
            .unwrap()
    };
    let (hybrid, time) = (read("operability_site_A_hybrid"), read("operability_site_A_time_domain"));
    let (h, t) = (hybrid["assessments"].as_array().unwrap(), time["assessments"].as_array().unwrap());
    assert_eq!(h.len(), t.len());
    let mut spectral_cells = 0;
    let mut all_cells = 0;
    for (a, b) in h.iter().zip(t) {
        assert_eq!((&a["design"], &a["case"]), (&b["design"], &b["case"]));
        let (x, y) = (a["operability"].as_f64().unwrap(), b["operability"].as_f64().unwrap());
        println!(
            "{} / {}: hybrid {:.2} %, time domain {:.2} %, {}",
            a["design"],
            a["case"],
            100.0 * x,
            100.0 * y,
            a["cells_by_method"]
        );
        assert!((x - y).abs() <= 0.003, "{} on {}: {x} against {y}", a["design"], a["case"]);
        spectral_cells += a["cells_by_method"]["frequency-domain"].as_u64().unwrap();
        all_cells += a["cells_by_method"]["frequency-domain"].as_u64().unwrap()
            + a["cells_by_method"]["time-domain"].as_u64().unwrap();
    }
    assert!(spectral_cells > 0 && spectral_cells < all_cells, "{spectral_cells} of {all_cells}");
    assert_eq!(hybrid["method"], "hybrid");
}

#[test]
fn the_two_site_studies_differ_only_in_their_method() {
    // studies/operability_site_A_hybrid.toml is the time-domain reference with `method = "hybrid"`
    let strip = |name: &str| -> String {
        let t = std::fs::read_to_string(root().join("studies").join(name)).unwrap();
        let v: toml::Table = toml::from_str(&t).unwrap();
        let mut v = v;
        let op = v.get_mut("operability").unwrap().as_table_mut().unwrap();
        op.remove("method");
        op.remove("compare_spectral");
        let st = v.get_mut("study").unwrap().as_table_mut().unwrap();
        st.remove("name");
        st.remove("description");
        toml::to_string(&v).unwrap()
    };
    assert_eq!(strip("operability_site_A_time_domain.toml"), strip("operability_site_A_hybrid.toml"));
}

/// The small operability study of tests/data, its record at an absolute path, with `edit`.
fn small(method: &str) -> String {
    let text = std::fs::read_to_string(root().join("tests/data/operability_small.toml")).unwrap();
    let record = root().join("tests/data/sea_states_A_first2000h.csv");
    text.edit("record = \"sea_states_A_first2000h.csv\"", &format!("record = {record:?}"))
        .edit("[operability]\n", &format!("[operability]\nmethod = \"{method}\"\n"))
}

#[test]
fn the_methods_give_the_same_bytes_on_any_thread_count_and_in_shards() {
    for method in ["frequency-domain", "hybrid"] {
        let dir = tempfile::tempdir().unwrap();
        let study = dir.path().join("small.toml");
        std::fs::write(&study, small(method)).unwrap();
        let run = |out: &std::path::Path, threads: &str, shard: Option<&str>| {
            let mut c = bin();
            c.arg("run").arg(&study).arg("--out").arg(out).env("RAYON_NUM_THREADS", threads);
            if let Some(s) = shard {
                c.arg("--shard").arg(s);
            }
            let o = c.output().unwrap();
            assert!(o.status.success(), "{method}: {}", String::from_utf8_lossy(&o.stderr));
        };
        let (one, two, parts, merged) =
            (dir.path().join("one"), dir.path().join("two"), dir.path().join("parts"), dir.path().join("merged"));
        run(&one, "1", None);
        run(&two, "2", None);
        run(&parts, "2", Some("1/2"));
        run(&parts, "1", Some("2/2"));
        let o = bin()
            .arg("merge")
            .arg(&merged)
            .args([parts.join("part-1-of-2.json"), parts.join("part-2-of-2.json")])
            .output()
            .unwrap();
        assert!(o.status.success(), "{method}: {}", String::from_utf8_lossy(&o.stderr));
        let (a, b, c) = (output_files(&one), output_files(&two), output_files(&merged));
        assert!(a.iter().any(|(n, _)| n == "operability_spectral.csv"), "{method}");
        assert!(a.iter().any(|(n, _)| n == "frequency_response.csv"), "{method}");
        for (other, what) in [(&b, "two threads"), (&c, "the merged shards")] {
            assert_eq!(a.len(), other.len(), "{method}: {what}");
            for ((n, x), (m, y)) in a.iter().zip(other.iter()) {
                assert_eq!(n, m);
                assert!(x == y, "{method}: {n} differs on {what}");
            }
        }
        let json: serde_json::Value =
            serde_json::from_slice(&std::fs::read(one.join("operability.json")).unwrap()).unwrap();
        assert_eq!(json["method"], method);
    }
}

#[test]
fn what_the_frequency_domain_cannot_judge_is_refused_at_load() {
    let fd = small("frequency-domain");
    refused(
        "predictor",
        &fd.edit_once(
            "[design.controller]\nkp_v_per_m = 12.0",
            "[design.heave_predictor]\nhorizon_s = 0.05\n[design.controller]\ncycle_time_s = 0.01\nkp_v_per_m = 12.0",
        ),
        &["design[0].heave_predictor", "cannot judge it", "`hybrid` runs it in the time domain"],
    );
    refused(
        "summary_metric",
        &fd.edit_once(
            "name = \"tip error\"\nkind = \"tip-error-max\"\nlimit = 0.05",
            "name = \"end stops\"\nkind = \"summary\"\nmetric = \"end_stop.hits\"\nbound = \"max\"\nlimit = 1.0",
        ),
        &["operability.criterion[1]", "the frequency domain gives the summary metrics"],
    );
    refused(
        "start_up",
        &fd.edit("[operability]\n", "[operability]\nstart_up_s = 30.0\n"),
        &[
            "operability.start_up_s",
            "acts only when `method` is `time-domain` or `hybrid`, and `method` is `frequency-domain`",
        ],
    );
    refused(
        "band_without_hybrid",
        &fd.edit("[operability]\n", "[operability]\nhybrid_band = 0.1\n"),
        &["operability.hybrid_band", "acts only when `method` is `hybrid`, and `method` is `frequency-domain`"],
    );
    refused(
        "compare_with_hybrid",
        &small("hybrid").edit("[operability]\n", "[operability]\ncompare_spectral = true\n"),
        &["operability.compare_spectral", "acts only when `method` is `time-domain`, and `method` is `hybrid`"],
    );
    // what no operability study holds, whatever its method: a lowering case, a sea that is not a
    // spectrum (calm, regular, a measured MRU record)
    refused(
        "lowering",
        &fd.edit_once(
            "[case.load]\nmass_t = 30.0",
            "[case.load]\nmass_t = 30.0\n[case.operation]\ntarget_length_m = 150.0",
        ),
        &["operability.cases", "lowers or hoists"],
    );
    refused(
        "calm_sea",
        &fd.edit("kind = \"jonswap\"\nhs_m = 1.5\ntp_s = 8.0\ngamma = 3.3\ncomponents = 38", "kind = \"calm\""),
        &["operability", "needs a spectral `[sea]`"],
    );
}

/// `[operability] answer`: with designs of both kinds it names the seeds the study has (not a
/// fixed three), and with one kind only it says why there is no answer instead of staying
/// silent (issue 36).
#[test]
fn the_answer_is_true_to_the_study_or_says_why_it_is_absent() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str, text: String| -> String {
        let study = dir.path().join(format!("{name}.toml"));
        std::fs::write(&study, text).unwrap();
        let out = dir.path().join(name);
        let o = bin().arg("run").arg(&study).arg("--out").arg(&out).output().unwrap();
        assert!(o.status.success(), "{name}: {}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(out.join("report.md")).unwrap()
    };
    let both = run("both", small("frequency-domain").edit("[operability]\n", "[operability]\nanswer = true\n"));
    assert!(both.contains("## The answer"), "no answer");
    assert!(!both.contains("three seeds"), "the study has two seeds");
    let one = run(
        "one",
        small("frequency-domain").edit("[operability]\n", "[operability]\nanswer = true\ndesigns = [\"cylinder\"]\n"),
    );
    assert!(one.contains("## The answer\n\nNot given"), "{}", &one[..one.len().min(3000)]);
    assert!(one.contains("assesses no rotational design"));
}

//! `operability`: every assessed design on every case over the occupied cells of the site's
//! scatter table, `seeds` runs per cell; and the same work split into shards for a batch engine
//! (`run --shard K/N` writes a part, `merge` joins the parts into the files an unsharded run
//! writes).

use crate::Error;
pub use crate::operability::assess::Outcome;
use crate::operability::assess::{Assessment, UnitResult, assess, base_study, run_unit, units};
use crate::output::{format_number, json_bytes, write_atomic};
use crate::study::Study;
use crate::study::model::OperabilityDef;
use rayon::prelude::*;
use std::path::Path;

pub use crate::runs::shard::Shard;

fn def(study: &Study) -> crate::Result<&OperabilityDef> {
    study.operability.as_ref().ok_or_else(|| {
        Error::Invalid(format!("{}: the `operability` task needs an [operability] table", study.path.display()))
    })
}

/// Runs the units of `shard` (all without one), in parallel; results in unit order.
pub fn run_units(study: &Study, shard: Option<Shard>, progress: bool) -> crate::Result<Vec<UnitResult>> {
    let def = def(study)?;
    let base = base_study(study);
    let todo: Vec<_> = units(def).into_iter().filter(|u| shard.is_none_or(|s| s.holds(u.index))).collect();
    let bar = if progress { indicatif::ProgressBar::new(todo.len() as u64) } else { indicatif::ProgressBar::hidden() };
    bar.set_style(
        indicatif::ProgressStyle::with_template(&format!(
            "{{spinner}} operability: {{pos}} of {} runs of {} s [{{elapsed_precise}}, {{eta}} left] {{wide_bar}}",
            todo.len(),
            def.spec.duration_s
        ))
        .unwrap(),
    );
    let out = todo
        .par_iter()
        .map(|u| {
            let r = run_unit(&base, def, u);
            bar.inc(1);
            r
        })
        .collect();
    bar.finish_and_clear();
    if crate::interrupt::requested() {
        return Err(Error::Interrupted("during the operability runs; nothing of them was written".into()));
    }
    Ok(out)
}

/// Judges `results` (every unit's) and writes `operability_runs.csv`, `operability_cells.csv`
/// and `operability.json`.
pub fn finish(study: &Study, out: &Path, mut results: Vec<UnitResult>) -> crate::Result<(Outcome, Vec<String>)> {
    let def = def(study)?;
    let n = units(def).len();
    results.sort_by_key(|r| r.index);
    let complete = results.len() == n && results.iter().enumerate().all(|(i, r)| r.index == i);
    if !complete {
        return Err(Error::Invalid(format!(
            "{}: {} operability results for {n} units: parts are missing or repeated",
            study.path.display(),
            results.len()
        )));
    }
    let assessments = assess(def, &results);
    write_atomic(&out.join("operability_runs.csv"), &runs_csv(def, &results))?;
    write_atomic(&out.join("operability_cells.csv"), &cells_csv(def, &assessments))?;
    write_atomic(&out.join("operability.json"), &json_bytes(&summary_json(def, &assessments)))?;
    let mut lines = vec![format!(
        "operability: {} runs of {} s; {}",
        results.len(),
        def.spec.duration_s,
        out.join("operability.json").display()
    )];
    for a in &assessments {
        lines.push(format!(
            "operability {}/{}: {:.1} % of the hours ({} of {} cells pass)",
            a.design,
            a.case,
            100.0 * a.operability,
            a.cells_passed,
            a.cells_passed + a.cells_failed
        ));
    }
    Ok((Outcome { results, assessments }, lines))
}

fn opt(v: Option<f64>) -> String {
    v.map(format_number).unwrap_or_default()
}

/// One row per run.
fn runs_csv(def: &OperabilityDef, results: &[UnitResult]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let labels: Vec<String> = def.criteria.iter().map(|c| c.label()).collect();
    let several = def.at_headings();
    let mut head: Vec<String> =
        ["design", "case", "hs_bin", "period_bin", "hs_m", "tp_s"].iter().map(|s| s.to_string()).collect();
    if several {
        head.push("heading_deg".into());
    }
    head.extend(["seed", "stable", "reason"].iter().map(|s| s.to_string()));
    head.extend(labels);
    w.write_record(&head).expect("in-memory");
    for r in results {
        let cell = def.cells.iter().find(|c| c.cell == (r.hs_bin, r.period_bin));
        let mut row = vec![
            r.design.clone(),
            r.case.clone(),
            r.hs_bin.to_string(),
            r.period_bin.to_string(),
            cell.map_or(String::new(), |c| format_number(c.hs_m)),
            cell.map_or(String::new(), |c| format_number(c.tp_s)),
        ];
        if several {
            row.push(opt(r.heading_deg));
        }
        row.extend([r.seed.to_string(), r.stable.to_string(), r.reason.clone().unwrap_or_default()]);
        row.extend(r.figures.iter().map(|f| opt(*f)));
        w.write_record(&row).expect("in-memory");
    }
    w.into_inner().expect("in-memory")
}

/// One row per design × case × occupied cell.
fn cells_csv(def: &OperabilityDef, all: &[Assessment]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let b = &def.table.bins;
    let period = def.table.period.column().trim_end_matches("_s");
    let mut head: Vec<String> = vec![
        "design".into(),
        "case".into(),
        "hs_lo_m".into(),
        "hs_hi_m".into(),
        format!("{period}_lo_s"),
        format!("{period}_hi_s"),
        "hours".into(),
        "hs_m".into(),
        "tp_s".into(),
        "pass".into(),
        "utilisation".into(),
        "limiting".into(),
    ];
    // the deciding heading and the pass at each heading alone
    let several = def.at_headings();
    if several {
        head.push("heading_deg".into());
        head.extend(def.headings.iter().flatten().map(|h| format!("pass at {}°", format_number(*h))));
    }
    head.extend(def.criteria.iter().map(|c| format!("worst {}", c.label())));
    w.write_record(&head).expect("in-memory");
    for a in all {
        for c in &a.cells {
            let mut row = vec![
                a.design.clone(),
                a.case.clone(),
                format_number(b.hs_edges_m[c.hs_bin]),
                format_number(b.hs_edges_m[c.hs_bin + 1]),
                format_number(b.period_edges_s[c.period_bin]),
                format_number(b.period_edges_s[c.period_bin + 1]),
                c.hours.to_string(),
                format_number(c.hs_m),
                format_number(c.tp_s),
                c.pass.to_string(),
                format_number(c.utilisation),
                c.limiting.clone(),
            ];
            if several {
                row.push(opt(c.heading_deg));
                row.extend(c.pass_by_heading.iter().map(ToString::to_string));
            }
            row.extend(c.worst.iter().map(|f| opt(*f)));
            w.write_record(&row).expect("in-memory");
        }
    }
    w.into_inner().expect("in-memory")
}

/// `operability.json`: the table and, per design and case, the figures without the cells (they
/// are in `operability_cells.csv`).
fn summary_json(def: &OperabilityDef, all: &[Assessment]) -> serde_json::Value {
    let per: Vec<serde_json::Value> = all
        .iter()
        .map(|a| {
            let mut v = serde_json::json!({
                "design": a.design,
                "case": a.case,
                "operability": a.operability,
                "by_criterion": a.by_criterion,
                "unstable_fraction": a.unstable_fraction,
                "cells_passed": a.cells_passed,
                "cells_failed": a.cells_failed,
                "curve": a.curve,
                "windows": a.windows,
            });
            if !a.by_heading.is_empty() {
                v["by_heading"] = serde_json::json!(a.by_heading);
            }
            v
        })
        .collect();
    let mut out = serde_json::json!({
        "table": {
            "period": def.table.period,
            "hs_edges_m": def.table.bins.hs_edges_m,
            "period_edges_s": def.table.bins.period_edges_s,
            "counts": def.table.counts,
            "outside": def.table.outside,
            "hours": def.table.total(),
            "occupied_cells": def.cells.len(),
            "tz_over_tp": def.tz_over_tp,
        },
        "criteria": def.criteria.iter().map(|c| serde_json::json!({
            "name": c.label(),
            "kind": c.kind,
            "limit": c.limit,
            "bound": c.bound(),
        })).collect::<Vec<_>>(),
        "seeds": def.spec.seeds,
        "duration_s": def.spec.duration_s,
        "runs": units(def).len(),
        "assessments": per,
    });
    if let Some(h) = &def.spec.wave_headings_deg {
        out["wave_headings_deg"] = serde_json::json!(h);
        out["heading_rule"] = serde_json::json!(def.spec.heading_rule.name());
    }
    out
}

/// ", heading H°" for a run at a heading of `wave_headings_deg`.
fn at_heading(h: Option<f64>) -> String {
    h.map(|h| format!(", heading {}°", format_number(h))).unwrap_or_default()
}

/// The number of operability units of the study.
pub fn unit_count(study: &Study) -> crate::Result<usize> {
    Ok(units(def(study)?).len())
}

/// Checks each part's operability results (`shares`: the part file, its shard, its results)
/// against the study's units: every unit of each shard once, in order, with figures of the
/// shape its criteria need. `units` is the count the parts name.
pub fn check_shares(study: &Study, units_named: usize, shares: &[(&Path, Shard, &[UnitResult])]) -> crate::Result<()> {
    let bad = |p: &Path, what: String| Error::Invalid(format!("{}: {what}", p.display()));
    let def = def(study)?;
    let all = units(def);
    if units_named != all.len()
        && let Some((p0, _, _)) = shares.first()
    {
        return Err(bad(
            p0,
            "the work its study describes now (designs, cases, cells, seeds or criteria) is not the work the shards ran: run the shards again".into(),
        ));
    }
    for &(p, shard, results) in shares {
        let mine = all.iter().filter(|u| shard.holds(u.index));
        let expected = mine.clone().count();
        if results.len() != expected {
            return Err(bad(
                p,
                format!("{} results; shard {} of {} has {expected} runs", results.len(), shard.index, shard.count),
            ));
        }
        for (u, r) in mine.zip(results) {
            let cell = &def.cells[u.cell];
            let same_unit = r.index == u.index
                && r.design == def.designs[u.design]
                && r.case == def.cases[u.case]
                && (r.hs_bin, r.period_bin) == cell.cell
                && r.heading_deg == def.headings[u.heading]
                && r.seed == u.seed;
            if !same_unit {
                return Err(bad(
                    p,
                    format!(
                        "result {} ({} on {}, cell ({}, {}){}, seed {}) is not the run this shard holds there ({} on {}, cell ({}, {}){}, seed {})",
                        r.index,
                        r.design,
                        r.case,
                        r.hs_bin,
                        r.period_bin,
                        at_heading(r.heading_deg),
                        r.seed,
                        def.designs[u.design],
                        def.cases[u.case],
                        cell.cell.0,
                        cell.cell.1,
                        at_heading(def.headings[u.heading]),
                        u.seed
                    ),
                ));
            }
            if r.figures.len() != def.criteria.len() || r.figures.iter().flatten().any(|x| !x.is_finite()) {
                return Err(bad(
                    p,
                    format!(
                        "result {}: {} figures for {} criteria, or a figure that is not finite",
                        r.index,
                        r.figures.len(),
                        def.criteria.len()
                    ),
                ));
            }
        }
    }
    Ok(())
}

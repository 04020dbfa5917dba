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
use crate::study::schema::Task;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Shard `index` (1-based) of `count`: the units whose index ≡ index − 1 (mod count).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

/// A `--shard` value that is not K/N with 1 ≤ K ≤ N.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{0}` is not a shard: give K/N with 1 ≤ K ≤ N, e.g. 3/8")]
pub struct NotAShard(pub String);

impl std::str::FromStr for Shard {
    type Err = NotAShard;
    /// `K/N` with 1 ≤ K ≤ N.
    fn from_str(s: &str) -> Result<Self, NotAShard> {
        let bad = || NotAShard(s.to_string());
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) =
            (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

impl Shard {
    /// The part file's name.
    pub fn file_name(&self) -> String {
        format!("part-{}-of-{}.json", self.index, self.count)
    }
}

fn def(study: &Study) -> crate::Result<&OperabilityDef> {
    study.operability.as_ref().ok_or_else(|| {
        Error::Invalid(format!("{}: the `operability` task needs an [operability] table", study.path.display()))
    })
}

/// Runs the units of `shard` (all without one), in parallel; results in unit order.
pub fn run_units(study: &Study, shard: Option<Shard>, progress: bool) -> crate::Result<Vec<UnitResult>> {
    let def = def(study)?;
    let base = base_study(study);
    let todo: Vec<_> =
        units(def).into_iter().filter(|u| shard.is_none_or(|s| u.index % s.count == s.index - 1)).collect();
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

/// The version of the part format this heavecomp writes and reads.
pub const PART_FORMAT: u32 = 3;

/// A shard's partial result: the study it belongs to (its text and where it was), what it
/// was run on (the record's digest and the digest of the work the study describes), which
/// shard, and its units' results.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Part {
    /// Format marker: [`PART_FORMAT`].
    pub heavecomp_part: u32,
    /// The study file as given, and its absolute path (relative paths in it resolve from there).
    pub study: PathBuf,
    pub study_absolute: PathBuf,
    /// The study text as read: every part of one run holds the same.
    pub source: String,
    /// The FNV-1a digest of the hourly record's bytes (a study with a `record`).
    pub record_digest: Option<String>,
    /// The digest of the work: designs, cases, cells and their seas, seeds, criteria.
    pub work_digest: String,
    pub shard: usize,
    pub shards: usize,
    pub units: usize,
    pub results: Vec<UnitResult>,
}

/// The digest of everything that decides the units and how they are judged.
fn work_digest(def: &OperabilityDef) -> String {
    crate::numerics::digest::hex_digest(format!("{def:?}").as_bytes())
}

/// The tasks `merge` runs again itself (cheap and deterministic) beside the sharded operability.
const MERGE_RUNS: [Task; 3] = [Task::Operability, Task::Inspect, Task::Size];

/// Runs shard `shard` of the study's operability units and writes its part into `out`.
pub fn run_shard(study: &Study, out: &Path, shard: Shard, progress: bool) -> crate::Result<Vec<String>> {
    if let Some(t) = study.meta.tasks.iter().find(|t| !MERGE_RUNS.contains(t)) {
        let advice = if *t == crate::study::schema::Task::Tune {
            "; run the study without --shard up to its `tune` task, then shard the `tuned.toml` it writes"
        } else {
            ""
        };
        return Err(Error::Invalid(format!(
            "{}: --shard divides the `operability` runs; the `{}` task cannot be sharded (shardable studies hold only `operability`, `inspect` and `size`){advice}",
            study.path.display(),
            t.name()
        )));
    }
    let def = def(study)?;
    let results = run_units(study, Some(shard), progress)?;
    let part = Part {
        heavecomp_part: PART_FORMAT,
        study: study.path.clone(),
        study_absolute: std::path::absolute(&study.path)
            .map_err(|e| Error::Failed(format!("{}: {e}", study.path.display())))?,
        source: study.source.clone(),
        record_digest: def.record_digest.clone(),
        work_digest: work_digest(def),
        shard: shard.index,
        shards: shard.count,
        units: units(def).len(),
        results,
    };
    let path = out.join(shard.file_name());
    let v = serde_json::to_value(&part).expect("plain values");
    write_atomic(&path, &json_bytes(&v))?;
    Ok(vec![format!(
        "shard {}/{}: {} of {} runs in {}",
        shard.index,
        shard.count,
        part.results.len(),
        part.units,
        path.display()
    )])
}

/// Reads the parts and checks that they are the whole of one study's work, run on the inputs
/// the study reads now: one format, one study text, one record, every shard once, every unit
/// of each shard once in order with a result of the shape its unit needs. Gives the study
/// (parsed from their text) and every unit's result; anything else is an error naming the part.
pub fn read_parts(paths: &[PathBuf]) -> crate::Result<(Study, Vec<UnitResult>)> {
    let bad = |p: &Path, what: String| Error::Invalid(format!("{}: {what}", p.display()));
    let mut parts: Vec<(PathBuf, Part)> = Vec::new();
    for p in paths {
        let text = std::fs::read_to_string(p).map_err(|e| bad(p, format!("cannot read: {e}")))?;
        let value: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| bad(p, format!("not a heavecomp part (not JSON: {e})")))?;
        match value.get("heavecomp_part").and_then(serde_json::Value::as_u64) {
            Some(v) if v == u64::from(PART_FORMAT) => {}
            Some(v) => {
                return Err(bad(
                    p,
                    format!(
                        "a part of format {v}; this heavecomp reads format {PART_FORMAT}: run the shards again with it"
                    ),
                ));
            }
            None => return Err(bad(p, "not a heavecomp part (no `heavecomp_part` format marker)".into())),
        }
        let part: Part = serde_json::from_value(value).map_err(|e| bad(p, format!("not a heavecomp part: {e}")))?;
        parts.push((p.clone(), part));
    }
    let Some((p0, first)) = parts.first() else {
        return Err(Error::Invalid("merge: give the part files to merge".into()));
    };
    for (p, part) in &parts {
        if part.source != first.source
            || part.shards != first.shards
            || part.units != first.units
            || part.record_digest != first.record_digest
            || part.work_digest != first.work_digest
        {
            return Err(bad(
                p,
                format!("from another run than {} (a different study text, record or shard count)", p0.display()),
            ));
        }
    }
    if first.shards == 0 {
        return Err(bad(p0, "a part of 0 shards".into()));
    }
    let mut seen = vec![false; first.shards];
    for (p, part) in &parts {
        let k = part.shard.wrapping_sub(1);
        if k >= first.shards || std::mem::replace(&mut seen[k], true) {
            return Err(bad(p, format!("shard {} of {} given twice or out of range", part.shard, first.shards)));
        }
    }
    let missing: Vec<String> = (0..first.shards).filter(|k| !seen[*k]).map(|k| (k + 1).to_string()).collect();
    if !missing.is_empty() {
        return Err(Error::Invalid(format!("merge: shard(s) {} of {} missing", missing.join(", "), first.shards)));
    }
    // the study as it reads now, from the parts' text: its record and its work must be the
    // ones the shards ran
    let study = crate::study::parse(&first.study_absolute, &first.source).map_err(|e| {
        bad(p0, format!("the study it carries ({}) does not load now: {e}", first.study_absolute.display()))
    })?;
    let def = study.operability.as_ref().ok_or_else(|| bad(p0, "its study has no [operability] table".into()))?;
    if def.record_digest != first.record_digest {
        return Err(bad(
            p0,
            format!(
                "the record changed since the shards ran (digest {} then, {} now): run the shards again",
                first.record_digest.as_deref().unwrap_or("none"),
                def.record_digest.as_deref().unwrap_or("none")
            ),
        ));
    }
    let all = units(def);
    if first.work_digest != work_digest(def) || first.units != all.len() {
        return Err(bad(
            p0,
            "the work its study describes now (designs, cases, cells, seeds or criteria) is not the work the shards ran: run the shards again".into(),
        ));
    }
    for (p, part) in &parts {
        let mine = all.iter().filter(|u| u.index % part.shards == part.shard - 1);
        let expected = mine.clone().count();
        if part.results.len() != expected {
            return Err(bad(
                p,
                format!("{} results; shard {} of {} has {expected} runs", part.results.len(), part.shard, part.shards),
            ));
        }
        for (u, r) in mine.zip(&part.results) {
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
    let results = parts.into_iter().flat_map(|(_, p)| p.results).collect();
    Ok((study, results))
}

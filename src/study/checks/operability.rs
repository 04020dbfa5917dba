//! `[operability]` resolved against the rest of the study: the scatter table (binned from the
//! hourly record or given inline), the sea each occupied cell runs, the criteria, and the
//! designs and cases it assesses. Every failure names its key (and for the record its file and
//! line) before any run starts.

use crate::sea::scatter::{Bins, EdgeList, PeriodKind, ScatterTable, SeaStateRecord};
use crate::study::checks::given_names::{GivenNames, Named};
use crate::study::checks::unique;
use crate::study::model::{Case, CellSea, Design, Hourly, OperabilityDef};
use crate::study::params::KeyError;
use crate::study::schema::*;
use std::path::Path;

/// Resolves and checks `[operability]`; errors go to `errs`.
pub fn resolve(
    path: &Path,
    raw: &RawOperability,
    sea: Option<&Sea>,
    output_interval_s: f64,
    (designs, cases, given): (&[Design], &[Case], &GivenNames),
    errs: &mut Vec<KeyError>,
) -> Option<OperabilityDef> {
    let spec = raw.resolve("operability").map_err(|e| errs.push(e)).ok()?;
    let n0 = errs.len();
    let criteria = criteria(&spec, output_interval_s, errs);
    // a name is checked against the names the study gives (a design refused for its own
    // reasons is not "no design named …"), and the list kept of those that resolved
    let names = |v: &Option<Vec<String>>, all: Vec<&String>, key: &str, errs: &mut Vec<KeyError>| -> Vec<String> {
        let what = if key == "designs" { Named::Design } else { Named::Case };
        match v {
            None => all.into_iter().cloned().collect(),
            Some(list) => {
                if list.is_empty() {
                    errs.push(KeyError::value(format!("operability.{key}"), "is empty: leave it out for all"));
                }
                unique(&format!("operability.{key}"), list, errs);
                for (i, n) in list.iter().enumerate() {
                    given.check(what, format!("operability.{key}[{i}]"), n, errs);
                }
                // study order
                all.into_iter().filter(|a| list.contains(a)).cloned().collect()
            }
        }
    };
    let design_names = names(&spec.designs, designs.iter().map(|d| &d.head.name).collect(), "designs", errs);
    let case_names = names(&spec.cases, cases.iter().map(|c| &c.spec.name).collect(), "cases", errs);
    for c in cases.iter().filter(|c| case_names.contains(&c.spec.name) && c.operation.is_some()) {
        errs.push(KeyError::new(
            "operability.cases",
            format!(
                "case `{}` lowers or hoists (`[case.operation]`); operability runs hold each case at its depth for `operability.duration_s`: leave it out of `operability.cases`",
                c.spec.name
            ),
        ));
    }
    for d in designs.iter().filter(|d| design_names.contains(&d.head.name)) {
        for (i, c) in criteria.iter().enumerate() {
            if c.kind == CriterionKind::SupplyPressure && d.supply.kind == SupplyKind::Ideal {
                errs.push(KeyError::new(
                    format!("operability.criterion[{i}].kind"),
                    format!(
                        "design `{}` has an ideal supply, whose pressure never falls; give it a pumped supply or leave it out of `operability.designs`",
                        d.head.name
                    ),
                ));
            }
        }
    }
    if spec.seeds.is_empty() {
        errs.push(KeyError::value("operability.seeds", "is empty: give at least one seed"));
    }
    unique("operability.seeds", &spec.seeds, errs);
    let bins = match Bins::new(spec.hs_edges_m.clone(), spec.period_edges_s.clone()) {
        Ok(b) => Some(b),
        Err(e) => {
            let key = match e.edges() {
                EdgeList::Hs => "operability.hs_edges_m",
                EdgeList::Period => "operability.period_edges_s",
            };
            errs.push(KeyError::value(key, e.to_string()));
            None
        }
    };
    let (table, hourly) = match (&spec.record, &spec.occurrences) {
        // both: the declaration of `occurrences` (study/checks/acts.rs)
        (Some(_), Some(_)) => (None, None),
        (None, None) => {
            errs.push(KeyError::value(
                "operability",
                "no scatter table: give `record` (an hourly CSV) or `occurrences`",
            ));
            (None, None)
        }
        (Some(file), None) => match &bins {
            None => (None, None),
            Some(b) => from_record(path, file, raw, b, errs),
        },
        (None, Some(occ)) => match &bins {
            None => (None, None),
            Some(b) => (inline(occ, &spec, b, errs), None),
        },
    };
    // the record's bytes, so that a merge can tell a record edited since its shards ran
    let record_digest = spec
        .record
        .as_ref()
        .and_then(|file| std::fs::read(path.parent().unwrap_or(Path::new(".")).join(file)).ok())
        .map(|bytes| crate::numerics::digest::hex_digest(&bytes));
    let sea = match sea {
        Some(s) if matches!(s.kind, SeaKind::Jonswap | SeaKind::PiersonMoskowitz) => Some(s),
        _ => {
            errs.push(KeyError::new(
                "operability",
                "needs a spectral `[sea]` (`jonswap` or `pierson-moskowitz`): each cell sets its H_s and T_p",
            ));
            None
        }
    };
    if let Some(s) = sea {
        for (k, set) in
            [("omega_min_rad_s", s.omega_min_rad_s.is_some()), ("omega_max_rad_s", s.omega_max_rad_s.is_some())]
        {
            if set {
                errs.push(KeyError::new(
                    format!("sea.{k}"),
                    "fixes the band for every cell: leave it out for `operability` (the band follows each cell's T_p)",
                ));
            }
        }
    }
    let (table, sea) = (table?, sea?);
    let gamma = if sea.kind == SeaKind::PiersonMoskowitz { 1.0 } else { sea.gamma };
    let tz_over_tp = match table.period {
        PeriodKind::Tz => crate::sea::spectrum::tz_over_tp(gamma),
        PeriodKind::Tp => 1.0,
    };
    let mut cells = Vec::new();
    for ((i, j), hours) in table.occupied() {
        let b = &table.bins;
        let (h0, h1) = (b.hs_edges_m[i], b.hs_edges_m[i + 1]);
        let hs_m = match spec.hs_at {
            HsAt::Centre => 0.5 * (h0 + h1),
            HsAt::Upper => h1,
        };
        let period_s = 0.5 * (b.period_edges_s[j] + b.period_edges_s[j + 1]);
        let tp_s = period_s / tz_over_tp;
        if !(0.01..=30.0).contains(&hs_m) {
            errs.push(KeyError::value(
                "operability.hs_edges_m",
                format!("the occupied cell {h0}–{h1} m runs at H_s {hs_m} m, outside the sea's 0.01 … 30 m"),
            ));
        }
        if !(1.0..=40.0).contains(&tp_s) {
            errs.push(KeyError::value(
                "operability.period_edges_s",
                format!(
                    "the occupied cell {}–{} s runs at T_p {tp_s:.3} s, outside the sea's 1 … 40 s",
                    b.period_edges_s[j],
                    b.period_edges_s[j + 1]
                ),
            ));
        }
        cells.push(CellSea { cell: (i, j), hours, hs_m, period_s, tp_s });
    }
    if cells.is_empty() {
        errs.push(KeyError::value("operability", "the scatter table has no occupied cell"));
    }
    let headings = spec.wave_headings_deg.clone().map_or(vec![None], |v| v.into_iter().map(Some).collect());
    (errs.len() == n0).then_some(OperabilityDef {
        spec,
        criteria,
        table,
        cells,
        hourly,
        record_digest,
        headings,
        designs: design_names,
        cases: case_names,
        tz_over_tp,
    })
}

/// The keys of `[operability]`'s method checked against it, and for `frequency-domain` and
/// `hybrid` what the linearisation cannot hold: a design's heave predictor (its online fit),
/// a pumped supply, a sensor whose rate is not a whole multiple of its controller's, a
/// criterion the spectral method has no figure for. `frequency-domain` refuses them; `hybrid`
/// warns that their cells run in the time domain.
pub fn check_method(def: &OperabilityDef, designs: &[Design], sensors: &SensorSpec, errs: &mut Vec<KeyError>) {
    let m = def.spec.method;
    // `hybrid_band`, `start_up_s` and `compare_spectral` where the method does not read them:
    // their `acts` declarations (study/checks/acts.rs)
    if m == OperabilityMethod::TimeDomain && !def.spec.compare_spectral {
        return;
    }
    let report = |key: String, what: String, errs: &mut Vec<KeyError>| match m {
        OperabilityMethod::FrequencyDomain => errs.push(KeyError::new(
            key,
            format!("{what}: `method = \"frequency-domain\"` cannot judge it; `hybrid` runs it in the time domain"),
        )),
        OperabilityMethod::Hybrid => {
            crate::study::params::warn(&key, &format!("{what}: its cells run in the time domain"))
        }
        OperabilityMethod::TimeDomain => {
            crate::study::params::warn(&key, &format!("{what}: `compare_spectral` has no spectral figure for it"))
        }
    };
    for (i, c) in def.criteria.iter().enumerate() {
        if let Some(why) = c.spectral_unsupported() {
            report(format!("operability.criterion[{i}]"), format!("criterion `{}`: {why}", c.label()), errs);
        }
    }
    let values = sensors.values();
    for (k, d) in designs.iter().enumerate().filter(|(_, d)| def.designs.contains(&d.head.name)) {
        let name = &d.head.name;
        if d.heave_predictor.is_some() {
            report(
                format!("design[{k}].heave_predictor"),
                format!(
                    "design `{name}` predicts the heave with a model it fits to the sea online, whose linear predictor for each sea is not modelled"
                ),
                errs,
            );
        }
        if d.supply.kind != SupplyKind::Ideal {
            report(
                format!("design[{k}].supply.kind"),
                format!("design `{name}` has a pumped supply, whose compensator and bank are not linearised"),
                errs,
            );
        }
        let ct = d.controller.cycle_time_s;
        if ct > 0.0 {
            for (key, rate) in [
                ("sensors.mru_sample_rate_hz", values.mru_sample_rate_hz),
                ("sensors.load_cell_sample_rate_hz", values.load_cell_sample_rate_hz),
            ] {
                let Some(r) = rate else { continue };
                let n = ct * r;
                if n < 1.0 - 1e-6 || (n - n.round()).abs() > 1e-6 * n.max(1.0) {
                    report(
                        key.to_string(),
                        format!(
                            "{r} Hz is not a whole multiple of the {} Hz controller of design `{name}`: its noise would reach the loop at instants that drift through the cycle",
                            1.0 / ct
                        ),
                        errs,
                    );
                }
            }
        }
    }
}

/// The `[[operability.criterion]]` list, each resolved and its keys checked against its kind.
fn criteria(spec: &OperabilitySpec, output_interval_s: f64, errs: &mut Vec<KeyError>) -> Vec<CriterionSpec> {
    if spec.criterion.is_empty() {
        errs.push(KeyError::value("operability.criterion", "no [[operability.criterion]]: give at least one"));
    }
    let mut out = Vec::new();
    for (i, r) in spec.criterion.iter().enumerate() {
        let p = format!("operability.criterion[{i}]");
        let Ok(c) = r.resolve(&p).map_err(|e| errs.push(e)) else { continue };
        // `metric` and `bound` of another kind: their `acts` declarations (study/checks/acts.rs)
        if c.kind == CriterionKind::Summary {
            if c.metric.is_none() {
                errs.push(KeyError::value(format!("{p}.metric"), "missing value: `summary` needs a key path"));
            }
            if c.bound.is_none() {
                errs.push(KeyError::value(format!("{p}.bound"), "missing value: `summary` needs `max` or `min`"));
            }
        }
        match (c.kind, c.cutoff_hz) {
            (CriterionKind::LoadMotionWaveBand, None) => errs.push(KeyError::value(
                format!("{p}.cutoff_hz"),
                "missing value: `load-motion-wave-band` needs the high-pass corner (Hz)",
            )),
            (CriterionKind::LoadMotionWaveBand, Some(f)) if f >= 0.25 / output_interval_s => errs.push(KeyError::value(
                format!("{p}.cutoff_hz"),
                format!(
                    "{f} Hz is not below half the Nyquist frequency of the output rows ({} Hz at `simulation.output_interval_s` = {output_interval_s} s)",
                    0.25 / output_interval_s
                ),
            )),
            // the filter leaves out 1/f_c at each end and needs three of them (see
            // operability::criteria::wave_band_significant_m)
            (CriterionKind::LoadMotionWaveBand, Some(f)) if spec.duration_s < 3.0 / f + 3.0 * output_interval_s => {
                errs.push(KeyError::value(
                    format!("{p}.cutoff_hz"),
                    format!(
                        "{f} Hz needs runs of at least {:.0} s (three periods of the corner: the zero-phase filter leaves out one at each end), longer than `operability.duration_s` = {} s: every cell would fail",
                        (3.0 / f + 3.0 * output_interval_s).ceil(),
                        spec.duration_s
                    ),
                ))
            }
            // `cutoff_hz` of another kind: its `acts` declaration (study/checks/acts.rs)
            _ => {}
        }
        if c.kind == CriterionKind::Slack && c.limit >= 1.0 {
            errs.push(KeyError::value(
                format!("{p}.limit"),
                format!("{} is not allowed: the least tension over the static tension is below 1 on any sea (DNV-RP-H103: 0.1)", c.limit),
            ));
        }
        if c.kind == CriterionKind::Snap && c.limit <= 1.0 {
            errs.push(KeyError::value(
                format!("{p}.limit"),
                format!(
                    "{} is not allowed: the largest tension over the static tension is above 1 on any sea",
                    c.limit
                ),
            ));
        }
        out.push(c);
    }
    let labels: Vec<String> = out.iter().map(|c| c.label()).collect();
    unique("operability.criterion (labels)", &labels, errs);
    out
}

/// The table binned from the hourly record, and its hours for the windows.
fn from_record(
    path: &Path,
    file: &str,
    raw: &RawOperability,
    bins: &Bins,
    errs: &mut Vec<KeyError>,
) -> (Option<ScatterTable>, Option<Hourly>) {
    let full = path.parent().unwrap_or(Path::new(".")).join(file);
    let record = match SeaStateRecord::read(&full) {
        Ok(r) => r,
        Err(e) => {
            errs.push(KeyError::value("operability.record", e.to_string()));
            return (None, None);
        }
    };
    let stated = raw.period.map(PeriodKind::from);
    if let Some(p) = stated.filter(|p| *p != record.period) {
        errs.push(KeyError::new(
            "operability.period",
            format!(
                "says `{}` but {} gives `{}`: leave `period` out for a record",
                p.column(),
                full.display(),
                record.period.column()
            ),
        ));
    }
    let hourly = match (&record.time_utc, raw.window_hours.is_some()) {
        (None, true) => {
            errs.push(KeyError::new(
                "operability.window_hours",
                format!("weather windows need a `time_utc` column, which {} has not", full.display()),
            ));
            None
        }
        (None, false) => None,
        (Some(_), _) => match crate::sea::scatter::hours(&record, &full) {
            Ok(hours) => {
                let cells = record.hs_m.iter().zip(&record.period_s).map(|(&h, &p)| bins.cell(h, p)).collect();
                Some(Hourly { hours, cells })
            }
            Err(e) => {
                errs.push(KeyError::value("operability.record", e.to_string()));
                None
            }
        },
    };
    let outside = record.hs_m.iter().zip(&record.period_s).filter(|&(&h, &p)| bins.cell(h, p).is_none()).count();
    if outside > 0 {
        crate::study::params::warn(
            "operability.record",
            &format!(
                "{outside} of the {} hours of {} lie outside the bins (`hs_edges_m`, `period_edges_s`) and are not counted: widen the edges to judge them",
                record.hs_m.len(),
                full.display()
            ),
        );
    }
    (Some(ScatterTable::from_record(&record, bins.clone())), hourly)
}

/// The inline table: whole, non-negative occurrences in the shape of the bins.
fn inline(occ: &[Vec<f64>], spec: &OperabilitySpec, bins: &Bins, errs: &mut Vec<KeyError>) -> Option<ScatterTable> {
    let mut counts = Vec::new();
    for (i, row) in occ.iter().enumerate() {
        let mut r = Vec::new();
        for (j, &v) in row.iter().enumerate() {
            if !(v.is_finite() && v >= 0.0 && v.fract() == 0.0) {
                errs.push(KeyError::value(
                    format!("operability.occurrences[{i}][{j}]"),
                    format!("{v} is not allowed: occurrences are whole numbers ≥ 0"),
                ));
                return None;
            }
            r.push(v as u64);
        }
        counts.push(r);
    }
    match ScatterTable::from_counts(bins.clone(), spec.period.into(), counts) {
        Ok(t) => Some(t),
        Err(m) => {
            errs.push(KeyError::value("operability.occurrences", format!("{m} (the shape of the bin edges)")));
            None
        }
    }
}

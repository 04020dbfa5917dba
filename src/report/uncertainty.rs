//! The report's section on the as-built samples of `[uncertainty]`, and the ranking `compare`
//! gives over them.

use super::numbers::sig;
use crate::runs::Finished;
use crate::study::schema::Statistic;
use std::fmt::Write;

fn stat_name(s: Statistic) -> &'static str {
    match s {
        Statistic::Mean => "mean",
        Statistic::P90 => "P90",
        Statistic::Worst => "worst",
    }
}

/// `## Over the as-built plants`: every run's figures over its samples, and per case the
/// designs ranked on the study's statistic of the load-error RMS (mean over the seas). Empty
/// without samples.
pub fn section(runs: &[Finished]) -> String {
    let with: Vec<&Finished> = runs.iter().filter(|f| f.spread.is_some()).collect();
    let Some(first) = with.first().and_then(|f| f.spread.as_ref()) else { return String::new() };
    let mut s = format!(
        "## Over the as-built plants\n\n{} as-built plants per run drawn from `[uncertainty]` (the same draws for every design), each under the nominal design's controller. P90: the value a tenth of the samples do worse than. A sample that diverged is counted and left out of the statistics.\n\n| design | case | samples (diverged) | load-error RMS mean / P90 / worst (mm) | load-error peak P90 (mm) | compensation mean / P90 / worst (%) | pump energy mean (kWh) | peak pressure worst (bar) |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n",
        first.samples
    );
    let mm = |x: f64| sig(x * 1e3, 3);
    for f in &with {
        let u = f.spread.as_ref().unwrap();
        let _ = writeln!(
            s,
            "| {} | {} | {} ({}) | {} / {} / {} | {} | {:.1} / {:.1} / {:.1} | {} | {} |",
            f.design,
            match (&f.case, &f.sea) {
                (Some(c), Some(sea)) => format!("{c} ({sea})"),
                (c, _) => c.clone().unwrap_or_default(),
            },
            u.samples,
            u.diverged,
            mm(u.load_error_rms_m.mean),
            mm(u.load_error_rms_m.p90),
            mm(u.load_error_rms_m.worst),
            mm(u.load_error_peak_m.p90),
            u.compensation_load_percent.mean,
            u.compensation_load_percent.p90,
            u.compensation_load_percent.worst,
            sig(u.pump_energy_kwh.mean, 4),
            sig(u.peak_pressure_bar.worst, 4),
        );
    }
    s.push('\n');
    s.push_str(&ranking_lines(runs));
    s
}

/// One line per case: the designs ranked on the study's statistic of the load-error RMS over
/// the as-built samples (empty without samples).
pub fn ranking_lines(runs: &[Finished]) -> String {
    let Some(stat) = runs.iter().find_map(|f| f.spread.as_ref()).map(|u| u.statistic) else { return String::new() };
    let mm = |x: f64| sig(x * 1e3, 3);
    let mut s = String::new();
    for (case, ranked) in ranking(runs) {
        let list: Vec<String> = ranked
            .iter()
            .enumerate()
            .map(|(i, (d, v))| match v {
                Some(v) => format!("{}. `{d}` ({} mm)", i + 1, mm(*v)),
                None => format!("{}. `{d}` (a sample diverged)", i + 1),
            })
            .collect();
        let _ =
            writeln!(s, "- On `{case}`, ranked on the {} of the load-error RMS: {}.", stat_name(stat), list.join(", "));
    }
    s.push('\n');
    s
}

/// A case and its designs, best first, with the ranked figure (`None`: a sample diverged).
pub type CaseRanking = (String, Vec<(String, Option<f64>)>);

/// Per case, the designs from best to worst on the study's statistic of the load-error RMS
/// (mean over the seas); a design with a diverged sample ranks last (`None`).
pub fn ranking(runs: &[Finished]) -> Vec<CaseRanking> {
    // per case, per design, the figure of each sea
    type Seas = Vec<(String, Vec<Option<f64>>)>;
    let mut out: Vec<(String, Seas)> = Vec::new();
    for f in runs {
        let (Some(c), Some(u)) = (&f.case, &f.spread) else { continue };
        let v = (u.diverged == 0).then(|| u.load_error_rms_m.get(u.statistic));
        let case = match out.iter_mut().find(|(k, _)| k == c) {
            Some(x) => x,
            None => {
                out.push((c.clone(), Vec::new()));
                out.last_mut().unwrap()
            }
        };
        match case.1.iter_mut().find(|(d, _)| *d == f.design) {
            Some(d) => d.1.push(v),
            None => case.1.push((f.design.clone(), vec![v])),
        }
    }
    out.into_iter()
        .map(|(c, designs)| {
            let mut r: Vec<(String, Option<f64>)> = designs
                .into_iter()
                .map(|(d, vs)| {
                    let m = vs.iter().try_fold(0.0, |a, v| v.map(|v| a + v)).map(|s| s / vs.len() as f64);
                    (d, m)
                })
                .collect();
            r.sort_by(|a, b| match (a.1, b.1) {
                (Some(x), Some(y)) => x.total_cmp(&y),
                (Some(_), None) => std::cmp::Ordering::Less,
                (None, Some(_)) => std::cmp::Ordering::Greater,
                (None, None) => std::cmp::Ordering::Equal,
            });
            (c, r)
        })
        .collect()
}

/// The validation of a robust optimum on fresh as-built plants.
pub fn validation_section(v: &crate::optimise::Validation, keys: &[String]) -> String {
    let mut s = format!(
        "### Validation on {} fresh as-built plants\n\nEach design re-evaluated on {} as-built plants drawn with seed {}, which the search never saw; every figure is the {} over them (as the robust search used), then the mean over the seas and the case aggregate. \"Where found\": the same figure where its search found it (the robust search's training plants; the nominal plant for the nominal optimum).\n\n| design | load error (m) | where found (m) | pump energy (kWh) | least closed-loop damping | status | variables |\n| --- | --- | --- | --- | --- | --- | --- |\n",
        v.samples,
        v.samples,
        v.seed,
        stat_name(v.statistic)
    );
    for d in &v.designs {
        let e = &d.evaluation;
        let m = e.metrics;
        let vars: Vec<String> = keys.iter().zip(&d.x).map(|(k, x)| format!("{k} = {}", sig(*x, 4))).collect();
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} |",
            d.label,
            m.map_or("–".into(), |m| sig(m.load_error_m, 4)),
            d.found.as_ref().and_then(|f| f.metrics).map_or("–".into(), |m| sig(m.load_error_m, 4)),
            m.map_or("–".into(), |m| sig(m.pump_energy_kwh, 4)),
            m.map_or("–".into(), |m| sig(m.loop_damping_ratio, 3)),
            match e.status {
                crate::optimise::evaluate::Status::Ok => "feasible".to_string(),
                _ => format!("**{}**", e.reason),
            },
            vars.join(", ")
        );
    }
    s.push('\n');
    s
}

//! The report's section on the `tune` task: each design's controller as given and as fitted.

use super::numbers::sig;
use crate::optimise::tune::TunedDesign;
use crate::study::Study;
use std::fmt::Write as _;

/// The section: per design the variables as given and tuned, and the figures of both.
pub fn section(given: &Study, designs: &[TunedDesign]) -> String {
    let keys: Vec<String> = given.variables.iter().map(|v| v.key.clone()).collect();
    let robust =
        given.tune.as_ref().is_some_and(|t| crate::study::checks::tune::is_robust(t, given.uncertainty.as_ref()));
    let mut s = String::from("## Tuned controllers\n\n");
    let _ = writeln!(
        s,
        "Each design's controller fitted by the optimiser with its hardware as given (`tune.csv`, `tune.json`, every candidate in `tune/<design>/evaluations.csv`): the load error{} under the pressure, cavitation, stroke and whole-loop damping constraints. The tasks below run the tuned designs (`tuned.toml`).\n",
        if robust { ", its statistic over the as-built plants," } else { "" }
    );
    s.push_str("| design | controller | evaluations | load error (m) | load-error peak (m) | peak pressure (bar) | lowest pressure (bar) | least closed-loop damping | (5.4) margin |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for t in designs {
        for (what, e) in [("as given", t.start()), ("tuned", t.best())] {
            let Some(m) = e.and_then(|e| e.metrics) else { continue };
            let what = if what == "tuned" && !t.feasible && t.relaxed.is_empty() {
                "tuned (**no feasible controller: the least-violating one**)".to_string()
            } else if what == "tuned" && !t.feasible {
                format!(
                    "tuned (**no feasible controller: no candidate meets the {} constraint; the best meeting every other**)",
                    t.relaxed.join(", ")
                )
            } else {
                what.to_string()
            };
            let _ = writeln!(
                s,
                "| {} | {what} | {} | {} | {} | {} | {} | {} | {} |",
                t.design,
                t.outcome.rows.len(),
                sig(m.load_error_m, 4),
                sig(m.load_error_peak_m, 4),
                sig(m.peak_pressure_bar, 4),
                sig(m.min_pressure_bar, 4),
                sig(m.loop_damping_ratio, 3),
                sig(m.stability_margin, 3),
            );
        }
    }
    s.push_str("\n| design | key | as given | tuned | bounds |\n| --- | --- | --- | --- | --- |\n");
    for t in designs {
        let start = t.start().map(|e| e.x.clone()).unwrap_or_default();
        for (i, (k, v)) in keys.iter().zip(&given.variables).enumerate() {
            let _ = writeln!(
                s,
                "| {} | `{k}` | {} | {} | {} … {} |",
                t.design,
                start.get(i).map_or("–".into(), |x| sig(*x, 4)),
                sig(t.chosen[i], 4),
                sig(v.min, 4),
                sig(v.max, 4)
            );
        }
    }
    s.push('\n');
    for t in designs {
        if let Some(v) = &t.outcome.validation {
            let _ = writeln!(s, "**{}**\n", t.design);
            s.push_str(&super::uncertainty::validation_section(v, &keys));
        }
    }
    s
}

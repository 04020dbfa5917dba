//! What a study asks for: `simulate` and `inspect`, and `run` doing the study's task list.

pub mod inspect;
pub mod optimise;
pub mod simulate;
pub mod size;

use crate::output::{json_bytes, write_atomic};
use crate::study::Study;
use crate::study::schema::Task;
use std::path::Path;

/// Runs every task of the study into `out`. Returns the lines to print.
pub fn run_all(study: &Study, out: &Path, progress: bool) -> Result<Vec<String>, String> {
    let mut lines = Vec::new();
    for task in &study.meta.tasks {
        match task {
            Task::Inspect => {
                let v = inspect::inspect(study)?;
                write_atomic(&out.join("inspect.json"), &json_bytes(&v))
                    .map_err(|e| format!("{}: {e}", out.display()))?;
                lines.push(format!("inspect: {}", out.join("inspect.json").display()));
            }
            Task::Optimise => {
                let opts = crate::optimise::RunOptions { progress, ..Default::default() };
                let (_, l) = optimise::optimise_study(study, out, &opts)?;
                lines.extend(l);
            }
            Task::Size => {
                let sized = crate::sizing::size_study(study)?;
                lines.extend(size::write(out, study, &sized)?);
            }
            Task::Simulate => {
                let runs = simulate::simulate(study, &simulate::Selection::default(), progress)?;
                simulate::write(out, &runs).map_err(|e| format!("{}: {e}", out.display()))?;
                for f in &runs {
                    lines.push(describe(f));
                }
            }
        }
    }
    Ok(lines)
}

/// One line about a run.
pub fn describe(f: &simulate::Finished) -> String {
    let s = &f.result;
    let name = match &f.case {
        Some(c) => format!("{}/{}", f.design, c),
        None => f.design.clone(),
    };
    if !s.stable {
        return format!("{name}: UNSTABLE: {}", s.reason.clone().unwrap_or_default());
    }
    if s.summary.contains_key("load_error_m") {
        format!(
            "{name}: load error {:+.3}/{:+.3} m (rms {:.3}), tip error {:+.3}/{:+.3} m, pump {:.3} kWh, peak {:.0} bar, {:.0} L/min",
            s.summary_f64(&["load_error_m", "max"]),
            s.summary_f64(&["load_error_m", "min"]),
            s.summary_f64(&["load_error_m", "rms"]),
            s.summary_f64(&["tip_error_m", "max"]),
            s.summary_f64(&["tip_error_m", "min"]),
            s.summary_f64(&["pump_energy_kwh"]),
            s.summary_f64(&["peak_pressure_bar"]),
            s.summary_f64(&["peak_flow_lpm"]),
        )
    } else {
        format!(
            "{name}: pump {:.4} kWh, peak {:.1} bar",
            s.summary_f64(&["pump_energy_kwh"]),
            s.summary_f64(&["peak_pressure_bar"])
        )
    }
}

//! What a study asks for: `simulate` and `inspect`, and `run` doing the study's task list.

pub mod bode;
pub mod optimise;
pub mod simulate;
pub mod size;

use crate::output::{json_bytes, write_atomic};
use crate::study::Study;
use crate::study::schema::Task;
use std::path::Path;

/// Runs every task of the study into `out`, then writes the figures and the report. Returns
/// the lines to print.
pub fn run_all(study: &Study, out: &Path, progress: bool) -> Result<Vec<String>, String> {
    let mut lines = Vec::new();
    let (mut runs, mut sized, mut sizing_text, mut optimised) = (None, None, None, None);
    let mut bode_sweeps = None;
    for task in &study.meta.tasks {
        match task {
            Task::Inspect => {
                let v = serde_json::to_value(crate::analysis::inspect(study)?).expect("plain values");
                write_atomic(&out.join("inspect.json"), &json_bytes(&v))
                    .map_err(|e| format!("{}: {e}", out.display()))?;
                lines.push(format!("inspect: {}", out.join("inspect.json").display()));
            }
            Task::Optimise => {
                let opts = crate::optimise::RunOptions { progress, ..Default::default() };
                let (o, l) = optimise::optimise_study(study, out, &opts)?;
                lines.extend(l);
                optimised = Some(o);
            }
            Task::Bode => {
                let s = crate::analysis::frequency::sweep(study)?;
                write_atomic(&out.join("bode.csv"), &bode::csv(&s)).map_err(|e| format!("{}: {e}", out.display()))?;
                lines.push(format!("frequency response: {}", out.join("bode.csv").display()));
                bode_sweeps = Some(s);
            }
            Task::Size => {
                let s = crate::sizing::size_study(study)?;
                lines.extend(size::write(out, study, &s)?);
                sizing_text = Some(size::report_text(&s));
                sized = Some(s);
            }
            Task::Simulate => {
                let r = crate::runs::simulate(study, &crate::runs::Selection::default(), progress)?;
                simulate::write(out, &r).map_err(|e| format!("{}: {e}", out.display()))?;
                for f in &r {
                    lines.push(describe(f));
                }
                runs = Some(r);
            }
        }
    }
    let mut figures = Vec::new();
    if let Some(f) = crate::report::figures::spectrum_figure(out, study)? {
        figures.push(f);
    }
    if let Some(r) = &runs {
        if let Some(f) = crate::report::figures::compare_figure(out, r)? {
            figures.push(f);
        }
        let tip = crate::study::build::tip_table(study, study.simulation.duration_s);
        for f in r {
            figures.extend(crate::report::figures::run_figures(out, f, Some(&tip))?);
        }
    }
    if let Some(o) = &optimised {
        figures.extend(crate::report::figures::optimise_figures(out, o)?);
    }
    if let Some(s) = &bode_sweeps {
        figures.extend(crate::report::figures::bode_figures(out, s)?);
    }
    let parts = crate::report::Parts {
        runs: runs.as_deref(),
        sized: sized.as_deref(),
        sizing_text,
        optimised: optimised.as_ref(),
        figures,
    };
    lines.extend(crate::report::write(out, study, &parts)?);
    Ok(lines)
}

/// One line about a run.
pub fn describe(f: &crate::runs::Finished) -> String {
    let s = &f.result.summary;
    let name = match &f.case {
        Some(c) => format!("{}/{}", f.design, c),
        None => f.design.clone(),
    };
    if !s.stable {
        return format!("{name}: UNSTABLE: {}", s.reason.clone().unwrap_or_default());
    }
    match s.heave() {
        Some(h) => format!(
            "{name}: load error {:+.3}/{:+.3} m (rms {:.3}), tip error {:+.3}/{:+.3} m, pump {:.3} kWh, peak {:.0} bar, {:.0} L/min",
            h.load_error_m.max,
            h.load_error_m.min,
            h.load_error_m.rms,
            h.tip_error_m.max,
            h.tip_error_m.min,
            s.pump_energy_kwh,
            h.peak_pressure_bar,
            h.peak_flow_lpm,
        ),
        None => format!("{name}: pump {:.4} kWh, peak {:.1} bar", s.pump_energy_kwh, s.peak_pressure_bar()),
    }
}

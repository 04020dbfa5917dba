//! `simulate`: the outputs of every run: `timeseries.csv` and `summary.json` per run, and
//! `runs.csv`.

use crate::output::{WriteError, csv_bytes, json_bytes, write_atomic};
use crate::runs::Finished;
use std::path::Path;

/// Writes `timeseries.csv` and `summary.json` of every run, and `runs.csv` with one line per
/// run, under `out`.
pub fn write(out: &Path, runs: &[Finished]) -> Result<(), WriteError> {
    for f in runs {
        let dir = out.join(f.folder());
        write_atomic(&dir.join("timeseries.csv"), &csv_bytes(&f.result.columns, &f.result.rows))?;
        write_atomic(&dir.join("summary.json"), &json_bytes(&f.summary_json()))?;
    }
    let cols = [
        "design",
        "case",
        "stable",
        "tip_error_rms_m",
        "tip_error_min_m",
        "tip_error_max_m",
        "load_error_rms_m",
        "load_error_min_m",
        "load_error_max_m",
        "pump_energy_kwh",
        "mean_pump_power_kw",
        "peak_pressure_bar",
        "peak_flow_lpm",
        "energy_closure_error",
    ];
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(cols).expect("in-memory");
    for f in runs {
        let s = &f.result.summary;
        let n = |v: f64| crate::output::format_number(v);
        let (tip, load) = match s.heave() {
            Some(h) => {
                let e = |x: &crate::system::stats::Extremes| [n(x.rms), n(x.min), n(x.max)];
                (e(&h.tip_error_m), e(&h.load_error_m))
            }
            None => (Default::default(), Default::default()),
        };
        let mut rec = vec![f.design.clone(), f.case.clone().unwrap_or_default(), s.stable.to_string()];
        rec.extend(tip);
        rec.extend(load);
        rec.extend([
            n(s.pump_energy_kwh),
            n(s.mean_pump_power_kw),
            n(s.peak_pressure_bar()),
            n(s.peak_flow_lpm()),
            n(s.energy_closure_error),
        ]);
        w.write_record(rec).expect("in-memory");
    }
    write_atomic(&out.join("runs.csv"), &w.into_inner().expect("in-memory"))
}

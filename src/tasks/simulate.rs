//! `simulate`: the outputs of every run: `timeseries.csv` and `summary.json` per run, and
//! `runs.csv`.

use crate::output::parquet::write_parquet;
use crate::output::{WriteError, json_bytes, write_atomic, write_csv};
use crate::runs::Finished;
use crate::study::schema::TimeseriesFormat;
use std::path::Path;

/// Writes the time series (`timeseries.csv` or `timeseries.parquet`, as `format` says) and
/// `summary.json` of every run, and `runs.csv` with one line per run, under `out`. The study's
/// warnings (`key: message`), when it has any, go into every `summary.json` as `study_warnings`.
pub fn write(
    out: &Path,
    runs: &[Finished],
    study_warnings: &[String],
    format: TimeseriesFormat,
) -> Result<(), WriteError> {
    // large outputs take seconds to write: say so on a terminal (hidden elsewhere)
    let rows: usize = runs.iter().map(|f| f.result.rows.len()).sum();
    let bar = indicatif::ProgressBar::new(runs.len() as u64);
    if rows > 200_000 {
        bar.set_style(
            indicatif::ProgressStyle::with_template(&format!(
                "{{spinner}} writing {rows} rows of {}: {{pos}}/{{len}} runs [{{elapsed_precise}}]",
                format.file_name()
            ))
            .unwrap(),
        );
    } else {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    for f in runs {
        let dir = out.join(f.folder());
        let series = dir.join(format.file_name());
        match format {
            TimeseriesFormat::Csv => write_csv(&series, &f.result.columns, &f.result.rows)?,
            TimeseriesFormat::Parquet => write_parquet(&series, &f.result.columns, &f.result.rows)?,
        }
        let mut summary = f.summary_json();
        if !study_warnings.is_empty()
            && let Some(o) = summary.as_object_mut()
        {
            o.insert("study_warnings".into(), study_warnings.into());
        }
        write_atomic(&dir.join("summary.json"), &json_bytes(&summary))?;
        if let Some(u) = &f.spread {
            write_atomic(&dir.join("uncertainty.csv"), &u.csv())?;
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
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
    // with a scatter of seas, which sea each row ran on
    let scattered = runs.iter().any(|f| f.sea.is_some());
    let mut head: Vec<&str> = cols.to_vec();
    if scattered {
        head.insert(2, "sea");
    }
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&head).expect("in-memory");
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
        let mut rec = vec![f.design.clone(), f.case.clone().unwrap_or_default()];
        if scattered {
            rec.push(f.sea.clone().unwrap_or_default());
        }
        rec.push(s.stable.to_string());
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

//! Speed of the figures: every figure of one 30-minute run of the table 6 cylinder (time
//! series decimated to the pixel columns; the CSV keeps every row); and of the time series'
//! writers: one 24 h TMS run (864 001 rows of 15 values) as CSV and as Parquet.

use criterion::{Criterion, criterion_group, criterion_main};
use heavecomp::report::figures;
use heavecomp::runs::{self as simulate, Finished};
use std::hint::black_box;
use std::path::Path;

fn bench(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/compare_table6.toml");
    let text = std::fs::read_to_string(&path).unwrap().replace("duration_s = 300.0", "duration_s = 1800.0");
    let s = heavecomp::study::parse(&path, &text).unwrap();
    let sel = simulate::Selection { design: Some("cylinder".into()), case: Some("lc1-3000m".into()) };
    let runs: Vec<Finished> = simulate::simulate(&s, &sel, false).unwrap();
    let tip = heavecomp::study::build::tip_table(&s, 1800.0);
    let dir = tempfile::tempdir().unwrap();
    let mut g = c.benchmark_group("figures");
    g.sample_size(10);
    g.bench_function("run_figures_30_min", |b| {
        b.iter(|| black_box(figures::run_figures(dir.path(), &runs[0], Some(&tip)).unwrap().len()))
    });
    g.finish();
}

fn timeseries(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/tms_rotational.toml");
    let text = std::fs::read_to_string(&path).unwrap().replace("duration_s = 300.0", "duration_s = 86400.0");
    let s = heavecomp::study::parse(&path, &text).unwrap();
    let sel = simulate::Selection { design: Some("pd-ff-tension".into()), case: None };
    let runs: Vec<Finished> = simulate::simulate(&s, &sel, false).unwrap();
    let r = &runs[0].result;
    let dir = tempfile::tempdir().unwrap();
    let (csv, pq) = (dir.path().join("timeseries.csv"), dir.path().join("timeseries.parquet"));
    let mut g = c.benchmark_group("timeseries_24h");
    g.sample_size(10);
    g.bench_function("csv", |b| b.iter(|| heavecomp::output::write_csv(&csv, &r.columns, &r.rows).unwrap()));
    g.bench_function("parquet", |b| {
        b.iter(|| heavecomp::output::parquet::write_parquet(&pq, &r.columns, &r.rows).unwrap())
    });
    g.finish();
    let size = |p: &Path| std::fs::metadata(p).unwrap().len();
    eprintln!("24 h: {} rows, CSV {} bytes, Parquet {} bytes", r.rows.len(), size(&csv), size(&pq));
}

criterion_group!(benches, bench, timeseries);
criterion_main!(benches);

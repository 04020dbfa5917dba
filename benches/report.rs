//! Speed of the figures: every figure of one 30-minute run of the table 6 cylinder (time
//! series decimated to the pixel columns; the CSV keeps every row).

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

criterion_group!(benches, bench);
criterion_main!(benches);

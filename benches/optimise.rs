//! Speed of the optimiser's inner loop: one batch of 8 candidates of
//! studies/optimise_translational.toml (2 load cases × 3 seas × 300 s each, 48 runs), on one
//! and on two threads (the parallel speed-up), and the bookkeeping around one candidate.

use criterion::{Criterion, criterion_group, criterion_main};
use heavecomp::optimise;
use std::hint::black_box;
use std::path::Path;

fn bench(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/optimise_translational.toml");
    let s = heavecomp::study::load(&path).unwrap();
    let ev = optimise::prepare(&s).unwrap();
    let x0 = optimise::start_point(&ev);
    // eight distinct candidates around the start
    let batch: Vec<Vec<f64>> = (0..8)
        .map(|k| {
            let mut x = x0.clone();
            x[3] += 0.25 * k as f64; // the proportional gain
            x
        })
        .collect();
    let mut g = c.benchmark_group("optimise_translational");
    g.sample_size(10);
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        g.bench_function(format!("8_candidates_{threads}_threads"), |b| {
            b.iter(|| pool.install(|| black_box(ev.evaluate_all(&batch).len())))
        });
    }
    g.bench_function("candidate_study_from_document", |b| b.iter(|| black_box(ev.study(&x0).unwrap().designs.len())));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

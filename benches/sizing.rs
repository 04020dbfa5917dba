//! Speed of the sizing: one convex solve (two clarabel solves: least power, then least flow at
//! that power), and the whole sizing of the table 6 and 7 studies (requirements from the sea,
//! classical sizing, accumulator with the real-gas model, convex sizing).

use criterion::{Criterion, criterion_group, criterion_main};
use heavecomp::sizing;
use std::hint::black_box;
use std::path::Path;

fn bench(c: &mut Criterion) {
    let load =
        |f: &str| heavecomp::study::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("studies").join(f)).unwrap();
    let s6 = load("sizing_table6.toml");
    let s7 = load("sizing_table7.toml");
    let sized = sizing::size_study(&s6).unwrap();
    let d = &s6.designs[0];
    let input = sizing::convex_input(d, d.sizing.as_ref().unwrap(), &sized[0].classical);
    c.bench_function("convex_solve_cylinder", |b| b.iter(|| black_box(sizing::convex::solve(&input).unwrap().power_w)));
    c.bench_function("size_study_table6", |b| b.iter(|| black_box(sizing::size_study(&s6).unwrap().len())));
    c.bench_function("size_study_table7_accumulator", |b| b.iter(|| black_box(sizing::size_study(&s7).unwrap().len())));
}

criterion_group!(benches, bench);
criterion_main!(benches);

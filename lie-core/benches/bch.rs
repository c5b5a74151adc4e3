//! Benchmarks of the exact algebra engine: basis enumeration and BCH to high degree.
//! Run: `cargo bench -p lie-core --bench bch`.

use criterion::{criterion_group, criterion_main, Criterion};
use lie_core::{bch, Basis, BasisKind};
use std::hint::black_box;
use std::time::Duration;

fn bases(c: &mut Criterion) {
    let mut g = c.benchmark_group("basis");
    g.sample_size(10).measurement_time(Duration::from_secs(3));
    g.bench_function("hall m=2 k=20", |b| {
        b.iter(|| Basis::new(BasisKind::Hall, 2, black_box(20)).unwrap())
    });
    g.bench_function("lyndon m=2 k=20", |b| {
        b.iter(|| Basis::new(BasisKind::Lyndon, 2, black_box(20)).unwrap())
    });
    g.finish();
}

fn bch_series(c: &mut Criterion) {
    let mut g = c.benchmark_group("bch");
    g.sample_size(10).measurement_time(Duration::from_secs(5));
    for k in [10usize, 16, 20] {
        g.bench_function(format!("lyndon m=2 k={k}"), |b| {
            b.iter(|| bch::bch(2, black_box(k), BasisKind::Lyndon).unwrap())
        });
    }
    for k in [10usize, 14, 16] {
        g.bench_function(format!("hall m=2 k={k}"), |b| {
            b.iter(|| bch::bch(2, black_box(k), BasisKind::Hall).unwrap())
        });
    }
    g.bench_function("lyndon m=3 k=10", |b| {
        b.iter(|| bch::bch(3, black_box(10), BasisKind::Lyndon).unwrap())
    });
    g.finish();
}

/// End to end as `strata bch` runs it: compute, then stream the table (text and the JSON of
/// DESIGN.md §4) into a sink.
fn bch_written(c: &mut Criterion) {
    use lie_core::lie_series::{write_series, SeriesFormat};
    let mut g = c.benchmark_group("bch+write");
    g.sample_size(10).measurement_time(Duration::from_secs(5));
    for k in [16usize, 20] {
        let z = bch::bch(2, k, BasisKind::Lyndon).unwrap();
        for (name, format) in [("text", SeriesFormat::Text), ("json", SeriesFormat::Json)] {
            g.bench_function(format!("write only lyndon m=2 k={k} {name}"), |b| {
                b.iter(|| write_series(&z, false, format, &mut std::io::sink()).unwrap())
            });
        }
        g.bench_function(format!("compute+json lyndon m=2 k={k}"), |b| {
            b.iter(|| {
                let z = bch::bch(2, black_box(k), BasisKind::Lyndon).unwrap();
                write_series(&z, false, SeriesFormat::Json, &mut std::io::sink()).unwrap()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bases, bch_series, bch_written);
criterion_main!(benches);

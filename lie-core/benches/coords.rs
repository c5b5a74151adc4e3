//! Benchmarks of Philip Hall coordinates: deriving ḣ = A(h) v, and real-input synthesis.
//! Run: `cargo bench -p lie-core --bench coords`.

use criterion::{criterion_group, criterion_main, Criterion};
use lie_core::coords::backward_ode;
use lie_core::synthesis::{realize, realize_newton};
use lie_core::tensor::TensorAlgebra;
use lie_core::BasisKind;
use std::hint::black_box;
use std::time::Duration;

fn derive(c: &mut Criterion) {
    let mut g = c.benchmark_group("backward_ode");
    g.sample_size(10).measurement_time(Duration::from_secs(3));
    for (m, k) in [(2usize, 4usize), (2, 6), (2, 7), (2, 10), (3, 6)] {
        g.bench_function(format!("m={m} k={k}"), |b| {
            b.iter(|| backward_ode(m, black_box(k), BasisKind::Hall).unwrap())
        });
    }
    g.finish();
}

fn synthesize(c: &mut Criterion) {
    let mut g = c.benchmark_group("synthesis");
    g.sample_size(20).measurement_time(Duration::from_secs(3));
    for (m, k) in [(2usize, 3usize), (2, 6), (3, 4)] {
        let t = TensorAlgebra::new(m, k, BasisKind::Hall).unwrap();
        let z: Vec<f64> = (0..t.basis().len())
            .map(|i| ((i as f64) * 0.7).sin())
            .collect();
        g.bench_function(format!("commutator m={m} k={k}"), |b| {
            b.iter(|| realize(&t, black_box(&z)).unwrap())
        });
    }
    let t = TensorAlgebra::new(2, 3, BasisKind::Hall).unwrap();
    let z = [0.3, -0.2, 0.5, 0.1, -0.4];
    g.bench_function("newton m=2 k=3", |b| {
        b.iter(|| realize_newton(&t, black_box(&z)).unwrap())
    });
    g.finish();
}

criterion_group!(benches, derive, synthesize);
criterion_main!(benches);

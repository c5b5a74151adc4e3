//! Generated code against the interpreted tape, on the same system and outputs.
//! Run: `cargo bench -p strata-examples --bench generated`.

use criterion::{criterion_group, criterion_main, Criterion};
use lie_core::eval::{InterpretedSystem, SystemEval};
use lie_core::system::System;
use std::hint::black_box;
use strata_examples::{generated_systems, DEGREE};

fn compare(c: &mut Criterion) {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut g = c.benchmark_group("extended");
    g.sample_size(30)
        .measurement_time(std::time::Duration::from_secs(2))
        .warm_up_time(std::time::Duration::from_millis(500));
    for (spec, generated) in generated_systems() {
        if ![
            "specs/car_two_trailers.toml",
            "specs/car.toml",
            "specs/chained6.toml",
        ]
        .contains(&spec)
        {
            continue;
        }
        let sys = System::from_file(&root.join(spec)).unwrap();
        let interp = InterpretedSystem::new(&sys, DEGREE).unwrap();
        let n = interp.dim();
        let x: Vec<f64> = (0..n).map(|i| 0.1 + 0.2 * i as f64).collect();
        let p = sys.param_values();
        let name = sys.name().to_string();
        let mut out = vec![0.0; n * interp.extended_len()];
        g.bench_function(format!("{name} generated"), |b| {
            b.iter(|| generated.extended(black_box(&x), &p, &mut out))
        });
        g.bench_function(format!("{name} interpreted"), |b| {
            b.iter(|| interp.extended(black_box(&x), &p, &mut out))
        });
        let mut jac = vec![0.0; n * n * interp.extended_len()];
        g.bench_function(format!("{name} jacobians generated"), |b| {
            b.iter(|| generated.extended_jacobians(black_box(&x), &p, &mut jac))
        });
        g.bench_function(format!("{name} jacobians interpreted"), |b| {
            b.iter(|| interp.extended_jacobians(black_box(&x), &p, &mut jac))
        });
    }
    g.finish();
}

criterion_group!(benches, compare);
criterion_main!(benches);

//! μ* over the 81 grasps the egg plan analyses (`data/egg_grasps.txt`, recorded from the plan):
//! the planner's path (floored primal, dual where its floor is active), the dual alone, and the
//! squeeze certificate at the egg's μ.
//!
//! `cargo bench -p planner --bench grasp`

use criterion::{criterion_group, criterion_main, Criterion};
use planner::grasp::{least_friction_dual, least_friction_with, squeeze, ContactModel};
use std::hint::black_box;

#[path = "data/egg_grasps.rs"]
mod egg_data;
use egg_data::egg_grasps;

fn bench(c: &mut Criterion) {
    let grasps = egg_grasps();
    let mut g = c.benchmark_group("egg_grasps");
    g.bench_function("least_friction", |b| {
        b.iter(|| {
            for gr in &grasps {
                black_box(least_friction_with(black_box(gr), ContactModel::Point).unwrap());
            }
        })
    });
    g.bench_function("dual_only", |b| {
        b.iter(|| {
            for gr in &grasps {
                black_box(least_friction_dual(black_box(gr), ContactModel::Point).unwrap());
            }
        })
    });
    g.bench_function("squeeze_at_0.65", |b| {
        b.iter(|| {
            for gr in &grasps {
                black_box(squeeze(black_box(gr), ContactModel::Point, 0.65).unwrap());
            }
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

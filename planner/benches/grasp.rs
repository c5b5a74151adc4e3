//! μ* over the 81 grasps the egg plan analyses (`data/egg_grasps.txt`, recorded from the plan):
//! the planner's path (floored primal, dual where its floor is active), the dual alone, and the
//! squeeze certificate at the egg's μ.
//!
//! And the whole-hand case: μ* and the squeeze of 10, 30 and 100 contacts in three patches of
//! an ellipsoid (the cone programs), point and soft.
//!
//! `cargo bench -p planner --bench grasp`

use criterion::{criterion_group, criterion_main, Criterion};
use planner::grasp::{least_friction_dual, least_friction_with, squeeze, Contact, ContactModel};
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

/// `k` contacts in three patches of an ellipsoid with axes (1, 0.6, 0.4) (fingertips and
/// links of a whole hand on three sides), inward normals.
fn patches(k: usize) -> Vec<Contact> {
    let centres = [(0.0f64, 0.0f64), (2.2, 0.3), (4.1, -0.3)];
    let ax = [1.0, 0.6, 0.4];
    (0..k)
        .map(|i| {
            let (a0, z0) = centres[i % 3];
            let jitter = |j: usize| ((i * 7 + j * 13) % 11) as f64 / 11.0 - 0.5;
            let a = a0 + 0.5 * jitter(0);
            let z = (z0 + 0.5 * jitter(1)).clamp(-0.95, 0.95);
            let r = (1.0 - z * z).sqrt();
            let u = [r * a.cos(), r * a.sin(), z];
            let p = [0, 1, 2].map(|j| ax[j] * u[j]);
            let g = [0, 1, 2].map(|j| p[j] / (ax[j] * ax[j]));
            let l = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
            Contact {
                p,
                n: g.map(|v| -v / l),
            }
        })
        .collect()
}

fn many_contacts(c: &mut Criterion) {
    let mut g = c.benchmark_group("whole_hand");
    g.sample_size(20);
    for k in [10, 30, 100] {
        let contacts = patches(k);
        for (name, model) in [
            ("point", ContactModel::Point),
            ("soft", ContactModel::Soft { torsion: 0.05 }),
        ] {
            g.bench_function(format!("mu_star_{name}_{k}"), |b| {
                b.iter(|| black_box(least_friction_with(black_box(&contacts), model).unwrap()))
            });
        }
        let mu = least_friction_with(&contacts, ContactModel::Point)
            .unwrap()
            .0;
        g.bench_function(format!("squeeze_point_{k}"), |b| {
            b.iter(|| black_box(squeeze(black_box(&contacts), ContactModel::Point, 1.5 * mu)))
        });
    }
    g.finish();
}

criterion_group!(benches, bench, many_contacts);
criterion_main!(benches);

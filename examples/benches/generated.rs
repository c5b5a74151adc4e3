//! Generated code against the interpreted tape, on the same system and outputs.
//! Run: `cargo bench -p strata-examples --bench generated`.

use criterion::{criterion_group, criterion_main, Criterion};
use lie_core::eval::{InterpretedSystem, SystemEval};
use lie_core::system::System;
use std::hint::black_box;
use strata_examples::{degree_of, generated_systems};

fn compare(c: &mut Criterion) {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut g = c.benchmark_group("extended");
    g.sample_size(30)
        .measurement_time(std::time::Duration::from_secs(2))
        .warm_up_time(std::time::Duration::from_millis(500));
    let mut systems: Vec<(&str, Box<dyn SystemEval>)> = generated_systems()
        .into_iter()
        .filter(|(spec, _)| {
            [
                "specs/car_two_trailers.toml",
                "specs/car.toml",
                "specs/chained6.toml",
            ]
            .contains(spec)
        })
        .collect();
    // issue 4's reference: the degree-3 bracket set of the car with two trailers
    systems.push((
        "specs/car_two_trailers.toml",
        Box::new(strata_examples::car_two_trailers_degree3::CarTwoTrailers),
    ));
    for (spec, generated) in systems {
        let sys = System::from_file(&root.join(spec)).unwrap();
        let interp = InterpretedSystem::new(&sys, degree_of(generated.as_ref())).unwrap();
        let n = interp.dim();
        let x: Vec<f64> = (0..n).map(|i| 0.1 + 0.2 * i as f64).collect();
        let p = sys.param_values();
        let name = format!("{} k{}", sys.name(), degree_of(generated.as_ref()));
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
    // the baseline copy alone (what a default build ran before the run-time dispatch), for
    // the car with two trailers at degrees 3 and 4, beside the dispatched method above
    let x: Vec<f64> = (0..5).map(|i| 0.1 + 0.2 * i as f64).collect();
    let p = [1.0, 1.0];
    let mut out = vec![0.0; 5 * 8];
    g.bench_function("car_two_trailers k3 baseline copy", |b| {
        b.iter(|| {
            strata_examples::car_two_trailers_degree3::CarTwoTrailers::extended_kernel(
                black_box(&x),
                &p,
                &mut out,
            )
        })
    });
    g.bench_function("car_two_trailers k4 baseline copy", |b| {
        b.iter(|| {
            strata_examples::car_two_trailers::CarTwoTrailers::extended_kernel(
                black_box(&x),
                &p,
                &mut out,
            )
        })
    });
    #[cfg(target_arch = "x86_64")]
    if is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") {
        use strata_examples::car_two_trailers::CarTwoTrailers as K4;
        use strata_examples::car_two_trailers_degree3::CarTwoTrailers as K3;
        // SAFETY (both): the features were detected just above
        g.bench_function("car_two_trailers k3 avx2 copy", |b| {
            b.iter(|| unsafe { K3::extended_avx2(black_box(&x), &p, &mut out) })
        });
        g.bench_function("car_two_trailers k4 avx2 copy", |b| {
            b.iter(|| unsafe { K4::extended_avx2(black_box(&x), &p, &mut out) })
        });
    }
    // a batch of 64 states through `extended_batch` (four per step in vector lanes): divide by
    // 64 for the time per state; then one call and the batch at angles past π/4 (θ0 = 2.5,
    // θ0 − θ1 = 1.8, θ1 − θ2 = 1.6), where the sines and cosines are reduced
    // (`lie_core::trig`), beside `casadi_brackets.py --state 0.1,0.3,2.5,0.7,-0.9`
    let wide = [0.1, 0.3, 2.5, 0.7, -0.9];
    let states = |x: &[f64]| -> Vec<f64> {
        (0..64 * 5)
            .map(|i| x[i % 5] + 1e-3 * (i / 5) as f64)
            .collect()
    };
    let mut batch = vec![0.0; 64 * 5 * 8];
    let cars: [(&str, &dyn SystemEval); 2] = [
        (
            "k3",
            &strata_examples::car_two_trailers_degree3::CarTwoTrailers,
        ),
        ("k4", &strata_examples::car_two_trailers::CarTwoTrailers),
    ];
    for (label, at) in [("", &x[..]), (", wide angles", &wide[..])] {
        let xs = states(at);
        for (k, car) in cars {
            // one call at the benchmark state is `{k} generated` above
            if !label.is_empty() {
                g.bench_function(format!("car_two_trailers {k} generated{label}"), |b| {
                    b.iter(|| car.extended(black_box(at), &p, &mut out))
                });
            }
            g.bench_function(format!("car_two_trailers {k} batch of 64{label}"), |b| {
                b.iter(|| car.extended_batch(black_box(&xs), &p, &mut batch))
            });
        }
    }
    // the same three pairs by `lie_core::trig`: one `sin_cos_lanes` of four compiled for the
    // baseline and with AVX2, and three scalar `sin_cos`; at the benchmark state and at wide
    // angles
    for (label, x) in [("", x.clone()), (", wide angles", wide.to_vec())] {
        g.bench_function(format!("car_two_trailers trig floor{label}"), |b| {
            b.iter(|| black_box(trig_platform(black_box(&x))))
        });
        g.bench_function(format!("car_two_trailers trig strata lanes{label}"), |b| {
            b.iter(|| black_box(trig_lanes(black_box(&x))))
        });
        #[cfg(target_arch = "x86_64")]
        if is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") {
            g.bench_function(
                format!("car_two_trailers trig strata lanes avx2{label}"),
                |b| {
                    // SAFETY: the features were detected just above
                    b.iter(|| black_box(unsafe { trig_lanes_avx2(black_box(&x)) }))
                },
            );
        }
        g.bench_function(format!("car_two_trailers trig strata scalar{label}"), |b| {
            b.iter(|| black_box(trig_scalar(black_box(&x))))
        });
    }
    g.finish();
}

/// The three angles of the car with two trailers' sines and cosines.
fn angles(x: &[f64]) -> [f64; 3] {
    [x[2], x[2] - x[3], x[3] - x[4]]
}

/// Their sines and cosines by the platform's `sin_cos` (what CasADi's C calls).
#[inline(never)]
fn trig_platform(x: &[f64]) -> [f64; 6] {
    let [a, b, c] = angles(x).map(f64::sin_cos);
    [a.0, a.1, b.0, b.1, c.0, c.1]
}

/// By `lie_core::trig::sin_cos`, one angle at a time.
#[inline(never)]
fn trig_scalar(x: &[f64]) -> [f64; 6] {
    let [a, b, c] = angles(x).map(lie_core::trig::sin_cos);
    [a.0, a.1, b.0, b.1, c.0, c.1]
}

/// By one `lie_core::trig::sin_cos_lanes` of four, as the generated code calls it.
#[inline(never)]
fn trig_lanes(x: &[f64]) -> [f64; 6] {
    let [a, b, c] = angles(x);
    let (s, k) = lie_core::trig::sin_cos_lanes([a, b, c, 0.0]);
    [s[0], k[0], s[1], k[1], s[2], k[2]]
}

/// [`trig_lanes`] compiled with AVX2 and FMA, as the generated code's dispatched copy.
///
/// # Safety
/// The CPU must have AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn trig_lanes_avx2(x: &[f64]) -> [f64; 6] {
    let [a, b, c] = angles(x);
    let (s, k) = lie_core::trig::sin_cos_lanes([a, b, c, 0.0]);
    [s[0], k[0], s[1], k[1], s[2], k[2]]
}

criterion_group!(benches, compare, plans, scaling);
criterion_main!(benches);

/// Plan + verify (the planner's own simulation of the real inputs), generated against interpreted.
fn plans(c: &mut Criterion) {
    use planner::plan::{Planner, PlannerConfig};
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut g = c.benchmark_group("plan");
    g.sample_size(10)
        .measurement_time(std::time::Duration::from_secs(3))
        .warm_up_time(std::time::Duration::from_millis(500));
    let cases: Vec<(&str, Vec<f64>, usize)> = vec![
        ("specs/unicycle.toml", vec![0.3, 0.4, 0.2], 4),
        ("specs/brockett.toml", vec![1.0, -0.5, 0.7], 1),
        ("specs/chained4.toml", vec![1.0, 0.5, -0.3, 0.2], 1),
        ("specs/chained5.toml", vec![0.5, -0.5, 0.2, 0.1, -0.1], 1),
        (
            "specs/chained6.toml",
            vec![0.3, -0.2, 0.1, 0.2, -0.1, 0.05],
            1,
        ),
        ("specs/model3.toml", vec![1.0, 2.0, 4.0, 5.0, 12.0], 1),
        ("specs/car.toml", vec![0.5, 0.2, 0.1, 0.0], 8),
        ("specs/ball_plate.toml", vec![0.2, -0.1, 0.1, 1.5, 0.1], 4),
        (
            "specs/car_one_trailer.toml",
            vec![0.2, 0.1, 0.1, 0.0, 0.05],
            16,
        ),
        (
            "specs/car_two_trailers.toml",
            vec![0.2, 0.1, 0.1, 0.05, 0.0],
            24,
        ),
    ];
    for (spec, goal, segments) in cases {
        let (_, generated) = generated_systems()
            .into_iter()
            .find(|(s, _)| *s == spec)
            .unwrap();
        let sys = System::from_file(&root.join(spec)).unwrap();
        let interp = InterpretedSystem::new(&sys, degree_of(generated.as_ref())).unwrap();
        let p = sys.param_values();
        let mut from = vec![0.0; goal.len()];
        if spec.contains("ball_plate") {
            from[3] = std::f64::consts::FRAC_PI_2; // away from the Euler-angle singularity
        }
        let config = PlannerConfig {
            segments,
            ..Default::default()
        };
        let name = sys.name().to_string();
        let pg = Planner::new(generated.as_ref(), &p, config.clone()).unwrap();
        let pi = Planner::new(&interp, &p, config).unwrap();
        g.bench_function(format!("{name} generated"), |b| {
            b.iter(|| pg.plan(black_box(&from), &goal).unwrap())
        });
        g.bench_function(format!("{name} interpreted"), |b| {
            b.iter(|| pi.plan(black_box(&from), &goal).unwrap())
        });
    }
    g.finish();
}

/// Time and segment count of one plan against the bracket degree, chained forms (interpreted).
fn scaling(c: &mut Criterion) {
    use planner::plan::{Planner, PlannerConfig};
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut g = c.benchmark_group("scaling");
    g.sample_size(10)
        .measurement_time(std::time::Duration::from_secs(2))
        .warm_up_time(std::time::Duration::from_millis(300));
    for (spec, goal) in [
        ("chained4", vec![1.0, 0.5, -0.3, 0.2]),
        ("chained5", vec![0.5, -0.5, 0.2, 0.1, -0.1]),
        ("chained6", vec![0.3, -0.2, 0.1, 0.2, -0.1, 0.05]),
    ] {
        let sys = System::from_file(&root.join(format!("specs/{spec}.toml"))).unwrap();
        for k in goal.len() - 1..=6 {
            let interp = InterpretedSystem::new(&sys, k).unwrap();
            let planner = Planner::new(
                &interp,
                &[],
                PlannerConfig {
                    segments: 1,
                    ..Default::default()
                },
            )
            .unwrap();
            let from = vec![0.0; goal.len()];
            let plan = planner.plan(&from, &goal).unwrap();
            eprintln!(
                "{spec} degree {k}: {} segments, error {:.1e}",
                plan.segments.len(),
                plan.error
            );
            g.bench_function(format!("{spec} degree {k}"), |b| {
                b.iter(|| planner.plan(black_box(&from), &goal).unwrap())
            });
        }
    }
    g.finish();
}

//! One field evaluation, generated against interpreted, next to two lower bounds no code for
//! the same outputs can beat: the transcendental calls alone (the car with two trailers, degree
//! 3: `sin_cos` of θ0, θ0 − θ1, θ1 − θ2) and the output write alone (the egg hand's 18 × 18
//! field matrix). Min of 15 batches of 20 000 calls.
//!
//! `cargo run --release -p strata-examples --example eval_floor`

use lie_core::eval::{InterpretedSystem, SystemEval};
use lie_core::system::System;
use std::hint::black_box;
use std::time::Instant;

/// Nanoseconds per call of `f`: the least over 15 batches.
fn ns_per_call(f: &mut dyn FnMut()) -> f64 {
    (0..15)
        .map(|_| {
            let t0 = Instant::now();
            for _ in 0..20_000 {
                f();
            }
            t0.elapsed().as_secs_f64() / 20_000.0 * 1e9
        })
        .fold(f64::INFINITY, f64::min)
}

fn report(what: &str, generated: f64, interpreted: f64, floor: f64, floor_what: &str) {
    println!(
        "{what}: generated {generated:.1} ns, interpreted {interpreted:.1} ns ({:.1}x); \
         {floor_what} alone {floor:.1} ns (at most {:.1}x for any generated code)",
        interpreted / generated,
        interpreted / floor
    );
}

fn main() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    // car with two trailers, brackets to degree 3
    let sys = System::from_file(&root.join("specs/car_two_trailers.toml")).unwrap();
    let interp = InterpretedSystem::new(&sys, 3).unwrap();
    let generated = strata_examples::car_two_trailers_degree3::CarTwoTrailers;
    let (x, p) = ([0.1, 0.3, 0.5, 0.7, 0.9], sys.param_values());
    let mut out = vec![0.0; 5 * interp.extended_len()];
    let g = ns_per_call(&mut || generated.extended(black_box(&x), &p, &mut out));
    let i = ns_per_call(&mut || interp.extended(black_box(&x), &p, &mut out));
    let mut trig = [0.0f64; 6];
    let floor = ns_per_call(&mut || {
        let x = black_box(&x);
        let (a, b) = x[2].sin_cos();
        let (c, d) = (x[2] - x[3]).sin_cos();
        let (e, f) = (x[3] - x[4]).sin_cos();
        trig = [a, b, c, d, e, f];
        black_box(&trig);
    });
    report(
        "car with two trailers, extended system (degree 3)",
        g,
        i,
        floor,
        "three sin_cos",
    );
    // the egg hand's fields (all strata): an 18 × 18 matrix, mostly constant
    for (spec, strata, _) in strata_examples::generated_stratified() {
        if !spec.contains("egg") {
            continue;
        }
        let sys = lie_codegen::load(&root.join(spec))
            .unwrap()
            .system()
            .unwrap();
        let interp = InterpretedSystem::new(&sys, 1).unwrap();
        let n = interp.dim();
        let x: Vec<f64> = (0..n).map(|i| 0.05 + 0.03 * i as f64).collect();
        let p = sys.param_values();
        let mut out = vec![0.0; n * interp.inputs()];
        let g = ns_per_call(&mut || strata.fields(black_box(&x), &p, &mut out));
        let i = ns_per_call(&mut || interp.fields(black_box(&x), &p, &mut out));
        let floor = ns_per_call(&mut || black_box(&mut out[..]).fill(0.0));
        report(
            "egg hand, fields (18 x 18)",
            g,
            i,
            floor,
            "writing the 324 entries",
        );
    }
}

//! Every generated system agrees with the interpreted evaluation of its spec.

use lie_core::eval::{InterpretedSystem, SystemEval};
use lie_core::system::System;
use strata_examples::{degree_of, generated_systems};

fn pseudo_random(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    (0..n)
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 * 1.6 - 0.8
        })
        .collect()
}

/// `generated` and `interp` agree on every output at 50 pseudo-random states.
fn agree(spec: &str, generated: &dyn SystemEval, interp: &dyn SystemEval, p: &[f64]) {
    let (n, s, m, c) = (
        interp.dim(),
        interp.extended_len(),
        interp.inputs(),
        interp.constraints_len(),
    );
    assert_eq!(
        (
            generated.dim(),
            generated.extended_len(),
            generated.inputs(),
            generated.constraints_len()
        ),
        (n, s, m, c),
        "{spec}"
    );
    // the constant-field flags agree, and a field flagged constant is the same everywhere
    let (mut g0, mut g1) = (vec![0.0; n * m], vec![0.0; n * m]);
    interp.fields(&pseudo_random(n, 101), p, &mut g0);
    interp.fields(&pseudo_random(n, 102), p, &mut g1);
    for j in 0..m {
        assert_eq!(
            generated.field_is_constant(j),
            interp.field_is_constant(j),
            "{spec}: field {j} constant?"
        );
        if interp.field_is_constant(j) {
            assert_eq!(
                g0[j * n..(j + 1) * n],
                g1[j * n..(j + 1) * n],
                "{spec}: field {j}"
            );
        }
    }
    for seed in 0..50 {
        let x = pseudo_random(n, seed + 1);
        // each field alone equals its column of all fields, generated and interpreted
        let mut all = vec![0.0; n * m];
        interp.fields(&x, p, &mut all);
        for j in 0..m {
            for e in [generated, interp] {
                let mut col = vec![f64::NAN; n];
                e.field(j, &x, p, &mut col);
                for (i, (u, v)) in col.iter().zip(&all[j * n..(j + 1) * n]).enumerate() {
                    let ok = (u - v).abs() <= 1e-12 * (1.0 + v.abs());
                    assert!(ok, "{spec} field {j}[{i}] at {x:?}: {u} vs {v}");
                }
            }
        }
        type Eval = fn(&dyn SystemEval, &[f64], &[f64], &mut [f64]);
        let cases: [(&str, usize, Eval); 5] = [
            ("fields", n * m, |e, x, p, o| e.fields(x, p, o)),
            ("extended", n * s, |e, x, p, o| e.extended(x, p, o)),
            ("jacobians", n * n * s, |e, x, p, o| {
                e.extended_jacobians(x, p, o)
            }),
            ("constraints", c, |e, x, p, o| e.constraints(x, p, o)),
            ("gradients", n * c, |e, x, p, o| {
                e.constraint_gradients(x, p, o)
            }),
        ];
        for (what, len, f) in cases {
            // stale contents (NaN) must be overwritten: every entry is written on every call
            let (mut a, mut b) = (vec![f64::NAN; len], vec![f64::NAN; len]);
            f(generated, &x, p, &mut a);
            f(interp, &x, p, &mut b);
            for (i, (u, v)) in a.iter().zip(&b).enumerate() {
                let ok = (u - v).abs() <= 1e-12 * (1.0 + v.abs());
                assert!(
                    ok,
                    "{spec} {what}[{i}] at {x:?}: generated {u} vs interpreted {v}"
                );
            }
        }
    }
}

#[test]
fn generated_matches_interpreted_on_random_states() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    for (spec, generated) in generated_systems() {
        let sys = System::from_file(&root.join(spec)).unwrap();
        let interp = InterpretedSystem::new(&sys, degree_of(generated.as_ref())).unwrap();
        agree(spec, generated.as_ref(), &interp, &sys.param_values());
    }
}

#[test]
fn degree3_car_with_two_trailers_matches_interpreted() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let sys = System::from_file(&root.join("specs/car_two_trailers.toml")).unwrap();
    let interp = InterpretedSystem::new(&sys, 3).unwrap();
    let generated = strata_examples::car_two_trailers_degree3::CarTwoTrailers;
    assert_eq!(degree_of(&generated), 3);
    agree(
        "car_two_trailers (degree 3)",
        &generated,
        &interp,
        &sys.param_values(),
    );
}

#[test]
fn generated_strata_and_extended_systems_match_interpreted() {
    // stratified specs and hand specs: the strata's fields and constraints, and the stratified
    // extended system (parameters: the spec's, then the lift height)
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    for (spec, strata, ext) in strata_examples::generated_stratified() {
        let sys = lie_codegen::load(&root.join(spec))
            .unwrap()
            .system()
            .unwrap();
        let interp = InterpretedSystem::new(&sys, 1).unwrap();
        agree(spec, strata.as_ref(), &interp, &sys.param_values());
        let extension = lie_core::stratified::StratifiedExtension::new(&sys, None).unwrap();
        let ie = InterpretedSystem::new(&extension.system, degree_of(ext.as_ref())).unwrap();
        agree(spec, ext.as_ref(), &ie, &extension.system.param_values());
    }
}

/// The two compiled copies of a generated evaluation (the baseline kernel, and the AVX2 + FMA
/// one the methods run on CPUs that have them) give the same bits, so plans do not depend on
/// the CPU they are made on.
#[test]
fn both_cpu_copies_give_the_same_bits() {
    #[cfg(target_arch = "x86_64")]
    {
        if !(is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma")) {
            eprintln!("this CPU has no AVX2 + FMA: only the baseline copy runs here");
            return;
        }
        macro_rules! same_bits {
            ($($ty:ty, $n:expr, $s:expr, $np:expr);* $(;)?) => {$(
                for seed in 0..200 {
                    let x = pseudo_random($n, seed + 7);
                    let p = pseudo_random($np, seed + 900);
                    let (mut a, mut b) = (vec![0.0; $n * $s], vec![0.0; $n * $s]);
                    <$ty>::extended_kernel(&x, &p, &mut a);
                    // SAFETY: the features were detected above
                    unsafe { <$ty>::extended_avx2(&x, &p, &mut b) };
                    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                    assert_eq!(bits(&a), bits(&b), "{}: seed {seed}", stringify!($ty));
                    let (mut ja, mut jb) = (vec![0.0; $s * $n * $n], vec![0.0; $s * $n * $n]);
                    <$ty>::extended_jacobians_kernel(&x, &p, &mut ja);
                    // SAFETY: as above
                    unsafe { <$ty>::extended_jacobians_avx2(&x, &p, &mut jb) };
                    assert_eq!(bits(&ja), bits(&jb), "{} Jacobians: seed {seed}", stringify!($ty));
                }
            )*};
        }
        use strata_examples::car_two_trailers::CarTwoTrailers as Degree4;
        use strata_examples::car_two_trailers_degree3::CarTwoTrailers as Degree3;
        use strata_examples::egg_hand::EggHandExtended;
        same_bits!(
            Degree3, Degree3::DIM, Degree3::BRACKETS.len(), Degree3::PARAMS;
            Degree4, Degree4::DIM, Degree4::BRACKETS.len(), Degree4::PARAMS;
            EggHandExtended, EggHandExtended::DIM, EggHandExtended::BRACKETS.len(), EggHandExtended::PARAMS;
        );
    }
}

/// A batch evaluation (four states per step in vector lanes, the rest one at a time) gives, for
/// every state, the bits `extended` gives for it alone — generated systems, hands and the
/// trait's default (the interpreted tapes) alike, for batch sizes with and without a remainder.
#[test]
fn batch_evaluation_matches_one_state_at_a_time() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut systems: Vec<(String, Box<dyn SystemEval>)> = generated_systems()
        .into_iter()
        .map(|(spec, g)| (spec.to_string(), g))
        .collect();
    for (spec, strata, ext) in strata_examples::generated_stratified() {
        systems.push((format!("{spec} (strata)"), strata));
        systems.push((format!("{spec} (extended)"), ext));
    }
    let unicycle = System::from_file(&root.join("specs/unicycle.toml")).unwrap();
    systems.push((
        "unicycle (interpreted)".into(),
        Box::new(InterpretedSystem::new(&unicycle, 3).unwrap()),
    ));
    for (name, sys) in &systems {
        let (n, len) = (sys.dim(), sys.dim() * sys.extended_len());
        let p = vec![0.9; sys.params()];
        for k in [0, 1, 3, 4, 5, 9] {
            let xs = pseudo_random(n * k, 31 + k as u64);
            let mut batch = vec![f64::NAN; len * k];
            sys.extended_batch(&xs, &p, &mut batch);
            for i in 0..k {
                let mut one = vec![0.0; len];
                sys.extended(&xs[i * n..(i + 1) * n], &p, &mut one);
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(
                    bits(&batch[i * len..(i + 1) * len]),
                    bits(&one),
                    "{name}: state {i} of {k}"
                );
            }
        }
    }
}

#[test]
#[should_panic(expected = "wrong slice lengths")]
fn a_batch_of_partial_states_is_refused() {
    let mut out = vec![0.0; 100];
    strata_examples::unicycle::Unicycle.extended_batch(&[0.0; 4], &[], &mut out);
}

//! Philip Hall coordinates against independent truth: a brute-force derivation in the truncated
//! associative algebra, numerical integration of the group ODE in the tensor algebra, a real
//! vector-field system whose flow is x(t) = h(t), and exact reproduction by synthesis.

use lie_core::coords::{backward_ode, CoordinateMaps, Kind};
use lie_core::synthesis::{product_coordinates, realize, realize_newton};
use lie_core::tensor::TensorAlgebra;
use lie_core::{BasisKind, LieAlgebra, LieElement, Rational, Series};

/// `e^{h_s B_s} ⋯ e^{h_1 B_1}` with one factor replaced by `B_i e^{h_i B_i}` when `d == Some(i)`.
fn backward_product(alg: &LieAlgebra, h: &[Rational], d: Option<usize>) -> Series {
    let k = alg.basis().degree();
    let mut s = Series::one(k);
    for i in (0..h.len()).rev() {
        let b = Series::from_lie(alg, &LieElement::basis(i, Rational::one()), k);
        let e = b.scaled(&h[i]).exp().unwrap();
        s = &s * &if d == Some(i) { &b * &e } else { e };
    }
    s
}

/// Brute force: Σ_i A_ij(h) ∂S/∂h_i must equal S · B_j for every j (Ṡ = S Σ B_j v_j).
#[test]
fn ode_matches_brute_force_derivation_degrees_3_to_6() {
    for k in 3..=6 {
        let ode = backward_ode(2, k, BasisKind::Hall).unwrap();
        let alg = ode.algebra().clone();
        let s = ode.dim();
        let h: Vec<Rational> = (0..s)
            .map(|i| Rational::new((i as i64 % 5) - 2, 1 + (i as i64 % 3)))
            .collect();
        let base = backward_product(&alg, &h, None);
        let partials: Vec<Series> = (0..s)
            .map(|i| backward_product(&alg, &h, Some(i)))
            .collect();
        for j in 0..s {
            let mut lhs = Series::zero(k);
            for (i, p) in partials.iter().enumerate() {
                let a = ode.entry(i, j).eval(&h);
                lhs = &lhs + &p.scaled(&a);
            }
            let bj = Series::from_lie(&alg, &LieElement::basis(j, Rational::one()), k);
            assert_eq!(lhs, &base * &bj, "k={k}, column {}", j + 1);
        }
    }
}

#[test]
fn sussmann_product_rule_for_real_inputs() {
    // With only the m real inputs acting: B = ad_{B'}^r B'' (r maximal) ⇒ ḣ_B = h_{B'}^r ḣ_{B''} / r!.
    let ode = backward_ode(2, 6, BasisKind::Hall).unwrap();
    let basis = ode.algebra().basis().clone();
    let s = ode.dim();
    let h: Vec<f64> = (0..s).map(|i| 0.3 + 0.1 * i as f64).collect();
    let mut v = vec![0.0; s];
    v[0] = 0.7;
    v[1] = -1.3;
    let mut hdot = vec![0.0; s];
    ode.eval(&h, &v, &mut hdot);
    for e in basis.iter().skip(2) {
        let (left, mut inner) = basis.node(e).children.unwrap();
        let mut r = 1;
        while let Some((l2, rest)) = basis.node(inner).children {
            if l2 != left {
                break;
            }
            r += 1;
            inner = rest;
        }
        let fact: f64 = (1..=r).map(|x| x as f64).product();
        let want = h[left].powi(r) * hdot[inner] / fact;
        assert!(
            (hdot[e] - want).abs() < 1e-12,
            "{}: {} vs {}",
            basis.tree(e),
            hdot[e],
            want
        );
    }
}

fn rk4<F: Fn(f64, &[f64]) -> Vec<f64>>(f: F, x0: &[f64], t1: f64, steps: usize) -> Vec<f64> {
    let dt = t1 / steps as f64;
    let mut x = x0.to_vec();
    for n in 0..steps {
        let t = n as f64 * dt;
        let k1 = f(t, &x);
        let y: Vec<f64> = x.iter().zip(&k1).map(|(a, b)| a + 0.5 * dt * b).collect();
        let k2 = f(t + 0.5 * dt, &y);
        let y: Vec<f64> = x.iter().zip(&k2).map(|(a, b)| a + 0.5 * dt * b).collect();
        let k3 = f(t + 0.5 * dt, &y);
        let y: Vec<f64> = x.iter().zip(&k3).map(|(a, b)| a + dt * b).collect();
        let k4 = f(t + dt, &y);
        for i in 0..x.len() {
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    x
}

fn smooth_inputs(s: usize) -> impl Fn(f64) -> Vec<f64> {
    move |t: f64| {
        (0..s)
            .map(|i| (1.3 * t + i as f64).sin() * (1.0 / (1.0 + i as f64)))
            .collect()
    }
}

/// Integrate ḣ = A(h) v and Ṡ = S Σ B_i v_i independently; compare S(T) with the product of
/// exponentials in backward coordinates — and check that reversing the product fails.
#[test]
fn symbolic_ode_agrees_with_numeric_group_flow() {
    for (m, k) in [(2usize, 4usize), (2, 5), (3, 3)] {
        let ode = backward_ode(m, k, BasisKind::Hall).unwrap();
        let t = TensorAlgebra::new(m, k, BasisKind::Hall).unwrap();
        let s = ode.dim();
        let v = smooth_inputs(s);
        let h = rk4(
            |tt, h| {
                let mut out = vec![0.0; s];
                ode.eval(h, &v(tt), &mut out);
                out
            },
            &vec![0.0; s],
            1.0,
            2000,
        );
        let group = rk4(
            |tt, x| t.mul(x, &t.from_coordinates(&v(tt))),
            &t.one(),
            1.0,
            2000,
        );
        let predicted = t.from_backward(&h);
        let err = group
            .iter()
            .zip(&predicted)
            .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
        assert!(err < 1e-10, "m={m} k={k}: {err:e}");
        // the flow-order rule: e^{h_1 B_1} ⋯ e^{h_s B_s} is not the flow
        let reversed = t.from_forward(&h);
        let bad = group
            .iter()
            .zip(&reversed)
            .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
        assert!(
            bad > 1e-3,
            "reversed order should not match (m={m} k={k}: {bad:e})"
        );
    }
}

/// The model system of the free step-3 algebra: g1 = ∂1, g2 = (0, 1, x1, x1²/2, x1 x2) has
/// x(t) = h(t) from 0 for every input.
fn model(x: &[f64], u: &[f64]) -> Vec<f64> {
    vec![
        u[0],
        u[1],
        x[0] * u[1],
        0.5 * x[0] * x[0] * u[1],
        x[0] * x[1] * u[1],
    ]
}

#[test]
fn model_system_flow_equals_backward_coordinates() {
    let ode = backward_ode(2, 3, BasisKind::Hall).unwrap();
    let u = |t: f64| [(2.0 * t).cos() + 0.3, (3.0 * t).sin() - 0.2 * t];
    let x = rk4(|t, x| model(x, &u(t)), &[0.0; 5], 2.0, 4000);
    let h = rk4(
        |t, h| {
            let ut = u(t);
            let mut out = vec![0.0; 5];
            ode.eval(h, &[ut[0], ut[1], 0.0, 0.0, 0.0], &mut out);
            out
        },
        &[0.0; 5],
        2.0,
        4000,
    );
    for (a, b) in x.iter().zip(&h) {
        assert!((a - b).abs() < 1e-10, "{x:?} vs {h:?}");
    }
}

/// Simulate piecewise-constant inputs on the model system (RK4 is exact for these polynomial
/// flows up to rounding).
fn simulate_model(segments: &[(u8, f64)]) -> Vec<f64> {
    let mut x = vec![0.0; 5];
    for &(l, d) in segments {
        let u = if l == 0 {
            [d.signum(), 0.0]
        } else {
            [0.0, d.signum()]
        };
        x = rk4(|_, x| model(x, &u), &x, d.abs(), 4);
    }
    x
}

#[test]
fn steer_the_step_3_model_to_a_goal() {
    let t = TensorAlgebra::new(2, 3, BasisKind::Hall).unwrap();
    let goal = [1.0, 2.0, 4.0, 5.0, 12.0]; // backward coordinates = model state
    let z = t.hall_coordinates(&t.log(&t.from_backward(&goal)));
    for plan in [realize(&t, &z).unwrap(), realize_newton(&t, &z).unwrap()] {
        let x = simulate_model(&plan.segments);
        for (a, b) in x.iter().zip(&goal) {
            assert!((a - b).abs() < 1e-9, "{x:?}");
        }
    }
}

/// `n` deterministic samples in [−1, 1) from the one test RNG.
fn pseudo_random(n: usize, seed: u64) -> Vec<f64> {
    strata_tests::rng::SampleRng::seeded(seed).symmetric(n)
}

#[test]
fn synthesis_reproduces_random_targets() {
    for (m, k) in [(2usize, 3usize), (2, 4), (2, 6), (3, 3), (3, 4)] {
        let t = TensorAlgebra::new(m, k, BasisKind::Hall).unwrap();
        for seed in 0..5 {
            let z = pseudo_random(t.basis().len(), seed + 17 * k as u64);
            let plan = realize(&t, &z).unwrap();
            let got = product_coordinates(&t, &plan.segments);
            let err = got
                .iter()
                .zip(&z)
                .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
            assert!(err < 1e-12, "m={m} k={k} seed={seed}: {err:e}");
            assert!(
                plan.segments.windows(2).all(|w| w[0].0 != w[1].0),
                "segments are merged"
            );
        }
    }
}

#[test]
fn newton_synthesis_is_short_and_exact() {
    for (m, k) in [(2usize, 3usize), (2, 4), (3, 3)] {
        let t = TensorAlgebra::new(m, k, BasisKind::Hall).unwrap();
        let z: Vec<f64> = pseudo_random(t.basis().len(), 5)
            .iter()
            .map(|x| 0.5 * x)
            .collect();
        let plan = realize_newton(&t, &z).unwrap();
        assert!(plan.segments.len() <= 2 * t.basis().len());
        let got = product_coordinates(&t, &plan.segments);
        let err = got
            .iter()
            .zip(&z)
            .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
        assert!(err < 1e-12, "m={m} k={k}: {err:e}");
    }
}

#[test]
fn rational_durations_give_exact_products() {
    // Rational targets of the form realised by rational durations are reproduced exactly in
    // the exact associative algebra: the commutator e^{a g1} e^{b g2} e^{-a g1} e^{-b g2}.
    let k = 4;
    let mut alg = LieAlgebra::with(BasisKind::Hall, 2, k).unwrap();
    let (a, b) = (Rational::new(2, 3), Rational::new(-5, 7));
    let g = |l: u8, t: &Rational| Series::generator(l, k).scaled(t).exp().unwrap();
    let prod = &(&(&g(0, &a) * &g(1, &b)) * &g(0, &-&a)) * &g(1, &-&b);
    let z = prod.log().unwrap().to_lie(&mut alg).unwrap();
    assert_eq!(z.coeff(2), &a * &b);
    // ½ a² b [g1,[g1,g2]] (DESIGN.md §2, group commutator)
    assert_eq!(z.coeff(3), &(&(&a * &a) * &b) * &Rational::new(1, 2));
}

#[test]
fn coordinate_maps_agree_with_numeric_group() {
    let k = 4;
    let mut maps = CoordinateMaps::new(2, k, BasisKind::Hall).unwrap();
    let t = TensorAlgebra::new(2, k, BasisKind::Hall).unwrap();
    let h = pseudo_random(t.basis().len(), 3);
    let b = maps.map(Kind::Backward, Kind::FirstKind);
    let numeric = t.hall_coordinates(&t.log(&t.from_backward(&h)));
    for (p, x) in b.iter().zip(&numeric) {
        assert!((p.eval_f64(&h) - x).abs() < 1e-13);
    }
    // forward coordinates: e^{c_1 B_1} ⋯ e^{c_s B_s} equals the backward product
    let c: Vec<f64> = maps
        .map(Kind::Backward, Kind::Forward)
        .iter()
        .map(|p| p.eval_f64(&h))
        .collect();
    let fwd = t.from_forward(&c);
    let back = t.from_backward(&h);
    assert!(fwd.iter().zip(&back).all(|(a, b)| (a - b).abs() < 1e-13));
}

#[test]
fn bad_input() {
    assert!(backward_ode(2, 0, BasisKind::Hall).is_err());
    assert!(backward_ode(0, 3, BasisKind::Hall).is_err());
    let t = TensorAlgebra::new(2, 3, BasisKind::Hall).unwrap();
    assert!(realize(&t, &[0.0; 4]).is_err());
    assert!(realize(&t, &[f64::INFINITY, 0.0, 0.0, 0.0, 0.0]).is_err());
}

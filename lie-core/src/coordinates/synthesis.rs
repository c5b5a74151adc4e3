//! Real-input synthesis: piecewise-constant inputs whose product of flows equals a given element
//! of the free step-k nilpotent group (seed eq. 9 and its nested versions, with compensation).
//!
//! The target is `e^Z` with `Z` in first-kind coordinates. Degree by degree, the remainder
//! `R = log(P^{-1} e^Z)` of the inputs `P` chosen so far has no terms below the current degree
//! `d`; each of its degree-d terms `r B` is realised by the commutator sequence of `B`
//! (`[B', B'']` ↦ `R_{B'} R_{B''} R_{B'}^{-1} R_{B''}^{-1}`, with durations `|r|^{1/d}`),
//! whose errors are all of degree > d and so land in the remainder handled next. After degree
//! k the remainder is zero: the product equals the target in the group exactly (up to floating
//! point rounding; durations are roots, so not rational in general).
//!
//! [`realize_newton`] is the second, shorter synthesis: a fixed alternating word of `s`
//! segments whose durations are solved for by Gauss–Newton continuation on the group map.
//! It gives far fewer segments (s instead of hundreds at step 6) but no guarantee of
//! convergence; the commutator synthesis always succeeds. Prefer the commutator synthesis for
//! robustness and the Newton one when the number of switches matters.
//!
//! ```
//! use lie_core::{synthesis, tensor::TensorAlgebra, BasisKind};
//! let t = TensorAlgebra::new(2, 3, BasisKind::Hall).unwrap();
//! let target = [0.5, -1.0, 2.0, 0.25, -0.75]; // first-kind coordinates
//! let plan = synthesis::realize(&t, &target).unwrap();
//! assert!(plan.residual < 1e-12);
//! ```

use crate::basis::Elem;
use crate::tensor::TensorAlgebra;
use crate::word::Letter;
use crate::LieError;

/// Piecewise-constant inputs: `(input, signed duration)` in time order.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Segments: flow along generator `input` (0-based) for `duration` (negative: reverse).
    pub segments: Vec<(Letter, f64)>,
    /// Sum of `|duration|`.
    pub total_time: f64,
    /// Largest coordinate of `log(P^{-1} e^Z)` left at the end.
    pub residual: f64,
}

/// The commutator sequence of basis element `e` with scale `t`: its product is
/// `exp(t^{deg e} B_e + higher-degree terms)`.
pub fn commutator_sequence(t_alg: &TensorAlgebra, e: Elem, t: f64) -> Vec<(Letter, f64)> {
    let mut out = Vec::new();
    push_commutator(t_alg, e, t, false, &mut out);
    out
}

/// Append the commutator sequence of `e` (its inverse when `inverse`): for `[a, b]`,
/// `R_a R_b R_a⁻¹ R_b⁻¹`, whose inverse is `R_b R_a R_b⁻¹ R_a⁻¹`.
fn push_commutator(
    t_alg: &TensorAlgebra,
    e: Elem,
    t: f64,
    inverse: bool,
    out: &mut Vec<(Letter, f64)>,
) {
    let node = t_alg.basis().node(e);
    match (node.letter, node.children) {
        (Some(l), _) => out.push((l, if inverse { -t } else { t })),
        (None, Some((a, b))) => {
            let (x, y) = if inverse { (b, a) } else { (a, b) };
            push_commutator(t_alg, x, t, false, out);
            push_commutator(t_alg, y, t, false, out);
            push_commutator(t_alg, x, t, true, out);
            push_commutator(t_alg, y, t, true, out);
        }
        _ => unreachable!("node is a letter or a bracket"),
    }
}

/// Append a sequence realising `exp(r B_e + higher)`.
fn push_term(t_alg: &TensorAlgebra, e: Elem, r: f64, out: &mut Vec<(Letter, f64)>) {
    let p = t_alg.basis().degree_of(e) as i32;
    let t = r.abs().powf(1.0 / p as f64);
    if r >= 0.0 {
        push_commutator(t_alg, e, t, false, out)
    } else if p % 2 == 1 {
        push_commutator(t_alg, e, -t, false, out)
    } else {
        push_commutator(t_alg, e, t, true, out)
    }
}

/// Merge adjacent segments on the same input and drop empty ones.
pub fn merge(seq: &[(Letter, f64)]) -> Vec<(Letter, f64)> {
    let mut out: Vec<(Letter, f64)> = Vec::with_capacity(seq.len());
    for &(l, t) in seq {
        match out.last_mut() {
            Some((l0, t0)) if *l0 == l => *t0 += t,
            _ => out.push((l, t)),
        }
        if out.last().is_some_and(|&(_, t)| t == 0.0) {
            out.pop();
        }
    }
    out
}

fn check_target(t_alg: &TensorAlgebra, z: &[f64]) -> Result<(), LieError> {
    if z.len() != t_alg.basis().len() {
        return Err(LieError::Dimension(format!(
            "target has {} coordinates, the step-{} algebra on {} generators has {}",
            z.len(),
            t_alg.degree(),
            t_alg.generators(),
            t_alg.basis().len()
        )));
    }
    if let Some(i) = z.iter().position(|x| !x.is_finite()) {
        return Err(LieError::NonFinite(format!(
            "target coordinate {} is {}",
            i + 1,
            z[i]
        )));
    }
    Ok(())
}

/// Realise `e^Z` (first-kind coordinates `z` in the algebra's basis) by real inputs.
pub fn realize(t_alg: &TensorAlgebra, z: &[f64]) -> Result<Plan, LieError> {
    check_target(t_alg, z)?;
    let minus_z: Vec<f64> = z.iter().map(|x| -x).collect();
    realize_inverse(t_alg, t_alg.exp(&t_alg.from_coordinates(&minus_z)))
}

/// [`realize`] for a target given by backward coordinates, `e^{h_s B_s} ⋯ e^{h_1 B_1}` (as
/// the coordinate ODE gives it), with no logarithm: its inverse is
/// `e^{−h_1 B_1} ⋯ e^{−h_s B_s}`.
pub fn realize_backward(t_alg: &TensorAlgebra, h: &[f64]) -> Result<Plan, LieError> {
    check_target(t_alg, h)?;
    let minus_h: Vec<f64> = h.iter().map(|x| -x).collect();
    realize_inverse(t_alg, t_alg.from_forward(&minus_h))
}

/// The commutator synthesis of the target whose inverse is `q`.
fn realize_inverse(t_alg: &TensorAlgebra, mut q: Vec<f64>) -> Result<Plan, LieError> {
    // q = e^{-Z} P; the remainder is R = -log q.
    let mut seq: Vec<(Letter, f64)> = Vec::new();
    let basis = t_alg.basis();
    for d in 1..=t_alg.degree() {
        // q has no terms of degree 1 … d−1 left, so the degree-d part of log q is that of q
        // (powers of q − 1 start at degree 2d)
        let r = t_alg.hall_coordinates(&q);
        for e in basis.of_degree(d) {
            let re = -r[e];
            if re != 0.0 {
                let start = seq.len();
                push_term(t_alg, e, re, &mut seq);
                for &(l, t) in &seq[start..] {
                    t_alg.mul_exp_generator(&mut q, l, t);
                }
            }
        }
    }
    let residual = t_alg
        .hall_coordinates(&t_alg.log(&q))
        .iter()
        .fold(0.0f64, |a, x| a.max(x.abs()));
    let segments = merge(&seq);
    let total_time = segments.iter().map(|s| s.1.abs()).sum();
    Ok(Plan {
        segments,
        total_time,
        residual,
    })
}

/// First-kind coordinates of the product of a plan's flows.
pub fn product_coordinates(t_alg: &TensorAlgebra, segments: &[(Letter, f64)]) -> Vec<f64> {
    t_alg.hall_coordinates(&t_alg.log(&t_alg.flow_product(segments)))
}

/// The second synthesis: durations of the fixed cyclic word `g1 g2 … gm g1 g2 …` of length
/// `s + m` (s the dimension; `2s` if that fails) solved by minimum-norm Gauss–Newton continuation from a generic
/// point, with adaptive continuation steps. `Err` with [`LieError::NoConvergence`] when it
/// fails (use [`realize`] then).
pub fn realize_newton(t_alg: &TensorAlgebra, z: &[f64]) -> Result<Plan, LieError> {
    check_target(t_alg, z)?;
    let s = t_alg.basis().len();
    let m = t_alg.generators();
    let mut last_err = LieError::NoConvergence("no start tried".into());
    for len in [s + m, 2 * s] {
        match realize_word(t_alg, z, len) {
            Ok(plan) => return Ok(plan),
            Err(e) => last_err = e,
        }
    }
    Err(last_err)
}

fn realize_word(t_alg: &TensorAlgebra, z: &[f64], len: usize) -> Result<Plan, LieError> {
    let m = t_alg.generators();
    let letters: Vec<Letter> = (0..len).map(|i| (i % m) as Letter).collect();
    let flows = |tau: &[f64]| -> Vec<(Letter, f64)> {
        letters.iter().copied().zip(tau.iter().copied()).collect()
    };
    let coords = |tau: &[f64]| product_coordinates(t_alg, &flows(tau));
    let scale = 1.0 + z.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let mut last_err = LieError::NoConvergence("no start tried".into());
    // generic starts: fixed, deterministic pseudo-random points; a path that meets a
    // singularity of the map is abandoned for the next start
    for attempt in 0..6 {
        let start: Vec<f64> = (0..len)
            .map(|i| 0.5 * ((i as f64 + 1.0) * (1.618_033_988_75 + attempt as f64)).sin() + 0.6)
            .collect();
        match continuation(&coords, start, z, scale) {
            Ok(tau) => {
                let f = coords(&tau);
                let residual = f
                    .iter()
                    .zip(z)
                    .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
                let segments = merge(&flows(&tau));
                let total_time = segments.iter().map(|s| s.1.abs()).sum();
                return Ok(Plan {
                    segments,
                    total_time,
                    residual,
                });
            }
            Err(e) => last_err = e,
        }
    }
    Err(last_err)
}

fn continuation(
    coords: &dyn Fn(&[f64]) -> Vec<f64>,
    start: Vec<f64>,
    z: &[f64],
    scale: f64,
) -> Result<Vec<f64>, LieError> {
    let mut tau = start;
    let z0 = coords(&tau);
    let (mut lambda, mut dl) = (0.0f64, 0.125f64);
    let mut budget = 400;
    while lambda < 1.0 {
        budget -= 1;
        if budget == 0 || dl < 1e-6 {
            return Err(LieError::NoConvergence(format!(
                "Newton continuation stalled at λ = {lambda:.4}"
            )));
        }
        let next = (lambda + dl).min(1.0);
        let goal: Vec<f64> = z0
            .iter()
            .zip(z)
            .map(|(a, b)| (1.0 - next) * a + next * b)
            .collect();
        let tol = if next == 1.0 {
            1e-13 * scale
        } else {
            1e-6 * scale
        };
        match newton(coords, &tau, &goal, tol, if next == 1.0 { 30 } else { 10 }) {
            Some(t) => {
                tau = t;
                lambda = next;
                dl *= 1.5;
            }
            None => dl *= 0.5,
        }
    }
    Ok(tau)
}

/// Minimum-norm Gauss–Newton iterations `τ ← τ − Jᵀ(J Jᵀ)⁻¹ f`; `None` if it does not reach `tol`.
fn newton(
    f: &dyn Fn(&[f64]) -> Vec<f64>,
    start: &[f64],
    goal: &[f64],
    tol: f64,
    iterations: usize,
) -> Option<Vec<f64>> {
    let mut tau = start.to_vec();
    let mut last = f64::INFINITY;
    for _ in 0..iterations {
        let r: Vec<f64> = f(&tau).iter().zip(goal).map(|(a, b)| a - b).collect();
        let err = r.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        if err < tol {
            return Some(tau);
        }
        if !err.is_finite() || err > 4.0 * last {
            return None;
        }
        last = err;
        let cols = jacobian(f, &tau);
        let n = r.len();
        // J Jᵀ (n × n) and y = (J Jᵀ)⁻¹ r, then d = Jᵀ y
        let jjt: Vec<Vec<f64>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|k| cols.iter().map(|c| c[i] * c[k]).sum())
                    .collect()
            })
            .collect();
        let y = solve_square(&jjt, &r, n)?;
        for (t, c) in tau.iter_mut().zip(&cols) {
            *t -= c.iter().zip(&y).map(|(a, b)| a * b).sum::<f64>();
        }
    }
    None
}

fn jacobian(f: &dyn Fn(&[f64]) -> Vec<f64>, x: &[f64]) -> Vec<Vec<f64>> {
    let n = x.len();
    let mut cols = Vec::with_capacity(n);
    let mut xp = x.to_vec();
    for j in 0..n {
        let h = 1e-6 * (1.0 + x[j].abs());
        xp[j] = x[j] + h;
        let fp = f(&xp);
        xp[j] = x[j] - h;
        let fm = f(&xp);
        xp[j] = x[j];
        cols.push(
            fp.iter()
                .zip(&fm)
                .map(|(a, b)| (a - b) / (2.0 * h))
                .collect::<Vec<f64>>(),
        );
    }
    cols // column-major: cols[j][i] = ∂f_i/∂x_j
}

/// Solve the square system `a x = f` (row-major `a`) by Gaussian elimination with pivoting.
fn solve_square(rows: &[Vec<f64>], f: &[f64], n: usize) -> Option<Vec<f64>> {
    let mut a: Vec<Vec<f64>> = (0..n)
        .map(|i| rows[i].iter().copied().chain([f[i]]).collect())
        .collect();
    let norm = rows.iter().flatten().fold(0.0f64, |x, y| x.max(y.abs()));
    for c in 0..n {
        let p = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() <= 1e-15 * norm {
            return None;
        }
        a.swap(c, p);
        let pivot_row = a[c].clone();
        for (r, row) in a.iter_mut().enumerate() {
            if r != c {
                let factor = row[c] / pivot_row[c];
                if factor != 0.0 {
                    row[c..]
                        .iter_mut()
                        .zip(&pivot_row[c..])
                        .for_each(|(x, y)| *x -= factor * y);
                }
            }
        }
    }
    Some((0..n).map(|i| a[i][n] / a[i][i]).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::BasisKind;

    #[test]
    fn commutator_has_the_bracket_as_leading_term() {
        let t = TensorAlgebra::new(2, 4, BasisKind::Hall).unwrap();
        let z = product_coordinates(&t, &commutator_sequence(&t, 3, 0.5)); // [g1,[g1,g2]]
        assert!((z[3] - 0.125).abs() < 1e-15);
        assert!(z[..3].iter().all(|x| x.abs() < 1e-15));
    }

    #[test]
    fn backward_targets_are_realised_exactly() {
        // the flows realise e^{h_s B_s} ⋯ e^{h_1 B_1}: their product's coordinates equal the
        // target's, computed the long way (dense products, logarithm)
        for (m, k) in [(2, 4), (3, 3)] {
            let t = TensorAlgebra::new(m, k, BasisKind::Hall).unwrap();
            let h: Vec<f64> = (0..t.basis().len())
                .map(|i| 0.3 * (1.7 * i as f64 + 0.4).sin())
                .collect();
            let plan = realize_backward(&t, &h).unwrap();
            let want = t.hall_coordinates(&t.log(&t.from_backward(&h)));
            let got = product_coordinates(&t, &plan.segments);
            for (a, b) in got.iter().zip(&want) {
                assert!((a - b).abs() < 1e-12, "{m} {k}: {a} vs {b}");
            }
            assert!(plan.residual < 1e-12);
        }
        let t = TensorAlgebra::new(2, 3, BasisKind::Hall).unwrap();
        assert!(matches!(
            realize_backward(&t, &[1.0, f64::INFINITY, 0.0, 0.0, 0.0]),
            Err(LieError::NonFinite(_))
        ));
    }

    #[test]
    fn errors() {
        let t = TensorAlgebra::new(2, 3, BasisKind::Hall).unwrap();
        assert!(matches!(
            realize(&t, &[1.0, 2.0]),
            Err(LieError::Dimension(_))
        ));
        assert!(matches!(
            realize(&t, &[1.0, f64::NAN, 0.0, 0.0, 0.0]),
            Err(LieError::NonFinite(_))
        ));
    }
}

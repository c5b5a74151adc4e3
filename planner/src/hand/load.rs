//! The load the fingers carry on top of the squeeze: its distribution over the fingers in
//! contact ([`balance_load`]), the object's acceleration under the time law
//! ([`acceleration`], for the inertia `m a` of [`strata_spec::Weight::load_at`]), and the least
//! squeeze that keeps a loaded finger inside its friction margin ([`least_scale`]).

use super::model::{HandError, HandModel};
use nalgebra::Vector3;

/// The finger forces (world frame) that balance a constant `load` on the object at `p` —
/// `Σ f_i = −load`, `Σ (x_i − p) × f_i = 0` over the fingers in contact — least in
/// `Σ ‖f_i‖² / w_i`, so each finger carries in proportion to its weight `w_i` (its share of the
/// squeeze: a finger being unloaded for a lift carries nothing); by the pseudo-inverse of the
/// weighted grasp map. Zero for the others, or everywhere without a load.
pub fn balance_load(
    tips: &[[f64; 3]],
    weights: &[f64],
    p: [f64; 3],
    load: [f64; 3],
) -> Vec<[f64; 3]> {
    let mut out = vec![[0.0; 3]; tips.len()];
    let touching: Vec<usize> = (0..tips.len()).filter(|&i| weights[i] > 1e-9).collect();
    if load == [0.0; 3] || touching.is_empty() {
        return out;
    }
    let g = nalgebra::DMatrix::from_fn(6, 3 * touching.len(), |row, col| {
        let (k, c) = (touching[col / 3], col % 3);
        let s = weights[k].sqrt();
        s * if row < 3 {
            f64::from(u8::from(row == c))
        } else {
            // (x − p) × e_c, component row − 3
            let a = (Vector3::from(tips[k]) - Vector3::from(p)).into();
            let mut e = [0.0; 3];
            e[c] = 1.0;
            crate::rotation::cross(a, e)[row - 3]
        }
    });
    let w = nalgebra::DVector::from_vec(vec![-load[0], -load[1], -load[2], 0.0, 0.0, 0.0]);
    let svd = g.svd(true, true);
    if let Ok(f) = svd.solve(&w, 1e-12) {
        for (j, &k) in touching.iter().enumerate() {
            let s = weights[k].sqrt();
            out[k] = [s * f[3 * j], s * f[3 * j + 1], s * f[3 * j + 2]];
        }
    }
    out
}

/// The acceleration at `t[2]` from positions at three increasing times: the backward second
/// difference `2 ((x₂ − x₁)/(t₂ − t₁) − (x₁ − x₀)/(t₁ − t₀)) / (t₂ − t₀)` (zero where two
/// times coincide).
pub fn acceleration(t: [f64; 3], x: [[f64; 3]; 3]) -> [f64; 3] {
    let (h1, h2) = (t[1] - t[0], t[2] - t[1]);
    if !(h1 > 0.0 && h2 > 0.0) {
        return [0.0; 3];
    }
    let (x0, x1, x2) = (
        Vector3::from(x[0]),
        Vector3::from(x[1]),
        Vector3::from(x[2]),
    );
    (((x2 - x1) / h2 - (x1 - x0) / h1) * (2.0 / (h1 + h2))).into()
}

/// The load the squeeze cannot carry within the friction margin (`need`: the factor on the
/// squeeze that would, `∞` when none would), named with its finger and segment.
pub(super) fn load_error(
    model: &HandModel,
    need: f64,
    finger: usize,
    segment: Option<usize>,
) -> HandError {
    HandError::Load {
        load: model.hand.static_load(),
        finger: model.hand.fingers[finger].name.clone(),
        when: segment.map_or("at the start".into(), |k| {
            format!("during segment {}", k + 1)
        }),
        safety: model.hand.safety,
        least: need.is_finite().then_some(need * model.hand.squeeze),
    }
}

/// The least factor `α ≥ 1` on a finger's internal force `a` for which `α a + b` (`b` its share
/// of the load) stays in the friction cone of `μ` about the outward normal `n` (the force
/// presses along `−n`): `μ f_n − ‖f_t‖` is concave in `α`, so once the internal force is strictly
/// inside its cone there is one crossing, found by bisection; `None` when it is not.
pub fn least_scale(a: [f64; 3], b: [f64; 3], n: [f64; 3], mu: f64) -> Option<f64> {
    let margin = |f: [f64; 3]| {
        let fn_ = -crate::rotation::dot(f, n);
        mu * fn_ - (Vector3::from(f) + Vector3::from(n) * fn_).norm()
    };
    let g = |al: f64| margin((Vector3::from(a) * al + Vector3::from(b)).into());
    if g(1.0) >= 0.0 {
        return Some(1.0);
    }
    if margin(a) <= 0.0 {
        return None;
    }
    let (mut lo, mut hi) = (1.0, 2.0);
    while g(hi) < 0.0 {
        (lo, hi) = (hi, 2.0 * hi);
        if hi > 1e12 {
            return None;
        }
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if g(mid) >= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(hi)
}

//! A load the plan did not include — an object heavier than the spec's `[object] mass`, a
//! steady push — carried on top of a sample's planned forces: what a closed loop sends once it
//! has estimated that load (`examples/replay/closed_loop.py` estimates the unplanned weight
//! from the object's sag along gravity).
//!
//! The pressing fingers share the extra load in proportion to their planned normal forces: with
//! `G` the grasp map of the contacts about the object's centre (seed eq. 17, `G f = −(F, M)`),
//! `W = diag(w_i I₃)`, `w_i = f_n,i / Σ f_n` the finger's share of the squeeze, the correction
//! is the `W⁻¹`-weighted least-norm solution of `G Δf = −(F_extra, 0)`,
//!
//! ```text
//! Δf = W Gᵀ (G W Gᵀ)⁺ (−F_extra, 0)
//! ```
//!
//! A finger about to lift carries a vanishing share of the squeeze and so a vanishing share of
//! the correction: the hand-over at lifts and placements stays continuous, as the plan's own
//! is. Where the contacts cannot balance the extra load without a moment (two contacts whose
//! line misses the centre) the pseudo-inverse carries its least-squares part.

use super::model::HandModel;
use super::trajectory::Sample;
use crate::grasp::{grasp_map, Contact};
use crate::rotation::dot;
use nalgebra::{DMatrix, DVector, Vector3};

/// The per-finger force corrections `Δf` (world frame) that carry `extra` (a world force on the
/// object through its centre) on top of sample `s`'s planned forces (module docs).
pub(super) fn extra_forces(model: &HandModel, s: &Sample, extra: [f64; 3]) -> Vec<[f64; 3]> {
    let nf = s.forces.len();
    let normal = |i: usize| (-dot(s.forces[i], s.normals[i])).max(0.0);
    let total: f64 = (0..nf).filter(|&i| s.contact[i]).map(normal).sum();
    if total <= 0.0 || extra == [0.0; 3] {
        return vec![[0.0; 3]; nf];
    }
    let share = |i: usize| if s.contact[i] { normal(i) / total } else { 0.0 };
    let g = grasp_map(&contacts(model, s));
    let w = DMatrix::from_diagonal(&DVector::from_fn(3 * nf, |r, _| share(r / 3)));
    let gwg = &g * &w * g.transpose();
    let b = DVector::from_column_slice(&[-extra[0], -extra[1], -extra[2], 0.0, 0.0, 0.0]);
    let Ok(pinv) = gwg.clone().pseudo_inverse(1e-12 * gwg.norm()) else {
        return vec![[0.0; 3]; nf];
    };
    let df = w * g.transpose() * (pinv * b);
    (0..nf)
        .map(|i| [df[3 * i], df[3 * i + 1], df[3 * i + 2]])
        .collect()
}

/// The contact points (world) from the object's centre, as the grasp map takes them: each
/// fingertip less its height and radius along the outward normal.
fn contacts(model: &HandModel, s: &Sample) -> Vec<Contact> {
    (0..s.forces.len())
        .map(|i| {
            let lift = s.fingers[i][2] + model.hand.fingers[i].radius;
            let p = Vector3::from(s.tips[i])
                - Vector3::from(s.normals[i]) * lift
                - Vector3::from(s.position);
            Contact {
                p: p.into(),
                n: (-Vector3::from(s.normals[i])).into(),
            }
        })
        .collect()
}

/// Sample `s` with `extra` also carried: its forces plus [`extra_forces`], its fingertip
/// targets `tip + f / stiffness` moved with them.
pub(super) fn carrying(model: &HandModel, s: &Sample, extra: [f64; 3]) -> Sample {
    let delta = extra_forces(model, s, extra);
    let k = model.hand.stiffness;
    let mut out = s.clone();
    for (i, d) in delta.iter().enumerate() {
        let d = Vector3::from(*d);
        out.forces[i] = (Vector3::from(s.forces[i]) + d).into();
        out.targets[i] = (Vector3::from(s.targets[i]) + d / k).into();
    }
    out
}

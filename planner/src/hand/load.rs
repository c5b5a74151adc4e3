//! The forces the fingers press on the object at a sample of the trajectory: the squeeze and
//! the load (the spec's `[object] load`, the weight and the inertia `m (g − a)` of the time law,
//! [`acceleration`]) carried together by the loaded grasp of largest friction margin
//! ([`crate::grasp::loaded_squeeze`]) — and, where the margin is not enough, the least squeeze
//! that would carry the load ([`crate::grasp::least_squeeze`]).

use super::model::{HandError, HandModel};
use super::Hand;
use crate::grasp::{least_squeeze, loaded_squeeze, Contact, Wrench};
use crate::rotation::dot;
use nalgebra::Vector3;
use std::collections::HashMap;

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

/// The squeeze of a sample as the planner certified it: the internal forces of the segment's
/// two end frames (object frame, normal components summing to one per frame; zero for a
/// finger that frame lifts) and the time law's blend `w` from the first to the second.
pub(super) struct Blend<'a> {
    pub from: &'a [[f64; 3]],
    pub to: &'a [[f64; 3]],
    pub w: f64,
}

impl Blend<'_> {
    /// The blended internal force of finger `i`.
    fn internal(&self, i: usize) -> [f64; 3] {
        let (a, b) = (Vector3::from(self.from[i]), Vector3::from(self.to[i]));
        (a + (b - a) * self.w).into()
    }
}

/// What the fingers press at one sample (object frame), with the least cone margin at the
/// planning μ, the finger it belongs to, and the factor on the squeeze the sample needs to
/// keep every finger inside its cone (1: none; `∞`: no squeeze does).
pub(super) struct Pressing {
    pub forces: Vec<[f64; 3]>,
    pub need: f64,
    pub finger: usize,
}

/// The forces of a sample in state `x` carrying `load` (object frame) with the squeeze
/// `blend`, at the planning μ `mu`.
///
/// Without a load they are the certified internal forces blended and scaled by the spec's
/// `squeeze`. With one, each frame's set of pressing fingers (those with a share of the
/// squeeze there, and touching) carries squeeze and load by its own loaded grasp of largest
/// margin, and the two are blended by `w`: a finger about to lift hands its share over
/// continuously, and every blend balances the load (both do) with a margin no less than the
/// lesser of theirs (the margin is concave in the forces).
pub(super) fn pressing(
    model: &HandModel,
    x: &[f64],
    contact: &[bool],
    blend: &Blend<'_>,
    load: [f64; 3],
    mu: f64,
    memo: &mut CarriedMemo,
) -> Result<Pressing, HandError> {
    let nf = contact.len();
    let s = model.hand.squeeze;
    let normals: Vec<[f64; 3]> = (0..nf).map(|i| under(model, x, i).1).collect();
    let (forces, mut need) = if load == [0.0; 3] {
        let f = (0..nf).map(|i| blend.internal(i).map(|c| c * s)).collect();
        (f, 1.0)
    } else {
        loaded(model, x, contact, blend, load, mu, memo)?
    };
    // the least margin at the planning μ over the fingers pressing
    let mut least = (f64::INFINITY, 0);
    for i in (0..nf).filter(|&i| contact[i]) {
        let m = margin(forces[i], normals[i], mu);
        if m < least.0 {
            least = (m, i);
        }
    }
    if least.0 < -1e-12 * s && need <= 1.0 {
        need = f64::INFINITY;
    }
    Ok(Pressing {
        forces,
        need,
        finger: least.1,
    })
}

/// The surface point and outward normal under finger `i` in state `x` (object frame).
fn under(model: &HandModel, x: &[f64], i: usize) -> ([f64; 3], [f64; 3]) {
    let k = Hand::finger_state(i);
    model.surface(x[k], x[k + 1])
}

/// `μ f_n − ‖f_t‖` of a force `f` pressing against the outward normal `n`.
fn margin(f: [f64; 3], n: [f64; 3], mu: f64) -> f64 {
    let fn_ = -dot(f, n);
    mu * fn_ - (Vector3::from(f) + Vector3::from(n) * fn_).norm()
}

/// The loaded path of [`pressing`]: each frame's pressing set carries squeeze and load, blended.
fn loaded(
    model: &HandModel,
    x: &[f64],
    contact: &[bool],
    blend: &Blend<'_>,
    load: [f64; 3],
    mu: f64,
    memo: &mut CarriedMemo,
) -> Result<(Vec<[f64; 3]>, f64), HandError> {
    let nf = contact.len();
    let pressing_in = |f: &[[f64; 3]]| -> Vec<usize> {
        (0..nf)
            .filter(|&i| contact[i] && f[i].iter().any(|v| *v != 0.0))
            .collect()
    };
    let (a, b) = (pressing_in(blend.from), pressing_in(blend.to));
    let (fa, need_a) = memo.carried(model, x, &a, load, mu)?;
    let (fb, need_b) = if b == a {
        (fa.clone(), need_a)
    } else {
        memo.carried(model, x, &b, load, mu)?
    };
    let forces = (0..nf)
        .map(|i| (Vector3::from(fa[i]) * (1.0 - blend.w) + Vector3::from(fb[i]) * blend.w).into())
        .collect();
    Ok((forces, need_a.max(need_b)))
}

/// The loaded grasps a trajectory has computed, by their inputs' bits: while a finger is
/// unloaded, lifted or placed the object stands still and the others' contacts do not move, so
/// consecutive samples ask for the same cone program — answered once, with the same bits.
/// Bounded: cleared when it holds [`CarriedMemo::CAPACITY`] grasps.
#[derive(Debug, Default)]
pub(super) struct CarriedMemo {
    grasps: HashMap<Vec<u64>, (Vec<[f64; 3]>, f64)>,
}

impl CarriedMemo {
    /// The most grasps kept.
    const CAPACITY: usize = 256;

    /// [`carried`], memoised on the set, its contacts, the load and μ.
    fn carried(
        &mut self,
        model: &HandModel,
        x: &[f64],
        set: &[usize],
        load: [f64; 3],
        mu: f64,
    ) -> Result<(Vec<[f64; 3]>, f64), HandError> {
        let mut key: Vec<u64> = set.iter().map(|&i| i as u64).collect();
        for &i in set {
            let s = Hand::finger_state(i);
            key.extend([x[s].to_bits(), x[s + 1].to_bits()]);
        }
        key.extend(load.iter().chain([&mu]).map(|v| v.to_bits()));
        if let Some(hit) = self.grasps.get(&key) {
            return Ok(hit.clone());
        }
        let got = carried(model, x, set, load, mu)?;
        if self.grasps.len() >= Self::CAPACITY {
            self.grasps.clear();
        }
        self.grasps.insert(key, got.clone());
        Ok(got)
    }
}

/// The loaded grasp of fingers `set` in state `x` (their forces, zero for the others) and the
/// factor on the squeeze it needs (1 when it holds at `mu`).
fn carried(
    model: &HandModel,
    x: &[f64],
    set: &[usize],
    load: [f64; 3],
    mu: f64,
) -> Result<(Vec<[f64; 3]>, f64), HandError> {
    let h = &model.hand;
    let contacts: Vec<Contact> = set
        .iter()
        .map(|&i| {
            let (p, n) = under(model, x, i);
            Contact {
                p,
                n: n.map(|v| -v),
            }
        })
        .collect();
    let wrench = Wrench {
        force: load,
        moment: [0.0; 3],
    };
    let fail = |e: crate::grasp::GraspError| {
        HandError::Trajectory(format!("the loaded grasp of {} fingers: {e}", set.len()))
    };
    let g = loaded_squeeze(&contacts, h.model, mu, wrench, h.squeeze).map_err(fail)?;
    let mut forces = vec![[0.0; 3]; h.fingers.len()];
    for (&i, f) in set.iter().zip(&g.forces) {
        forces[i] = f.force;
    }
    let need = if g.margin >= 0.0 {
        1.0
    } else {
        least_squeeze(&contacts, h.model, mu, wrench)
            .map_err(fail)?
            .map_or(f64::INFINITY, |q| q / h.squeeze)
    };
    Ok((forces, need))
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

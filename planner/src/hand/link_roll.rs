//! The roll of a fingertip fixed to its link.
//!
//! The planner's fingertip is a sphere of radius `r` that translates: its contact moves over
//! the object ([`super::hand_system`]'s rolling) so that the sphere's centre keeps the velocity
//! of the object's material point at the contact, `R (ċ + r ṅ) = −r ω_o × n` — nothing slips.
//! A real fingertip is fixed to its distal link and turns with it, at the link's angular
//! velocity `ω_l`. Rolling without slip then asks the contact to move by more: the tip's
//! material point at the contact, `v_tip − r ω_l × n`, must keep the object's velocity, so
//!
//! `R (ċ + r ṅ) = r (ω_l − ω_o) × n`     (`n` the outward normal in the world),
//!
//! the contact kinematics of a sphere rolling on a surface (Montana's equations for a spherical
//! fingertip). Without it a link-fixed fingertip slides by `r |ω_l × n|` against friction,
//! and friction turns the object off the plan: the egg on its URDF chains ended its turn 4.00°
//! off on fingertip servos through the chains, 0.32° with the roll (BENCHMARKS.md).
//!
//! [`LinkRoll`] integrates the extra part, `Δ(c + r n) = r Rᵀ (θ_l × n)` for the link's turn
//! `θ_l` (rotation vector) between two samples, as an offset `(Δu, Δv)` of the contact's
//! coordinates that the trajectory adds to the plan's while the finger touches. It is solved in
//! the tangent plane of the fingertip's centre surface `c + r n` (by central differences) and
//! integrated explicitly: each sample's contact is moved by the offset so far plus the last
//! step's increment as the prediction of this one (the turn is known only once this sample's
//! joints are; what is left is the change between two steps — 2.8 % of the slip on the egg's
//! URDF chains, `planner/tests/joint_space.rs`). When the finger lifts, its offset
//! goes to zero while it rises to half the lift height, so it is placed where the plan places
//! it. Fingers whose kinematics are tip expressions have no links to turn with (their MuJoCo
//! fingertips translate): their offset stays zero.

use super::model::HandModel;
use crate::rotation::Rotation;
use nalgebra::{UnitQuaternion, Vector3};
use strata_spec::chain::JointKind;
use strata_spec::Hand;

/// The contact offsets of every finger along a trajectory (see the module docs).
#[derive(Clone, Debug)]
pub struct LinkRoll {
    /// Per finger: the offset `(Δu, Δv)` added to the plan's contact coordinates.
    offset: Vec<[f64; 2]>,
    /// Per finger: the offset's last increment (the next one's prediction).
    step: Vec<[f64; 2]>,
    /// Per finger: the distal link's world orientation at the last sample in contact.
    last: Vec<Option<Rotation>>,
}

impl LinkRoll {
    /// No offsets yet, for `nf` fingers.
    pub fn new(nf: usize) -> Self {
        LinkRoll {
            offset: vec![[0.0; 2]; nf],
            step: vec![[0.0; 2]; nf],
            last: vec![None; nf],
        }
    }

    /// The plan's state `y` with every finger's contact moved by its offset and the offset's
    /// predicted increment to this sample (the last one's) — scaled down by `1 − 2 h / lift`
    /// while a lifted finger rises (so it is gone at half the lift height).
    pub fn adjust(&self, model: &HandModel, y: &mut [f64]) {
        let lift = model.hand.lift;
        for (i, (o, d)) in self.offset.iter().zip(&self.step).enumerate() {
            let s = Hand::finger_state(i);
            let w = (1.0 - 2.0 * y[s + 2].abs() / lift).clamp(0.0, 1.0);
            y[s] += w * (o[0] + d[0]);
            y[s + 1] += w * (o[1] + d[1]);
        }
    }

    /// Advance every finger's offset by its link's turn from the last sample to `joints` (the
    /// adjusted state `y`, the object's orientation `r`, the outward normals under the fingers
    /// in the world, which fingers touch).
    pub fn advance(
        &mut self,
        model: &HandModel,
        joints: &[Vec<f64>],
        y: &[f64],
        r: &Rotation,
        normals: &[[f64; 3]],
        contact: &[bool],
    ) {
        let lift = model.hand.lift;
        for i in 0..self.offset.len() {
            let s = Hand::finger_state(i);
            let radius = model.hand.fingers[i].radius;
            if !contact[i] || radius <= 0.0 {
                if y[s + 2].abs() >= 0.5 * lift {
                    self.offset[i] = [0.0; 2];
                }
                self.step[i] = [0.0; 2];
                self.last[i] = None;
                continue;
            }
            let link = model.distal_orientation(i, &joints[i]);
            let (Some(now), Some(before)) = (link, self.last[i]) else {
                self.last[i] = link;
                continue;
            };
            let turn = UnitQuaternion::from_rotation_matrix(&(now * before.inverse()));
            let theta = turn.scaled_axis();
            let n = Vector3::from(normals[i]);
            let want = r.inverse() * (theta.cross(&n) * radius);
            let [du, dv] = tangent_step(model, y[s], y[s + 1], radius, want);
            self.offset[i][0] += du;
            self.offset[i][1] += dv;
            self.step[i] = [du, dv];
            self.last[i] = Some(now);
        }
    }
}

/// The `(Δu, Δv)` that moves the fingertip's centre `c + r n` by `want` (object frame), least
/// squares in its tangent plane (central differences).
fn tangent_step(model: &HandModel, u: f64, v: f64, r: f64, want: Vector3<f64>) -> [f64; 2] {
    const H: f64 = 1e-6;
    let centre = |u: f64, v: f64| {
        let (c, n) = model.surface(u, v);
        Vector3::from(c) + Vector3::from(n) * r
    };
    let tu = (centre(u + H, v) - centre(u - H, v)) / (2.0 * H);
    let tv = (centre(u, v + H) - centre(u, v - H)) / (2.0 * H);
    let (a, b, d) = (tu.dot(&tu), tu.dot(&tv), tv.dot(&tv));
    let (p, q) = (tu.dot(&want), tv.dot(&want));
    let det = a * d - b * b;
    if det.abs() <= 1e-18 * (a * d).max(f64::MIN_POSITIVE) {
        return [0.0; 2];
    }
    [(d * p - b * q) / det, (a * q - b * p) / det]
}

impl HandModel {
    /// The world orientation of finger `i`'s distal link at joint angles `theta` (what its
    /// fingertip turns with): the base's, then every joint's fixed `rpy` and, for a revolute
    /// joint, its turn about its axis (a mimic joint at `multiplier · θ_leader + offset`).
    /// `None` for a finger given by tip expressions.
    pub fn distal_orientation(&self, i: usize, theta: &[f64]) -> Option<Rotation> {
        distal(self, i, theta).map(|(rot, _)| rot)
    }

    /// The angular Jacobian of finger `i`'s distal link at `theta`: per independent joint, the
    /// world angular velocity of the link per unit joint velocity (a revolute joint's world
    /// axis, plus `multiplier ·` the axis of every joint that mimics it; zero for a prismatic
    /// one). `None` for a finger given by tip expressions (its fingertip translates).
    pub fn angular_jacobian(&self, i: usize, theta: &[f64]) -> Option<Vec<[f64; 3]>> {
        distal(self, i, theta).map(|(_, columns)| columns)
    }
}

/// The distal link's world orientation and angular Jacobian columns (one per independent
/// joint) of finger `i` at `theta`.
fn distal(model: &HandModel, i: usize, theta: &[f64]) -> Option<(Rotation, Vec<[f64; 3]>)> {
    let f = &model.hand.fingers[i];
    let (joints, _) = model.hand.kinematics[f.kinematics].chain.as_ref()?;
    let (mut rot, _) = model.base_frame(i);
    let mut columns = vec![[0.0; 3]; theta.len()];
    let mut independent = 0usize;
    for joint in joints {
        rot *= crate::rotation::from_rows(strata_spec::chain::rpy_matrix(joint.rpy));
        if joint.kind == JointKind::Fixed {
            continue;
        }
        let (leader, scale, q) = match joint.mimic {
            Some(m) => (
                m.leader,
                m.multiplier,
                m.multiplier * theta.get(m.leader).copied().unwrap_or(0.0) + m.offset,
            ),
            None => {
                independent += 1;
                let k = independent - 1;
                (k, 1.0, theta.get(k).copied().unwrap_or(0.0))
            }
        };
        if joint.kind == JointKind::Revolute {
            let axis = Vector3::from(joint.axis);
            if let Some(a) = nalgebra::Unit::try_new(axis, 1e-300) {
                // the axis in the world: the frame before the joint's own turn
                let world = rot * a.into_inner();
                if let Some(c) = columns.get_mut(leader) {
                    (0..3).for_each(|r| c[r] += scale * world[r]);
                }
                rot *= Rotation::from_axis_angle(&a, q);
            }
        }
    }
    Some((rot, columns))
}

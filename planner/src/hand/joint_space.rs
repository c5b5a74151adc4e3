//! The trajectory in joint space, as a position-servo (or torque-controlled) hand is sent it:
//! per sample and joint the kinematic angle `q`, its velocity, the feed-forward torque
//! `τ = J_cᵀ f` with which the finger presses the planned contact force `f` on the object (`J_c`
//! the Jacobian of the fingertip's point at the contact, world frame: seed eq. 16's finger
//! block and the distal link's turn, [`HandModel::joint_torques`]), and — for the spec's
//! servos — the position target `q* = q + τ / kp` (the squeeze reaches the object through the servos' own
//! stiffness, so the stiffness the joints give the tip, anisotropic as it is, is the one used).

use super::{HandModel, Trajectory};

/// Joint-space values of one sample, per finger and joint.
#[derive(Clone, Debug, PartialEq)]
pub struct JointSample {
    /// Joint velocity (central differences of the samples; one-sided at the ends).
    pub velocity: Vec<Vec<f64>>,
    /// Feed-forward torque `τ = J_cᵀ f` ([`HandModel::joint_torques`]).
    pub torque: Vec<Vec<f64>>,
}

/// Every sample's joint velocities and torques.
pub fn joint_space(model: &HandModel, traj: &Trajectory) -> Vec<JointSample> {
    let s = &traj.samples;
    (0..s.len())
        .map(|k| {
            let (a, b) = (k.saturating_sub(1), (k + 1).min(s.len() - 1));
            let dt = s[b].time - s[a].time;
            let velocity = (0..s[k].joints.len())
                .map(|i| {
                    let (qa, qb) = (&s[a].joints[i], &s[b].joints[i]);
                    qa.iter()
                        .zip(qb)
                        .map(|(x, y)| if dt > 0.0 { (y - x) / dt } else { 0.0 })
                        .collect()
                })
                .collect();
            let torque = (0..s[k].joints.len())
                .map(|i| model.joint_torques(i, &s[k].joints[i], s[k].forces[i], s[k].normals[i]))
                .collect();
            JointSample { velocity, torque }
        })
        .collect()
}

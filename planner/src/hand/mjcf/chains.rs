//! The fingers as their joint chains in the MJCF model, for hands whose kinematics are given
//! as joints (`chain` or `urdf`): nested bodies with the chain's joints (hinge or slide, the
//! spec's limits), a capsule per link (it collides with the object, so the replay checks the
//! clearance too), the fingertip sphere at the chain's tip, and a position servo per joint.
//!
//! **Stiffness and squeeze.** Joint `j`'s servo has `k_j = k ‖J_j‖²` (`k` the spec's
//! `stiffness`, `J_j` the column of the fingertip Jacobian at the start), and a finger presses
//! with the commanded force `f` when its joints are commanded `θ + Δθ`, `Δθ_j = (Jᵀ f)_j / k_j`
//! (at rest the servos' torques are `Jᵀ f`).

use super::{num, vec3, TIP_MASS};
use crate::hand::chain::{Joint, JointKind};
use crate::hand::model::HandModel;
use crate::hand::trajectory::{Sample, Trajectory};
use std::fmt::Write;

/// Rotor inertia of a chain joint (model units), and the mass of a link.
const ARMATURE: f64 = 0.05;
const LINK_MASS: f64 = 0.02;

/// The chains of every finger, when all are given as joints.
pub(super) fn chains(model: &HandModel) -> Option<Vec<&(Vec<Joint>, [f64; 3])>> {
    model
        .hand
        .fingers
        .iter()
        .map(|f| model.hand.kinematics[f.kinematics].chain.as_ref())
        .collect()
}

fn numbers(o: &[String; 3]) -> [f64; 3] {
    o.clone().map(|s| s.parse().unwrap_or(0.0))
}

/// `R_z(yaw) R_y(pitch) R_x(roll)` as a unit quaternion `(w, x, y, z)`.
fn rpy_quat([r, p, y]: [f64; 3]) -> [f64; 4] {
    let q = nalgebra::UnitQuaternion::from_euler_angles(r, p, y);
    [q.w, q.i, q.j, q.k]
}

/// Joint stiffnesses `k ‖J_j‖²` of finger `i` at the trajectory's start.
pub(super) fn stiffness(model: &HandModel, traj: &Trajectory, i: usize) -> Vec<f64> {
    let jac = model.hand_jacobian(i, &traj.samples[0].joints[i]);
    (0..jac.ncols())
        .map(|j| (model.hand.stiffness * jac.column(j).norm_squared()).max(1e-6))
        .collect()
}

/// The joint targets of finger `i` at sample `s`: `θ + Δθ` (module docs).
pub(super) fn targets(model: &HandModel, s: &Sample, i: usize, k: &[f64]) -> Vec<f64> {
    let jac = model.hand_jacobian(i, &s.joints[i]);
    let f = nalgebra::Vector3::from(s.forces[i]);
    let tau = jac.transpose() * f;
    s.joints[i]
        .iter()
        .enumerate()
        .map(|(j, q)| q + tau[j] / k[j])
        .collect()
}

/// The bodies of finger `i` (its base, one per joint, the fingertip).
pub(super) fn finger_xml(model: &HandModel, i: usize, tip_radius: f64, w: &mut String) {
    let h = &model.hand;
    let f = &h.fingers[i];
    let kin = &h.kinematics[f.kinematics];
    let Some((joints, tip)) = &kin.chain else {
        return;
    };
    let name = crate::svg::escape(&f.name);
    let yaw = rpy_quat([0.0, 0.0, f.yaw]);
    let _ = writeln!(
        w,
        "    <body name=\"{name}_base\" pos=\"{}\" quat=\"{} {} {} {}\" gravcomp=\"1\">",
        vec3(f.base),
        num(yaw[0]),
        num(yaw[1]),
        num(yaw[2]),
        num(yaw[3])
    );
    let mut names = kin.joints.iter();
    let mut limits = kin.limits.iter().flatten();
    let capsule = 0.5 * tip_radius.max(1e-3);
    let mut depth = 0;
    for (j, joint) in joints.iter().enumerate() {
        let q = rpy_quat(joint.rpy);
        let _ = writeln!(
            w,
            "{}<body pos=\"{}\" quat=\"{} {} {} {}\" gravcomp=\"1\">",
            "  ".repeat(depth + 3),
            vec3(numbers(&joint.origin)),
            num(q[0]),
            num(q[1]),
            num(q[2]),
            num(q[3])
        );
        depth += 1;
        let pad = "  ".repeat(depth + 3);
        // every moving body has mass, whether or not a link starts here
        let _ = writeln!(
            w,
            "{pad}<inertial pos=\"0 0 0\" mass=\"{}\" diaginertia=\"1e-4 1e-4 1e-4\"/>",
            num(LINK_MASS)
        );
        if joint.kind != JointKind::Fixed {
            let jn = names.next().map_or("q", String::as_str);
            let kind = if joint.kind == JointKind::Prismatic {
                "slide"
            } else {
                "hinge"
            };
            let range = limits
                .next()
                .map(|l| format!(" range=\"{} {}\"", num(l[0]), num(l[1])))
                .unwrap_or_default();
            let _ = writeln!(
                w,
                "{pad}<joint name=\"{name}.{}\" type=\"{kind}\" axis=\"{}\" armature=\"{}\"{range}/>",
                crate::svg::escape(jn),
                vec3(joint.axis),
                num(ARMATURE)
            );
        }
        // the link to the next joint (or to the fingertip)
        let next = joints.get(j + 1).map_or(*tip, |n| numbers(&n.origin));
        if next.iter().any(|v| *v != 0.0) {
            let _ = writeln!(
                w,
                "{pad}<geom type=\"capsule\" fromto=\"0 0 0 {}\" size=\"{}\" rgba=\"0.5 0.5 0.6 1\"/>",
                vec3(next),
                num(capsule)
            );
        }
    }
    let pad = "  ".repeat(depth + 3);
    let _ = writeln!(
        w,
        "{pad}<body pos=\"{}\" gravcomp=\"1\"><geom name=\"{name}\" type=\"sphere\" size=\"{}\" mass=\"{}\" rgba=\"0.3 0.4 0.8 1\"/></body>",
        vec3(*tip),
        num(tip_radius.max(1e-4)),
        num(TIP_MASS)
    );
    for d in (0..=depth).rev() {
        let _ = writeln!(w, "{}</body>", "  ".repeat(d + 2));
    }
}

/// The keyframe `start`: the object at rest at the origin, every finger's joints where the
/// trajectory starts (the replay resets to it).
pub(super) fn keyframe_xml(traj: &Trajectory, w: &mut String) {
    let q: Vec<String> = traj.samples[0]
        .joints
        .iter()
        .flatten()
        .map(|v| num(*v))
        .collect();
    let _ = writeln!(
        w,
        "  <keyframe>\n    <key name=\"start\" qpos=\"0 0 0 1 0 0 0 {}\"/>\n  </keyframe>",
        q.join(" ")
    );
}

/// The position servos of finger `i`'s joints.
pub(super) fn actuators_xml(model: &HandModel, traj: &Trajectory, i: usize, w: &mut String) {
    let f = &model.hand.fingers[i];
    let name = crate::svg::escape(&f.name);
    for (jn, k) in model.hand.kinematics[f.kinematics]
        .joints
        .iter()
        .zip(stiffness(model, traj, i))
    {
        let jn = format!("{name}.{}", crate::svg::escape(jn));
        let _ = writeln!(
            w,
            "    <position name=\"{jn}\" joint=\"{jn}\" kp=\"{}\" kv=\"{}\"/>",
            num(k),
            num(2.0 * (k * ARMATURE).sqrt())
        );
    }
}

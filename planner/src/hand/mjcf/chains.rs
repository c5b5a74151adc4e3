//! The fingers as their joint chains in the MJCF model, for hands whose kinematics are given
//! as joints (`chain` or `urdf`): nested bodies with the chain's joints (hinge or slide, the
//! spec's limits), a capsule per link (it collides with the object, so the replay checks the
//! clearance too), the fingertip sphere at the chain's tip, and a Cartesian impedance at the
//! fingertip.
//!
//! **Stiffness and squeeze.** Each fingertip has three position servos on a site transmission
//! (the fingertip site against a site at the world origin, along x, y and z): the force they
//! apply at the tip reaches the joints through the chain's Jacobian, `τ = Jᵀ k (x* − x)`, so the
//! tip is as stiff as the spec's `stiffness` in every direction — the stiffness the commanded
//! penetration `tip + f / k` of [`crate::hand::trajectory`] assumes — whatever the joint
//! angles. Their targets are the sphere centre's, as for Cartesian fingertips, in world
//! coordinates. (Servos on the joints, `k_j = k ‖J_j‖²`, made the tip stiffness anisotropic
//! and the egg drifted 6.1° over its turn instead of 3.6°; BENCHMARKS.md.)
//!
//! **The fingertip turns with its link.** The planner's fingertip is a translating sphere; a
//! sphere fixed to the distal link also turns with it, so its contact would slide by
//! `r |ω_link × n|` against friction — the drift the chains showed beyond the Cartesian
//! fingertips (the egg's turn 4.00° off at its end on these tip servos, 2.39° on joint
//! servos). The trajectory rolls each such contact with its link instead
//! ([`crate::hand::trajectory`], `link_roll.rs`): 0.32° and 0.99° (BENCHMARKS.md).

use super::{num, vec3, TIP_MASS};
use crate::hand::chain::{Joint, JointKind};
use crate::hand::model::HandModel;
use crate::hand::trajectory::Trajectory;
use crate::hand::JointDynamics;
use std::fmt::Write;

/// The mass of a link the URDF gives none.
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

/// The MJCF name (after the finger's) of the mimic joint at chain index `j` following
/// independent joint `leader`.
fn mimic_name(joints: &[String], leader: usize, j: usize) -> String {
    format!(
        "{}~mimic{}",
        joints.get(leader).map_or("q", String::as_str),
        j + 1
    )
}

/// The `<equality>` of every mimic joint (URDF `<mimic>`): `q = multiplier · q_leader + offset`,
/// MuJoCo's `polycoef` `(offset, multiplier, 0, 0, 0)`. Nothing when no chain has one.
pub(super) fn mimic_xml(model: &HandModel, w: &mut String) {
    let mut lines = String::new();
    for f in &model.hand.fingers {
        let kin = &model.hand.kinematics[f.kinematics];
        let Some((joints, _)) = &kin.chain else {
            continue;
        };
        let finger = crate::xml::escape(&f.name);
        for (j, m) in joints
            .iter()
            .enumerate()
            .filter_map(|(j, jt)| jt.mimic.map(|m| (j, m)))
        {
            let _ = writeln!(
                lines,
                "    <joint joint1=\"{finger}.{}\" joint2=\"{finger}.{}\" polycoef=\"{} {} 0 0 0\"/>",
                crate::xml::escape(&mimic_name(&kin.joints, m.leader, j)),
                crate::xml::escape(&kin.joints[m.leader]),
                num(m.offset),
                num(m.multiplier)
            );
        }
    }
    if !lines.is_empty() {
        let _ = write!(w, "  <equality>\n{lines}  </equality>\n");
    }
}

/// The bodies of finger `i` (its base, one per joint, the fingertip).
pub(super) fn finger_xml(model: &HandModel, i: usize, tip_radius: f64, w: &mut String) {
    let h = &model.hand;
    let f = &h.fingers[i];
    let kin = &h.kinematics[f.kinematics];
    let Some((joints, tip)) = &kin.chain else {
        return;
    };
    let name = crate::xml::escape(&f.name);
    let yaw = rpy_quat(f.rpy);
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
    let dynamics = model.hand.joint_dynamics();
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
        let _ = writeln!(w, "{pad}{}", body_inertial_xml(kin, j));
        if joint.kind != JointKind::Fixed {
            let (jn, limit) = match joint.mimic {
                Some(m) => (mimic_name(&kin.joints, m.leader, j), None),
                None => (
                    names.next().map_or("q", String::as_str).to_string(),
                    limits.next(),
                ),
            };
            let servo = model.hand.servo;
            let _ = writeln!(
                w,
                "{pad}{}",
                joint_xml(&name, &jn, joint, limit, servo, dynamics)
            );
        }
        // the link's own shapes where the URDF gives them, else a capsule to the next joint
        // (or to the fingertip)
        if !kin.shapes.is_empty() {
            link_shapes_xml(model, i, j, &pad, w);
            continue;
        }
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
    let _ = writeln!(
        w,
        "{}{}",
        "  ".repeat(depth + 3),
        tip_body_xml(model, i, tip_radius)
    );
    for d in (0..=depth).rev() {
        let _ = writeln!(w, "{}</body>", "  ".repeat(d + 2));
    }
}

/// The `<inertial>` of the body after joint `j`: every moving body has mass, whether or not a
/// link starts there — the URDF's, or a placeholder.
fn body_inertial_xml(kin: &crate::hand::Kinematics, j: usize) -> String {
    match kin.inertials.iter().find(|i| i.joint == j) {
        Some(i) => super::shapes::inertial_xml(&i.inertial),
        None => format!(
            "<inertial pos=\"0 0 0\" mass=\"{}\" diaginertia=\"1e-4 1e-4 1e-4\"/>",
            num(LINK_MASS)
        ),
    }
}

/// The URDF collision shapes of finger `i`'s link after joint `j` (the tip link's sphere
/// excepted: the fingertip body stands for it). A fitted fingertip touches with the tip link's
/// own shape: the first one carries the finger's name (the replay counts its contacts).
fn link_shapes_xml(model: &HandModel, i: usize, j: usize, pad: &str, w: &mut String) {
    let f = &model.hand.fingers[i];
    let kin = &model.hand.kinematics[f.kinematics];
    let Some((joints, tip)) = &kin.chain else {
        return;
    };
    let last = j + 1 == joints.len();
    let mut named = !(last && f.tip_fit.is_some());
    for (k, ls) in kin.shapes.iter().enumerate().filter(|(_, s)| s.joint == j) {
        if last && super::shapes::is_tip_sphere(&ls.shape, *tip) {
            continue;
        }
        let mut geom = super::shapes::geom_xml(&ls.shape, &super::shapes::mesh_name(&f.name, k));
        if !named {
            let name = crate::xml::escape(&f.name);
            geom = geom.replacen("<geom ", &format!("<geom name=\"{name}\" "), 1);
            named = true;
        }
        let _ = writeln!(w, "{pad}{geom}");
    }
}

/// Finger `i`'s fingertip body: its site and the planner's fingertip sphere — the finger's
/// contact geom, unless the sphere was fitted to the tip link's shapes: then those touch (the
/// robot's own fingertip) and the sphere (`NAME_planned`) is only shown.
fn tip_body_xml(model: &HandModel, i: usize, tip_radius: f64) -> String {
    let f = &model.hand.fingers[i];
    let kin = &model.hand.kinematics[f.kinematics];
    let tip = kin.chain.as_ref().map_or([0.0; 3], |(_, t)| *t);
    let name = crate::xml::escape(&f.name);
    let sphere = match f.tip_fit {
        Some(_) => format!("name=\"{name}_planned\" contype=\"0\" conaffinity=\"0\" group=\"3\""),
        None => format!("name=\"{name}\""),
    };
    format!(
        "<body pos=\"{}\" gravcomp=\"1\"><site name=\"{name}_tip\"/><geom {sphere} type=\"sphere\" size=\"{}\" mass=\"{}\" rgba=\"0.3 0.4 0.8 1\"/></body>",
        vec3(tip),
        num(tip_radius.max(1e-4)),
        // the URDF's tip link already has its mass
        num(if kin.inertials.is_empty() { TIP_MASS } else { 0.0 })
    )
}

/// A moving joint's `<joint>`: a hinge or a slide named `finger.joint`, with its range and
/// the joint's own armature and damping (the spec's `[servo]`, else the default of the hand's
/// chains, [`JointDynamics::of_links`]: the tip servos damp the tip's motion, this the
/// chain's own); on
/// a joint servo the links' gravity compensation goes through the actuator
/// (`actuatorgravcomp`: a servo's gravity feed-forward, within its torque limit).
fn joint_xml(
    finger: &str,
    joint_name: &str,
    joint: &Joint,
    limit: Option<&[f64; 2]>,
    servo: Option<crate::hand::Servo>,
    dynamics: JointDynamics,
) -> String {
    let kind = if joint.kind == JointKind::Prismatic {
        "slide"
    } else {
        "hinge"
    };
    let range = limit
        .map(|l| format!(" range=\"{} {}\"", num(l[0]), num(l[1])))
        .unwrap_or_default();
    let through = if servo.is_some() {
        " actuatorgravcomp=\"true\""
    } else {
        ""
    };
    format!(
        "<joint name=\"{finger}.{}\" type=\"{kind}\" axis=\"{}\" armature=\"{}\" damping=\"{}\"{range}{through}/>",
        crate::xml::escape(joint_name),
        vec3(joint.axis),
        num(dynamics.armature),
        num(dynamics.damping)
    )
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

/// The site every fingertip servo measures from (in the world body).
pub(super) const ORIGIN: &str = "<site name=\"origin\" pos=\"0 0 0\"/>";

/// The fingertip servos of finger `i` (module docs): stiffness `k`, damping `kv`.
pub(super) fn actuators_xml(model: &HandModel, i: usize, k: f64, kv: f64, w: &mut String) {
    if let Some(servo) = model.hand.servo {
        return joint_actuators_xml(model, i, servo, w);
    }
    let name = crate::xml::escape(&model.hand.fingers[i].name);
    for (a, gear) in ["x", "y", "z"]
        .iter()
        .zip(["1 0 0 0 0 0", "0 1 0 0 0 0", "0 0 1 0 0 0"])
    {
        let _ = writeln!(
            w,
            "    <position name=\"{name}_{a}\" site=\"{name}_tip\" refsite=\"origin\" gear=\"{gear}\" kp=\"{}\" kv=\"{}\"/>",
            num(k),
            num(kv)
        );
    }
}

/// With the spec's `[servo]`: a position servo on every independent joint of finger `i`
/// (`kp`, `kv` = `kd`, the torque limit as the force range), named `finger.joint` like the
/// joint and the column of `targets.csv` that drives it (mimic joints follow their equality).
fn joint_actuators_xml(model: &HandModel, i: usize, servo: crate::hand::Servo, w: &mut String) {
    let f = &model.hand.fingers[i];
    let finger = crate::xml::escape(&f.name);
    let limit = servo
        .torque_limit
        .map(|l| {
            format!(
                " forcelimited=\"true\" forcerange=\"{} {}\"",
                num(-l),
                num(l)
            )
        })
        .unwrap_or_default();
    for j in &model.hand.kinematics[f.kinematics].joints {
        let j = crate::xml::escape(j);
        let _ = writeln!(
            w,
            "    <position name=\"{finger}.{j}\" joint=\"{finger}.{j}\" kp=\"{}\" kv=\"{}\"{limit}/>",
            num(servo.kp),
            num(servo.kd)
        );
    }
}

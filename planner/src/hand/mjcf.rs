//! Export of a hand and its trajectory to MuJoCo: an MJCF model (`hand.xml`) and the actuator
//! targets over time (`targets.csv`), replayed by `examples/replay/mujoco_replay.py`.
//!
//! **The model.** The object is a free body: MuJoCo's exact `sphere` or `ellipsoid` where the
//! chart lies on one ([`ObjectShape`]), otherwise a mesh of `c(u, v)` sampled over the chart (the
//! spec's `u` range, each end ring closed by a flat cap), checked convex — MuJoCo collides with
//! a mesh's convex hull, so a non-convex object is refused with where it is concave. Every
//! fingertip is a sphere of the spec's `radius` ([`tip_radius`]) on three slide joints with
//! position servos of the spec's `stiffness` (critically damped): a Cartesian fingertip, the
//! joint trajectory's fingertip path made physical. Contacts have the spec's μ in elliptic
//! cones (`condim` 3 for point contact; 4, with torsional friction, for soft fingers, whose
//! fingertips also get three spin hinges on servos). Gravity is the spec's `[object] load` on
//! the object's unit mass (none by default), which the commanded forces balance.
//!
//! **The targets.** Per sample, each sphere centre's target: the plan's fingertip (the contact
//! point out by `r` along the surface normal: the sphere touches the object there) moved into
//! the object by `f / stiffness` (the commanded squeeze of [`super::trajectory`]). With the spec's `radius`
//! the plan moves the contact on the object as the object turns (the rolling of
//! [`super::hand_system`]), so the sphere's centre keeps the velocity of the object's material point
//! at the contact and nothing slips; a soft fingertip also spins with the object about the
//! normal ([`super::trajectory::Sample::spins`]), so its torsion does not slip either.
//! (Planned with point fingers and replayed with a sphere, it would slide by `r |ω × n|`,
//! which friction resists: the egg then drifts by about 0.6° per subsegment with r = 0.02,
//! 1.6° with 0.05.)
//!
//! **Finger chains.** Where every finger's kinematics is given as joints (`chain` or `urdf`),
//! the fingers are their chains instead: nested bodies with the chain's joints and limits, a
//! capsule per link (colliding with the object), the fingertip sphere at the chain's tip on
//! Cartesian servos through the chain (a site transmission: the same stiffness and targets as
//! a Cartesian fingertip, the torques `Jᵀ f` at the joints), and a keyframe `start` where the
//! trajectory starts. Fingers given by tip expressions have no joints with axes to
//! build, so they are Cartesian fingertips; their joint angles are in `joints.csv`.

use super::hand_plan::HandPlan;
use super::model::{HandError, HandModel};
use super::trajectory::Trajectory;
use crate::rotation::{cross, dot, Rotation};
use nalgebra::Vector3;
use std::fmt::Write;

mod chains;
mod object;
mod shapes;

pub use object::{ObjectShape, ON_QUADRIC};

/// The sphere radius for point fingers (`radius = 0`), as a fraction of the object's size.
const POINT_TIP: f64 = 0.002;

/// Finger `i`'s fingertip sphere radius in the model: its `radius`, or for a point finger a
/// sphere of 0.2 % of the object's size (the plan does not roll it; it slides by `r |ω × n|`).
pub fn tip_radius(model: &HandModel, i: usize) -> f64 {
    if model.hand.fingers[i].radius > 0.0 {
        return model.hand.fingers[i].radius;
    }
    let (vs, _) = mesh(model);
    POINT_TIP * vs.iter().map(|v| dot(*v, *v).sqrt()).fold(0.0, f64::max)
}

/// Mesh resolution over `(u, v)` (a non-quadric object's). At 80 × 128 a face is within
/// 0.25 of the sag of the 40 × 64 grid's (which left the egg's faces ~10⁻³ of its size inside
/// its surface): the egg on its joint servos ended 0.95° → 0.78° off, on its chains 0.32° →
/// 0.27°, on its fingertip servos 0.061° → 0.028°, each replay as fast (BENCHMARKS.md).
const MESH: (usize, usize) = (80, 128);

/// Mass of the object and of each fingertip (model units).
const OBJECT_MASS: f64 = 1.0;
const TIP_MASS: f64 = 0.05;

/// Rotor inertia and stiffness of the fingertip's spin servos (model units).
const SPIN_ARMATURE: f64 = 0.01;
const SPIN_STIFFNESS: f64 = 100.0;

/// A triangle mesh: vertices (object frame) and outward triangles.
pub type Mesh = (Vec<[f64; 3]>, Vec<[usize; 3]>);

/// The object mesh.
fn mesh(model: &HandModel) -> Mesh {
    let (nu, nv) = MESH;
    let mut vs = Vec::with_capacity(nu * nv + 2);
    for (u, v) in model.surface.grid(nu, nv, strata_spec::Rows::Ends) {
        vs.push(model.surface(u, v).0);
    }
    let ring_centre = |a: usize| {
        let mut c = [0.0; 3];
        for b in 0..nv {
            (0..3).for_each(|k| c[k] += vs[a * nv + b][k] / nv as f64);
        }
        c
    };
    let (low, high) = (ring_centre(0), ring_centre(nu - 1));
    vs.push(low);
    vs.push(high);
    let (lo, hi) = (nu * nv, nu * nv + 1);
    let mut faces = Vec::new();
    for a in 0..nu - 1 {
        for b in 0..nv {
            let (p, q) = (a * nv + b, a * nv + (b + 1) % nv);
            let (r, s) = (p + nv, q + nv);
            faces.push([p, q, s]);
            faces.push([p, s, r]);
        }
    }
    for b in 0..nv {
        faces.push([lo, (b + 1) % nv, b]);
        let top = (nu - 1) * nv;
        faces.push([hi, top + b, top + (b + 1) % nv]);
    }
    // orient every face outward (away from the centroid of the vertices)
    let n = vs.len() as f64;
    let centroid: [f64; 3] =
        (vs.iter().map(|v| Vector3::from(*v)).sum::<Vector3<f64>>() / n).into();
    for f in &mut faces {
        let (a, b, c) = (vs[f[0]], vs[f[1]], vs[f[2]]);
        let nrm = cross(sub(b, a), sub(c, a));
        if dot(nrm, sub(a, centroid)) < 0.0 {
            f.swap(1, 2);
        }
    }
    (vs, faces)
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Whether the surface is convex: every mesh vertex lies behind the tangent plane of every
/// chart point of the mesh grid, `(v − c) · n ≤ 1e-3 · size` with `n` the chart's outward normal
/// at `c` — the exact test of a convex surface, sampled. (A test against each grid triangle's
/// plane refuses convex objects with flat parts, such as a rounded cube: a grid's quads there
/// are not planar.) Else the largest height above a tangent plane, and the chart point.
fn convexity(model: &HandModel, vs: &[[f64; 3]]) -> Result<(), (f64, [f64; 3])> {
    let size = vs.iter().map(|v| dot(*v, *v).sqrt()).fold(0.0, f64::max);
    let (nu, nv) = MESH;
    let mut worst = (0.0, [0.0; 3]);
    for (u, v) in model.surface.grid(nu, nv, strata_spec::Rows::Ends) {
        let (c, n) = model.surface(u, v);
        for p in vs {
            let h = dot(sub(*p, c), n);
            if h > worst.0 {
                worst = (h, c);
            }
        }
    }
    if worst.0 > 1e-3 * size {
        Err(worst)
    } else {
        Ok(())
    }
}

/// The object mesh, checked convex: MuJoCo collides with a mesh's convex hull, so a concave
/// object would be replayed as another one.
pub fn check_convex(model: &HandModel) -> Result<Mesh, HandError> {
    let (vs, faces) = mesh(model);
    match convexity(model, &vs) {
        Ok(()) => Ok((vs, faces)),
        Err((h, at)) => Err(HandError::NotConvex {
            height: h,
            at: vec3(at),
        }),
    }
}

fn num(v: f64) -> String {
    format!("{v:.9}")
}

fn vec3(v: [f64; 3]) -> String {
    format!("{} {} {}", num(v[0]), num(v[1]), num(v[2]))
}

/// The centre of finger `i`'s sphere at sample `s`: its target (for fingertips of the spec's
/// radius already the sphere's centre), out by `extra` along the normal (the small sphere of
/// point fingers).
fn centre(traj: &Trajectory, s: usize, i: usize, extra: f64) -> [f64; 3] {
    let x = &traj.samples[s];
    (Vector3::from(x.targets[i]) + Vector3::from(x.normals[i]) * extra).into()
}

/// Where finger `i`'s sphere starts: touching the object at the first sample's contact.
fn rest(traj: &Trajectory, i: usize, extra: f64) -> [f64; 3] {
    let x = &traj.samples[0];
    (Vector3::from(x.tips[i]) + Vector3::from(x.normals[i]) * extra).into()
}

/// The MJCF model of the hand's object and fingertips (see the module docs), with the
/// fingertips where the trajectory starts.
pub fn model_xml(model: &HandModel, traj: &Trajectory) -> Result<String, HandError> {
    let object = ObjectShape::of(model)?;
    let h = &model.hand;
    let kv = 2.0 * (h.stiffness * TIP_MASS).sqrt();
    let mut x = String::new();
    let w = &mut x;
    header_xml(model, &object, w);
    let _ = writeln!(w, "  <worldbody>");
    let _ = writeln!(
        w,
        "    <light pos=\"0 0 6\" dir=\"0 0 -1\"/>\n    <body name=\"object\">\n      <freejoint name=\"object\"/>\n      <geom name=\"object\" {} mass=\"{}\" rgba=\"0.9 0.8 0.6 1\"/>\n    </body>",
        object.geom_attributes(),
        num(object_mass(model))
    );
    let chained = chains::chains(model).is_some();
    if chained {
        let _ = writeln!(w, "    {}", chains::ORIGIN);
    }
    shapes::palm_xml(model, w);
    for i in 0..h.fingers.len() {
        let tip_radius = tip_radius(model, i);
        if chained {
            chains::finger_xml(model, i, tip_radius, w);
        } else {
            tip_body_xml(model, traj, i, tip_radius, w);
        }
    }
    let _ = writeln!(w, "  </worldbody>");
    if chained {
        chains::mimic_xml(model, w);
    }
    let _ = writeln!(w, "  <actuator>");
    for i in 0..h.fingers.len() {
        if chained {
            chains::actuators_xml(model, i, h.stiffness, kv, w);
        } else {
            tip_actuators_xml(model, i, kv, w);
        }
    }
    let _ = writeln!(w, "  </actuator>");
    if chained {
        chains::keyframe_xml(traj, w);
    }
    let _ = writeln!(w, "</mujoco>");
    Ok(x)
}

/// The banner, compiler, options (the spec's load as gravity on the object's mass), contact
/// defaults (the spec's μ, a soft finger's torsion) and the object's mesh where it is one.
fn header_xml(model: &HandModel, object: &ObjectShape, w: &mut String) {
    let h = &model.hand;
    let mu = h.mu;
    let (condim, torsion) = match h.model {
        super::ContactModel::Point => (3, 0.0),
        super::ContactModel::Soft { torsion } => (4, torsion * mu),
    };
    let friction = format!("{} {} 0.0001", num(mu), num(torsion.max(1e-4)));
    let drive = if drives_joints(model) {
        "finger chains on joint position servos"
    } else {
        "fingertip spheres on position servos"
    };
    let _ = writeln!(
        w,
        "<!-- strata: MuJoCo model of hand `{}` ({}, {drive}); generated, do not edit -->",
        h.name,
        object.describe()
    );
    let _ = writeln!(w, "<mujoco model=\"{}\">", crate::xml::escape(&h.name));
    let _ = writeln!(w, "  <compiler angle=\"radian\"/>");
    // the spec's weight and load on the object as gravity on its mass, `g + load / m` (the
    // fingertips' servos hold their own small weight)
    let m = object_mass(model);
    let g = match h.weight {
        None => h.load.map(|c| c / m),
        Some(wt) => [0, 1, 2].map(|k| wt.gravity[k] + h.load[k] / m),
    };
    // MuJoCo's soft contacts let a contact inside its friction cone creep (the ball the
    // Allegro carries by friction sank 0.05–0.08 mm/s under constant servo targets): the
    // noslip pass removes that creep, so friction acts as Coulomb's law does on a fingertip
    let _ = writeln!(
        w,
        "  <option timestep=\"0.0005\" gravity=\"{}\" cone=\"elliptic\" impratio=\"10\" noslip_iterations=\"5\" integrator=\"implicitfast\"/>",
        vec3(g)
    );
    let _ = writeln!(
        w,
        "  <default><geom condim=\"{condim}\" friction=\"{friction}\" solref=\"0.002 1\" solimp=\"0.95 0.99 0.0001\"/></default>"
    );
    let mut assets = String::new();
    if let ObjectShape::Mesh((vs, faces)) = object {
        let verts: Vec<String> = vs.iter().map(|v| vec3(*v)).collect();
        let tris: Vec<String> = faces
            .iter()
            .map(|f| format!("{} {} {}", f[0], f[1], f[2]))
            .collect();
        let _ = writeln!(
            assets,
            "    <mesh name=\"object\" vertex=\"{}\" face=\"{}\"/>",
            verts.join(" "),
            tris.join(" ")
        );
    }
    shapes::assets_xml(model, &mut assets);
    if assets.is_empty() {
        return;
    }
    let _ = write!(w, "  <asset>\n{assets}");
    let _ = writeln!(w, "  </asset>");
}

/// Finger `i` as a fingertip sphere on three slides (and a soft finger's spin hinges), placed
/// where the trajectory starts.
fn tip_body_xml(model: &HandModel, traj: &Trajectory, i: usize, tip_radius: f64, w: &mut String) {
    let h = &model.hand;
    let name = crate::xml::escape(&h.fingers[i].name);
    let _ = writeln!(
        w,
        "    <body name=\"{name}\" pos=\"{}\">",
        vec3(rest(traj, i, tip_radius - h.fingers[i].radius))
    );
    for (k, axis) in ["1 0 0", "0 1 0", "0 0 1"].iter().enumerate() {
        let _ = writeln!(
            w,
            "      <joint name=\"{name}_{}\" type=\"slide\" axis=\"{axis}\"/>",
            ["x", "y", "z"][k]
        );
    }
    // a soft fingertip's spin about the contact normal (Sample::spins), as x-y-z hinges
    for (k, axis) in ["1 0 0", "0 1 0", "0 0 1"]
        .iter()
        .enumerate()
        .filter(|_| is_soft(model))
    {
        let _ = writeln!(
            w,
            "      <joint name=\"{name}_r{}\" type=\"hinge\" axis=\"{axis}\" armature=\"{}\"/>",
            ["x", "y", "z"][k],
            num(SPIN_ARMATURE)
        );
    }
    let _ = writeln!(
        w,
        "      <geom name=\"{name}\" type=\"sphere\" size=\"{}\" mass=\"{}\" rgba=\"0.3 0.4 0.8 1\"/>\n    </body>",
        num(tip_radius.max(1e-4)),
        num(TIP_MASS)
    );
}

/// Finger `i`'s fingertip servos: position actuators on its slides (and spin hinges).
fn tip_actuators_xml(model: &HandModel, i: usize, kv: f64, w: &mut String) {
    let h = &model.hand;
    let name = crate::xml::escape(&h.fingers[i].name);
    let kv_spin = 2.0 * (SPIN_STIFFNESS * SPIN_ARMATURE).sqrt();
    for a in ["x", "y", "z"] {
        let _ = writeln!(
            w,
            "    <position name=\"{name}_{a}\" joint=\"{name}_{a}\" kp=\"{}\" kv=\"{}\"/>",
            num(h.stiffness),
            num(kv)
        );
    }
    for a in ["rx", "ry", "rz"].iter().filter(|_| is_soft(model)) {
        let _ = writeln!(
            w,
            "    <position name=\"{name}_{a}\" joint=\"{name}_{a}\" kp=\"{}\" kv=\"{}\"/>",
            num(SPIN_STIFFNESS),
            num(kv_spin)
        );
    }
}

/// Whether the model drives the fingers at their joints: every finger given as joints and the
/// spec's `[servo]` (a position servo per joint, sent `q + τ / kp`); else fingertip servos.
pub fn drives_joints(model: &HandModel) -> bool {
    model.hand.servo.is_some() && chains::chains(model).is_some()
}

/// The object's mass in the model: the spec's `[object] mass`, else [`OBJECT_MASS`].
fn object_mass(model: &HandModel) -> f64 {
    model.hand.weight.map_or(OBJECT_MASS, |w| w.mass)
}

/// Soft fingers transmit torsion: their fingertips get spin hinges that follow the object's
/// spin about the normal ([`super::trajectory::Sample::spins`]); point contacts need none.
fn is_soft(model: &HandModel) -> bool {
    matches!(model.hand.model, super::ContactModel::Soft { .. })
}

/// The angles `(a, b, c)` of the hinge chain x, y, z with `R = R_x(a) R_y(b) R_z(c)`.
fn xyz_angles(r: &Rotation) -> [f64; 3] {
    let b = r[(0, 2)].clamp(-1.0, 1.0).asin();
    let a = (-r[(1, 2)]).atan2(r[(2, 2)]);
    let c = (-r[(0, 1)]).atan2(r[(0, 0)]);
    [a, b, c]
}

/// Unit quaternion `(w, x, y, z)` of a rotation matrix (Shepperd's method, by nalgebra).
fn quaternion(r: &Rotation) -> [f64; 4] {
    let m = *r.matrix();
    let q = nalgebra::UnitQuaternion::from_matrix(&m);
    [q.w, q.i, q.j, q.k]
}

/// The actuator targets over time, as CSV: `time`, the subsegment (1-based; 0 at the start),
/// per finger the fingertip servos' targets `finger_x, finger_y, finger_z` (the sphere centre
/// minus its initial position for Cartesian fingertips, in world coordinates for finger
/// chains), whether it touches and, for soft fingers, its spin hinges `finger_rx,
/// finger_ry, finger_rz` ([`super::trajectory::Sample::spins`]), then the planned object pose
/// (`px, py, pz, qw, qx, qy, qz`).
pub fn targets_csv(model: &HandModel, plan: &HandPlan, traj: &Trajectory) -> String {
    let soft = is_soft(model);
    let nf = model.hand.fingers.len();
    let mut header = vec!["time".to_string(), "subsegment".into()];
    let chained = chains::chains(model).is_some();
    for f in &model.hand.fingers {
        for a in ["x", "y", "z"] {
            header.push(format!("{}_{a}", f.name));
        }
        header.push(format!("{}_contact", f.name));
        for a in ["rx", "ry", "rz"].iter().filter(|_| soft) {
            header.push(format!("{}_{a}", f.name));
        }
    }
    // with the spec's servos, chained fingers are driven at their joints: q + τ / kp
    let servo = model.hand.servo.filter(|_| chained);
    if servo.is_some() {
        for f in &model.hand.fingers {
            for j in &model.hand.kinematics[f.kinematics].joints {
                header.push(format!("{}.{j}", f.name));
            }
        }
    }
    let joint_targets = servo.map(|_| super::joint_space::joint_space(model, traj));
    header.extend(["px", "py", "pz", "qw", "qx", "qy", "qz"].map(String::from));
    let mut out = crate::csv::line(&header) + "\n";
    // each finger's model sphere beyond its planned radius (a point finger's is sized by the
    // object's mesh: made once, not per sample)
    let extra: Vec<f64> = (0..nf)
        .map(|i| tip_radius(model, i) - model.hand.fingers[i].radius)
        .collect();
    let start: Vec<[f64; 3]> = (0..nf).map(|i| rest(traj, i, extra[i])).collect();
    for (s, x) in traj.samples.iter().enumerate() {
        let sub = x
            .segment
            .map_or(0, |k| plan.charts.iter().filter(|&&c| c <= k).count());
        let mut row = vec![format!("{}", x.time), sub.to_string()];
        for (i, c) in start.iter().enumerate() {
            // chain fingertips are servoed from the world origin, Cartesian ones from rest
            let p = centre(traj, s, i, extra[i]);
            let from = if chained { [0.0; 3] } else { *c };
            row.extend((0..3).map(|k| format!("{}", p[k] - from[k])));
            row.push(u8::from(x.contact[i]).to_string());
            if soft {
                row.extend(xyz_angles(&x.spins[i]).iter().map(|v| format!("{v}")));
            }
        }
        if let (Some(servo), Some(js)) = (servo, &joint_targets) {
            for (q, tau) in x.joints.iter().zip(&js[s].torque) {
                row.extend(
                    q.iter()
                        .zip(tau)
                        .map(|(q, t)| format!("{}", servo.target(*q, *t))),
                );
            }
        }
        row.extend(x.position.iter().map(|v| format!("{v}")));
        row.extend(quaternion(&x.rotation).iter().map(|v| format!("{v}")));
        out += &(row.join(",") + "\n");
    }
    out
}

//! The URDF's own bodies in the MJCF model: every link's collision shapes as geoms (boxes,
//! cylinders, spheres, capsules, and meshes as their convex hulls — MuJoCo collides with a
//! mesh's hull anyway), its `<inertial>` as the body's mass and inertia, and the palm's shapes
//! fixed in the world.
//!
//! The link and palm geoms collide with the object only (`contype 2`, `conaffinity 1`; the
//! object is `1`/`1`): the planner has already checked the fingers' solids against each other
//! and the palm, and a model's links touching at their joints would otherwise push each other
//! apart. The fingertip's own sphere stands for the tip link's sphere shape, which is left out.

use super::{num, vec3};
use crate::hand::model::HandModel;
use std::fmt::Write;
use strata_spec::collision::{Geometry, Shape};
use strata_spec::inertial::Inertial;

/// The collision classes of the hand's geoms: they touch the object, not each other.
pub(super) const HAND_GEOM: &str = "contype=\"2\" conaffinity=\"1\"";

/// A shape's `pos`/`quat` attributes (its frame in the body's).
fn placement(s: &Shape) -> String {
    let r = nalgebra::Matrix3::from_fn(|i, j| s.rotation[i][j]);
    let q = nalgebra::UnitQuaternion::from_matrix(&r);
    format!(
        "pos=\"{}\" quat=\"{} {} {} {}\"",
        vec3(s.xyz),
        num(q.w),
        num(q.i),
        num(q.j),
        num(q.k)
    )
}

/// The MJCF name of hull mesh `k` of `owner` (a finger's link, or the palm).
pub(super) fn mesh_name(owner: &str, k: usize) -> String {
    crate::xml::escape(&format!("{owner}~hull{k}"))
}

/// A shape's `<geom>` (a hull refers to its mesh asset `mesh`).
pub(super) fn geom_xml(s: &Shape, mesh: &str) -> String {
    let kind = match &s.geometry {
        Geometry::Box { size } => format!("type=\"box\" size=\"{}\"", vec3(size.map(|v| 0.5 * v))),
        Geometry::Cylinder { radius, length } => format!(
            "type=\"cylinder\" size=\"{} {}\"",
            num(*radius),
            num(0.5 * length)
        ),
        Geometry::Sphere { radius } => format!("type=\"sphere\" size=\"{}\"", num(*radius)),
        Geometry::Capsule { radius, length } => format!(
            "type=\"capsule\" size=\"{} {}\"",
            num(*radius),
            num(0.5 * length)
        ),
        Geometry::Hull { .. } => format!("type=\"mesh\" mesh=\"{mesh}\""),
    };
    format!(
        "<geom {kind} {} {HAND_GEOM} mass=\"0\" rgba=\"0.5 0.5 0.6 1\"/>",
        placement(s)
    )
}

/// A hull's `<mesh>` asset (its points as vertices; MuJoCo takes their hull).
pub(super) fn mesh_xml(s: &Shape, name: &str) -> Option<String> {
    let Geometry::Hull { points } = &s.geometry else {
        return None;
    };
    let v: Vec<String> = points.iter().map(|p| vec3(*p)).collect();
    Some(format!(
        "    <mesh name=\"{name}\" vertex=\"{}\"/>",
        v.join(" ")
    ))
}

/// A link's `<inertial>`: the URDF's mass and centre of mass, and its inertia turned from the
/// inertia frame into the link's (`R I Rᵀ`, `R` the frame's `rpy`), as `fullinertia`.
pub(super) fn inertial_xml(i: &Inertial) -> String {
    let r = nalgebra::Rotation3::from_euler_angles(i.rpy[0], i.rpy[1], i.rpy[2]);
    let [xx, xy, xz, yy, yz, zz] = i.inertia;
    let t = nalgebra::Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz);
    let l = r.matrix() * t * r.matrix().transpose();
    let full = [
        l[(0, 0)],
        l[(1, 1)],
        l[(2, 2)],
        l[(0, 1)],
        l[(0, 2)],
        l[(1, 2)],
    ];
    let full: Vec<String> = full.iter().map(|v| num(*v)).collect();
    format!(
        "<inertial pos=\"{}\" mass=\"{}\" fullinertia=\"{}\"/>",
        vec3(i.xyz),
        num(i.mass),
        full.join(" ")
    )
}

/// The mesh assets of every hull: the fingers' link shapes and the palm's.
pub(super) fn assets_xml(model: &HandModel, w: &mut String) {
    let h = &model.hand;
    for f in &h.fingers {
        for (k, s) in h.kinematics[f.kinematics].shapes.iter().enumerate() {
            if let Some(line) = mesh_xml(&s.shape, &mesh_name(&f.name, k)) {
                let _ = writeln!(w, "{line}");
            }
        }
    }
    for (k, s) in h.palm.iter().enumerate() {
        if let Some(line) = mesh_xml(s, &mesh_name("palm", k)) {
            let _ = writeln!(w, "{line}");
        }
    }
}

/// The palm's geoms, fixed in the world (its shapes are in the world frame already).
pub(super) fn palm_xml(model: &HandModel, w: &mut String) {
    for (k, s) in model.hand.palm.iter().enumerate() {
        let _ = writeln!(w, "    {}", geom_xml(s, &mesh_name("palm", k)));
    }
}

/// Whether shape `s` is the fingertip's sphere (centred on the chain's tip `tip` in the last
/// link's frame): the finger's own fingertip geom stands for it.
pub(super) fn is_tip_sphere(s: &Shape, tip: [f64; 3]) -> bool {
    let centred = (0..3).all(|k| (s.xyz[k] - tip[k]).abs() <= 1e-9);
    matches!(s.geometry, Geometry::Sphere { .. }) && centred
}

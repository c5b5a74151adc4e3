//! The hand's solids: every link's and the palm's collision shapes (a URDF's `<collision>`
//! elements, [`strata_spec::collision`]) as convex solids, placed by the chain's forward
//! kinematics, and their signed distances to the object and to each other.
//!
//! - **Solids.** Boxes, cylinders, spheres and capsules as given; a mesh as the convex hull of
//!   its vertices (or, where the hull is degenerate, the box around them). A finger whose
//!   chain carries no shapes (`[[kinematics]]` given as expressions, or a chain without
//!   `<collision>`) is, for the finger–finger test, capsules of half the fingertip radius along
//!   its links and a sphere of the fingertip radius at its tip — the MuJoCo export's model of it.
//! - **Against the object**, a solid's clearance is the least signed distance *to the solid*
//!   of the object's surface points: the 24 × 48 chart samples, the best refined by a pattern
//!   search in `(u, v)`. Apart, that is the distance between solid and object; overlapping, it
//!   is minus the depth of the deepest surface point inside the solid; a solid wholly inside
//!   the object is caught by the signed distance of its centre. The fingertip link's own
//!   shapes are not checked against the object: the tip touches it on purpose.
//! - **Between solids** (fingers against each other, the palm against the fingers): the
//!   signed distance by GJK/EPA (parry3d): the gap, or minus the penetration depth. A link
//!   is not checked against the palm it hangs from directly.

use super::model::HandModel;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use parry3d_f64::query;
use parry3d_f64::shape::SharedShape;
use std::borrow::Cow;
use strata_spec::chain::{rpy_matrix, Joint, JointKind};
use strata_spec::collision::{Geometry, Shape};

mod object;

/// One convex solid on a link (or the palm): the shape, its pose in the link's frame (the
/// world's for the palm), the radius of a ball about that pose holding it.
#[derive(Clone)]
pub(crate) struct Solid {
    shape: SharedShape,
    local: Isometry3<f64>,
    radius: f64,
    /// The chain joint whose child link carries it.
    joint: usize,
    /// The link's name.
    pub(crate) link: String,
}

/// One joint as numbers: its origin's transform, unit axis, kind and the joint it mimics.
type JointFrame = (
    Isometry3<f64>,
    Vector3<f64>,
    JointKind,
    Option<strata_spec::chain::Mimic>,
);

/// A chain's joints as numbers, for the link frames.
#[derive(Clone)]
struct ChainFrames {
    joints: Vec<JointFrame>,
}

/// The solids of a hand: per kinematics its links' solids and its chain, and the palm's.
#[derive(Clone, Default)]
pub(crate) struct Solids {
    links: Vec<Vec<Solid>>,
    chains: Vec<Option<ChainFrames>>,
    palm: Vec<Solid>,
    step: std::sync::OnceLock<f64>,
}

/// A place on the hand a distance was found at: a finger's link, or the palm.
#[derive(Clone, Debug, PartialEq)]
pub struct Part {
    /// The finger (index into the hand's fingers), `None` for the palm.
    pub finger: Option<usize>,
    /// The link's name (`link k` for a finger without shapes, `tip` for its tip sphere).
    pub link: String,
}

fn isometry(rotation: &[[f64; 3]; 3], xyz: [f64; 3]) -> Isometry3<f64> {
    let r = crate::rotation::from_rows(*rotation);
    Isometry3::from_parts(
        Translation3::from(Vector3::from(xyz)),
        UnitQuaternion::from_rotation_matrix(&r),
    )
}

/// The solid of `s`: its shape and its pose (a cylinder's axis is parry's y, the URDF's z).
fn solid(s: &Shape, joint: usize, link: &str) -> Solid {
    let mut local = isometry(&s.rotation, s.xyz);
    let shape = match &s.geometry {
        Geometry::Box { size } => SharedShape::cuboid(size[0] / 2.0, size[1] / 2.0, size[2] / 2.0),
        Geometry::Sphere { radius } => SharedShape::ball(*radius),
        Geometry::Cylinder { radius, length } => {
            local *=
                UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
            SharedShape::cylinder(length / 2.0, *radius)
        }
        Geometry::Capsule { radius, length } => SharedShape::capsule_z(length / 2.0, *radius),
        Geometry::Hull { points } => hull(points),
    };
    Solid {
        shape,
        local,
        radius: s.bounding_radius(),
        joint,
        link: link.to_string(),
    }
}

/// The convex hull of `points`, or the box around them where the hull is degenerate (flat).
fn hull(points: &[[f64; 3]]) -> SharedShape {
    let pts: Vec<Point3<f64>> = points.iter().map(|p| Point3::from(*p)).collect();
    SharedShape::convex_hull(&pts).unwrap_or_else(|| {
        let (lo, hi) = pts.iter().fold(
            (
                Vector3::repeat(f64::INFINITY),
                Vector3::repeat(f64::NEG_INFINITY),
            ),
            |(lo, hi), p| (lo.inf(&p.coords), hi.sup(&p.coords)),
        );
        let half = ((hi - lo) / 2.0).map(|v| v.max(1e-9));
        let c = (hi + lo) / 2.0;
        let cube = SharedShape::cuboid(half.x, half.y, half.z);
        SharedShape::compound(vec![(Isometry3::translation(c.x, c.y, c.z), cube)])
    })
}

impl ChainFrames {
    fn new(joints: &[Joint]) -> ChainFrames {
        let joints = joints
            .iter()
            .map(|j| {
                let o = j.origin.clone().map(|s| s.parse().unwrap_or(0.0));
                let n = j.axis.iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-300);
                (
                    isometry(&rpy_matrix(j.rpy), o),
                    Vector3::from(j.axis) / n,
                    j.kind,
                    j.mimic,
                )
            })
            .collect();
        ChainFrames { joints }
    }

    /// The child link frame of every joint at joint values `theta`, in the chain's base frame.
    fn frames(&self, theta: &[f64]) -> Vec<Isometry3<f64>> {
        let mut at = Isometry3::identity();
        let mut independent = 0;
        self.joints
            .iter()
            .map(|(origin, axis, kind, mimic)| {
                at *= origin;
                let q = match (kind, mimic) {
                    (JointKind::Fixed, _) => 0.0,
                    (_, Some(m)) => m.multiplier * theta[m.leader] + m.offset,
                    (_, None) => {
                        independent += 1;
                        theta[independent - 1]
                    }
                };
                match kind {
                    JointKind::Fixed => {}
                    JointKind::Revolute => {
                        at *= UnitQuaternion::from_axis_angle(
                            &nalgebra::Unit::new_unchecked(*axis),
                            q,
                        )
                    }
                    JointKind::Prismatic => at *= Translation3::from(axis * q),
                }
                at
            })
            .collect()
    }
}

impl Solids {
    /// The solids of `hand`'s links and palm.
    pub(crate) fn new(hand: &strata_spec::Hand) -> Solids {
        let links = hand
            .kinematics
            .iter()
            .map(|k| {
                k.shapes
                    .iter()
                    .map(|s| solid(&s.shape, s.joint, &s.link))
                    .collect()
            })
            .collect();
        let chains = hand
            .kinematics
            .iter()
            .map(|k| k.chain.as_ref().map(|(j, _)| ChainFrames::new(j)))
            .collect();
        let palm = hand
            .palm
            .iter()
            .map(|s| solid(s, usize::MAX, "palm"))
            .collect();
        Solids {
            links,
            chains,
            palm,
            step: std::sync::OnceLock::new(),
        }
    }

    /// The largest distance between neighbouring points of the surface's sample grid (rows of
    /// 48 in `v`, 24 rows in `u`): no surface point is farther than this from a sample.
    fn grid_step(&self, surface: &strata_spec::Surface) -> f64 {
        *self.step.get_or_init(|| {
            let g = surface.samples();
            let next = |k: usize| [k - k % 48 + (k + 1) % 48, k + 48];
            (0..g.len())
                .flat_map(|k| next(k).map(move |j| (k, j)))
                .filter(|&(_, j)| j < g.len())
                .map(|(k, j)| (g[k].2 - g[j].2).norm())
                .fold(0.0, f64::max)
        })
    }
}

/// A solid at its world pose: a link's own (borrowed from the model) or a stand-in (owned).
struct Placed<'a> {
    solid: Cow<'a, Solid>,
    pose: Isometry3<f64>,
}

/// The least signed distance between two sets of placed solids below `best`, and the pair
/// that has it (`None` when no pair comes below `best`).
fn pair_distance<'a>(
    a: &'a [Placed<'a>],
    b: &'a [Placed<'a>],
    best: f64,
) -> Option<(f64, &'a Solid, &'a Solid)> {
    let mut out = None;
    let mut bound = best;
    for pa in a {
        for pb in b {
            let d = solid_distance(pa, pb, bound);
            if d < bound {
                bound = d;
                out = Some((d, &*pa.solid, &*pb.solid));
            }
        }
    }
    out
}

/// The least signed distance between two placed solids (negative: the penetration depth).
fn solid_distance(a: &Placed, b: &Placed, best: f64) -> f64 {
    let gap = (a.pose.translation.vector - b.pose.translation.vector).norm()
        - a.solid.radius
        - b.solid.radius;
    if gap >= best {
        return gap;
    }
    let (sa, sb) = (&*a.solid.shape, &*b.solid.shape);
    match query::distance(&a.pose, sa, &b.pose, sb) {
        Ok(d) if d > 0.0 => d,
        _ => query::contact(&a.pose, sa, &b.pose, sb, 0.0)
            .ok()
            .flatten()
            .map_or(0.0, |c| c.dist.min(0.0)),
    }
}

impl HandModel {
    /// Whether finger `i`'s chain carries collision shapes.
    pub fn has_shapes(&self, i: usize) -> bool {
        !self.solids.links[self.hand.fingers[i].kinematics].is_empty()
    }

    /// The world poses of finger `i`'s solids at joint values `theta` (the object at rest's
    /// frame), each with its link's name: its links' shapes, or the stand-ins of a finger
    /// without shapes (module docs).
    pub fn solid_poses(&self, i: usize, theta: &[f64]) -> Vec<(String, Isometry3<f64>)> {
        self.placed_solids(i, theta)
            .into_iter()
            .map(|p| (p.solid.link.clone(), p.pose))
            .collect()
    }

    /// Finger `i`'s solids at joint values `theta`, in the world (the object at rest's frame):
    /// its links' shapes, or (without shapes) capsules along its links and a tip sphere.
    fn placed_solids(&self, i: usize, theta: &[f64]) -> Vec<Placed<'_>> {
        let k = self.hand.fingers[i].kinematics;
        let (r, b) = self.base_frame(i);
        let base = Isometry3::from_parts(
            Translation3::from(Vector3::from(b)),
            UnitQuaternion::from_rotation_matrix(&r),
        );
        match (&self.solids.chains[k], self.has_shapes(i)) {
            (Some(chain), true) => {
                let frames = chain.frames(theta);
                self.solids.links[k]
                    .iter()
                    .map(|s| Placed {
                        solid: Cow::Borrowed(s),
                        pose: base * frames[s.joint] * s.local,
                    })
                    .collect()
            }
            _ => self.stand_in_solids(i, theta),
        }
    }

    /// A finger without shapes: capsules of half the tip radius along its links (joint `k` is
    /// the link's number), the tip a sphere of the tip radius.
    fn stand_in_solids(&self, i: usize, theta: &[f64]) -> Vec<Placed<'_>> {
        let pts = self.forward(i, theta);
        let r = self.hand.fingers[i].radius;
        let mut out: Vec<Placed<'_>> = pts
            .windows(2)
            .enumerate()
            .map(|(k, w)| {
                let (a, b) = (Point3::from(w[0]), Point3::from(w[1]));
                let c = nalgebra::center(&a, &b);
                let solid = Solid {
                    shape: SharedShape::capsule(a - c.coords, b - c.coords, r / 2.0),
                    local: Isometry3::identity(),
                    radius: (b - a).norm() / 2.0 + r / 2.0,
                    joint: k + 1,
                    link: format!("link {}", k + 1),
                };
                Placed {
                    solid: Cow::Owned(solid),
                    pose: Isometry3::translation(c.x, c.y, c.z),
                }
            })
            .collect();
        let tip = pts[pts.len() - 1];
        out.push(Placed {
            solid: Cow::Owned(Solid {
                shape: SharedShape::ball(r.max(0.0)),
                local: Isometry3::identity(),
                radius: r,
                joint: usize::MAX,
                link: "tip".into(),
            }),
            pose: Isometry3::translation(tip[0], tip[1], tip[2]),
        });
        out
    }

    /// The least signed distance between the solids of two different fingers, and between
    /// the palm and the fingers, at joint values `joints` (every finger): the distance and
    /// the two parts that have it.
    pub fn hand_distance(&self, joints: &[Vec<f64>]) -> (f64, Part, Part) {
        let placed: Vec<Vec<Placed<'_>>> = joints
            .iter()
            .enumerate()
            .map(|(i, th)| self.placed_solids(i, th))
            .collect();
        let none = Part {
            finger: None,
            link: String::new(),
        };
        let mut worst = (f64::INFINITY, none.clone(), none);
        let part = |i: Option<usize>, s: &Solid| Part {
            finger: i,
            link: s.link.clone(),
        };
        for a in 0..placed.len() {
            for b in a + 1..placed.len() {
                if let Some((d, sa, sb)) = pair_distance(&placed[a], &placed[b], worst.0) {
                    worst = (d, part(Some(a), sa), part(Some(b), sb));
                }
            }
        }
        for (i, solids) in placed.iter().enumerate() {
            let first = self.first_moving_joint(i);
            for b in solids.iter().filter(|b| b.solid.joint > first) {
                for p in &self.solids.palm {
                    let a = Placed {
                        solid: Cow::Borrowed(p),
                        pose: p.local,
                    };
                    let d = solid_distance(&a, b, worst.0);
                    if d < worst.0 {
                        worst = (d, part(None, p), part(Some(i), &b.solid));
                    }
                }
            }
        }
        worst
    }

    /// The least signed distance between the solids of fingers `a` and `b` at joint values
    /// `ja` and `jb`, and the two links that have it.
    pub fn finger_pair_distance(
        &self,
        a: usize,
        ja: &[f64],
        b: usize,
        jb: &[f64],
    ) -> (f64, String, String) {
        let (pa, pb) = (self.placed_solids(a, ja), self.placed_solids(b, jb));
        match pair_distance(&pa, &pb, f64::INFINITY) {
            Some((d, sa, sb)) => (d, sa.link.clone(), sb.link.clone()),
            None => (f64::INFINITY, String::new(), String::new()),
        }
    }

    /// The index of finger `i`'s first moving joint in its chain (0 without a chain): links
    /// up to its child hang from the palm directly.
    fn first_moving_joint(&self, i: usize) -> usize {
        let k = self.hand.fingers[i].kinematics;
        match (&self.hand.kinematics[k].chain, self.has_shapes(i)) {
            (Some((joints, _)), true) => joints
                .iter()
                .position(|j| j.kind != JointKind::Fixed)
                .unwrap_or(0),
            _ => 1,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn placed(shape: Shape, at: [f64; 3]) -> (Solid, Isometry3<f64>) {
        let s = solid(&shape, 0, "x");
        let pose = Isometry3::translation(at[0], at[1], at[2]) * s.local;
        (s, pose)
    }

    fn shape(geometry: Geometry) -> Shape {
        Shape {
            rotation: rpy_matrix([0.0; 3]),
            xyz: [0.0; 3],
            geometry,
        }
    }

    #[test]
    fn distances_between_solids_are_signed() {
        let (a, pa) = placed(
            shape(Geometry::Box {
                size: [2.0, 2.0, 2.0],
            }),
            [0.0; 3],
        );
        // a cylinder along z (the URDF's axis), its end 0.5 above the box
        let (b, pb) = placed(
            shape(Geometry::Cylinder {
                radius: 0.3,
                length: 1.0,
            }),
            [0.0, 0.0, 2.0],
        );
        let d = solid_distance(
            &Placed {
                solid: Cow::Borrowed(&a),
                pose: pa,
            },
            &Placed {
                solid: Cow::Borrowed(&b),
                pose: pb,
            },
            f64::INFINITY,
        );
        assert!((d - 0.5).abs() < 1e-9, "{d}");
        // overlapping by 0.25
        let (c, pc) = placed(shape(Geometry::Sphere { radius: 0.5 }), [1.25, 0.0, 0.0]);
        let d = solid_distance(
            &Placed {
                solid: Cow::Borrowed(&a),
                pose: pa,
            },
            &Placed {
                solid: Cow::Borrowed(&c),
                pose: pc,
            },
            f64::INFINITY,
        );
        assert!((d + 0.25).abs() < 1e-9, "{d}");
        // a mesh's hull: the unit cube's corners, as the box
        let corners: Vec<[f64; 3]> = (0..8)
            .map(|k| [0, 1, 2].map(|i| if k >> i & 1 == 1 { 1.0 } else { -1.0 }))
            .collect();
        let (h, ph) = placed(shape(Geometry::Hull { points: corners }), [0.0; 3]);
        let d = solid_distance(
            &Placed {
                solid: Cow::Borrowed(&h),
                pose: ph,
            },
            &Placed {
                solid: Cow::Borrowed(&b),
                pose: pb,
            },
            f64::INFINITY,
        );
        assert!((d - 0.5).abs() < 1e-9, "{d}");
    }

    #[test]
    fn chain_frames_follow_the_joints() {
        let j = |z: f64| Joint {
            kind: JointKind::Revolute,
            origin: ["0".into(), "0".into(), format!("{z:?}")],
            rpy: [0.0; 3],
            axis: [0.0, 1.0, 0.0],
            mimic: None,
        };
        let f = ChainFrames::new(&[j(0.0), j(1.0)]).frames(&[0.3, 0.2]);
        // the second link's frame sits at (sin 0.3, 0, cos 0.3), turned by 0.5 about y
        let t = f[1].translation.vector;
        assert!((t - Vector3::new(0.3f64.sin(), 0.0, 0.3f64.cos())).norm() < 1e-15);
        assert!((f[1].rotation.angle() - 0.5).abs() < 1e-15);
    }
}

//! Finger chains as joints (URDF-style): each joint's type, axis and origin, from which the
//! fingertip and link expressions of a `[[kinematics]]` entry follow — so the tip, the links,
//! the Jacobian (by symbolic differentiation), the clearance checks and the generated code are
//! those of any other chain.
//!
//! The convention is URDF's: joint `j` sits at `origin` (`xyz`, then the fixed rotation `rpy` =
//! `R_z(yaw) R_y(pitch) R_x(roll)`) in the frame of the previous link, and moves the next link
//! by a rotation about `axis` by its angle (revolute, continuous) or a translation along it
//! (prismatic). The fingertip is `tip` in the last link's frame; the link points drawn and
//! checked against the object are the origins of the joints after the first that sit apart
//! from the previous one (origin ≠ 0), in the base frame.
//!
//! ```
//! use strata_spec::chain::{chain_expressions, Joint, JointKind};
//! // a planar two-link arm: shoulder and elbow about y, links of length l along z
//! let joints = [
//!     Joint { kind: JointKind::Revolute, origin: ["0".into(), "0".into(), "0".into()], rpy: [0.0; 3], axis: [0.0, 1.0, 0.0] },
//!     Joint { kind: JointKind::Revolute, origin: ["0".into(), "0".into(), "l".into()], rpy: [0.0; 3], axis: [0.0, 1.0, 0.0] },
//! ];
//! let names = ["a".to_string(), "b".to_string()];
//! let (tip, links) = chain_expressions(&joints, &names, &["0".into(), "0".into(), "l".into()]).unwrap();
//! assert_eq!(links.len(), 1);
//! assert_eq!(links[0][0], "sin(a) * l");
//! assert!(tip[2].contains("cos(a)"));
//! ```

/// How a joint moves its link.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis by the joint angle (URDF `revolute` or `continuous`).
    Revolute,
    /// Translation along the axis by the joint value (URDF `prismatic`).
    Prismatic,
    /// No motion: only the joint frame's fixed transform (URDF `fixed`; takes no joint name).
    Fixed,
}

/// One joint of a chain (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Position in the previous link's frame: three expressions (numbers or parameters).
    pub origin: [String; 3],
    /// Fixed rotation roll, pitch, yaw (radians) of the joint frame.
    pub rpy: [f64; 3],
    /// The axis in the joint frame (normalised here).
    pub axis: [f64; 3],
}

/// A matrix or vector entry: a number (folded exactly as `f64`) or an expression.
#[derive(Clone, Debug, PartialEq)]
enum E {
    N(f64),
    X(String),
}

impl E {
    fn len(&self) -> usize {
        match self {
            E::N(_) => 24,
            E::X(s) => s.len(),
        }
    }

    fn text(&self) -> String {
        match self {
            E::N(v) => format!("{v:?}"),
            E::X(s) => s.clone(),
        }
    }

    fn factor(&self) -> String {
        match self {
            E::N(v) if *v < 0.0 => format!("({v:?})"),
            E::N(v) => format!("{v:?}"),
            E::X(s) if s.contains(['+', '-']) => format!("({s})"),
            E::X(s) => s.clone(),
        }
    }
}

fn mul(a: &E, b: &E) -> E {
    match (a, b) {
        (E::N(x), E::N(y)) => E::N(x * y),
        (E::N(x), _) | (_, E::N(x)) if *x == 0.0 => E::N(0.0),
        (E::N(x), e) | (e, E::N(x)) if *x == 1.0 => e.clone(),
        _ => E::X(format!("{} * {}", a.factor(), b.factor())),
    }
}

fn sum(terms: Vec<E>) -> E {
    let mut c = 0.0;
    let mut xs = Vec::new();
    for t in terms {
        match t {
            E::N(v) => c += v,
            E::X(s) => xs.push(s),
        }
    }
    if xs.is_empty() {
        return E::N(c);
    }
    if c != 0.0 {
        xs.push(format!("{c:?}"));
    }
    E::X(xs.join(" + "))
}

type M = [[E; 3]; 3];
type V = [E; 3];

fn mat_mul(a: &M, b: &M) -> M {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| sum((0..3).map(|k| mul(&a[i][k], &b[k][j])).collect()))
    })
}

fn mat_vec(a: &M, v: &V) -> V {
    std::array::from_fn(|i| sum((0..3).map(|k| mul(&a[i][k], &v[k])).collect()))
}

fn add(a: &V, b: &V) -> V {
    std::array::from_fn(|i| sum(vec![a[i].clone(), b[i].clone()]))
}

fn numeric(m: [[f64; 3]; 3]) -> M {
    m.map(|r| r.map(E::N))
}

/// `R_z(yaw) R_y(pitch) R_x(roll)`.
fn rpy_matrix([r, p, y]: [f64; 3]) -> [[f64; 3]; 3] {
    let (sr, cr, sp, cp, sy, cy) = (r.sin(), r.cos(), p.sin(), p.cos(), y.sin(), y.cos());
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

/// The rotation by `q` about the unit `a`: `c I + s â + (1 − c) a aᵀ` (Rodrigues).
fn axis_rotation(a: [f64; 3], q: &str) -> M {
    let c = E::X(format!("cos({q})"));
    let s = E::X(format!("sin({q})"));
    let one_c = E::X(format!("(1 - cos({q}))"));
    let hat = [[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]];
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            sum(vec![
                mul(&E::N(f64::from(u8::from(i == j))), &c),
                mul(&E::N(hat[i][j]), &s),
                mul(&E::N(a[i] * a[j]), &one_c),
            ])
        })
    })
}

fn expr(s: &str) -> E {
    match s.trim().parse::<f64>() {
        Ok(v) => E::N(v),
        Err(_) => E::X(s.trim().to_string()),
    }
}

/// The fingertip and the link points of a chain (base frame) as expressions over the joint
/// `names` (one per joint that moves, in order) and the spec's parameters (see the module
/// docs): `tip` is in the last link's frame.
///
/// The text grows with every rotation composed; where an entry would pass
/// [`lie_core::parse::MAX_EXPR_LEN`] the chain is refused at that joint (its 1-based index),
/// before the text grows further (a 40-joint chain would otherwise fill memory).
pub fn chain_expressions(
    joints: &[Joint],
    names: &[String],
    tip: &[String; 3],
) -> Result<([String; 3], Vec<[String; 3]>), usize> {
    let identity = numeric([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    let (mut rot, mut pos): (M, V) = (identity, [E::N(0.0), E::N(0.0), E::N(0.0)]);
    let mut links = Vec::new();
    let mut names = names.iter();
    for (j, joint) in joints.iter().enumerate() {
        let origin: V = std::array::from_fn(|k| expr(&joint.origin[k]));
        pos = add(&pos, &mat_vec(&rot, &origin));
        // a joint at the previous joint's place (origin 0) starts no new link
        let moved = origin.iter().any(|e| *e != E::N(0.0));
        if j > 0 && joint.kind != JointKind::Fixed && moved {
            links.push(pos.clone().map(|e| e.text()));
        }
        rot = mat_mul(&rot, &numeric(rpy_matrix(joint.rpy)));
        let n = joint.axis.iter().map(|v| v * v).sum::<f64>().sqrt();
        let a = joint.axis.map(|v| v / n);
        let q = match joint.kind {
            JointKind::Fixed => continue,
            _ => names.next().map_or("q", String::as_str),
        };
        match joint.kind {
            JointKind::Revolute => rot = mat_mul(&rot, &axis_rotation(a, q)),
            JointKind::Prismatic => {
                let d: V = a.map(|v| mul(&E::N(v), &E::X(q.to_string())));
                pos = add(&pos, &mat_vec(&rot, &d));
            }
            JointKind::Fixed => {}
        }
        let longest = rot.iter().flatten().chain(pos.iter()).map(E::len).max();
        if longest.unwrap_or(0) > lie_core::parse::MAX_EXPR_LEN {
            return Err(j + 1);
        }
    }
    let t: V = std::array::from_fn(|k| expr(&tip[k]));
    let tip = add(&pos, &mat_vec(&rot, &t)).map(|e| e.text());
    Ok((tip, links))
}

mod urdf;
pub use urdf::{urdf_chain, UrdfChain};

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
//! use lie_core::expr::Pool;
//! use strata_spec::chain::{chain_nodes, Joint, JointKind};
//! // a planar two-link arm: shoulder and elbow about y, links of length l along z
//! let joint = |z: &str| Joint {
//!     kind: JointKind::Revolute,
//!     origin: ["0".into(), "0".into(), z.into()],
//!     rpy: [0.0; 3],
//!     axis: [0.0, 1.0, 0.0],
//!     mimic: None,
//! };
//! let mut pool = Pool::new();
//! let l = ["l".to_string()];
//! let (tip, links) =
//!     chain_nodes(&mut pool, &[joint("0"), joint("l")], &["0".into(), "0".into(), "l".into()], &l)
//!         .unwrap();
//! assert_eq!(links.len(), 1);
//! // at shoulder a = 0.3, elbow b = 0.2 and l = 2: the tip is l (sin a + sin(a + b), ·, cos a + cos(a + b))
//! let (a, b) = (0.3f64, 0.2f64);
//! let x = pool.eval(tip[0], &[a, b], &[2.0]);
//! assert!((x - 2.0 * (a.sin() + (a + b).sin())).abs() < 1e-14);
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
    /// The joint it follows, if any (URDF `<mimic>`).
    pub mimic: Option<Mimic>,
}

/// A joint that follows another (URDF `<mimic>`): its value is `multiplier · θ_leader + offset`.
/// The planner's joints are the independent ones; a mimic joint adds none.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mimic {
    /// The leader: its index among the chain's independent joints.
    pub leader: usize,
    /// Multiplier (URDF default 1).
    pub multiplier: f64,
    /// Offset (URDF default 0).
    pub offset: f64,
}

/// A matrix or vector entry: a number (folded in `f64`, as the URDF gives it) or a node of
/// the chain's expression pool.
#[derive(Clone, Copy, Debug, PartialEq)]
enum E {
    N(f64),
    X(Id),
}

/// The pool a chain is built in, with its numbers folded as they are met.
struct Builder<'a> {
    pool: &'a mut Pool,
}

impl Builder<'_> {
    fn node(&mut self, e: E) -> Id {
        match e {
            E::N(v) => self.number(v),
            E::X(id) => id,
        }
    }

    /// The exact value of `v`'s shortest decimal text (what the number reads as when typed).
    fn number(&mut self, v: f64) -> Id {
        let r = lie_core::parse::exact_decimal(&format!("{v:?}"))
            .or_else(|| Rational::from_f64_exact(v))
            .unwrap_or_else(|| Rational::int(0));
        self.pool.num(r)
    }

    fn mul(&mut self, a: E, b: E) -> E {
        match (a, b) {
            (E::N(x), E::N(y)) => E::N(x * y),
            (E::N(x), _) | (_, E::N(x)) if x == 0.0 => E::N(0.0),
            (E::N(x), e) | (e, E::N(x)) if x == 1.0 => e,
            _ => {
                let (a, b) = (self.node(a), self.node(b));
                E::X(self.pool.mul(a, b))
            }
        }
    }

    fn sum(&mut self, terms: &[E]) -> E {
        let mut c = 0.0;
        let mut xs = Vec::new();
        for t in terms {
            match *t {
                E::N(v) => c += v,
                E::X(id) => xs.push(id),
            }
        }
        if xs.is_empty() {
            return E::N(c);
        }
        if c != 0.0 {
            xs.push(self.number(c));
        }
        E::X(self.pool.sum(&xs))
    }

    fn mat_mul(&mut self, a: &M, b: &M) -> M {
        let mut out = [[E::N(0.0); 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                let t: Vec<E> = (0..3).map(|k| self.mul(a[i][k], b[k][j])).collect();
                out[i][j] = self.sum(&t);
            }
        }
        out
    }

    fn mat_vec(&mut self, a: &M, v: &V) -> V {
        let mut out = [E::N(0.0); 3];
        for (i, o) in out.iter_mut().enumerate() {
            let t: Vec<E> = (0..3).map(|k| self.mul(a[i][k], v[k])).collect();
            *o = self.sum(&t);
        }
        out
    }

    fn add(&mut self, a: &V, b: &V) -> V {
        std::array::from_fn(|i| self.sum(&[a[i], b[i]]))
    }

    /// The rotation by `q` about the unit `a`: `c I + s â + (1 − c) a aᵀ` (Rodrigues).
    fn axis_rotation(&mut self, a: [f64; 3], q: Id) -> M {
        let c = E::X(self.pool.func(Func::Cos, q));
        let s = E::X(self.pool.func(Func::Sin, q));
        let one = self.pool.int(1);
        let cos = self.node(c);
        let one_c = E::X(self.pool.sub(one, cos));
        let hat = [[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]];
        let mut out = [[E::N(0.0); 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                let t = [
                    self.mul(E::N(f64::from(u8::from(i == j))), c),
                    self.mul(E::N(hat[i][j]), s),
                    self.mul(E::N(a[i] * a[j]), one_c),
                ];
                out[i][j] = self.sum(&t);
            }
        }
        out
    }

    /// A joint's value: state `k` of the chain's pool for the `k`-th independent joint, or
    /// `multiplier · θ_leader + offset` for a mimic joint.
    fn joint_value(&mut self, independent: &mut u32, mimic: Option<Mimic>) -> Id {
        match mimic {
            None => {
                let q = self.pool.state(*independent);
                *independent += 1;
                q
            }
            Some(m) => {
                let lead = E::X(self.pool.state(m.leader as u32));
                let scaled = self.mul(E::N(m.multiplier), lead);
                let v = self.sum(&[scaled, E::N(m.offset)]);
                self.node(v)
            }
        }
    }
}

type M = [[E; 3]; 3];
type V = [E; 3];

fn numeric(m: [[f64; 3]; 3]) -> M {
    m.map(|r| r.map(E::N))
}

/// `R_z(yaw) R_y(pitch) R_x(roll)`.
pub fn rpy_matrix([r, p, y]: [f64; 3]) -> [[f64; 3]; 3] {
    let (sr, cr, sp, cp, sy, cy) = (r.sin(), r.cos(), p.sin(), p.cos(), y.sin(), y.cos());
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

/// A number's entry, or the node of an expression (a parameter such as `l`).
fn entry(pool: &mut Pool, text: &str, params: &[String]) -> Result<E, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(E::N(v)),
        _ => lie_core::parse::parse_expr(pool, text, &[], params)
            .map(E::X)
            .map_err(|e| format!("`{}`: {e}", text.trim())),
    }
}

/// The fingertip and the link points of a chain (base frame) as nodes of `pool`, over the
/// chain's independent joints (state `k` of the pool is the `k`-th joint that moves and mimics
/// none) and the spec's `params` (see the module docs): `tip` is in the last link's frame.
///
/// The chain is built node by node — joint names never enter the expression parser, so any
/// name works, and shared subexpressions are shared, so a long chain grows linearly: only the
/// origins and the tip offset, which a user types (numbers or parameter expressions), are
/// parsed. Errors name the joint (1-based) or `tip` and why its text does not parse.
pub fn chain_nodes(
    pool: &mut Pool,
    joints: &[Joint],
    tip: &[String; 3],
    params: &[String],
) -> Result<([Id; 3], Vec<[Id; 3]>), String> {
    let identity = numeric([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    let (mut rot, mut pos): (M, V) = (identity, [E::N(0.0); 3]);
    let mut links = Vec::new();
    let mut independent = 0u32;
    for (j, joint) in joints.iter().enumerate() {
        let mut origin = [E::N(0.0); 3];
        for (o, t) in origin.iter_mut().zip(&joint.origin) {
            *o = entry(pool, t, params).map_err(|e| format!("joint {} origin {e}", j + 1))?;
        }
        let mut b = Builder { pool };
        let step = b.mat_vec(&rot, &origin);
        pos = b.add(&pos, &step);
        // a joint at the previous joint's place (origin 0) starts no new link
        let moved = origin.iter().any(|e| *e != E::N(0.0));
        if j > 0 && joint.kind != JointKind::Fixed && moved {
            links.push(pos.map(|e| b.node(e)));
        }
        rot = b.mat_mul(&rot, &numeric(rpy_matrix(joint.rpy)));
        let n = joint.axis.iter().map(|v| v * v).sum::<f64>().sqrt();
        let a = joint.axis.map(|v| v / n);
        match joint.kind {
            JointKind::Fixed => {}
            JointKind::Revolute => {
                let q = b.joint_value(&mut independent, joint.mimic);
                let turn = b.axis_rotation(a, q);
                rot = b.mat_mul(&rot, &turn);
            }
            JointKind::Prismatic => {
                let q = E::X(b.joint_value(&mut independent, joint.mimic));
                let d: V = a.map(|v| b.mul(E::N(v), q));
                let step = b.mat_vec(&rot, &d);
                pos = b.add(&pos, &step);
            }
        }
    }
    let mut t = [E::N(0.0); 3];
    for (o, s) in t.iter_mut().zip(tip) {
        *o = entry(pool, s, params).map_err(|e| format!("tip {e}"))?;
    }
    let mut b = Builder { pool };
    let step = b.mat_vec(&rot, &t);
    let tip = b.add(&pos, &step).map(|e| b.node(e));
    Ok((tip, links))
}

use lie_core::expr::{Func, Id, Pool};
use lie_core::Rational;

mod urdf;
pub use urdf::{urdf_chain, urdf_link_collisions, UrdfChain, UrdfCollision};

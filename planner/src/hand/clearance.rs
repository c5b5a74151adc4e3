//! Collision checks of a hand: every link against the object, and the fingers against each
//! other and the palm.
//!
//! A finger whose chain carries collision shapes (a URDF's) is checked by them
//! ([`super::solids`]). Without shapes, a finger is the polyline `base → link points → tip`
//! of its chain ([`HandModel::forward`]), and its **clearance** is the least signed distance to the object surface of points along every
//! link (8 per link), the tip itself excepted — the tip touches the object on purpose. The
//! signed distance of a point `P` (object frame) is `±‖P − c(u*, v*)‖` at the nearest surface
//! point, found from the nearest point of a grid over the chart (24 × 48 in `(u, v)`) by
//! Gauss–Newton on `‖c(u, v) − P‖²`, negative where `(P − c) · n < 0` (inside). The surface is
//! the spec's chart over its `u` range: the small polar caps outside it are not checked.
//!
//! ```
//! use planner::hand::{HandPlanner, HandSpec};
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/specs/egg_hand.toml");
//! let planner = HandPlanner::from_spec(&HandSpec::from_file(path.as_ref()).unwrap()).unwrap();
//! let model = planner.model();
//! // the egg's centre is 1.0 to 1.5 inside its surface, a point far away is outside
//! assert!(model.signed_distance([0.0, 0.0, 0.0]) < -0.9);
//! assert!(model.signed_distance([0.0, 0.0, 3.0]) > 1.4);
//! ```

use super::model::{HandError, HandModel};
use crate::rotation::{apply, dot, transpose, Rotation};
use nalgebra::Vector3;

/// Points checked per link.
const PER_LINK: usize = 8;

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

impl HandModel {
    /// The signed distance of `p` (object frame) to the object surface: negative inside
    /// ([`super::Surface::signed_distance`]).
    pub fn signed_distance(&self, p: [f64; 3]) -> f64 {
        self.surface.signed_distance(&p.into())
    }

    /// The clearance of finger `i` at joint angles `theta` from the object at orientation `r`
    /// and position `p`: the least signed distance of its links to the surface, and which link
    /// has it — by its links' collision shapes where its chain has them
    /// (`hand/solids.rs`), else by points along its links (module docs).
    pub fn clearance(&self, i: usize, theta: &[f64], r: &Rotation, p: [f64; 3]) -> (f64, String) {
        self.clearance_below(i, theta, r, p, f64::INFINITY)
    }

    /// [`HandModel::clearance`] for a caller that keeps the least clearance seen, `bound`:
    /// exact (the same bits, and the link) where it is below `bound`, otherwise only known to
    /// be at least `bound` — links' solids that cannot come nearer are not refined, so
    /// `bound.min(d)` is what the exact clearance would give, at a fraction of the work.
    pub fn clearance_below(
        &self,
        i: usize,
        theta: &[f64],
        r: &Rotation,
        p: [f64; 3],
        bound: f64,
    ) -> (f64, String) {
        if self.has_shapes(i) {
            return self.solid_clearance(i, theta, r, p, bound);
        }
        let (d, k) = self.point_clearance(i, theta, r, p);
        (d, format!("link {k}"))
    }

    /// [`HandModel::clearance`] by points along the links, the link 1-based from the base.
    fn point_clearance(&self, i: usize, theta: &[f64], r: &Rotation, p: [f64; 3]) -> (f64, usize) {
        let pts = self.forward(i, theta);
        let rt = transpose(r);
        let mut worst = (f64::INFINITY, 0);
        // from the tip back (the nearest points first, so the rest are mostly skipped): each
        // link from just past its first joint to its end; the last link from its joint to just
        // short of the tip, which touches the object on purpose
        for (k, w) in pts.windows(2).enumerate().rev() {
            let last = k + 2 == pts.len();
            for s in (0..PER_LINK).rev() {
                let t = (s + usize::from(!last)) as f64 / PER_LINK as f64;
                let q = apply(
                    &rt,
                    sub(
                        (Vector3::from(w[0]) + (Vector3::from(w[1]) - Vector3::from(w[0])) * t)
                            .into(),
                        p,
                    ),
                );
                // no nearer than the sphere around the object's surface points allows
                if dot(q, q).sqrt() - self.surface.bounding_radius() >= worst.0 {
                    continue;
                }
                let d = self.signed_distance(q);
                if d < worst.0 {
                    worst = (d, k + 1);
                }
            }
        }
        worst
    }

    /// The least signed distance between two different fingers' solids, or a finger's and
    /// the palm's, at joint angles `joints` (every finger): [`HandModel::hand_distance`],
    /// refused ([`HandError::FingerCollision`]) where it is within the contact tolerance;
    /// `when` says where on the plan.
    pub fn fingers_apart(&self, joints: &[Vec<f64>], when: &str) -> Result<f64, HandError> {
        let (d, a, b) = self.hand_distance(joints);
        if d <= self.contact_tol() {
            let name = |p: &super::Part| match p.finger {
                Some(i) => format!("finger `{}` ({})", self.hand.fingers[i].name, p.link),
                None => "the palm".to_string(),
            };
            return Err(HandError::FingerCollision {
                a: name(&a),
                b: name(&b),
                distance: d,
                when: when.to_string(),
            });
        }
        Ok(d)
    }
}

//! Collision checks of a hand: every link against the object, and the fingers against each
//! other.
//!
//! A finger is the polyline `base → link points → tip` of its chain ([`HandModel::forward`]).
//! Its **clearance** is the least signed distance to the object surface of points along every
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
    /// and position `p`: the least signed distance of its links to the surface (module docs),
    /// and which link (1-based from the base) has it.
    pub fn clearance(&self, i: usize, theta: &[f64], r: &Rotation, p: [f64; 3]) -> (f64, usize) {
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

    /// The least distance between the links of two different fingers at joint angles
    /// `joints` (every finger), and which pair of fingers has it.
    pub fn finger_distance(&self, joints: &[Vec<f64>]) -> (f64, usize, usize) {
        let chains: Vec<Vec<[f64; 3]>> = joints
            .iter()
            .enumerate()
            .map(|(i, th)| self.forward(i, th))
            .collect();
        let mut worst = (f64::INFINITY, 0, 0);
        for a in 0..chains.len() {
            for b in a + 1..chains.len() {
                for s in chains[a].windows(2) {
                    for t in chains[b].windows(2) {
                        let d = segment_distance(s[0], s[1], t[0], t[1]);
                        if d < worst.0 {
                            worst = (d, a, b);
                        }
                    }
                }
            }
        }
        worst
    }

    /// [`HandModel::finger_distance`], refused ([`HandError::FingerCollision`]) where two
    /// fingers come within twice the fingertip radius (the MuJoCo model's link capsules are
    /// half as thick as the tips, so this covers them too); `when` says where on the plan.
    pub fn fingers_apart(&self, joints: &[Vec<f64>], when: &str) -> Result<f64, HandError> {
        let (d, a, b) = self.finger_distance(joints);
        let radius = self.hand.radius;
        if d <= 2.0 * radius || d <= self.contact_tol() {
            return Err(HandError::FingerCollision {
                a: self.hand.fingers[a].name.clone(),
                b: self.hand.fingers[b].name.clone(),
                distance: d,
                radius,
                when: when.to_string(),
            });
        }
        Ok(d)
    }
}

/// The distance between the segments `p0 p1` and `q0 q1` (closest points by the clamped
/// normal equations).
fn segment_distance(p0: [f64; 3], p1: [f64; 3], q0: [f64; 3], q1: [f64; 3]) -> f64 {
    let (d1, d2, r) = (sub(p1, p0), sub(q1, q0), sub(p0, q0));
    let (a, e, f) = (dot(d1, d1), dot(d2, d2), dot(d2, r));
    let (c, b) = (dot(d1, r), dot(d1, d2));
    let denom = a * e - b * b;
    let mut s = if denom > 1e-300 * a.max(1.0) * e.max(1.0) {
        ((b * f - c * e) / denom).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let mut t = if e > 0.0 { (b * s + f) / e } else { 0.0 };
    if t < 0.0 {
        t = 0.0;
        s = if a > 0.0 {
            (-c / a).clamp(0.0, 1.0)
        } else {
            0.0
        };
    } else if t > 1.0 {
        t = 1.0;
        s = if a > 0.0 {
            ((b - c) / a).clamp(0.0, 1.0)
        } else {
            0.0
        };
    }
    let pc = (Vector3::from(p0) + Vector3::from(d1) * s).into();
    let qc = (Vector3::from(q0) + Vector3::from(d2) * t).into();
    let d = sub(pc, qc);
    dot(d, d).sqrt()
}

#[cfg(test)]
mod tests {
    use super::segment_distance;

    #[test]
    fn segment_distances() {
        // crossing at a right angle, 1 apart
        let d = segment_distance(
            [-1.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, -1.0, 1.0],
            [0.0, 1.0, 1.0],
        );
        assert!((d - 1.0).abs() < 1e-15);
        // parallel, offset along the line: end to end
        let d = segment_distance([0.0; 3], [1.0, 0.0, 0.0], [3.0, 1.0, 0.0], [4.0, 1.0, 0.0]);
        assert!((d - 5f64.sqrt()).abs() < 1e-15);
    }
}

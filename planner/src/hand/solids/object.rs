//! A solid's signed distance to the object (see [`super`]): the object's surface samples
//! against the solid, the best refined in `(u, v)`, and the solid's middle where it may lie
//! wholly inside; the fingers' and the palm's clearances built on it.

use super::Solid;
use crate::hand::model::{HandError, HandModel};
use crate::rotation::Rotation;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

impl HandModel {
    /// Finger `i`'s least clearance from the object at orientation `r`, position `p` by its
    /// links' solids (module docs), the tip link's excepted, and which link has it — exact
    /// where below `bound`, else only known to be at least `bound`
    /// ([`HandModel::clearance_below`]).
    pub(crate) fn solid_clearance(
        &self,
        i: usize,
        theta: &[f64],
        r: &Rotation,
        p: [f64; 3],
        bound: f64,
    ) -> (f64, String) {
        let k = self.hand.fingers[i].kinematics;
        let tip_joint = self.hand.kinematics[k]
            .chain
            .as_ref()
            .map_or(usize::MAX, |(j, _)| j.len() - 1);
        let placed = self.placed_solids(i, theta);
        let mut worst = (f64::INFINITY, String::new());
        for q in placed.iter().filter(|q| q.solid.joint != tip_joint) {
            let d = self.object_distance(&q.solid, &q.pose, r, p, worst.0.min(bound));
            if d < worst.0 {
                worst = (d, q.solid.link.clone());
            }
        }
        worst
    }

    /// The palm's least clearance from the object at orientation `r`, position `p`
    /// (infinite for a hand without a palm shape).
    pub fn palm_clearance(&self, r: &Rotation, p: [f64; 3]) -> f64 {
        self.palm_clearance_below(r, p, f64::INFINITY)
    }

    /// [`HandModel::palm_clearance`] exact where below `bound`, otherwise only known to be at
    /// least `bound` (as [`HandModel::clearance_below`]).
    fn palm_clearance_below(&self, r: &Rotation, p: [f64; 3], bound: f64) -> f64 {
        let mut worst = f64::INFINITY;
        for s in &self.solids.palm {
            worst = worst.min(self.object_distance(s, &s.local, r, p, worst.min(bound)));
        }
        worst
    }

    /// [`HandModel::palm_clearance`], refused ([`HandError::PalmCollision`]) where the palm
    /// touches the object; `when` says where on the plan.
    pub fn palm_apart(&self, r: &Rotation, p: [f64; 3], when: &str) -> Result<f64, HandError> {
        self.palm_apart_below(r, p, f64::INFINITY, when)
    }

    /// [`HandModel::palm_apart`] for a caller that keeps the least palm clearance seen,
    /// `bound`: exact below it, otherwise only known to be at least `bound`.
    pub fn palm_apart_below(
        &self,
        r: &Rotation,
        p: [f64; 3],
        bound: f64,
        when: &str,
    ) -> Result<f64, HandError> {
        let d = self.palm_clearance_below(r, p, bound);
        if d <= 0.0 {
            return Err(HandError::PalmCollision {
                depth: -d,
                when: when.to_string(),
            });
        }
        Ok(d)
    }

    /// The signed distance between a solid at world pose `pose` and the object at `(r, p)`
    /// (module docs); `best` a distance already found, so farther solids and points are
    /// skipped (the result is then only known to be at least `best`).
    fn object_distance(
        &self,
        s: &Solid,
        pose: &Isometry3<f64>,
        r: &Rotation,
        p: [f64; 3],
        best: f64,
    ) -> f64 {
        let p = Vector3::from(p);
        let centre = pose.translation.vector;
        let gap = (centre - p).norm() - self.surface.bounding_radius() - s.radius;
        if gap >= best {
            return gap;
        }
        // the surface point c(u, v) in the solid's frame
        let to_solid = pose.inverse()
            * Isometry3::from_parts(
                Translation3::from(p),
                UnitQuaternion::from_rotation_matrix(r),
            );
        let sd = |c: &Point3<f64>| {
            let q = to_solid * c;
            let proj = s.shape.project_local_point(&q, false);
            let d = (q - proj.point).norm();
            if proj.is_inside {
                -d
            } else {
                d
            }
        };
        let (mut least, mut uv) = (f64::INFINITY, (0.0, 0.0));
        let local_centre = to_solid.inverse() * Point3::origin();
        for &(u, v, c) in self.surface.samples() {
            if (c - local_centre).norm() - s.radius >= least.min(best) {
                continue;
            }
            let d = sd(&c);
            if d < least {
                (least, uv) = (d, (u, v));
            }
        }
        // the grid's least is within one grid step of the surface's: refine only where that
        // can come below `best`
        if least.is_finite() && least - self.solids.grid_step(&self.surface) < best {
            least = self.refine(&sd, uv, least);
        }
        // a solid wholly inside the object has no surface point inside it: its middle tells
        let middle = to_solid.inverse() * s.shape.compute_local_aabb().center();
        if least > 0.0 && middle.coords.norm() < self.surface.bounding_radius() {
            least = least.min(self.surface.signed_distance(&middle));
        }
        least
    }

    /// A pattern search in `(u, v)` from the grid's best point: the least of `sd ∘ c` found.
    fn refine(
        &self,
        sd: &dyn Fn(&Point3<f64>) -> f64,
        (mut u, mut v): (f64, f64),
        mut least: f64,
    ) -> f64 {
        let [u0, u1] = self.hand.u_range;
        let (mut du, mut dv) = ((u1 - u0) / 24.0, std::f64::consts::TAU / 48.0);
        for _ in 0..40 {
            let mut moved = false;
            for (a, b) in [
                (1.0, 0.0),
                (-1.0, 0.0),
                (0.0, 1.0),
                (0.0, -1.0),
                (1.0, 1.0),
                (-1.0, -1.0),
                (1.0, -1.0),
                (-1.0, 1.0),
            ] {
                let (nu, nv) = ((u + a * du).clamp(u0, u1), v + b * dv);
                let d = sd(&self.surface.point(nu, nv));
                if d < least {
                    (least, u, v, moved) = (d, nu, nv, true);
                    break;
                }
            }
            if !moved {
                du *= 0.5;
                dv *= 0.5;
                if du < 1e-7 * (u1 - u0) {
                    break;
                }
            }
        }
        least
    }
}

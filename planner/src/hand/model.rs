//! Grasp mechanics of a hand spec ([`super::spec`]): surface points and normals, contact
//! frames, nominal contacts on rays and force closure along the motion (the fingers'
//! kinematics are in [`super::kinematics`]).

use super::data::HandData;
use super::geometry::{HandGeometry, TapeGeometry};
use super::spec::{Hand, HandSpec};
use super::uv_grid::{uv_grid, Rows};
use crate::grasp::{least_friction_with, squeeze, Contact, ContactForce, GraspError};
use crate::plan::PlanError;
use crate::rotation::{apply, cayley, cross, dot, mul, transpose, Mat3};
use std::time::Instant;

/// What went wrong with a hand or its task.
#[derive(Debug, thiserror::Error)]
pub enum HandError {
    /// A finger cannot reach a point.
    #[error("finger `{finger}` cannot reach {what} at {target:?} (distance {distance:.4} from its base; inverse kinematics left a residual of {residual:.2e}): move the base closer or lengthen the links")]
    Unreachable {
        /// Finger name.
        finger: String,
        /// What was to be reached.
        what: String,
        /// Target (world).
        target: [f64; 3],
        /// Distance from the base.
        distance: f64,
        /// IK residual.
        residual: f64,
    },
    /// A ray misses the object.
    #[error("the ray of finger `{finger}` does not meet the object surface ({reason})")]
    Ray {
        /// Finger name.
        finger: String,
        /// Why.
        reason: String,
    },
    /// Force closure is lost.
    #[error("force closure is lost {when}: {source}")]
    Closure {
        /// When.
        when: String,
        /// Why.
        source: GraspError,
    },
    /// Force closure needs more friction than the hand has.
    #[error("force closure is lost {when}: μ* = {seen:.4} there, the contacts have μ = {mu}{}; {}", with_safety(*mu, *safety), suggestion(*least, *safety))]
    Friction {
        /// When.
        when: String,
        /// μ* where it was lost.
        seen: f64,
        /// μ available.
        mu: f64,
        /// The safety factor: grasps must hold with `μ / safety`.
        safety: f64,
        /// The least μ (4 significant digits, rounded up) with which the task plans — found by
        /// re-planning — or `None` if no μ up to 10 does.
        least: Option<f64>,
    },
    /// The trajectory cannot be sampled.
    #[error("trajectory: {0}")]
    Trajectory(String),
    /// The object is not convex, so MuJoCo (which collides with a mesh's convex hull) cannot
    /// model it.
    #[error("the object is not convex (a surface point lies {height:.3e} outside the tangent plane at ({at})): MuJoCo collides with a mesh's convex hull; decompose the object into convex parts first")]
    NotConvex {
        /// How far the point lies outside.
        height: f64,
        /// The surface point whose tangent plane it is.
        at: String,
    },
    /// A measured state to re-plan from does not fit the hand.
    #[error("the measured state has {contacts} contacts, the hand {fingers} fingers")]
    ResumeMismatch {
        /// Contacts measured.
        contacts: usize,
        /// Fingers of the hand.
        fingers: usize,
    },
    /// The hand has no task.
    #[error("the hand spec has no [task]")]
    NoTask,
    /// The task is invalid.
    #[error(transparent)]
    Task(#[from] super::rotation_task::TaskError),
    /// The hand spec is invalid.
    #[error(transparent)]
    Spec(#[from] lie_core::system::SpecError),
    /// The symbolic work on the spec (the stratified extended system) failed.
    #[error("{0}")]
    Lie(#[from] lie_core::LieError),
    /// Every inverse-kinematics solution for a target puts a link inside the object.
    #[error("finger `{finger}` reaches {what} only with its link {link} inside the object (by {depth:.4}): move the base, change the kinematics or the task")]
    Collision {
        /// Finger name.
        finger: String,
        /// Link (1-based from the base).
        link: usize,
        /// How far inside (the least over the solutions tried).
        depth: f64,
        /// What was to be reached.
        what: String,
    },
    /// Two fingers come within twice the fingertip radius of each other (their links or tips
    /// touch).
    #[error("fingers `{a}` and `{b}` come within {distance:.4} of each other {when} (fingertip radius {radius}): move the bases, change the kinematics or the task")]
    FingerCollision {
        /// One finger's name.
        a: String,
        /// The other finger's name.
        b: String,
        /// The least distance between their links.
        distance: f64,
        /// The fingertip radius.
        radius: f64,
        /// Where on the plan.
        when: String,
    },
    /// Under the object's load the commanded forces would leave the friction margin.
    #[error("under the load {load:?} the commanded forces leave the friction margin: finger `{finger}` would use more than {:.1} % of its friction cone {when} (safety factor {safety}); {}", 100.0 / safety, squeeze_suggestion(*least))]
    Load {
        /// The load (`[object] load`).
        load: [f64; 3],
        /// The finger.
        finger: String,
        /// Where on the trajectory.
        when: String,
        /// The safety factor.
        safety: f64,
        /// The least `squeeze` that keeps every commanded force within the margin (`None`: none
        /// does).
        least: Option<f64>,
    },
    /// Every inverse-kinematics solution for a target leaves a joint's limits.
    #[error("finger `{finger}` reaches {what} only with joint `{joint}` = {value:.4}, outside its limits [{}, {}]: widen the limits, move the base or change the task", limits[0], limits[1])]
    JointLimit {
        /// Finger name.
        finger: String,
        /// Joint name.
        joint: String,
        /// The joint value of the first solution found.
        value: f64,
        /// Its limits.
        limits: [f64; 2],
        /// What was to be reached.
        what: String,
    },
    /// The strata are not manipulable at the nominal grasp.
    #[error("the hand is not stratified manipulable at its nominal grasp: rank {rank} of {dim} with brackets up to degree {degree} (the fingers' rays or the object leave directions no finger motion can produce)")]
    NotManipulable {
        /// Highest degree tried.
        degree: usize,
        /// Rank reached.
        rank: usize,
        /// Dimension of the bottom stratum.
        dim: usize,
    },
    /// A length or force of the spec that the planner's tolerances cannot resolve at the
    /// object's size (or that makes the commanded forces meaningless).
    #[error("{key} = {value:e}: {reason}")]
    Scale {
        /// The spec key (`contact lift`, `contact stiffness`, …).
        key: &'static str,
        /// Its value.
        value: f64,
        /// Why it is refused, with the object's size.
        reason: String,
    },
    /// Planning failed.
    #[error("subsegment {subsegment}: {source}")]
    Plan {
        /// Subsegment (1-based).
        subsegment: usize,
        /// Why.
        source: PlanError,
    },
}

fn with_safety(mu: f64, safety: f64) -> String {
    if safety == 1.0 {
        String::new()
    } else {
        format!(
            " and the plan keeps μ* ≤ μ / {safety} = {:.4} (`safety` in [contact])",
            mu / safety
        )
    }
}

fn suggestion(least: Option<f64>, safety: f64) -> String {
    match least {
        Some(m) if safety != 1.0 => format!(
            "the least μ with which this task plans with safety factor {safety} is {m} (set `mu` in [contact], or lower `safety`)"
        ),
        Some(m) => format!("the least μ with which this task plans is {m} (set `mu` in [contact])"),
        None => "no friction coefficient up to 10 makes this task plan".into(),
    }
}

fn squeeze_suggestion(least: Option<f64>) -> String {
    match least {
        Some(q) => format!("raise `squeeze` in [contact] to at least {q:.4}, or lower the load"),
        None => "no squeeze carries it with this grasp: lower the load".into(),
    }
}

/// The numeric model of a hand: compiled surface and kinematics.
pub struct HandModel {
    /// The spec.
    pub hand: Hand,
    pub(crate) params: Vec<f64>,
    pub(crate) geometry: Box<dyn HandGeometry>,
    orient: f64,
    size: f64,
    grid: std::sync::OnceLock<super::clearance::SurfaceGrid>,
}

impl std::fmt::Debug for HandModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("HandModel")
            .field("hand", &self.hand.name)
            .field("fingers", &self.hand.fingers.len())
            .finish_non_exhaustive()
    }
}

/// A finger is in contact where `|h_i| ≤ CONTACT_TOL × size` (size: the object's radius).
const CONTACT_TOL: f64 = 1e-9;

mod scale;
pub use scale::MIN_LIFT;

impl HandModel {
    /// The model of a hand spec, evaluated by tapes compiled from its expressions.
    pub fn from_spec(spec: &HandSpec) -> HandModel {
        HandModel::new(spec.hand.clone(), Box::new(TapeGeometry::new(spec)))
    }

    /// The model of `hand` with its surface and chains evaluated by `geometry` (generated code
    /// or [`TapeGeometry`]).
    pub fn new(hand: Hand, geometry: Box<dyn HandGeometry>) -> HandModel {
        let params: Vec<f64> = hand.params.iter().map(|p| p.1).collect();
        let mut m = HandModel {
            hand,
            params,
            geometry,
            orient: 1.0,
            size: 1.0,
            grid: std::sync::OnceLock::new(),
        };
        let (orient, size) = m.outward_sign_and_size();
        m.orient = orient;
        m.size = size;
        m
    }

    /// The object's size: the largest distance of a sample of its surface points from their
    /// centroid (the length every tolerance of the hand is relative to).
    pub fn size(&self) -> f64 {
        self.size
    }

    /// The largest `|h_i|` of a finger in contact: `1e-9 ×` [`Self::size`].
    pub fn contact_tol(&self) -> f64 {
        CONTACT_TOL * self.size
    }

    /// +1 when `c_u × c_v` points out of the object, −1 otherwise (checked against the
    /// centroid of a sample of surface points), and the sample's size (its largest distance
    /// from that centroid).
    fn outward_sign_and_size(&self) -> (f64, f64) {
        let mut centroid = [0.0; 3];
        let mut pts = Vec::new();
        for (u, v) in uv_grid(self.hand.u_range, 9, 12, Rows::Centres) {
            let (c, cu, cv) = self.raw(u, v);
            pts.push((c, cross(cu, cv)));
            (0..3).for_each(|k| centroid[k] += c[k]);
        }
        let n = pts.len() as f64;
        let centroid = centroid.map(|c| c / n);
        let score: f64 = pts
            .iter()
            .map(|(c, nrm)| dot(*nrm, [0, 1, 2].map(|k| c[k] - centroid[k])))
            .sum();
        let size = pts
            .iter()
            .map(|(c, _)| {
                let d = [0, 1, 2].map(|k| c[k] - centroid[k]);
                d[0].hypot(d[1]).hypot(d[2])
            })
            .fold(0.0, f64::max);
        (if score >= 0.0 { 1.0 } else { -1.0 }, size)
    }

    pub(crate) fn raw(&self, u: f64, v: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
        let mut o = [0.0; 9];
        self.geometry.surface(u, v, &self.params, &mut o);
        ([o[0], o[1], o[2]], [o[3], o[4], o[5]], [o[6], o[7], o[8]])
    }

    /// Surface point `c(u, v)` and outward unit normal (object frame).
    pub fn surface(&self, u: f64, v: f64) -> ([f64; 3], [f64; 3]) {
        let (c, cu, cv) = self.raw(u, v);
        let n = cross(cu, cv);
        let l = dot(n, n).sqrt() * self.orient;
        (c, n.map(|x| x / l))
    }

    /// Fingertip `i` in the object frame: `c(u_i, v_i) + (h_i + r) n(u_i, v_i)` — the contact
    /// point lifted by `h_i`, and for fingertips of radius `r` the sphere's centre (what the
    /// finger's chain reaches).
    pub fn tip_object(&self, x: &[f64], i: usize) -> [f64; 3] {
        let s = Hand::finger_state(i);
        let (c, n) = self.surface(x[s], x[s + 1]);
        let h = x[s + 2] + self.hand.radius;
        [0, 1, 2].map(|k| c[k] + h * n[k])
    }

    /// The object orientation `R_0 cay(q)` of state `x` in the chart at `r0` (the rotation
    /// inputs are the body angular velocity, `Ṙ = R ω̂`; see [`super::strata`]).
    pub fn orientation(x: &[f64], r0: &Mat3) -> Mat3 {
        mul(r0, &cayley([x[3], x[4], x[5]]))
    }

    /// Fingertip `i` in the world for state `x` in the chart at `r0`.
    pub fn tip_world(&self, x: &[f64], r0: &Mat3, i: usize) -> [f64; 3] {
        let r = Self::orientation(x, r0);
        let t = apply(&r, self.tip_object(x, i));
        [0, 1, 2].map(|k| x[k] + t[k])
    }

    /// Which fingers touch the object in `x` (`|h_i| ≤` [`Self::contact_tol`]).
    pub fn in_contact(&self, x: &[f64]) -> Vec<bool> {
        let tol = self.contact_tol();
        (0..self.hand.fingers.len())
            .map(|i| x[Hand::finger_state(i) + 2].abs() <= tol)
            .collect()
    }

    /// The contacts of the fingers touching the object (object frame, inward normals).
    pub fn contacts(&self, x: &[f64]) -> Vec<Contact> {
        self.in_contact(x)
            .iter()
            .enumerate()
            .filter(|&(_, &c)| c)
            .map(|(i, _)| {
                let s = Hand::finger_state(i);
                let (p, n) = self.surface(x[s], x[s + 1]);
                Contact {
                    p,
                    n: n.map(|v| -v),
                }
            })
            .collect()
    }

    fn contact_key(&self, x: &[f64]) -> Vec<u64> {
        self.in_contact(x)
            .iter()
            .enumerate()
            .flat_map(|(i, &c)| {
                let s = Hand::finger_state(i);
                if c {
                    vec![x[s].to_bits(), x[s + 1].to_bits()]
                } else {
                    vec![u64::MAX]
                }
            })
            .collect()
    }

    /// Least friction coefficient μ* for force closure of the fingers touching the object in
    /// `x`, with the hand's contact model (the full search; memoised in `data` on the contact
    /// coordinates).
    pub fn mu_star(&self, data: &mut HandData, x: &[f64]) -> Result<f64, GraspError> {
        let key = self.contact_key(x);
        if let Some(r) = data.mu_star.get(&key) {
            return r.clone();
        }
        let t0 = Instant::now();
        let r = least_friction_with(&self.contacts(x), self.hand.model).map(|(m, _)| m);
        data.closure_time += t0.elapsed();
        data.mu_star.insert(key, r.clone());
        r
    }

    /// The internal force with the largest cone margin at `mu` among the fingers touching the
    /// object in `x` (see [`squeeze`]), spread over all fingers (`None` lifted).
    pub fn squeeze(
        &self,
        data: &mut HandData,
        x: &[f64],
        mu: f64,
    ) -> Result<Vec<Option<ContactForce>>, GraspError> {
        let t0 = Instant::now();
        let cert = squeeze(&self.contacts(x), self.hand.model, mu);
        data.closure_time += t0.elapsed();
        let mut forces = cert?.forces.into_iter();
        Ok(self
            .in_contact(x)
            .iter()
            .map(|&c| if c { forces.next() } else { None })
            .collect())
    }

    /// `Ψ(x) = μ_p − μ*(x)` (seed eq. 17 as a stability function): positive only where the
    /// grasp is force closure with `μ_p` ([`PlanSettings::planning_mu`], the hand's μ over its
    /// safety factor).
    ///
    /// Adding a contact never needs more friction (its force may be taken arbitrarily small),
    /// so where the same grasp minus one finger is already known to be force closure with
    /// `μ*' < μ_p`, `μ_p − μ*'` is returned: a lower bound of Ψ, positive, found without a
    /// search (the gait places a finger right after the others held the object).
    ///
    /// [`PlanSettings::planning_mu`]: super::PlanSettings::planning_mu
    pub fn psi(&self, data: &mut HandData, x: &[f64], planning_mu: f64) -> f64 {
        let mask = self.in_contact(x);
        if mask.iter().filter(|&&c| c).count() > 1 {
            let mut y = x.to_vec();
            for (i, _) in mask.iter().enumerate().filter(|&(_, &c)| c) {
                let h = Hand::finger_state(i) + 2;
                y[h] = 1.0;
                let known = data.mu_star.get(&self.contact_key(&y)).cloned();
                y[h] = x[h];
                if let Some(Ok(m)) = known.filter(|r| r.as_ref().is_ok_and(|m| *m < planning_mu)) {
                    return planning_mu - m;
                }
            }
        }
        match self.mu_star(data, x) {
            Ok(m) => planning_mu - m,
            Err(_) => -1.0,
        }
    }

    /// Contact frame of finger `i` in the object frame: the contact point and the columns
    /// `(c_u/‖c_u‖, n × c_u/‖c_u‖, n)` with `n` the outward normal.
    pub fn contact_frame(&self, x: &[f64], i: usize) -> ([f64; 3], Mat3) {
        let s = Hand::finger_state(i);
        let (c, cu, _) = self.raw(x[s], x[s + 1]);
        let (_, n) = self.surface(x[s], x[s + 1]);
        let l = dot(cu, cu).sqrt();
        let t1 = cu.map(|v| v / l);
        let t2 = cross(n, t1);
        (c, [0, 1, 2].map(|r| [t1[r], t2[r], n[r]]))
    }

    /// The nominal contact `(u, v)` of finger `i` for the object at orientation `r`: where its
    /// ray from the object centre meets the surface (in the object frame, so the object's
    /// position does not enter) — by damped Newton from `guess`, and when that fails
    /// (a large step between calls), from a coarse search, with `v` then shifted by whole turns
    /// to the one nearest the guess where the surface is periodic in `v`.
    pub fn nominal_contact(
        &self,
        i: usize,
        r: &Mat3,
        guess: Option<[f64; 2]>,
    ) -> Result<[f64; 2], HandError> {
        let f = &self.hand.fingers[i];
        let ray_obj = apply(&transpose(r), f.ray);
        let from_guess = guess.map(|g| self.ray_newton(ray_obj, g));
        let uv = match from_guess {
            Some(Ok(uv)) => uv,
            _ => {
                let mut uv =
                    self.ray_newton(ray_obj, self.ray_start(ray_obj))
                        .map_err(|reason| HandError::Ray {
                            finger: f.name.clone(),
                            reason,
                        })?;
                if let Some(g) = guess {
                    let turn = 2.0 * std::f64::consts::PI;
                    let shifted = uv[1] + turn * ((g[1] - uv[1]) / turn).round();
                    let (a, _) = self.surface(uv[0], uv[1]);
                    let (b, _) = self.surface(uv[0], shifted);
                    if (0..3).all(|k| (a[k] - b[k]).abs() < 1e-12 * self.size) {
                        uv[1] = shifted;
                    }
                }
                uv
            }
        };
        Ok(uv)
    }

    /// A grid of surface points over the chart, made once ([`super::clearance`]).
    pub(crate) fn grid(&self) -> &[(f64, f64, [f64; 3])] {
        &self
            .grid
            .get_or_init(|| super::clearance::surface_grid(self))
            .0
    }

    /// The largest distance of a grid point from the object's origin.
    pub(crate) fn grid_radius(&self) -> f64 {
        self.grid
            .get_or_init(|| super::clearance::surface_grid(self))
            .1
    }

    /// The nominal grasp: object at rest at the origin with the identity orientation, every
    /// finger on its nominal contact (`h = 0`).
    pub fn nominal_state(&self) -> Result<Vec<f64>, HandError> {
        let nf = self.hand.fingers.len();
        let mut x = vec![0.0; 6 + 3 * nf];
        for i in 0..nf {
            let uv = self.nominal_contact(i, &crate::rotation::IDENTITY, None)?;
            let s = Hand::finger_state(i);
            x[s..s + 2].copy_from_slice(&uv);
        }
        Ok(x)
    }

    /// The surface point of a coarse grid best aligned with `ray` (object frame).
    fn ray_start(&self, ray: [f64; 3]) -> [f64; 2] {
        let mut best = (f64::NEG_INFINITY, [0.0, 0.0]);
        for (u, v) in uv_grid(self.hand.u_range, 25, 48, Rows::Centres) {
            let (c, _) = self.surface(u, v);
            let s = dot(c, ray) / dot(c, c).sqrt();
            if s > best.0 {
                best = (s, [u, v]);
            }
        }
        best.1
    }

    /// Damped Newton on `c(u, v) = s · ray` from `uv`; the contact, or why it failed.
    fn ray_newton(&self, ray: [f64; 3], mut uv: [f64; 2]) -> Result<[f64; 2], String> {
        let [u0, u1] = self.hand.u_range;
        let mut s = dot(self.surface(uv[0], uv[1]).0, ray);
        for _ in 0..60 {
            let (c, cu, cv) = self.raw(uv[0], uv[1]);
            let e = [0, 1, 2].map(|k| c[k] - s * ray[k]);
            if dot(e, e).sqrt() < 1e-14 {
                break;
            }
            let j = nalgebra::Matrix3::new(
                cu[0], cv[0], -ray[0], cu[1], cv[1], -ray[1], cu[2], cv[2], -ray[2],
            );
            let Some(d) = j.lu().solve(&nalgebra::Vector3::new(-e[0], -e[1], -e[2])) else {
                return Err(format!("the surface chart is singular at (u, v) = {uv:?}"));
            };
            // damp long steps so Newton stays on the branch it started on
            let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
            let k = if len > 0.3 { 0.3 / len } else { 1.0 };
            uv[0] += k * d[0];
            uv[1] += k * d[1];
            s += k * d[2];
        }
        let (c, _) = self.surface(uv[0], uv[1]);
        let e = [0, 1, 2].map(|k| c[k] - s * ray[k]);
        if dot(e, e).sqrt() > 1e-10 * self.size || s <= 0.0 || !(u0 < uv[0] && uv[0] < u1) {
            return Err(format!(
                "Newton ended at (u, v) = {uv:?}, s = {s:.3}, residual {:.2e}",
                dot(e, e).sqrt()
            ));
        }
        Ok(uv)
    }
}

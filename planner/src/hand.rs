//! Grasp mechanics of a hand spec ([`lie_core::hand`]) and the finger-gaiting rotation task of
//! seed §5: surface points and normals, contact frames, forward and inverse kinematics (hand
//! Jacobian), nominal contacts on rays, force closure along the motion, and the task driver.
//!
//! The task: rotate the object by `angle` about `axis` in `subsegments` pieces, every finger
//! returning to its nominal contact (where its ray from the object centre meets the surface).
//! Each piece is planned by the [`StratifiedPlanner`] in the Cayley chart re-centred at the
//! orientation reached, with `Ψ = μ − μ*` (force closure with margin) as the stability
//! function, so every finger lift keeps the remaining fingers in force closure.

use crate::grasp::{least_friction_with, squeeze, Contact, ContactForce, GraspError};
use crate::plan::PlanError;
use crate::rotation::{apply, cayley, cayley_inv, cross, dot, mul, rodrigues, transpose, Mat3};
use crate::stratified::{Layout, StratPlan, StratSegment, StratifiedConfig, StratifiedPlanner};
use lie_core::eval::SystemEval;
use lie_core::expr::Id;
use lie_core::hand::Hand;
use lie_core::tape::Tape;
use std::cell::RefCell;
use std::collections::HashMap;
use std::time::{Duration, Instant};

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
    #[error("force closure is lost {when}: μ* = {seen:.4} there, the contacts have μ = {mu}; {}", suggestion(*least))]
    Friction {
        /// When.
        when: String,
        /// μ* where it was lost.
        seen: f64,
        /// μ available.
        mu: f64,
        /// The least μ (4 significant digits, rounded up) with which the task plans — found by
        /// re-planning — or `None` if no μ up to 10 does.
        least: Option<f64>,
    },
    /// The hand has no task.
    #[error("the hand spec has no [task]")]
    NoTask,
    /// Planning failed.
    #[error("subsegment {subsegment}: {source}")]
    Plan {
        /// Subsegment (1-based).
        subsegment: usize,
        /// Why.
        source: PlanError,
    },
}

fn suggestion(least: Option<f64>) -> String {
    match least {
        Some(m) => format!("the least μ with which this task plans is {m} (set `mu` in [contact])"),
        None => "no friction coefficient up to 10 makes this task plan".into(),
    }
}

/// The numeric model of a hand: compiled surface and kinematics.
pub struct HandModel {
    /// The spec.
    pub hand: Hand,
    params: Vec<f64>,
    surface: Tape,
    orient: f64,
    kin: Vec<(Tape, Tape)>,
    cache: RefCell<HashMap<Vec<u64>, Result<f64, GraspError>>>,
    closure_time: RefCell<Duration>,
    mu: std::cell::Cell<f64>,
}

impl std::fmt::Debug for HandModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("HandModel")
            .field("hand", &self.hand.name)
            .field("fingers", &self.hand.fingers.len())
            .finish_non_exhaustive()
    }
}

const CONTACT_TOL: f64 = 1e-9;

impl HandModel {
    /// Compile `hand`.
    pub fn new(hand: Hand) -> HandModel {
        let params: Vec<f64> = hand.params.iter().map(|p| p.1).collect();
        let ids: Vec<Id> = hand.surface.iter().flatten().copied().collect();
        let surface = Tape::compile(&hand.surface_pool, &ids);
        let kin = hand
            .kinematics
            .iter()
            .map(|k| {
                let mut pool = k.pool.clone();
                let pts: Vec<Id> = k
                    .links
                    .iter()
                    .flatten()
                    .chain(k.tip.iter())
                    .copied()
                    .collect();
                let mut jac = Vec::new();
                for j in 0..k.joints.len() as u32 {
                    for &c in &k.tip {
                        jac.push(pool.diff(c, j));
                    }
                }
                (Tape::compile(&pool, &pts), Tape::compile(&pool, &jac))
            })
            .collect();
        let mut m = HandModel {
            hand,
            params,
            surface,
            orient: 1.0,
            kin,
            cache: RefCell::new(HashMap::new()),
            closure_time: RefCell::new(Duration::ZERO),
            mu: std::cell::Cell::new(0.0),
        };
        m.mu.set(m.hand.mu);
        m.orient = m.outward_sign();
        m
    }

    /// +1 when `c_u × c_v` points out of the object, −1 otherwise (checked against the
    /// centroid of a sample of surface points).
    fn outward_sign(&self) -> f64 {
        let [u0, u1] = self.hand.u_range;
        let mut centroid = [0.0; 3];
        let mut pts = Vec::new();
        for i in 0..9 {
            for j in 0..12 {
                let u = u0 + (u1 - u0) * (i as f64 + 0.5) / 9.0;
                let v = -std::f64::consts::PI + 2.0 * std::f64::consts::PI * j as f64 / 12.0;
                let (c, cu, cv) = self.raw(u, v);
                pts.push((c, cross(cu, cv)));
                (0..3).for_each(|k| centroid[k] += c[k]);
            }
        }
        let n = pts.len() as f64;
        let centroid = centroid.map(|c| c / n);
        let score: f64 = pts
            .iter()
            .map(|(c, nrm)| dot(*nrm, [0, 1, 2].map(|k| c[k] - centroid[k])))
            .sum();
        if score >= 0.0 {
            1.0
        } else {
            -1.0
        }
    }

    fn raw(&self, u: f64, v: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
        let mut o = [0.0; 9];
        self.surface.eval(&[u, v], &self.params, &mut o);
        ([o[0], o[1], o[2]], [o[3], o[4], o[5]], [o[6], o[7], o[8]])
    }

    /// Surface point `c(u, v)` and outward unit normal (object frame).
    pub fn surface(&self, u: f64, v: f64) -> ([f64; 3], [f64; 3]) {
        let (c, cu, cv) = self.raw(u, v);
        let n = cross(cu, cv);
        let l = dot(n, n).sqrt() * self.orient;
        (c, n.map(|x| x / l))
    }

    /// Fingertip `i` in the object frame: `c(u_i, v_i) + h_i n(u_i, v_i)`.
    pub fn tip_object(&self, x: &[f64], i: usize) -> [f64; 3] {
        let s = Hand::finger_state(i);
        let (c, n) = self.surface(x[s], x[s + 1]);
        [0, 1, 2].map(|k| c[k] + x[s + 2] * n[k])
    }

    /// The object orientation `cay(q) R_0` of state `x` in the chart at `r0`.
    pub fn orientation(x: &[f64], r0: &Mat3) -> Mat3 {
        mul(&cayley([x[3], x[4], x[5]]), r0)
    }

    /// Fingertip `i` in the world for state `x` in the chart at `r0`.
    pub fn tip_world(&self, x: &[f64], r0: &Mat3, i: usize) -> [f64; 3] {
        let r = Self::orientation(x, r0);
        let t = apply(&r, self.tip_object(x, i));
        [0, 1, 2].map(|k| x[k] + t[k])
    }

    /// Which fingers touch the object in `x` (`|h_i| ≤ 1e-9`).
    pub fn in_contact(&self, x: &[f64]) -> Vec<bool> {
        (0..self.hand.fingers.len())
            .map(|i| x[Hand::finger_state(i) + 2].abs() <= CONTACT_TOL)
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
    /// `x`, with the hand's contact model (the full search; memoised on the contact
    /// coordinates).
    pub fn mu_star(&self, x: &[f64]) -> Result<f64, GraspError> {
        let key = self.contact_key(x);
        if let Some(r) = self.cache.borrow().get(&key) {
            return r.clone();
        }
        let t0 = Instant::now();
        let r = least_friction_with(&self.contacts(x), self.hand.model).map(|(m, _)| m);
        *self.closure_time.borrow_mut() += t0.elapsed();
        self.cache.borrow_mut().insert(key, r.clone());
        r
    }

    /// The internal force with the largest cone margin at the hand's μ among the fingers
    /// touching the object in `x` (see [`squeeze`]), spread over all fingers (`None` lifted).
    pub fn squeeze(&self, x: &[f64]) -> Result<Vec<Option<ContactForce>>, GraspError> {
        let t0 = Instant::now();
        let cert = squeeze(&self.contacts(x), self.hand.model, self.mu());
        *self.closure_time.borrow_mut() += t0.elapsed();
        let mut forces = cert?.forces.into_iter();
        Ok(self
            .in_contact(x)
            .iter()
            .map(|&c| if c { forces.next() } else { None })
            .collect())
    }

    /// `Ψ(x) = μ − μ*(x)`: positive only where the grasp is force closure with the hand's μ.
    ///
    /// Adding a contact never needs more friction (its force may be taken arbitrarily small),
    /// so where the same grasp minus one finger is already known to be force closure with
    /// `μ*' < μ`, `μ − μ*'` is returned: a lower bound of Ψ, positive, found without a search
    /// (the gait places a finger right after the others held the object).
    pub fn psi(&self, x: &[f64]) -> f64 {
        let mask = self.in_contact(x);
        if mask.iter().filter(|&&c| c).count() > 1 {
            let mut y = x.to_vec();
            for (i, _) in mask.iter().enumerate().filter(|&(_, &c)| c) {
                let h = Hand::finger_state(i) + 2;
                y[h] = 1.0;
                let known = self.cache.borrow().get(&self.contact_key(&y)).cloned();
                y[h] = x[h];
                if let Some(Ok(m)) = known.filter(|r| r.as_ref().is_ok_and(|m| *m < self.mu())) {
                    return self.mu() - m;
                }
            }
        }
        match self.mu_star(x) {
            Ok(m) => self.mu() - m,
            Err(_) => -1.0,
        }
    }

    /// The friction coefficient the model plans with (the spec's `mu` unless changed).
    pub fn mu(&self) -> f64 {
        self.mu.get()
    }

    /// Plan with another friction coefficient (μ* values already computed are kept: they do
    /// not depend on μ).
    pub fn set_mu(&self, mu: f64) {
        self.mu.set(mu);
    }

    /// Time spent in force-closure computations so far.
    pub fn closure_time(&self) -> Duration {
        *self.closure_time.borrow()
    }

    fn base_frame(&self, i: usize) -> (Mat3, [f64; 3]) {
        let f = &self.hand.fingers[i];
        (rodrigues([0.0, 0.0, 1.0], f.yaw), f.base)
    }

    /// Forward kinematics of finger `i`: base, link points and tip in the world.
    pub fn forward(&self, i: usize, theta: &[f64]) -> Vec<[f64; 3]> {
        let (r, b) = self.base_frame(i);
        let (tape, _) = &self.kin[self.hand.fingers[i].kinematics];
        let mut o = vec![0.0; tape.outputs()];
        tape.eval(theta, &self.params, &mut o);
        std::iter::once(b)
            .chain(o.chunks(3).map(|p| {
                let w = apply(&r, [p[0], p[1], p[2]]);
                [b[0] + w[0], b[1] + w[1], b[2] + w[2]]
            }))
            .collect()
    }

    /// Inverse kinematics of finger `i` for a world target, by damped Newton from `guess`
    /// (then from a fixed set of starts): the joint angles, or why the target is unreachable.
    pub fn inverse(
        &self,
        i: usize,
        target: [f64; 3],
        guess: Option<&[f64]>,
        what: &str,
    ) -> Result<Vec<f64>, HandError> {
        let f = &self.hand.fingers[i];
        let nj = self.hand.kinematics[f.kinematics].joints.len();
        let mut starts: Vec<Vec<f64>> = guess.map(|g| g.to_vec()).into_iter().collect();
        starts.extend(f.guess.clone());
        for k in 0..3usize.pow(nj.min(4) as u32) {
            starts.push(
                (0..nj)
                    .map(|j| [0.4, 1.2, -0.8][(k / 3usize.pow(j.min(3) as u32)) % 3])
                    .collect(),
            );
        }
        let mut best = (f64::INFINITY, vec![0.0; nj]);
        for s in starts {
            let (res, th) = self.newton_ik(i, target, s);
            if res < 1e-11 {
                return Ok(th);
            }
            if res < best.0 {
                best = (res, th);
            }
        }
        let b = f.base;
        Err(HandError::Unreachable {
            finger: f.name.clone(),
            what: what.into(),
            target,
            distance: dot(
                [0, 1, 2].map(|k| target[k] - b[k]),
                [0, 1, 2].map(|k| target[k] - b[k]),
            )
            .sqrt(),
            residual: best.0,
        })
    }

    /// The hand Jacobian of finger `i` at joint angles `theta`: `∂(fingertip, world)/∂θ`, a
    /// 3 × (joints) matrix (the finger's block of `J_h` in seed eq. 16).
    pub fn hand_jacobian(&self, i: usize, theta: &[f64]) -> nalgebra::DMatrix<f64> {
        let (r, _) = self.base_frame(i);
        let (_, jtape) = &self.kin[self.hand.fingers[i].kinematics];
        let nj = theta.len();
        let mut jv = vec![0.0; 3 * nj];
        jtape.eval(theta, &self.params, &mut jv);
        let local = nalgebra::DMatrix::from_column_slice(3, nj, &jv);
        let rm = nalgebra::Matrix3::from_fn(|a, b| r[a][b]);
        nalgebra::DMatrix::from_fn(3, nj, |a, c| {
            (0..3).map(|b| rm[(a, b)] * local[(b, c)]).sum()
        })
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

    fn newton_ik(&self, i: usize, target: [f64; 3], mut th: Vec<f64>) -> (f64, Vec<f64>) {
        let (r, b) = self.base_frame(i);
        let local = apply(&transpose(&r), [0, 1, 2].map(|k| target[k] - b[k]));
        let (tape, jtape) = &self.kin[self.hand.fingers[i].kinematics];
        let nj = th.len();
        let mut o = vec![0.0; tape.outputs()];
        let mut jv = vec![0.0; 3 * nj];
        let mut res = f64::INFINITY;
        for _ in 0..60 {
            tape.eval(&th, &self.params, &mut o);
            let tip = &o[o.len() - 3..];
            let e = [0, 1, 2].map(|k| local[k] - tip[k]);
            res = dot(e, e).sqrt();
            if res < 1e-13 {
                break;
            }
            jtape.eval(&th, &self.params, &mut jv);
            let j = nalgebra::DMatrix::from_column_slice(3, nj, &jv);
            let jt = j.transpose();
            let lambda = 1e-6 + 1e-3 * res.min(1.0);
            let a = &j * &jt + nalgebra::DMatrix::identity(3, 3) * lambda;
            let Some(y) = a.lu().solve(&nalgebra::DVector::from_column_slice(&e)) else {
                break;
            };
            let step = jt * y;
            let sn = step.norm();
            let scale = if sn > 0.5 { 0.5 / sn } else { 1.0 };
            th.iter_mut()
                .zip(step.iter())
                .for_each(|(t, d)| *t += scale * d);
        }
        (res, th)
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
                    if (0..3).all(|k| (a[k] - b[k]).abs() < 1e-12) {
                        uv[1] = shifted;
                    }
                }
                uv
            }
        };
        Ok(uv)
    }

    /// The surface point of a coarse grid best aligned with `ray` (object frame).
    fn ray_start(&self, ray: [f64; 3]) -> [f64; 2] {
        let [u0, u1] = self.hand.u_range;
        let mut best = (f64::NEG_INFINITY, [0.0, 0.0]);
        for a in 0..25 {
            for b in 0..48 {
                let u = u0 + (u1 - u0) * (a as f64 + 0.5) / 25.0;
                let v = -std::f64::consts::PI + 2.0 * std::f64::consts::PI * b as f64 / 48.0;
                let (c, _) = self.surface(u, v);
                let s = dot(c, ray) / dot(c, c).sqrt();
                if s > best.0 {
                    best = (s, [u, v]);
                }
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
        if dot(e, e).sqrt() > 1e-10 || s <= 0.0 || !(u0 < uv[0] && uv[0] < u1) {
            return Err(format!(
                "Newton ended at (u, v) = {uv:?}, s = {s:.3}, residual {:.2e}",
                dot(e, e).sqrt()
            ));
        }
        Ok(uv)
    }
}

/// `(u_i, v_i, h_i)` of the `nf` fingers in state `x`.
fn finger_coordinates(x: &[f64], nf: usize) -> Vec<[f64; 3]> {
    (0..nf)
        .map(|i| {
            let s = Hand::finger_state(i);
            [x[s], x[s + 1], x[s + 2]]
        })
        .collect()
}

/// One moment of a hand plan, in world terms (chart-free).
#[derive(Clone, Debug)]
pub struct Frame {
    /// Time since the start.
    pub t: f64,
    /// Object orientation.
    pub r: Mat3,
    /// Object position.
    pub p: [f64; 3],
    /// `(u_i, v_i, h_i)` of every finger.
    pub fingers: Vec<[f64; 3]>,
    /// Joint angles of every finger.
    pub joints: Vec<Vec<f64>>,
    /// μ* of the fingers in contact.
    pub mu_star: f64,
    /// The squeeze that certifies force closure at the hand's μ: per finger, its contact force
    /// (object frame, normal components summing to 1 over the fingers in contact; `None` for a
    /// lifted finger) and, for soft fingers, the torsional moment.
    pub forces: Vec<Option<ContactForce>>,
    /// Stratum of the segment that ended here (the bottom for the start).
    pub stratum: usize,
}

/// Time split of a hand plan.
#[derive(Clone, Copy, Debug, Default)]
pub struct StageTimes {
    /// Nominal contacts and inverse kinematics.
    pub kinematics: Duration,
    /// Stratified planning and simulation (excluding force closure).
    pub planning: Duration,
    /// Force-closure (μ*) computations.
    pub closure: Duration,
}

/// A planned rotation task.
#[derive(Clone, Debug)]
pub struct HandPlan {
    /// All segments in time order.
    pub segments: Vec<StratSegment>,
    /// Index of the first segment of each subsegment (the chart is re-centred there).
    pub charts: Vec<usize>,
    /// The state (in the re-centred chart, so `q = 0`) at the start of each subsegment.
    pub chart_states: Vec<Vec<f64>>,
    /// The world state after every segment (and at the start).
    pub frames: Vec<Frame>,
    /// Per subsegment: the stratified plan's summary.
    pub pieces: Vec<PieceReport>,
    /// Final orientation error `max |R_final − R_goal|`.
    pub rotation_error: f64,
    /// Largest distance of a finger from its nominal contact at the end.
    pub contact_error: f64,
    /// Largest μ* over the motion (every stratum visited): exact when traced, else the
    /// largest upper bound the planner's force-closure checks met.
    pub mu_max: f64,
    /// Whether every segment end was traced (frames, IK, exact μ*).
    pub traced: bool,
    /// Least `Ψ = μ − μ*` met.
    pub min_psi: f64,
    /// Time split.
    pub times: StageTimes,
}

/// Summary of one subsegment.
#[derive(Clone, Debug)]
pub struct PieceReport {
    /// Passes of the stratified planner.
    pub iterations: usize,
    /// Goal error reached.
    pub error: f64,
    /// Finger lifts.
    pub lifts: usize,
    /// Halvings of the adaptive step.
    pub halvings: usize,
    /// Conservative step of seed eq. 15.
    pub conservative_step: f64,
    /// Step taken.
    pub step: f64,
}

/// Plan the hand's rotation task (see the module docs) over the strata's fields `strata` and
/// the extended system `ext` (generated or interpreted), with `layout` from the hand's system.
/// With `trace`, every segment end is recorded as a [`Frame`] (inverse kinematics of every
/// finger and the exact μ*); without, only the plan is made (force closure checked through Ψ,
/// reachability at the end of every subsegment).
///
/// Where force closure is lost, the error names the least μ with which the task plans
/// ([`least_friction_for_task`]).
pub fn plan_rotation(
    model: &HandModel,
    strata: &dyn SystemEval,
    ext: &dyn SystemEval,
    layout: &Layout,
    trace: bool,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<HandPlan, HandError> {
    match plan_once(model, strata, ext, layout, trace, progress) {
        Err(HandError::Friction { when, seen, mu, .. }) => {
            let least = least_friction_for_task(model, strata, ext, layout)?;
            Err(HandError::Friction {
                when,
                seen,
                mu,
                least,
            })
        }
        r => r,
    }
}

/// The least friction coefficient with which the hand's task plans, to 4 significant digits
/// rounded up (re-planned with it, it plans; with 1 % less it does not), or `None` if it does
/// not plan with μ = 10. Found by bisection over whole plans: where the planner meets a lost
/// grasp it halves its step and tries other motions, so the answer is a property of the
/// planner's search, not of one motion. The model's μ is left as it was.
pub fn least_friction_for_task(
    model: &HandModel,
    strata: &dyn SystemEval,
    ext: &dyn SystemEval,
    layout: &Layout,
) -> Result<Option<f64>, HandError> {
    let original = model.mu();
    let plans = |mu: f64| -> Result<bool, HandError> {
        model.set_mu(mu);
        match plan_once(model, strata, ext, layout, false, &mut |_, _| {}) {
            Ok(_) => Ok(true),
            Err(HandError::Friction { .. }) => Ok(false),
            Err(e) => Err(e),
        }
    };
    let result = (|| {
        let mut lo = original;
        let mut hi = original;
        loop {
            hi = (hi * 1.25).max(hi + 0.01);
            if hi > 10.0 {
                return Ok(None);
            }
            if plans(hi)? {
                break;
            }
            lo = hi;
        }
        while hi - lo > 1e-5 * hi {
            let m = 0.5 * (lo + hi);
            if plans(m)? {
                hi = m;
            } else {
                lo = m;
            }
        }
        // 4 significant digits, rounded up, as the user will type it, and checked
        let decimals = (3 - hi.log10().floor() as i32).max(0) as usize;
        let unit = 10f64.powi(-(decimals as i32));
        let rounded: f64 = format!("{:.*}", decimals, (hi / unit).ceil() * unit)
            .parse()
            .unwrap_or(hi);
        Ok(Some(if plans(rounded)? { rounded } else { hi }))
    })();
    model.set_mu(original);
    result
}

fn plan_once(
    model: &HandModel,
    strata: &dyn SystemEval,
    ext: &dyn SystemEval,
    layout: &Layout,
    trace: bool,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<HandPlan, HandError> {
    let mut min_psi = f64::INFINITY;
    let task = model.hand.task.ok_or(HandError::NoTask)?;
    let nf = model.hand.fingers.len();
    let n = 6 + 3 * nf;
    let params = model.params.clone();
    let psi = |x: &[f64]| model.psi(x);
    let cfg = StratifiedConfig {
        planner: crate::plan::PlannerConfig {
            segments: 1,
            tol: 1e-11,
            max_iterations: 12,
            min_singular_value: 1e-8,
        },
        lift: model.hand.lift,
        ..Default::default()
    };
    let planner = StratifiedPlanner::new(strata, ext, layout, &params, cfg)
        .map_err(|e| HandError::Plan {
            subsegment: 0,
            source: e,
        })?
        .with_psi(&psi);
    let t_kin = Instant::now();
    let closure0 = model.closure_time();
    let mut kin_time = Duration::ZERO;
    let mut r0 = crate::rotation::IDENTITY;
    let mut x = vec![0.0; n];
    let mut joints: Vec<Vec<f64>> = Vec::new();
    for i in 0..nf {
        let uv = model.nominal_contact(i, &r0, None)?;
        let s = Hand::finger_state(i);
        x[s] = uv[0];
        x[s + 1] = uv[1];
    }
    for i in 0..nf {
        let target = model.tip_world(&x, &r0, i);
        joints.push(model.inverse(i, target, None, "its nominal contact at the start")?);
    }
    let mu0 = model.mu_star(&x).map_err(|e| HandError::Closure {
        when: "at the start".into(),
        source: e,
    })?;
    if mu0 >= model.mu() {
        return Err(HandError::Friction {
            when: "at the start".into(),
            seen: mu0,
            mu: model.mu(),
            least: None,
        });
    }
    kin_time += t_kin.elapsed();
    let start_r = r0;
    let mut frames = vec![Frame {
        t: 0.0,
        r: r0,
        p: [0.0; 3],
        fingers: finger_coordinates(&x, nf),
        joints: joints.clone(),
        mu_star: mu0,
        forces: if trace {
            model.squeeze(&x).map_err(|e| HandError::Closure {
                when: "at the start".into(),
                source: e,
            })?
        } else {
            Vec::new()
        },
        stratum: layout.bottom,
    }];
    let mut segments = Vec::new();
    let mut charts = Vec::new();
    let mut chart_states = Vec::new();
    let mut pieces = Vec::new();
    let mut plan_time = Duration::ZERO;
    let mut t = 0.0;
    for k in 0..task.subsegments {
        progress(k + 1, task.subsegments);
        let tk = Instant::now();
        let target_r = mul(
            &rodrigues(
                task.axis,
                task.angle * (k + 1) as f64 / task.subsegments as f64,
            ),
            &start_r,
        );
        let rel = mul(&target_r, &transpose(&r0));
        let q = cayley_inv(&rel).ok_or_else(|| HandError::Plan {
            subsegment: k + 1,
            source: PlanError::Input(
                "a subsegment turns by half a turn or more: use more subsegments".into(),
            ),
        })?;
        let mut goal = x.clone();
        goal[..3].copy_from_slice(&[0.0; 3]);
        goal[3..6].copy_from_slice(&q);
        for i in 0..nf {
            let s = Hand::finger_state(i);
            let uv = model.nominal_contact(i, &target_r, Some([x[s], x[s + 1]]))?;
            goal[s] = uv[0];
            goal[s + 1] = uv[1];
            goal[s + 2] = 0.0;
        }
        kin_time += tk.elapsed();
        let tp = Instant::now();
        let c0 = model.closure_time();
        let plan: StratPlan = planner.plan(&x, &goal).map_err(|e| match e {
            PlanError::Unstable { psi, halvings, .. } => HandError::Friction {
                when: format!(
                    "in subsegment {} while a finger is lifted (even after {halvings} halvings of the step)",
                    k + 1
                ),
                seen: model.mu() - psi,
                mu: model.mu(),
                least: None,
            },
            e => HandError::Plan {
                subsegment: k + 1,
                source: e,
            },
        })?;
        plan_time += tp.elapsed() - (model.closure_time() - c0);
        charts.push(segments.len());
        chart_states.push(x.clone());
        // world frames after every segment, with inverse kinematics (warm-started) and the
        // exact μ*; without `trace`, reachability is checked where each subsegment ends
        let tk = Instant::now();
        let c0 = model.closure_time();
        let mut y = x.clone();
        if !trace {
            for (i, j) in joints.iter_mut().enumerate() {
                let target = model.tip_world(&plan.final_state, &r0, i);
                *j = model.inverse(
                    i,
                    target,
                    Some(j),
                    &format!("its fingertip after subsegment {}", k + 1),
                )?;
            }
            min_psi = min_psi.min(plan.min_psi);
        }
        for seg in plan.segments.iter().filter(|_| trace) {
            let (y1, _) = planner
                .simulate(&y, std::slice::from_ref(seg))
                .map_err(|e| HandError::Plan {
                    subsegment: k + 1,
                    source: e,
                })?;
            y = y1;
            t += seg.duration;
            for (i, j) in joints.iter_mut().enumerate() {
                let target = model.tip_world(&y, &r0, i);
                *j = model.inverse(
                    i,
                    target,
                    Some(j),
                    &format!("its fingertip in subsegment {}", k + 1),
                )?;
            }
            let mu = model.mu_star(&y).map_err(|e| HandError::Closure {
                when: format!("in subsegment {}", k + 1),
                source: e,
            })?;
            frames.push(Frame {
                t,
                r: HandModel::orientation(&y, &r0),
                p: [y[0], y[1], y[2]],
                fingers: finger_coordinates(&y, nf),
                joints: joints.clone(),
                mu_star: mu,
                forces: model.squeeze(&y).map_err(|e| HandError::Closure {
                    when: format!("in subsegment {}", k + 1),
                    source: e,
                })?,
                stratum: seg.stratum,
            });
        }
        kin_time += tk.elapsed() - (model.closure_time() - c0);
        pieces.push(PieceReport {
            iterations: plan.iterations,
            error: plan.error,
            lifts: plan.lifts,
            halvings: plan.halvings,
            conservative_step: plan.conservative_step,
            step: plan.step,
        });
        segments.extend(plan.segments);
        // re-centre the chart at the orientation reached
        r0 = HandModel::orientation(&plan.final_state, &r0);
        x = plan.final_state;
        x[3..6].copy_from_slice(&[0.0; 3]);
    }
    let goal_r = mul(&rodrigues(task.axis, task.angle), &start_r);
    let mut contact_error = 0.0f64;
    for i in 0..nf {
        let s = Hand::finger_state(i);
        let uv = model.nominal_contact(i, &goal_r, Some([x[s], x[s + 1]]))?;
        contact_error = contact_error
            .max((uv[0] - x[s]).abs())
            .max((uv[1] - x[s + 1]).abs())
            .max(x[s + 2].abs());
    }
    let mu_max = if trace {
        frames.iter().map(|f| f.mu_star).fold(0.0, f64::max)
    } else {
        model.mu() - min_psi
    };
    Ok(HandPlan {
        segments,
        charts,
        chart_states,
        rotation_error: crate::rotation::distance(&r0, &goal_r),
        contact_error,
        mu_max,
        min_psi: model.mu() - mu_max,
        traced: trace,
        frames,
        pieces,
        times: StageTimes {
            kinematics: kin_time,
            planning: plan_time,
            closure: model.closure_time() - closure0,
        },
    })
}

//! Grasp mechanics of a hand spec ([`super::spec`]): surface points and normals, contact
//! frames, nominal contacts on rays and force closure along the motion (the fingers'
//! kinematics are in [`super::kinematics`]).

use super::data::HandData;
use super::spec::{Hand, HandSpec};
use super::{HandGeometry, Surface, TapeGeometry};
use crate::grasp::{
    least_friction_loaded_above, least_friction_with, squeeze, Contact, ContactForce,
    FrictionSearch, GraspError, Wrench,
};
use crate::rotation::{apply, cayley, mul, transpose, Rotation};
use nalgebra::Vector3;
use std::sync::Arc;
use std::time::Instant;

pub use super::error::HandError;

/// The numeric model of a hand: compiled surface and kinematics.
pub struct HandModel {
    /// The spec.
    pub hand: Hand,
    pub(crate) geometry: Arc<dyn HandGeometry>,
    /// The object's surface, evaluated by the same geometry.
    pub surface: Surface,
    /// Per kinematics, where its first link starts in its base frame: the first joint's
    /// origin for a chain given as joints (a knuckle on a shared palm), else the base itself.
    pub(crate) roots: Vec<[f64; 3]>,
    /// The links' and palm's collision solids ([`super::solids`]).
    pub(crate) solids: super::solids::Solids,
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

/// Where a chain's first link starts in its base frame (see [`HandModel`]'s `roots`).
fn root(k: &strata_spec::Kinematics) -> [f64; 3] {
    let first = k.chain.as_ref().and_then(|(joints, _)| joints.first());
    first.map_or([0.0; 3], |j| {
        j.origin.clone().map(|s| s.parse().unwrap_or(0.0))
    })
}

/// The key of [`HandData`]'s loaded μ* guesses under which the last one of any stratum is kept
/// (a stratum's own key is its contact mask, a bit per finger: never all ones past bit 63).
const ANY_STRATUM: u64 = u64::MAX;

impl HandModel {
    /// The model of a hand spec, evaluated by tapes compiled from its expressions.
    pub fn from_spec(spec: &HandSpec) -> HandModel {
        HandModel::new(spec.hand.clone(), Box::new(TapeGeometry::new(spec)))
    }

    /// The model of `hand` with its surface and chains evaluated by `geometry` (generated code
    /// or [`TapeGeometry`]).
    pub fn new(hand: Hand, geometry: Box<dyn HandGeometry>) -> HandModel {
        let geometry: Arc<dyn HandGeometry> = Arc::from(geometry);
        let surface = Surface::new(geometry.clone(), &hand);
        let roots = hand.kinematics.iter().map(root).collect();
        HandModel {
            roots,
            solids: super::solids::Solids::new(&hand),
            hand,
            geometry,
            surface,
        }
    }

    /// The object's size: the largest distance of a sample of its surface points from their
    /// centroid (the length every tolerance of the hand is relative to).
    pub fn size(&self) -> f64 {
        self.surface.size()
    }

    /// The largest `|h_i|` of a finger in contact: `1e-9 ×` [`Self::size`].
    pub fn contact_tol(&self) -> f64 {
        CONTACT_TOL * self.size()
    }

    /// Surface point `c(u, v)` and outward unit normal (object frame).
    pub fn surface(&self, u: f64, v: f64) -> ([f64; 3], [f64; 3]) {
        let (c, n) = self.surface.point_normal(u, v);
        (c.into(), n.into_inner().into())
    }

    /// Fingertip `i` in the object frame: `c(u_i, v_i) + (h_i + r) n(u_i, v_i)` — the contact
    /// point lifted by `h_i`, and for fingertips of radius `r` the sphere's centre (what the
    /// finger's chain reaches).
    pub fn tip_object(&self, x: &[f64], i: usize) -> [f64; 3] {
        let s = Hand::finger_state(i);
        let (c, n) = self.surface(x[s], x[s + 1]);
        let h = x[s + 2] + self.hand.fingers[i].radius;
        (Vector3::from(c) + Vector3::from(n) * h).into()
    }

    /// The object orientation `R_0 cay(q)` of state `x` in the chart at `r0` (the rotation
    /// inputs are the body angular velocity, `Ṙ = R ω̂`; see [`super::hand_system`]).
    pub fn orientation(x: &[f64], r0: &Rotation) -> Rotation {
        mul(r0, &cayley([x[3], x[4], x[5]]))
    }

    /// Fingertip `i` in the world for state `x` in the chart at `r0`.
    pub fn tip_world(&self, x: &[f64], r0: &Rotation, i: usize) -> [f64; 3] {
        let r = Self::orientation(x, r0);
        let t = apply(&r, self.tip_object(x, i));
        (Vector3::new(x[0], x[1], x[2]) + Vector3::from(t)).into()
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
    /// safety factor). A hand carrying a load (`[object] load`, its weight) uses the loaded
    /// margin: `μ*` is the larger of the closure's and the least μ that carries the static load
    /// with the spec's squeeze ([`Self::loaded_mu_star`]).
    ///
    /// Adding a contact never needs more friction (its force may be taken arbitrarily small),
    /// so where the same grasp minus one finger is already known to be force closure with
    /// `μ*' < μ_p`, `μ_p − μ*'` is returned: a lower bound of Ψ, positive, found without a
    /// search (the gait places a finger right after the others held the object).
    ///
    /// [`PlanSettings::planning_mu`]: super::PlanSettings::planning_mu
    pub fn psi(&self, data: &mut HandData, x: &[f64], planning_mu: f64) -> f64 {
        let mask = self.in_contact(x);
        let unloaded = self.hand.static_load() == [0.0; 3];
        if unloaded && mask.iter().filter(|&&c| c).count() > 1 {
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
        let closure = match self.mu_star(data, x) {
            Ok(m) => m,
            Err(_) => return -1.0,
        };
        if unloaded || closure >= planning_mu {
            return planning_mu - closure;
        }
        match self.loaded_mu_star(data, x, closure) {
            Ok(m) => planning_mu - m,
            Err(_) => -1.0,
        }
    }

    /// The larger of `closure` (the grasp's own μ*, [`Self::mu_star`]) and the least μ with
    /// which the fingers touching in `x` carry the static load ([`Hand::static_load`], in the
    /// object frame at the chart centre `data.centre`) with the spec's squeeze
    /// ([`least_friction_loaded_above`]: one cone program where the closure's μ* already
    /// carries it, the search started from the plan's previous loaded μ* of the same fingers);
    /// memoised in `data` on the contacts and the load's direction.
    pub fn loaded_mu_star(
        &self,
        data: &mut HandData,
        x: &[f64],
        closure: f64,
    ) -> Result<f64, GraspError> {
        let r = Self::orientation(x, &data.centre);
        let load = apply(&transpose(&r), self.hand.static_load());
        let mut key = self.contact_key(x);
        key.extend(load.map(f64::to_bits));
        if let Some(m) = data.loaded_mu_star.get(&key) {
            return m.clone();
        }
        let t0 = Instant::now();
        let wrench = Wrench {
            force: load,
            moment: [0.0; 3],
        };
        let stratum = self
            .in_contact(x)
            .iter()
            .enumerate()
            .fold(0u64, |m, (i, &c)| m | (u64::from(c) << i));
        let search = FrictionSearch {
            floor: closure,
            // the same fingers' last, else the last of any (Newton gets there from afar too)
            guess: data
                .loaded_guess
                .get(&stratum)
                .or_else(|| data.loaded_guess.get(&ANY_STRATUM))
                .copied(),
        };
        let contacts = self.contacts(x);
        let m = least_friction_loaded_above(
            &contacts,
            self.hand.model,
            wrench,
            self.hand.squeeze,
            search,
        );
        if let Some(&m) = m.as_ref().ok().filter(|m| **m > closure && m.is_finite()) {
            data.loaded_guess.insert(stratum, m);
            data.loaded_guess.insert(ANY_STRATUM, m);
        }
        data.closure_time += t0.elapsed();
        data.loaded_mu_star.insert(key, m.clone());
        m
    }

    /// Contact frame of finger `i` in the object frame: the contact point and the columns
    /// `(c_u/‖c_u‖, n × c_u/‖c_u‖, n)` with `n` the outward normal.
    pub fn contact_frame(&self, x: &[f64], i: usize) -> ([f64; 3], Rotation) {
        let s = Hand::finger_state(i);
        let (c, r) = self.surface.frame(x[s], x[s + 1]);
        (c.into(), r)
    }

    /// The nominal contact `(u, v)` of finger `i` for the object at orientation `r`: where its
    /// ray from the object centre meets the surface (in the object frame, so the object's
    /// position does not enter) — by damped Newton from `guess`, and when that fails
    /// (a large step between calls), from a coarse search, with `v` then shifted by whole turns
    /// to the one nearest the guess where the surface is periodic in `v`.
    pub fn nominal_contact(
        &self,
        i: usize,
        r: &Rotation,
        guess: Option<[f64; 2]>,
    ) -> Result<[f64; 2], HandError> {
        let f = &self.hand.fingers[i];
        let ray_obj = apply(&transpose(r), f.ray);
        self.surface
            .ray_contact(&ray_obj.into(), guess)
            .map_err(|reason| HandError::Ray {
                finger: f.name.clone(),
                reason,
            })
    }

    /// The nominal grasp: object at rest at the origin with the identity orientation, every
    /// finger on its nominal contact (`h = 0`).
    pub fn nominal_state(&self) -> Result<Vec<f64>, HandError> {
        self.surface
            .nominal_state(&self.hand)
            .map_err(|(finger, reason)| HandError::Ray { finger, reason })
    }
}

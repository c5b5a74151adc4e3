//! Grasp mechanics: the grasp map (seed eq. 17), the least friction coefficient μ* that gives
//! force closure, and the internal (squeeze) forces that certify it.
//!
//! Contact i at `p_i` with inward unit normal `n_i` transmits a force `f_i` inside its friction
//! cone `K_i(μ) = {‖f_t‖ ≤ μ f_n}` (soft fingers: `(f_i, τ_i)` with `‖(f_t, τ/γ)‖ ≤ μ f_n`). A
//! grasp is **force closure** at μ iff `G` has rank 6 and some internal force `f ∈ ker G` lies in
//! the *interior* of every cone; μ* is the infimum of such μ.
//!
//! **Why two formulations.** The primal problem `min_{f ∈ ker G} max_i ‖f_t,i‖/f_n,i` is only
//! right over the *open* cones: its closure admits `f_i = 0`, where a finger's ratio is 0/0, and
//! a search that drifts there reports the remaining fingers' value and misses the zero finger's
//! own requirement (an under-estimate — the unsafe direction). The theorem of alternatives
//! turns the open problem into a closed one: `ker G` misses the open cone `∏ int K_i(μ)` iff some
//! twist `w ≠ 0` has `G_iᵀ w ∈ K_i(μ)* = {μ‖y_t‖ ≤ y_n}` for every contact (`y_i = G_iᵀ w` is
//! the velocity of `p_i`, and for soft fingers also `ω·n_i`). Hence
//!
//! ```text
//! 1/μ* = min { max_i ‖z_i(w)‖ / y_n,i(w) : c·w = 1 },   c = Σ_i G_i n_i,   z_i = (y_t, γ y_τ)
//! ```
//!
//! a quasi-convex problem in five variables whatever the number of contacts, exact with closed
//! cones (a contact at rest, `y_i = 0`, is simply inside its dual cone). [`least_friction`]
//! solves it by the ellipsoid method (`grasp/ellipsoid.rs` — every sublevel set is an intersection of
//! second-order cones). For three point contacts the primal has only two variables: there it
//! is solved first with every normal force at least 10⁻⁴ of the total, and its answer is
//! exact whenever that floor is not active (a strictly feasible optimum of the floored
//! problem is the optimum of the open one: quasi-convexity); otherwise the dual decides.
//!
//! Everything runs in the scale-free form of `grasp/map.rs` (moments about the centroid divided by the
//! contacts' radius), so results do not depend on the object's size or position.
//!
//! ```
//! use planner::grasp::{least_friction, Contact};
//! // three contacts on the unit sphere at polar angle β, azimuths 0/120/240°: μ* = cot β
//! let beta = 1.1f64;
//! let contacts: Vec<Contact> = (0..3).map(|k| {
//!     let a = k as f64 * 2.0 * std::f64::consts::PI / 3.0;
//!     let p = [beta.sin() * a.cos(), beta.sin() * a.sin(), beta.cos()];
//!     Contact { p, n: [-p[0], -p[1], -p[2]] }
//! }).collect();
//! let mu = least_friction(&contacts).unwrap();
//! assert!((mu - 1.0 / beta.tan()).abs() < 1e-9);
//! ```

mod cones;
mod conic;
#[cfg(feature = "outputs")]
pub mod document;
mod dual;
mod ellipsoid;
mod loaded;
mod map;
mod primal;
mod search;

use dual::{dual, unloaded_limit};
use ellipsoid::Settings;
pub use loaded::{
    least_friction_loaded, least_friction_loaded_above, least_squeeze, loaded_squeeze,
    FrictionSearch, LoadedGrasp, Wrench,
};
use map::Scaled;
pub use map::{grasp_map, grasp_map_soft};
use primal::{primal, Internal, Primal};
pub use strata_spec::ContactModel;

/// A contact with friction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Contact point (object frame).
    pub p: [f64; 3],
    /// Unit normal pointing into the object (the direction the finger pushes).
    pub n: [f64; 3],
}

/// Why a grasp cannot be analysed or is not force closure.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GraspError {
    /// Too few or degenerate contacts: the grasp map cannot span all wrenches.
    #[error(
        "the grasp map has rank {0} < 6: these contacts cannot resist every wrench at any friction"
    )]
    RankDeficient(usize),
    /// No internal force presses into every contact.
    #[error("no internal force presses into every contact: not force closure at any friction coefficient")]
    NoSqueeze,
    /// Fewer than two contacts.
    #[error("a grasp needs at least two contacts, got {0}")]
    TooFew(usize),
    /// A contact point or normal is not finite.
    #[error("contact {index}: {what} is not finite")]
    NotFinite {
        /// Contact (1-based).
        index: usize,
        /// `point` or `normal`.
        what: &'static str,
    },
    /// A normal is not of unit length.
    #[error("contact {index}: the normal has length {length:.6}, not 1{hint}")]
    NotUnit {
        /// Contact (1-based).
        index: usize,
        /// Its length.
        length: f64,
        /// A suggestion.
        hint: String,
    },
    /// A torsional coefficient that is not positive.
    #[error("the torsional coefficient must be positive and finite, got {0}")]
    Torsion(f64),
    /// The cone solver failed at every friction coefficient it tried (no claim either way).
    #[error("the cone solver could not decide this grasp at any friction coefficient up to 1e6 (numerical failure); no claim is made about force closure")]
    Unresolved,
    /// More contacts than the analysis takes.
    #[error("{0} contacts is over the limit of {MAX_CONTACTS} (a whole hand touches at a few dozen points)")]
    TooMany(usize),
    /// A load or squeeze that cannot be used (not finite, not positive).
    #[error("{0}")]
    Load(String),
    /// The contacts' extent is one f64 cannot resolve.
    #[error("the contacts span {span:e} {why}")]
    Scale {
        /// The largest distance of a contact from the contacts' centroid.
        span: f64,
        /// Why that cannot be resolved.
        why: String,
    },
}

/// The most contacts a grasp may have (each adds a cone to the cone programs; at this size one
/// analysis takes about a second).
pub const MAX_CONTACTS: usize = 1000;

/// Point-contact grasps of at most this many contacts are solved by the exact primal and dual
/// searches (fastest there); larger ones and every soft grasp by the cone programs.
const SMALL: usize = 5;

/// Whether a grasp goes to the cone programs.
fn conic_path(sc: &Scaled) -> bool {
    sc.torsion.is_some() || sc.n.len() > SMALL
}

/// Which search gave μ*.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// The primal search over internal forces with a normal-force floor that was not active.
    Primal,
    /// The dual search over twists (with contacts at rest).
    Dual,
    /// Second-order cone programs: upper and lower bounds certified to a relative gap of
    /// 1e-7, μ* reported as the upper one.
    Conic,
}

/// The force of one contact in a [`Certificate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactForce {
    /// Force on the object (object frame).
    pub force: [f64; 3],
    /// Torsional moment about the inward normal (soft fingers; 0 for point contacts).
    pub torsion: f64,
    /// Cone margin `μ f_n − ‖(f_t, τ/γ)‖`: positive strictly inside the cone.
    pub margin: f64,
}

/// An internal force and how well it certifies force closure at `mu`.
#[derive(Clone, Debug, PartialEq)]
pub struct Certificate {
    /// The friction coefficient it was computed for.
    pub mu: f64,
    /// Per contact, normalised so that the normal components sum to 1.
    pub forces: Vec<ContactForce>,
    /// `‖G f‖` in the scale-free frame (0 up to rounding: the force is internal).
    pub residual: f64,
}

impl Certificate {
    /// The least cone margin.
    pub fn least_margin(&self) -> f64 {
        self.forces
            .iter()
            .map(|f| f.margin)
            .fold(f64::INFINITY, f64::min)
    }

    /// Whether every contact is strictly inside its cone, by more than the rounding of the
    /// force (`100 ×` the residual).
    pub fn holds(&self) -> bool {
        self.least_margin() > 100.0 * self.residual.max(1e-16)
    }

    /// Each contact's share of the total normal force.
    pub fn shares(&self, contacts: &[Contact]) -> Vec<f64> {
        self.forces
            .iter()
            .zip(contacts)
            .map(|(f, c)| (0..3).map(|r| f.force[r] * c.n[r]).sum())
            .collect()
    }
}

/// The least friction coefficient μ* for force closure with point contacts (the grasp is
/// force closure for every μ > μ*).
pub fn least_friction(contacts: &[Contact]) -> Result<f64, GraspError> {
    least_friction_with(contacts, ContactModel::Point).map(|r| r.0)
}

/// μ* for soft-finger contacts with torsional coefficient `torsion` (γ, a length), with the
/// elliptic cone `‖(f_t, τ/γ)‖ ≤ μ f_n`; never above [`least_friction`] (τ = 0 is allowed).
pub fn least_friction_soft(contacts: &[Contact], torsion: f64) -> Result<f64, GraspError> {
    least_friction_with(contacts, ContactModel::Soft { torsion }).map(|r| r.0)
}

/// μ* for either contact model, and the search that decided it: the floored primal where its
/// floor is inactive (exact there), the dual otherwise, the cone programs for grasps of more
/// than four point contacts and for soft fingers (the upper of their certified bounds).
pub fn least_friction_with(
    contacts: &[Contact],
    model: ContactModel,
) -> Result<(f64, Method), GraspError> {
    least_friction_bounds(contacts, model).map(|b| (b.upper, b.method))
}

/// μ* bracketed: certified bounds and the search that found them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrictionBounds {
    /// No force closure at any μ at or below it (a twist certifies it).
    pub lower: f64,
    /// Force closure at every μ above it (an internal force certifies it): μ* as reported.
    pub upper: f64,
    /// The search.
    pub method: Method,
}

/// [`least_friction_with`] with its certified bracket. The exact searches give `lower = upper`;
/// the cone programs stop at a relative gap of 1e-9, or where the solver cannot resolve more
/// — typically a soft grasp whose optimum loads a finger by less than the torsion over the
/// grasp's size (at torsion 1e-20 times the size: μ*(soft) is then below what forces of that
/// resolution reach, and the bracket says how far). Such an open soft bracket never ends above
/// the point contacts' μ* (τ = 0 is a soft force): its upper end is lowered to it where it is
/// less, and the method is then the point search's.
pub fn least_friction_bounds(
    contacts: &[Contact],
    model: ContactModel,
) -> Result<FrictionBounds, GraspError> {
    let sc = prepare(contacts, model)?;
    let (rank, sigma) = sc.rank();
    if rank < 6 {
        return Err(GraspError::RankDeficient(rank));
    }
    if conic_path(&sc) {
        let (lower, upper, _) = conic_least_friction(&sc)?;
        let bounds = FrictionBounds {
            lower,
            upper,
            method: Method::Conic,
        };
        return Ok(match model {
            ContactModel::Soft { .. } if upper > lower * (1.0 + conic::GAP) => {
                no_more_than_point(contacts, bounds)
            }
            _ => bounds,
        });
    }
    let exact = |(mu, method): (f64, Method)| FrictionBounds {
        lower: mu,
        upper: mu,
        method,
    };
    let upper = match primal(&sc) {
        Primal::Exact(mu) => return Ok(exact((mu, Method::Primal))),
        Primal::Upper(mu) => Some(mu.min(unloaded_limit(&sc))),
        Primal::Unknown => Some(unloaded_limit(&sc)).filter(|u| u.is_finite()),
    };
    dual(&sc, sigma, upper).map(|mu| exact((mu, Method::Dual)))
}

/// A soft grasp's bracket the cone programs left open, its upper end lowered to the point
/// contacts' μ* where that is less: a point-contact force (τ = 0) is a soft-finger force, so
/// `μ*(soft) ≤ μ*(point)` and the point certificate holds for the soft grasp (a soft grasp at
/// a torsion of 1e-39 of its size left [0.394, 0.569] open, its point μ* 0.394 exact).
fn no_more_than_point(contacts: &[Contact], soft: FrictionBounds) -> FrictionBounds {
    match least_friction_bounds(contacts, ContactModel::Point) {
        Ok(point) if point.upper < soft.upper => FrictionBounds {
            lower: soft.lower.min(point.upper),
            upper: point.upper,
            method: point.method,
        },
        _ => soft,
    }
}

/// μ* by the dual search alone (what [`least_friction_with`] falls back to; for checks).
pub fn least_friction_dual(contacts: &[Contact], model: ContactModel) -> Result<f64, GraspError> {
    let sc = prepare(contacts, model)?;
    let (rank, sigma) = sc.rank();
    if rank < 6 {
        return Err(GraspError::RankDeficient(rank));
    }
    dual(&sc, sigma, None)
}

/// μ* by the cone programs: 0 with frictionless closure, else the certified upper bound; with
/// the force attaining it (contact coordinates of [`conic::Local`]).
fn conic_least_friction(sc: &Scaled) -> Result<(f64, f64, Vec<f64>), GraspError> {
    let local = conic::Local::new(sc);
    if let Some(f) = conic::frictionless(&local) {
        return Ok((0.0, 0.0, f));
    }
    search::least_friction(&local)
}

/// The rank of the grasp map (6 for a grasp that can be force closure).
pub fn rank(contacts: &[Contact], model: ContactModel) -> Result<usize, GraspError> {
    Ok(prepare(contacts, model)?.rank().0)
}

/// The internal force with the largest least cone margin at `mu`: a certificate of force
/// closure when every margin is positive ([`Certificate::holds`]), the balanced squeeze a
/// controller should apply (no finger near the edge of its cone, none unloaded). At `mu = μ*`
/// it is a force attaining μ* (margins 0 up to rounding).
pub fn squeeze(
    contacts: &[Contact],
    model: ContactModel,
    mu: f64,
) -> Result<Certificate, GraspError> {
    let sc = prepare(contacts, model)?;
    let (rank, _) = sc.rank();
    if rank < 6 {
        return Err(GraspError::RankDeficient(rank));
    }
    if conic_path(&sc) {
        return conic_squeeze(&sc, mu);
    }
    let internal = Internal::new(&sc).ok_or(GraspError::NoSqueeze)?;
    let gt = sc.torsion.unwrap_or(1.0).max(1.0);
    let radius = (1.0 + (mu * gt).powi(2)).sqrt();
    let (_, y) = internal.cones.largest_margin(mu, Settings::ball(radius));
    let f = internal.force(&y);
    let w = sc.width();
    let residual = (&sc.g * nalgebra::DVector::from_column_slice(&f)).norm();
    let forces = (0..contacts.len())
        .map(|i| {
            let (s, q) = internal.cones.at(i, &y);
            let fi = &f[w * i..w * i + w];
            ContactForce {
                force: [fi[0], fi[1], fi[2]],
                torsion: if w == 4 { fi[3] * sc.length } else { 0.0 },
                margin: mu * s - q.iter().map(|v| v * v).sum::<f64>().sqrt(),
            }
        })
        .collect();
    Ok(Certificate {
        mu,
        forces,
        residual,
    })
}

/// [`squeeze`] by the cone program of the largest margin.
fn conic_squeeze(sc: &Scaled, mu: f64) -> Result<Certificate, GraspError> {
    let local = conic::Local::new(sc);
    let m = conic::largest_margin(&local, mu).ok_or(GraspError::NoSqueeze)?;
    let residual = (&local.g * nalgebra::DVector::from_column_slice(&m.f)).norm();
    let forces = (0..sc.n.len())
        .map(|i| {
            let (force, torsion) = local.force(&m.f, i);
            let (n, q) = local.parts(&m.f, i);
            ContactForce {
                force,
                torsion,
                margin: mu * n - q,
            }
        })
        .collect();
    Ok(Certificate {
        mu,
        forces,
        residual,
    })
}

/// A normal of unit length (within 1e-6), or an error that suggests the unit vector.
pub(crate) fn check_unit(index: usize, n: [f64; 3]) -> Result<(), GraspError> {
    let length = n.iter().map(|v| v * v).sum::<f64>().sqrt();
    if (length - 1.0).abs() <= 1e-6 {
        return Ok(());
    }
    let hint = if length > 0.0 {
        let u = n.map(|v| v / length);
        format!(" (did you mean [{:.6}, {:.6}, {:.6}]?)", u[0], u[1], u[2])
    } else {
        ": a zero normal has no direction".to_string()
    };
    Err(GraspError::NotUnit {
        index,
        length,
        hint,
    })
}

fn prepare(contacts: &[Contact], model: ContactModel) -> Result<Scaled, GraspError> {
    if contacts.len() < 2 {
        return Err(GraspError::TooFew(contacts.len()));
    }
    if contacts.len() > MAX_CONTACTS {
        return Err(GraspError::TooMany(contacts.len()));
    }
    for (i, c) in contacts.iter().enumerate() {
        let index = i + 1;
        if !c.p.iter().all(|v| v.is_finite()) {
            return Err(GraspError::NotFinite {
                index,
                what: "point",
            });
        }
        if !c.n.iter().all(|v| v.is_finite()) {
            return Err(GraspError::NotFinite {
                index,
                what: "normal",
            });
        }
        check_unit(index, c.n)?;
    }
    let torsion = model.torsion();
    if let Some(t) = torsion.filter(|t| !(*t > 0.0 && t.is_finite())) {
        return Err(GraspError::Torsion(t));
    }
    check_scale(contacts, torsion.is_some())?;
    Ok(Scaled::new(contacts, model))
}

/// The smallest span of contacts resolved: well inside f64's normal range, so that the
/// scaled points keep full precision.
const MIN_SPAN: f64 = 1e-290;

/// Refuse spans f64 cannot resolve: below [`MIN_SPAN`], or below 1e-12 of the contacts'
/// distance from the origin (their differences would have lost twelve digits); and soft
/// contacts all at one point.
fn check_scale(contacts: &[Contact], soft: bool) -> Result<(), GraspError> {
    let (o, span) = map::centroid_and_radius(contacts);
    let far = o[0].abs().max(o[1].abs()).max(o[2].abs());
    if span == 0.0 && soft {
        return Err(GraspError::Scale {
            span,
            why: "(all contacts at one point): a soft finger's torsion, a length, has nothing to be measured against".into(),
        });
    }
    if span == 0.0 {
        return Ok(()); // point contacts at one point: rank-deficient, reported as such
    }
    if span < MIN_SPAN || !span.is_finite() {
        return Err(GraspError::Scale {
            span,
            why: format!(
                "(outside [{MIN_SPAN:e}, 1e290]: f64 cannot resolve the points; rescale the units)"
            ),
        });
    }
    if span < 1e-12 * far {
        return Err(GraspError::Scale {
            span,
            why: format!("at a distance {far:e} from the origin: their differences lose twelve digits; give the points relative to the object"),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests;

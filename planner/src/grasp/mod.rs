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
pub mod document;
mod ellipsoid;
mod map;

use cones::AffineCones;
use ellipsoid::Settings;
pub use lie_core::hand::ContactModel;
use map::{complement, Scaled};
pub use map::{grasp_map, grasp_map_soft};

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
}

/// Which search gave μ*.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// The primal search over internal forces with a normal-force floor that was not active.
    Primal,
    /// The dual search over twists (with contacts at rest).
    Dual,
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

/// The floor on each normal force (relative to their sum) in the primal search.
const FLOOR: f64 = 1e-4;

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
/// floor is inactive (exact there), the dual otherwise.
pub fn least_friction_with(
    contacts: &[Contact],
    model: ContactModel,
) -> Result<(f64, Method), GraspError> {
    let sc = prepare(contacts, model)?;
    let (rank, sigma) = sc.rank();
    if rank < 6 {
        return Err(GraspError::RankDeficient(rank));
    }
    let upper = match primal(&sc) {
        Primal::Exact(mu) => return Ok((mu, Method::Primal)),
        Primal::Upper(mu) => Some(mu.min(unloaded_limit(&sc))),
        Primal::Unknown => Some(unloaded_limit(&sc)).filter(|u| u.is_finite()),
    };
    dual(&sc, sigma, upper).map(|mu| (mu, Method::Dual))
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
    let torsion = match model {
        ContactModel::Point => None,
        ContactModel::Soft { torsion } if torsion > 0.0 && torsion.is_finite() => Some(torsion),
        ContactModel::Soft { torsion } => return Err(GraspError::Torsion(torsion)),
    };
    Ok(Scaled::new(contacts, torsion))
}

/// The internal forces on the plane `Σ f_n = 1`: `f = N (λ0 + Z y)` with `N` an orthonormal
/// basis of `ker G̃`.
struct Internal {
    n: nalgebra::DMatrix<f64>,
    lam0: Vec<f64>,
    z: Vec<Vec<f64>>,
    cones: AffineCones,
}

impl Internal {
    fn new(sc: &Scaled) -> Option<Internal> {
        let n = sc.null_space();
        let (w, d) = (sc.width(), n.ncols());
        if d == 0 {
            return None;
        }
        // b = ∂(Σ f_n)/∂λ
        let b: Vec<f64> = (0..d)
            .map(|j| {
                sc.n.iter()
                    .enumerate()
                    .map(|(i, nv)| (0..3).map(|r| nv[r] * n[(w * i + r, j)]).sum::<f64>())
                    .sum()
            })
            .collect();
        let bb: f64 = b.iter().map(|v| v * v).sum();
        if bb < 1e-24 {
            return None;
        }
        let lam0: Vec<f64> = b.iter().map(|v| v / bb).collect();
        let unit: Vec<f64> = b.iter().map(|v| v / bb.sqrt()).collect();
        let z = complement(&unit);
        let k = sc.n.len();
        let m = z.len();
        let (mut r0, mut ra) = (vec![0.0; 4 * k], vec![0.0; 4 * k * m]);
        for i in 0..k {
            for r in 0..w {
                let row = n.row(w * i + r);
                r0[4 * i + r] = (0..d).map(|j| row[j] * lam0[j]).sum();
                for (a, za) in z.iter().enumerate() {
                    ra[(4 * i + r) * m + a] = (0..d).map(|j| row[j] * za[j]).sum();
                }
            }
        }
        let extra = sc.torsion.map_or(0.0, |g| 1.0 / g);
        let cones = AffineCones::new(&sc.n, extra, &r0, &ra, m);
        Some(Internal { n, lam0, z, cones })
    }

    fn force(&self, y: &[f64]) -> Vec<f64> {
        let lam: Vec<f64> = (0..self.lam0.len())
            .map(|j| self.lam0[j] + self.z.iter().zip(y).map(|(z, v)| z[j] * v).sum::<f64>())
            .collect();
        (&self.n * nalgebra::DVector::from_vec(lam))
            .as_slice()
            .to_vec()
    }

    /// The largest ratio at `y` if every normal share is at least `floor`.
    fn ratio_at(&self, y: &[f64], floor: f64) -> Option<f64> {
        let mut worst = 0.0f64;
        for i in 0..self.cones.k {
            let (s, q) = self.cones.at(i, y);
            if s < floor {
                return None;
            }
            worst = worst.max(q.iter().map(|v| v * v).sum::<f64>().sqrt() / s);
        }
        Some(worst)
    }
}

/// What the floored primal search tells.
enum Primal {
    /// μ*, exactly: the floor is not active at the optimum.
    Exact(f64),
    /// An upper bound on μ* (a strictly feasible force), the floor active.
    Upper(f64),
    /// Nothing (no internal force with every normal force above the floor).
    Unknown,
}

/// The primal search over internal forces with every normal force at least `FLOOR` of the
/// total.
fn primal(sc: &Scaled) -> Primal {
    let Some(internal) = Internal::new(sc) else {
        return Primal::Unknown;
    };
    let start = internal.ratio_at(&vec![0.0; internal.z.len()], FLOOR);
    let bound = start.unwrap_or(1e4);
    let gt = sc.torsion.unwrap_or(1.0).max(1.0);
    let radius = (1.0 + (bound * gt).powi(2)).sqrt();
    match internal.cones.least_ratio(FLOOR, Settings::ball(radius)) {
        Some((v, y)) if v <= bound => {
            // exact only if no normal force sits on the floor
            if internal.ratio_at(&y, 2.0 * FLOOR).is_some() {
                Primal::Exact(v)
            } else {
                Primal::Upper(v)
            }
        }
        _ => Primal::Unknown,
    }
}

/// For three point contacts, the least μ* of the internal forces in which one finger j
/// carries a vanishing share: the other two squeeze along their line (their ratios `A_j`) and
/// finger j's force, which has no moment about that line, lies in the plane through the line
/// and `p_j` (its best ratio `B_j`, the tangent of the angle between `n_j` and that plane).
/// Every `max(A_j, B_j)` is an upper bound on μ* (add ε of finger j to the squeeze); where the
/// primal floor is active the optimum is one of them, which lets the dual stop there. `+∞` for
/// other grasps.
fn unloaded_limit(sc: &Scaled) -> f64 {
    use crate::rotation::{cross, dot};
    if sc.torsion.is_some() || sc.n.len() != 3 {
        return f64::INFINITY;
    }
    let tan = |v: [f64; 3], n: [f64; 3]| -> f64 {
        let c = dot(v, n);
        let s = cross(v, n);
        if c > 0.0 {
            dot(s, s).sqrt() / c
        } else {
            f64::INFINITY
        }
    };
    let mut best = f64::INFINITY;
    for j in 0..3 {
        let (i, l) = ((j + 1) % 3, (j + 2) % 3);
        let u = [0, 1, 2].map(|r| sc.p[l][r] - sc.p[i][r]);
        let a = tan(u, sc.n[i]).max(tan(u.map(|x| -x), sc.n[l]));
        let nu = cross(u, [0, 1, 2].map(|r| sc.p[j][r] - sc.p[i][r]));
        let ln = dot(nu, nu).sqrt();
        if ln == 0.0 {
            continue;
        }
        let nu = nu.map(|x| x / ln);
        let t = dot(sc.n[j], nu);
        let in_plane = [0, 1, 2].map(|r| sc.n[j][r] - t * nu[r]);
        let b = tan(in_plane, sc.n[j]);
        best = best.min(a.max(b));
    }
    best
}

/// The dual search over twists on the plane `c·w = 1`: the least `max_i ‖z_i‖/y_n,i` over all
/// twists, and over the twists that leave one contact or a pair of contacts at rest (`y_i = 0`,
/// the apex of its dual cone). The restricted searches are what make the dual exact: where the
/// optimal twist holds contacts at rest (the primal optimum loads them), the twists at least as
/// good form a set of lower dimension, which no search of the full space can hit; within the
/// subspace of twists that keep those contacts at rest it is a full-dimensional set again.
fn dual(sc: &Scaled, sigma: f64, upper: Option<f64>) -> Result<f64, GraspError> {
    let k = sc.n.len();
    let mut c = [0.0; 6];
    for (p, n) in sc.p.iter().zip(&sc.n) {
        let m = crate::rotation::cross(*p, *n);
        for r in 0..3 {
            c[r] += n[r];
            c[3 + r] += m[r];
        }
    }
    if c.iter().map(|v| v * v).sum::<f64>().sqrt() < 1e-12 * k as f64 {
        // the normal forces alone balance: a squeeze along every normal, force closure at any μ > 0
        return Ok(0.0);
    }
    // pairs at rest first (single twists), then single contacts, then all twists: each search
    // looks only for twists better than the best so far, and stops at the primal's bound
    let mut rests: Vec<Vec<usize>> = (0..k)
        .flat_map(|i| (i + 1..k).map(move |j| vec![i, j]))
        .collect();
    rests.extend((0..k).map(|i| vec![i]));
    rests.push(vec![]);
    let enough = upper.map_or(f64::NEG_INFINITY, |u| (1.0 + 1e-13) / u);
    let mut best = f64::INFINITY;
    for rest in &rests {
        let basis = resting_twists(sc, rest);
        if let Some(h) = restricted_dual(sc, sigma, &c, &basis, rest, best, enough) {
            best = best.min(h);
        }
        if best <= enough {
            break;
        }
    }
    if best <= 1e-12 {
        Err(GraspError::NoSqueeze)
    } else if best.is_finite() {
        Ok(1.0 / best)
    } else {
        // no twist is resisted by friction at any μ ≥ 1e-12: μ* is 0 to that precision
        Ok(0.0)
    }
}

/// An orthonormal basis (columns in `R⁶`) of the twists `w = (a, b)` that leave the contacts
/// `rest` at rest, in closed form: `a = p̃_i × b` keeps `p̃_i` still; a pair also needs
/// `b ∥ p̃_j − p̃_i`; a soft finger also needs `b ⊥ n_i` (no spin about its normal).
fn resting_twists(sc: &Scaled, rest: &[usize]) -> Vec<Vec<f64>> {
    let e = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let Some(&first) = rest.first() else {
        return e
            .iter()
            .flat_map(|v| {
                [
                    [v[0], v[1], v[2], 0.0, 0.0, 0.0],
                    [0.0, 0.0, 0.0, v[0], v[1], v[2]],
                ]
            })
            .map(|w| w.to_vec())
            .collect();
    };
    // candidate rotation axes b, then the constraints on them
    let mut axes: Vec<[f64; 3]> = match rest {
        [_] => e.to_vec(),
        [i, j] => vec![[0, 1, 2].map(|r| sc.p[*j][r] - sc.p[*i][r])],
        _ => vec![],
    };
    if sc.torsion.is_some() {
        // b ⊥ n_i for every resting soft finger: one constraint for one finger; for a pair,
        // the axis b ∥ p̃_j − p̃_i must satisfy both (rarely: then it is kept as it is)
        let n = sc.n[first];
        axes = if rest.len() == 1 {
            axes.iter()
                .map(|b| {
                    let t: f64 = (0..3).map(|r| b[r] * n[r]).sum();
                    [0, 1, 2].map(|r| b[r] - t * n[r])
                })
                .collect()
        } else {
            axes.into_iter()
                .filter(|b| {
                    let l = (0..3).map(|r| b[r] * b[r]).sum::<f64>().sqrt();
                    rest.iter()
                        .all(|&i| (0..3).map(|r| b[r] * sc.n[i][r]).sum::<f64>().abs() <= 1e-12 * l)
                })
                .collect()
        };
    }
    let p = sc.p[first];
    let twists: Vec<Vec<f64>> = axes
        .iter()
        .map(|b| {
            let a = crate::rotation::cross(p, *b);
            vec![a[0], a[1], a[2], b[0], b[1], b[2]]
        })
        .collect();
    orthonormal(twists)
}

/// Modified Gram–Schmidt, applied twice, dropping vectors that are dependent on the others.
fn orthonormal(vs: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    let scale = vs
        .iter()
        .map(|v| v.iter().map(|x| x * x).sum::<f64>().sqrt())
        .fold(0.0, f64::max);
    let mut out: Vec<Vec<f64>> = Vec::new();
    for mut v in vs {
        for _ in 0..2 {
            for q in &out {
                let t: f64 = v.iter().zip(q).map(|(a, b)| a * b).sum();
                v.iter_mut().zip(q).for_each(|(a, b)| *a -= t * b);
            }
        }
        let l = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if l > 1e-9 * scale {
            out.push(v.into_iter().map(|x| x / l).collect());
        }
    }
    out
}

/// The least dual ratio below `level` over twists `w = B u` (B = `basis`) with `c·w = 1`, the
/// contacts in `rest` left out (they are at rest); `None` when no such twist is below `level`.
fn restricted_dual(
    sc: &Scaled,
    sigma: f64,
    c: &[f64; 6],
    basis: &[Vec<f64>],
    rest: &[usize],
    level: f64,
    enough: f64,
) -> Option<f64> {
    let r = basis.len();
    if r == 0 {
        return None;
    }
    let cb: Vec<f64> = basis
        .iter()
        .map(|b| b.iter().zip(c).map(|(x, y)| x * y).sum())
        .collect();
    let cc: f64 = cb.iter().map(|v| v * v).sum();
    if cc < 1e-24 {
        return None;
    }
    let twist = |u: &[f64]| -> Vec<f64> {
        (0..6)
            .map(|row| basis.iter().zip(u).map(|(b, x)| b[row] * x).sum())
            .collect()
    };
    let w0 = twist(&cb.iter().map(|v| v / cc).collect::<Vec<_>>());
    let unit: Vec<f64> = cb.iter().map(|v| v / cc.sqrt()).collect();
    let z: Vec<Vec<f64>> = complement(&unit).iter().map(|u| twist(u)).collect();
    // y_i = a + b × p̃_i and y_τ = b · n_i, for w = (a, b)
    let raw = |w: &[f64], p: &[f64; 3], n: &[f64; 3]| -> [f64; 4] {
        let (a, b) = ([w[0], w[1], w[2]], [w[3], w[4], w[5]]);
        let v = crate::rotation::cross(b, *p);
        [
            a[0] + v[0],
            a[1] + v[1],
            a[2] + v[2],
            b[0] * n[0] + b[1] * n[1] + b[2] * n[2],
        ]
    };
    let moving: Vec<usize> = (0..sc.n.len()).filter(|i| !rest.contains(i)).collect();
    let (k, m) = (moving.len(), z.len());
    let (mut r0, mut ra) = (vec![0.0; 4 * k], vec![0.0; 4 * k * m]);
    for (a, &i) in moving.iter().enumerate() {
        let v0 = raw(&w0, &sc.p[i], &sc.n[i]);
        r0[4 * a..4 * a + 4].copy_from_slice(&v0);
        for (col, za) in z.iter().enumerate() {
            let v = raw(za, &sc.p[i], &sc.n[i]);
            for row in 0..4 {
                ra[(4 * a + row) * m + col] = v[row];
            }
        }
    }
    let normals: Vec<[f64; 3]> = moving.iter().map(|&i| sc.n[i]).collect();
    let cones = AffineCones::new(&normals, sc.torsion.unwrap_or(0.0), &r0, &ra, m);
    let origin = vec![0.0; m];
    let start = (0..k).try_fold(0.0f64, |acc, i| {
        let (s, q) = cones.at(i, &origin);
        let nq = q.iter().map(|v| v * v).sum::<f64>().sqrt();
        (s > 0.0).then(|| acc.max(nq / s))
    });
    // a twist with ratio below `bound` has ‖w‖ ≤ ‖G̃ᵀw‖/σ ≤ max(1, 1/γ̃) √(1 + bound²) / σ
    let gi = sc.torsion.map_or(1.0, |g| (1.0 / g).max(1.0));
    let mut bound = if level.is_finite() {
        level
    } else {
        start.unwrap_or(1e4).max(1e-3)
    };
    loop {
        let settings = Settings {
            radius: gi * (1.0 + bound * bound).sqrt() / sigma,
            rel: 1e-13,
            level,
            enough,
        };
        match cones.least_ratio(0.0, settings) {
            Some((h, _)) if h <= bound => return Some(h),
            _ if level.is_finite() || bound >= 1e12 => return None,
            _ => bound *= 1e4,
        }
    }
}

#[cfg(test)]
mod tests;

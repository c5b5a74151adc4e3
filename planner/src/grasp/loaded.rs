//! Loaded grasps: the contact forces that carry a load on the object with the largest least
//! friction margin, at a given squeeze.
//!
//! With the load's wrench `(F, M)` (force, and moment about the frame's origin) on the object,
//! the contact forces balance it, `G f = −(F, M)` (seed eq. 17), and the squeeze `S` fixes their
//! total normal force. Among those, [`loaded_squeeze`] finds the distribution whose least cone
//! margin is largest — the margin problem of `grasp/conic.rs` with the load on its right-hand
//! side, solved as one second-order cone program in the scale-free form:
//!
//! ```text
//! t* = max t   subject to   G̃ f̃ = −(F, (M − o × F)/L) / S,   Σ f̃_n,i = 1,   f̃_n,i ≥ 0,
//!                           ‖(ã_i, b̃_i, s̃_i)‖ ≤ μ f̃_n,i − t
//! ```
//!
//! (`o` the contacts' centroid, `L` their radius, `f = S f̃`). The least margin in force units is
//! `S t*`. This is not the unloaded squeeze plus a share of the load: the optimum leans every
//! finger against the load wherever its cone has room, and without a load it is the unloaded
//! largest-margin squeeze ([`super::squeeze`]).
//!
//! **The least squeeze** that carries the load at μ ([`least_squeeze`]): the scaled load `λ (F, M)`
//! is carried at squeeze 1 for `λ` up to the optimum of `max λ` subject to `G̃ f̃ = −λ w̃`,
//! `Σ f̃_n = 1` and the closed cones at μ — one more cone program; the least squeeze is `1/λ*`.
//!
//! **The least friction** that carries the load at a squeeze ([`least_friction_loaded`]): the
//! optimal margin `t*(μ)` rises with μ (the cones grow), so its root is found by regula falsi
//! (Illinois) on cone programs, bracketed by doubling from μ = 1. It is the loaded μ* of the
//! planner's `Ψ`; unlike the unloaded μ* it depends on the squeeze, since the load does not
//! scale with it.
//!
//! ```
//! use planner::grasp::{loaded_squeeze, Contact, ContactModel, Wrench};
//! // three fingers on the unit sphere's equator, 120° apart; the weight 0.3 along −z
//! let contacts: Vec<Contact> = (0..3).map(|k| {
//!     let a = k as f64 * 2.0 * std::f64::consts::PI / 3.0;
//!     Contact { p: [a.cos(), a.sin(), 0.0], n: [-a.cos(), -a.sin(), 0.0] }
//! }).collect();
//! let load = Wrench { force: [0.0, 0.0, -0.3], moment: [0.0; 3] };
//! let g = loaded_squeeze(&contacts, ContactModel::Point, 0.5, load, 3.0).unwrap();
//! // by symmetry each finger presses 1 and lifts 0.1: margin 0.5 · 1 − 0.1
//! assert!((g.margin - 0.4).abs() < 1e-7);
//! assert!(g.forces.iter().all(|f| (f.force[2] - 0.1).abs() < 1e-7));
//! ```

use super::conic::{margin_for, maximise_last, Local, MAX_MU};
use super::map::centroid_and_radius;
use super::{prepare, Contact, ContactForce, ContactModel, GraspError};
use clarabel::algebra::CscMatrix;
use clarabel::solver::SupportedConeT;

/// A load on the object: a force and its moment about the origin of the contacts' frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wrench {
    /// Force.
    pub force: [f64; 3],
    /// Moment about the origin.
    pub moment: [f64; 3],
}

/// The contact forces of [`loaded_squeeze`].
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedGrasp {
    /// The friction coefficient they were computed for.
    pub mu: f64,
    /// Per contact: its force (normal components summing to the squeeze), torsion and margin
    /// `μ f_n − ‖(f_t, τ/γ)‖` in force units.
    pub forces: Vec<ContactForce>,
    /// The least margin (negative: some contact is outside its cone — the load needs more
    /// squeeze or friction).
    pub margin: f64,
    /// `‖G f + (F, M)‖` relative to the squeeze, in the scale-free frame (rounding level).
    pub residual: f64,
}

impl LoadedGrasp {
    /// Whether every contact is strictly inside its cone.
    pub fn holds(&self) -> bool {
        self.forces.iter().all(|f| f.margin > 0.0)
    }
}

/// The right-hand side `−(F, (M − o × F)/L) / S` of the scale-free balance.
fn scaled_load(contacts: &[Contact], load: Wrench, squeeze: f64, length: f64) -> [f64; 6] {
    let (o, _) = centroid_and_radius(contacts);
    let of = crate::rotation::cross(o, load.force);
    let mut rhs = [0.0; 6];
    for r in 0..3 {
        rhs[r] = -load.force[r] / squeeze;
        rhs[3 + r] = -(load.moment[r] - of[r]) / (length * squeeze);
    }
    rhs
}

fn check_load(load: Wrench, squeeze: Option<f64>) -> Result<(), GraspError> {
    let finite = load.force.iter().chain(&load.moment).all(|v| v.is_finite());
    if !finite {
        return Err(GraspError::Load("the load is not finite".into()));
    }
    match squeeze {
        Some(s) if !(s > 0.0 && s.is_finite()) => Err(GraspError::Load(format!(
            "the squeeze must be positive and finite, got {s}"
        ))),
        _ => Ok(()),
    }
}

/// The contact forces with total normal force `squeeze` that carry `load` with the largest
/// least cone margin at `mu` (module docs). Contacts and load in one frame; the forces come
/// back in it.
pub fn loaded_squeeze(
    contacts: &[Contact],
    model: ContactModel,
    mu: f64,
    load: Wrench,
    squeeze: f64,
) -> Result<LoadedGrasp, GraspError> {
    check_load(load, Some(squeeze))?;
    let sc = prepare(contacts, model)?;
    let (rank, _) = sc.rank();
    if rank < 6 {
        return Err(GraspError::RankDeficient(rank));
    }
    let local = Local::new(&sc);
    let rhs = scaled_load(contacts, load, squeeze, sc.length);
    let m =
        margin_for(&local, mu, &vec![1.0; local.k()], Some(&rhs)).ok_or(GraspError::Unresolved)?;
    let g = nalgebra::DVector::from_column_slice(&m.f);
    let residual = (&local.g * g - nalgebra::DVector::from_column_slice(&rhs)).norm();
    let forces: Vec<ContactForce> = (0..contacts.len())
        .map(|i| {
            let (force, torsion) = local.force(&m.f, i);
            let (n, q) = local.parts(&m.f, i);
            ContactForce {
                force: force.map(|v| v * squeeze),
                torsion: torsion * squeeze,
                margin: (mu * n - q) * squeeze,
            }
        })
        .collect();
    let margin = forces
        .iter()
        .map(|f| f.margin)
        .fold(f64::INFINITY, f64::min);
    Ok(LoadedGrasp {
        mu,
        forces,
        margin,
        residual,
    })
}

/// The least squeeze (total normal force) with which the contacts carry `load` inside the
/// closed cones at `mu` (module docs); `None` when no squeeze does (the load pulls the object
/// out of the grasp, or the grasp is not force closure at `mu` and the load needs the missing
/// direction). Zero for no load.
pub fn least_squeeze(
    contacts: &[Contact],
    model: ContactModel,
    mu: f64,
    load: Wrench,
) -> Result<Option<f64>, GraspError> {
    check_load(load, None)?;
    if load.force.iter().chain(&load.moment).all(|v| *v == 0.0) {
        return Ok(Some(0.0));
    }
    let sc = prepare(contacts, model)?;
    let local = Local::new(&sc);
    let w = scaled_load(contacts, load, 1.0, sc.length);
    Ok(largest_load(&local, mu, &w).and_then(|l| (l > 0.0).then(|| 1.0 / l)))
}

/// The largest scale of a load [`least_squeeze`] tries: a load carried at this scale with unit
/// squeeze is carried by any squeeze above `1e-9` of it.
pub const LARGEST_LOAD: f64 = 1e9;

/// `max λ` subject to `G̃ f + λ w = 0`, `Σ f_n = 1`, `f_n ≥ 0` and the closed cones at `mu`
/// (`w` the negated scaled load, as [`scaled_load`] gives it at squeeze 1), and `λ ≤`
/// [`LARGEST_LOAD`] (a load carried at every scale, such as one pressing the object into the
/// contacts, stops there); `None` where the solver fails.
fn largest_load(local: &Local, mu: f64, w: &[f64; 6]) -> Option<f64> {
    let (wd, k) = (local.w, local.k());
    let nx = wd * k + 1;
    let cone_row = |i: usize| 7 + k + wd * i;
    let mut trip = (Vec::new(), Vec::new(), Vec::new());
    let mut push = |r: usize, c: usize, v: f64| {
        if v != 0.0 {
            trip.0.push(r);
            trip.1.push(c);
            trip.2.push(v);
        }
    };
    for i in 0..k {
        for j in 0..wd {
            let c = wd * i + j;
            (0..6).for_each(|r| push(r, c, local.g[(r, c)]));
            if j == 0 {
                push(6, c, 1.0);
                push(7 + i, c, -1.0);
                push(cone_row(i), c, -mu);
            } else {
                let scale = if j == 3 {
                    local.soft.map_or(1.0, |t| t.cone)
                } else {
                    1.0
                };
                push(cone_row(i) + j, c, -scale);
            }
        }
    }
    // λ's column: G̃ f − λ w = 0 with w = rhs at squeeze 1 (the negated load)
    (0..6).for_each(|r| push(r, nx - 1, -w[r]));
    // λ ≤ LARGEST_LOAD, the last nonnegative row
    push(7 + k + wd * k, nx - 1, 1.0);
    let m = 8 + k + wd * k;
    let a = CscMatrix::new_from_triplets(m, nx, trip.0, trip.1, trip.2);
    let mut b = vec![0.0; m];
    b[6] = 1.0;
    b[m - 1] = LARGEST_LOAD;
    let mut cones = vec![
        SupportedConeT::ZeroConeT(7),
        SupportedConeT::NonnegativeConeT(k),
    ];
    cones.extend((0..k).map(|_| SupportedConeT::SecondOrderConeT(wd)));
    cones.push(SupportedConeT::NonnegativeConeT(1));
    let (x, _) = maximise_last(&a, &b, &cones, Some(1e-12))?;
    Some(x[nx - 1])
}

/// The least μ (to a relative `1e-9`) at which the contacts carry `load` with total normal
/// force `squeeze` inside the closed cones (module docs); `∞` when none up to `1e6` does.
/// Zero where the load is carried without friction.
pub fn least_friction_loaded(
    contacts: &[Contact],
    model: ContactModel,
    load: Wrench,
    squeeze: f64,
) -> Result<f64, GraspError> {
    let search = FrictionSearch::default();
    least_friction_loaded_above(contacts, model, load, squeeze, search)
}

/// Where [`least_friction_loaded_above`] starts its search.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrictionSearch {
    /// The answer is `max(floor, μ*)`: one cone program where the load is already carried at
    /// `floor` (the optimal margin `t*(μ)` does not decrease with μ, so `t*(floor) ≥ 0` means
    /// `μ* ≤ floor`). Zero: `μ*` itself.
    pub floor: f64,
    /// A guess of `μ*` (say, the previous sample's): Newton steps from it on `t*(μ)` (its slope
    /// from the cone program's multipliers) and a probe either side, or where those do not
    /// bracket the root, a bracket grown outwards from it (relative steps `1e-6`, ×16) —
    /// instead of doubling from μ = 1: a good guess costs four cone programs instead of
    /// fourteen. The answer is the same root to the same relative `1e-9`; its last bits depend
    /// on the guess.
    pub guess: Option<f64>,
}

/// `max(search.floor, μ*)` with `μ*` the [`least_friction_loaded`], searched from
/// `search.guess` where there is one ([`FrictionSearch`]). The planner's `Ψ` needs no more than
/// this: the larger of the closure's μ* and the loaded one, the previous sample's loaded μ* as
/// the guess.
///
/// ```
/// use planner::grasp::{least_friction_loaded, least_friction_loaded_above, Contact, ContactModel, FrictionSearch, Wrench};
/// let contacts: Vec<Contact> = (0..3).map(|k| {
///     let a = k as f64 * 2.0 * std::f64::consts::PI / 3.0;
///     Contact { p: [a.cos(), a.sin(), 0.0], n: [-a.cos(), -a.sin(), 0.0] }
/// }).collect();
/// let load = Wrench { force: [0.0, 0.0, -0.3], moment: [0.0; 3] };
/// let m = least_friction_loaded(&contacts, ContactModel::Point, load, 3.0).unwrap();
/// assert!((m - 0.1).abs() < 1e-7); // each finger lifts 0.1 and presses 1
/// let above = |floor, guess| {
///     let search = FrictionSearch { floor, guess };
///     least_friction_loaded_above(&contacts, ContactModel::Point, load, 3.0, search).unwrap()
/// };
/// assert_eq!(above(0.5, None), 0.5);
/// // the same root to a relative 1e-9, from other brackets
/// assert!((above(0.01, None) - m).abs() <= 1e-9 * m);
/// assert!((above(0.0, Some(0.12)) - m).abs() <= 1e-9 * m);
/// ```
pub fn least_friction_loaded_above(
    contacts: &[Contact],
    model: ContactModel,
    load: Wrench,
    squeeze: f64,
    search: FrictionSearch,
) -> Result<f64, GraspError> {
    check_load(load, Some(squeeze))?;
    let floor = search.floor;
    if floor.is_nan() || floor < 0.0 {
        return Err(GraspError::Load(format!(
            "the friction search's floor must be at least 0, got {floor}"
        )));
    }
    let sc = prepare(contacts, model)?;
    let local = Local::new(&sc);
    let rhs = scaled_load(contacts, load, squeeze, sc.length);
    let ones = vec![1.0; local.k()];
    let probe = |mu: f64| -> Result<(f64, f64), GraspError> {
        margin_for(&local, mu, &ones, Some(&rhs))
            .map(|m| (m.t, m.slope))
            .ok_or(GraspError::Unresolved)
    };
    let t = |mu: f64| probe(mu).map(|(t, _)| t);
    if floor >= MAX_MU {
        return Ok(floor);
    }
    // Newton from the guess, or from the floor where there is none or it lies below (its
    // first probe then tells whether the floor carries the load)
    let guess = search.guess.filter(|g| *g > floor && *g < MAX_MU);
    let bracket = match newton_bracket(&probe, &t, floor, guess.unwrap_or(floor))? {
        Some(b) => b,
        None => match guess {
            Some(g) => bracket_around(&t, floor, g)?,
            None => bracket_by_doubling(&t, floor)?,
        },
    };
    match bracket {
        Bracket::Carried => Ok(floor),
        Bracket::Between(lo, hi) => illinois(&t, lo, hi),
        Bracket::Beyond => Ok(f64::INFINITY),
    }
}

/// A point of `t*(μ)`: `(μ, t*)`.
type Sample = (f64, f64);

/// Where the root of `t*(μ)` lies above a floor.
enum Bracket {
    /// At or below the floor: the load is carried there.
    Carried,
    /// Between two samples, `t*(lo) < 0 ≤ t*(hi)`.
    Between(Sample, Sample),
    /// Past [`MAX_MU`].
    Beyond,
}

/// The root's bracket, `t*(floor)` first, then doubling from μ = 1 (or twice the floor).
fn bracket_by_doubling(
    t: &dyn Fn(f64) -> Result<f64, GraspError>,
    floor: f64,
) -> Result<Bracket, GraspError> {
    let mut lo = (floor, t(floor)?);
    if lo.1 >= 0.0 {
        return Ok(Bracket::Carried);
    }
    let start = if floor < 1.0 { 1.0 } else { 2.0 * floor };
    let mut hi = (start, t(start)?);
    while hi.1 < 0.0 {
        if hi.0 >= MAX_MU {
            return Ok(Bracket::Beyond);
        }
        lo = hi;
        let mu = 2.0 * hi.0;
        hi = (mu, t(mu)?);
    }
    Ok(Bracket::Between(lo, hi))
}

/// The most Newton steps [`newton_bracket`] takes.
const NEWTON_STEPS: usize = 8;

/// The root's bracket by Newton steps from `guess` (at least `floor`; [`Bracket::Carried`] where
/// it is the floor and the floor carries the load) on `t*(μ)` with its slope (the envelope
/// theorem's, [`super::conic::Margin::slope`]; near the root `t*` is piecewise linear, the root
/// a kink, so a step from either side lands on it) until a step is below a relative `10⁻¹⁰`
/// (at most [`NEWTON_STEPS`]), then one probe a relative `4·10⁻¹⁰` either side: where those two
/// straddle the root, a bracket already within the search's relative `10⁻⁹` — three or four
/// cone programs from a close guess; `None` (the caller grows a bracket instead) where a slope
/// is not positive or the probes do not straddle the root.
fn newton_bracket(
    probe: &dyn Fn(f64) -> Result<(f64, f64), GraspError>,
    t: &dyn Fn(f64) -> Result<f64, GraspError>,
    floor: f64,
    guess: f64,
) -> Result<Option<Bracket>, GraspError> {
    let mut mu = guess;
    for _ in 0..NEWTON_STEPS {
        let (value, slope) = probe(mu)?;
        if mu == floor && value >= 0.0 {
            return Ok(Some(Bracket::Carried));
        }
        if !(slope > 0.0 && value.is_finite()) {
            return Ok(None);
        }
        let step = value / slope;
        mu -= step;
        if !(mu > floor && mu < MAX_MU) {
            return Ok(None);
        }
        if step.abs() < 1e-10 * mu {
            break;
        }
    }
    let (lo, hi) = (mu * (1.0 - 4e-10), mu * (1.0 + 4e-10));
    if lo <= floor {
        return Ok(None);
    }
    let (at_lo, at_hi) = (t(lo)?, t(hi)?);
    Ok((at_lo < 0.0 && at_hi >= 0.0).then_some(Bracket::Between((lo, at_lo), (hi, at_hi))))
}

/// The root's bracket grown outwards from `guess` (above `floor`) in relative steps of `1e-6`
/// multiplied by 16; `t*(floor)` only where the steps down reach it.
fn bracket_around(
    t: &dyn Fn(f64) -> Result<f64, GraspError>,
    floor: f64,
    guess: f64,
) -> Result<Bracket, GraspError> {
    let at = (guess, t(guess)?);
    let mut step = 1e-6 * guess;
    if at.1 >= 0.0 {
        let mut hi = at;
        loop {
            let mu = hi.0 - step;
            if mu <= floor {
                let lo = (floor, t(floor)?);
                return Ok(if lo.1 >= 0.0 {
                    Bracket::Carried
                } else {
                    Bracket::Between(lo, hi)
                });
            }
            let s = (mu, t(mu)?);
            if s.1 < 0.0 {
                return Ok(Bracket::Between(s, hi));
            }
            hi = s;
            step *= 16.0;
        }
    }
    let mut lo = at;
    loop {
        let mu = lo.0 + step;
        if mu >= MAX_MU {
            return Ok(Bracket::Beyond);
        }
        let s = (mu, t(mu)?);
        if s.1 >= 0.0 {
            return Ok(Bracket::Between(lo, s));
        }
        lo = s;
        step *= 16.0;
    }
}

/// The root of `t*(μ)` in the bracket `(lo, hi)` to a relative `1e-9`, by regula falsi with
/// the Illinois modification (halve the retained end's value when the same end is kept
/// twice): the `hi` end, where the load is carried.
fn illinois(
    t: &dyn Fn(f64) -> Result<f64, GraspError>,
    mut lo: Sample,
    mut hi: Sample,
) -> Result<f64, GraspError> {
    let mut side = 0i8;
    for _ in 0..100 {
        if hi.0 - lo.0 <= 1e-9 * hi.0 {
            break;
        }
        let mu = (lo.0 * hi.1 - hi.0 * lo.1) / (hi.1 - lo.1);
        let mu = if mu > lo.0 && mu < hi.0 {
            mu
        } else {
            0.5 * (lo.0 + hi.0)
        };
        let tm = t(mu)?;
        if tm >= 0.0 {
            hi = (mu, tm);
            if side == 1 {
                lo.1 *= 0.5;
            }
            side = 1;
        } else {
            lo = (mu, tm);
            if side == -1 {
                hi.1 *= 0.5;
            }
            side = -1;
        }
    }
    Ok(hi.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_margins_slope_is_its_derivative_in_mu() {
        // the envelope theorem's dt*/dμ against one-sided differences of t*(μ), on four
        // contacts of an ellipsoid carrying a tilted weight: below, at and above the least μ
        let contacts: Vec<Contact> = [(0.3, 0.2), (1.9, -0.3), (3.4, 0.25), (4.9, -0.1)]
            .iter()
            .map(|&(az, el): &(f64, f64)| {
                let p = [el.cos() * az.cos(), el.cos() * az.sin(), 1.4 * el.sin()];
                let n = [-p[0], -p[1], -p[2] / (1.4 * 1.4)];
                let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
                Contact {
                    p,
                    n: n.map(|v| v / l),
                }
            })
            .collect();
        let load = Wrench {
            force: [0.3, -0.2, -1.5],
            moment: [0.0; 3],
        };
        let sc = prepare(&contacts, ContactModel::Point).unwrap();
        let local = Local::new(&sc);
        let rhs = scaled_load(&contacts, load, 6.0, sc.length);
        let ones = vec![1.0; local.k()];
        let at = |mu: f64| margin_for(&local, mu, &ones, Some(&rhs)).unwrap();
        let root = least_friction_loaded(&contacts, ContactModel::Point, load, 6.0).unwrap();
        for mu in [0.8 * root, root, 1.3 * root] {
            let h = 1e-5 * mu;
            let (left, right) = ((at(mu).t - at(mu - h).t) / h, (at(mu + h).t - at(mu).t) / h);
            let slope = at(mu).slope;
            let (lo, hi) = (left.min(right), left.max(right));
            if hi - lo < 1e-4 * hi {
                // smooth here: the derivative
                assert!(
                    (slope - 0.5 * (lo + hi)).abs() < 1e-5 * hi,
                    "at {mu}: {slope} against {lo}…{hi}"
                );
            } else {
                // a kink (the root is one: the active cones change there): between the
                // one-sided slopes
                assert!(
                    slope > lo * (1.0 - 1e-4) && slope < hi * (1.0 + 1e-4),
                    "at {mu}: {slope} against {lo}…{hi}"
                );
            }
            assert!(slope > 0.0, "{slope}");
        }
    }
}

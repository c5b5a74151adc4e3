//! The search for μ* on the margin problem (see `conic.rs`'s module docs, "The search"): a
//! bracketing root search on `t(μ)` with weights 1, then Dinkelbach rounds near the root.

use super::conic::{margin, Local, Margin, GAP, MAX_MU};
use super::GraspError;

/// Rounds of the root search (one cone program each); it converges in a handful.
const MAX_ROUNDS: usize = 60;

/// Dinkelbach rounds at most, after the root search.
const MAX_UNRESOLVED: usize = 3;

/// A probe of the margin problem with weights 1: where, and the margin `t(μ)` found there.
#[derive(Clone, Copy)]
struct Probe {
    mu: f64,
    t: f64,
}

/// The probes that bracket the root of `t(μ)` (weights 1), the next μ chosen by the Illinois
/// variant of regula falsi once both sides are known and by the secant through the last two
/// probes above μ* before then. Only where to probe comes from here; what is certified comes
/// from each probe's force and twist.
#[derive(Default)]
struct Bracket {
    /// The last probe with closure certified (`t > 0`), and the one before it.
    right: Option<Probe>,
    right_before: Option<Probe>,
    /// The last probe without (`t < 0`).
    left: Option<Probe>,
    /// Which side the last two updates kept (Illinois: the kept end's `t` is halved).
    kept: i8,
}

impl Bracket {
    fn above(&mut self, p: Probe) {
        if self.kept < 0 {
            if let Some(l) = self.left.as_mut() {
                l.t *= 0.5;
            }
        }
        self.kept = -1;
        self.right_before = self.right.replace(p);
    }

    fn below(&mut self, p: Probe) {
        if self.kept > 0 {
            if let Some(r) = self.right.as_mut() {
                r.t *= 0.5;
            }
        }
        self.kept = 1;
        self.left = Some(p);
    }

    /// The next μ strictly inside `(base, hi)`: regula falsi (Illinois) between the two sides,
    /// the secant through two points above μ* (it stays above μ* where `t` is convex), or, where
    /// neither lands inside, the geometric midpoint.
    fn next(&self, base: f64, hi: f64) -> f64 {
        let proposal = match (self.left, self.right, self.right_before) {
            (Some(a), Some(b), _) if a.t < 0.0 && b.t > 0.0 => {
                Some((a.mu * b.t - b.mu * a.t) / (b.t - a.t))
            }
            (None, Some(b), Some(c)) if b.t > 0.0 && c.t > b.t && c.mu > b.mu => {
                Some(b.mu - b.t * (c.mu - b.mu) / (c.t - b.t))
            }
            _ => None,
        };
        let lower = self.left.map_or(base, |a| a.mu.max(base));
        let inside = |x: f64| x > lower && x < hi && x > base;
        match proposal {
            // a proposal at the certified upper end would repeat the force already held
            Some(x) if inside(x) => x.min(hi * (1.0 - 0.1 * GAP)),
            _ if lower > 0.0 && lower < hi => (lower * hi).sqrt(),
            _ => 0.25 * hi,
        }
    }
}

/// The margin at which the root search hands over to Dinkelbach rounds (`t` is relative to the
/// total normal force, solved to 1e-13): near the root, where the unweighted optimum may unload
/// a finger.
const T_RESOLVED: f64 = 1e-11;

/// μ* as certified bounds `(lower, upper)` and a force attaining the upper one (see the module
/// docs), or why there is none: a μ with force closure first, then a bracketing root search on
/// `t(μ)` (weights 1) whose every probe may lower the upper bound (its force) and raise the
/// lower (its twist), until a probe reaches the solver's resolution (`|t| <` [`T_RESOLVED`]);
/// there the twist bound is tight, and Dinkelbach rounds from the best force close the upper
/// one (near μ* the unweighted optimum may unload a finger, whose ratio then says nothing).
pub(crate) fn least_friction(local: &Local) -> Result<(f64, f64, Vec<f64>), GraspError> {
    let ones = vec![1.0; local.k()];
    let (mut lo, first, mut bracket) = first_closure(local)?;
    let mut hi = local.ratio(&first.f);
    let mut best = first.f;
    let mut floor = lo;
    for _ in 0..MAX_ROUNDS {
        let base = lo.max(floor);
        if hi <= base * (1.0 + GAP) || hi <= 1e-12 {
            return Ok((lo.min(hi), hi, best));
        }
        let mid = bracket.next(base, hi);
        let Some(m) = margin(local, mid, &ones) else {
            break;
        };
        let r = local.ratio(&m.f);
        let l = local.lower(&m.twist).min(hi);
        if r < hi {
            (hi, best) = (r, m.f);
        }
        if m.t > 0.0 {
            bracket.above(Probe { mu: mid, t: m.t });
        } else {
            bracket.below(Probe { mu: mid, t: m.t });
            if l <= lo {
                // no force at `mid` and no twist that says so: probe above it from now on
                floor = floor.max(mid);
            }
        }
        lo = lo.max(l);
        if m.t.abs() < T_RESOLVED {
            break;
        }
    }
    dinkelbach(local, lo, hi, best)
}

/// Dinkelbach–CFS rounds: re-solve at the current ratio with the current loads as weights,
/// which lowers the upper bound superlinearly near μ*; while the gap to `lo` is open and a
/// round closes a good part of it.
fn dinkelbach(
    local: &Local,
    mut lo: f64,
    mut hi: f64,
    mut best: Vec<f64>,
) -> Result<(f64, f64, Vec<f64>), GraspError> {
    let k = local.k();
    for _ in 0..MAX_UNRESOLVED {
        if hi <= lo * (1.0 + GAP) {
            break;
        }
        let top = (0..k).map(|i| local.parts(&best, i).0).fold(0.0, f64::max);
        let d: Vec<f64> = (0..k)
            .map(|i| local.parts(&best, i).0.max(1e-3 * top))
            .collect();
        let Some(m) = margin(local, hi, &d) else {
            break;
        };
        lo = lo.max(local.lower(&m.twist).min(hi));
        let r = local.ratio(&m.f);
        let (was, gap) = (hi, hi - lo);
        if r < hi {
            (hi, best) = (r, m.f);
        }
        let closed_half = r < was - 0.5 * gap; // false for a NaN ratio too
        if !closed_half {
            break; // the solver's resolution
        }
    }
    Ok((lo.min(hi), hi, best))
}

/// The first μ (from 1, tenfold) at which the margin problem certifies force closure, the
/// lower bound the failures on the way certified, and the probes made.
fn first_closure(local: &Local) -> Result<(f64, Margin, Bracket), GraspError> {
    let ones = vec![1.0; local.k()];
    let (mut lo, mut mu, mut solved) = (0.0f64, 1.0f64, false);
    let mut bracket = Bracket::default();
    loop {
        if let Some(m) = margin(local, mu, &ones) {
            solved = true;
            if local.ratio(&m.f) < mu {
                bracket.above(Probe {
                    mu,
                    t: m.t.max(f64::MIN_POSITIVE),
                });
                return Ok((lo, m, bracket));
            }
            bracket.below(Probe {
                mu,
                t: m.t.min(-f64::MIN_POSITIVE),
            });
            lo = lo.max(local.lower(&m.twist));
        }
        if lo > MAX_MU {
            // a twist certifies that no friction up to MAX_MU gives closure
            return Err(GraspError::NoSqueeze);
        }
        if mu >= MAX_MU {
            return Err(if solved {
                GraspError::NoSqueeze
            } else {
                GraspError::Unresolved
            });
        }
        mu = (mu * 10.0).max(2.0 * lo).min(MAX_MU);
    }
}

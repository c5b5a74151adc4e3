//! The gait: generator flows of the extended system as real flows on the strata — lift, flow,
//! place for a higher stratum's field (seed eqs. 10–13), consecutive flows on one stratum
//! sharing one lift, and, at bracket degree 1, merged into one flow with all inputs at once.

use super::{Role, StratSegment, StratifiedPlanner, MIN_LIFTED_FLOW};
use crate::plan::Segment;

impl StratifiedPlanner<'_> {
    /// The gait for the generator flows `gens` (one-hot over the generators).
    ///
    /// At bracket degree 1 no brackets are needed and the real inputs *are* the fictitious
    /// ones (seed §5): consecutive flows on one stratum are then merged into one flow with all
    /// their inputs at once (`u = h / max|h|` for `max|h|`), so the object follows the straight
    /// chart line to the waypoint instead of one axis at a time. The two differ at second order
    /// only, which the planner's correction passes remove; at degree ≥ 2 the order of the flows
    /// is what realises the brackets, and they stay one-hot.
    pub fn gait(&self, gens: &[Segment]) -> Vec<StratSegment> {
        let segs = self.one_hot_gait(gens);
        if self.degree() == 1 {
            merge_flows(segs)
        } else {
            segs
        }
    }

    /// Split a gait into visits: a lifted stratum's lift, flows and place, or one bottom flow.
    pub(super) fn visits(&self, segs: &[StratSegment]) -> Vec<Visit> {
        let mut out: Vec<Visit> = Vec::new();
        for (i, s) in segs.iter().enumerate() {
            let extend = s.stratum != self.layout.bottom
                && s.role != Role::Lift
                && out
                    .last()
                    .is_some_and(|v| v.stratum == s.stratum && v.end == i);
            match out.last_mut() {
                Some(v) if extend => v.end = i + 1,
                _ => out.push(Visit {
                    stratum: s.stratum,
                    start: i,
                    end: i + 1,
                }),
            }
        }
        out
    }

    fn one_hot_gait(&self, gens: &[Segment]) -> Vec<StratSegment> {
        let l = self.layout;
        let mut out = Vec::new();
        let mut lifted: Option<usize> = None;
        let one = |k: usize, i: usize, v: f64, t: f64, role| {
            let mut u = vec![0.0; l.strata[k].fields.len()];
            u[i] = v;
            StratSegment {
                stratum: k,
                u,
                duration: t,
                role,
            }
        };
        let place = |k: usize, out: &mut Vec<StratSegment>| {
            for &li in l.strata[k].lifts.iter().rev() {
                out.push(one(k, li, -1.0, self.config.lift, Role::Place));
            }
        };
        for g in gens {
            let Some(j) = g.u.iter().position(|&v| v != 0.0) else {
                continue;
            };
            let (k, f, _) = l.generators[j];
            // a flow this short is rounding noise: not worth a lift (and its error is far
            // below any goal tolerance)
            if g.duration == 0.0 || (k != l.bottom && g.duration < MIN_LIFTED_FLOW) {
                continue;
            }
            if lifted.is_some_and(|s| s != k) {
                place(lifted.take().expect("some"), &mut out);
            }
            if k != l.bottom && lifted.is_none() {
                for &li in &l.strata[k].lifts {
                    out.push(one(k, li, 1.0, self.config.lift, Role::Lift));
                }
                lifted = Some(k);
            }
            out.push(one(k, f, g.u[j], g.duration, Role::Flow));
        }
        if let Some(k) = lifted {
            place(k, &mut out);
        }
        out
    }
}

/// One visit of a higher stratum (or a run of bottom flows): `segs[start..end]`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Visit {
    /// The stratum visited.
    pub stratum: usize,
    /// Its first segment.
    pub start: usize,
    /// One past its last segment.
    pub end: usize,
}

/// Merge runs of consecutive flows on one stratum into one simultaneous flow (see
/// [`StratifiedPlanner::gait`]): the flow of `Σ h_i X_i` for time 1, written with inputs at most
/// 1 in magnitude, `u = h / max|h|` for `max|h|`.
fn merge_flows(segs: Vec<StratSegment>) -> Vec<StratSegment> {
    let mut out: Vec<StratSegment> = Vec::with_capacity(segs.len());
    let mut run: Option<(usize, Vec<f64>)> = None;
    let flush = |run: &mut Option<(usize, Vec<f64>)>, out: &mut Vec<StratSegment>| {
        if let Some((stratum, h)) = run.take() {
            let t = h.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if t > 0.0 {
                out.push(StratSegment {
                    stratum,
                    u: h.iter().map(|v| v / t).collect(),
                    duration: t,
                    role: Role::Flow,
                });
            }
        }
    };
    for s in segs {
        if s.role != Role::Flow {
            flush(&mut run, &mut out);
            out.push(s);
            continue;
        }
        if run.as_ref().is_some_and(|(k, _)| *k != s.stratum) {
            flush(&mut run, &mut out);
        }
        let (_, h) = run.get_or_insert_with(|| (s.stratum, vec![0.0; s.u.len()]));
        for (a, b) in h.iter_mut().zip(&s.u) {
            *a += b * s.duration;
        }
    }
    flush(&mut run, &mut out);
    out
}

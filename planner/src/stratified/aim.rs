//! Every lifted visit aimed from where the system is (bracket degree 1).
//!
//! One planner step solves, at its start `x`, for every generator's input toward the waypoint
//! `w` at once (the linearisation `A(x) h = w − x`). The visits then run one after the other,
//! and each changes the state the next one starts from: with rolling fingertips the object's
//! own flow moves every contact, a little differently from the linear prediction, so the
//! fingers' flows computed at `x` would leave each finger off its goal by the second-order
//! remainder (1e-4–4e-3 for the egg) — and a correction pass would have to lift every finger
//! again, from the new layout. At degree 1 the inputs of a visit realise no bracket with the
//! others, so each lifted visit is re-solved from the state the visits before it reached: a
//! fresh step `A(y) h = w − y`, of which the visited stratum's generators are taken (the others'
//! share is second order). A finger then lands on its goal up to the flow's own remainder.

use super::{PlanError, StratSegment, StratifiedPlanner};

impl StratifiedPlanner<'_> {
    /// `segs` (a gait from `x` toward `w`, in visit order) with every lifted visit after the
    /// first re-aimed from the state reached before it; unchanged at bracket degree ≥ 2 or with
    /// [`super::StratifiedConfig::aim_visits`] off.
    pub(super) fn aim_visits(
        &self,
        x: &[f64],
        w: &[f64],
        segs: Vec<StratSegment>,
    ) -> Result<Vec<StratSegment>, PlanError> {
        if self.degree() != 1 || !self.config.aim_visits {
            return Ok(segs);
        }
        let mut out = Vec::with_capacity(segs.len());
        let mut y = x.to_vec();
        for v in self.visits(&segs) {
            let mut part = segs[v.start..v.end].to_vec();
            if v.stratum != self.layout.bottom && !out.is_empty() {
                let (gens, _) = self.planner.step(&y, w)?;
                let own: Vec<_> = gens
                    .into_iter()
                    .filter(|g| {
                        g.u.iter()
                            .position(|&c| c != 0.0)
                            .is_some_and(|j| self.layout.generators[j].0 == v.stratum)
                    })
                    .collect();
                part = self.gait(&own);
            }
            y = self.simulate(&y, &part)?.0;
            out.extend(part);
        }
        Ok(out)
    }
}

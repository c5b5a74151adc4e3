//! A gait choice that keeps the grasp stable: the order in which the higher strata are visited.
//!
//! At bracket degree 1 the flows on different strata realise no bracket, so their order is free
//! (it changes the motion at second order only, which the planner's correction passes remove).
//! It is not free for stability: while a finger is lifted the others hold the object, and
//! whether they hold it with their old or their new contacts decides `Ψ`. Every run of
//! consecutive lifted visits (a lift, its flows, its place) is therefore reordered to maximise
//! the least `Ψ` met on the higher strata (after every lift and flow; the states between
//! visits have every contact, and the planner checks them as always): a depth-first search
//! over the orders, children
//! best first (so its first leaf is the greedy order), pruned where a prefix is already no
//! better than the best order found, and stopped after [`MAX_ORDER_SIMULATIONS`] visits.
//! The planner's own order is kept unless another is strictly better.

use super::gait::Visit;
use super::{simulate_strata, PlanError, Role, StratSegment, StratifiedPlanner};

/// The most lifted visits simulated when choosing the order of one run of them (4 fingers:
/// all 24 orders need at most 64).
pub const MAX_ORDER_SIMULATIONS: usize = 64;

/// The search's best order so far.
struct Best {
    order: Vec<usize>,
    psi: f64,
    state: Vec<f64>,
    budget: usize,
}

impl StratifiedPlanner<'_> {
    /// `segs` (a gait from `x`) with every run of lifted visits in the order that keeps the
    /// least `Ψ` largest; unchanged without a `Ψ`, at bracket degree ≥ 2 or with
    /// [`super::StratifiedConfig::order_strata`] off.
    pub(super) fn order_strata(
        &self,
        x: &[f64],
        segs: Vec<StratSegment>,
    ) -> Result<Vec<StratSegment>, PlanError> {
        if self.psi.is_none() || self.degree() != 1 || !self.config.order_strata {
            return Ok(segs);
        }
        let visits = self.visits(&segs);
        let mut out = Vec::with_capacity(segs.len());
        let mut y = x.to_vec();
        let mut i = 0;
        while i < visits.len() {
            let run_end = if visits[i].stratum == self.layout.bottom {
                i + 1
            } else {
                i + visits[i..]
                    .iter()
                    .take_while(|v| v.stratum != self.layout.bottom)
                    .count()
            };
            let run = &visits[i..run_end];
            let order = if run.len() > 1 {
                let (order, end) = self.best_order(&y, &segs, run)?;
                y = end;
                order
            } else {
                y = self.simulate(&y, &segs[run[0].start..run[0].end])?.0;
                vec![0]
            };
            for k in order {
                out.extend_from_slice(&segs[run[k].start..run[k].end]);
            }
            i = run_end;
        }
        Ok(out)
    }

    /// The order of `run` (indices into it) with the largest least `Ψ`, and the state it ends
    /// in.
    fn best_order(
        &self,
        x: &[f64],
        segs: &[StratSegment],
        run: &[Visit],
    ) -> Result<(Vec<usize>, Vec<f64>), PlanError> {
        // the planner's own order is the one to beat
        let mut y = x.to_vec();
        let mut psi = f64::INFINITY;
        for v in run {
            let (z, p) = self.visit(&y, &segs[v.start..v.end])?;
            y = z;
            psi = psi.min(p);
        }
        let mut best = Best {
            order: (0..run.len()).collect(),
            psi,
            state: y,
            budget: MAX_ORDER_SIMULATIONS,
        };
        let mut prefix = Vec::with_capacity(run.len());
        self.search(x, f64::INFINITY, segs, run, &mut prefix, &mut best)?;
        Ok((best.order, best.state))
    }

    /// One visit simulated from `x`: its end state and the least `Ψ` after its lift and flows
    /// (its place returns to the bottom stratum, not judged here).
    fn visit(&self, x: &[f64], segs: &[StratSegment]) -> Result<(Vec<f64>, f64), PlanError> {
        let (mut y, mut psi) = (x.to_vec(), f64::INFINITY);
        for s in segs {
            let judged = s.role != Role::Place;
            let (z, p) = simulate_strata(
                self.strata,
                self.layout,
                &self.params,
                &y,
                std::slice::from_ref(s),
                self.psi.filter(|_| judged),
                self.config.samples,
            )?;
            y = z;
            psi = psi.min(p);
        }
        Ok((y, psi))
    }

    /// Depth-first search below `prefix` (reached in state `x` with least `Ψ` `psi`).
    fn search(
        &self,
        x: &[f64],
        psi: f64,
        segs: &[StratSegment],
        run: &[Visit],
        prefix: &mut Vec<usize>,
        best: &mut Best,
    ) -> Result<(), PlanError> {
        if prefix.len() == run.len() {
            if psi > best.psi {
                best.order.clone_from(prefix);
                best.psi = psi;
                best.state = x.to_vec();
            }
            return Ok(());
        }
        let mut children = Vec::new();
        for k in (0..run.len()).filter(|k| !prefix.contains(k)) {
            if best.budget == 0 {
                break;
            }
            best.budget -= 1;
            let (y, p) = self.visit(x, &segs[run[k].start..run[k].end])?;
            children.push((k, y, psi.min(p)));
        }
        // best first; a stable sort keeps the planner's order among equals
        children.sort_by(|a, b| b.2.total_cmp(&a.2));
        for (k, y, p) in children {
            if p <= best.psi {
                break;
            }
            prefix.push(k);
            self.search(&y, p, segs, run, prefix, best)?;
            prefix.pop();
        }
        Ok(())
    }
}

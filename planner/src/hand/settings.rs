//! [`PlanSettings`]: how a hand's task is planned — the friction coefficient and its safety
//! factor, whether every segment end is traced, and the stratified planner's settings — as an
//! explicit argument (faer's explicit settings), defaulting to the spec's.

use super::model::HandModel;
use crate::plan::PlannerConfig;
use crate::stratified::StratifiedConfig;

/// The settings of a hand plan (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct PlanSettings {
    /// The friction coefficient of the contacts (the spec's `[contact] mu`).
    pub mu: f64,
    /// The friction safety factor `s` (`[contact] safety`): every grasp must hold with `μ / s`.
    pub safety: f64,
    /// Record every segment end as a world frame (inverse kinematics, exact μ*, the squeeze);
    /// without, only the plan is made (force closure checked through Ψ, reachability at every
    /// subsegment end).
    pub trace: bool,
    /// The stratified planner's settings.
    pub stratified: StratifiedConfig,
}

impl PlanSettings {
    /// The spec's settings for `model`, traced: its μ and safety factor, and every subsegment
    /// planned by one straight step to its goal, converged to 1e-11, with the spec's lift
    /// height and the model's contact tolerance.
    pub fn of(model: &HandModel) -> PlanSettings {
        PlanSettings {
            mu: model.hand.mu,
            safety: model.hand.safety,
            trace: true,
            stratified: StratifiedConfig {
                planner: PlannerConfig {
                    segments: 1,
                    tol: 1e-11,
                    max_iterations: 12,
                    min_singular_value: 1e-8,
                },
                lift: model.hand.lift,
                contact_tol: model.contact_tol(),
                ..Default::default()
            },
        }
    }

    /// The same settings with another friction coefficient.
    pub fn with_mu(mut self, mu: f64) -> PlanSettings {
        self.mu = mu;
        self
    }

    /// The same settings, traced or not.
    pub fn traced(mut self, trace: bool) -> PlanSettings {
        self.trace = trace;
        self
    }

    /// The friction coefficient every grasp of a plan must hold with: `μ / s`.
    pub fn planning_mu(&self) -> f64 {
        self.mu / self.safety
    }
}

//! [`HandData`]: the per-run workspace of planning a hand (Pinocchio's `Data` beside its
//! `Model`): what a run computes and may reuse, owned by the caller, one per thread.
//!
//! The [`HandModel`](super::HandModel) is immutable and shared (`Send + Sync`); everything a
//! plan accumulates lives here: the μ* memo (keyed on the contact coordinates of the fingers
//! touching; μ* does not depend on the friction coefficient planned with, so one memo serves
//! plans with different settings), the loaded μ* memo of a hand that carries a load (keyed on
//! the contacts and the load in the object frame), the orientation of the chart's centre the
//! plan is at (the load's direction in the object frame follows it), and the time spent in
//! force closure.

use crate::grasp::GraspError;
use crate::rotation::Rotation;
use std::collections::HashMap;
use std::time::Duration;

/// The workspace of a hand's plans (see the module docs).
#[derive(Debug, Default)]
pub struct HandData {
    pub(crate) mu_star: HashMap<Vec<u64>, Result<f64, GraspError>>,
    pub(crate) loaded_mu_star: HashMap<Vec<u64>, Result<f64, GraspError>>,
    /// Per set of fingers touching (a bit each), the last loaded μ* computed for it in this
    /// plan, and under `u64::MAX` the last of any: where the next one's search starts
    /// ([`crate::grasp::FrictionSearch::guess`]).
    pub(crate) loaded_guess: HashMap<u64, f64>,
    /// The chart's centre `R_0` of the subsegment being planned.
    pub(crate) centre: Rotation,
    pub(crate) closure_time: Duration,
}

impl HandData {
    /// An empty workspace.
    pub fn new() -> HandData {
        HandData::default()
    }

    /// Time spent in force-closure computations so far.
    pub fn closure_time(&self) -> Duration {
        self.closure_time
    }

    /// How many grasps' μ* are memoised.
    pub fn memoised(&self) -> usize {
        self.mu_star.len()
    }

    /// Forget the memoised μ* and the force-closure time (for timing repeated plans).
    pub fn clear(&mut self) {
        self.mu_star.clear();
        self.loaded_mu_star.clear();
        self.loaded_guess.clear();
        self.closure_time = Duration::ZERO;
    }
}

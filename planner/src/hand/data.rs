//! [`HandData`]: the per-run workspace of planning a hand (Pinocchio's `Data` beside its
//! `Model`): what a run computes and may reuse, owned by the caller, one per thread.
//!
//! The [`HandModel`](super::HandModel) is immutable and shared (`Send + Sync`); everything a
//! plan accumulates lives here: the μ* memo (keyed on the contact coordinates of the fingers
//! touching; μ* does not depend on the friction coefficient planned with, so one memo serves
//! plans with different settings) and the time spent in force closure.

use crate::grasp::GraspError;
use std::collections::HashMap;
use std::time::Duration;

/// The workspace of a hand's plans (see the module docs).
#[derive(Debug, Default)]
pub struct HandData {
    pub(crate) mu_star: HashMap<Vec<u64>, Result<f64, GraspError>>,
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
        self.closure_time = Duration::ZERO;
    }
}

//! The owned planners of a smooth or stratified system: [`SystemPlanner`] and
//! [`StratifiedSystemPlanner`], built from a spec at run time (interpreted tapes, the least
//! degree at which the rank condition holds at start and goal) or by the module `lie-codegen`
//! generates (`my_robot::planner()`); both plan with the same code. Hands have
//! [`crate::hand::HandPlanner`].
//!
//! ```no_run
//! // generated: mod car { include!(concat!(env!("OUT_DIR"), "/car.rs")); }
//! // let plan = car::planner().plan(&[0.0, 0.0, 0.0], &[0.0, 1.0, 0.0])?;
//! let car = planner::SystemPlanner::from_file("examples/specs/car.toml".as_ref(), None)?;
//! let plan = car.plan(&[0.0, 0.0, 0.0, 0.0], &[0.0, 1.0, 0.0, 0.0])?;
//! println!("{} segments, error {:.1e}", plan.segments.len(), plan.error);
//! # Ok::<(), planner::BuildError>(())
//! ```

use crate::plan::{Plan, PlanError, Planner, PlannerConfig};
use crate::stratified::{Layout, StratPlan, StratifiedConfig, StratifiedPlanner};
use lie_core::eval::{InterpretedSystem, SystemEval};
use lie_core::stratified::StratifiedExtension;
use lie_core::system::{SpecError, System};
use std::path::Path;

/// What stops a run-time planner from being built.
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    /// The spec is invalid.
    #[error(transparent)]
    Spec(#[from] SpecError),
    /// The symbolic work failed.
    #[error(transparent)]
    Lie(#[from] lie_core::LieError),
    /// Planning failed.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// No degree within the search's bound satisfies the rank condition.
    #[error(transparent)]
    Degree(#[from] strata_spec::DegreeError),
}

/// The least degree at which `sys`'s rank condition holds at every point of `points`: the
/// one search ([`strata_spec::least_degree`]).
pub fn least_degree(sys: &System, points: &[Vec<f64>]) -> Result<usize, BuildError> {
    Ok(strata_spec::least_degree(sys, points)?)
}

/// A smooth system's planner (Lafferriere–Sussmann on the extended system).
pub struct SystemPlanner {
    eval: Box<dyn SystemEval>,
    params: Vec<f64>,
    degree: usize,
    /// Settings (subsegments per pass, tolerance, …).
    pub config: PlannerConfig,
}

impl SystemPlanner {
    /// The planner of generated code (called by the module `lie-codegen` emits).
    pub fn generated(eval: Box<dyn SystemEval>, params: Vec<f64>, degree: usize) -> Self {
        SystemPlanner {
            eval,
            params,
            degree,
            config: PlannerConfig::default(),
        }
    }

    /// Read a smooth system spec and build its interpreted extended system at `degree`, or at
    /// the least degree at which the rank condition holds at the origin when `None`.
    pub fn from_file(path: &Path, degree: Option<usize>) -> Result<Self, BuildError> {
        let sys = System::from_file(path)?;
        let n = sys.states().len();
        let degree = match degree {
            Some(k) => k,
            None => least_degree(&sys, &[vec![0.0; n]])?,
        };
        Ok(Self::interpreted(&sys, degree)?)
    }

    /// The run-time planner of `sys` at `degree`.
    pub fn interpreted(sys: &System, degree: usize) -> Result<Self, lie_core::LieError> {
        Ok(SystemPlanner {
            eval: Box::new(InterpretedSystem::new(sys, degree)?),
            params: sys.param_values(),
            degree,
            config: PlannerConfig::default(),
        })
    }

    /// Plan from `from` to `to`.
    pub fn plan(&self, from: &[f64], to: &[f64]) -> Result<Plan, PlanError> {
        self.planner()?.plan(from, to)
    }

    /// The borrowed planner with these settings.
    pub fn planner(&self) -> Result<Planner<'_>, PlanError> {
        Planner::new(self.eval.as_ref(), &self.params, self.config.clone())
    }

    /// The system's evaluation (generated or interpreted).
    pub fn system(&self) -> &dyn SystemEval {
        self.eval.as_ref()
    }

    /// Parameter values.
    pub fn params(&self) -> &[f64] {
        &self.params
    }

    /// Bracket degree of the extended system.
    pub fn degree(&self) -> usize {
        self.degree
    }
}

/// A stratified system's planner (gaits on the stratified extended system).
pub struct StratifiedSystemPlanner {
    strata: Box<dyn SystemEval>,
    ext: Box<dyn SystemEval>,
    layout: Layout,
    params: Vec<f64>,
    degree: usize,
    /// Settings.
    pub config: StratifiedConfig,
}

impl StratifiedSystemPlanner {
    /// The planner of generated code (called by the module `lie-codegen` emits).
    pub fn generated(
        strata: Box<dyn SystemEval>,
        ext: Box<dyn SystemEval>,
        layout: Layout,
        params: Vec<f64>,
        degree: usize,
    ) -> Self {
        StratifiedSystemPlanner {
            strata,
            ext,
            layout,
            params,
            degree,
            config: StratifiedConfig::default(),
        }
    }

    /// The run-time planner of a stratified `sys` at `degree`, or at the least degree of
    /// stratified manipulability at `points` when `None`.
    pub fn interpreted(
        sys: &System,
        degree: Option<usize>,
        points: &[Vec<f64>],
    ) -> Result<Self, BuildError> {
        let degree = match degree {
            Some(k) => k,
            None => least_degree(sys, points)?,
        };
        let ext = StratifiedExtension::new(sys, None)?;
        Ok(StratifiedSystemPlanner {
            strata: Box::new(InterpretedSystem::new(sys, 1)?),
            layout: Layout::new(sys, &ext),
            ext: Box::new(InterpretedSystem::new(&ext.system, degree)?),
            params: sys.param_values(),
            degree,
            config: StratifiedConfig::default(),
        })
    }

    /// Plan from `from` to `to` (both on the bottom stratum).
    pub fn plan(&self, from: &[f64], to: &[f64]) -> Result<StratPlan, PlanError> {
        self.planner()?.plan(from, to)
    }

    /// The borrowed planner with these settings.
    pub fn planner(&self) -> Result<StratifiedPlanner<'_>, PlanError> {
        StratifiedPlanner::new(
            self.strata.as_ref(),
            self.ext.as_ref(),
            &self.layout,
            &self.params,
            self.config.clone(),
        )
    }

    /// The layout.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The strata's fields and the extended system.
    pub fn systems(&self) -> (&dyn SystemEval, &dyn SystemEval) {
        (self.strata.as_ref(), self.ext.as_ref())
    }

    /// Parameter values.
    pub fn params(&self) -> &[f64] {
        &self.params
    }

    /// Bracket degree.
    pub fn degree(&self) -> usize {
        self.degree
    }
}

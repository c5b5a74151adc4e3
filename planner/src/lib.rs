//! # planner
//!
//! Numerical planning: smooth and stratified systems, hands and grasps. The `strata`
//! command-line program is its own crate (`planner/cli`); nothing here depends on it.
//!
//! Start with the [`tutorial`].
//!
//! | concept | module |
//! |---|---|
//! | the owned planners of a system, generated or run-time | [`SystemPlanner`], [`StratifiedSystemPlanner`] (`system_planner.rs`) |
//! | the plan document of DESIGN.md §4 (serde; feature `outputs`) | `document` |
//! | Lafferriere–Sussmann planning for smooth systems (seed §2) | [`plan`] |
//! | stratified planning: gaits, stability step control (seed §§3–4) | [`stratified`] |
//! | grasp map, least friction coefficient μ* (seed eq. 17) | [`grasp`] |
//! | hands: spec, kinematics, nominal contacts, force closure, the finger-gaiting task (seed §5), its planner | [`hand`] |
//! | adaptive integration: Dormand–Prince 5(4), Gragg–Bulirsch–Stoer with step hints | [`integrate`] |
//! | Chebyshev interpolation of fictitious inputs | [`chebyshev`] |
//! | one-sided Jacobi SVD, minimum-norm least squares | [`jacobi_svd`] |
//! | rotations, Cayley chart | [`rotation`] |
//! | the one loader of every spec (system or hand) | [`spec`] |
//! | SVG plots (feature `outputs`) | `svg` |
//! | XML escaping (SVG, MJCF) | [`xml`] |
//! | CSV fields (joints, actuator targets) | [`csv`] |
//! | atomic output files, removed on failure and on SIGINT/SIGTERM | [`atomic`] |

pub mod atomic;
pub mod chebyshev;
pub mod csv;
#[cfg(feature = "outputs")]
pub mod document;
pub mod grasp;
pub mod hand;
pub mod integrate;
pub mod jacobi_svd;
pub mod plan;
pub mod rotation;
pub mod stratified;
#[cfg(feature = "outputs")]
pub mod svg;
mod system_planner;
pub mod tutorial;
pub mod xml;

/// The spec layer (`strata-spec`): specs, their one loader, the degree search.
pub use strata_spec as spec;
pub use system_planner::{least_degree, BuildError, StratifiedSystemPlanner, SystemPlanner};

//! # planner
//!
//! Numerical planning and the `strata` command-line program ([`cli`]).
//!
//! | concept | module |
//! |---|---|
//! | Lafferriere–Sussmann planning for smooth systems (seed §2) | [`plan`] |
//! | stratified planning: gaits, stability step control (seed §§3–4) | [`stratified`] |
//! | grasp map, least friction coefficient μ* (seed eq. 17) | [`grasp`] |
//! | hands: kinematics, nominal contacts, force closure | [`hand`] |
//! | the finger-gaiting task (seed §5), the least μ that plans | [`hand_task`], [`hand_report`] |
//! | adaptive integration: Dormand–Prince 5(4), Gragg–Bulirsch–Stoer with step hints | [`integrate`] |
//! | Chebyshev interpolation of fictitious inputs | [`chebyshev`] |
//! | one-sided Jacobi SVD, minimum-norm least squares | [`jacobi_svd`] |
//! | rotations, Cayley chart | [`rotation`] |
//! | SVG plots | [`svg`] |
//! | atomic output files, removed on failure and on SIGINT/SIGTERM | [`atomic`] |

pub mod atomic;
pub mod chebyshev;
pub mod cli;
pub mod grasp;
pub mod hand;
pub mod hand_report;
pub mod hand_task;
pub mod integrate;
pub mod jacobi_svd;
pub mod plan;
pub mod rotation;
pub mod stratified;
pub mod svg;

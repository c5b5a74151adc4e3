//! # planner
//!
//! Numerical Lafferriere–Sussmann planning (planned: issues 5 and 6) and the `strata`
//! command-line program, whose algebra commands (`hall`, `bch`) are in [`cli`].

pub mod chebyshev;
pub mod cli;
pub mod grasp;
pub mod hand;
pub mod hand_report;
pub mod integrate;
pub mod plan;
pub mod rotation;
pub mod stratified;
pub mod svg;

//! Symbolic control systems (feature `systems`): expressions, parsing, tapes, vector fields,
//! system specs, numeric evaluation and the stratified extended system.

pub mod controllability;
pub mod eval;
pub mod expr;
pub mod field;
pub mod parse;
pub mod stratified;
pub mod system;
pub mod tape;
pub mod trig;

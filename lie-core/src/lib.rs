//! # lie-core: the exact free Lie algebra engine of strata
//!
//! Everything here is exact: coefficients are [`Rational`]s with a checked 64-bit fast path and a
//! big-integer fallback, so nothing overflows silently.
//!
//! | concept | module |
//! |---|---|
//! | input files: regular files only, bounded, remembered | [`input`] |
//! | exact rationals | [`rational`] |
//! | words, Lyndon words | [`word`] |
//! | bracket trees `[g1,[g1,g2]]` | [`tree`] |
//! | Philip Hall and Lyndon bases | [`basis`] |
//! | Lie elements in a basis, the bracket, basis change | [`lie`] |
//! | truncated free associative algebra, exp, log | [`assoc`] |
//! | BCH / CBH series and the group law | [`bch`], [`lie_series`] |
//! | polynomials, Lie elements with polynomial coefficients | [`poly`], [`poly_lie`] |
//! | Philip Hall coordinates: `ḣ = A(h) v`, coordinate maps | [`coords`] |
//! | numeric truncated tensor algebra (faithful group representation) | [`tensor`] |
//! | real piecewise-constant inputs for a group element | [`synthesis`] |
//! | symbolic expressions (hash-consed DAG), compiled evaluation | [`expr`], [`tape`] |
//! | vector fields, Lie brackets, controllability | [`field`] |
//! | expression parsing, system specs (TOML and builder) | [`parse`], [`system`] |
//! | numeric system interface, interpreted systems | [`eval`] |
//! | stratified extended system: lifts, decoupling, pull-back, tangency | [`stratified`] |
//!
//! Conventions (bracket sign, flow order, Hall order) are those of `DESIGN.md` §2: the bracket
//! is the commutator `[A, B] = AB − BA`, and in a product of exponentials the leftmost factor
//! flows first.
//!
//! ```
//! use lie_core::{bch, BasisKind};
//! // log(e^X e^Y) to degree 3 in the Philip Hall basis
//! let series = bch::bch(2, 3, BasisKind::Hall).unwrap();
//! let text: Vec<String> = series.terms().map(|(t, c)| format!("{c} {t}")).collect();
//! assert_eq!(text, ["1 g1", "1 g2", "1/2 [g1,g2]", "1/12 [g1,[g1,g2]]", "-1/12 [g2,[g1,g2]]"]);
//! ```

mod algebra;
mod coordinates;
mod error;
pub mod input;
#[cfg(feature = "systems")]
mod systems;

pub use algebra::{assoc, basis, bch, lie, lie_series, rational, tree, word};
pub(crate) use algebra::{exact_int, fxhash};
pub use coordinates::{coords, poly, poly_lie, synthesis, tensor};
#[cfg(feature = "systems")]
pub use systems::{controllability, eval, expr, field, parse, stratified, system, tape, trig};

pub use assoc::Series;
pub use basis::{Basis, BasisKind, Elem};
pub use error::LieError;
pub use lie::{LieAlgebra, LieElement};
pub use rational::Rational;
pub use tree::Tree;

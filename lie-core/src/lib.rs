//! # lie-core: the exact free Lie algebra engine of strata
//!
//! Everything here is exact: coefficients are [`Rational`]s with a checked 64-bit fast path and a
//! big-integer fallback, so nothing overflows silently.
//!
//! | concept | module |
//! |---|---|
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
//! | hand specs: object surface, finger chains, contact model → stratified system | [`hand`] |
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

pub mod assoc;
pub mod basis;
pub mod bch;
pub mod coords;
mod error;
pub mod eval;
mod exact_int;
pub mod expr;
pub mod field;
mod fxhash;
pub mod hand;
pub mod lie;
pub mod lie_series;
pub mod parse;
pub mod poly;
pub mod poly_lie;
pub mod rational;
pub mod stratified;
pub mod synthesis;
pub mod system;
pub mod tape;
pub mod tensor;
pub mod tree;
pub mod word;

pub use assoc::Series;
pub use basis::{Basis, BasisKind, Elem};
pub use error::LieError;
pub use lie::{LieAlgebra, LieElement};
pub use rational::Rational;
pub use tree::Tree;

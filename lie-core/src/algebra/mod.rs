//! The free Lie algebra: exact rationals, words, bracket trees, Philip Hall and Lyndon bases,
//! Lie elements, the truncated free associative algebra, and BCH series.

pub mod assoc;
pub mod basis;
pub mod bch;
pub(crate) mod exact_int;
pub(crate) mod fxhash;
pub mod lie;
pub mod lie_series;
pub mod rational;
pub mod tree;
pub mod word;

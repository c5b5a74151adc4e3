//! Cross-crate tests live in `tests/tests/*.rs`: symbolic results checked against independent
//! computations (brute-force algebra, numerical integration of real vector fields).
//!
//! The library part is what those tests share with the rest of the workspace's tests:
//! [`python::python_with`], the Python interpreter a test needs, provisioned under `target/`,
//! and [`rng::SampleRng`], the one test RNG.

pub mod python;
pub mod rng;

//! Cross-crate tests live in `tests/tests/*.rs`: symbolic results checked against independent
//! computations (brute-force algebra, numerical integration of real vector fields).
//!
//! The library part is what those tests share with the rest of the workspace's tests:
//! [`python::python_with`], the Python interpreter a test needs, provisioned under `target/`,
//! [`rng::SampleRng`], the one test RNG, and [`urdf`], URDF documents tests and benches share.

pub mod python;
pub mod rng;
pub mod urdf;

//! Cross-crate tests live in `tests/tests/*.rs`: symbolic results checked against independent
//! computations (brute-force algebra, numerical integration of real vector fields).

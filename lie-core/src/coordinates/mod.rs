//! Philip Hall coordinates and synthesis: polynomials, Lie elements with polynomial
//! coefficients, the coordinate ODEs `ḣ = A(h) v`, the numeric tensor algebra, real inputs.

pub mod coords;
pub mod poly;
pub mod poly_lie;
pub mod synthesis;
pub mod tensor;

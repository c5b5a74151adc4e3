//! `strata._strata`: the Python extension module of strata (PyO3). The Python package
//! `strata` (`planner/python/python/strata`) wraps it with numpy arrays, `fractions.Fraction`
//! coefficients, docstrings and type stubs; this layer only converts and calls the library —
//! every computation is the library's own, the one every front door calls.
//!
//! Errors are raised as `strata.StrataError` (a `ValueError`) with the library's message; the
//! GIL is released while planning or computing.

use pyo3::prelude::*;

mod algebra;
mod grasp;
mod hand;
mod system;

pyo3::create_exception!(
    _strata,
    StrataError,
    pyo3::exceptions::PyValueError,
    "An error of the strata library (bad input, an infeasible plan, a failed grasp), with its message."
);

/// The library error `e` as a `StrataError` with its message.
pub(crate) fn error(e: impl std::fmt::Display) -> PyErr {
    StrataError::new_err(e.to_string())
}

/// The extension module.
#[pymodule]
fn _strata(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("StrataError", m.py().get_type::<StrataError>())?;
    algebra::register(m)?;
    grasp::register(m)?;
    system::register(m)?;
    hand::register(m)?;
    Ok(())
}

//! Bases, BCH series and P. Hall coordinates: exact coefficients as `(numerator, denominator)`
//! decimal strings (Python turns them into `int` or `Fraction`), tables as the text `strata bch`
//! writes, and the table assembled from multidegree classes computed anywhere (e.g. Ray tasks).

use lie_core::bch::{self as series, LieSeries};
use lie_core::lie_series::{write_series, SeriesFormat};
use lie_core::{Basis, BasisKind, Rational};
use pyo3::prelude::*;

use crate::error;

/// A term: `(bracket, numerator, denominator)`.
type Term = (String, String, String);

fn kind(basis: &str) -> PyResult<BasisKind> {
    basis.parse().map_err(error)
}

fn format(name: &str) -> PyResult<SeriesFormat> {
    match name {
        "text" => Ok(SeriesFormat::Text),
        "json" => Ok(SeriesFormat::Json),
        "latex" => Ok(SeriesFormat::Latex),
        other => Err(error(format!(
            "format `{other}` is not text, json or latex"
        ))),
    }
}

/// The nonzero terms of a series, in basis order.
fn terms(z: &LieSeries) -> Vec<Term> {
    z.nonzero()
        .map(|(e, c)| {
            (
                z.basis().tree(e).to_string(),
                c.numer().to_string(),
                c.denom().to_string(),
            )
        })
        .collect()
}

fn render(z: &LieSeries, fmt: &str) -> PyResult<String> {
    let mut out = Vec::new();
    write_series(z, false, format(fmt)?, &mut out).map_err(error)?;
    String::from_utf8(out).map_err(error)
}

/// The nonzero terms of `log(e^{g1} ⋯ e^{gm})` to degree `k` in the `basis` (`lyndon` or `hall`).
#[pyfunction]
#[pyo3(signature = (m, k, basis = "lyndon"))]
fn bch(py: Python<'_>, m: usize, k: usize, basis: &str) -> PyResult<Vec<Term>> {
    let kind = kind(basis)?;
    py.detach(|| series::bch(m, k, kind).map(|z| terms(&z)))
        .map_err(error)
}

/// The BCH table as `strata bch -m M -k K --basis B [--format F]` writes it.
#[pyfunction]
#[pyo3(signature = (m, k, basis = "lyndon", format = "text"))]
fn bch_table(py: Python<'_>, m: usize, k: usize, basis: &str, format: &str) -> PyResult<String> {
    let kind = kind(basis)?;
    let z = py.detach(|| series::bch(m, k, kind)).map_err(error)?;
    render(&z, format)
}

/// The multidegree classes of the Lyndon basis of `m` generators to degree `k` (each a list of
/// letter counts), in basis order of their first word: the units of work of [`bch_class`].
#[pyfunction]
fn bch_classes(m: usize, k: usize) -> PyResult<Vec<Vec<usize>>> {
    let b = Basis::new(BasisKind::Lyndon, m, k).map_err(error)?;
    let mut seen = std::collections::HashSet::new();
    let mut out = Vec::new();
    for e in b.iter() {
        let mut c = vec![0usize; m];
        for l in b.word(e).iter() {
            c[*l as usize] += 1;
        }
        if seen.insert(c.clone()) {
            out.push(c);
        }
    }
    Ok(out)
}

/// The nonzero terms of one multidegree class (`content[l]` letters `g{l+1}`), Lyndon basis.
#[pyfunction]
fn bch_class(py: Python<'_>, m: usize, content: Vec<usize>) -> PyResult<Vec<Term>> {
    py.detach(|| series::bch_of_content(m, &content).map(|z| terms(&z)))
        .map_err(error)
}

/// The table of `m` generators to degree `k`, Lyndon basis, from the terms of its classes (in any
/// order; a term missing is zero): the same text [`bch_table`] writes.
#[pyfunction]
#[pyo3(signature = (m, k, terms, format = "text"))]
fn bch_merge(m: usize, k: usize, terms: Vec<Term>, format: &str) -> PyResult<String> {
    let b = Basis::new(BasisKind::Lyndon, m, k).map_err(error)?;
    let mut coeffs = vec![Rational::zero(); b.len()];
    for (bracket, num, den) in &terms {
        let t: lie_core::Tree = bracket.parse().map_err(error)?;
        let e = b.index_of(&t).ok_or_else(|| {
            error(format!(
                "{bracket} is not an element of the Lyndon basis to degree {k}"
            ))
        })?;
        let q: Rational = format!("{num}/{den}").parse().map_err(error)?;
        coeffs[e] = q;
    }
    render(&LieSeries::from_rationals(b, &coeffs), format)
}

/// The backward P. Hall coordinate ODE `ḣ = A(h) v` of `m` generators to degree `k`, as the
/// text `strata coords` writes: one line per coordinate.
#[pyfunction]
#[pyo3(signature = (m, k, basis = "hall"))]
fn hall_coordinates(
    py: Python<'_>,
    m: usize,
    k: usize,
    basis: &str,
) -> PyResult<Vec<(String, String)>> {
    let kind = kind(basis)?;
    let ode = py
        .detach(|| lie_core::coords::backward_ode_with(m, k, kind, None))
        .map_err(error)?;
    let b = ode.algebra().basis();
    Ok((0..ode.dim())
        .map(|i| (b.tree(i).to_string(), ode.row_string(i)))
        .collect())
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(bch, m)?)?;
    m.add_function(wrap_pyfunction!(bch_table, m)?)?;
    m.add_function(wrap_pyfunction!(bch_classes, m)?)?;
    m.add_function(wrap_pyfunction!(bch_class, m)?)?;
    m.add_function(wrap_pyfunction!(bch_merge, m)?)?;
    m.add_function(wrap_pyfunction!(hall_coordinates, m)?)?;
    Ok(())
}

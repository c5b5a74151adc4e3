//! Grasps: μ*, the largest-margin squeeze and the loaded grasp of contacts given as points and
//! inward unit normals (`N × 3` each; Python passes numpy arrays as nested lists).

use planner::grasp::{self, Contact, ContactModel, Wrench};
use pyo3::prelude::*;

use crate::error;

/// Per contact: force, torsional moment, cone margin.
type Forces = (Vec<[f64; 3]>, Vec<f64>, Vec<f64>);

fn contacts(points: &[[f64; 3]], normals: &[[f64; 3]]) -> PyResult<Vec<Contact>> {
    if points.len() != normals.len() {
        return Err(error(format!(
            "points has {} rows but normals has {}",
            points.len(),
            normals.len()
        )));
    }
    Ok(points
        .iter()
        .zip(normals)
        .map(|(p, n)| Contact { p: *p, n: *n })
        .collect())
}

fn model(torsion: Option<f64>) -> ContactModel {
    match torsion {
        None => ContactModel::Point,
        Some(torsion) => ContactModel::Soft { torsion },
    }
}

fn split(forces: &[grasp::ContactForce]) -> Forces {
    (
        forces.iter().map(|f| f.force).collect(),
        forces.iter().map(|f| f.torsion).collect(),
        forces.iter().map(|f| f.margin).collect(),
    )
}

/// The least friction coefficient μ* of force closure (point contacts, or soft fingers of
/// torsional coefficient `torsion`).
#[pyfunction]
#[pyo3(signature = (points, normals, torsion = None))]
fn mu_star(
    py: Python<'_>,
    points: Vec<[f64; 3]>,
    normals: Vec<[f64; 3]>,
    torsion: Option<f64>,
) -> PyResult<f64> {
    let c = contacts(&points, &normals)?;
    py.detach(|| grasp::least_friction_with(&c, model(torsion)).map(|r| r.0))
        .map_err(error)
}

/// The internal force with the largest least cone margin at `mu` (normal forces summing to 1).
#[pyfunction]
#[pyo3(signature = (points, normals, mu, torsion = None))]
fn squeeze(
    py: Python<'_>,
    points: Vec<[f64; 3]>,
    normals: Vec<[f64; 3]>,
    mu: f64,
    torsion: Option<f64>,
) -> PyResult<Forces> {
    let c = contacts(&points, &normals)?;
    let cert = py
        .detach(|| grasp::squeeze(&c, model(torsion), mu))
        .map_err(error)?;
    Ok(split(&cert.forces))
}

/// The forces of total normal force `total` that carry the load `(force, moment)` with the
/// largest least cone margin at `mu`.
#[pyfunction]
#[pyo3(signature = (points, normals, mu, force, moment, total, torsion = None))]
#[allow(clippy::too_many_arguments)]
fn loaded_squeeze(
    py: Python<'_>,
    points: Vec<[f64; 3]>,
    normals: Vec<[f64; 3]>,
    mu: f64,
    force: [f64; 3],
    moment: [f64; 3],
    total: f64,
    torsion: Option<f64>,
) -> PyResult<Forces> {
    let c = contacts(&points, &normals)?;
    let load = Wrench { force, moment };
    let g = py
        .detach(|| grasp::loaded_squeeze(&c, model(torsion), mu, load, total))
        .map_err(error)?;
    Ok(split(&g.forces))
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(mu_star, m)?)?;
    m.add_function(wrap_pyfunction!(squeeze, m)?)?;
    m.add_function(wrap_pyfunction!(loaded_squeeze, m)?)?;
    Ok(())
}

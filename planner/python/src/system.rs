//! Smooth driftless systems from a spec file: the Lafferriere–Sussmann plan between two states.

use planner::SystemPlanner;
use pyo3::prelude::*;

use crate::error;

/// A plan: segment durations, inputs (a row per segment), the final state, its error.
type SmoothPlan = (Vec<f64>, Vec<Vec<f64>>, Vec<f64>, f64);

/// A smooth system's planner (interpreted from its spec).
#[pyclass(frozen, module = "strata._strata")]
pub struct System {
    planner: SystemPlanner,
}

#[pymethods]
impl System {
    /// The system of the spec file `path`, planned with brackets to `degree` (default: the
    /// least degree at which the brackets span the tangent space at the origin).
    #[staticmethod]
    #[pyo3(signature = (path, degree = None))]
    fn from_spec(path: std::path::PathBuf, degree: Option<usize>) -> PyResult<System> {
        let planner = SystemPlanner::from_file(&path, degree).map_err(error)?;
        Ok(System { planner })
    }

    /// The bracket degree planned with.
    #[getter]
    fn degree(&self) -> usize {
        self.planner.degree()
    }

    /// Plan from `start` to `goal`: `(durations, inputs, final_state, error)`, the inputs one
    /// row per segment.
    fn plan(&self, py: Python<'_>, start: Vec<f64>, goal: Vec<f64>) -> PyResult<SmoothPlan> {
        let p = py
            .detach(|| self.planner.plan(&start, &goal))
            .map_err(error)?;
        Ok((
            p.segments.iter().map(|s| s.duration).collect(),
            p.segments.iter().map(|s| s.u.clone()).collect(),
            p.final_state,
            p.error,
        ))
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<System>()
}

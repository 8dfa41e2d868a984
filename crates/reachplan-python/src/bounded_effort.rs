//! Binding of bounded-control minimum effort (Section IV, comment 3).

use crate::errors::guarded;
use crate::trajectory::PyTrajectory;
use pyo3::prelude::*;
use reachplan_core::bounded_effort::{self, BoundedEffortRequest};

/// Plan a bounded-control minimum-effort movement: (trajectory, the cost order used). The
/// solve runs without the GIL.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn bounded_effort_plan(
    py: Python<'_>,
    start: Vec<f64>,
    end: Vec<f64>,
    start_time: f64,
    duration: f64,
    order: usize,
    cost_order: Option<usize>,
    max_control: Vec<f64>,
    intervals: usize,
) -> PyResult<(PyTrajectory, usize)> {
    let request = BoundedEffortRequest {
        start: &start,
        end: &end,
        start_time,
        duration,
        order,
        cost_order,
        max_control: &max_control,
        intervals,
    };
    let planned = guarded(py, || py.allow_threads(|| bounded_effort::plan(&request)))?;
    Ok((PyTrajectory::wrap(planned.trajectory), planned.cost_order))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(bounded_effort_plan, m)?)?;
    m.add("BOUNDED_EFFORT_MAX_ORDER", bounded_effort::MAX_ORDER)?;
    Ok(())
}

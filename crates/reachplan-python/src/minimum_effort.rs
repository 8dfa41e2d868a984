//! Bindings of the minimum-effort family (paper Section II).

use crate::errors::guarded;
use crate::trajectory::PyTrajectory;
use pyo3::prelude::*;
use reachplan_core::minimum_effort::{self, Movement};

fn movement<'a>(start: &'a [f64], end: &'a [f64], start_time: f64, duration: f64) -> Movement<'a> {
    Movement { start, end, start_time, duration }
}

#[pyfunction]
fn minimum_effort_rest_to_rest(
    py: Python<'_>,
    start: Vec<f64>,
    end: Vec<f64>,
    start_time: f64,
    duration: f64,
    order: usize,
) -> PyResult<PyTrajectory> {
    guarded(py, || minimum_effort::rest_to_rest(movement(&start, &end, start_time, duration), order))
        .map(PyTrajectory::wrap)
}

#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn minimum_effort_boundary_states(
    py: Python<'_>,
    start: Vec<f64>,
    end: Vec<f64>,
    start_time: f64,
    duration: f64,
    order: usize,
    initial: Vec<Vec<f64>>,
    final_: Vec<Vec<f64>>,
) -> PyResult<PyTrajectory> {
    guarded(py, || {
        minimum_effort::with_boundary_states(
            movement(&start, &end, start_time, duration),
            order,
            &initial,
            &final_,
        )
    })
    .map(PyTrajectory::wrap)
}

#[pyfunction]
fn minimum_effort_fractional(
    py: Python<'_>,
    start: Vec<f64>,
    end: Vec<f64>,
    start_time: f64,
    duration: f64,
    order: f64,
) -> PyResult<PyTrajectory> {
    guarded(py, || minimum_effort::fractional(movement(&start, &end, start_time, duration), order))
        .map(PyTrajectory::wrap)
}

#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn beta_profile(
    py: Python<'_>,
    start: Vec<f64>,
    end: Vec<f64>,
    start_time: f64,
    duration: f64,
    a: f64,
    b: f64,
) -> PyResult<PyTrajectory> {
    guarded(py, || minimum_effort::beta(movement(&start, &end, start_time, duration), a, b))
        .map(PyTrajectory::wrap)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(minimum_effort_rest_to_rest, m)?)?;
    m.add_function(wrap_pyfunction!(minimum_effort_boundary_states, m)?)?;
    m.add_function(wrap_pyfunction!(minimum_effort_fractional, m)?)?;
    m.add_function(wrap_pyfunction!(beta_profile, m)?)?;
    Ok(())
}

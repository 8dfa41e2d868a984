//! Bindings of the minimum-time model and piecewise-constant-control profiles (Section IV).

use crate::errors::guarded;
use crate::trajectory::PyTrajectory;
use pyo3::prelude::*;
use reachplan_core::minimum_time::{self, AxisControl, Limit};

/// Plan a minimum-time movement: (trajectory, switch fractions tau_0..tau_n, bound per axis,
/// |x^(n)| per axis). Exactly one of `max_control` and `duration` is given.
#[pyfunction]
#[pyo3(signature = (start, end, start_time, order, max_control=None, duration=None))]
#[allow(clippy::type_complexity)]
fn minimum_time_plan(
    py: Python<'_>,
    start: Vec<f64>,
    end: Vec<f64>,
    start_time: f64,
    order: usize,
    max_control: Option<Vec<f64>>,
    duration: Option<f64>,
) -> PyResult<(PyTrajectory, Vec<f64>, Vec<f64>, Vec<f64>)> {
    let planned = guarded(py, || {
        let limit = match (&max_control, duration) {
            (Some(bounds), None) => Limit::MaxControl(bounds),
            (None, Some(t)) => Limit::Duration(t),
            _ => {
                return Err(reachplan_core::CoreError::invalid(
                    "max_control",
                    "given, or else duration (exactly one of them)",
                    "both or neither",
                ))
            }
        };
        minimum_time::plan(&start, &end, start_time, order, limit)
    })?;
    Ok((
        PyTrajectory::wrap(planned.trajectory),
        planned.switch_fractions,
        planned.max_control,
        planned.control_magnitude,
    ))
}

/// The 1-D minimum-time movement with a bound (the fast path): only the trajectory.
#[pyfunction]
fn minimum_time_scalar(
    py: Python<'_>,
    start: f64,
    end: f64,
    start_time: f64,
    order: usize,
    max_control: f64,
) -> PyResult<PyTrajectory> {
    guarded(py, || minimum_time::plan_scalar(start, end, start_time, order, max_control)).map(PyTrajectory::wrap)
}

/// The normalised switching fractions tau_0..tau_n (eq. 38).
#[pyfunction]
fn minimum_time_switch_fractions(py: Python<'_>, order: usize) -> PyResult<Vec<f64>> {
    guarded(py, || minimum_time::switch_fractions(order))
}

/// The minimal duration of eq. 42 for a distance and a bound.
#[pyfunction]
fn minimum_time_duration(order: usize, distance: f64, max_control: f64) -> f64 {
    minimum_time::minimum_duration(order, distance, max_control)
}

/// The normalised control magnitude 2^(2(n-1)) (n-1)!.
#[pyfunction]
fn minimum_time_normalized_control(order: usize) -> f64 {
    minimum_time::normalized_control(order)
}

/// A trajectory of piecewise-constant normalised controls: per axis, normalised breakpoints
/// and one control per interval; an empty control list means the exact normalised
/// minimum-time profile. Cost 1/2 sum_d int (x_d^(cost_order))^2 dt.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn piecewise_control_trajectory(
    py: Python<'_>,
    start: Vec<f64>,
    end: Vec<f64>,
    start_time: f64,
    duration: f64,
    order: usize,
    breakpoints: Vec<Vec<f64>>,
    controls: Vec<Vec<f64>>,
    cost_order: usize,
) -> PyResult<PyTrajectory> {
    let axes: Vec<AxisControl> = breakpoints
        .into_iter()
        .zip(controls)
        .map(|(breakpoints, controls)| {
            if controls.is_empty() {
                AxisControl::MinimumTime
            } else {
                AxisControl::Piecewise { breakpoints, controls }
            }
        })
        .collect();
    guarded(py, || {
        minimum_time::piecewise_control_trajectory(&start, &end, start_time, duration, order, &axes, cost_order)
    })
    .map(PyTrajectory::wrap)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(minimum_time_plan, m)?)?;
    m.add_function(wrap_pyfunction!(minimum_time_scalar, m)?)?;
    m.add_function(wrap_pyfunction!(minimum_time_switch_fractions, m)?)?;
    m.add_function(wrap_pyfunction!(minimum_time_duration, m)?)?;
    m.add_function(wrap_pyfunction!(minimum_time_normalized_control, m)?)?;
    m.add_function(wrap_pyfunction!(piecewise_control_trajectory, m)?)?;
    m.add("MINIMUM_TIME_MAX_ORDER", minimum_time::MAX_ORDER)?;
    Ok(())
}

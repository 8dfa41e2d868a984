//! Bindings of the minimum-time model (paper Section IV).

use crate::convert;
use crate::errors::guarded;
use crate::trajectory::{Details, PyTrajectory};
use pyo3::prelude::*;
use reachplan_core::minimum_time;
use reachplan_core::request;

/// `reachplan.minimum_time(start, end, order, max_control, duration, start_time)`: exactly one of
/// `max_control` and `duration` is not None.
#[pyfunction]
#[pyo3(name = "minimum_time")]
fn plan_minimum_time(
    py: Python<'_>,
    start: &Bound<'_, PyAny>,
    end: &Bound<'_, PyAny>,
    order: &Bound<'_, PyAny>,
    max_control: &Bound<'_, PyAny>,
    duration: &Bound<'_, PyAny>,
    start_time: &Bound<'_, PyAny>,
) -> PyResult<PyTrajectory> {
    let (start, end) = (convert::values("start", start)?, convert::values("end", end)?);
    let order = convert::order("order", order)?;
    let start_time = convert::real("start_time", start_time)?;
    let bound = if max_control.is_none() { None } else { Some(convert::values("max_control", max_control)?) };
    let duration = if duration.is_none() { None } else { Some(convert::real("duration", duration)?) };
    let planned = guarded(py, || request::plan_minimum_time(&start, &end, order, bound.as_ref(), duration, start_time))?;
    let details = Details::MinimumTime { order: planned.order, max_control: planned.max_control, control_magnitude: planned.control_magnitude };
    Ok(PyTrajectory::new(planned.trajectory, planned.scalar, details))
}

/// The normalised switching fractions tau_0..tau_n (eq. 38) of an order.
#[pyfunction]
fn minimum_time_switch_fractions(py: Python<'_>, order: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let order = convert::order("order", order)?;
    guarded(py, || minimum_time::switch_fractions(request::integer_order(order, "minimum-time")?))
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

/// A trajectory of piecewise-constant normalised controls (the bounded-effort planner's result):
/// per axis, normalised breakpoints and one control per interval; an empty control list means
/// the exact normalised minimum-time profile. Cost 1/2 sum_d int (x_d^(cost_order))^2 dt.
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
    scalar: bool,
) -> PyResult<PyTrajectory> {
    use reachplan_core::minimum_time::AxisControl;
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
    let trajectory = guarded(py, || {
        minimum_time::piecewise_control_trajectory(&start, &end, start_time, duration, order, &axes, cost_order)
    })?;
    Ok(PyTrajectory::new(trajectory, scalar, Details::Plain("bounded_effort")))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(plan_minimum_time, m)?)?;
    m.add_function(wrap_pyfunction!(minimum_time_switch_fractions, m)?)?;
    m.add_function(wrap_pyfunction!(piecewise_control_trajectory, m)?)?;
    m.add_function(wrap_pyfunction!(minimum_time_duration, m)?)?;
    m.add_function(wrap_pyfunction!(minimum_time_normalized_control, m)?)?;
    m.add("MINIMUM_TIME_MAX_ORDER", minimum_time::MAX_ORDER)?;
    Ok(())
}

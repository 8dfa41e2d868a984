//! Bindings of the minimum-time model (paper Section IV).

use crate::convert;
use crate::errors::guarded;
use crate::trajectory::{Details, PyTrajectory};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use reachplan_core::minimum_time;
use reachplan_core::request;

const NAMES: &[&str] = &["start", "end", "order", "max_control", "duration", "start_time"];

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
) -> PyResult<PyObject> {
    let (start_values, end_values) = (convert::values("start", start)?, convert::values("end", end)?);
    let order_value = convert::order("order", order)?;
    let start_time_value = convert::real("start_time", start_time)?;
    let bound = if max_control.is_none() { None } else { Some(convert::values("max_control", max_control)?) };
    let duration_value = if duration.is_none() { None } else { Some(convert::real("duration", duration)?) };
    let planned = guarded(py, || {
        request::plan_minimum_time(&start_values, &end_values, order_value, bound.as_ref(), duration_value, start_time_value)
    })?;
    let details = Details::MinimumTime {
        start: start_values,
        end: end_values,
        bound,
        duration: duration_value,
        start_time: start_time_value,
        order: planned.order,
        max_control: planned.max_control,
        control_magnitude: planned.control_magnitude,
    };
    let arguments = PyTuple::new(py, [start, end, order, max_control, duration, start_time])?;
    PyTrajectory::create(py, planned.trajectory, planned.scalar, details, "minimum_time", NAMES, arguments)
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

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(plan_minimum_time, m)?)?;
    m.add_function(wrap_pyfunction!(minimum_time_switch_fractions, m)?)?;
    m.add_function(wrap_pyfunction!(minimum_time_duration, m)?)?;
    m.add_function(wrap_pyfunction!(minimum_time_normalized_control, m)?)?;
    m.add("MINIMUM_TIME_MAX_ORDER", minimum_time::MAX_ORDER)?;
    Ok(())
}

//! Bindings of the minimum-effort family (paper Sections II and III): conversion to the core's
//! canonical request and the call.

use crate::convert;
use crate::errors::guarded;
use crate::trajectory::{Details, PyTrajectory};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use reachplan_core::minimum_effort::{self as core_effort, Movement};
use reachplan_core::request::{self, EffortRequest};

const EFFORT: &[&str] = &["start", "end", "duration", "order", "initial", "final", "start_time"];
const JERK: &[&str] = &["start", "end", "duration", "initial", "final", "start_time"];
const BETA: &[&str] = &["start", "end", "duration", "a", "b", "start_time"];

/// `reachplan.minimum_effort(start, end, duration, order=..., initial=..., final=...,
/// start_time=...)` (`model` "minimum_effort"), or `reachplan.minimum_jerk(...)` (`model`
/// "minimum_jerk", order 3).
#[pyfunction]
#[pyo3(name = "minimum_effort")]
#[allow(clippy::too_many_arguments)]
fn plan_minimum_effort(
    py: Python<'_>,
    model: &str,
    start: &Bound<'_, PyAny>,
    end: &Bound<'_, PyAny>,
    duration: &Bound<'_, PyAny>,
    order: &Bound<'_, PyAny>,
    initial: &Bound<'_, PyAny>,
    final_: &Bound<'_, PyAny>,
    start_time: &Bound<'_, PyAny>,
) -> PyResult<PyObject> {
    let request = EffortRequest {
        start: convert::entry("start", start)?,
        end: convert::entry("end", end)?,
        duration: convert::real("duration", duration)?,
        order: convert::order("order", order)?,
        initial: convert::state("initial", Some(initial))?,
        final_: convert::state("final", Some(final_))?,
        start_time: convert::real("start_time", start_time)?,
    };
    let plan = guarded(py, || request::plan_minimum_effort(&request))?;
    let (name, names, arguments) = if model == "minimum_jerk" {
        ("minimum_jerk", JERK, PyTuple::new(py, [start, end, duration, initial, final_, start_time])?)
    } else {
        ("minimum_effort", EFFORT, PyTuple::new(py, [start, end, duration, order, initial, final_, start_time])?)
    };
    let details = Details::Effort { request, order: plan.order, kind: plan.kind };
    PyTrajectory::create(py, plan.trajectory, plan.scalar, details, name, names, arguments)
}

/// `reachplan.beta_profile(start, end, duration, a, b, start_time)`.
#[pyfunction]
#[pyo3(name = "beta_profile")]
fn plan_beta_profile(
    py: Python<'_>,
    start: &Bound<'_, PyAny>,
    end: &Bound<'_, PyAny>,
    duration: &Bound<'_, PyAny>,
    a: &Bound<'_, PyAny>,
    b: &Bound<'_, PyAny>,
    start_time: &Bound<'_, PyAny>,
) -> PyResult<PyObject> {
    let (start_values, end_values) = (convert::values("start", start)?, convert::values("end", end)?);
    let (duration_value, start_time_value) = (convert::real("duration", duration)?, convert::real("start_time", start_time)?);
    let (a_value, b_value) = (convert::real("a", a)?, convert::real("b", b)?);
    let (trajectory, scalar) = guarded(py, || {
        let (from, to, scalar) = request::positions(&start_values, &end_values)?;
        let movement = Movement { start: &from, end: &to, start_time: start_time_value, duration: duration_value };
        Ok((core_effort::beta(movement, a_value, b_value)?, scalar))
    })?;
    let details = Details::Beta {
        start: start_values,
        end: end_values,
        duration: duration_value,
        a: a_value,
        b: b_value,
        start_time: start_time_value,
    };
    let arguments = PyTuple::new(py, [start, end, duration, a, b, start_time])?;
    PyTrajectory::create(py, trajectory, scalar, details, "beta_profile", BETA, arguments)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(plan_minimum_effort, m)?)?;
    m.add_function(wrap_pyfunction!(plan_beta_profile, m)?)?;
    m.add("MAX_ORDER", core_effort::MAX_ORDER)?;
    m.add("MAX_BOUNDARY_STATE_ORDER", core_effort::MAX_BOUNDARY_STATE_ORDER)?;
    Ok(())
}

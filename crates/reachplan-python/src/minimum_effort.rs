//! Bindings of the minimum-effort family (paper Sections II and III): conversion to the core's
//! canonical request and the call.

use crate::convert;
use crate::errors::guarded;
use crate::trajectory::{Details, PyTrajectory};
use pyo3::prelude::*;
use reachplan_core::minimum_effort::{self as core_effort, Movement};
use reachplan_core::request::{self, EffortRequest};

/// `reachplan.minimum_effort(start, end, duration, order, initial, final, start_time)`.
#[pyfunction]
#[pyo3(name = "minimum_effort")]
#[allow(clippy::too_many_arguments)]
fn plan_minimum_effort(
    py: Python<'_>,
    start: &Bound<'_, PyAny>,
    end: &Bound<'_, PyAny>,
    duration: &Bound<'_, PyAny>,
    order: &Bound<'_, PyAny>,
    initial: &Bound<'_, PyAny>,
    final_: &Bound<'_, PyAny>,
    start_time: &Bound<'_, PyAny>,
) -> PyResult<PyTrajectory> {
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
    Ok(PyTrajectory::new(plan.trajectory, plan.scalar, Details::Effort { order: plan.order, kind: plan.kind }))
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
) -> PyResult<PyTrajectory> {
    let (start, end) = (convert::values("start", start)?, convert::values("end", end)?);
    let (duration, start_time) = (convert::real("duration", duration)?, convert::real("start_time", start_time)?);
    let (a, b) = (convert::real("a", a)?, convert::real("b", b)?);
    let (trajectory, scalar) = guarded(py, || {
        let (start, end, scalar) = request::positions(&start, &end)?;
        let movement = Movement { start: &start, end: &end, start_time, duration };
        Ok((core_effort::beta(movement, a, b)?, scalar))
    })?;
    Ok(PyTrajectory::new(trajectory, scalar, Details::Beta { a, b }))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(plan_minimum_effort, m)?)?;
    m.add_function(wrap_pyfunction!(plan_beta_profile, m)?)?;
    m.add("MAX_ORDER", core_effort::MAX_ORDER)?;
    m.add("MAX_BOUNDARY_STATE_ORDER", core_effort::MAX_BOUNDARY_STATE_ORDER)?;
    Ok(())
}

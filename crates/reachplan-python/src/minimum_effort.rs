//! Bindings of the minimum-effort family (paper Sections II and III): conversion to the core's
//! canonical request and the call.

use crate::convert;
use crate::errors::guarded;
use crate::arguments::{Argument, Given};
use crate::trajectory::{Details, PyTrajectory};
use pyo3::prelude::*;
use pyo3::types::PyFloat;
use reachplan_core::minimum_effort::{self as core_effort, Movement};
use reachplan_core::request::{self, EffortPlan, EffortRequest, Order};

const EFFORT: &[&str] = &["start", "end", "duration", "order", "initial", "final", "start_time"];
const JERK: &[&str] = &["start", "end", "duration", "initial", "final", "start_time"];
const BETA: &[&str] = &["start", "end", "duration", "a", "b", "start_time"];

/// The core's request of a `minimum_effort` call (`order` None: the default 3), converted
/// in the order of the signature.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn effort_request(
    start: &Bound<'_, PyAny>,
    end: &Bound<'_, PyAny>,
    duration: &Bound<'_, PyAny>,
    order: Option<&Bound<'_, PyAny>>,
    initial: Option<&Bound<'_, PyAny>>,
    final_: Option<&Bound<'_, PyAny>>,
    start_time: &Given<'_>,
) -> PyResult<EffortRequest> {
    Ok(EffortRequest {
        start: convert::entry("start", start)?,
        end: convert::entry("end", end)?,
        duration: convert::real("duration", duration)?,
        order: match order {
            Some(value) => convert::order("order", value)?,
            None => Order::Integer(3),
        },
        initial: convert::state("initial", initial)?,
        final_: convert::state("final", final_)?,
        start_time: start_time.real("start_time", 0.0)?,
    })
}

/// The positions of a call given as two exact floats, without boundary states (the common
/// call): planned by the core's entry for positions as slices, with no request to build.
#[inline(always)]
fn floats_at_rest(
    start: &Bound<'_, PyAny>,
    end: &Bound<'_, PyAny>,
    initial: Option<&Bound<'_, PyAny>>,
    final_: Option<&Bound<'_, PyAny>>,
) -> Option<(f64, f64)> {
    if initial.is_some() || final_.is_some() {
        return None;
    }
    Some((start.downcast_exact::<PyFloat>().ok()?.value(), end.downcast_exact::<PyFloat>().ok()?.value()))
}

/// Plan a `minimum_effort` call: two floats at rest through `request::plan_rest_to_rest`,
/// anything else through its request (conversions in the order of the signature either way).
/// Returns the plan and the arguments `start` and `end` as given.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn plan_call(
    py: Python<'_>,
    start: &Bound<'_, PyAny>,
    end: &Bound<'_, PyAny>,
    duration: &Bound<'_, PyAny>,
    order: Option<&Bound<'_, PyAny>>,
    initial: Option<&Bound<'_, PyAny>>,
    final_: Option<&Bound<'_, PyAny>>,
    start_time: &Given<'_>,
) -> PyResult<(EffortPlan, [Argument; 2])> {
    if let Some((from, to)) = floats_at_rest(start, end, initial, final_) {
        let duration = convert::real("duration", duration)?;
        let order = match order {
            Some(value) => convert::order("order", value)?,
            None => Order::Integer(3),
        };
        let start_time = start_time.real("start_time", 0.0)?;
        let plan = guarded(py, || request::plan_rest_to_rest(&[from], &[to], duration, order, start_time))?;
        return Ok((plan, [Argument::Float(from), Argument::Float(to)]));
    }
    let request = effort_request(start, end, duration, order, initial, final_, start_time)?;
    let plan = guarded(py, || request::plan_minimum_effort(&request))?;
    Ok((plan, [Argument::of(start), Argument::of(end)]))
}

/// Wrap `plan` with the call's arguments (named `names`).
fn effort<const N: usize>(
    py: Python<'_>,
    plan: EffortPlan,
    model: &'static str,
    names: &'static [&'static str],
    arguments: [Argument; N],
) -> PyResult<PyObject> {
    let details = Details::Effort { order: plan.order, kind: plan.kind };
    PyTrajectory::create(py, plan.trajectory, plan.scalar, details, model, names, arguments)
}

/// Plan the movement minimising the integral of the squared ``order``-th derivative.
///
/// Parameters
/// ----------
/// start, end : float, array_like of shape (dims,), natural or weighted
///     Positions at ``start_time`` and ``start_time + duration`` (any length unit, m below).
///     Scalars give a 1-D movement; vectors a straight line with the same normalised profile
///     on every axis (unless boundary states say otherwise). ``reachplan.natural`` or
///     ``reachplan.weighted(target, weight)`` make the position free or soft (Section III).
/// duration : float
///     Movement time T > 0, s.
/// order : int or float, optional
///     Order n of the criterion: 1 constant velocity, 2 minimum acceleration, 3 minimum jerk
///     (default), 4 minimum snap, ... up to ``MAX_ORDER``. A non-integer order >= 1 gives
///     the fractional profile ``I_s(n, n)`` (rest to rest only).
/// initial, final : sequence, optional
///     Time derivatives 1..order-1 at the start and at the end: ``[velocity, acceleration,
///     ...]`` in m/s, m/s**2, ...; each entry a scalar (every axis) or one value per axis.
///     Omitted trailing entries are zero; ``None`` means at rest. Non-rest states need an
///     integer order up to ``MAX_BOUNDARY_STATE_ORDER`` (20; above it IllConditionedError).
///     Any entry may be ``reachplan.natural`` (free, settled by the optimisation) or
///     ``reachplan.weighted(target, weight)`` (soft, criterion 26); a
///     ``reachplan.weighted_state(...)`` gives a matrix weight over several orders. Then the
///     result is a :class:`~reachplan.BoundaryTrajectory`: ``cost()`` is the full criterion
///     (26) and ``boundary_weights`` the normalised weights ``wbar_i = w_i T^(2n-1-2i)``
///     (docs/boundary-conditions.md).
/// start_time : float, optional
///     Time of the start, s (default 0).
/// via : sequence, optional
///     Positions the movement passes through (numbers for a 1-D movement, else vectors of
///     its axes): a :class:`~reachplan.ViaPointTrajectory`, piecewise polynomial of degree
///     2n - 1 with 2n - 2 continuous derivatives (docs/via-points.md). Integer orders up to
///     ``MAX_VIA_ORDER``; boundary entries as above.
/// via_times : sequence of float, optional
///     Absolute passage times, strictly increasing inside the movement, s; ``None`` (default)
///     for the passage times that minimise the criterion (Flash and Hogan).
///
/// Returns
/// -------
/// Trajectory, BoundaryTrajectory or ViaPointTrajectory
///     ``cost()`` is ``1/2 int (x^(n))^2 dt`` summed over axes (integer order), or the
///     weighted-velocity criterion ``1/2 int xdot^2 / (s (1-s))^(n-1) dt`` that a fractional
///     profile minimises.
///
/// Raises
/// ------
/// InvalidArgumentError, IllPosedProblemError, IllConditionedError, ArgumentTypeError
///     For bad input, naming the argument, the requirement and the value.
#[pyfunction]
#[pyo3(
    signature = (start, end, duration, *, order = Given::Missing, initial = None, r#final = None, start_time = Given::Missing, via = None, via_times = None),
    text_signature = "(start, end, duration, *, order=3, initial=None, final=None, start_time=0.0, via=None, via_times=None)"
)]
#[allow(clippy::too_many_arguments)]
fn minimum_effort<'py>(
    py: Python<'py>,
    start: &Bound<'py, PyAny>,
    end: &Bound<'py, PyAny>,
    duration: &Bound<'py, PyAny>,
    order: Given<'py>,
    initial: Option<&Bound<'py, PyAny>>,
    r#final: Option<&Bound<'py, PyAny>>,
    start_time: Given<'py>,
    via: Option<&Bound<'py, PyAny>>,
    via_times: Option<&Bound<'py, PyAny>>,
) -> PyResult<PyObject> {
    if via.is_some() || via_times.is_some() {
        let none = py.None().into_bound(py);
        let order = match order {
            Given::Value(value) => value,
            Given::Missing => 3i64.into_pyobject(py)?.into_any(),
        };
        let start_time = match start_time {
            Given::Value(value) => value,
            Given::Missing => 0.0f64.into_pyobject(py)?.into_any(),
        };
        let (initial, final_) = (initial.unwrap_or(&none), r#final.unwrap_or(&none));
        let (via, via_times) = (via.unwrap_or(&none), via_times.unwrap_or(&none));
        return crate::via_points::plan(py, start, end, duration, order, initial, final_, start_time, via, via_times);
    }
    let given_order = match &order {
        Given::Value(value) => Some(value),
        Given::Missing => None,
    };
    let (plan, [start_argument, end_argument]) = plan_call(py, start, end, duration, given_order, initial, r#final, &start_time)?;
    let arguments = [
        start_argument,
        end_argument,
        Argument::of(duration),
        order.argument(Argument::Int(3)),
        Argument::optional(initial),
        Argument::optional(r#final),
        start_time.argument(Argument::Float(0.0)),
    ];
    effort(py, plan, "minimum_effort", EFFORT, arguments)
}

/// The minimum-jerk movement (Flash and Hogan): :func:`minimum_effort` with order 3.
///
/// Parameters
/// ----------
/// start, end : float or array_like of shape (dims,)
///     Positions at ``start_time`` and ``start_time + duration``.
/// duration : float
///     Movement time T > 0, s.
/// initial, final : sequence, optional
///     ``[velocity, acceleration]`` at the two ends (m/s, m/s**2; default: at rest); each
///     entry a scalar or one value per axis (or natural / weighted entries).
/// start_time : float, optional
///     Time of the start, s (default 0).
///
/// Returns
/// -------
/// Trajectory
///     ``cost()`` is ``1/2 int (d^3 x / dt^3)^2 dt``.
#[pyfunction]
#[pyo3(
    signature = (start, end, duration, *, initial = None, r#final = None, start_time = Given::Missing),
    text_signature = "(start, end, duration, *, initial=None, final=None, start_time=0.0)"
)]
fn minimum_jerk<'py>(
    py: Python<'py>,
    start: &Bound<'py, PyAny>,
    end: &Bound<'py, PyAny>,
    duration: &Bound<'py, PyAny>,
    initial: Option<&Bound<'py, PyAny>>,
    r#final: Option<&Bound<'py, PyAny>>,
    start_time: Given<'py>,
) -> PyResult<PyObject> {
    let (plan, [start_argument, end_argument]) = plan_call(py, start, end, duration, None, initial, r#final, &start_time)?;
    let arguments = [
        start_argument,
        end_argument,
        Argument::of(duration),
        Argument::optional(initial),
        Argument::optional(r#final),
        start_time.argument(Argument::Float(0.0)),
    ];
    effort(py, plan, "minimum_jerk", JERK, arguments)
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
    let details = Details::Beta { a: a_value, b: b_value };
    let arguments = [start, end, duration, a, b, start_time].map(Argument::of);
    PyTrajectory::create(py, trajectory, scalar, details, "beta_profile", BETA, arguments)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(minimum_effort, m)?)?;
    m.add_function(wrap_pyfunction!(minimum_jerk, m)?)?;
    m.add_function(wrap_pyfunction!(plan_beta_profile, m)?)?;
    m.add("MAX_ORDER", core_effort::MAX_ORDER)?;
    m.add("MAX_BOUNDARY_STATE_ORDER", core_effort::MAX_BOUNDARY_STATE_ORDER)?;
    Ok(())
}

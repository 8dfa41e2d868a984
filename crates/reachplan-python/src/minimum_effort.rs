//! Bindings of the minimum-effort family (paper Section II).

use crate::errors::guarded;
use crate::fastcall::{add_function, vectorcall, Arguments, Signature};
use crate::trajectory::{Number, PyTrajectory};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::sync::GILOnceCell;
use pyo3::types::{PyFloat, PyInt};
use reachplan_core::minimum_effort::{self as core_effort, Movement};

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
    guarded(py, || core_effort::rest_to_rest(movement(&start, &end, start_time, duration), order))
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
        core_effort::with_boundary_states(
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
    guarded(py, || core_effort::fractional(movement(&start, &end, start_time, duration), order))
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
    guarded(py, || core_effort::beta(movement(&start, &end, start_time, duration), a, b))
        .map(PyTrajectory::wrap)
}

/// A plain finite real number given as an exact Python float or int, else None (also for
/// ints beyond the float range). Shared by the compiled fast paths.
pub fn plain_number(value: &Bound<'_, PyAny>) -> Option<f64> {
    let number = if value.is_exact_instance_of::<PyFloat>() {
        value.downcast::<PyFloat>().ok()?.value()
    } else if value.is_exact_instance_of::<PyInt>() {
        match value.extract::<i64>() {
            Ok(integer) => integer as f64,
            Err(_) => value.extract::<f64>().ok()?,
        }
    } else {
        return None;
    };
    number.is_finite().then_some(number)
}

/// A 1-D rest-to-rest movement of integer order given by plain Python numbers, planned and
/// returned as a `reachplan.Trajectory` without running Python code; None whenever an
/// argument is anything else (or invalid), for the validating Python path.
fn fast_rest_to_rest(
    py: Python<'_>,
    start: &Bound<'_, PyAny>,
    end: &Bound<'_, PyAny>,
    duration: &Bound<'_, PyAny>,
    start_time: Option<&Bound<'_, PyAny>>,
    order: Option<&Bound<'_, PyAny>>,
) -> PyResult<Option<Py<PyAny>>> {
    let t0 = match start_time {
        None => Some(0.0),
        Some(value) => plain_number(value),
    };
    let (Some(a), Some(b), Some(t), Some(t0)) =
        (plain_number(start), plain_number(end), plain_number(duration), t0)
    else {
        return Ok(None);
    };
    if !(t > 0.0) {
        return Ok(None);
    }
    let n = match order {
        None => 3,
        Some(value) if value.is_exact_instance_of::<PyInt>() => match value.extract::<usize>() {
            Ok(n) if (1..=core_effort::MAX_ORDER).contains(&n) => n,
            _ => return Ok(None),
        },
        Some(_) => return Ok(None),
    };
    let inner = guarded(py, || core_effort::rest_to_rest(movement(&[a], &[b], t0, t), n))?;
    PyTrajectory::rest_to_rest(inner, Number::read(start, a), Number::read(end, b), n)
        .into_instance(py)
        .map(Some)
}

/// Call the validating Python implementation `reachplan.minimum_effort.<name>` with the
/// arguments that were given.
fn general_path<const N: usize>(
    py: Python<'_>,
    cell: &'static GILOnceCell<Py<PyAny>>,
    name: &str,
    signature: &Signature<N>,
    given: &Arguments<'_, '_, N>,
) -> PyResult<Py<PyAny>> {
    let function = cell.get_or_try_init(py, || -> PyResult<Py<PyAny>> {
        Ok(py.import("reachplan.minimum_effort")?.getattr(name)?.unbind())
    })?;
    signature.forward(py, function, given)
}

/// Missing or an explicit None (both mean "at rest" for boundary states).
fn is_none_or_missing(value: Option<&Bound<'_, PyAny>>) -> bool {
    value.is_none_or(|value| value.is_none())
}

static GENERAL_MINIMUM_EFFORT: GILOnceCell<Py<PyAny>> = GILOnceCell::new();
static GENERAL_MINIMUM_JERK: GILOnceCell<Py<PyAny>> = GILOnceCell::new();

/// The docstring of `reachplan.minimum_effort`, with its signature in the form CPython reads
/// into `__text_signature__` (`inspect.signature`).
const MINIMUM_EFFORT_DOC: &std::ffi::CStr = c"minimum_effort(start, end, duration, *, order=3, initial=None, final=None, start_time=0.0)
--

Plan the movement minimising the integral of the squared ``order``-th derivative.

Parameters
----------
start, end : float, array_like of shape (dims,), natural or weighted
    Positions at ``start_time`` and ``start_time + duration`` (any length unit, m below).
    Scalars give a 1-D movement; vectors a straight line with the same normalised profile
    on every axis (unless boundary states say otherwise). ``reachplan.natural`` or
    ``reachplan.weighted(target, weight)`` make the position free or soft (Section III).
duration : float
    Movement time T > 0, s.
order : int or float, optional
    Order n of the criterion: 1 constant velocity, 2 minimum acceleration, 3 minimum jerk
    (default), 4 minimum snap, ... up to ``MAX_ORDER``. A non-integer order >= 1 gives
    the fractional profile ``I_s(n, n)`` (rest to rest only).
initial, final : sequence, optional
    Time derivatives 1..order-1 at the start and at the end: ``[velocity, acceleration,
    ...]`` in m/s, m/s**2, ...; each entry a scalar (every axis) or one value per axis.
    Omitted trailing entries are zero; ``None`` means at rest. Non-rest states need an
    integer order up to ``MAX_BOUNDARY_STATE_ORDER`` (20; above it IllConditionedError).
    Any entry may be ``reachplan.natural`` (free, settled by the optimisation) or
    ``reachplan.weighted(target, weight)`` (soft, criterion 26); a
    ``reachplan.weighted_state(...)`` gives a matrix weight over several orders. Then the
    result is a ``reachplan.BoundaryTrajectory``: ``cost()`` is the full criterion (26) and
    ``boundary_weights`` the normalised weights ``wbar_i = w_i T^(2n-1-2i)``
    (docs/boundary-conditions.md).
start_time : float, optional
    Time of the start, s (default 0).

Returns
-------
Trajectory
    ``cost()`` is ``1/2 int (x^(n))^2 dt`` summed over axes (integer order), or the
    weighted-velocity criterion ``1/2 int xdot^2 / (s (1-s))^(n-1) dt`` that a fractional
    profile minimises.

Raises
------
InvalidArgumentError, IllPosedProblemError, ArgumentTypeError
    For bad input, naming the argument, the requirement and the value.

Notes
-----
A 1-D rest-to-rest movement of integer order given by plain numbers, and a 1-D movement
whose boundary entries are plain numbers, ``reachplan.natural`` and ``reachplan.weighted``
objects with float target and weight, are planned in compiled code (reachplan._core);
every other call runs the validating Python implementation
``reachplan.minimum_effort._minimum_effort``. Both give the same Trajectory.";

/// The parameters of `reachplan.minimum_effort`.
static MINIMUM_EFFORT_SIGNATURE: Signature<7> = Signature::new(
    "minimum_effort",
    ["start", "end", "duration", "order", "initial", "final", "start_time"],
    3,
);

// `reachplan.minimum_effort`, called by CPython's vectorcall protocol.
vectorcall!(minimum_effort_vectorcall, MINIMUM_EFFORT_SIGNATURE => minimum_effort_call);

/// The body of `reachplan.minimum_effort`: the compiled fast paths (rest to rest, then
/// boundary states), else the validating Python implementation.
fn minimum_effort_call<'py>(py: Python<'py>, given: Arguments<'_, 'py, 7>) -> PyResult<Py<PyAny>> {
    let [Some(start), Some(end), Some(duration), order, initial, final_, start_time] = given else {
        return Err(PyTypeError::new_err("minimum_effort() needs start, end and duration"));
    };
    let (order, initial, final_, start_time) =
        (order.as_deref(), initial.as_deref(), final_.as_deref(), start_time.as_deref());
    if is_none_or_missing(initial) && is_none_or_missing(final_) {
        if let Some(planned) = fast_rest_to_rest(py, &start, &end, &duration, start_time, order)? {
            return Ok(planned);
        }
    }
    if let Some(planned) =
        crate::boundary::fast_plan(py, &start, &end, &duration, order, initial, final_, start_time)?
    {
        return Ok(planned);
    }
    general_path(py, &GENERAL_MINIMUM_EFFORT, "_minimum_effort", &MINIMUM_EFFORT_SIGNATURE, &given)
}

/// The docstring of `reachplan.minimum_jerk` (see [`MINIMUM_EFFORT_DOC`]).
const MINIMUM_JERK_DOC: &std::ffi::CStr = c"minimum_jerk(start, end, duration, *, initial=None, final=None, start_time=0.0)
--

The minimum-jerk movement (Flash and Hogan): ``minimum_effort`` with order 3.

Parameters
----------
start, end : float or array_like of shape (dims,)
    Positions at ``start_time`` and ``start_time + duration``.
duration : float
    Movement time T > 0, s.
initial, final : sequence, optional
    ``[velocity, acceleration]`` at the two ends (m/s, m/s**2; default: at rest); each
    entry a scalar or one value per axis.
start_time : float, optional
    Time of the start, s (default 0).

Returns
-------
Trajectory
    ``cost()`` is ``1/2 int (d^3 x / dt^3)^2 dt``.";

/// The parameters of `reachplan.minimum_jerk`.
static MINIMUM_JERK_SIGNATURE: Signature<6> = Signature::new(
    "minimum_jerk",
    ["start", "end", "duration", "initial", "final", "start_time"],
    3,
);

// `reachplan.minimum_jerk`, called by CPython's vectorcall protocol.
vectorcall!(minimum_jerk_vectorcall, MINIMUM_JERK_SIGNATURE => minimum_jerk_call);

/// The body of `reachplan.minimum_jerk` (`minimum_effort` of order 3).
fn minimum_jerk_call<'py>(py: Python<'py>, given: Arguments<'_, 'py, 6>) -> PyResult<Py<PyAny>> {
    let [Some(start), Some(end), Some(duration), initial, final_, start_time] = given else {
        return Err(PyTypeError::new_err("minimum_jerk() needs start, end and duration"));
    };
    let (initial, final_, start_time) = (initial.as_deref(), final_.as_deref(), start_time.as_deref());
    if is_none_or_missing(initial) && is_none_or_missing(final_) {
        if let Some(planned) = fast_rest_to_rest(py, &start, &end, &duration, start_time, None)? {
            return Ok(planned);
        }
    }
    if let Some(planned) =
        crate::boundary::fast_plan(py, &start, &end, &duration, None, initial, final_, start_time)?
    {
        return Ok(planned);
    }
    general_path(py, &GENERAL_MINIMUM_JERK, "_minimum_jerk", &MINIMUM_JERK_SIGNATURE, &given)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(minimum_effort_rest_to_rest, m)?)?;
    m.add_function(wrap_pyfunction!(minimum_effort_boundary_states, m)?)?;
    m.add_function(wrap_pyfunction!(minimum_effort_fractional, m)?)?;
    m.add_function(wrap_pyfunction!(beta_profile, m)?)?;
    // Vectorcall functions defined directly (see crate::fastcall).
    add_function(m, c"minimum_effort", MINIMUM_EFFORT_DOC, minimum_effort_vectorcall)?;
    add_function(m, c"minimum_jerk", MINIMUM_JERK_DOC, minimum_jerk_vectorcall)?;
    Ok(())
}

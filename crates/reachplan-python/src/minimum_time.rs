//! Bindings of the minimum-time model and piecewise-constant-control profiles (Section IV).

use crate::errors::guarded;
use crate::fastcall::{add_function, vectorcall, Arguments, Signature};
use crate::minimum_effort::plain_number;
use crate::trajectory::{Number, PyTrajectory};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::Borrowed;
use pyo3::sync::GILOnceCell;
use pyo3::types::{PyInt, PyType};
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

/// `reachplan.MinimumTimeTrajectory`, once registered.
static MINIMUM_TIME_CLASS: GILOnceCell<Py<PyType>> = GILOnceCell::new();
/// `reachplan.minimum_time._minimum_time`, the validating implementation.
static GENERAL_MINIMUM_TIME: GILOnceCell<Py<PyAny>> = GILOnceCell::new();

/// Register the Python subclass that the fast path instantiates (`MinimumTimeTrajectory`).
#[pyfunction]
fn _set_minimum_time_class(py: Python<'_>, class: Bound<'_, PyType>) -> PyResult<()> {
    if !class.is_subclass_of::<PyTrajectory>()? {
        return Err(PyTypeError::new_err("the minimum-time class must subclass CoreTrajectory"));
    }
    let _ = MINIMUM_TIME_CLASS.set(py, class.unbind());
    Ok(())
}

/// The docstring of `reachplan.minimum_time`, with its signature in the form CPython reads
/// into `__text_signature__` (`inspect.signature`).
const MINIMUM_TIME_DOC: &std::ffi::CStr = c"minimum_time(start, end, *, order=3, max_control=None, duration=None, start_time=0.0)
--

Plan the rest-to-rest minimum-time movement with ``|d^n x / dt^n| <= max_control``.

Parameters
----------
start, end : float or array_like of shape (dims,)
    Positions at the start and at the end (any length unit, m below); they must differ.
    Vectors give a straight line synchronised to the slowest axis: every axis follows the
    same normalised profile, the bound is met on the limiting axis and respected on the
    others.
order : int, optional
    Order n of the integrator (1 velocity, 2 acceleration, 3 jerk (default), 4 snap, ...),
    1..``MAX_ORDER`` (30).
max_control : float or array_like of shape (dims,), optional
    Bound U on ``|x^(n)|``, m/s**n: a scalar (every axis) or one per axis.
duration : float, optional
    Movement time T, s, instead of ``max_control``: gives the smallest bound achieving it
    (per axis, ``2^(2(n-1)) (n-1)! |L_d| / T^n``). Exactly one of the two is required.
start_time : float, optional
    Time of the start, s (default 0).

Returns
-------
MinimumTimeTrajectory
    ``cost()`` is the duration (criterion (31)); ``switch_times``, ``control_signs``,
    ``max_control`` and ``control_magnitude`` describe the bang-bang control.

Raises
------
InvalidArgumentError
    Bad bound or duration, both or neither given, order < 1 or not an integer,
    start == end (a zero-length movement takes no time: there is no trajectory).
IllConditionedError
    ``order`` above ``MAX_ORDER``.

Notes
-----
A 1-D movement given by plain numbers with a bound is planned in compiled code; every other
call runs the validating Python implementation ``reachplan.minimum_time._minimum_time``.
Both give the same trajectory.";

/// The parameters of `reachplan.minimum_time`.
static MINIMUM_TIME_SIGNATURE: Signature<6> = Signature::new(
    "minimum_time",
    ["start", "end", "order", "max_control", "duration", "start_time"],
    2,
);

// `reachplan.minimum_time`, called by CPython's vectorcall protocol.
vectorcall!(minimum_time_vectorcall, MINIMUM_TIME_SIGNATURE => minimum_time_call);

/// The body of `reachplan.minimum_time`: the compiled fast path, else the validating Python
/// implementation with the arguments that were given.
fn minimum_time_call<'py>(py: Python<'py>, given: Arguments<'_, 'py, 6>) -> PyResult<Py<PyAny>> {
    let [Some(start), Some(end), order, max_control, duration, start_time] = given else {
        return Err(PyTypeError::new_err("minimum_time() needs start and end"));
    };
    if let Some(planned) = fast_minimum_time(py, &start, &end, order, max_control, duration, start_time)? {
        return Ok(planned.unbind());
    }
    let function = GENERAL_MINIMUM_TIME.get_or_try_init(py, || -> PyResult<Py<PyAny>> {
        Ok(py.import("reachplan.minimum_time")?.getattr("_minimum_time")?.unbind())
    })?;
    MINIMUM_TIME_SIGNATURE.forward(py, function, &given)
}

/// The 1-D fast path: plain numbers, an int order, a bound and no duration; None otherwise
/// (including every invalid value, which the validating path reports).
fn fast_minimum_time<'py>(
    py: Python<'py>,
    start: &Bound<'py, PyAny>,
    end: &Bound<'py, PyAny>,
    order: Option<Borrowed<'_, 'py, PyAny>>,
    max_control: Option<Borrowed<'_, 'py, PyAny>>,
    duration: Option<Borrowed<'_, 'py, PyAny>>,
    start_time: Option<Borrowed<'_, 'py, PyAny>>,
) -> PyResult<Option<Bound<'py, PyAny>>> {
    let Some(class) = MINIMUM_TIME_CLASS.get(py) else { return Ok(None) };
    if duration.is_some_and(|value| !value.is_none()) {
        return Ok(None);
    }
    let Some(bound_object) = max_control else { return Ok(None) };
    let t0 = match start_time {
        None => Some(0.0),
        Some(value) => plain_number(&value),
    };
    let (Some(a), Some(b), Some(bound), Some(t0)) =
        (plain_number(start), plain_number(end), plain_number(&bound_object), t0)
    else {
        return Ok(None);
    };
    let n = match order {
        None => 3,
        Some(value) if value.is_exact_instance_of::<PyInt>() => match value.extract::<usize>() {
            Ok(n) if (1..=minimum_time::MAX_ORDER).contains(&n) => n,
            _ => return Ok(None),
        },
        Some(_) => return Ok(None),
    };
    if !(bound > 0.0) || a == b {
        return Ok(None);
    }
    let Ok(inner) = minimum_time::plan_scalar(a, b, t0, n, bound) else { return Ok(None) };
    let (start, end, bound) = (Number::read(start, a), Number::read(end, b), Number::read(&bound_object, bound));
    PyTrajectory::minimum_time_scalar(inner, start, end, n, bound, t0)
        .into_instance_of(py, Some(class))
        .map(|object| Some(object.into_bound(py)))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // A vectorcall function defined directly (see crate::fastcall).
    add_function(m, c"minimum_time", MINIMUM_TIME_DOC, minimum_time_vectorcall)?;
    m.add_function(wrap_pyfunction!(_set_minimum_time_class, m)?)?;
    m.add_function(wrap_pyfunction!(minimum_time_plan, m)?)?;
    m.add_function(wrap_pyfunction!(minimum_time_scalar, m)?)?;
    m.add_function(wrap_pyfunction!(minimum_time_switch_fractions, m)?)?;
    m.add_function(wrap_pyfunction!(minimum_time_duration, m)?)?;
    m.add_function(wrap_pyfunction!(minimum_time_normalized_control, m)?)?;
    m.add_function(wrap_pyfunction!(piecewise_control_trajectory, m)?)?;
    m.add("MINIMUM_TIME_MAX_ORDER", minimum_time::MAX_ORDER)?;
    Ok(())
}

//! Bindings of the minimum-effort family (paper Section II).

use crate::errors::guarded;
use crate::trajectory::{Number, PyTrajectory};
use pyo3::prelude::*;
use pyo3::sync::GILOnceCell;
use pyo3::types::{PyDict, PyFloat, PyInt};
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

/// A keyword argument as given, or missing (so that an explicit None, which the validating
/// path rejects for `order`, is told apart from the default).
pub enum Given<'py> {
    Value(Bound<'py, PyAny>),
    Missing,
}

impl<'py> FromPyObject<'py> for Given<'py> {
    fn extract_bound(object: &Bound<'py, PyAny>) -> PyResult<Self> {
        Ok(Given::Value(object.clone()))
    }
}

impl<'py> Given<'py> {
    fn value(&self) -> Option<&Bound<'py, PyAny>> {
        match self {
            Given::Value(value) => Some(value),
            Given::Missing => None,
        }
    }

    /// Missing or an explicit None (both mean "at rest" for boundary states).
    fn is_none_or_missing(&self) -> bool {
        self.value().is_none_or(|value| value.is_none())
    }
}

/// Call the validating Python implementation `reachplan.minimum_effort.<name>` with the
/// keywords that were given.
fn general_path(
    py: Python<'_>,
    cell: &'static GILOnceCell<Py<PyAny>>,
    name: &str,
    start: &Bound<'_, PyAny>,
    end: &Bound<'_, PyAny>,
    duration: &Bound<'_, PyAny>,
    keywords: &[(&str, &Given<'_>)],
) -> PyResult<Py<PyAny>> {
    let function = cell.get_or_try_init(py, || -> PyResult<Py<PyAny>> {
        Ok(py.import("reachplan.minimum_effort")?.getattr(name)?.unbind())
    })?;
    let kwargs = PyDict::new(py);
    for (key, value) in keywords {
        if let Some(value) = value.value() {
            kwargs.set_item(*key, value)?;
        }
    }
    function.call(py, (start, end, duration), Some(&kwargs))
}

static GENERAL_MINIMUM_EFFORT: GILOnceCell<Py<PyAny>> = GILOnceCell::new();
static GENERAL_MINIMUM_JERK: GILOnceCell<Py<PyAny>> = GILOnceCell::new();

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
///     result is a ``reachplan.BoundaryTrajectory``: ``cost()`` is the full criterion (26) and
///     ``boundary_weights`` the normalised weights ``wbar_i = w_i T^(2n-1-2i)``
///     (docs/boundary-conditions.md).
/// start_time : float, optional
///     Time of the start, s (default 0).
///
/// Returns
/// -------
/// Trajectory
///     ``cost()`` is ``1/2 int (x^(n))^2 dt`` summed over axes (integer order), or the
///     weighted-velocity criterion ``1/2 int xdot^2 / (s (1-s))^(n-1) dt`` that a fractional
///     profile minimises.
///
/// Raises
/// ------
/// InvalidArgumentError, IllPosedProblemError, ArgumentTypeError
///     For bad input, naming the argument, the requirement and the value.
///
/// Notes
/// -----
/// A 1-D rest-to-rest movement of integer order given by plain numbers, and a 1-D movement
/// whose boundary entries are plain numbers, ``reachplan.natural`` and ``reachplan.weighted``
/// objects with float target and weight, are planned in compiled code (reachplan._core);
/// every other call runs the validating Python implementation
/// ``reachplan.minimum_effort._minimum_effort``. Both give the same Trajectory.
#[pyfunction(name = "minimum_effort")]
#[pyo3(signature = (start, end, duration, *, order = Given::Missing, initial = Given::Missing,
                    r#final = Given::Missing, start_time = Given::Missing),
       text_signature = "(start, end, duration, *, order=3, initial=None, final=None, start_time=0.0)")]
#[allow(clippy::too_many_arguments)]
fn minimum_effort_entry<'py>(
    py: Python<'py>,
    start: &Bound<'py, PyAny>,
    end: &Bound<'py, PyAny>,
    duration: &Bound<'py, PyAny>,
    order: Given<'py>,
    initial: Given<'py>,
    r#final: Given<'py>,
    start_time: Given<'py>,
) -> PyResult<Py<PyAny>> {
    if initial.is_none_or_missing() && r#final.is_none_or_missing() {
        let planned =
            fast_rest_to_rest(py, start, end, duration, start_time.value(), order.value())?;
        if let Some(planned) = planned {
            return Ok(planned);
        }
    }
    if let Some(planned) = crate::boundary::fast_plan(
        py, start, end, duration, order.value(), initial.value(), r#final.value(), start_time.value(),
    )? {
        return Ok(planned);
    }
    general_path(py, &GENERAL_MINIMUM_EFFORT, "_minimum_effort", start, end, duration,
                 &[("order", &order), ("initial", &initial), ("final", &r#final),
                   ("start_time", &start_time)])
}

/// The minimum-jerk movement (Flash and Hogan): ``minimum_effort`` with order 3.
///
/// Parameters
/// ----------
/// start, end : float or array_like of shape (dims,)
///     Positions at ``start_time`` and ``start_time + duration``.
/// duration : float
///     Movement time T > 0, s.
/// initial, final : sequence, optional
///     ``[velocity, acceleration]`` at the two ends (m/s, m/s**2; default: at rest); each
///     entry a scalar or one value per axis.
/// start_time : float, optional
///     Time of the start, s (default 0).
///
/// Returns
/// -------
/// Trajectory
///     ``cost()`` is ``1/2 int (d^3 x / dt^3)^2 dt``.
#[pyfunction]
#[pyo3(signature = (start, end, duration, *, initial = Given::Missing, r#final = Given::Missing,
                    start_time = Given::Missing),
       text_signature = "(start, end, duration, *, initial=None, final=None, start_time=0.0)")]
fn minimum_jerk<'py>(
    py: Python<'py>,
    start: &Bound<'py, PyAny>,
    end: &Bound<'py, PyAny>,
    duration: &Bound<'py, PyAny>,
    initial: Given<'py>,
    r#final: Given<'py>,
    start_time: Given<'py>,
) -> PyResult<Py<PyAny>> {
    if initial.is_none_or_missing() && r#final.is_none_or_missing() {
        if let Some(planned) = fast_rest_to_rest(py, start, end, duration, start_time.value(), None)? {
            return Ok(planned);
        }
    }
    if let Some(planned) = crate::boundary::fast_plan(
        py, start, end, duration, None, initial.value(), r#final.value(), start_time.value(),
    )? {
        return Ok(planned);
    }
    general_path(py, &GENERAL_MINIMUM_JERK, "_minimum_jerk", start, end, duration,
                 &[("initial", &initial), ("final", &r#final), ("start_time", &start_time)])
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(minimum_effort_rest_to_rest, m)?)?;
    m.add_function(wrap_pyfunction!(minimum_effort_boundary_states, m)?)?;
    m.add_function(wrap_pyfunction!(minimum_effort_fractional, m)?)?;
    m.add_function(wrap_pyfunction!(beta_profile, m)?)?;
    m.add_function(wrap_pyfunction!(minimum_effort_entry, m)?)?;
    m.add_function(wrap_pyfunction!(minimum_jerk, m)?)?;
    Ok(())
}

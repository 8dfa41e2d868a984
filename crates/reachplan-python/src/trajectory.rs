//! The compiled trajectory object that `reachplan.Trajectory` wraps: a core trajectory, whether
//! its outputs are scalars, and the model's data (order, switching times, normalised weights,
//! ...), all read-only.

use crate::convert;
use crate::errors::{guarded, guarded_without_gil, to_py_err};
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyFloat, PyInt, PyList};
use reachplan_core::request::{EffortKind, NormalizedWeight, Order};
use reachplan_core::{CoreError, Trajectory};
use smallvec::SmallVec;

/// Largest derivative order accepted by evaluation.
pub const MAX_DERIVATIVE: usize = 1 << 20;

/// The model-specific data of a trajectory.
#[derive(Clone, Debug)]
pub enum Details {
    /// `minimum_effort` (rest to rest, boundary states, fractional, or natural/weighted entries).
    Effort { order: Order, kind: EffortKind },
    /// `beta_profile(a, b)`.
    Beta { a: f64, b: f64 },
    /// `minimum_time`.
    MinimumTime { order: usize, max_control: SmallVec<[f64; 3]>, control_magnitude: SmallVec<[f64; 3]> },
    /// A model with no data beyond the trajectory (its name).
    Plain(&'static str),
}

/// A compiled, immutable trajectory (internal; `reachplan.Trajectory` wraps it).
#[pyclass(frozen, name = "CoreTrajectory", module = "reachplan._core")]
pub struct PyTrajectory {
    pub inner: Trajectory,
    pub scalar: bool,
    pub details: Details,
}

impl PyTrajectory {
    pub fn new(inner: Trajectory, scalar: bool, details: Details) -> Self {
        PyTrajectory { inner, scalar, details }
    }
}

fn derivative(nu: &Bound<'_, PyAny>) -> PyResult<usize> {
    if nu.is_exact_instance_of::<PyInt>() {
        if let Ok(n) = nu.extract::<usize>() {
            if n <= MAX_DERIVATIVE {
                return Ok(n);
            }
        }
    }
    convert::count("nu", nu, MAX_DERIVATIVE)
}

#[pymethods]
impl PyTrajectory {
    /// The nu-th derivative at one time `t` (s): a float for a scalar trajectory, else an
    /// array of shape (dims,).
    fn at(&self, py: Python<'_>, t: &Bound<'_, PyAny>, nu: &Bound<'_, PyAny>) -> PyResult<PyObject> {
        let time = match t.downcast_exact::<PyFloat>() {
            Ok(float) => float.value(),
            Err(_) => convert::real("t", t)?,
        };
        let nu = derivative(nu)?;
        if self.scalar {
            let value = guarded(py, || {
                let mut value = [0.0];
                self.inner.evaluate_at(time, nu, &mut value)?;
                Ok(value[0])
            })?;
            return Ok(PyFloat::new(py, value).into_any().unbind());
        }
        let values = guarded(py, || {
            let mut values = vec![0.0; self.inner.dims()];
            self.inner.evaluate_at(time, nu, &mut values)?;
            Ok(values)
        })?;
        Ok(PyArray1::from_vec(py, values).into_any().unbind())
    }

    /// The nu-th derivative at a C-contiguous float64 array of times: a new array of shape
    /// `t.shape` (scalar trajectory) or `t.shape + (dims,)`, or written into `out` (a
    /// writeable C-contiguous float64 array of that shape that does not overlap `t`).
    #[pyo3(signature = (t, nu, out = None))]
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        t: PyReadonlyArrayDyn<'py, f64>,
        nu: &Bound<'py, PyAny>,
        out: Option<Bound<'py, PyArrayDyn<f64>>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let nu = derivative(nu)?;
        let mut shape = t.shape().to_vec();
        if !self.scalar {
            shape.push(self.inner.dims());
        }
        let times = t.as_slice().map_err(|_| to_py_err(py, CoreError::invalid("t", "a C-contiguous float64 array", "a non-contiguous array")))?;
        let inner = &self.inner;
        match out {
            None => {
                reachplan_core::error::require_sample_count("t", (times.len() * inner.dims()) as f64).map_err(|e| to_py_err(py, e))?;
                // SAFETY: every element is written by `evaluate_new` before the array is returned.
                let array = unsafe { PyArrayDyn::<f64>::new(py, shape, false) };
                {
                    let mut writer = array.try_readwrite().map_err(|e| to_py_err(py, CoreError::invalid("out", "writeable", e)))?;
                    let slice = writer.as_slice_mut().map_err(|e| to_py_err(py, CoreError::invalid("out", "contiguous", e)))?;
                    guarded_without_gil(py, || {
                        inner.evaluate_new(times, nu, slice)
                    })?;
                }
                Ok(array)
            }
            Some(array) => {
                if array.shape() != shape.as_slice() {
                    return Err(to_py_err(
                        py,
                        CoreError::invalid("out", format!("a writeable C-contiguous float64 array of shape {shape:?}"), format!("shape {:?}", array.shape())),
                    ));
                }
                {
                    let mut writer = array.try_readwrite().map_err(|_| {
                        to_py_err(py, CoreError::invalid("out", "a writeable array that does not overlap t", "an array in use"))
                    })?;
                    let slice = writer.as_slice_mut().map_err(|_| {
                        to_py_err(py, CoreError::invalid("out", "a C-contiguous float64 array", "a non-contiguous array"))
                    })?;
                    guarded_without_gil(py, || {
                        inner.evaluate(times, nu, slice)
                    })?;
                }
                Ok(array)
            }
        }
    }

    #[getter]
    fn start_time(&self) -> f64 {
        self.inner.start_time()
    }

    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration()
    }

    #[getter]
    fn end_time(&self) -> f64 {
        self.inner.end_time()
    }

    #[getter]
    fn dims(&self) -> usize {
        self.inner.dims()
    }

    /// Whether outputs are scalars (a 1-D movement given by scalar positions).
    #[getter]
    fn scalar(&self) -> bool {
        self.scalar
    }

    /// The criterion's value (physical units).
    #[getter]
    fn cost(&self, py: Python<'_>) -> PyResult<f64> {
        guarded(py, || self.inner.checked_cost())
    }

    /// What model and variant this is: "rest_to_rest", "boundary_states", "fractional",
    /// "conditions", "beta_profile", "minimum_time", or a plain model's name.
    #[getter]
    fn kind(&self) -> &'static str {
        match &self.details {
            Details::Effort { kind, .. } => match kind {
                EffortKind::RestToRest => "rest_to_rest",
                EffortKind::BoundaryStates => "boundary_states",
                EffortKind::Fractional => "fractional",
                EffortKind::Conditions { .. } => "conditions",
            },
            Details::Beta { .. } => "beta_profile",
            Details::MinimumTime { .. } => "minimum_time",
            Details::Plain(name) => name,
        }
    }

    /// The order: an int, a float (fractional profiles), or None.
    #[getter]
    fn order(&self, py: Python<'_>) -> PyObject {
        match &self.details {
            Details::Effort { order: Order::Integer(n), .. } => n.into_pyobject(py).unwrap().into_any().unbind(),
            Details::Effort { order: Order::Real(x), .. } => PyFloat::new(py, *x).into_any().unbind(),
            Details::MinimumTime { order, .. } => order.into_pyobject(py).unwrap().into_any().unbind(),
            _ => py.None(),
        }
    }

    /// The Beta shapes (a, b), or None.
    #[getter]
    fn shapes(&self) -> Option<(f64, f64)> {
        match &self.details {
            Details::Beta { a, b } => Some((*a, *b)),
            _ => None,
        }
    }

    /// The formulation that solved a plan with natural/weighted entries, or None.
    #[getter]
    fn formulation(&self) -> Option<&'static str> {
        match &self.details {
            Details::Effort { kind: EffortKind::Conditions { formulation, .. }, .. } => Some(formulation.name()),
            _ => None,
        }
    }

    /// The condition estimate of a plan with natural/weighted entries, or None.
    #[getter]
    fn condition(&self) -> Option<f64> {
        match &self.details {
            Details::Effort { kind: EffortKind::Conditions { condition, .. }, .. } => Some(*condition),
            _ => None,
        }
    }

    /// Normalised weights by entry name: a list of (name, float) and (name, list of rows).
    #[getter]
    fn boundary_weights<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        if let Details::Effort { kind: EffortKind::Conditions { weights, .. }, .. } = &self.details {
            for (name, weight) in weights {
                match weight {
                    NormalizedWeight::Entry(w) => list.append((name.as_str(), *w))?,
                    NormalizedWeight::Matrix { size, values } => {
                        let rows: Vec<Vec<f64>> = values.chunks(*size).map(|r| r.to_vec()).collect();
                        list.append((name.as_str(), rows))?
                    }
                }
            }
        }
        Ok(list)
    }

    /// Minimum-time data: (switch fractions tau_0..tau_n, bound per axis, |x^(n)| per axis), or None.
    #[getter]
    fn bang_bang(&self, py: Python<'_>) -> PyResult<Option<(Vec<f64>, Vec<f64>, Vec<f64>)>> {
        match &self.details {
            Details::MinimumTime { order, max_control, control_magnitude } => {
                let fractions = guarded(py, || reachplan_core::minimum_time::switch_fractions(*order))?;
                Ok(Some((fractions, max_control.to_vec(), control_magnitude.to_vec())))
            }
            _ => Ok(None),
        }
    }
}

/// Times from `start_time` to `start_time + duration` at `rate` Hz, ending exactly at the end.
#[pyfunction]
fn sample_times(py: Python<'_>, start_time: f64, duration: f64, rate: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let rate = convert::real("rate", rate)?;
    guarded(py, || reachplan_core::sampling::sample_times(start_time, duration, rate))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTrajectory>()?;
    m.add_function(wrap_pyfunction!(sample_times, m)?)?;
    m.add("MAX_DERIVATIVE", MAX_DERIVATIVE)?;
    Ok(())
}

//! The compiled trajectory object: the base class of `reachplan.Trajectory`.
//!
//! `CoreTrajectory` holds the core trajectory and the metadata the Python class shows
//! (scalar or vector output, model name, parameters, criterion). `reachplan.Trajectory` is a
//! Python subclass (registered with `_set_trajectory_class`) that adds the ergonomic methods;
//! the hot paths (`__call__` at one float time, planning a rest-to-rest movement) construct and
//! evaluate it here without running Python code, so that per-call overhead stays small.
//! Anything that is not a fast path (arrays, `out=`, unusual argument types) is handed to the
//! Python implementation, which validates it.

use crate::errors::{guarded, to_py_err};
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyReadwriteArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::impl_::pyclass_init::PyObjectInit;
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::pyclass_init::PyClassInitializer;
use pyo3::sync::GILOnceCell;
use pyo3::types::{PyDict, PyFloat, PyInt, PyString, PyType};
use reachplan_core::Trajectory;
use std::sync::OnceLock;

/// A parameter value of a fast planning path: an exact Python float is kept as its value
/// (no reference to hold and release), anything else (an int, ...) as the object given.
pub enum Number {
    Float(f64),
    Object(Py<PyAny>),
}

impl Number {
    /// The number `object` holds, already read as `value` (plain_number): kept as the value
    /// for an exact float.
    pub fn read(object: &Bound<'_, PyAny>, value: f64) -> Number {
        if object.is_exact_instance_of::<PyFloat>() {
            Number::Float(value)
        } else {
            Number::Object(object.clone().unbind())
        }
    }

    /// The Python object: an equal float, or the object given.
    fn to_object<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        match self {
            Number::Float(value) => PyFloat::new(py, *value).into_any(),
            Number::Object(object) => object.bind(py).clone(),
        }
    }
}

/// The model parameters, as given (a dict) or, for the fast planning path, as numbers from
/// which the dict is built on access.
enum Parameters {
    Given(Py<PyDict>),
    RestToRest { start: Number, end: Number, duration: f64, order: usize, start_time: f64 },
    /// `reachplan.minimum_time(start, end, order=..., max_control=..., start_time=...)` of a
    /// 1-D movement (duration None).
    MinimumTime { start: Number, end: Number, order: usize, max_control: Number, start_time: f64 },
    /// Keyword arguments as given, in call order (a fast path's), made a dict on access.
    Keywords(Vec<(&'static str, Py<PyAny>)>),
}

/// The model's name: given, or one of the compiled fast paths' (an interned string on
/// access, so that these objects hold no reference).
enum Model {
    None,
    Given(Py<PyAny>),
    MinimumEffort,
    MinimumTime,
}

/// What `cost()` evaluates: a given text, the effort criterion of an integer order, or the
/// movement time.
enum Criterion {
    Given(Py<PyAny>),
    Effort(usize),
    MinimumTime,
}

/// An immutable compiled trajectory (internal; use `reachplan.Trajectory`).
#[pyclass(frozen, subclass, name = "CoreTrajectory", module = "reachplan._core")]
pub struct PyTrajectory {
    pub inner: Trajectory,
    scalar: bool,
    model: Model,
    parameters: Option<Parameters>,
    criterion: Option<Criterion>,
    /// Model-specific data a Python subclass keeps (the bang-bang data of a minimum-time
    /// movement planned in Python), or None.
    extra: Option<Py<PyAny>>,
    cache: OnceLock<Py<PyDict>>,
}

/// A keyword argument as given, or missing (so that an explicit None, which the validating
/// path rejects for `nu`, is told apart from the default).
enum Given<'py> {
    Value(Bound<'py, PyAny>),
    Missing,
}

impl<'py> FromPyObject<'py> for Given<'py> {
    fn extract_bound(object: &Bound<'py, PyAny>) -> PyResult<Self> {
        Ok(Given::Value(object.clone()))
    }
}

/// The Python subclass `reachplan.Trajectory`, once registered.
static TRAJECTORY_CLASS: GILOnceCell<Py<PyType>> = GILOnceCell::new();
/// `reachplan.trajectory._evaluate`, the general (validating) evaluation path.
static EVALUATE: GILOnceCell<Py<PyAny>> = GILOnceCell::new();

impl PyTrajectory {
    /// A bare compiled trajectory (no metadata); the Python layer wraps it with
    /// `reachplan.Trajectory(core, scalar=..., model=..., parameters=..., criterion=...)`.
    pub fn wrap(inner: Trajectory) -> Self {
        PyTrajectory {
            inner,
            scalar: false,
            model: Model::None,
            parameters: None,
            criterion: None,
            extra: None,
            cache: OnceLock::new(),
        }
    }

    /// A 1-D rest-to-rest minimum-effort trajectory with its metadata, as
    /// `reachplan.minimum_effort` would describe it.
    pub fn rest_to_rest(inner: Trajectory, start: Number, end: Number, order: usize) -> Self {
        let (duration, start_time) = (inner.duration(), inner.start_time());
        PyTrajectory {
            inner,
            scalar: true,
            model: Model::MinimumEffort,
            parameters: Some(Parameters::RestToRest { start, end, duration, order, start_time }),
            criterion: Some(Criterion::Effort(order)),
            extra: None,
            cache: OnceLock::new(),
        }
    }

    /// A 1-D minimum-time trajectory with its metadata, as `reachplan.minimum_time` would
    /// describe it (given a bound, no duration).
    pub fn minimum_time_scalar(
        inner: Trajectory,
        start: Number,
        end: Number,
        order: usize,
        max_control: Number,
        start_time: f64,
    ) -> Self {
        PyTrajectory {
            inner,
            scalar: true,
            model: Model::MinimumTime,
            parameters: Some(Parameters::MinimumTime { start, end, order, max_control, start_time }),
            criterion: Some(Criterion::MinimumTime),
            extra: None,
            cache: OnceLock::new(),
        }
    }

    /// A new instance of `class` (a registered subclass of CoreTrajectory), or of this class
    /// when none is registered yet.
    pub fn into_instance_of(self, py: Python<'_>, class: Option<&Py<PyType>>) -> PyResult<Py<PyAny>> {
        match class {
            Some(class) => {
                // SAFETY: the registering function checked that the class is a subclass of
                // CoreTrajectory, which is what `into_new_object` requires.
                unsafe {
                    let object = PyClassInitializer::from(self)
                        .into_new_object(py, class.as_ptr().cast::<pyo3::ffi::PyTypeObject>())?;
                    Ok(Py::from_owned_ptr(py, object))
                }
            }
            None => Ok(Py::new(py, self)?.into_any()),
        }
    }

    /// A new instance of the registered `reachplan.Trajectory` (or of this class before
    /// registration).
    pub fn into_instance(self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.into_instance_of(py, TRAJECTORY_CLASS.get(py))
    }
}

/// Construction for other planners' compiled fast paths (the boundary-condition planner of
/// crates/reachplan-python/src/boundary.rs): metadata given as Python objects, and instances
/// of any registered subclass.
impl PyTrajectory {
    /// A trajectory with its metadata, as `CoreTrajectory(core, scalar=..., model=...,
    /// parameters=..., criterion=...)` builds it, the parameters given as (keyword, value)
    /// pairs in call order. `scalar` needs a one-axis trajectory (checked by the caller).
    pub fn described(
        inner: Trajectory,
        scalar: bool,
        model: Py<PyAny>,
        parameters: Vec<(&'static str, Py<PyAny>)>,
        criterion: Py<PyAny>,
    ) -> Self {
        PyTrajectory {
            inner,
            scalar,
            model: Model::Given(model),
            parameters: Some(Parameters::Keywords(parameters)),
            criterion: Some(Criterion::Given(criterion)),
            extra: None,
            cache: OnceLock::new(),
        }
    }
}

/// What `cost()` of a minimum-time trajectory is (as `reachplan.minimum_time` writes it).
pub const MINIMUM_TIME_CRITERION: &str = "T = int_0^T dt (the movement time, s)";

/// The effort criterion's text (as `reachplan.minimum_effort` writes it).
pub fn effort_criterion(order: usize) -> String {
    format!("1/2 int_0^T (d^{order} x / dt^{order})^2 dt")
}

fn mapping_proxy<'py>(py: Python<'py>, dict: Bound<'py, PyDict>) -> PyResult<Bound<'py, PyAny>> {
    static PROXY: GILOnceCell<Py<PyAny>> = GILOnceCell::new();
    let proxy = PROXY.get_or_try_init(py, || -> PyResult<Py<PyAny>> {
        Ok(py.import("types")?.getattr("MappingProxyType")?.unbind())
    })?;
    proxy.bind(py).call1((dict,))
}

#[pymethods]
impl PyTrajectory {
    /// `CoreTrajectory(core, *, scalar, model, parameters, criterion, extra=None)`: the same
    /// compiled trajectory as `core` with the given metadata (what `reachplan.Trajectory(...)`
    /// calls); `extra` is model-specific data a subclass reads back as `_extra`.
    #[new]
    #[pyo3(signature = (core, *, scalar, model, parameters, criterion, extra = None))]
    fn py_new(
        core: PyRef<'_, PyTrajectory>,
        scalar: bool,
        model: Py<PyAny>,
        parameters: &Bound<'_, PyAny>,
        criterion: Py<PyAny>,
        extra: Option<Py<PyAny>>,
    ) -> PyResult<Self> {
        let py = parameters.py();
        let dict = PyDict::new(py);
        dict.call_method1("update", (parameters,))?;
        if scalar && core.inner.dims() != 1 {
            return Err(PyValueError::new_err("scalar=True needs a trajectory with one axis"));
        }
        Ok(PyTrajectory {
            inner: core.inner.clone(),
            scalar,
            model: Model::Given(model),
            parameters: Some(Parameters::Given(dict.unbind())),
            criterion: Some(Criterion::Given(criterion)),
            extra,
            cache: OnceLock::new(),
        })
    }

    /// Evaluate the `nu`-th time derivative at `t` (see `reachplan.Trajectory.__call__`).
    /// A float `t` with an int `nu` is evaluated here; everything else goes through the
    /// validating Python implementation `reachplan.trajectory._evaluate`.
    #[pyo3(signature = (t, nu = Given::Missing, *, out = None))]
    fn __call__(
        slf: &Bound<'_, Self>,
        t: &Bound<'_, PyAny>,
        nu: Given<'_>,
        out: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Py<PyAny>> {
        // `nu` left out means 0; an explicit None is an error of the validating path.
        let nu = match nu {
            Given::Missing => None,
            Given::Value(value) => Some(value),
        };
        let nu = nu.as_ref();
        let py = slf.py();
        if out.is_none() && t.is_exact_instance_of::<PyFloat>() {
            let order = match nu {
                None => Some(0usize),
                Some(value) if value.is_exact_instance_of::<PyInt>() => value.extract::<usize>().ok(),
                Some(_) => None,
            };
            if let Some(order) = order {
                let time = t.downcast::<PyFloat>()?.value();
                let this = slf.get();
                if this.scalar {
                    let value = guarded(py, || {
                        let mut value = [0.0];
                        this.inner.evaluate_at(time, order, &mut value)?;
                        Ok(value[0])
                    })?;
                    return Ok(PyFloat::new(py, value).into_any().unbind());
                }
                let values = guarded(py, || {
                    let mut values = vec![0.0; this.inner.dims()];
                    this.inner.evaluate_at(time, order, &mut values)?;
                    Ok(values)
                })?;
                return Ok(PyArray1::from_vec(py, values).into_any().unbind());
            }
        }
        let evaluate = EVALUATE.get_or_try_init(py, || -> PyResult<Py<PyAny>> {
            Ok(py.import("reachplan.trajectory")?.getattr("_evaluate")?.unbind())
        })?;
        let nu: Py<PyAny> = match nu {
            Some(value) => value.clone().unbind(),
            None => 0i64.into_pyobject(py)?.into_any().unbind(),
        };
        let out: Py<PyAny> = match out {
            Some(value) => value.clone().unbind(),
            None => py.None(),
        };
        evaluate.call1(py, (slf, t, nu, out))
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

    /// The criterion's value (physical units); IllConditionedError when it is outside
    /// float64's normal range.
    #[getter]
    fn cost(&self, py: Python<'_>) -> PyResult<f64> {
        guarded(py, || self.inner.checked_cost())
    }

    /// Same as `cost` (the Python class turns it into the method `cost()`).
    #[getter]
    fn _cost(&self, py: Python<'_>) -> PyResult<f64> {
        guarded(py, || self.inner.checked_cost())
    }

    /// Whether outputs are scalars (a 1-D movement given by scalar positions).
    #[getter]
    fn _scalar(&self) -> bool {
        self.scalar
    }

    /// This object (older code reached the compiled trajectory through `._core`).
    #[getter]
    fn _core(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    /// A per-object dict for cached derived values (peak speed, ...).
    #[getter]
    fn _cache<'py>(&self, py: Python<'py>) -> Bound<'py, PyDict> {
        self.cache.get_or_init(|| PyDict::new(py).unbind()).bind(py).clone()
    }

    #[getter]
    fn model<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        match &self.model {
            Model::Given(model) => model.bind(py).clone(),
            Model::MinimumEffort => intern!(py, "minimum_effort").clone().into_any(),
            Model::MinimumTime => intern!(py, "minimum_time").clone().into_any(),
            Model::None => intern!(py, "").clone().into_any(),
        }
    }

    /// Model-specific data given to the constructor (`extra`), or None.
    #[getter]
    fn _extra<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        match &self.extra {
            Some(extra) => extra.bind(py).clone(),
            None => py.None().into_bound(py),
        }
    }

    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let dict = match &self.parameters {
            Some(Parameters::Given(dict)) => dict.bind(py).copy()?,
            Some(Parameters::RestToRest { start, end, duration, order, start_time }) => {
                let dict = PyDict::new(py);
                dict.set_item("start", start.to_object(py))?;
                dict.set_item("end", end.to_object(py))?;
                dict.set_item("duration", *duration)?;
                dict.set_item("order", *order)?;
                dict.set_item("start_time", *start_time)?;
                dict
            }
            Some(Parameters::MinimumTime { start, end, order, max_control, start_time }) => {
                let dict = PyDict::new(py);
                dict.set_item("start", start.to_object(py))?;
                dict.set_item("end", end.to_object(py))?;
                dict.set_item("order", *order)?;
                dict.set_item("max_control", max_control.to_object(py))?;
                dict.set_item("duration", py.None())?;
                dict.set_item("start_time", *start_time)?;
                dict
            }
            Some(Parameters::Keywords(pairs)) => {
                let dict = PyDict::new(py);
                for (key, value) in pairs {
                    dict.set_item(PyString::intern(py, key), value)?;
                }
                dict
            }
            None => PyDict::new(py),
        };
        mapping_proxy(py, dict)
    }

    #[getter]
    fn criterion(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        Ok(match &self.criterion {
            Some(Criterion::Given(text)) => text.clone_ref(py),
            Some(Criterion::Effort(order)) => {
                PyString::new(py, &effort_criterion(*order)).into_any().unbind()
            }
            Some(Criterion::MinimumTime) => intern!(py, MINIMUM_TIME_CRITERION).clone().into_any().unbind(),
            None => PyString::new(py, "").into_any().unbind(),
        })
    }

    /// The nu-th derivative of the first axis at one time (for 1-D movements).
    fn evaluate_scalar(&self, py: Python<'_>, t: f64, nu: usize) -> PyResult<f64> {
        guarded(py, || {
            let mut out = [0.0];
            self.inner.evaluate_at(t, nu, &mut out)?;
            Ok(out[0])
        })
    }

    /// The nu-th derivative of every axis at one time, shape (dims,).
    fn evaluate_point<'py>(&self, py: Python<'py>, t: f64, nu: usize) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let values = guarded(py, || {
            let mut out = vec![0.0; self.inner.dims()];
            self.inner.evaluate_at(t, nu, &mut out)?;
            Ok(out)
        })?;
        Ok(PyArray1::from_vec(py, values))
    }

    /// The nu-th derivative at a C-contiguous float64 array of times. Shape `t.shape` when
    /// `vector` is false (1-D movements), else `t.shape + (dims,)`.
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        t: PyReadonlyArrayDyn<'py, f64>,
        nu: usize,
        vector: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let mut shape = t.shape().to_vec();
        if vector {
            shape.push(self.inner.dims());
        } else if self.inner.dims() != 1 {
            return Err(PyValueError::new_err("a multi-axis trajectory needs vector output"));
        }
        let times = t.as_slice()?;
        // SAFETY: every element is written by `evaluate_new` before the array is returned.
        let out = unsafe { PyArrayDyn::<f64>::new(py, shape, false) };
        {
            let slice = unsafe { out.as_slice_mut()? };
            let inner = &self.inner;
            let result = py.allow_threads(|| guarded_quiet(|| inner.evaluate_new(times, nu, slice)));
            result.map_err(PyValueError::new_err)?.map_err(|e| to_py_err(py, e))?;
        }
        Ok(out)
    }

    /// Like `evaluate`, writing into a preallocated C-contiguous float64 array `out` of
    /// t.size * dims elements.
    fn evaluate_into<'py>(
        &self,
        py: Python<'py>,
        t: PyReadonlyArrayDyn<'py, f64>,
        nu: usize,
        mut out: PyReadwriteArrayDyn<'py, f64>,
    ) -> PyResult<()> {
        let times = t.as_slice()?;
        let slice = out.as_slice_mut()?;
        if slice.len() != times.len() * self.inner.dims() {
            return Err(PyValueError::new_err(format!(
                "out must have t.size * dims = {} elements, got {}",
                times.len() * self.inner.dims(),
                slice.len()
            )));
        }
        let inner = &self.inner;
        let result = py.allow_threads(|| guarded_quiet(|| inner.evaluate(times, nu, slice)));
        result.map_err(PyValueError::new_err)?.map_err(|e| to_py_err(py, e))
    }
}

/// Register the Python subclass that fast paths instantiate (`reachplan.Trajectory`).
#[pyfunction]
fn _set_trajectory_class(py: Python<'_>, class: Bound<'_, PyType>) -> PyResult<()> {
    if !class.is_subclass_of::<PyTrajectory>()? {
        return Err(PyTypeError::new_err("the trajectory class must subclass CoreTrajectory"));
    }
    let _ = TRAJECTORY_CLASS.set(py, class.unbind());
    Ok(())
}

/// Catch a panic without the GIL (inside `allow_threads`), returning its message.
fn guarded_quiet<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f))
        .map_err(|_| "internal error in reachplan-core during evaluation (please report)".to_string())
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTrajectory>()?;
    m.add_function(wrap_pyfunction!(_set_trajectory_class, m)?)?;
    Ok(())
}

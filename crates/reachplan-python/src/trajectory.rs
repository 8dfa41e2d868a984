//! The trajectory objects every model returns: frozen compiled classes over the core's
//! trajectory (`reachplan.Trajectory`, and its subclasses `BoundaryTrajectory` and
//! `MinimumTimeTrajectory` that add the model's data). They hold the call's arguments as given
//! (for `parameters`, `repr` and pickling) and the canonical request (for equality).

use crate::arguments::{Argument, GivenArguments};
use smallvec::SmallVec;
use crate::convert;
use crate::errors::{guarded, guarded_without_gil, to_py_err, type_error};
use numpy::{PyArray1, PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::sync::GILOnceCell;
use pyo3::types::{PyBool, PyBytes, PyComplex, PyDict, PyFloat, PyInt, PyString, PyTuple};
use reachplan_core::request::{EffortKind, EffortRequest, Order};
use reachplan_core::{CoreError, Trajectory};
use crate::model_trajectories::{PyBoundaryTrajectory, PyBoundedEffortTrajectory, PyMinimumTimeTrajectory};
use std::sync::OnceLock;

/// Largest derivative order a Python int converts to (the core bounds it per profile:
/// polynomials take any order, other profiles a documented maximum).
pub const MAX_DERIVATIVE: usize = usize::MAX;

/// The model-specific data of a trajectory.
#[derive(Clone, Debug, PartialEq)]
pub enum Details {
    /// `minimum_effort` / `minimum_jerk`.
    Effort { order: Order, kind: EffortKind },
    /// `beta_profile(a, b)`.
    Beta { a: f64, b: f64 },
    /// `minimum_time`.
    MinimumTime { order: usize, max_control: SmallVec<[f64; 1]>, control_magnitude: SmallVec<[f64; 1]> },
    /// A model described by its criterion only (`bounded_effort`), with its canonical
    /// arguments as text for equality, and per axis its arcs (boundaries in s, kind names).
    Plain { criterion: String, key: String, arcs: Vec<(Vec<f64>, Vec<&'static str>)> },
    /// `minimum_effort` through via points (its canonical request for equality is rebuilt
    /// from the arguments when needed).
    Via {
        order: usize,
        /// Row-major (m, dims).
        via: Vec<f64>,
        via_times: Vec<f64>,
        segment_boundaries: Vec<f64>,
        optimal_times: bool,
        condition: f64,
    },
}

/// An immutable, callable trajectory (made by a model function, not directly).
///
/// Read-only attributes: `start_time`, `duration`, `end_time` (s), `start`, `end` (positions
/// at the two ends: floats for 1-D movements, else read-only arrays of shape (dims,)), `dims`,
/// `model` (the function that made it), `parameters` (its arguments as given) and `criterion`
/// (what `cost()` evaluates).
///
/// `traj(t, nu=0, *, out=None)` evaluates the nu-th time derivative (m/s**nu) at `t` (s, any
/// shape); NaN gives NaN; outside [start_time, end_time] the boundary state holds (position at
/// the nearest end, derivatives zero). The result is a float for a scalar `t` of a 1-D
/// movement, otherwise an array of shape `t.shape` (1-D movement) or `t.shape + (dims,)`;
/// `out`, a writeable C-contiguous float64 array of that shape, receives it instead (it may
/// share memory with `t`: the times are then copied first).
///
/// Trajectories are equal when made by the same model from equal canonical arguments; they
/// hash accordingly, copy as themselves and pickle by re-planning from their parameters.
#[pyclass(frozen, subclass, name = "Trajectory", module = "reachplan")]
pub struct PyTrajectory {
    /// Everything the object holds, in one allocation: the Python object stays small, so that
    /// making it moves a pointer rather than a few hundred bytes.
    state: Box<TrajectoryState>,
}

/// The contents of a [`PyTrajectory`] (its fields are reached through `Deref`).
pub struct TrajectoryState {
    pub inner: Trajectory,
    pub scalar: bool,
    pub details: Details,
    model: &'static str,
    names: &'static [&'static str],
    arguments: GivenArguments,
    peak: OnceLock<(f64, f64)>,
}

impl TrajectoryState {
    /// The state in its allocation, each field written in place (no copy of the whole value
    /// from the stack into the heap).
    #[inline(always)]
    fn boxed(
        inner: Trajectory,
        scalar: bool,
        details: Details,
        model: &'static str,
        names: &'static [&'static str],
        arguments: GivenArguments,
    ) -> Box<TrajectoryState> {
        let mut boxed = Box::<TrajectoryState>::new_uninit();
        let state = boxed.as_mut_ptr();
        // SAFETY: `state` points to the allocation of one `TrajectoryState`; every field is
        // written exactly once, through `addr_of_mut!` (no reference to uninitialised memory),
        // before `assume_init`.
        unsafe {
            std::ptr::addr_of_mut!((*state).inner).write(inner);
            std::ptr::addr_of_mut!((*state).scalar).write(scalar);
            std::ptr::addr_of_mut!((*state).details).write(details);
            std::ptr::addr_of_mut!((*state).model).write(model);
            std::ptr::addr_of_mut!((*state).names).write(names);
            std::ptr::addr_of_mut!((*state).arguments).write(arguments);
            std::ptr::addr_of_mut!((*state).peak).write(OnceLock::new());
            boxed.assume_init()
        }
    }
}

impl std::ops::Deref for PyTrajectory {
    type Target = TrajectoryState;

    #[inline(always)]
    fn deref(&self) -> &TrajectoryState {
        &self.state
    }
}


impl PyTrajectory {
    /// A trajectory of `model` called with `arguments` (named `names`), as the right class.
    pub fn create(
        py: Python<'_>,
        inner: Trajectory,
        scalar: bool,
        details: Details,
        model: &'static str,
        names: &'static [&'static str],
        arguments: impl IntoIterator<Item = impl Into<Argument>>,
    ) -> PyResult<PyObject> {
        let boundary = matches!(&details, Details::Effort { kind: EffortKind::Conditions { .. }, .. });
        let minimum_time = matches!(&details, Details::MinimumTime { .. });
        let arcs = matches!(&details, Details::Plain { arcs, .. } if !arcs.is_empty());
        let via = matches!(&details, Details::Via { .. });
        let base = PyTrajectory { state: TrajectoryState::boxed(inner, scalar, details, model, names, GivenArguments::from(arguments)) };
        if via {
            let class = PyClassInitializer::from(base).add_subclass(crate::via_points::PyViaPointTrajectory);
            return Ok(Py::new(py, class)?.into_any());
        }
        if boundary {
            return Ok(Py::new(py, PyClassInitializer::from(base).add_subclass(PyBoundaryTrajectory))?.into_any());
        }
        if minimum_time {
            return Ok(Py::new(py, PyClassInitializer::from(base).add_subclass(PyMinimumTimeTrajectory))?.into_any());
        }
        if arcs {
            return Ok(Py::new(py, PyClassInitializer::from(base).add_subclass(PyBoundedEffortTrajectory))?.into_any());
        }
        Ok(Py::new(py, base)?.into_any())
    }

    fn value_at(&self, py: Python<'_>, time: f64, nu: usize) -> PyResult<PyObject> {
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
        readonly(PyArray1::from_vec(py, values).into_any())
    }

    fn evaluate_array<'py>(&self, py: Python<'py>, times: &Bound<'py, PyArrayDyn<f64>>, nu: usize, out: Option<&Bound<'py, PyAny>>) -> PyResult<PyObject> {
        let mut shape = times.shape().to_vec();
        if !self.scalar {
            shape.push(self.inner.dims());
        }
        let inner = &self.inner;
        let Some(out) = out else {
            reachplan_core::error::require_sample_count("t", (times.len() as f64) * inner.dims() as f64).map_err(|e| to_py_err(py, e))?;
            let reader = times.readonly();
            let slice = reader.as_slice()?;
            // SAFETY: every element is written by `evaluate_new` before the array is returned.
            let array = unsafe { PyArrayDyn::<f64>::new(py, shape, false) };
            {
                let mut writer = array.readwrite();
                let target = writer.as_slice_mut()?;
                guarded_without_gil(py, || inner.evaluate_new(slice, nu, target))?;
            }
            if times.ndim() == 0 && self.scalar {
                return Ok(array.call_method0("item")?.unbind());
            }
            return Ok(array.into_any().unbind());
        };
        let requirement = format!("a writeable C-contiguous float64 array of shape {shape:?}");
        let Ok(array) = out.downcast::<PyArrayDyn<f64>>() else {
            return Err(to_py_err(py, CoreError::invalid("out", requirement, short(out))));
        };
        if array.shape() != shape.as_slice() || !array.is_c_contiguous() {
            return Err(to_py_err(py, CoreError::invalid("out", requirement, format!("an array of shape {:?}", array.shape()))));
        }
        let Ok(mut writer) = array.try_readwrite() else {
            return Err(to_py_err(py, CoreError::invalid("out", requirement, "a read-only array")));
        };
        let target = writer.as_slice_mut()?;
        // `out` may share memory with `t` (numpy's borrow check refuses the read then): the
        // times are copied first.
        match times.try_readonly() {
            Ok(reader) => {
                let source = reader.as_slice()?;
                guarded_without_gil(py, || inner.evaluate(source, nu, target))?;
            }
            Err(_) => {
                // SAFETY: `t` is a C-contiguous float64 array; it is copied before anything is
                // written into `out`.
                let copied = unsafe { times.as_slice()? }.to_vec();
                guarded_without_gil(py, || inner.evaluate(&copied, nu, target))?;
            }
        }
        Ok(out.clone().unbind())
    }

    /// The canonical form of the call (the core's request, as text): what equality and the
    /// hash compare. Rebuilt from the arguments as given when needed (not on the planning path).
    pub(crate) fn canonical(&self, py: Python<'_>) -> PyResult<String> {
        let argument = |name: &str| -> Bound<'_, PyAny> {
            let index = self.names.iter().position(|n| *n == name).expect("a parameter of the model");
            self.arguments.bind(py, index)
        };
        let optional = |name: &str, convert: &dyn Fn(&Bound<'_, PyAny>) -> PyResult<String>| -> PyResult<String> {
            let value = argument(name);
            if value.is_none() { Ok("None".into()) } else { convert(&value) }
        };
        let key = match self.model {
            "minimum_effort" | "minimum_jerk" if !matches!(&self.details, Details::Via { .. }) => {
                let order = if self.model == "minimum_jerk" { Order::Integer(3) } else { convert::order("order", &argument("order"))? };
                let request = EffortRequest {
                    start: convert::entry("start", &argument("start"))?,
                    end: convert::entry("end", &argument("end"))?,
                    duration: convert::real("duration", &argument("duration"))?,
                    order: order.canonical().unwrap_or(order),
                    initial: convert::state("initial", Some(&argument("initial")))?,
                    final_: convert::state("final", Some(&argument("final")))?,
                    start_time: convert::real("start_time", &argument("start_time"))?,
                };
                format!("{request:?}")
            }
            "minimum_effort" => crate::via_points::key(&crate::via_points::request(
                &argument("start"),
                &argument("end"),
                &argument("duration"),
                &argument("order"),
                &argument("initial"),
                &argument("final"),
                &argument("start_time"),
                &argument("via"),
                &argument("via_times"),
            )?),
            "beta_profile" | "minimum_time" => {
                let mut parts = Vec::new();
                for name in self.names {
                    parts.push(match *name {
                        "start" | "end" | "max_control" => optional(name, &|v| Ok(format!("{:?}", convert::values(name, v)?)))?,
                        "order" => format!("{:?}", convert::order(name, &argument(name))?),
                        _ => optional(name, &|v| Ok(format!("{:?}", convert::real(name, v)?)))?,
                    });
                }
                parts.join(";")
            }
            _ => match &self.details {
                Details::Plain { key, .. } => key.clone(),
                other => format!("{other:?}"),
            },
        };
        Ok(key.replace("-0.0", "0.0"))
    }

    fn kwargs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        for (index, name) in self.names.iter().enumerate() {
            dict.set_item(*name, self.arguments.bind(py, index))?;
        }
        Ok(dict)
    }

    fn criterion_text(&self) -> String {
        match &self.details {
            Details::Effort { order: Order::Real(a), .. } => {
                format!("1/2 int_0^T xdot^2 / (s (1 - s))^{} dt, s = t/T (the criterion I_s({a}, {a}) minimises)", a - 1.0)
            }
            Details::Effort { order: Order::Integer(n), kind: EffortKind::Conditions { .. }, .. } => format!(
                "1/2 int_0^T (d^{n} x / dt^{n})^2 dt + 1/2 sum of the boundary penalties w_i (x^(i) - target_i)^2 (eq. 26)"
            ),
            Details::Effort { order: Order::Integer(n), .. } => format!("1/2 int_0^T (d^{n} x / dt^{n})^2 dt"),
            Details::Beta { a, b } => format!(
                "1/2 int_0^T xdot^2 / (s^{} (1 - s)^{}) dt, s = t/T (the criterion I_s({a}, {b}) minimises)",
                a - 1.0,
                b - 1.0
            ),
            Details::MinimumTime { .. } => "T = int_0^T dt (the movement time, s)".to_string(),
            Details::Plain { criterion, .. } => criterion.clone(),
            Details::Via { order: n, .. } => format!(
                "1/2 int_0^T (d^{n} x / dt^{n})^2 dt (+ the boundary penalties of eq. 26), through the via points"
            ),
        }
    }

    fn peak(&self, py: Python<'_>) -> PyResult<(f64, f64)> {
        if let Some(peak) = self.peak.get() {
            return Ok(*peak);
        }
        let peak = match &self.details {
            // The symmetric bang-bang movement's speed rises on [0, T/2] (every order checked).
            Details::MinimumTime { .. } => {
                let middle = self.inner.start_time() + 0.5 * self.inner.duration();
                let mut velocity = vec![0.0; self.inner.dims()];
                guarded(py, || self.inner.evaluate_at(middle, 1, &mut velocity))?;
                (middle, velocity.iter().map(|v| v * v).sum::<f64>().sqrt())
            }
            _ => guarded(py, || reachplan_core::peak::peak_speed(&self.inner))?,
        };
        Ok(*self.peak.get_or_init(|| peak))
    }
}

fn short(value: &Bound<'_, PyAny>) -> String {
    let text = value.repr().map(|r| r.to_string()).unwrap_or_default();
    if text.chars().count() > 80 {
        format!("{}...", text.chars().take(77).collect::<String>())
    } else {
        text
    }
}

pub fn readonly(array: Bound<'_, PyAny>) -> PyResult<PyObject> {
    array.call_method1("setflags", (false,))?;
    Ok(array.unbind())
}

/// A derivative order argument: an integer >= 0 that fits `usize` (None is refused).
pub struct Derivative(pub usize);

impl<'py> FromPyObject<'py> for Derivative {
    fn extract_bound(value: &Bound<'py, PyAny>) -> PyResult<Self> {
        derivative(value).map(Derivative)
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

fn numpy(py: Python<'_>) -> PyResult<&Bound<'_, PyModule>> {
    static NUMPY: GILOnceCell<Py<PyModule>> = GILOnceCell::new();
    Ok(NUMPY.get_or_try_init(py, || -> PyResult<Py<PyModule>> { Ok(py.import("numpy")?.unbind()) })?.bind(py))
}

/// Times as a C-contiguous float64 array: real numbers only (no bools, strings, complex,
/// datetimes, objects or masked arrays).
pub fn times<'py>(name: &str, value: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let py = value.py();
    let requirement = "a real number or an array of real numbers";
    let refused = value.is_none()
        || value.is_instance_of::<PyString>()
        || value.is_instance_of::<PyBytes>()
        || value.is_instance_of::<PyBool>()
        || value.is_instance_of::<PyComplex>()
        || crate::convert::may_be_masked(value);
    if refused {
        return Err(type_error(name, requirement, &format!("{} of type {}", short(value), value.get_type().name()?)));
    }
    if let Ok(array) = value.downcast::<PyArrayDyn<f64>>() {
        if array.is_c_contiguous() {
            return Ok(array.clone());
        }
    }
    let array = numpy(py)?
        .call_method1("asarray", (value,))
        .map_err(|_| type_error(name, requirement, &short(value)))?;
    let kind = array.downcast::<PyUntypedArray>().map(|a| a.dtype().kind()).unwrap_or(b'O');
    if !matches!(kind, b'i' | b'u' | b'f') {
        return Err(type_error(name, requirement, &format!("{} (dtype kind {:?})", short(value), kind as char)));
    }
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", "float64")?;
    kwargs.set_item("order", "C")?;
    let converted = numpy(py)?.call_method("asarray", (array,), Some(&kwargs))?;
    Ok(converted.downcast_into::<PyArrayDyn<f64>>()?)
}

#[pymethods]
impl PyTrajectory {
    /// `traj(t, nu=0, *, out=None)`: the nu-th time derivative at `t` (s, any shape).
    #[pyo3(signature = (t, nu = Derivative(0), *, out = None))]
    fn __call__(&self, py: Python<'_>, t: &Bound<'_, PyAny>, nu: Derivative, out: Option<&Bound<'_, PyAny>>) -> PyResult<PyObject> {
        let nu = nu.0;
        let out = out.filter(|o| !o.is_none());
        if out.is_none() {
            if let Ok(float) = t.downcast::<PyFloat>() {
                return self.value_at(py, float.value(), nu);
            }
            if t.is_instance_of::<PyInt>() && !t.is_instance_of::<PyBool>() {
                return self.value_at(py, convert::real("t", t)?, nu);
            }
        }
        let array = times("t", t)?;
        self.evaluate_array(py, &array, nu, out)
    }

    /// Time of the start, s.
    #[getter]
    fn start_time(&self) -> f64 {
        self.inner.start_time()
    }

    /// Movement time T, s.
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration()
    }

    /// Time of the end, `start_time + duration`, s.
    #[getter]
    fn end_time(&self) -> f64 {
        self.inner.end_time()
    }

    /// Number of axes.
    #[getter]
    fn dims(&self) -> usize {
        self.inner.dims()
    }

    /// Whether this is a 1-D movement given by scalar positions (scalar outputs).
    #[getter]
    fn is_scalar(&self) -> bool {
        self.scalar
    }

    /// Name of the model function that made it.
    #[getter]
    pub(crate) fn model(&self) -> &'static str {
        self.model
    }

    /// The arguments of the model function, as given (a read-only mapping).
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        static PROXY: GILOnceCell<Py<PyAny>> = GILOnceCell::new();
        let proxy = PROXY.get_or_try_init(py, || -> PyResult<Py<PyAny>> { Ok(py.import("types")?.getattr("MappingProxyType")?.unbind()) })?;
        proxy.bind(py).call1((self.kwargs(py)?,))
    }

    /// What `cost()` evaluates, in words and symbols.
    #[getter]
    fn criterion(&self) -> String {
        self.criterion_text()
    }

    /// Position at `start_time` (float for 1-D movements, else a read-only array).
    #[getter]
    fn start(&self, py: Python<'_>) -> PyResult<PyObject> {
        self.value_at(py, self.inner.start_time(), 0)
    }

    /// Position at `end_time` (float for 1-D movements, else a read-only array).
    #[getter]
    fn end(&self, py: Python<'_>) -> PyResult<PyObject> {
        self.value_at(py, self.inner.end_time(), 0)
    }

    /// Straight-line distance between `start` and `end`.
    #[getter]
    fn distance(&self, py: Python<'_>) -> PyResult<f64> {
        let dims = self.inner.dims();
        let (mut a, mut b) = (vec![0.0; dims], vec![0.0; dims]);
        guarded(py, || {
            self.inner.evaluate_at(self.inner.start_time(), 0, &mut a)?;
            self.inner.evaluate_at(self.inner.end_time(), 0, &mut b)
        })?;
        Ok(a.iter().zip(&b).map(|(x, y)| (y - x) * (y - x)).sum::<f64>().sqrt())
    }

    /// The value of the criterion the model minimises (see `criterion`), exactly from the
    /// closed form or the polynomial coefficients (no quadrature), physical units.
    fn cost(&self, py: Python<'_>) -> PyResult<f64> {
        guarded(py, || self.inner.checked_cost())
    }

    /// Speed (norm of the velocity), m/s, of shape `t.shape`.
    fn speed<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<PyObject> {
        let array = times("t", t)?;
        let velocity = self.evaluate_array(py, &array, 1, None)?;
        let numpy = numpy(py)?;
        if self.scalar {
            return Ok(numpy.call_method1("abs", (velocity,))?.unbind());
        }
        let kwargs = PyDict::new(py);
        kwargs.set_item("axis", -1)?;
        Ok(numpy.getattr("linalg")?.call_method("norm", (velocity,), Some(&kwargs))?.unbind())
    }

    /// Largest speed over the movement, m/s.
    #[getter]
    fn peak_speed(&self, py: Python<'_>) -> PyResult<f64> {
        Ok(self.peak(py)?.1)
    }

    /// Time of the largest speed, s (absolute, like `start_time`).
    #[getter]
    fn peak_speed_time(&self, py: Python<'_>) -> PyResult<f64> {
        Ok(self.peak(py)?.0)
    }

    /// Velocity at `peak_speed_time` (float for 1-D movements), m/s.
    #[getter]
    fn peak_velocity(&self, py: Python<'_>) -> PyResult<PyObject> {
        let time = self.peak(py)?.0;
        self.value_at(py, time, 1)
    }

    /// Times from `start_time` to `end_time` at `rate` Hz; `end_time` is always the last
    /// sample. At most `reachplan.MAX_SAMPLES` samples (TooLargeError).
    fn sample_times<'py>(&self, py: Python<'py>, rate: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let rate = convert::real("rate", rate)?;
        let (start, duration) = (self.inner.start_time(), self.inner.duration());
        let values = guarded(py, || reachplan_core::sampling::sample_times(start, duration, rate))?;
        Ok(PyArray1::from_vec(py, values))
    }

    /// Samples at `rate` Hz: `{"time": (N,), "position": ..., "velocity": ..., ...}` up to
    /// `max_derivative` (arrays of shape (N,) or (N, dims)).
    #[pyo3(signature = (rate, *, max_derivative = None))]
    fn sample<'py>(&self, py: Python<'py>, rate: &Bound<'py, PyAny>, max_derivative: Option<&Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyDict>> {
        let highest = match max_derivative {
            None => 3,
            Some(value) => convert::count("max_derivative", value, 64)?,
        };
        let t = self.sample_times(py, rate)?;
        let table = PyDict::new(py);
        table.set_item("time", &t)?;
        let times = t.to_dyn().clone();
        for nu in 0..=highest {
            table.set_item(derivative_name(nu), self.evaluate_array(py, &times, nu, None)?)?;
        }
        Ok(table)
    }

    /// Samples at `rate` Hz as a pandas DataFrame: column `time` (s), then `position`,
    /// `velocity`, ... (1-D) or `position_x`, `position_y`, ...
    #[pyo3(signature = (rate, *, max_derivative = None))]
    fn to_dataframe<'py>(&self, py: Python<'py>, rate: &Bound<'py, PyAny>, max_derivative: Option<&Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
        let table = self.sample(py, rate, max_derivative)?;
        let columns = PyDict::new(py);
        let dims = self.inner.dims();
        const AXES: [&str; 3] = ["x", "y", "z"];
        for (name, values) in table.iter() {
            let name: String = name.extract()?;
            if self.scalar || name == "time" {
                columns.set_item(name, values)?;
                continue;
            }
            for d in 0..dims {
                let axis = if dims <= 3 { AXES[d].to_string() } else { d.to_string() };
                let column = values.get_item((py.Ellipsis(), d))?;
                columns.set_item(format!("{name}_{axis}"), column)?;
            }
        }
        py.import("pandas")?.getattr("DataFrame")?.call1((columns,))
    }

    /// Plot position, velocity, acceleration and jerk panels (see
    /// `reachplan.plotting.plot_trajectories`). Returns the matplotlib figure.
    #[pyo3(signature = (**kwargs))]
    fn plot<'py>(slf: &Bound<'py, Self>, kwargs: Option<&Bound<'py, PyDict>>) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let plotting = py.import("reachplan.plotting")?;
        plotting.getattr("plot_trajectories")?.call((vec![slf.clone()],), kwargs)
    }

    fn __eq__(&self, py: Python<'_>, other: &Bound<'_, PyAny>) -> PyResult<bool> {
        match other.downcast::<PyTrajectory>() {
            Ok(other) => {
                let other = other.get();
                Ok(self.model == other.model && self.canonical(py)? == other.canonical(py)?)
            }
            Err(_) => Ok(false),
        }
    }

    fn __hash__(&self, py: Python<'_>) -> PyResult<u64> {
        use std::hash::{Hash, Hasher};
        let mut hasher = std::collections::hash_map::DefaultHasher::new();
        self.model.hash(&mut hasher);
        self.canonical(py)?.hash(&mut hasher);
        Ok(hasher.finish())
    }

    /// Pickled as the model function and its arguments (re-planned when unpickled).
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let function = py.import("reachplan")?.getattr(self.model)?;
        let partial = py.import("functools")?.getattr("partial")?.call((function,), Some(&self.kwargs(py)?))?;
        Ok((partial, PyTuple::empty(py)))
    }

    fn __copy__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    fn __deepcopy__<'py>(slf: PyRef<'py, Self>, _memo: &Bound<'py, PyAny>) -> PyRef<'py, Self> {
        slf
    }

    fn __repr__(slf: &Bound<'_, Self>) -> PyResult<String> {
        let py = slf.py();
        let this = slf.get();
        let mut shown = Vec::with_capacity(this.names.len());
        for (index, name) in this.names.iter().enumerate() {
            shown.push(format!("{name}={}", this.arguments.bind(py, index).repr()?));
        }
        Ok(format!("<{} {}({})>", slf.get_type().name()?, this.model, shown.join(", ")))
    }
}

/// `position`, `velocity`, ... for nu = 0, 1, ...; `derivative_<nu>` beyond.
#[pyfunction]
pub fn derivative_name(nu: usize) -> String {
    const NAMES: [&str; 7] = ["position", "velocity", "acceleration", "jerk", "snap", "crackle", "pop"];
    NAMES.get(nu).map(|s| s.to_string()).unwrap_or_else(|| format!("derivative_{nu}"))
}

/// `value` as a C-contiguous float64 array of real numbers (ArgumentTypeError naming `name`
/// otherwise).
#[pyfunction]
fn as_real_array<'py>(name: &str, value: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    times(name, value)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTrajectory>()?;
    m.add_function(wrap_pyfunction!(as_real_array, m)?)?;
    m.add_class::<crate::model_trajectories::PyBoundaryTrajectory>()?;
    m.add_class::<crate::model_trajectories::PyMinimumTimeTrajectory>()?;
    m.add_class::<crate::model_trajectories::PyBoundedEffortTrajectory>()?;
    m.add_function(wrap_pyfunction!(derivative_name, m)?)?;
    Ok(())
}

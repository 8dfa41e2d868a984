//! Bindings of natural and weighted boundary conditions (paper Section III): the entry objects
//! `natural`, `weighted(...)`, `weighted_state(...)` (frozen values of the core's canonical
//! forms), weight normalisation, and many plans at once.

use crate::convert;
use crate::errors::{guarded, guarded_without_gil, to_py_err};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyFloat, PyList, PyTuple};
use reachplan_core::boundary::{self, BatchEntry, BatchPlan, BatchRequest};
use reachplan_core::request::{Entry, Values, Weight, WeightedState};
use reachplan_core::CoreError;

/// The natural (free) boundary entry: settled by the optimisation. One instance,
/// `reachplan.natural`.
#[pyclass(frozen, name = "Natural", module = "reachplan")]
pub struct PyNatural;

#[pymethods]
impl PyNatural {
    fn __repr__(&self) -> &'static str {
        "reachplan.natural"
    }

    fn __reduce__(&self) -> &'static str {
        "natural"
    }

    fn __copy__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    fn __deepcopy__<'py>(slf: PyRef<'py, Self>, _memo: &Bound<'py, PyAny>) -> PyRef<'py, Self> {
        slf
    }
}

/// Numbers given either as one value or as an array (per axis, or per plan in a batch).
#[derive(Clone, Debug, PartialEq)]
pub struct Numbers {
    pub values: Vec<f64>,
    pub scalar: bool,
}

impl Numbers {
    fn read(name: &str, value: &Bound<'_, PyAny>) -> PyResult<Numbers> {
        if let Ok(number) = convert::real(name, value) {
            return Ok(Numbers { values: vec![number], scalar: true });
        }
        let values = convert::values(name, value)?;
        Ok(Numbers { values: values.values.to_vec(), scalar: false })
    }

    fn to_object(&self, py: Python<'_>) -> PyResult<PyObject> {
        if self.scalar {
            return Ok(PyFloat::new(py, self.values[0]).into_any().unbind());
        }
        let array = PyArray1::from_vec(py, self.values.clone());
        array.call_method1("setflags", (false,))?;
        Ok(array.into_any().unbind())
    }

    fn as_values(&self) -> Values {
        if self.scalar {
            Values::scalar(self.values[0])
        } else {
            Values::vector(&self.values)
        }
    }
}

/// A soft boundary entry: the penalty `1/2 weight (x^(i) - target)^2` of criterion (26).
///
/// Build it with `reachplan.weighted`. Immutable; equal by value; pickles. Exactly one of
/// `weight` (physical) and `normalized_weight` (dimensionless `wbar`) is set, the other is None.
/// `target` and the weight are floats, or read-only arrays (per axis in `minimum_effort`, per
/// plan in `plan_batch`).
#[pyclass(frozen, name = "Weighted", module = "reachplan")]
pub struct PyWeighted {
    target: Numbers,
    weight: Numbers,
    normalized: bool,
}

impl PyWeighted {
    /// The core entry of this object in `minimum_effort` (scalar weight required).
    pub fn entry(&self, name: &str) -> PyResult<Entry> {
        if !self.weight.scalar {
            return Python::with_gil(|py| {
                Err(to_py_err(
                    py,
                    CoreError::invalid(&format!("{name}.weight"), "a single weight in minimum_effort (arrays of weights are for plan_batch)", format!("{:?}", self.weight.values)),
                ))
            });
        }
        let w = self.weight.values[0];
        Ok(Entry::Weighted {
            target: self.target.as_values(),
            weight: if self.normalized { Weight::Normalized(w) } else { Weight::Physical(w) },
        })
    }

    fn converted(&self, py: Python<'_>, order: &Bound<'_, PyAny>, derivative: &Bound<'_, PyAny>, duration: &Bound<'_, PyAny>, to_normalized: bool) -> PyResult<PyObject> {
        let order = convert::count("order", order, usize::MAX >> 1)?;
        let derivative = convert::count("derivative", derivative, usize::MAX >> 1)?;
        let duration = convert::real("duration", duration)?;
        let values = if self.normalized == to_normalized {
            guarded(py, || boundary::convert_weights(&self.weight.values, order, derivative, &[duration], to_normalized).map(|_| self.weight.values.clone()))?
        } else {
            guarded(py, || boundary::convert_weights(&self.weight.values, order, derivative, &[duration], to_normalized))?
        };
        Numbers { values, scalar: self.weight.scalar }.to_object(py)
    }

    fn batch_entry(&self) -> BatchEntry<'_> {
        BatchEntry::Weighted { target: &self.target.values, weight: &self.weight.values, normalized: self.normalized }
    }
}

#[pymethods]
impl PyWeighted {
    #[new]
    #[pyo3(signature = (target, weight = None, *, normalized_weight = None))]
    fn new(py: Python<'_>, target: &Bound<'_, PyAny>, weight: Option<&Bound<'_, PyAny>>, normalized_weight: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let weight = weight.filter(|w| !w.is_none());
        let normalized_weight = normalized_weight.filter(|w| !w.is_none());
        let (given, normalized, name) = match (weight, normalized_weight) {
            (Some(w), None) => (w, false, "weight"),
            (None, Some(w)) => (w, true, "normalized_weight"),
            (w, n) => {
                let got = if w.is_some() && n.is_some() { "both" } else { "neither" };
                return Err(to_py_err(
                    py,
                    CoreError::invalid("weight", "given, or else normalized_weight (exactly one of them)", got),
                ));
            }
        };
        let target = Numbers::read("target", target)?;
        let weight = Numbers::read(name, given)?;
        guarded(py, || {
            target.as_values().values.iter().try_for_each(|v| reachplan_core::error::require_finite("target", *v).map(|_| ()))?;
            weight.values.iter().try_for_each(|w| {
                let w = if normalized { Weight::Normalized(*w) } else { Weight::Physical(*w) };
                w.check(name).map(|_| ())
            })
        })?;
        Ok(PyWeighted { target, weight, normalized })
    }

    /// Desired value of the derivative (unit m/s**i): a float, or a read-only array.
    #[getter]
    fn target(&self, py: Python<'_>) -> PyResult<PyObject> {
        self.target.to_object(py)
    }

    /// Physical weight, or None when given as `normalized_weight`.
    #[getter]
    fn weight(&self, py: Python<'_>) -> PyResult<PyObject> {
        if self.normalized {
            Ok(py.None())
        } else {
            self.weight.to_object(py)
        }
    }

    /// Normalised weight `wbar`, or None when given as a physical `weight`.
    #[getter]
    fn normalized_weight(&self, py: Python<'_>) -> PyResult<PyObject> {
        if self.normalized {
            self.weight.to_object(py)
        } else {
            Ok(py.None())
        }
    }

    /// The normalised weight `wbar` of this entry for derivative `derivative` of a problem of
    /// order `order` and duration `duration` (s).
    fn normalized(&self, py: Python<'_>, order: &Bound<'_, PyAny>, derivative: &Bound<'_, PyAny>, duration: &Bound<'_, PyAny>) -> PyResult<PyObject> {
        self.converted(py, order, derivative, duration, true)
    }

    /// The physical weight of this entry (see `normalized`).
    fn physical(&self, py: Python<'_>, order: &Bound<'_, PyAny>, derivative: &Bound<'_, PyAny>, duration: &Bound<'_, PyAny>) -> PyResult<PyObject> {
        self.converted(py, order, derivative, duration, false)
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        match other.downcast::<PyWeighted>() {
            Ok(other) => {
                let other = other.get();
                self.target == other.target && self.weight == other.weight && self.normalized == other.normalized
            }
            Err(_) => false,
        }
    }

    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut hasher = std::collections::hash_map::DefaultHasher::new();
        for v in self.target.values.iter().chain(&self.weight.values) {
            (if *v == 0.0 { 0.0 } else { *v }).to_bits().hash(&mut hasher);
        }
        (self.target.scalar, self.weight.scalar, self.normalized).hash(&mut hasher);
        hasher.finish()
    }

    fn __repr__(&self) -> String {
        let show = |n: &Numbers| if n.scalar { format!("{:?}", n.values[0]) } else { format!("{:?}", n.values) };
        if self.normalized {
            format!("reachplan.weighted({}, normalized_weight={})", show(&self.target), show(&self.weight))
        } else {
            format!("reachplan.weighted({}, {})", show(&self.target), show(&self.weight))
        }
    }

    fn __reduce__(slf: &Bound<'_, Self>) -> PyResult<(PyObject, PyObject, PyObject)> {
        let py = slf.py();
        let this = slf.get();
        let class = slf.get_type().into_any().unbind();
        let target = this.target.to_object(py)?;
        let weight = this.weight.to_object(py)?;
        let (args, kwargs): (PyObject, PyObject) = if this.normalized {
            (PyTuple::new(py, [target, py.None()])?.into_any().unbind(), [("normalized_weight", weight)].into_py_dict(py)?.into_any().unbind())
        } else {
            (PyTuple::new(py, [target, weight])?.into_any().unbind(), pyo3::types::PyDict::new(py).into_any().unbind())
        };
        let functools = py.import("functools")?;
        let partial = functools.getattr("partial")?.call((class,), Some(kwargs.bind(py).downcast::<pyo3::types::PyDict>()?))?;
        Ok((partial.unbind(), args, py.None()))
    }
}

use pyo3::types::IntoPyDict;

/// A matrix weight over several derivative orders at one end (Sec. III, comment 1): the
/// penalty `1/2 (x_S - targets)^T W (x_S - targets)` over the orders `orders`. Build it with
/// `reachplan.weighted_state`. Immutable; equal by value; pickles.
#[pyclass(frozen, name = "WeightedState", module = "reachplan")]
pub struct PyWeightedState {
    pub state: WeightedState,
    target_shape: Vec<usize>,
}

#[pymethods]
impl PyWeightedState {
    /// `WeightedState(targets, matrix, orders, normalized)`: targets of shape (k,) or (k, dims),
    /// a k x k symmetric positive semi-definite matrix, k distinct orders (None: 1..k).
    #[new]
    #[pyo3(signature = (targets, matrix, orders, normalized))]
    fn new(py: Python<'_>, targets: &Bound<'_, PyAny>, matrix: &Bound<'_, PyAny>, orders: &Bound<'_, PyAny>, normalized: bool) -> PyResult<Self> {
        let rows: Vec<Bound<'_, PyAny>> = sequence("targets", targets)?;
        let mut target_values = Vec::with_capacity(rows.len());
        let mut width = None;
        for (r, row) in rows.iter().enumerate() {
            let values = convert::values(&format!("targets[{r}]"), row)?;
            width = Some(if values.broadcast { 0 } else { values.values.len() });
            target_values.push(values);
        }
        let k = target_values.len();
        let orders: Vec<usize> = if orders.is_none() {
            (1..=k).collect()
        } else {
            sequence("orders", orders)?
                .iter()
                .map(|o| convert::count("orders", o, usize::MAX >> 1))
                .collect::<PyResult<_>>()?
        };
        let matrix_rows = sequence("weight_matrix", matrix)?;
        let mut flat = Vec::with_capacity(k * k);
        for (r, row) in matrix_rows.iter().enumerate() {
            let values = convert::values(&format!("weight_matrix[{r}]"), row)?;
            flat.extend_from_slice(&values.values);
        }
        let state = WeightedState { orders, targets: target_values, matrix: flat, normalized };
        guarded(py, || boundary::check_weighted_state(&state))?;
        let target_shape = match width {
            Some(w) if w > 0 => vec![k, w],
            _ => vec![k],
        };
        Ok(PyWeightedState { state, target_shape })
    }

    /// Targets, shape (k,) or (k, dims), read-only.
    #[getter]
    fn targets<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let flat: Vec<f64> = self.state.targets.iter().flat_map(|t| t.values.iter().copied()).collect();
        let array = PyArray1::from_vec(py, flat).reshape(self.target_shape.clone())?;
        array.call_method1("setflags", (false,))?;
        Ok(array.into_any())
    }

    /// The weight matrix as given (physical, or normalised if `is_normalized`), read-only.
    #[getter]
    fn weight_matrix<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let k = self.state.orders.len();
        let array = PyArray1::from_vec(py, self.state.matrix.clone()).reshape([k, k])?;
        array.call_method1("setflags", (false,))?;
        Ok(array)
    }

    /// Derivative orders of the rows/columns (0 = position).
    #[getter]
    fn orders<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(py, &self.state.orders)
    }

    /// Whether `weight_matrix` is the normalised `Wbar`.
    #[getter]
    fn is_normalized(&self) -> bool {
        self.state.normalized
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        match other.downcast::<PyWeightedState>() {
            Ok(other) => self.state == other.get().state,
            Err(_) => false,
        }
    }

    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut hasher = std::collections::hash_map::DefaultHasher::new();
        self.state.orders.hash(&mut hasher);
        for v in &self.state.matrix {
            (if *v == 0.0 { 0.0 } else { *v }).to_bits().hash(&mut hasher);
        }
        hasher.finish()
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(PyObject, (PyObject, PyObject, PyObject, bool))> {
        let py = slf.py();
        let this = slf.get();
        let class = slf.get_type().into_any().unbind();
        Ok((
            class,
            (
                this.targets(py)?.unbind(),
                this.weight_matrix(py)?.into_any().unbind(),
                this.orders(py)?.into_any().unbind(),
                this.state.normalized,
            ),
        ))
    }
}

fn sequence<'py>(name: &str, value: &Bound<'py, PyAny>) -> PyResult<Vec<Bound<'py, PyAny>>> {
    if let Ok(list) = value.downcast::<PyList>() {
        return Ok(list.iter().collect());
    }
    if let Ok(tuple) = value.downcast::<PyTuple>() {
        return Ok(tuple.iter().collect());
    }
    if let Ok(array) = value.downcast::<PyUntypedArray>() {
        if array.ndim() >= 1 {
            return Ok(value.call_method0("tolist")?.downcast_into::<PyList>()?.iter().collect());
        }
    }
    Err(crate::errors::type_error(name, "a sequence or an array", &value.repr().map(|r| r.to_string()).unwrap_or_default()))
}

/// `wbar = weight * duration^(2 order - 1 - 2 derivative)` (or the inverse, `physical`), for
/// arrays of weights and durations (one of each, or one per element).
#[pyfunction]
fn convert_weights<'py>(
    py: Python<'py>,
    weights: PyReadonlyArray1<'py, f64>,
    order: &Bound<'py, PyAny>,
    derivative: &Bound<'py, PyAny>,
    durations: PyReadonlyArray1<'py, f64>,
    to_normalized: bool,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let order = convert::count("order", order, usize::MAX >> 1)?;
    let derivative = convert::count("derivative", derivative, usize::MAX >> 1)?;
    let (weights, durations) = (weights.as_slice()?, durations.as_slice()?);
    let values = guarded(py, || boundary::convert_weights(weights, order, derivative, durations, to_normalized))?;
    Ok(PyArray1::from_vec(py, values))
}

/// Many 1-D plans of one structure (internal; `reachplan.BoundaryBatch` wraps it).
#[pyclass(frozen, name = "CoreBatch", module = "reachplan._core")]
pub struct PyBatch {
    plan: BatchPlan,
}

#[pymethods]
impl PyBatch {
    #[getter]
    fn order(&self) -> usize {
        self.plan.order
    }

    /// The number of plans.
    #[getter]
    fn plans(&self) -> usize {
        self.plan.durations.len()
    }

    /// Bernstein coefficients, (plans, 2 order).
    #[getter]
    fn coefficients<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        PyArray1::from_slice(py, &self.plan.output.coefficients).reshape([self.plan.durations.len(), 2 * self.plan.order])
    }

    #[getter]
    fn duration<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.plan.durations)
    }

    #[getter]
    fn start_time<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.plan.start_times)
    }

    #[getter]
    fn cost<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.plan.output.cost)
    }

    #[getter]
    fn condition<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.plan.output.condition)
    }

    /// Normalised weights: a list of (entry name, array of one per plan).
    #[getter]
    fn boundary_weights<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        for (name, values) in &self.plan.weights {
            list.append((name.as_str(), PyArray1::from_slice(py, values)))?;
        }
        Ok(list)
    }

    /// The nu-th derivative of every plan at the times `t` (1-D float64): (plans, t.size).
    fn evaluate<'py>(&self, py: Python<'py>, t: PyReadonlyArray1<'py, f64>, nu: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let nu = convert::count("nu", nu, crate::trajectory::MAX_DERIVATIVE)?;
        let times = t.as_slice()?;
        let plan = &self.plan;
        let values = guarded_without_gil(py, || boundary::evaluate_batch_at(plan, times, nu))?;
        PyArray1::from_vec(py, values).reshape([plan.durations.len(), times.len()])
    }
}

/// One entry of a batch as the Python layer passes it: a float64 array (values), `natural`,
/// or a `Weighted`.
enum BatchItem {
    Values(Vec<f64>),
    Natural,
    Weighted(Py<PyWeighted>),
}

fn batch_item(py: Python<'_>, name: &str, value: &Bound<'_, PyAny>) -> PyResult<BatchItem> {
    if value.is_instance_of::<PyNatural>() {
        return Ok(BatchItem::Natural);
    }
    if let Ok(weighted) = value.downcast::<PyWeighted>() {
        return Ok(BatchItem::Weighted(weighted.clone().unbind()));
    }
    if value.is_instance_of::<PyWeightedState>() {
        return Err(to_py_err(py, CoreError::invalid(name, "a number, an array, natural or weighted(...) in plan_batch", "a weighted_state")));
    }
    Ok(BatchItem::Values(Numbers::read(name, value)?.values))
}

/// `plan_batch(order, durations, start_times, start entries, end entries)`: the entries of
/// each end are the position then derivatives 1, 2, ...
#[pyfunction]
fn plan_batch(
    py: Python<'_>,
    order: &Bound<'_, PyAny>,
    durations: &Bound<'_, PyAny>,
    start_times: &Bound<'_, PyAny>,
    start: &Bound<'_, PyList>,
    end: &Bound<'_, PyList>,
) -> PyResult<PyBatch> {
    let order = convert::count("order", order, usize::MAX >> 1)?;
    let durations = Numbers::read("duration", durations)?.values;
    let start_times = Numbers::read("start_time", start_times)?.values;
    let mut items: [Vec<BatchItem>; 2] = [Vec::new(), Vec::new()];
    for (s, (list, state)) in [(start, "initial"), (end, "final")].into_iter().enumerate() {
        for (i, value) in list.iter().enumerate() {
            let name = if i == 0 { (if s == 0 { "start" } else { "end" }).to_string() } else { format!("{state}[{}]", i - 1) };
            items[s].push(batch_item(py, &name, &value)?);
        }
    }
    let borrowed: Vec<Vec<PyRef<'_, PyWeighted>>> = items
        .iter()
        .map(|side| side.iter().filter_map(|item| if let BatchItem::Weighted(w) = item { Some(w.borrow(py)) } else { None }).collect())
        .collect();
    let mut entries: [Vec<BatchEntry<'_>>; 2] = [Vec::new(), Vec::new()];
    for s in 0..2 {
        let mut weighted = borrowed[s].iter();
        for item in &items[s] {
            entries[s].push(match item {
                BatchItem::Values(v) => BatchEntry::Value(v),
                BatchItem::Natural => BatchEntry::Natural,
                BatchItem::Weighted(_) => weighted.next().expect("one borrow per weighted entry").batch_entry(),
            });
        }
    }
    let [start_entries, end_entries] = entries;
    let request = BatchRequest { order, durations: &durations, start_times: &start_times, entries: [start_entries, end_entries] };
    let plan = guarded(py, || boundary::plan_batch_request(&request))?;
    Ok(PyBatch { plan })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyNatural>()?;
    m.add_class::<PyWeighted>()?;
    m.add_class::<PyWeightedState>()?;
    m.add_class::<PyBatch>()?;
    m.add("natural", Py::new(m.py(), PyNatural)?)?;
    m.add_function(wrap_pyfunction!(convert_weights, m)?)?;
    m.add_function(wrap_pyfunction!(plan_batch, m)?)?;
    m.add("BOUNDARY_CONDITION_LIMIT", boundary::CONDITION_LIMIT)?;
    Ok(())
}

//! Bindings of the natural and weighted boundary conditions (paper Section III).
//!
//! Condition kinds are passed as small integers: 0 fixed, 1 natural, 2 weighted.

use crate::errors::guarded;
use crate::trajectory::PyTrajectory;
use crate::minimum_effort::plain_number;
use numpy::{PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::GILOnceCell;
use pyo3::types::{PyDict, PyFloat, PyInt, PyList, PyString, PyTuple, PyType};
use pyo3::intern;
use reachplan_core::minimum_effort::MAX_ORDER;
use reachplan_core::boundary::{
    self, Condition, EndConditions, EndData, Kind, MatrixWeight, BatchInput,
};

/// (orders, weight matrix rows, targets rows (one per order, one value per axis)).
type MatrixArgument = (Vec<usize>, Vec<Vec<f64>>, Vec<Vec<f64>>);

fn condition(kind: u8, weight: f64) -> PyResult<Condition> {
    match kind {
        0 => Ok(Condition::Fixed),
        1 => Ok(Condition::Natural),
        2 => Ok(Condition::Weighted(weight)),
        other => Err(PyValueError::new_err(format!("unknown condition kind {other}"))),
    }
}

fn end_data(kinds: &[u8], weights: &[f64], values: Vec<Vec<f64>>, matrix: Option<MatrixArgument>) -> PyResult<EndData> {
    let conditions = kinds
        .iter()
        .zip(weights)
        .map(|(k, w)| condition(*k, *w))
        .collect::<PyResult<Vec<_>>>()?;
    let (matrix, matrix_targets) = match matrix {
        Some((orders, rows, targets)) => {
            let k = rows.len();
            let weight: Vec<f64> = if rows.iter().all(|r| r.len() == k) {
                rows.into_iter().flatten().collect()
            } else {
                // Wrong shape: let the core report the size.
                vec![f64::NAN; k * k + 1]
            };
            (Some(MatrixWeight { orders, weight }), targets)
        }
        None => (None, Vec::new()),
    };
    Ok(EndData { conditions: EndConditions { conditions, matrix }, values, matrix_targets })
}

/// Plan one movement; returns (trajectory, formulation name, condition estimate).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[pyo3(signature = (order, start_time, duration, start_kinds, start_weights, start_values, end_kinds, end_weights, end_values, start_matrix=None, end_matrix=None))]
fn boundary_plan(
    py: Python<'_>,
    order: usize,
    start_time: f64,
    duration: f64,
    start_kinds: Vec<u8>,
    start_weights: Vec<f64>,
    start_values: Vec<Vec<f64>>,
    end_kinds: Vec<u8>,
    end_weights: Vec<f64>,
    end_values: Vec<Vec<f64>>,
    start_matrix: Option<MatrixArgument>,
    end_matrix: Option<MatrixArgument>,
) -> PyResult<(PyTrajectory, String, f64)> {
    let start = end_data(&start_kinds, &start_weights, start_values, start_matrix)?;
    let end = end_data(&end_kinds, &end_weights, end_values, end_matrix)?;
    let plan = guarded(py, || boundary::plan(order, start_time, duration, &start, &end))?;
    Ok((PyTrajectory::wrap(plan.trajectory), plan.formulation.name().to_string(), plan.condition))
}

/// One 1-D plan from flat entry arrays (start orders then end orders); returns
/// (trajectory, formulation name, condition estimate).
#[pyfunction]
fn boundary_plan_scalar(
    py: Python<'_>,
    order: usize,
    start_time: f64,
    duration: f64,
    kinds_codes: Vec<u8>,
    weights: Vec<f64>,
    values: Vec<f64>,
) -> PyResult<(PyTrajectory, &'static str, f64)> {
    let kinds = kinds(&kinds_codes)?;
    let plan = guarded(py, || boundary::plan_scalar(order, start_time, duration, &kinds, &weights, &values))?;
    Ok((PyTrajectory::wrap(plan.trajectory), plan.formulation.name(), plan.condition))
}

fn kinds(codes: &[u8]) -> PyResult<Vec<Kind>> {
    codes
        .iter()
        .map(|c| match c {
            0 => Ok(Kind::Fixed),
            1 => Ok(Kind::Natural),
            2 => Ok(Kind::Weighted),
            other => Err(PyValueError::new_err(format!("unknown condition kind {other}"))),
        })
        .collect()
}

fn slices<'a>(arrays: &'a [PyReadonlyArray1<'_, f64>]) -> PyResult<Vec<&'a [f64]>> {
    arrays.iter().map(|a| Ok(a.as_slice()?)).collect()
}

/// Plan many 1-D movements of one structure; returns (coefficients (plans, 2n), cost,
/// condition).
#[pyfunction]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn boundary_plan_batch<'py>(
    py: Python<'py>,
    order: usize,
    start_kinds: Vec<u8>,
    end_kinds: Vec<u8>,
    durations: PyReadonlyArray1<'py, f64>,
    start_values: Vec<PyReadonlyArray1<'py, f64>>,
    end_values: Vec<PyReadonlyArray1<'py, f64>>,
    start_weights: Vec<PyReadonlyArray1<'py, f64>>,
    end_weights: Vec<PyReadonlyArray1<'py, f64>>,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>)> {
    let kinds_start = kinds(&start_kinds)?;
    let kinds_end = kinds(&end_kinds)?;
    let durations = durations.as_slice()?;
    let values = [slices(&start_values)?, slices(&end_values)?];
    let weights = [slices(&start_weights)?, slices(&end_weights)?];
    let output = py.allow_threads(|| {
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            boundary::plan_batch(&BatchInput {
                order,
                kinds: [&kinds_start, &kinds_end],
                durations,
                values: [&values[0], &values[1]],
                weights: [&weights[0], &weights[1]],
            })
        }))
    });
    let output = match output {
        Ok(result) => guarded(py, || result)?,
        Err(_) => guarded(py, || -> reachplan_core::Result<_> { panic!("panic in plan_batch") })?,
    };
    let count = durations.len();
    let width = if count == 0 { 2 * order } else { output.coefficients.len() / count };
    let coefficients = numpy::ndarray::Array2::from_shape_vec((count, width), output.coefficients)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok((
        PyArray2::from_owned_array(py, coefficients),
        PyArray1::from_vec(py, output.cost),
        PyArray1::from_vec(py, output.condition),
    ))
}

/// Evaluate many Bernstein plans at normalised times: (plans, len(s)).
#[pyfunction]
fn boundary_evaluate_batch<'py>(
    py: Python<'py>,
    coefficients: PyReadonlyArray2<'py, f64>,
    durations: PyReadonlyArray1<'py, f64>,
    fraction: PyReadonlyArray1<'py, f64>,
    nu: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let shape = coefficients.shape().to_vec();
    let coefficients = coefficients.as_slice()?.to_vec();
    let durations = durations.as_slice()?.to_vec();
    let fraction = fraction.as_slice()?.to_vec();
    let degree = shape[1].saturating_sub(1);
    let values = py
        .allow_threads(|| std::panic::catch_unwind(|| boundary::evaluate_batch(&coefficients, degree, &durations, &fraction, nu)))
        .map_err(|_| PyValueError::new_err("internal error in reachplan-core during evaluation (please report)"))?;
    let values = guarded(py, || values)?;
    let array = numpy::ndarray::Array2::from_shape_vec((shape[0], fraction.len()), values)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(PyArray2::from_owned_array(py, array))
}


// ------------------------------------------------------------------------------ fast path

/// The Python objects the compiled fast path recognises, registered by
/// `reachplan.boundary` (`_set_boundary_classes`).
struct BoundaryClasses {
    natural: Py<PyAny>,
    weighted: Py<PyType>,
    trajectory: Py<PyType>,
}

static BOUNDARY_CLASSES: GILOnceCell<BoundaryClasses> = GILOnceCell::new();

/// Register `reachplan.natural`, `reachplan.Weighted` and `reachplan.BoundaryTrajectory`
/// (a subclass of CoreTrajectory with the slots `_boundary_weights`, `_formulation`,
/// `_condition`) for the compiled fast path of `minimum_effort`.
#[pyfunction]
fn _set_boundary_classes(
    py: Python<'_>,
    natural: Bound<'_, PyAny>,
    weighted: Bound<'_, PyType>,
    trajectory: Bound<'_, PyType>,
) -> PyResult<()> {
    if !trajectory.is_subclass_of::<PyTrajectory>()? {
        return Err(PyTypeError::new_err("the boundary trajectory class must subclass CoreTrajectory"));
    }
    let _ = BOUNDARY_CLASSES.set(
        py,
        BoundaryClasses { natural: natural.unbind(), weighted: weighted.unbind(), trajectory: trajectory.unbind() },
    );
    Ok(())
}


/// An exact Python float's value (the `type(x) is float` tests of `reachplan.boundary`).
fn exact_float(value: &Bound<'_, PyAny>) -> Option<f64> {
    if value.is_exact_instance_of::<PyFloat>() {
        value.downcast::<PyFloat>().ok().map(|v| v.value())
    } else {
        None
    }
}

/// `x ** y` as Python's float power computes it (C `pow`), or None where Python raises
/// (overflow to infinity).
fn python_power(x: f64, y: f64) -> Option<f64> {
    let value = x.powf(y);
    value.is_finite().then_some(value)
}

/// Entry names per order: "start"/"end" for the positions, "initial[k]"/"final[k]" for
/// derivative k + 1 (interned once).
fn entry_name(py: Python<'_>, side: usize, i: usize) -> Py<PyString> {
    static NAMES: GILOnceCell<Vec<[Py<PyString>; 2]>> = GILOnceCell::new();
    let names = NAMES.get_or_init(py, || {
        (0..MAX_ORDER)
            .map(|i| {
                let name = |side: usize| {
                    let text = match (side, i) {
                        (0, 0) => "start".to_string(),
                        (1, 0) => "end".to_string(),
                        (0, _) => format!("initial[{}]", i - 1),
                        _ => format!("final[{}]", i - 1),
                    };
                    PyString::intern(py, &text).unbind()
                };
                [name(0), name(1)]
            })
            .collect()
    });
    names[i][side].clone_ref(py)
}

/// The criterion text of `reachplan.boundary._criterion(n)` (created once per order).
fn criterion_text(py: Python<'_>, n: usize) -> Py<PyAny> {
    static TEXTS: GILOnceCell<Vec<Py<PyAny>>> = GILOnceCell::new();
    let texts = TEXTS.get_or_init(py, || {
        (0..=MAX_ORDER)
            .map(|n| {
                PyString::new(
                    py,
                    &format!(
                        "1/2 int_0^T (d^{n} x / dt^{n})^2 dt + 1/2 sum of the boundary penalties \
                         w_i (x^(i) - target_i)^2 (eq. 26)"
                    ),
                )
                .into_any()
                .unbind()
            })
            .collect()
    });
    texts[n].clone_ref(py)
}

/// Set a slot of a fresh instance, bypassing the class's immutability `__setattr__` (what
/// `object.__setattr__` does in `BoundaryTrajectory.__init__`).
fn set_slot(object: &Bound<'_, PyAny>, name: &Bound<'_, PyString>, value: &Bound<'_, PyAny>) -> PyResult<()> {
    // SAFETY: three valid object pointers, the GIL held.
    let status = unsafe { pyo3::ffi::PyObject_GenericSetAttr(object.as_ptr(), name.as_ptr(), value.as_ptr()) };
    if status < 0 {
        return Err(PyErr::fetch(object.py()));
    }
    Ok(())
}

/// The compiled fast path of `minimum_effort` with natural / weighted boundary conditions:
/// a 1-D problem whose entries (start, end and the `initial` / `final` lists or tuples) are
/// plain numbers, `reachplan.natural` or `reachplan.Weighted` objects with scalar float
/// targets and weights, at least one of them natural or weighted. It computes exactly what
/// `reachplan.boundary.plan` computes for such a call (the same weight conversions, the same
/// core call, the same BoundaryTrajectory with the same parameters, criterion and
/// boundary_weights); None for anything else, which the validating Python path handles.
#[allow(clippy::too_many_arguments)]
pub fn fast_plan(
    py: Python<'_>,
    start: &Bound<'_, PyAny>,
    end: &Bound<'_, PyAny>,
    duration: &Bound<'_, PyAny>,
    order: Option<&Bound<'_, PyAny>>,
    initial: Option<&Bound<'_, PyAny>>,
    final_: Option<&Bound<'_, PyAny>>,
    start_time: Option<&Bound<'_, PyAny>>,
) -> PyResult<Option<Py<PyAny>>> {
    let Some(classes) = BOUNDARY_CLASSES.get(py) else { return Ok(None) };
    let Some(t) = plain_number(duration) else { return Ok(None) };
    if t <= 0.0 {
        return Ok(None);
    }
    let t0 = match start_time {
        None => 0.0,
        Some(value) => match plain_number(value) {
            Some(v) => v,
            None => return Ok(None),
        },
    };
    let n = match order {
        None => 3,
        Some(value) if value.is_exact_instance_of::<PyInt>() => match value.extract::<usize>() {
            Ok(n) if (1..=MAX_ORDER).contains(&n) => n,
            _ => return Ok(None),
        },
        Some(_) => return Ok(None),
    };
    // The derivative lists (exact list or tuple, at most n - 1 entries; None = at rest).
    let mut states: [Option<Bound<'_, PyAny>>; 2] = [None, None];
    for (slot, state) in states.iter_mut().zip([initial, final_]) {
        match state {
            None => {}
            Some(value) if value.is_none() => {}
            Some(value) if value.is_exact_instance_of::<PyList>() || value.is_exact_instance_of::<PyTuple>() => {
                if value.len()? > n - 1 {
                    return Ok(None);
                }
                *slot = Some(value.clone());
            }
            Some(_) => return Ok(None),
        }
    }
    let size = 2 * n;
    let mut kinds = Vec::with_capacity(size);
    let mut weights = Vec::with_capacity(size);
    let mut values = Vec::with_capacity(size);
    let normalized = PyDict::new(py);
    let mut soft_or_free = false;
    let natural = classes.natural.bind(py);
    let weighted_class = classes.weighted.bind(py);
    for (side, position) in [start, end].into_iter().enumerate() {
        let entries = states[side].as_ref();
        let count = match entries {
            Some(list) => list.len()?,
            None => 0,
        };
        for i in 0..n {
            let item;
            let value = if i == 0 {
                position
            } else if i <= count {
                let list = entries.unwrap();
                item = match list.downcast::<PyList>() {
                    Ok(list) => list.get_item(i - 1)?,
                    Err(_) => list.get_item(i - 1)?,
                };
                &item
            } else {
                kinds.push(Kind::Fixed);
                weights.push(0.0);
                values.push(0.0);
                continue;
            };
            if let Some(number) = plain_number(value) {
                kinds.push(Kind::Fixed);
                weights.push(0.0);
                values.push(number);
            } else if value.is(natural) {
                kinds.push(Kind::Natural);
                weights.push(0.0);
                values.push(0.0);
                soft_or_free = true;
            } else if value.get_type().is(weighted_class) {
                let Some(target) = exact_float(&value.getattr(intern!(py, "_target"))?) else { return Ok(None) };
                if !target.is_finite() {
                    return Ok(None);
                }
                let exponent = (2 * n - 1 - 2 * i) as f64;
                let (weight, wbar) = if let Some(weight) = exact_float(&value.getattr(intern!(py, "_weight"))?) {
                    let wbar = if weight == 0.0 || weight == f64::INFINITY {
                        weight
                    } else {
                        let Some(power) = python_power(t, exponent) else { return Ok(None) };
                        weight * power
                    };
                    (weight, wbar)
                } else if let Some(wbar) = exact_float(&value.getattr(intern!(py, "_normalized_weight"))?) {
                    let weight = if wbar == 0.0 || wbar == f64::INFINITY {
                        wbar
                    } else {
                        let Some(power) = python_power(t, -exponent) else { return Ok(None) };
                        wbar * power
                    };
                    (weight, wbar)
                } else {
                    return Ok(None);
                };
                kinds.push(Kind::Weighted);
                weights.push(weight);
                values.push(target);
                normalized.set_item(entry_name(py, side, i), wbar)?;
                soft_or_free = true;
            } else {
                return Ok(None);
            }
        }
    }
    if !soft_or_free {
        // Plain numbers only: the boundary-states path of minimum_effort.
        return Ok(None);
    }
    let plan = guarded(py, || boundary::plan_scalar(n, t0, t, &kinds, &weights, &values))?;
    let given = |value: Option<&Bound<'_, PyAny>>, default: Py<PyAny>| value.map_or(default, |v| v.clone().unbind());
    let parameters = vec![
        ("start", start.clone().unbind()),
        ("end", end.clone().unbind()),
        ("duration", duration.clone().unbind()),
        ("order", given(order, 3i64.into_pyobject(py)?.into_any().unbind())),
        ("initial", given(initial, py.None())),
        ("final", given(final_, py.None())),
        ("start_time", given(start_time, PyFloat::new(py, 0.0).into_any().unbind())),
    ];
    let model = intern!(py, "minimum_effort").clone().into_any().unbind();
    let trajectory = PyTrajectory::described(plan.trajectory, true, model, parameters, criterion_text(py, n));
    // `_set_boundary_classes` checked that the class subclasses CoreTrajectory.
    let object = trajectory.into_instance_of(py, Some(&classes.trajectory))?;
    let bound = object.bind(py);
    set_slot(bound, intern!(py, "_boundary_weights"), normalized.as_any())?;
    set_slot(bound, intern!(py, "_formulation"), PyString::intern(py, plan.formulation.name()).as_any())?;
    set_slot(bound, intern!(py, "_condition"), PyFloat::new(py, plan.condition).as_any())?;
    Ok(Some(object))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_set_boundary_classes, m)?)?;
    m.add_function(wrap_pyfunction!(boundary_plan, m)?)?;
    m.add_function(wrap_pyfunction!(boundary_plan_scalar, m)?)?;
    m.add_function(wrap_pyfunction!(boundary_plan_batch, m)?)?;
    m.add_function(wrap_pyfunction!(boundary_evaluate_batch, m)?)?;
    m.add("BOUNDARY_CONDITION_LIMIT", boundary::CONDITION_LIMIT)?;
    m.add("BOUNDARY_GOOD_CONDITION", boundary::GOOD_CONDITION)?;
    Ok(())
}

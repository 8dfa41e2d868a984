//! Bindings of the natural and weighted boundary conditions (paper Section III).
//!
//! Condition kinds are passed as small integers: 0 fixed, 1 natural, 2 weighted.

use crate::errors::guarded;
use crate::trajectory::PyTrajectory;
use numpy::{PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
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

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(boundary_plan, m)?)?;
    m.add_function(wrap_pyfunction!(boundary_plan_scalar, m)?)?;
    m.add_function(wrap_pyfunction!(boundary_plan_batch, m)?)?;
    m.add_function(wrap_pyfunction!(boundary_evaluate_batch, m)?)?;
    m.add("BOUNDARY_CONDITION_LIMIT", boundary::CONDITION_LIMIT)?;
    m.add("BOUNDARY_GOOD_CONDITION", boundary::GOOD_CONDITION)?;
    Ok(())
}

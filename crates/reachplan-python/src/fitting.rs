//! Bindings of the fitting kernels, of the Beta-family speed problem and of the superposition
//! of submovements (conversion only).

use crate::errors::{guarded, to_py_err};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use reachplan_core::fitting::{
    beta_speed_processed, split_rows, BetaShape, DisplacementLimits, BetaSpeedProblem, SpeedOperator, SubmovementKernel, Superposition,
    BETA_SPEED_PARAMETERS, BETA_SPEED_ROW,
};

/// A contiguous copy of a float64 array's values.
fn values_of(array: &PyReadonlyArray1<'_, f64>) -> Vec<f64> {
    array.as_slice().map(<[f64]>::to_vec).unwrap_or_else(|_| array.as_array().to_vec())
}

fn values_2d(array: &PyReadonlyArray2<'_, f64>) -> Vec<f64> {
    array.as_array().iter().copied().collect()
}

/// The preprocessing operator from its Python form (`sos` (k, 6) or None, `central`, `pad`),
/// or None when it does nothing.
fn operator(py: Python<'_>, sos: Option<PyReadonlyArray2<'_, f64>>, central: bool, pad: usize) -> PyResult<Option<SpeedOperator>> {
    let (sections, columns) = match &sos {
        None => (Vec::new(), 6),
        Some(array) => (values_2d(array), array.shape()[1]),
    };
    if sections.is_empty() && !central {
        return Ok(None);
    }
    SpeedOperator::from_rows(central, &sections, columns, pad).map(Some).map_err(|e| to_py_err(py, e))
}

/// Beta speed model v(t) = (L/T) f(s; a, b) and its Jacobian (N x 5: start_time, duration,
/// amplitude, a, b) at a float64 array of times; optionally passed through the preprocessing
/// operator (`central` difference, `sos` zero-phase filter with `pad` zeros; uniform times).
#[pyfunction]
#[pyo3(signature = (time, start_time, duration, amplitude, a, b, sos=None, central=false, pad=0))]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn beta_speed_profile<'py>(
    py: Python<'py>,
    time: PyReadonlyArray1<'py, f64>,
    start_time: f64,
    duration: f64,
    amplitude: f64,
    a: f64,
    b: f64,
    sos: Option<PyReadonlyArray2<'py, f64>>,
    central: bool,
    pad: usize,
) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>)> {
    let t = values_of(&time);
    let n = t.len();
    let op = operator(py, sos, central, pad)?;
    let (value, jacobian) = guarded(py, || {
        let mut rows = Vec::new();
        beta_speed_processed(&t, start_time, duration, amplitude, a, b, op.as_ref(), &mut rows)?;
        let mut value = vec![0.0; n];
        let mut jacobian = vec![0.0; n * BETA_SPEED_PARAMETERS];
        split_rows(&rows[..n * BETA_SPEED_ROW], &mut value, &mut jacobian);
        Ok((value, jacobian))
    })?;
    let jacobian = jacobian.into_pyarray(py).reshape([n, BETA_SPEED_PARAMETERS])?;
    Ok((value.into_pyarray(py), jacobian))
}

/// Apply the preprocessing operator to the columns of an (n, m) array: column 0 is a speed
/// (|.| taken, rows flipped where negative), the others its Jacobian.
#[pyfunction]
#[pyo3(signature = (values, sos=None, central=false, pad=0))]
fn apply_speed_operator<'py>(
    py: Python<'py>,
    values: PyReadonlyArray2<'py, f64>,
    sos: Option<PyReadonlyArray2<'py, f64>>,
    central: bool,
    pad: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (n, m) = (values.shape()[0], values.shape()[1]);
    let mut data = values_2d(&values);
    let op = operator(py, sos, central, pad)?;
    guarded(py, || {
        match &op {
            Some(op) => op.apply_to_speed(&mut data, n, m),
            None => Ok(()),
        }
    })?;
    Ok(data.into_pyarray(py).reshape([n, m])?)
}

/// I_s(a, b) at a float64 array of normalised times (clamped to [0, 1]).
#[pyfunction]
fn beta_position_profile<'py>(py: Python<'py>, s: PyReadonlyArray1<'py, f64>, a: f64, b: f64) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let s = values_of(&s);
    let out = guarded(py, || {
        let mut out = vec![0.0; s.len()];
        reachplan_core::fitting::beta_position_profile(&s, a, b, &mut out)?;
        Ok(out)
    })?;
    Ok(out.into_pyarray(py))
}

/// M^T applied to the columns of an (n, m) matrix, zero-padded by `pad + 2` rows on each side:
/// the zero-phase filter (`sos`, or none), then for speeds (`central`) the central difference
/// 0.5 (x[i+1] - x[i-1]). Returns (n + 2 pad + 4, m). For the noise covariance of the fit
/// (J^T M M^T J = G^T G).
#[pyfunction]
#[pyo3(signature = (matrix, sos, pad, central))]
fn noise_adjoint<'py>(
    py: Python<'py>,
    matrix: PyReadonlyArray2<'py, f64>,
    sos: Option<PyReadonlyArray2<'py, f64>>,
    pad: usize,
    central: bool,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (n, m) = (matrix.shape()[0], matrix.shape()[1]);
    let data = values_2d(&matrix);
    let pad = if sos.is_some() { pad } else { 0 };
    // `central = true` builds an operator even without sections (noise_adjoint takes its own
    // `central` flag); it is never None
    let op = operator(py, sos, true, pad)?;
    let out = guarded(py, || op.map(|op| op.noise_adjoint(&data, n, m, central)).transpose().map(Option::unwrap_or_default))?;
    let rows = n + 2 * (pad + 2);
    Ok(out.into_pyarray(py).reshape([rows, m])?)
}

/// The least-squares problem of a Beta-family speed fit (reachplan_core::fitting::speed_problem):
/// `residual(x)` and `jacobian(x)` are an optimizer's callbacks, `evaluate(x)` gives the model
/// speed and the Jacobian. `model` is "minimum_jerk", "minimum_effort" or "beta_profile";
/// `values` are all parameters (start_time, duration or end_time, amplitude, shape...), `free`
/// the indices of the varied ones (x).
#[pyclass(module = "reachplan._core", name = "BetaSpeedProblem")]
struct PyBetaSpeedProblem {
    problem: BetaSpeedProblem,
}

impl PyBetaSpeedProblem {
    fn evaluated(&mut self, py: Python<'_>, x: &Bound<'_, PyArray1<f64>>) -> PyResult<&BetaSpeedProblem> {
        // a copy of the optimizer's x (called once per evaluation: no borrow bookkeeping for a
        // copy, unlike a PyReadonlyArray)
        let x: Vec<f64> = x.to_vec().unwrap_or_else(|_| x.to_owned_array().to_vec());
        guarded(py, || self.problem.evaluate(&x))?;
        Ok(&self.problem)
    }
}

#[pymethods]
impl PyBetaSpeedProblem {
    #[new]
    #[pyo3(signature = (model, time, observed, usable, sos, central, pad, values, free, use_end))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        model: &str,
        time: PyReadonlyArray1<'_, f64>,
        observed: PyReadonlyArray1<'_, f64>,
        usable: Option<PyReadonlyArray1<'_, bool>>,
        sos: Option<PyReadonlyArray2<'_, f64>>,
        central: bool,
        pad: usize,
        values: Vec<f64>,
        free: Vec<usize>,
        use_end: bool,
    ) -> PyResult<Self> {
        let mask = usable.as_ref().map(|m| m.as_array().to_vec());
        let operator = operator(py, sos, central, pad)?;
        let (time, observed) = (values_of(&time), values_of(&observed));
        let problem = guarded(py, || {
            let shape = BetaShape::from_model(model)?;
            BetaSpeedProblem::new(time, observed, mask.as_deref(), operator, values, free, shape, use_end)
        })?;
        Ok(PyBetaSpeedProblem { problem })
    }

    /// Model speed minus observed speed at the usable samples, shape (n,).
    fn residual<'py>(&mut self, py: Python<'py>, x: Bound<'py, PyArray1<f64>>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(self.evaluated(py, &x)?.residual().into_pyarray(py))
    }

    /// Jacobian of the residual in the varied parameters, shape (n, len(free)).
    fn jacobian<'py>(&mut self, py: Python<'py>, x: Bound<'py, PyArray1<f64>>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let problem = self.evaluated(py, &x)?;
        let shape = [problem.samples(), problem.free_count()];
        Ok(problem.jacobian().to_vec().into_pyarray(py).reshape(shape)?)
    }

    /// (model speed (n,), Jacobian (n, len(free))) at x.
    #[allow(clippy::type_complexity)]
    fn evaluate<'py>(&mut self, py: Python<'py>, x: Bound<'py, PyArray1<f64>>) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>)> {
        let problem = self.evaluated(py, &x)?;
        let shape = [problem.samples(), problem.free_count()];
        let jacobian = problem.jacobian().to_vec().into_pyarray(py).reshape(shape)?;
        Ok((problem.speed().to_vec().into_pyarray(py), jacobian))
    }
}

/// The superposition layout of `kernel` ("minimum_jerk", "minimum_effort", "beta") in `dims`
/// dimensions with `count` submovements.
fn superposition(kernel: &str, dims: usize, count: usize) -> reachplan_core::Result<Superposition> {
    Superposition::new(SubmovementKernel::from_name(kernel)?, dims, count)
}

/// The `nu`-th derivative (0, 1, 2) of a superposition of `count` submovements at `time`,
/// shape (N, dims) (reachplan_core::fitting::submovements, parameter layout there).
#[pyfunction]
#[pyo3(signature = (time, kernel, dims, count, params, nu=0))]
fn superposition_evaluate<'py>(
    py: Python<'py>,
    time: PyReadonlyArray1<'py, f64>,
    kernel: &str,
    dims: usize,
    count: usize,
    params: Vec<f64>,
    nu: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let t = values_of(&time);
    let out = guarded(py, || superposition(kernel, dims, count)?.evaluate(&t, &params, nu))?;
    Ok(out.into_pyarray(py).reshape([t.len(), dims])?)
}

/// Positions (N, dims) of a superposition at finite `time` and their Jacobian in the
/// parameters, shape (N dims, parameters) (row i dims + j: axis j of sample i).
#[pyfunction]
#[allow(clippy::type_complexity)]
fn superposition_jacobian<'py>(
    py: Python<'py>,
    time: PyReadonlyArray1<'py, f64>,
    kernel: &str,
    dims: usize,
    count: usize,
    params: Vec<f64>,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>)> {
    let t = values_of(&time);
    let (value, jacobian, p) = guarded(py, || {
        let layout = superposition(kernel, dims, count)?;
        let p = layout.parameter_count();
        let mut value = vec![0.0; t.len() * dims];
        let mut jacobian = vec![0.0; t.len() * dims * p];
        layout.position_jacobian(&t, &params, &mut value, &mut jacobian)?;
        Ok((value, jacobian, p))
    })?;
    let value = value.into_pyarray(py).reshape([t.len(), dims])?;
    Ok((value, jacobian.into_pyarray(py).reshape([t.len() * dims, p])?))
}

/// The variable projection of a superposition (reachplan_core::fitting::projection) at the
/// nonlinear parameters `nonlinear` (per submovement onset, duration, shape...), for the
/// observed positions (N, dims) at finite `time`: (projected residual (N dims,), its Jacobian
/// (N dims, len(nonlinear)), the full parameter vector with the least-squares x0 and D, the
/// rank of the basis matrix, the number of displacement components beyond `limit`). With
/// `limit` (one per axis) and `weight`, K dims penalty rows follow the residual rows.
#[pyfunction]
#[pyo3(signature = (time, observed, kernel, count, nonlinear, limit=None, weight=1.0))]
#[allow(clippy::type_complexity, clippy::too_many_arguments)]
fn superposition_projection<'py>(
    py: Python<'py>,
    time: PyReadonlyArray1<'py, f64>,
    observed: PyReadonlyArray2<'py, f64>,
    kernel: &str,
    count: usize,
    nonlinear: Vec<f64>,
    limit: Option<Vec<f64>>,
    weight: f64,
) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<f64>>, usize, usize)> {
    let t = values_of(&time);
    let dims = observed.shape()[1];
    let y = values_2d(&observed);
    let projection = guarded(py, || {
        let limits = limit.as_deref().map(|limit| DisplacementLimits { limit, weight });
        superposition(kernel, dims, count)?.project(&t, &y, &nonlinear, limits)
    })?;
    let rows = projection.residual.len();
    let q = nonlinear.len();
    Ok((
        projection.residual.into_pyarray(py),
        projection.jacobian.into_pyarray(py).reshape([rows, q])?,
        projection.params.into_pyarray(py),
        projection.rank,
        projection.violations,
    ))
}

/// Per submovement (peak time, s; peak speed, units/s), shape (count, 2).
#[pyfunction]
fn superposition_peaks<'py>(py: Python<'py>, kernel: &str, dims: usize, count: usize, params: Vec<f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let peaks = guarded(py, || superposition(kernel, dims, count)?.peaks(&params))?;
    let flat: Vec<f64> = peaks.iter().flat_map(|&(t, v)| [t, v]).collect();
    Ok(flat.into_pyarray(py).reshape([count, 2])?)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(superposition_evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(superposition_jacobian, m)?)?;
    m.add_function(wrap_pyfunction!(superposition_peaks, m)?)?;
    m.add_function(wrap_pyfunction!(superposition_projection, m)?)?;
    m.add("MAX_FITTED_SHAPE", reachplan_core::fitting::submovements::MAX_FITTED_SHAPE)?;
    m.add_function(wrap_pyfunction!(noise_adjoint, m)?)?;
    m.add_class::<PyBetaSpeedProblem>()?;
    m.add_function(wrap_pyfunction!(beta_position_profile, m)?)?;
    m.add_function(wrap_pyfunction!(beta_speed_profile, m)?)?;
    m.add_function(wrap_pyfunction!(apply_speed_operator, m)?)?;
    Ok(())
}

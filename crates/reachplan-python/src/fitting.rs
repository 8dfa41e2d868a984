//! Bindings of the fitting kernels (model values and analytic Jacobians over sample arrays).

use crate::errors::guarded;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;
use numpy::{PyReadonlyArray2, PyUntypedArrayMethods};
use reachplan_core::fitting_kernels::{
    beta_speed_processed, split_rows, SpeedOperator, BETA_SPEED_PARAMETERS, BETA_SPEED_ROW,
};
use reachplan_core::CoreError;

fn operator(sos: Option<PyReadonlyArray2<'_, f64>>, central: bool, pad: usize) -> PyResult<Option<SpeedOperator>> {
    let sections = match sos {
        None => Vec::new(),
        Some(array) => {
            if array.shape()[1] != 6 {
                return Err(pyo3::exceptions::PyValueError::new_err("sos must have shape (k, 6)"));
            }
            let view = array.as_array();
            view.rows().into_iter().map(|r| [r[0], r[1], r[2], r[3], r[4], r[5]]).collect()
        }
    };
    if sections.is_empty() && !central {
        return Ok(None);
    }
    Ok(Some(SpeedOperator::new(central, sections, pad).map_err(|e| {
        pyo3::exceptions::PyValueError::new_err(e.message())
    })?))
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
    let t = time.as_slice()?;
    let n = t.len();
    let op = operator(sos, central, pad)?;
    let (value, jacobian) = guarded(py, || {
        let mut rows = Vec::new();
        beta_speed_processed(t, start_time, duration, amplitude, a, b, op.as_ref(), &mut rows)?;
        let mut value = vec![0.0; n];
        let mut jacobian = vec![0.0; n * BETA_SPEED_PARAMETERS];
        split_rows(&rows[..n * BETA_SPEED_ROW], &mut value, &mut jacobian);
        Ok((value, jacobian))
    })?;
    let jacobian = jacobian.into_pyarray(py).reshape([n, BETA_SPEED_PARAMETERS])?;
    Ok((value.into_pyarray(py), jacobian))
}

/// Apply the preprocessing operator to the columns of a C-contiguous (n, m) array: column 0 is
/// a speed (|.| taken, rows flipped where negative), the others its Jacobian.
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
    let mut data = values.as_array().iter().copied().collect::<Vec<f64>>();
    let op = operator(sos, central, pad)?;
    guarded(py, || {
        if let Some(op) = &op {
            op.apply_to_speed(&mut data, n, m);
        }
        Ok(())
    })?;
    Ok(data.into_pyarray(py).reshape([n, m])?)
}

/// I_s(a, b) at a float64 array of normalised times (clamped to [0, 1]).
#[pyfunction]
fn beta_position_profile<'py>(
    py: Python<'py>,
    s: PyReadonlyArray1<'py, f64>,
    a: f64,
    b: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let s = s.as_slice()?;
    let out = guarded(py, || {
        let mut out = vec![0.0; s.len()];
        reachplan_core::fitting_kernels::beta_position_profile(s, a, b, &mut out)?;
        Ok(out)
    })?;
    Ok(out.into_pyarray(py))
}

/// The zero-phase filter alone (no difference, no |.|) on the columns of a C-contiguous (n, m)
/// array (for the noise covariance: the filter is its own adjoint).
#[pyfunction]
fn apply_filter<'py>(
    py: Python<'py>,
    values: PyReadonlyArray2<'py, f64>,
    sos: PyReadonlyArray2<'py, f64>,
    pad: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (n, m) = (values.shape()[0], values.shape()[1]);
    let mut data = values.as_array().iter().copied().collect::<Vec<f64>>();
    let op = operator(Some(sos), false, pad)?;
    guarded(py, || {
        if let Some(op) = &op {
            op.apply(&mut data, n, m);
        }
        Ok(())
    })?;
    Ok(data.into_pyarray(py).reshape([n, m])?)
}

/// M^T applied to the columns of a C-contiguous (n, m) matrix, zero-padded by `pad + 2` rows
/// on each side: the zero-phase filter (`sos`, or none), then for speeds (`central`) the
/// central difference 0.5 (x[i+1] - x[i-1]). Returns (n + 2 pad + 4, m). For the noise
/// covariance of the fit (J^T M M^T J = G^T G).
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
    let data = matrix.as_array().iter().copied().collect::<Vec<f64>>();
    let pad = if sos.is_some() { pad } else { 0 };
    let op = operator(sos, true, pad)?.expect("central operator");
    let out = guarded(py, || Ok(op.noise_adjoint(&data, n, m, central)))?;
    let rows = n + 2 * (pad + 2);
    Ok(out.into_pyarray(py).reshape([rows, m])?)
}

/// The least-squares problem of a Beta-family speed fit, evaluated in the core: model speed
/// (passed through the preprocessing operator) at the usable samples of a uniform grid, its
/// residual against the observed speed and the Jacobian of the free parameters. Its
/// `residual` and `jacobian` methods are the callbacks of scipy's MINPACK / least_squares
/// (no Python frame per evaluation); the last evaluation is cached (same x, bit for bit).
///
/// `values` are the internal parameters in order (start_time, duration or end_time,
/// amplitude, shape...), `free` the indices of the varied ones (x); `shape` is 0 for
/// minimum jerk (a = b = 3), 1 for a symmetric order (a = b = order), 2 for (a, b).
/// With `use_end` the duration is end_time - start_time and the start_time column is
/// d/dt0 - d/dT. With `soft`, parameters outside the model's domain give the speed
/// `fallback` everywhere and a zero Jacobian instead of an error.
#[pyclass(module = "reachplan._core")]
struct BetaSpeedProblem {
    time: Vec<f64>,
    observed: Vec<f64>,
    usable: Option<Vec<usize>>,
    operator: Option<SpeedOperator>,
    values: Vec<f64>,
    free: Vec<usize>,
    shape: u8,
    use_end: bool,
    fallback: f64,
    #[pyo3(get, set)]
    soft: bool,
    rows: Vec<f64>,
    last: Option<Vec<u64>>,
    speed: Vec<f64>,
    jacobian: Vec<f64>,
}

impl BetaSpeedProblem {
    fn update(&mut self, x: &[f64]) -> Result<(), CoreError> {
        if x.len() != self.free.len() {
            return Err(CoreError::invalid("x", "one value per free parameter", x.len() as f64));
        }
        let bits: Vec<u64> = x.iter().map(|v| v.to_bits()).collect();
        if self.last.as_ref() == Some(&bits) {
            return Ok(());
        }
        self.last = None;
        for (&i, &v) in self.free.iter().zip(x) {
            self.values[i] = v;
        }
        let v = &self.values;
        let duration = if self.use_end { v[1] - v[0] } else { v[1] };
        let (a, b) = match self.shape {
            0 => (3.0, 3.0),
            1 => (v[3], v[3]),
            _ => (v[3], v[4]),
        };
        let k = self.free.len();
        let count = self.observed.len();
        self.speed.clear();
        self.jacobian.clear();
        match beta_speed_processed(&self.time, v[0], duration, v[2], a, b,
                                   self.operator.as_ref(), &mut self.rows) {
            Ok(()) => {}
            Err(error) if self.soft => {
                let _ = error;
                self.speed.resize(count, self.fallback);
                self.jacobian.resize(count * k, 0.0);
                self.last = Some(bits);
                return Ok(());
            }
            Err(error) => return Err(error),
        }
        let rows = &self.rows;
        let (shape, use_end, free) = (self.shape, self.use_end, &self.free);
        let push = |row: &[f64], speed: &mut Vec<f64>, jacobian: &mut Vec<f64>| {
            speed.push(row[0]);
            // columns of the model parameters: start_time, duration, amplitude, shape...
            for &q in free {
                let column = |q: usize| -> f64 {
                    match (shape, q) {
                        (1, 3) => row[4] + row[5],
                        _ => row[1 + q],
                    }
                };
                jacobian.push(if q == 0 && use_end { column(0) - column(1) } else { column(q) });
            }
        };
        let (speed, jacobian) = (&mut self.speed, &mut self.jacobian);
        match &self.usable {
            None => rows.chunks_exact(BETA_SPEED_ROW).take(self.time.len())
                .for_each(|row| push(row, speed, jacobian)),
            Some(index) => index.iter()
                .for_each(|&i| push(&rows[i * BETA_SPEED_ROW..(i + 1) * BETA_SPEED_ROW], speed, jacobian)),
        }
        self.last = Some(bits);
        Ok(())
    }

    fn evaluate_at(&mut self, py: Python<'_>, x: &Bound<'_, PyArray1<f64>>) -> PyResult<()> {
        // a copy of x (the optimizer's array; no borrow bookkeeping needed for a copy)
        let x: Vec<f64> = x.to_vec().unwrap_or_else(|_| x.to_owned_array().to_vec());
        guarded(py, || self.update(&x))
    }
}

#[pymethods]
impl BetaSpeedProblem {
    #[new]
    #[pyo3(signature = (time, observed, usable, sos, central, pad, values, free, shape, use_end, fallback))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        time: PyReadonlyArray1<'_, f64>,
        observed: PyReadonlyArray1<'_, f64>,
        usable: Option<PyReadonlyArray1<'_, bool>>,
        sos: Option<PyReadonlyArray2<'_, f64>>,
        central: bool,
        pad: usize,
        values: Vec<f64>,
        free: Vec<usize>,
        shape: u8,
        use_end: bool,
        fallback: f64,
    ) -> PyResult<Self> {
        let time = time.as_slice()?.to_vec();
        let observed = observed.as_slice()?.to_vec();
        let usable = match usable {
            None => None,
            Some(mask) => {
                let mask = mask.as_slice()?;
                if mask.len() != time.len() {
                    return Err(pyo3::exceptions::PyValueError::new_err("usable must be as long as time"));
                }
                Some(mask.iter().enumerate().filter(|(_, &u)| u).map(|(i, _)| i).collect::<Vec<_>>())
            }
        };
        let count = usable.as_ref().map_or(time.len(), |u: &Vec<usize>| u.len());
        let needed = match shape { 0 => 3, 1 => 4, 2 => 5, _ => 0 };
        if count != observed.len() || needed == 0 || values.len() != needed
            || free.iter().any(|&i| i >= needed) {
            return Err(pyo3::exceptions::PyValueError::new_err(
                "observed must match the usable samples; values, free and shape must agree"));
        }
        Ok(BetaSpeedProblem {
            time, observed, usable, operator: operator(sos, central, pad)?, values, free, shape,
            use_end, fallback, soft: false, rows: Vec::new(), last: None, speed: Vec::new(),
            jacobian: Vec::new(),
        })
    }

    /// Model speed minus observed speed at the usable samples, shape (n,).
    fn residual<'py>(&mut self, py: Python<'py>, x: Bound<'py, PyArray1<f64>>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.evaluate_at(py, &x)?;
        let out: Vec<f64> = self.speed.iter().zip(&self.observed).map(|(m, o)| m - o).collect();
        Ok(out.into_pyarray(py))
    }

    /// Jacobian of the residual in the free parameters, shape (n, len(free)).
    fn jacobian<'py>(&mut self, py: Python<'py>, x: Bound<'py, PyArray1<f64>>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.evaluate_at(py, &x)?;
        let k = self.free.len();
        Ok(self.jacobian.clone().into_pyarray(py).reshape([self.observed.len(), k])?)
    }

    /// (model speed (n,), Jacobian (n, len(free))) at x.
    #[allow(clippy::type_complexity)]
    fn evaluate<'py>(&mut self, py: Python<'py>, x: Bound<'py, PyArray1<f64>>)
        -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>)> {
        self.evaluate_at(py, &x)?;
        let k = self.free.len();
        let jacobian = self.jacobian.clone().into_pyarray(py).reshape([self.observed.len(), k])?;
        Ok((self.speed.clone().into_pyarray(py), jacobian))
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(noise_adjoint, m)?)?;
    m.add_class::<BetaSpeedProblem>()?;
    m.add_function(wrap_pyfunction!(apply_filter, m)?)?;
    m.add_function(wrap_pyfunction!(beta_position_profile, m)?)?;
    m.add_function(wrap_pyfunction!(beta_speed_profile, m)?)?;
    m.add_function(wrap_pyfunction!(apply_speed_operator, m)?)?;
    Ok(())
}

//! Bindings of the fitting kernels (model values and analytic Jacobians over sample arrays).

use crate::errors::guarded;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;
use numpy::{PyReadonlyArray2, PyUntypedArrayMethods};
use reachplan_core::fitting_kernels::{
    beta_speed_profile as kernel, SpeedOperator, BETA_SPEED_PARAMETERS,
};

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
        pyo3::exceptions::PyValueError::new_err(e.message)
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
        let mut value = vec![0.0; n];
        let mut jacobian = vec![0.0; n * BETA_SPEED_PARAMETERS];
        kernel(t, start_time, duration, amplitude, a, b, &mut value, &mut jacobian)?;
        if let Some(op) = &op {
            let m = BETA_SPEED_PARAMETERS + 1;
            let mut both = vec![0.0; n * m];
            for i in 0..n {
                both[i * m] = value[i];
                both[i * m + 1..(i + 1) * m].copy_from_slice(&jacobian[i * BETA_SPEED_PARAMETERS..(i + 1) * BETA_SPEED_PARAMETERS]);
            }
            op.apply_to_speed(&mut both, n, m);
            for i in 0..n {
                value[i] = both[i * m];
                jacobian[i * BETA_SPEED_PARAMETERS..(i + 1) * BETA_SPEED_PARAMETERS].copy_from_slice(&both[i * m + 1..(i + 1) * m]);
            }
        }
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

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(apply_filter, m)?)?;
    m.add_function(wrap_pyfunction!(beta_position_profile, m)?)?;
    m.add_function(wrap_pyfunction!(beta_speed_profile, m)?)?;
    m.add_function(wrap_pyfunction!(apply_speed_operator, m)?)?;
    Ok(())
}

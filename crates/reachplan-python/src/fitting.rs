//! Bindings of the fitting kernels (model values and analytic Jacobians over sample arrays).

use crate::errors::guarded;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;
use reachplan_core::fitting_kernels::{beta_speed_profile as kernel, BETA_SPEED_PARAMETERS};

/// Beta speed model v(t) = (L/T) f(s; a, b) and its Jacobian (N x 5: start_time, duration,
/// amplitude, a, b) at a float64 array of times.
#[pyfunction]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn beta_speed_profile<'py>(
    py: Python<'py>,
    time: PyReadonlyArray1<'py, f64>,
    start_time: f64,
    duration: f64,
    amplitude: f64,
    a: f64,
    b: f64,
) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>)> {
    let t = time.as_slice()?;
    let n = t.len();
    let (value, jacobian) = guarded(py, || {
        let mut value = vec![0.0; n];
        let mut jacobian = vec![0.0; n * BETA_SPEED_PARAMETERS];
        kernel(t, start_time, duration, amplitude, a, b, &mut value, &mut jacobian)?;
        Ok((value, jacobian))
    })?;
    let jacobian = jacobian.into_pyarray(py).reshape([n, BETA_SPEED_PARAMETERS])?;
    Ok((value.into_pyarray(py), jacobian))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(beta_speed_profile, m)?)?;
    Ok(())
}

//! The compiled trajectory object wrapped by `reachplan.Trajectory`.

use crate::errors::guarded;
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyReadwriteArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use reachplan_core::Trajectory;

/// An immutable compiled trajectory (internal; use `reachplan.Trajectory`).
#[pyclass(frozen, name = "CoreTrajectory", module = "reachplan._core")]
pub struct PyTrajectory {
    pub inner: Trajectory,
}

impl PyTrajectory {
    pub fn wrap(inner: Trajectory) -> Self {
        PyTrajectory { inner }
    }
}

#[pymethods]
impl PyTrajectory {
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

    #[getter]
    fn cost(&self) -> f64 {
        self.inner.cost()
    }

    /// The nu-th derivative of the first axis at one time (for 1-D movements).
    fn evaluate_scalar(&self, py: Python<'_>, t: f64, nu: usize) -> PyResult<f64> {
        guarded(py, || {
            let mut out = [0.0];
            self.inner.evaluate_at(t, nu, &mut out);
            Ok(out[0])
        })
    }

    /// The nu-th derivative of every axis at one time, shape (dims,).
    fn evaluate_point<'py>(&self, py: Python<'py>, t: f64, nu: usize) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let values = guarded(py, || {
            let mut out = vec![0.0; self.inner.dims()];
            self.inner.evaluate_at(t, nu, &mut out);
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
        // SAFETY: every element is written by `evaluate` before the array is returned.
        let out = unsafe { PyArrayDyn::<f64>::new(py, shape, false) };
        {
            let slice = unsafe { out.as_slice_mut()? };
            let inner = &self.inner;
            py.allow_threads(|| guarded_quiet(|| inner.evaluate(times, nu, slice)))
                .map_err(|m| PyValueError::new_err(m))?;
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
        py.allow_threads(|| guarded_quiet(|| inner.evaluate(times, nu, slice)))
            .map_err(|m| PyValueError::new_err(m))
    }
}

/// Catch a panic without the GIL (inside `allow_threads`), returning its message.
fn guarded_quiet(f: impl FnOnce()) -> Result<(), String> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f))
        .map_err(|_| "internal error in reachplan-core during evaluation (please report)".to_string())
}

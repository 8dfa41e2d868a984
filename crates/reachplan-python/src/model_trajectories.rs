//! The subclasses of `reachplan.Trajectory` that add a model's data: `BoundaryTrajectory`
//! (normalised weights, formulation, condition), `MinimumTimeTrajectory` (the bang-bang
//! control) and `BoundedEffortTrajectory` (the arcs).

use crate::errors::guarded;
use crate::trajectory::{readonly, Details, PyTrajectory};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyTuple};
use reachplan_core::request::{EffortKind, NormalizedWeight};
use smallvec::SmallVec;

/// A trajectory planned with natural or weighted boundary conditions.
#[pyclass(frozen, extends = PyTrajectory, name = "BoundaryTrajectory", module = "reachplan")]
pub struct PyBoundaryTrajectory;

/// A trajectory of bounded-control minimum effort, with its arcs.
#[pyclass(frozen, extends = PyTrajectory, name = "BoundedEffortTrajectory", module = "reachplan")]
pub struct PyBoundedEffortTrajectory;

#[pymethods]
impl PyBoundedEffortTrajectory {
    /// The arc boundaries `t_0 = start_time < ... < t_K = end_time`, s: a read-only array for
    /// a 1-D movement, else a tuple of one array per axis (axes may have different arcs).
    #[getter]
    fn switch_times(slf: PyRef<'_, Self>, py: Python<'_>) -> PyResult<PyObject> {
        let base = slf.as_super();
        let (start, duration) = (base.inner.start_time(), base.inner.duration());
        let Details::Plain { arcs, .. } = &base.details else { return Ok(py.None()) };
        let mut arrays = Vec::with_capacity(arcs.len());
        for (nodes, _) in arcs {
            let times: Vec<f64> = nodes.iter().map(|s| start + duration * s).collect();
            arrays.push(readonly(PyArray1::from_vec(py, times).into_any())?);
        }
        if base.scalar {
            return Ok(arrays.swap_remove(0));
        }
        Ok(PyTuple::new(py, arrays)?.into_any().unbind())
    }

    /// The kind of each arc, `"upper"` (u = +U), `"lower"` (u = -U) or `"singular"` (u the
    /// singular polynomial, strictly inside the bounds): a tuple for a 1-D movement, else a
    /// tuple of tuples (one per axis).
    #[getter]
    fn arc_kinds(slf: PyRef<'_, Self>, py: Python<'_>) -> PyResult<PyObject> {
        let base = slf.as_super();
        let Details::Plain { arcs, .. } = &base.details else { return Ok(py.None()) };
        let mut tuples = Vec::with_capacity(arcs.len());
        for (_, kinds) in arcs {
            tuples.push(PyTuple::new(py, kinds)?.into_any().unbind());
        }
        if base.scalar {
            return Ok(tuples.swap_remove(0));
        }
        Ok(PyTuple::new(py, tuples)?.into_any().unbind())
    }
}

/// A trajectory of the minimum-time model, with its bang-bang data.
#[pyclass(frozen, extends = PyTrajectory, name = "MinimumTimeTrajectory", module = "reachplan")]
pub struct PyMinimumTimeTrajectory;

#[pymethods]
impl PyBoundaryTrajectory {
    /// Normalised weights `wbar_i = w_i T^(2n-1-2i)` by entry name (`"start"`, `"initial[1]"`,
    /// ...; `"initial.weight_matrix"` for a matrix weight, a read-only array). Only soft
    /// (weighted) entries appear; inf means the entry was weighted as fixed. Read-only.
    #[getter]
    fn boundary_weights<'py>(slf: PyRef<'py, Self>, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let dict = PyDict::new(py);
        if let Details::Effort { kind: EffortKind::Conditions { weights, .. }, .. } = &slf.as_super().details {
            for (name, weight) in weights {
                match weight {
                    NormalizedWeight::Entry(w) => dict.set_item(name, *w)?,
                    NormalizedWeight::Matrix { size, values } => {
                        let array = PyArray1::from_slice(py, values).reshape([*size, *size])?.into_any();
                        dict.set_item(name, readonly(array)?)?
                    }
                }
            }
        }
        py.import("types")?.getattr("MappingProxyType")?.call1((dict,))
    }

    /// `"bernstein"` (Bernstein coefficients of the position as unknowns) or `"control"`
    /// (start state and Legendre coefficients of the control as unknowns).
    #[getter]
    fn formulation(slf: PyRef<'_, Self>) -> &'static str {
        match &slf.as_super().details {
            Details::Effort { kind: EffortKind::Conditions { formulation, .. }, .. } => formulation.name(),
            _ => "",
        }
    }

    /// Condition estimate of the least-squares problem that was solved (<= CONDITION_LIMIT).
    #[getter]
    fn condition(slf: PyRef<'_, Self>) -> f64 {
        match &slf.as_super().details {
            Details::Effort { kind: EffortKind::Conditions { condition, .. }, .. } => *condition,
            _ => f64::NAN,
        }
    }
}

impl PyMinimumTimeTrajectory {
    fn data(slf: &PyRef<'_, Self>) -> (usize, SmallVec<[f64; 1]>, SmallVec<[f64; 1]>) {
        match &slf.as_super().details {
            Details::MinimumTime { order, max_control, control_magnitude, .. } => (*order, max_control.clone(), control_magnitude.clone()),
            _ => (0, SmallVec::new(), SmallVec::new()),
        }
    }

    fn per_axis(slf: &PyRef<'_, Self>, py: Python<'_>, values: &[f64]) -> PyResult<PyObject> {
        let base = slf.as_super();
        if base.scalar {
            return Ok(PyFloat::new(py, values[0]).into_any().unbind());
        }
        let spread: Vec<f64> = (0..base.inner.dims()).map(|d| if values.len() == 1 { values[0] } else { values[d] }).collect();
        readonly(PyArray1::from_vec(py, spread).into_any())
    }
}

#[pymethods]
impl PyMinimumTimeTrajectory {
    /// Order n of the integrator (number of bang-bang intervals).
    #[getter]
    fn order(slf: PyRef<'_, Self>) -> usize {
        Self::data(&slf).0
    }

    /// Normalised switching times `tau_i = sin^2(pi i / 2n)`, i = 0..n, read-only.
    #[getter]
    fn switch_fractions(slf: PyRef<'_, Self>, py: Python<'_>) -> PyResult<PyObject> {
        let order = Self::data(&slf).0;
        let values = guarded(py, || reachplan_core::minimum_time::switch_fractions(order))?;
        readonly(PyArray1::from_vec(py, values).into_any())
    }

    /// The n+1 switching instants `t_0 = start_time, ..., t_n = end_time` (eq. 43), s.
    #[getter]
    fn switch_times(slf: PyRef<'_, Self>, py: Python<'_>) -> PyResult<PyObject> {
        let order = Self::data(&slf).0;
        let base = slf.as_super();
        let (start, duration) = (base.inner.start_time(), base.inner.duration());
        let values = guarded(py, || reachplan_core::minimum_time::switch_times(order, start, duration))?;
        readonly(PyArray1::from_vec(py, values).into_any())
    }

    /// Sign of `x^(n)` on each of the n intervals: shape (n,) for a 1-D movement, (n, dims)
    /// otherwise (0 on an axis that does not move).
    #[getter]
    fn control_signs(slf: PyRef<'_, Self>, py: Python<'_>) -> PyResult<PyObject> {
        let order = Self::data(&slf).0;
        let base = slf.as_super();
        let dims = base.inner.dims();
        let (mut a, mut b) = (vec![0.0; dims], vec![0.0; dims]);
        guarded(py, || {
            base.inner.evaluate_at(base.inner.start_time(), 0, &mut a)?;
            base.inner.evaluate_at(base.inner.end_time(), 0, &mut b)
        })?;
        let direction: Vec<f64> = a.iter().zip(&b).map(|(x, y)| if y > x { 1.0 } else if y < x { -1.0 } else { 0.0 }).collect();
        let mut values = Vec::with_capacity(order * dims);
        for i in 0..order {
            let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
            values.extend(direction.iter().map(|d| sign * d));
        }
        let array = PyArray1::from_vec(py, values);
        let shaped = if base.scalar { array.into_any() } else { array.reshape([order, dims])?.into_any() };
        readonly(shaped)
    }

    /// The bound on `|x^(n)|` per axis, m/s**n (float for a 1-D movement).
    #[getter]
    fn max_control(slf: PyRef<'_, Self>, py: Python<'_>) -> PyResult<PyObject> {
        let (_, bound, _) = Self::data(&slf);
        Self::per_axis(&slf, py, &bound)
    }

    /// `|x^(n)|` on every interval per axis, m/s**n (float for a 1-D movement).
    #[getter]
    fn control_magnitude(slf: PyRef<'_, Self>, py: Python<'_>) -> PyResult<PyObject> {
        let (_, _, magnitude) = Self::data(&slf);
        Self::per_axis(&slf, py, &magnitude)
    }
}


//! Binding of via-point planning (`minimum_effort(..., via=, via_times=)`): conversion to the
//! core's `ViaRequest`, the call, and the `ViaPointTrajectory` class with the passage data.

use crate::convert;
use crate::errors::{guarded, type_error};
use crate::arguments::Arguments;
use crate::trajectory::{readonly, Details, PyTrajectory};
use numpy::{PyArray1, PyArrayDescrMethods, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyList, PyString, PyTuple};
use reachplan_core::request::{EffortRequest, Values};
use reachplan_core::via_points::{self, ViaRequest};
use smallvec::smallvec;

const NAMES: &[&str] = &["start", "end", "duration", "order", "initial", "final", "start_time", "via", "via_times"];

/// The items of a sequence argument (a list, tuple, array or other iterable; not a string).
fn items<'py>(name: &str, value: &Bound<'py, PyAny>) -> PyResult<Vec<Bound<'py, PyAny>>> {
    if value.is_instance_of::<PyString>() || value.is_instance_of::<PyDict>() {
        return Err(type_error(name, "a sequence", &format!("a value of type {}", value.get_type().name()?)));
    }
    match value.try_iter() {
        Ok(iterator) => iterator.collect(),
        Err(_) => Err(type_error(name, "a sequence", &format!("a value of type {}", value.get_type().name()?))),
    }
}

/// The numbers of a list or tuple whose items are all floats (or float subclasses, such as
/// NumPy's float64 scalars), read item by item in place; `None` for any other value, which
/// takes the general conversion with its errors. The type of an item is checked once for a
/// run of items of that type (a subclass is found by a search of its bases, which reading the
/// value repeats).
fn float_items(value: &Bound<'_, PyAny>) -> Option<Vec<f64>> {
    fn read<'py>(items: impl ExactSizeIterator<Item = Bound<'py, PyAny>>) -> Option<Vec<f64>> {
        let mut numbers = Vec::with_capacity(items.len());
        // The type of the items read so far, a float type.
        let mut float_type = std::ptr::null_mut();
        for item in items {
            if item.get_type_ptr() != float_type {
                item.downcast::<PyFloat>().ok()?;
                float_type = item.get_type_ptr();
            }
            // SAFETY: the item's type is a float type (checked above, for this type).
            numbers.push(unsafe { item.downcast_unchecked::<PyFloat>() }.value());
        }
        Some(numbers)
    }
    if let Ok(list) = value.downcast_exact::<PyList>() {
        read(list.iter())
    } else if let Ok(tuple) = value.downcast_exact::<PyTuple>() {
        read(tuple.iter())
    } else {
        None
    }
}

/// `read(values, shape)` of a real array (integer or floating dtype, not masked) of `ndim`
/// dimensions, its values as float64 in row-major order; `None` for anything else (converted
/// item by item, with its errors).
fn real_array<T>(value: &Bound<'_, PyAny>, ndim: usize, read: impl FnOnce(&[f64], &[usize]) -> T) -> PyResult<Option<T>> {
    let Ok(array) = value.downcast::<PyUntypedArray>() else { return Ok(None) };
    if array.ndim() != ndim || !matches!(array.dtype().kind(), b'i' | b'u' | b'f') || crate::convert::may_be_masked(value) {
        return Ok(None);
    }
    let shape = array.shape();
    // float64 is read in place; other real dtypes are converted by NumPy first.
    if let Ok(array) = value.downcast::<numpy::PyArrayDyn<f64>>() {
        return Ok(Some(read_float64(array, shape, read)));
    }
    let converted = value.call_method1("astype", ("float64",))?;
    Ok(Some(read_float64(converted.downcast::<numpy::PyArrayDyn<f64>>()?, shape, read)))
}

/// `read(values, shape)` of a float64 array: a C-contiguous one whole in place (no borrow
/// bookkeeping, no copy first; its memory order is the row-major order read), any other
/// layout (Fortran order, strides) through a borrow.
fn read_float64<T>(array: &Bound<'_, numpy::PyArrayDyn<f64>>, shape: &[usize], read: impl FnOnce(&[f64], &[usize]) -> T) -> T {
    if array.is_c_contiguous() {
        // SAFETY: the GIL is held and nothing runs while the values are read.
        if let Ok(values) = unsafe { array.as_slice() } {
            return read(values, shape);
        }
    }
    let values: Vec<f64> = array.readonly().as_array().iter().copied().collect();
    read(&values, shape)
}

/// The via positions: a sequence of positions (numbers, or vectors of the movement's axes).
fn via(value: &Bound<'_, PyAny>) -> PyResult<Option<Vec<Values>>> {
    if value.is_none() {
        return Ok(None);
    }
    // A whole array at once (rows of positions, or numbers).
    let rows = |flat: &[f64], shape: &[usize]| (shape[1] > 0).then(|| flat.chunks(shape[1]).map(Values::vector).collect());
    if let Some(Some(positions)) = real_array(value, 2, rows)? {
        return Ok(Some(positions));
    }
    if let Some(positions) = real_array(value, 1, |flat, _| flat.iter().copied().map(Values::scalar).collect())? {
        return Ok(Some(positions));
    }
    if let Some(numbers) = float_items(value) {
        return Ok(Some(numbers.into_iter().map(Values::scalar).collect()));
    }
    let list = items("via", value)?;
    // Floats and their subclasses (NumPy's float64 scalars) are read directly; the item's name
    // is formatted only for an item that fails (the common path formats nothing).
    list.iter()
        .enumerate()
        .map(|(k, item)| match item.downcast::<PyFloat>() {
            Ok(float) => Ok(Values::scalar(float.value())),
            Err(_) => convert::values(&format!("via[{k}]"), item),
        })
        .collect::<PyResult<Vec<_>>>()
        .map(Some)
}

/// The passage times: a sequence of real numbers.
fn via_times(value: &Bound<'_, PyAny>) -> PyResult<Option<Vec<f64>>> {
    if value.is_none() {
        return Ok(None);
    }
    if let Some(times) = real_array(value, 1, |flat, _| flat.to_vec())? {
        return Ok(Some(times));
    }
    if let Some(numbers) = float_items(value) {
        return Ok(Some(numbers));
    }
    let list = items("via_times", value)?;
    // Floats and their subclasses (NumPy's float64 scalars) directly, as in `via`.
    list.iter()
        .enumerate()
        .map(|(k, item)| match item.downcast::<PyFloat>() {
            Ok(float) => Ok(float.value()),
            Err(_) => convert::real(&format!("via_times[{k}]"), item),
        })
        .collect::<PyResult<Vec<_>>>()
        .map(Some)
}

/// The core request of `minimum_effort` with `via` or `via_times` given (also rebuilt from the
/// kept arguments for equality and hashing, [`crate::trajectory`]).
#[allow(clippy::too_many_arguments)]
pub fn request(
    start: &Bound<'_, PyAny>,
    end: &Bound<'_, PyAny>,
    duration: &Bound<'_, PyAny>,
    order: &Bound<'_, PyAny>,
    initial: &Bound<'_, PyAny>,
    final_: &Bound<'_, PyAny>,
    start_time: &Bound<'_, PyAny>,
    via_value: &Bound<'_, PyAny>,
    via_times_value: &Bound<'_, PyAny>,
) -> PyResult<ViaRequest> {
    Ok(ViaRequest {
        effort: EffortRequest {
            start: convert::entry("start", start)?,
            end: convert::entry("end", end)?,
            duration: convert::real("duration", duration)?,
            order: convert::order("order", order)?,
            initial: convert::state("initial", Some(initial))?,
            final_: convert::state("final", Some(final_))?,
            start_time: convert::real("start_time", start_time)?,
        },
        via: via(via_value)?,
        via_times: via_times(via_times_value)?,
    })
}

/// The canonical text of a request for equality and hashing.
pub fn key(request: &ViaRequest) -> String {
    let mut key = format!("{request:?}");
    if request.via_times.is_none() {
        key.push_str(" (optimal passage times)");
    }
    key
}

/// `minimum_effort` with `via` or `via_times` given.
#[allow(clippy::too_many_arguments)]
pub fn plan<'py>(
    py: Python<'py>,
    start: &Bound<'py, PyAny>,
    end: &Bound<'py, PyAny>,
    duration: &Bound<'py, PyAny>,
    order: Bound<'py, PyAny>,
    initial: &Bound<'py, PyAny>,
    final_: &Bound<'py, PyAny>,
    start_time: Bound<'py, PyAny>,
    via_value: &Bound<'py, PyAny>,
    via_times_value: &Bound<'py, PyAny>,
) -> PyResult<PyObject> {
    let request = request(start, end, duration, &order, initial, final_, &start_time, via_value, via_times_value)?;
    let plan = guarded(py, || via_points::plan_via_points(&request))?;
    let details = Details::Via {
        order: plan.order,
        via: plan.via,
        via_times: plan.via_times,
        segment_boundaries: plan.segment_boundaries,
        optimal_times: plan.optimal_times,
        condition: plan.condition,
    };
    let own = |value: &Bound<'py, PyAny>| value.clone().unbind();
    let arguments: Arguments = smallvec![
        own(start), own(end), own(duration), order.unbind(), own(initial), own(final_), start_time.unbind(), own(via_value), own(via_times_value)
    ];
    PyTrajectory::create(py, plan.trajectory, plan.scalar, details, "minimum_effort", NAMES, arguments)
}

/// A minimum-effort movement through via points (a `Trajectory` subclass).
///
/// Read-only attributes beyond those of `Trajectory`: `via` (the positions passed through,
/// shape (m,) for a 1-D movement, else (m, dims)), `via_times` (the passage times, s: as
/// given, or the optimal ones), `segment_boundaries` (start_time, the passage times,
/// end_time), `optimal_via_times` (whether the passage times were optimised), `order` and
/// `condition` (the pivot ratio of the equilibrated optimality system).
#[pyclass(frozen, extends = PyTrajectory, name = "ViaPointTrajectory", module = "reachplan")]
pub struct PyViaPointTrajectory;

fn details<'a>(slf: &'a PyRef<'_, PyViaPointTrajectory>) -> &'a Details {
    &slf.as_super().details
}

#[pymethods]
impl PyViaPointTrajectory {
    /// The via positions, shape (m,) for a 1-D movement, else (m, dims).
    #[getter]
    fn via(slf: PyRef<'_, Self>, py: Python<'_>) -> PyResult<PyObject> {
        let Details::Via { via, .. } = details(&slf) else { unreachable!("a via-point trajectory") };
        let dims = slf.as_super().inner.dims();
        let array = PyArray1::from_slice(py, via);
        if slf.as_super().scalar {
            readonly(array.into_any())
        } else {
            readonly(array.reshape([via.len() / dims, dims])?.into_any())
        }
    }

    /// The passage times of the via points, s (absolute, like `start_time`).
    #[getter]
    fn via_times(slf: PyRef<'_, Self>, py: Python<'_>) -> PyResult<PyObject> {
        let Details::Via { via_times, .. } = details(&slf) else { unreachable!("a via-point trajectory") };
        readonly(PyArray1::from_slice(py, via_times).into_any())
    }

    /// `start_time`, the passage times, `end_time`: the ends of the polynomial segments, s.
    #[getter]
    fn segment_boundaries(slf: PyRef<'_, Self>, py: Python<'_>) -> PyResult<PyObject> {
        let Details::Via { segment_boundaries, .. } = details(&slf) else { unreachable!("a via-point trajectory") };
        readonly(PyArray1::from_slice(py, segment_boundaries).into_any())
    }

    /// Whether the passage times were optimised (`via_times=None`).
    #[getter]
    fn optimal_via_times(slf: PyRef<'_, Self>) -> bool {
        matches!(details(&slf), Details::Via { optimal_times: true, .. })
    }

    /// Order n of the criterion.
    #[getter]
    fn order(slf: PyRef<'_, Self>) -> usize {
        let Details::Via { order, .. } = details(&slf) else { unreachable!("a via-point trajectory") };
        *order
    }

    /// The pivot ratio of the equilibrated optimality system (at most 1e12).
    #[getter]
    fn condition(slf: PyRef<'_, Self>) -> f64 {
        let Details::Via { condition, .. } = details(&slf) else { unreachable!("a via-point trajectory") };
        *condition
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyViaPointTrajectory>()?;
    m.add("MAX_VIA_ORDER", via_points::MAX_VIA_ORDER)?;
    Ok(())
}

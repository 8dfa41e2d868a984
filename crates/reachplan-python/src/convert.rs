//! Conversion of Python objects to the core's plain values (types and shapes only; every
//! value check is the core's). A wrong type is an `ArgumentTypeError` naming the argument.

use crate::boundary::{PyNatural, PyWeighted, PyWeightedState};
use crate::errors::type_error;
use numpy::{PyArrayDescrMethods, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::sync::GILOnceCell;
use pyo3::types::{PyBool, PyFloat, PyInt, PyList, PyString, PyTuple};
use reachplan_core::request::{Entry, Order, State, Values};

fn short(value: &Bound<'_, PyAny>) -> String {
    let text = value.repr().map(|r| r.to_string()).unwrap_or_else(|_| "<unprintable>".to_string());
    if text.chars().count() > 80 {
        format!("{}...", text.chars().take(77).collect::<String>())
    } else {
        text
    }
}

fn type_name(value: &Bound<'_, PyAny>) -> String {
    value.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".to_string())
}

fn numbers_real(py: Python<'_>) -> PyResult<&Bound<'_, PyAny>> {
    static REAL: GILOnceCell<Py<PyAny>> = GILOnceCell::new();
    Ok(REAL.get_or_try_init(py, || -> PyResult<Py<PyAny>> { Ok(py.import("numbers")?.getattr("Real")?.unbind()) })?.bind(py))
}

/// A 0-d NumPy array of a real (integer or floating) dtype.
fn zero_dimensional_real(value: &Bound<'_, PyAny>) -> bool {
    match value.downcast::<PyUntypedArray>() {
        Ok(array) => array.ndim() == 0 && matches!(array.dtype().kind(), b'i' | b'u' | b'f'),
        Err(_) => false,
    }
}

/// A real number: a float, an int (not a bool), a NumPy real scalar or 0-d array, or another
/// `numbers.Real`. An int beyond the float range becomes +-inf (for the core's finiteness check).
#[inline(always)]
pub fn real(name: &str, value: &Bound<'_, PyAny>) -> PyResult<f64> {
    if let Ok(float) = value.downcast_exact::<PyFloat>() {
        return Ok(float.value());
    }
    real_of_object(name, value)
}

/// [`real`] of anything but an exact float.
#[inline(never)]
fn real_of_object(name: &str, value: &Bound<'_, PyAny>) -> PyResult<f64> {
    if value.is_exact_instance_of::<PyInt>() {
        return Ok(integer_as_float(value));
    }
    if value.is_instance_of::<PyBool>() || value.is_instance_of::<PyString>() {
        return Err(type_error(name, "a real number", &format!("{} of type {}", short(value), type_name(value))));
    }
    if value.is_instance_of::<PyFloat>() {
        return value.extract::<f64>();
    }
    if value.is_instance_of::<PyInt>() {
        return Ok(integer_as_float(value));
    }
    let is_real = value.is_instance(numbers_real(value.py())?)? && !value.hasattr("dtype").unwrap_or(false)
        || is_numpy_real_scalar(value)
        || zero_dimensional_real(value);
    if is_real {
        if let Ok(number) = value.call_method0("__float__").and_then(|f| f.extract::<f64>()) {
            return Ok(number);
        }
    }
    Err(type_error(name, "a real number", &format!("{} of type {}", short(value), type_name(value))))
}

/// The dtype kind (`'i'`, `'u'`, `'f'`, ...) of a NumPy scalar, or None for anything else.
fn numpy_scalar_kind(value: &Bound<'_, PyAny>) -> Option<char> {
    let kind: String = value.getattr("dtype").ok()?.getattr("kind").ok()?.extract().ok()?;
    let scalar = value.getattr("ndim").ok()?.extract::<usize>().ok()? == 0;
    if scalar { kind.chars().next() } else { None }
}

/// A NumPy scalar of an integer or floating dtype (not bool, complex or datetime).
fn is_numpy_real_scalar(value: &Bound<'_, PyAny>) -> bool {
    matches!(numpy_scalar_kind(value), Some('i' | 'u' | 'f'))
}

fn integer_as_float(value: &Bound<'_, PyAny>) -> f64 {
    match value.extract::<i64>() {
        Ok(integer) => integer as f64,
        Err(_) => match value.extract::<f64>() {
            Ok(number) => number,
            Err(_) => {
                let negative = value.lt(0).unwrap_or(false);
                if negative {
                    f64::NEG_INFINITY
                } else {
                    f64::INFINITY
                }
            }
        },
    }
}

/// An integer (a Python int or a NumPy integer, not a bool). Returns `Err(None)`-like type
/// errors; values outside `i128` saturate (the core reports the range).
pub fn integer(name: &str, value: &Bound<'_, PyAny>) -> PyResult<i128> {
    let integral = value.is_instance_of::<PyInt>() && !value.is_instance_of::<PyBool>()
        || matches!(numpy_scalar_kind(value), Some('i' | 'u'));
    if !integral {
        return Err(type_error(name, "an integer", &format!("{} of type {}", short(value), type_name(value))));
    }
    let index = value.call_method0("__index__")?;
    Ok(match index.extract::<i128>() {
        Ok(v) => v,
        Err(_) => {
            if index.lt(0).unwrap_or(false) {
                i128::MIN
            } else {
                i128::MAX
            }
        }
    })
}

/// A count or derivative order: an integer >= 0 that fits `usize` (else the core's message
/// for a value out of range).
pub fn count(name: &str, value: &Bound<'_, PyAny>, limit: usize) -> PyResult<usize> {
    let number = integer(name, value)?;
    if number < 0 || number > limit as i128 {
        return Err(crate::errors::to_py_err(
            value.py(),
            reachplan_core::CoreError::invalid(name, format!("an integer >= 0 and <= {limit}"), number),
        ));
    }
    Ok(number as usize)
}

/// An order: an int is an integer order, a real number a (possibly fractional) one.
pub fn order(name: &str, value: &Bound<'_, PyAny>) -> PyResult<Order> {
    if value.is_exact_instance_of::<PyInt>() {
        return Ok(match value.extract::<usize>() {
            Ok(n) => Order::Integer(n),
            Err(_) => Order::Real(integer_as_float(value)),
        });
    }
    if value.is_instance_of::<PyInt>() && !value.is_instance_of::<PyBool>() {
        return Ok(Order::Real(integer_as_float(value)));
    }
    if let Ok(n) = integer(name, value) {
        return Ok(if n >= 0 && n <= usize::MAX as i128 { Order::Integer(n as usize) } else { Order::Real(n as f64) });
    }
    Ok(Order::Real(real(name, value)?))
}

/// Whether a value may be a masked array (it has a `mask` attribute). Exact ndarrays, floats,
/// ints, lists and tuples have none, and are answered without the attribute lookup (whose
/// failure costs an exception).
pub fn may_be_masked(value: &Bound<'_, PyAny>) -> bool {
    use pyo3::PyTypeInfo;
    let exact = value.get_type().is(numpy::PyUntypedArray::type_object(value.py()))
        || value.is_exact_instance_of::<PyFloat>()
        || value.is_exact_instance_of::<PyInt>()
        || value.is_exact_instance_of::<PyList>()
        || value.is_exact_instance_of::<PyTuple>();
    !exact && value.hasattr("mask").unwrap_or(false)
}

/// A position: a real number (every axis) or a 1-D sequence / array of real numbers.
pub fn values(name: &str, value: &Bound<'_, PyAny>) -> PyResult<Values> {
    if let Ok(float) = value.downcast_exact::<PyFloat>() {
        return Ok(Values::scalar(float.value()));
    }
    // Sequences and arrays of one or more dimensions first: a failed `real` formats its message
    // (the repr of the value), which costs more than the conversion.
    let sequence = value.is_instance_of::<PyList>()
        || value.is_instance_of::<PyTuple>()
        || value.downcast::<PyUntypedArray>().is_ok_and(|array| array.ndim() > 0);
    if !sequence {
        if let Ok(number) = real(name, value) {
            return Ok(Values::scalar(number));
        }
    }
    let requirement = "a real number or a 1-D sequence of real numbers";
    if let Ok(array) = value.downcast::<PyUntypedArray>() {
        if array.ndim() != 1 {
            return Err(crate::errors::to_py_err(
                value.py(),
                reachplan_core::CoreError::invalid(name, "a number or a 1-D vector", format!("an array of shape {:?}", array.shape())),
            ));
        }
        if !matches!(array.dtype().kind(), b'i' | b'u' | b'f') || may_be_masked(value) {
            return Err(type_error(name, requirement, &format!("{} (dtype {})", short(value), array.dtype())));
        }
        // float64 is read in place (any strides); other real dtypes are converted by NumPy first.
        if let Ok(array) = value.downcast::<numpy::PyArray1<f64>>() {
            // A contiguous array is read whole in place (no borrow bookkeeping, no copy
            // first); any other strides through a borrow. (One dimension: C and Fortran order
            // are the same.)
            // SAFETY: the GIL is held and nothing runs while the values are copied out.
            if let Ok(numbers) = unsafe { array.as_slice() } {
                return Ok(Values::vector(numbers));
            }
            let numbers: smallvec::SmallVec<[f64; 3]> = array.readonly().as_array().iter().copied().collect();
            return Ok(Values::vector(&numbers));
        }
        let converted = value.call_method1("astype", ("float64",))?;
        let array = converted.downcast::<numpy::PyArray1<f64>>()?.readonly();
        return Ok(Values::vector(array.as_slice()?));
    }
    let items: Vec<Bound<'_, PyAny>> = if let Ok(list) = value.downcast::<PyList>() {
        list.iter().collect()
    } else if let Ok(tuple) = value.downcast::<PyTuple>() {
        tuple.iter().collect()
    } else {
        return Err(type_error(name, requirement, &format!("{} of type {}", short(value), type_name(value))));
    };
    let mut numbers = Vec::with_capacity(items.len());
    for (i, item) in items.iter().enumerate() {
        if item.is_instance_of::<PyList>() || item.is_instance_of::<PyTuple>() || item.is_instance_of::<PyUntypedArray>() {
            return Err(crate::errors::to_py_err(
                value.py(),
                reachplan_core::CoreError::invalid(name, "a number or a 1-D vector", format!("a nested sequence {}", short(value))),
            ));
        }
        numbers.push(real(&format!("{name}[{i}]"), item)?);
    }
    Ok(Values::vector(&numbers))
}

/// A boundary entry: a position/derivative value, `natural` or a `weighted(...)` entry.
#[inline(always)]
pub fn entry(name: &str, value: &Bound<'_, PyAny>) -> PyResult<Entry> {
    if let Ok(float) = value.downcast_exact::<PyFloat>() {
        return Ok(Entry::Value(Values::scalar(float.value())));
    }
    entry_of_object(name, value)
}

/// [`entry`] of anything but an exact float.
#[inline(never)]
fn entry_of_object(name: &str, value: &Bound<'_, PyAny>) -> PyResult<Entry> {
    if value.is_instance_of::<PyNatural>() {
        return Ok(Entry::Natural);
    }
    if let Ok(weighted) = value.downcast::<PyWeighted>() {
        return weighted.get().entry(name);
    }
    if value.is_instance_of::<PyWeightedState>() {
        return Err(crate::errors::to_py_err(
            value.py(),
            reachplan_core::CoreError::invalid(name, "a number, natural or weighted(...)", short(value))
                .with_detail("a weighted_state replaces the whole initial= or final= list"),
        ));
    }
    Ok(Entry::Value(values(name, value)?))
}

/// The boundary state of one end: None (at rest), a sequence of entries (derivatives 1, 2,
/// ...), a single entry, or a `weighted_state(...)`.
#[inline(always)]
pub fn state(name: &str, value: Option<&Bound<'_, PyAny>>) -> PyResult<State> {
    match value {
        Some(value) if !value.is_none() => state_of_object(name, value),
        _ => Ok(State::AtRest),
    }
}

/// [`state`] of anything but None.
#[inline(never)]
fn state_of_object(name: &str, value: &Bound<'_, PyAny>) -> PyResult<State> {
    if let Ok(matrix) = value.downcast::<PyWeightedState>() {
        return Ok(State::Matrix(matrix.get().state.clone()));
    }
    let items: Vec<Bound<'_, PyAny>> = if let Ok(list) = value.downcast::<PyList>() {
        list.iter().collect()
    } else if let Ok(tuple) = value.downcast::<PyTuple>() {
        tuple.iter().collect()
    } else if let Ok(array) = value.downcast::<PyUntypedArray>() {
        if array.ndim() > 2 {
            return Err(type_error(name, "a sequence of boundary entries", &format!("an array of shape {:?}", array.shape())));
        }
        if array.ndim() == 0 {
            vec![value.clone()]
        } else {
            value.call_method0("tolist")?.downcast_into::<PyList>()?.iter().collect()
        }
    } else if value.is_instance_of::<PyNatural>() || value.is_instance_of::<PyWeighted>() || real(name, value).is_ok() {
        vec![value.clone()]
    } else {
        return Err(type_error(
            name,
            "None, a sequence of boundary entries (numbers, natural, weighted(...)) or a weighted_state(...)",
            &format!("{} of type {}", short(value), type_name(value)),
        ));
    };
    let mut entries = Vec::with_capacity(items.len());
    for (i, item) in items.iter().enumerate() {
        entries.push(entry(&format!("{name}[{i}]"), item)?);
    }
    Ok(State::Entries(entries))
}

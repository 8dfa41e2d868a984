//! The arguments of a model call as given: kept cheaply on every trajectory (numbers by
//! value) for `parameters`, `repr` and pickling by re-planning, and the optional arguments of
//! the binding's signatures that tell "missing" from an explicit None.

use crate::convert;
use pyo3::prelude::*;
use pyo3::types::{PyFloat, PyInt};
use smallvec::SmallVec;

/// The arguments of a model call as Python objects, as given (defaults filled in).
pub type Arguments = SmallVec<[Py<PyAny>; 8]>;

/// One argument of a model call as given, kept cheaply: None, an exact float or a small
/// exact int by value (the same object is made again when it is asked for: equal, with the
/// same repr), or else the object itself.
#[derive(Debug)]
pub enum Argument {
    None,
    Float(f64),
    Int(i64),
    Object(Py<PyAny>),
}

impl Argument {
    /// The argument `value` as given.
    #[inline]
    pub fn of(value: &Bound<'_, PyAny>) -> Argument {
        if let Ok(float) = value.downcast_exact::<PyFloat>() {
            return Argument::Float(float.value());
        }
        if value.is_none() {
            return Argument::None;
        }
        if value.is_exact_instance_of::<PyInt>() {
            if let Ok(integer) = value.extract::<i64>() {
                return Argument::Int(integer);
            }
        }
        Argument::Object(value.clone().unbind())
    }

    /// An optional argument (None when not given).
    #[inline]
    pub fn optional(value: Option<&Bound<'_, PyAny>>) -> Argument {
        value.map_or(Argument::None, Argument::of)
    }

    /// The argument as a Python object.
    pub fn bind<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        match self {
            Argument::None => py.None().into_bound(py),
            Argument::Float(value) => PyFloat::new(py, *value).into_any(),
            Argument::Int(value) => PyInt::new(py, *value).into_any(),
            Argument::Object(object) => object.bind(py).clone(),
        }
    }
}

impl From<Py<PyAny>> for Argument {
    fn from(object: Py<PyAny>) -> Argument {
        Argument::Object(object)
    }
}

/// The most arguments a model function takes (`minimum_effort` with via points: 9).
const MAX_ARGUMENTS: usize = 10;

/// The (at most [`MAX_ARGUMENTS`]) arguments of a model call as given, in order (the slots
/// beyond the call's arguments are None): numbers by value, objects by reference (a plan from
/// numbers holds no reference to count).
#[derive(Debug)]
pub struct GivenArguments {
    values: [Argument; MAX_ARGUMENTS],
}

impl GivenArguments {
    /// Argument `index` as a Python object.
    pub(crate) fn bind<'py>(&self, py: Python<'py>, index: usize) -> Bound<'py, PyAny> {
        match self.values.get(index) {
            Some(argument) => argument.bind(py),
            None => py.None().into_bound(py),
        }
    }
}

impl<A: Into<Argument>, I: IntoIterator<Item = A>> From<I> for GivenArguments {
    #[inline]
    fn from(arguments: I) -> GivenArguments {
        let mut values = [const { Argument::None }; MAX_ARGUMENTS];
        let mut given = arguments.into_iter();
        for value in values.iter_mut() {
            match given.next() {
                Some(argument) => *value = argument.into(),
                None => break,
            }
        }
        assert!(given.next().is_none(), "a model function with more than MAX_ARGUMENTS arguments");
        GivenArguments { values }
    }
}

/// An optional argument as given, or missing (told apart from an explicit None).
pub enum Given<'py> {
    Missing,
    Value(Bound<'py, PyAny>),
}

impl<'py> FromPyObject<'py> for Given<'py> {
    fn extract_bound(value: &Bound<'py, PyAny>) -> PyResult<Self> {
        Ok(Given::Value(value.clone()))
    }
}

impl<'py> Given<'py> {
    /// The real number given (`convert::real`), or `default` when missing.
    #[inline]
    pub fn real(&self, name: &str, default: f64) -> PyResult<f64> {
        match self {
            Given::Value(value) => convert::real(name, value),
            Given::Missing => Ok(default),
        }
    }

    /// The argument as given, or `default` when missing.
    #[inline]
    pub fn argument(&self, default: Argument) -> Argument {
        match self {
            Given::Value(value) => Argument::of(value),
            Given::Missing => default,
        }
    }
}

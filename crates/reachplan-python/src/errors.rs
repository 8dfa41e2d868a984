//! Mapping core errors and panics to the exceptions of `reachplan.exceptions`.

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use reachplan_core::{CoreError, ErrorKind};
use std::panic::{catch_unwind, AssertUnwindSafe};

fn exception_name(kind: ErrorKind) -> &'static str {
    match kind {
        ErrorKind::InvalidArgument => "InvalidArgumentError",
        ErrorKind::IllPosed => "IllPosedProblemError",
        ErrorKind::IllConditioned => "IllConditionedError",
        ErrorKind::Infeasible => "InfeasibleError",
        ErrorKind::TooLarge => "TooLargeError",
    }
}

/// An instance of `reachplan.exceptions.<class>(message, argument)`.
fn exception(py: Python<'_>, class: &str, message: String, argument: Option<String>) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let module = py.import("reachplan.exceptions")?;
        let instance = module.getattr(class)?.call1((message.clone(), argument.clone()))?;
        Ok(PyErr::from_value(instance))
    };
    build().unwrap_or_else(|_| PyRuntimeError::new_err(message))
}

/// The Python exception of the class matching the error's kind, with `.argument` set.
#[cold]
#[inline(never)]
pub fn to_py_err(py: Python<'_>, error: CoreError) -> PyErr {
    exception(py, exception_name(error.kind), error.message(), Some(error.argument))
}

/// An `ArgumentTypeError`: `name` must be `requirement`, got `got`.
pub fn type_error(name: &str, requirement: &str, got: &str) -> PyErr {
    Python::with_gil(|py| exception(py, "ArgumentTypeError", format!("{name} must be {requirement}, got {got}"), Some(name.to_string())))
}

/// An `InternalError` for a panic (a bug in the core).
#[cold]
#[inline(never)]
fn internal(py: Python<'_>, payload: Box<dyn std::any::Any + Send>) -> PyErr {
    let what = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string());
    exception(py, "InternalError", format!("internal error in reachplan-core (please report): {what}"), None)
}

/// Run `f`, turning a core error into its Python exception and a panic (a bug) into a
/// `reachplan.exceptions.InternalError` instead of aborting the interpreter.
pub fn guarded<T>(py: Python<'_>, f: impl FnOnce() -> reachplan_core::Result<T>) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(value)) => Ok(value),
        Ok(Err(error)) => Err(to_py_err(py, error)),
        Err(payload) => Err(internal(py, payload)),
    }
}

/// Like [`guarded`], with the GIL released while `f` runs (array evaluation).
pub fn guarded_without_gil<T: Send>(py: Python<'_>, f: impl FnOnce() -> reachplan_core::Result<T> + Send) -> PyResult<T> {
    match py.allow_threads(|| catch_unwind(AssertUnwindSafe(f))) {
        Ok(Ok(value)) => Ok(value),
        Ok(Err(error)) => Err(to_py_err(py, error)),
        Err(payload) => Err(internal(py, payload)),
    }
}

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

/// A Python exception of the class matching the error's kind, with `.argument` set.
pub fn to_py_err(py: Python<'_>, error: CoreError) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let module = py.import("reachplan.exceptions")?;
        let class = module.getattr(exception_name(error.kind))?;
        let instance = class.call1((error.message(), error.argument.clone()))?;
        Ok(PyErr::from_value(instance))
    };
    build().unwrap_or_else(|e| e)
}

/// Run `f`, turning a core error into its Python exception and a panic (a bug) into a
/// `reachplan.exceptions.InternalError` instead of aborting the interpreter.
pub fn guarded<T>(py: Python<'_>, f: impl FnOnce() -> reachplan_core::Result<T>) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(value)) => Ok(value),
        Ok(Err(error)) => Err(to_py_err(py, error)),
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".to_string());
            let message = format!("internal error in reachplan-core (please report): {what}");
            let build = || -> PyResult<PyErr> {
                let module = py.import("reachplan.exceptions")?;
                Ok(PyErr::from_value(module.getattr("InternalError")?.call1((message.clone(),))?))
            };
            Err(build().unwrap_or_else(|_| PyRuntimeError::new_err(message)))
        }
    }
}

//! Vectorcall entry points: argument parsing for functions defined with
//! `METH_FASTCALL | METH_KEYWORDS` directly (no `#[pyfunction]` wrapper).
//!
//! Planning one movement is a hot path whose useful work takes a few tens of nanoseconds, so
//! the generic keyword matching of PyO3's wrapper (a UTF-8 conversion and a string comparison
//! per keyword, ~25 ns each) is a large part of a call. Keywords written in Python source
//! are interned strings, so here they are matched by identity with interned parameter names
//! first, and by value only when that fails. Errors are the `TypeError`s Python itself raises
//! for bad calls, with the same wording.

use pyo3::exceptions::PyTypeError;
use pyo3::ffi;
use pyo3::prelude::*;
use pyo3::sync::GILOnceCell;
use pyo3::types::{PyDict, PyString, PyTuple};
use pyo3::Borrowed;
use std::ffi::CStr;

/// A Python signature `function(p_0, ..., p_{positional-1}, *, ...)`: the first `positional`
/// parameters are required and may be given by position or by keyword, the others are
/// keyword-only and optional.
pub struct Signature<const N: usize> {
    pub function: &'static str,
    pub parameters: [&'static str; N],
    pub positional: usize,
    names: GILOnceCell<[Py<PyString>; N]>,
}

/// The arguments of one call, by parameter (None: not given), borrowed from the caller.
pub type Arguments<'a, 'py, const N: usize> = [Option<Borrowed<'a, 'py, PyAny>>; N];

impl<const N: usize> Signature<N> {
    pub const fn new(function: &'static str, parameters: [&'static str; N], positional: usize) -> Self {
        Signature { function, parameters, positional, names: GILOnceCell::new() }
    }

    fn error(&self, what: String) -> PyErr {
        PyTypeError::new_err(format!("{}() {what}", self.function))
    }

    /// Call `function`, a Python implementation with this signature, with the arguments that
    /// were given: the required ones by position, the others (those given) by keyword.
    pub fn forward(&self, py: Python<'_>, function: &Py<PyAny>, given: &Arguments<'_, '_, N>) -> PyResult<Py<PyAny>> {
        let mut args = Vec::with_capacity(self.positional);
        for (name, value) in self.parameters.iter().zip(&given[..self.positional]) {
            match value {
                Some(value) => args.push(value.to_owned()),
                None => return Err(self.error(format!("missing required argument '{name}'"))),
            }
        }
        let kwargs = PyDict::new(py);
        for (name, value) in self.parameters[self.positional..].iter().zip(&given[self.positional..]) {
            if let Some(value) = value {
                kwargs.set_item(*name, value)?;
            }
        }
        function.call(py, PyTuple::new(py, args)?, Some(&kwargs))
    }

    /// CPython's message for more positional arguments than the signature takes (its
    /// positional parameters are all required, so no "from m to n" range).
    fn too_many_positional(&self, given: usize, keyword_only_given: usize) -> PyErr {
        let plural = |count: usize| if count == 1 { "" } else { "s" };
        let keyword_only = if keyword_only_given > 0 {
            format!(
                " positional argument{} (and {keyword_only_given} keyword-only argument{})",
                plural(given),
                plural(keyword_only_given)
            )
        } else {
            String::new()
        };
        let verb = if given == 1 && keyword_only_given == 0 { "was" } else { "were" };
        self.error(format!(
            "takes {} positional argument{} but {given}{keyword_only} {verb} given",
            self.positional,
            plural(self.positional)
        ))
    }

    /// The arguments of a vectorcall, by parameter.
    ///
    /// # Safety
    /// `args`, `nargs` and `kwnames` are what CPython passes to a `METH_FASTCALL |
    /// METH_KEYWORDS` function: `nargs` positional arguments followed by one value per entry
    /// of the tuple `kwnames` (or null), all valid for the duration of the call.
    pub unsafe fn parse<'a, 'py>(
        &self,
        py: Python<'py>,
        args: *const *mut ffi::PyObject,
        nargs: ffi::Py_ssize_t,
        kwnames: *mut ffi::PyObject,
    ) -> PyResult<Arguments<'a, 'py, N>> {
        // The checks and messages of CPython's own argument binding (Python/ceval.c), in its
        // order: keywords first, then too many positional arguments, then missing ones.
        let mut given: Arguments<'a, 'py, N> = [None; N];
        let nargs = nargs as usize;
        for (slot, index) in given.iter_mut().take(self.positional).zip(0..nargs) {
            // SAFETY: the caller guarantees `nargs` valid arguments.
            *slot = Some(unsafe { Borrowed::from_ptr(py, *args.add(index)) });
        }
        let mut keyword_only_given = 0;
        if !kwnames.is_null() {
            // SAFETY: a non-null kwnames is a valid object (a tuple of str).
            let kwnames = unsafe { Borrowed::from_ptr(py, kwnames) };
            let kwnames = kwnames.downcast::<PyTuple>()?;
            let names = self.names.get_or_init(py, || {
                self.parameters.map(|name| PyString::intern(py, name).unbind())
            });
            for (k, keyword) in kwnames.iter_borrowed().enumerate() {
                let index = match names.iter().position(|name| name.as_ptr() == keyword.as_ptr()) {
                    Some(index) => index,
                    None => {
                        let text = keyword.downcast::<PyString>()?.to_cow()?;
                        match self.parameters.iter().position(|name| *name == text) {
                            Some(index) => index,
                            None => {
                                return Err(self.error(format!(
                                    "got an unexpected keyword argument '{text}'"
                                )))
                            }
                        }
                    }
                };
                if given[index].is_some() {
                    return Err(self.error(format!(
                        "got multiple values for argument '{}'",
                        self.parameters[index]
                    )));
                }
                if index >= self.positional {
                    keyword_only_given += 1;
                }
                // SAFETY: one value follows the positional arguments per keyword.
                given[index] = Some(unsafe { Borrowed::from_ptr(py, *args.add(nargs + k)) });
            }
        }
        if nargs > self.positional {
            return Err(self.too_many_positional(nargs, keyword_only_given));
        }
        let missing: Vec<String> = (0..self.positional)
            .filter(|&index| given[index].is_none())
            .map(|index| format!("'{}'", self.parameters[index]))
            .collect();
        if !missing.is_empty() {
            let plural = if missing.len() == 1 { "" } else { "s" };
            let last = missing.len() - 1;
            let list = match last {
                0 => missing[0].clone(),
                1 => format!("{} and {}", missing[0], missing[1]),
                _ => format!("{}, and {}", missing[..last].join(", "), missing[last]),
            };
            return Err(self.error(format!(
                "missing {} required positional argument{plural}: {list}",
                missing.len()
            )));
        }
        Ok(given)
    }
}

/// Define `$name`, the C function CPython calls for a vectorcall entry point: the arguments
/// are parsed with `$signature` (a `static Signature<N>`) and handed to
/// `$body: fn(Python<'py>, Arguments<'_, 'py, N>) -> PyResult<Py<PyAny>>`. PyO3's trampoline
/// holds the GIL count and turns an error or a panic into a raised exception.
macro_rules! vectorcall {
    ($name:ident, $signature:path => $body:path) => {
        unsafe extern "C" fn $name(
            slf: *mut pyo3::ffi::PyObject,
            args: *const *mut pyo3::ffi::PyObject,
            nargs: pyo3::ffi::Py_ssize_t,
            kwnames: *mut pyo3::ffi::PyObject,
        ) -> *mut pyo3::ffi::PyObject {
            /// # Safety
            /// CPython's vectorcall arguments.
            unsafe fn parsed(
                py: pyo3::Python<'_>,
                _slf: *mut pyo3::ffi::PyObject,
                args: *const *mut pyo3::ffi::PyObject,
                nargs: pyo3::ffi::Py_ssize_t,
                kwnames: *mut pyo3::ffi::PyObject,
            ) -> pyo3::PyResult<*mut pyo3::ffi::PyObject> {
                // SAFETY: forwarded from CPython.
                let given = unsafe { $signature.parse(py, args, nargs, kwnames)? };
                $body(py, given).map(|object| object.into_ptr())
            }
            // SAFETY: CPython calls this with the GIL held and its vectorcall arguments.
            unsafe { pyo3::impl_::trampoline::fastcall_with_keywords(slf, args, nargs, kwnames, parsed) }
        }
    };
}
pub(crate) use vectorcall;

/// Add the vectorcall function `function` to `module` as `name`, with the docstring `doc`
/// (which starts with the signature in the form CPython reads into `__text_signature__`:
/// `name(...)\n--\n\n`).
pub fn add_function(
    module: &Bound<'_, pyo3::types::PyModule>,
    name: &'static CStr,
    doc: &'static CStr,
    function: ffi::PyCFunctionFastWithKeywords,
) -> PyResult<()> {
    // The method definition lives as long as the module: leaked once, at import.
    let definition = Box::leak(Box::new(ffi::PyMethodDef {
        ml_name: name.as_ptr(),
        ml_meth: ffi::PyMethodDefPointer { PyCFunctionFastWithKeywords: function },
        ml_flags: ffi::METH_FASTCALL | ffi::METH_KEYWORDS,
        ml_doc: doc.as_ptr(),
    }));
    let module_name = module.name()?;
    // SAFETY: a valid method definition that outlives the function, and a module name.
    let object = unsafe {
        Bound::from_owned_ptr_or_err(
            module.py(),
            ffi::PyCFunction_NewEx(definition, std::ptr::null_mut(), module_name.as_ptr()),
        )?
    };
    module.add(name.to_str().map_err(|_| PyTypeError::new_err("function name is not UTF-8"))?, object)
}

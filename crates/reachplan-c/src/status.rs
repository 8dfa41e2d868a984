//! Status codes, the per-thread last error, and the guard every exported function runs in.

use reachplan_core::{CoreError, ErrorKind};
use std::cell::RefCell;
use std::ffi::{c_char, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// The result of every call: `REACHPLAN_OK`, one code per kind of core error, or a failure of
/// the C interface itself (null pointer, buffer length, internal error). On any status other
/// than `REACHPLAN_OK` the outputs hold no result (a planner writes a NULL handle; a copy into
/// a short buffer writes only the needed length), and the `reachplan_last_error_*` functions
/// of the calling thread describe the failure.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum reachplan_status {
    /// Success.
    REACHPLAN_OK = 0,
    /// An argument violates its documented requirement (NaN, a duration <= 0, ...).
    REACHPLAN_INVALID_ARGUMENT = 1,
    /// The boundary conditions do not determine a unique optimum.
    REACHPLAN_ILL_POSED = 2,
    /// Well posed, but float64 cannot meet the accuracy contract.
    REACHPLAN_ILL_CONDITIONED = 3,
    /// No trajectory satisfies the constraints (a duration below the minimum time, ...).
    REACHPLAN_INFEASIBLE = 4,
    /// The request needs more memory or time than the documented limits allow.
    REACHPLAN_TOO_LARGE = 5,
    /// A pointer argument that must not be NULL was NULL.
    REACHPLAN_NULL_POINTER = 6,
    /// A buffer length (or axis index) does not match what the call reads or writes.
    REACHPLAN_BAD_LENGTH = 7,
    /// A bug in reachplan (a caught panic); please report the message.
    REACHPLAN_INTERNAL = 8,
}

use reachplan_status::*;

/// The status of a core error kind.
fn status_of(kind: ErrorKind) -> reachplan_status {
    match kind {
        ErrorKind::InvalidArgument => REACHPLAN_INVALID_ARGUMENT,
        ErrorKind::IllPosed => REACHPLAN_ILL_POSED,
        ErrorKind::IllConditioned => REACHPLAN_ILL_CONDITIONED,
        ErrorKind::Infeasible => REACHPLAN_INFEASIBLE,
        ErrorKind::TooLarge => REACHPLAN_TOO_LARGE,
    }
}

/// A failed call: its status and the error in the core's form (argument, requirement, value).
#[derive(Debug)]
pub(crate) struct Failure {
    pub status: reachplan_status,
    pub error: CoreError,
}

impl From<CoreError> for Failure {
    fn from(error: CoreError) -> Self {
        Failure { status: status_of(error.kind), error }
    }
}

impl Failure {
    /// A failure of the C interface: `argument` must be `requirement`, got `value`.
    #[cold]
    pub fn abi(status: reachplan_status, argument: &str, requirement: impl Into<String>, value: impl std::fmt::Display) -> Failure {
        // The kind is not reported (the status is); InvalidArgument is a placeholder.
        Failure { status, error: CoreError::invalid(argument, requirement, value) }
    }

    /// `argument` is NULL.
    #[cold]
    pub fn null(argument: &str) -> Failure {
        Failure::abi(REACHPLAN_NULL_POINTER, argument, "a non-null pointer", "NULL")
    }

    /// A panic caught at the boundary.
    #[cold]
    fn internal(payload: Box<dyn std::any::Any + Send>) -> Failure {
        let what = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".to_string());
        let error = CoreError::invalid("", "", "").with_detail(what);
        Failure { status: REACHPLAN_INTERNAL, error }
    }
}

/// The result type of the bodies of exported functions.
pub(crate) type Outcome<T = ()> = Result<T, Failure>;

/// The last failure on one thread, as C strings.
struct LastError {
    status: reachplan_status,
    argument: CString,
    requirement: CString,
    value: CString,
    message: CString,
}

thread_local! {
    static LAST_ERROR: RefCell<Option<LastError>> = const { RefCell::new(None) };
}

/// Text as a C string (an interior NUL, which no message should hold, is shown as `\0`).
fn c_text(text: &str) -> CString {
    CString::new(text.replace('\0', "\\0")).unwrap_or_default()
}

fn record(failure: Failure) -> reachplan_status {
    let Failure { status, error } = failure;
    let message = match status {
        REACHPLAN_INTERNAL => format!("internal error in reachplan (please report): {}", error.detail.as_deref().unwrap_or("")),
        _ => error.message(),
    };
    let last = LastError {
        status,
        argument: c_text(&error.argument),
        requirement: c_text(&error.requirement),
        value: c_text(&error.value),
        message: c_text(&message),
    };
    LAST_ERROR.with(|slot| *slot.borrow_mut() = Some(last));
    status
}

/// Run the body of an exported function: its failure becomes the returned status and this
/// thread's last error; a panic becomes `REACHPLAN_INTERNAL` (it never unwinds into C).
#[inline(always)]
pub(crate) fn guarded(body: impl FnOnce() -> Outcome) -> reachplan_status {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => REACHPLAN_OK,
        Ok(Err(failure)) => record(failure),
        Err(payload) => record(Failure::internal(payload)),
    }
}

/// Read one field of this thread's last error ("" when there is none).
fn last_error_field(field: impl Fn(&LastError) -> *const c_char) -> *const c_char {
    let read = || LAST_ERROR.with(|slot| slot.borrow().as_ref().map(&field));
    catch_unwind(AssertUnwindSafe(read)).ok().flatten().unwrap_or(c"".as_ptr())
}

/// The status of the last failed call on the calling thread, or `REACHPLAN_OK` if no call on
/// this thread has failed yet. Successful calls leave the last error as it is (like `errno`):
/// read it right after a call returned a status other than `REACHPLAN_OK`.
#[no_mangle]
pub extern "C" fn reachplan_last_error_status() -> reachplan_status {
    let read = || LAST_ERROR.with(|slot| slot.borrow().as_ref().map(|last| last.status));
    catch_unwind(read).ok().flatten().unwrap_or(REACHPLAN_OK)
}

/// The full sentence describing the last failed call on the calling thread: "`argument` must
/// be `requirement`, got `value`" and a further detail, if any ("" if none failed yet). The
/// text is owned by the library and stays valid until the next failing call on this thread.
#[no_mangle]
pub extern "C" fn reachplan_last_error_message() -> *const c_char {
    last_error_field(|last| last.message.as_ptr())
}

/// The name of the argument the last failed call on the calling thread rejected, as the
/// documentation spells it (`"duration"`, `"initial[1]"`, `"via_times[0]"`, `"out"`, ...);
/// "" for an internal error or if none failed yet. Valid until the next failing call on this
/// thread.
#[no_mangle]
pub extern "C" fn reachplan_last_error_argument() -> *const c_char {
    last_error_field(|last| last.argument.as_ptr())
}

/// What the rejected argument must be (the end of "`argument` must be ..."), for the last
/// failed call on the calling thread. Valid until the next failing call on this thread.
#[no_mangle]
pub extern "C" fn reachplan_last_error_requirement() -> *const c_char {
    last_error_field(|last| last.requirement.as_ptr())
}

/// The rejected value as text, for the last failed call on the calling thread. Valid until
/// the next failing call on this thread.
#[no_mangle]
pub extern "C" fn reachplan_last_error_value() -> *const c_char {
    last_error_field(|last| last.value.as_ptr())
}

/// The name of a status code (`"REACHPLAN_INFEASIBLE"`, ...), or `"unknown status"` for a
/// number that is none. A static string.
#[no_mangle]
pub extern "C" fn reachplan_status_name(status: i32) -> *const c_char {
    let name = match status {
        0 => c"REACHPLAN_OK",
        1 => c"REACHPLAN_INVALID_ARGUMENT",
        2 => c"REACHPLAN_ILL_POSED",
        3 => c"REACHPLAN_ILL_CONDITIONED",
        4 => c"REACHPLAN_INFEASIBLE",
        5 => c"REACHPLAN_TOO_LARGE",
        6 => c"REACHPLAN_NULL_POINTER",
        7 => c"REACHPLAN_BAD_LENGTH",
        8 => c"REACHPLAN_INTERNAL",
        _ => c"unknown status",
    };
    name.as_ptr()
}

/// The library's version, `"major.minor.patch"`, a static string.
#[no_mangle]
pub extern "C" fn reachplan_version() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr().cast()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::CStr;

    fn text(pointer: *const c_char) -> String {
        unsafe { CStr::from_ptr(pointer) }.to_str().unwrap().to_string()
    }

    #[test]
    fn every_core_kind_has_its_own_status() {
        let kinds = [ErrorKind::InvalidArgument, ErrorKind::IllPosed, ErrorKind::IllConditioned, ErrorKind::Infeasible, ErrorKind::TooLarge];
        let statuses: Vec<_> = kinds.iter().map(|k| status_of(*k)).collect();
        for (i, a) in statuses.iter().enumerate() {
            assert_ne!(*a, REACHPLAN_OK);
            assert!(statuses[i + 1..].iter().all(|b| b != a));
            assert_eq!(text(reachplan_status_name(*a as i32)), format!("{a:?}"));
        }
    }

    #[test]
    fn a_core_error_is_recorded_with_its_argument_and_message() {
        let status = guarded(|| Err(CoreError::new(ErrorKind::Infeasible, "duration", "at least 0.6 s", "0.5").into()));
        assert_eq!(status, REACHPLAN_INFEASIBLE);
        assert_eq!(reachplan_last_error_status(), REACHPLAN_INFEASIBLE);
        assert_eq!(text(reachplan_last_error_argument()), "duration");
        assert_eq!(text(reachplan_last_error_requirement()), "at least 0.6 s");
        assert_eq!(text(reachplan_last_error_value()), "0.5");
        assert_eq!(text(reachplan_last_error_message()), "duration must be at least 0.6 s, got 0.5");
        // A success leaves it in place.
        assert_eq!(guarded(|| Ok(())), REACHPLAN_OK);
        assert_eq!(reachplan_last_error_status(), REACHPLAN_INFEASIBLE);
    }

    #[test]
    fn a_panic_becomes_an_internal_error() {
        let status = guarded(|| panic!("broken invariant"));
        assert_eq!(status, REACHPLAN_INTERNAL);
        assert_eq!(text(reachplan_last_error_argument()), "");
        assert_eq!(text(reachplan_last_error_message()), "internal error in reachplan (please report): broken invariant");
    }

    #[test]
    fn the_last_error_is_per_thread() {
        guarded(|| Err(Failure::null("trajectory")));
        std::thread::spawn(|| assert_eq!(reachplan_last_error_status(), REACHPLAN_OK)).join().unwrap();
        assert_eq!(reachplan_last_error_status(), REACHPLAN_NULL_POINTER);
        assert_eq!(text(reachplan_last_error_message()), "trajectory must be a non-null pointer, got NULL");
    }

    #[test]
    fn unknown_status_numbers_have_a_name() {
        assert_eq!(text(reachplan_status_name(99)), "unknown status");
        assert_eq!(text(reachplan_version()), env!("CARGO_PKG_VERSION"));
    }
}

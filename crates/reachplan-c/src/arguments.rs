//! C pointers and lengths as the core's plain values (null pointers and lengths only; every
//! value check is the core's).

use crate::status::{reachplan_status, Failure, Outcome};
use reachplan_core::request::Values;

/// `length` numbers at `pointer` (NULL only when `length` is 0).
///
/// # Safety
/// A non-null `pointer` must point to `length` readable, aligned doubles that outlive the use.
#[inline(always)]
pub(crate) unsafe fn numbers<'a>(argument: &str, pointer: *const f64, length: usize) -> Outcome<&'a [f64]> {
    if length == 0 {
        return Ok(&[]);
    }
    if pointer.is_null() {
        return Err(Failure::null(argument));
    }
    Ok(std::slice::from_raw_parts(pointer, length))
}

/// `length` writable numbers at `pointer` (NULL only when `length` is 0).
///
/// # Safety
/// A non-null `pointer` must point to `length` writable, aligned doubles, not read elsewhere
/// during the call.
#[inline(always)]
pub(crate) unsafe fn numbers_mut<'a>(argument: &str, pointer: *mut f64, length: usize) -> Outcome<&'a mut [f64]> {
    if length == 0 {
        return Ok(&mut []);
    }
    if pointer.is_null() {
        return Err(Failure::null(argument));
    }
    Ok(std::slice::from_raw_parts_mut(pointer, length))
}

/// The target of an output pointer.
///
/// # Safety
/// A non-null `pointer` must be valid for writes.
#[inline(always)]
pub(crate) unsafe fn output<'a, T>(argument: &str, pointer: *mut T) -> Outcome<&'a mut T> {
    pointer.as_mut().ok_or_else(|| Failure::null(argument))
}

/// A position (or derivative) of a movement with `dims` axes, read from `dims` numbers: one
/// number for a 1-D movement (as the Python package passes a float), else one per axis.
///
/// # Safety
/// As [`numbers`] with length `dims`.
#[inline(always)]
pub(crate) unsafe fn position(argument: &str, pointer: *const f64, dims: usize) -> Outcome<Values> {
    let given = numbers(argument, pointer, dims)?;
    Ok(per_axis(given))
}

/// The core's values of one number per axis (a number for a 1-D movement).
#[inline(always)]
pub(crate) fn per_axis(given: &[f64]) -> Values {
    if given.len() == 1 {
        Values::scalar(given[0])
    } else {
        Values::vector(given)
    }
}

/// `count * dims` (a buffer length), or BAD_LENGTH when it overflows.
pub(crate) fn product(argument: &str, count: usize, dims: usize) -> Outcome<usize> {
    count.checked_mul(dims).ok_or_else(|| {
        Failure::abi(reachplan_status::REACHPLAN_BAD_LENGTH, argument, "a count whose product with dims fits in size_t", count)
    })
}

/// An optional number given by pointer (NULL: not given).
///
/// # Safety
/// A non-null `pointer` must point to a readable value.
#[inline(always)]
pub(crate) unsafe fn optional<T: Copy>(pointer: *const T) -> Option<T> {
    pointer.as_ref().copied()
}

//! The opaque trajectory handle and its accessors.

use crate::arguments::{numbers, numbers_mut, output, product};
use crate::status::{guarded, reachplan_status, Failure, Outcome};
use reachplan_core::Trajectory;

/// A planned movement: an opaque handle made by a planning function
/// (`reachplan_minimum_effort`, ...) and released by `reachplan_trajectory_free`. Only a
/// re-planning call (`reachplan_minimum_effort_into`, `reachplan_minimum_time_into`) changes
/// it, so one handle may be read (evaluated, queried, superposed) from any number of threads
/// at once; only re-planning and `reachplan_trajectory_free` must not race with its use.
pub struct reachplan_trajectory {
    pub(crate) trajectory: Trajectory,
    pub(crate) details: Details,
}

/// The model's data beyond the trajectory.
pub(crate) enum Details {
    /// No switch or via times.
    Plain,
    /// The minimum-time model of this order: switch times from the core's fractions.
    MinimumTime { order: usize },
    /// Bounded effort: the arc boundaries of each axis, s.
    Arcs(Vec<Vec<f64>>),
    /// Via points: the passage times, s.
    Via(Vec<f64>),
}

impl reachplan_trajectory {
    /// A new handle written to `out`.
    pub(crate) fn publish(trajectory: Trajectory, details: Details, out: &mut *mut reachplan_trajectory) {
        *out = Box::into_raw(Box::new(reachplan_trajectory { trajectory, details }));
    }

    /// Replace the movement of this handle (a `_into` planning call).
    #[inline(always)]
    pub(crate) fn replace(&mut self, trajectory: Trajectory, details: Details) {
        self.trajectory = trajectory;
        if matches!(self.details, Details::Plain) {
            // Nothing to release: overwritten without the call to its drop.
            // SAFETY: `self.details` is a valid, initialised `Details::Plain`, which owns no
            // resources, so not running its drop leaks nothing.
            unsafe { std::ptr::write(&mut self.details, details) };
        } else {
            self.details = details;
        }
    }
}

/// The handle behind a pointer.
///
/// # Safety
/// A non-null `pointer` must be a live handle from this library.
#[inline(always)]
pub(crate) unsafe fn handle<'a>(argument: &str, pointer: *const reachplan_trajectory) -> Outcome<&'a reachplan_trajectory> {
    pointer.as_ref().ok_or_else(|| Failure::null(argument))
}

/// Copy `values` into `out` (room for `capacity` numbers) and write their number to `length`:
/// with `out` NULL and `capacity` 0 only the length is written; a smaller non-zero room is
/// BAD_LENGTH.
unsafe fn copy_out(values: &[f64], out: *mut f64, capacity: usize, length: *mut usize) -> Outcome {
    let length = output("length", length)?;
    *length = values.len();
    if capacity == 0 && out.is_null() {
        return Ok(());
    }
    if capacity < values.len() {
        return Err(Failure::abi(
            reachplan_status::REACHPLAN_BAD_LENGTH,
            "capacity",
            format!("at least the number of values ({})", values.len()),
            capacity,
        ));
    }
    numbers_mut("out", out, values.len())?.copy_from_slice(values);
    Ok(())
}

/// Release a trajectory. NULL is ignored. The handle must not be used afterwards, nor be in
/// use by another thread during the call.
#[no_mangle]
pub unsafe extern "C" fn reachplan_trajectory_free(trajectory: *mut reachplan_trajectory) {
    if !trajectory.is_null() {
        let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| drop(Box::from_raw(trajectory))));
    }
}

/// Write the number of axes (dimensions) of the movement to `*dims`.
#[no_mangle]
pub unsafe extern "C" fn reachplan_trajectory_dims(trajectory: *const reachplan_trajectory, dims: *mut usize) -> reachplan_status {
    guarded(|| {
        *output("dims", dims)? = handle("trajectory", trajectory)?.trajectory.dims();
        Ok(())
    })
}

/// Write the time of the start, s, to `*start_time`.
#[no_mangle]
pub unsafe extern "C" fn reachplan_trajectory_start_time(trajectory: *const reachplan_trajectory, start_time: *mut f64) -> reachplan_status {
    guarded(|| {
        *output("start_time", start_time)? = handle("trajectory", trajectory)?.trajectory.start_time();
        Ok(())
    })
}

/// Write the movement time T, s, to `*duration`.
#[no_mangle]
pub unsafe extern "C" fn reachplan_trajectory_duration(trajectory: *const reachplan_trajectory, duration: *mut f64) -> reachplan_status {
    guarded(|| {
        *output("duration", duration)? = handle("trajectory", trajectory)?.trajectory.duration();
        Ok(())
    })
}

/// Write the time of the end (start time plus duration), s, to `*end_time`.
#[no_mangle]
pub unsafe extern "C" fn reachplan_trajectory_end_time(trajectory: *const reachplan_trajectory, end_time: *mut f64) -> reachplan_status {
    guarded(|| {
        *output("end_time", end_time)? = handle("trajectory", trajectory)?.trajectory.end_time();
        Ok(())
    })
}

/// Write the value of the criterion the model minimises (physical units) to `*cost`:
/// `1/2 int (x^(n))^2 dt` summed over axes for minimum effort, the duration for minimum time,
/// the full criterion (26) with weighted boundary conditions; NaN for a model that minimises
/// nothing (a superposition, a target jump). `REACHPLAN_ILL_CONDITIONED` when it overflows.
#[no_mangle]
pub unsafe extern "C" fn reachplan_trajectory_cost(trajectory: *const reachplan_trajectory, cost: *mut f64) -> reachplan_status {
    guarded(|| {
        let value = handle("trajectory", trajectory)?.trajectory.checked_cost()?;
        *output("cost", cost)? = value;
        Ok(())
    })
}

/// Copy the switch times of axis `axis` (s, increasing, from the start time to the end time)
/// into `out` and write their number to `*length`: the n + 1 instants of the bang-bang control
/// of a minimum-time movement (the same on every axis), the arc boundaries of a
/// bounded-effort movement; none (length 0) for other models. Call with `out` NULL and
/// `capacity` 0 to read the length only; a non-zero `capacity` below it is
/// `REACHPLAN_BAD_LENGTH` (nothing copied, `*length` written). `axis` >= dims is
/// `REACHPLAN_BAD_LENGTH`.
#[no_mangle]
pub unsafe extern "C" fn reachplan_trajectory_switch_times(
    trajectory: *const reachplan_trajectory,
    axis: usize,
    out: *mut f64,
    capacity: usize,
    length: *mut usize,
) -> reachplan_status {
    guarded(|| {
        let handle = handle("trajectory", trajectory)?;
        let dims = handle.trajectory.dims();
        if axis >= dims {
            return Err(Failure::abi(reachplan_status::REACHPLAN_BAD_LENGTH, "axis", format!("an axis index below dims ({dims})"), axis));
        }
        match &handle.details {
            Details::MinimumTime { order } => {
                let trajectory = &handle.trajectory;
                let times = reachplan_core::minimum_time::switch_times(*order, trajectory.start_time(), trajectory.duration())?;
                copy_out(&times, out, capacity, length)
            }
            Details::Arcs(arcs) => copy_out(&arcs[axis], out, capacity, length),
            Details::Plain | Details::Via(_) => copy_out(&[], out, capacity, length),
        }
    })
}

/// Copy the passage times of the via points (s, as given or the optimal ones) into `out` and
/// write their number to `*length`; none (length 0) for a movement without via points.
/// Lengths as for `reachplan_trajectory_switch_times`.
#[no_mangle]
pub unsafe extern "C" fn reachplan_trajectory_via_times(
    trajectory: *const reachplan_trajectory,
    out: *mut f64,
    capacity: usize,
    length: *mut usize,
) -> reachplan_status {
    guarded(|| match &handle("trajectory", trajectory)?.details {
        Details::Via(times) => copy_out(times, out, capacity, length),
        _ => copy_out(&[], out, capacity, length),
    })
}

/// Write the `nu`-th time derivative (m/s^nu; nu = 0 is the position) of every axis at time
/// `time` (s) into `out`, which holds `out_length` = dims numbers. Outside [start time, end
/// time] the boundary state holds (the position at the nearest end, derivatives zero); a NaN
/// time gives NaN.
#[no_mangle]
pub unsafe extern "C" fn reachplan_trajectory_evaluate_at(
    trajectory: *const reachplan_trajectory,
    time: f64,
    nu: usize,
    out: *mut f64,
    out_length: usize,
) -> reachplan_status {
    guarded(|| {
        let trajectory = &handle("trajectory", trajectory)?.trajectory;
        let out = numbers_mut("out", out, checked_length(out_length, trajectory.dims())?)?;
        trajectory.evaluate_at(time, nu, out)?;
        Ok(())
    })
}

/// Write the `nu`-th time derivative at each of the `count` times of `times` (s) into `out`,
/// which holds `out_length` = count * dims numbers, row-major: time, then axis (`out[k * dims
/// + d]` is axis d at `times[k]`). Values as `reachplan_trajectory_evaluate_at`. Large arrays
/// are evaluated in parallel. `out` may overlap `times` (the times are then copied first).
#[no_mangle]
pub unsafe extern "C" fn reachplan_trajectory_evaluate(
    trajectory: *const reachplan_trajectory,
    times: *const f64,
    count: usize,
    nu: usize,
    out: *mut f64,
    out_length: usize,
) -> reachplan_status {
    guarded(|| {
        let trajectory = &handle("trajectory", trajectory)?.trajectory;
        let needed = checked_length(out_length, product("count", count, trajectory.dims())?)?;
        let given = numbers("times", times, count)?;
        if needed > 0 && out.is_null() {
            return Err(Failure::null("out"));
        }
        let (start, end) = (out as usize, out as usize + needed * std::mem::size_of::<f64>());
        let (from, to) = (times as usize, times as usize + count * std::mem::size_of::<f64>());
        if count > 0 && start < to && from < end {
            // Overlapping buffers: the times are read before anything is written.
            let copied = given.to_vec();
            trajectory.evaluate(&copied, nu, numbers_mut("out", out, needed)?)?;
        } else {
            trajectory.evaluate(given, nu, numbers_mut("out", out, needed)?)?;
        }
        Ok(())
    })
}

/// `out_length` if it is `needed`, else BAD_LENGTH.
#[inline(always)]
fn checked_length(out_length: usize, needed: usize) -> Outcome<usize> {
    if out_length == needed {
        Ok(needed)
    } else {
        Err(Failure::abi(reachplan_status::REACHPLAN_BAD_LENGTH, "out_length", format!("the number of values written ({needed})"), out_length))
    }
}

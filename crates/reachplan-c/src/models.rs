//! The other planners: Beta profile, minimum time, bounded effort, target jump and
//! superposition (conversion and the core call only).

use crate::arguments::{numbers, optional, output, position};
use crate::status::{guarded, reachplan_status, Failure, Outcome};
use crate::trajectory::{handle, reachplan_trajectory, Details};
use reachplan_core::bounded_effort::{self, BoundedEffortRequest};
use reachplan_core::minimum_effort::{self, Movement};
use reachplan_core::request::{self, Order};
use reachplan_core::superposition;
use reachplan_core::Trajectory;

/// The optional arguments of `reachplan_beta_profile`.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct reachplan_beta_profile_options {
    /// Time of the start, s (default 0).
    pub start_time: f64,
}

/// The default options of `reachplan_beta_profile`: start time 0.
#[no_mangle]
pub extern "C" fn reachplan_beta_profile_options_default() -> reachplan_beta_profile_options {
    reachplan_beta_profile_options { start_time: 0.0 }
}

/// Plan the asymmetric Beta profile (eq. 17): the position follows the regularised incomplete
/// Beta function `I_s(a, b)` of s = (t - start_time) / duration from `start` to `end` (dims
/// numbers each) in `duration` s; a = b = n is minimum effort of order n. `options` may be
/// NULL (the defaults). Writes a new handle to `*trajectory` (NULL on failure).
#[no_mangle]
pub unsafe extern "C" fn reachplan_beta_profile(
    dims: usize,
    start: *const f64,
    end: *const f64,
    duration: f64,
    a: f64,
    b: f64,
    options: *const reachplan_beta_profile_options,
    trajectory: *mut *mut reachplan_trajectory,
) -> reachplan_status {
    guarded(|| {
        let out = output("trajectory", trajectory)?;
        *out = std::ptr::null_mut();
        let options = optional(options).unwrap_or_else(|| reachplan_beta_profile_options_default());
        let (from, to, _) = request::positions(&position("start", start, dims)?, &position("end", end, dims)?)?;
        let movement = Movement { start: &from, end: &to, start_time: options.start_time, duration };
        reachplan_trajectory::publish(minimum_effort::beta(movement, a, b)?, Details::Plain, out);
        Ok(())
    })
}

/// The optional arguments of `reachplan_minimum_time`: exactly one of `max_control` and
/// `duration` must be given (non-NULL).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct reachplan_minimum_time_options {
    /// Order n of the integrator whose n-th derivative is bounded: 1 velocity, 2
    /// acceleration, 3 jerk (default), 4 snap, ... up to 30.
    pub order: f64,
    /// Time of the start, s (default 0).
    pub start_time: f64,
    /// The bound U on `|x^(n)|`, m/s^n: dims numbers (one per axis), or NULL.
    pub max_control: *const f64,
    /// The movement time T, s, instead of `max_control` (the smallest bound achieving it),
    /// or NULL.
    pub duration: *const f64,
}

/// The default options of `reachplan_minimum_time`: order 3, start time 0, neither bound nor
/// duration (set one of them).
#[no_mangle]
pub extern "C" fn reachplan_minimum_time_options_default() -> reachplan_minimum_time_options {
    reachplan_minimum_time_options { order: 3.0, start_time: 0.0, max_control: std::ptr::null(), duration: std::ptr::null() }
}

/// Plan the rest-to-rest minimum-time movement with `|x^(n)| <= max_control` (Section IV)
/// from `start` to `end` (dims numbers each; they must differ): a bang-bang control with n
/// intervals; several axes follow one straight line synchronised to the slowest axis. Its
/// cost is the duration; `reachplan_trajectory_switch_times` gives the n + 1 switch times.
/// `options` must give the bound or the duration. Writes a new handle to `*trajectory`
/// (NULL on failure).
#[no_mangle]
pub unsafe extern "C" fn reachplan_minimum_time(
    dims: usize,
    start: *const f64,
    end: *const f64,
    options: *const reachplan_minimum_time_options,
    trajectory: *mut *mut reachplan_trajectory,
) -> reachplan_status {
    guarded(|| {
        let out = output("trajectory", trajectory)?;
        *out = std::ptr::null_mut();
        let (planned, details) = plan_minimum_time(dims, start, end, options)?;
        reachplan_trajectory::publish(planned, details, out);
        Ok(())
    })
}

/// Plan as `reachplan_minimum_time` into the existing handle `trajectory` (made by any
/// planning function), replacing its movement, without allocating. On failure the handle
/// keeps its movement. The handle must not be in use by another thread during the call.
#[no_mangle]
pub unsafe extern "C" fn reachplan_minimum_time_into(
    dims: usize,
    start: *const f64,
    end: *const f64,
    options: *const reachplan_minimum_time_options,
    trajectory: *mut reachplan_trajectory,
) -> reachplan_status {
    guarded(|| {
        let handle = output("trajectory", trajectory)?;
        let (planned, details) = plan_minimum_time(dims, start, end, options)?;
        handle.replace(planned, details);
        Ok(())
    })
}

/// The movement of a `reachplan_minimum_time` call and its details.
///
/// # Safety
/// As `reachplan_minimum_time`.
#[inline(always)]
unsafe fn plan_minimum_time(
    dims: usize,
    start: *const f64,
    end: *const f64,
    options: *const reachplan_minimum_time_options,
) -> Outcome<(Trajectory, Details)> {
    let options = optional(options).unwrap_or_else(|| reachplan_minimum_time_options_default());
    let bound = if options.max_control.is_null() { None } else { Some(position("max_control", options.max_control, dims)?) };
    let (start, end) = (position("start", start, dims)?, position("end", end, dims)?);
    let plan = request::plan_minimum_time(&start, &end, Order::Real(options.order), bound.as_ref(), optional(options.duration), options.start_time)?;
    Ok((plan.trajectory, Details::MinimumTime { order: plan.order }))
}

/// The optional arguments of `reachplan_bounded_effort`.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct reachplan_bounded_effort_options {
    /// Order n >= 2 of the integrator whose n-th derivative is bounded (default 3, jerk), up
    /// to 12.
    pub order: f64,
    /// Time of the start, s (default 0).
    pub start_time: f64,
    /// Order m of the minimised derivative, or NULL (default) for n - 1 (the only order the
    /// model solves).
    pub cost_order: *const usize,
    /// Intervals of the structure-identification QP used when the large-duration structure
    /// fails (default 1000; 4n to 100000).
    pub intervals: usize,
}

/// The default options of `reachplan_bounded_effort`: order 3, start time 0, cost order
/// n - 1, 1000 intervals.
#[no_mangle]
pub extern "C" fn reachplan_bounded_effort_options_default() -> reachplan_bounded_effort_options {
    reachplan_bounded_effort_options { order: 3.0, start_time: 0.0, cost_order: std::ptr::null(), intervals: 1000 }
}

/// Plan the movement minimising `1/2 int (x^(n-1))^2 dt` subject to `|x^(n)| <= max_control`
/// (dims numbers, m/s^n) from `start` to `end` in `duration` s (at least the minimum time,
/// else `REACHPLAN_INFEASIBLE`): per axis an exact piecewise polynomial whose arc boundaries
/// `reachplan_trajectory_switch_times` gives. `options` may be NULL (the defaults). Writes a
/// new handle to `*trajectory` (NULL on failure).
#[no_mangle]
pub unsafe extern "C" fn reachplan_bounded_effort(
    dims: usize,
    start: *const f64,
    end: *const f64,
    duration: f64,
    max_control: *const f64,
    options: *const reachplan_bounded_effort_options,
    trajectory: *mut *mut reachplan_trajectory,
) -> reachplan_status {
    guarded(|| {
        let out = output("trajectory", trajectory)?;
        *out = std::ptr::null_mut();
        let options = optional(options).unwrap_or_else(|| reachplan_bounded_effort_options_default());
        let bounds = numbers("max_control", max_control, dims)?;
        let (from, to, _) = request::positions(&position("start", start, dims)?, &position("end", end, dims)?)?;
        let plan = bounded_effort::plan(&BoundedEffortRequest {
            start: &from,
            end: &to,
            start_time: options.start_time,
            duration,
            order: request::integer_order(Order::Real(options.order), "bounded-effort")?,
            cost_order: optional(options.cost_order),
            max_control: bounds,
            intervals: options.intervals,
        })?;
        let arcs = plan.arcs.into_iter().map(|axis| axis.switch_times).collect();
        reachplan_trajectory::publish(plan.trajectory, Details::Arcs(arcs), out);
        Ok(())
    })
}

/// The optional arguments of `reachplan_target_jump`.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct reachplan_target_jump_options {
    /// Order n of both minimum-effort movements (default 3, minimum jerk).
    pub order: f64,
    /// Reaction delay >= 0 s: the second movement starts at `jump_time + delay` (default 0).
    pub delay: f64,
    /// Duration of the second movement, s, or NULL (default) for `duration`.
    pub second_duration: *const f64,
}

/// The default options of `reachplan_target_jump`: order 3, no delay, the second movement as
/// long as the first.
#[no_mangle]
pub extern "C" fn reachplan_target_jump_options_default() -> reachplan_target_jump_options {
    reachplan_target_jump_options { order: 3.0, delay: 0.0, second_duration: std::ptr::null() }
}

/// Plan the double-step target jump (Flash and Henis 1991): the movement from `start` to
/// `first_target` in `duration` s starting at time 0, superposed with the movement from
/// `first_target` to `second_target` starting at `jump_time + delay` (dims numbers each).
/// Its cost is NaN (no criterion). `options` may be NULL (the defaults). Writes a new handle
/// to `*trajectory` (NULL on failure).
#[no_mangle]
pub unsafe extern "C" fn reachplan_target_jump(
    dims: usize,
    start: *const f64,
    first_target: *const f64,
    second_target: *const f64,
    duration: f64,
    jump_time: f64,
    options: *const reachplan_target_jump_options,
    trajectory: *mut *mut reachplan_trajectory,
) -> reachplan_status {
    guarded(|| {
        let out = output("trajectory", trajectory)?;
        *out = std::ptr::null_mut();
        let options = optional(options).unwrap_or_else(|| reachplan_target_jump_options_default());
        let start = position("start", start, dims)?;
        let first = position("first_target", first_target, dims)?;
        let second = position("second_target", second_target, dims)?;
        let n = request::integer_order(Order::Real(options.order), "target-jump")?;
        let (planned, _) = superposition::target_jump(&start, &first, &second, duration, jump_time, n, options.delay, optional(options.second_duration))?;
        reachplan_trajectory::publish(planned, Details::Plain, out);
        Ok(())
    })
}

/// Superpose `count` trajectories (`parts`, all with the same number of axes): the sum of
/// their displacements from their start positions, added to the start position of
/// `parts[0]`, from the earliest start to the latest end. Its cost is NaN. The parts stay
/// owned by the caller (the result does not borrow them). Writes a new handle to
/// `*trajectory` (NULL on failure).
#[no_mangle]
pub unsafe extern "C" fn reachplan_superpose(
    parts: *const *const reachplan_trajectory,
    count: usize,
    trajectory: *mut *mut reachplan_trajectory,
) -> reachplan_status {
    guarded(|| {
        let out = output("trajectory", trajectory)?;
        *out = std::ptr::null_mut();
        if count > 0 && parts.is_null() {
            return Err(Failure::null("parts"));
        }
        let pointers = if count == 0 { &[][..] } else { std::slice::from_raw_parts(parts, count) };
        let mut trajectories = Vec::with_capacity(count);
        for (k, part) in pointers.iter().enumerate() {
            trajectories.push(handle(&format!("parts[{k}]"), *part)?.trajectory.clone());
        }
        reachplan_trajectory::publish(superposition::superpose(&trajectories)?, Details::Plain, out);
        Ok(())
    })
}

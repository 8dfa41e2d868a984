//! `reachplan_minimum_effort` (paper Sections II and III, and via points): conversion to the
//! core's `EffortRequest` / `ViaRequest` and the call.

use crate::arguments::{numbers, optional, output, per_axis, position, product};
use crate::status::{guarded, reachplan_status, Failure, Outcome};
use crate::trajectory::{reachplan_trajectory, Details};
use reachplan_core::request::{self, EffortRequest, Entry, Order, State, Values, Weight};
use reachplan_core::via_points::{self, ViaRequest};
use reachplan_core::Trajectory;

/// How one boundary entry (a position or one derivative at one end) binds, the values of
/// `reachplan_boundary_entry.condition` and of the `start_condition` / `end_condition` options.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum reachplan_condition {
    /// A hard condition: the derivative equals the value (the default).
    REACHPLAN_FIXED = 0,
    /// Free: settled by the optimisation (the value is not read).
    REACHPLAN_NATURAL = 1,
    /// Soft: the penalty `1/2 w (x^(i) - target)^2` of criterion (26) with the physical
    /// weight w >= 0 (0 is natural, infinity fixed).
    REACHPLAN_WEIGHTED = 2,
    /// Soft, with the dimensionless normalised weight `wbar_i = w_i T^(2n-1-2i)` >= 0.
    REACHPLAN_NORMALIZED_WEIGHTED = 3,
}

/// One boundary entry: the i-th time derivative (i = 1, 2, ...) at one end of the movement.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct reachplan_boundary_entry {
    /// A `reachplan_condition` value.
    pub condition: i32,
    /// dims numbers (m/s^i): the value of a fixed entry or the target of a weighted one; not
    /// read (may be NULL) for a natural entry.
    pub value: *const f64,
    /// The weight of a weighted entry (physical or normalised, as `condition` says).
    pub weight: f64,
}

/// The optional arguments of `reachplan_minimum_effort`; start from
/// `reachplan_minimum_effort_options_default()` and set what differs.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct reachplan_minimum_effort_options {
    /// Order n of the criterion `1/2 int (x^(n))^2 dt`: 1 constant velocity, 2 minimum
    /// acceleration, 3 minimum jerk (default), 4 minimum snap, ... up to 100. A non-integer
    /// order >= 1 gives the fractional profile `I_s(n, n)` (rest to rest only).
    pub order: f64,
    /// Time of the start, s (default 0).
    pub start_time: f64,
    /// Derivatives 1, 2, ... at the start (`initial_count` entries; NULL and 0 for at rest,
    /// the default). Missing trailing derivatives are zero.
    pub initial_entries: *const reachplan_boundary_entry,
    /// Number of entries of `initial_entries`.
    pub initial_count: usize,
    /// Derivatives 1, 2, ... at the end, as `initial_entries`.
    pub final_entries: *const reachplan_boundary_entry,
    /// Number of entries of `final_entries`.
    pub final_count: usize,
    /// How the start position binds (a `reachplan_condition`; default `REACHPLAN_FIXED`); for
    /// a weighted start, `start` is the target.
    pub start_condition: i32,
    /// The weight of a weighted start position.
    pub start_weight: f64,
    /// How the end position binds, as `start_condition`.
    pub end_condition: i32,
    /// The weight of a weighted end position.
    pub end_weight: f64,
    /// Positions to pass through: `via_count` rows of dims numbers (row-major), or NULL.
    /// With via points (or via times) the result is piecewise polynomial of degree 2n - 1
    /// with 2n - 2 continuous derivatives; integer orders up to 16.
    pub via: *const f64,
    /// Number of via points.
    pub via_count: usize,
    /// Absolute passage times of the via points (`via_count` numbers, strictly increasing
    /// inside the movement, s), or NULL (default) for the passage times that minimise the
    /// criterion.
    pub via_times: *const f64,
}

/// The default options: order 3 (minimum jerk), start time 0, at rest at both ends, fixed
/// positions, no via points.
#[no_mangle]
pub extern "C" fn reachplan_minimum_effort_options_default() -> reachplan_minimum_effort_options {
    reachplan_minimum_effort_options {
        order: 3.0,
        start_time: 0.0,
        initial_entries: std::ptr::null(),
        initial_count: 0,
        final_entries: std::ptr::null(),
        final_count: 0,
        start_condition: reachplan_condition::REACHPLAN_FIXED as i32,
        start_weight: 0.0,
        end_condition: reachplan_condition::REACHPLAN_FIXED as i32,
        end_weight: 0.0,
        via: std::ptr::null(),
        via_count: 0,
        via_times: std::ptr::null(),
    }
}

/// The core's entry of a condition with its value (read only when the condition needs it).
fn entry(argument: &dyn Fn() -> String, condition: i32, value: &dyn Fn() -> Outcome<Values>, weight: f64) -> Outcome<Entry> {
    use reachplan_condition::*;
    Ok(match condition {
        c if c == REACHPLAN_FIXED as i32 => Entry::Value(value()?),
        c if c == REACHPLAN_NATURAL as i32 => Entry::Natural,
        c if c == REACHPLAN_WEIGHTED as i32 => Entry::Weighted { target: value()?, weight: Weight::Physical(weight) },
        c if c == REACHPLAN_NORMALIZED_WEIGHTED as i32 => Entry::Weighted { target: value()?, weight: Weight::Normalized(weight) },
        other => {
            return Err(Failure::abi(
                reachplan_status::REACHPLAN_INVALID_ARGUMENT,
                &argument(),
                "a reachplan_condition (REACHPLAN_FIXED, REACHPLAN_NATURAL, REACHPLAN_WEIGHTED or REACHPLAN_NORMALIZED_WEIGHTED)",
                other,
            ))
        }
    })
}

/// The derivatives at one end (`side` is "initial" or "final").
unsafe fn state(side: &str, entries: *const reachplan_boundary_entry, count: usize, dims: usize) -> Outcome<State> {
    if count == 0 {
        return Ok(State::AtRest);
    }
    if entries.is_null() {
        return Err(Failure::null(&format!("{side}_entries")));
    }
    let given = std::slice::from_raw_parts(entries, count);
    let mut list = Vec::with_capacity(count);
    for (i, item) in given.iter().enumerate() {
        let value = || position(&format!("{side}[{i}].value"), item.value, dims);
        list.push(entry(&|| format!("{side}[{i}].condition"), item.condition, &value, item.weight)?);
    }
    Ok(State::Entries(list))
}

/// Plan the movement from `start` to `end` (dims numbers each, any length unit, m below) in
/// `duration` s minimising `1/2 int (x^(n))^2 dt` (n = `options->order`), with the boundary
/// states, natural or weighted conditions and via points of `options` (NULL: the defaults,
/// a rest-to-rest minimum-jerk movement). Writes a new handle to `*trajectory` (NULL on
/// failure). The core checks every value: a NaN or a duration <= 0 is
/// `REACHPLAN_INVALID_ARGUMENT` naming the argument; boundary conditions without a unique
/// optimum are `REACHPLAN_ILL_POSED`.
#[no_mangle]
pub unsafe extern "C" fn reachplan_minimum_effort(
    dims: usize,
    start: *const f64,
    end: *const f64,
    duration: f64,
    options: *const reachplan_minimum_effort_options,
    trajectory: *mut *mut reachplan_trajectory,
) -> reachplan_status {
    guarded(|| {
        let out = output("trajectory", trajectory)?;
        *out = std::ptr::null_mut();
        let (planned, details) = plan(dims, start, end, duration, options)?;
        reachplan_trajectory::publish(planned, details, out);
        Ok(())
    })
}

/// Plan as `reachplan_minimum_effort` into the existing handle `trajectory` (made by any
/// planning function), replacing its movement: the call of a control loop that re-plans every
/// cycle, without allocating. On failure the handle keeps its movement. The handle must not be
/// in use by another thread during the call.
#[no_mangle]
pub unsafe extern "C" fn reachplan_minimum_effort_into(
    dims: usize,
    start: *const f64,
    end: *const f64,
    duration: f64,
    options: *const reachplan_minimum_effort_options,
    trajectory: *mut reachplan_trajectory,
) -> reachplan_status {
    guarded(|| {
        let handle = output("trajectory", trajectory)?;
        let (planned, details) = plan(dims, start, end, duration, options)?;
        handle.replace(planned, details);
        Ok(())
    })
}

/// The movement of a `reachplan_minimum_effort` call and its details.
///
/// # Safety
/// As `reachplan_minimum_effort`.
#[inline(always)]
unsafe fn plan(
    dims: usize,
    start: *const f64,
    end: *const f64,
    duration: f64,
    options: *const reachplan_minimum_effort_options,
) -> Outcome<(Trajectory, Details)> {
    let options = optional(options).unwrap_or_else(|| reachplan_minimum_effort_options_default());
    let fixed = reachplan_condition::REACHPLAN_FIXED as i32;
    let rest_to_rest = options.initial_count == 0
        && options.final_count == 0
        && options.start_condition == fixed
        && options.end_condition == fixed
        && options.via.is_null()
        && options.via_times.is_null();
    if rest_to_rest {
        // The common call: positions as slices, no request to build (benchmarks/c_api).
        let (start, end) = (numbers("start", start, dims)?, numbers("end", end, dims)?);
        let plan = request::plan_rest_to_rest(start, end, duration, Order::Real(options.order), options.start_time)?;
        return Ok((plan.trajectory, Details::Plain));
    }
    let effort = EffortRequest {
        start: entry(&|| "start_condition".into(), options.start_condition, &|| position("start", start, dims), options.start_weight)?,
        end: entry(&|| "end_condition".into(), options.end_condition, &|| position("end", end, dims), options.end_weight)?,
        duration,
        order: Order::Real(options.order),
        initial: state("initial", options.initial_entries, options.initial_count, dims)?,
        final_: state("final", options.final_entries, options.final_count, dims)?,
        start_time: options.start_time,
    };
    if options.via.is_null() && options.via_times.is_null() {
        return Ok((request::plan_minimum_effort(&effort)?.trajectory, Details::Plain));
    }
    let via = if options.via.is_null() {
        None
    } else {
        let flat = numbers("via", options.via, product("via_count", options.via_count, dims)?)?;
        Some(flat.chunks(dims.max(1)).map(per_axis).collect())
    };
    let via_times = if options.via_times.is_null() { None } else { Some(numbers("via_times", options.via_times, options.via_count)?.to_vec()) };
    let plan = via_points::plan_via_points(&ViaRequest { effort, via, via_times })?;
    Ok((plan.trajectory, Details::Via(plan.via_times)))
}

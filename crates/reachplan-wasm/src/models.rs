//! The planning calls: each converts its encoded arguments (`convert`) to the core's request
//! and calls the core's one entry point of the model, as the Python binding does.

use crate::convert;
use crate::errors::Result;
use crate::trajectory::{Details, Plan};
use reachplan_core::bounded_effort::{self, BoundedEffortRequest};
use reachplan_core::minimum_effort::{self as core_effort, Movement};
use reachplan_core::request::{self, EffortRequest, State};
use reachplan_core::via_points::{self, ViaRequest};
use wasm_bindgen::prelude::*;

fn state(name: &str, stream: Option<Vec<f64>>) -> Result<State> {
    Ok(match stream {
        None => State::AtRest,
        Some(stream) => State::Entries(convert::entries(name, &stream)?),
    })
}

/// `minimumEffort` (and `minimumJerk`, order 3): positions and boundary states as entry
/// encodings, `initial`/`final` None at rest; `via` (values list) or `via_times` given
/// selects the via-point planner.
#[wasm_bindgen]
#[allow(clippy::too_many_arguments)]
pub fn minimum_effort(
    start: &[f64],
    end: &[f64],
    duration: f64,
    order: f64,
    initial: Option<Vec<f64>>,
    final_: Option<Vec<f64>>,
    start_time: f64,
    via: Option<Vec<f64>>,
    via_times: Option<Vec<f64>>,
) -> Result<Plan> {
    let effort = EffortRequest {
        start: convert::entry("start", start)?,
        end: convert::entry("end", end)?,
        duration,
        order: convert::order(order),
        initial: state("initial", initial)?,
        final_: state("final", final_)?,
        start_time,
    };
    if via.is_some() || via_times.is_some() {
        let via = via.map(|stream| convert::values_list("via", &stream)).transpose()?;
        let plan = via_points::plan_via_points(&ViaRequest { effort, via, via_times })?;
        return Ok(Plan::new(plan.trajectory, Details::Via { order: plan.order, via_times: plan.via_times }));
    }
    let plan = request::plan_minimum_effort(&effort)?;
    Ok(Plan::new(plan.trajectory, Details::Effort { order: plan.order }))
}

/// `betaProfile`: positions as values encodings.
#[wasm_bindgen]
pub fn beta_profile(start: &[f64], end: &[f64], duration: f64, a: f64, b: f64, start_time: f64) -> Result<Plan> {
    let (start, end) = (convert::values("start", start)?, convert::values("end", end)?);
    let (from, to, _) = request::positions(&start, &end)?;
    let movement = Movement { start: &from, end: &to, start_time, duration };
    Ok(Plan::new(core_effort::beta(movement, a, b)?, Details::Beta))
}

/// `minimumTime`: exactly one of `max_control` (values encoding) and `duration` (the core
/// checks).
#[wasm_bindgen]
pub fn minimum_time(start: &[f64], end: &[f64], order: f64, max_control: Option<Vec<f64>>, duration: Option<f64>, start_time: f64) -> Result<Plan> {
    let (start, end) = (convert::values("start", start)?, convert::values("end", end)?);
    let bound = max_control.map(|stream| convert::values("max_control", &stream)).transpose()?;
    let plan = request::plan_minimum_time(&start, &end, convert::order(order), bound.as_ref(), duration, start_time)?;
    Ok(Plan::new(plan.trajectory, Details::MinimumTime { order: plan.order }))
}

/// `boundedEffort`: `cost_order` None for n - 1, `max_control` None when not given.
#[wasm_bindgen]
#[allow(clippy::too_many_arguments)]
pub fn bounded_effort(
    start: &[f64],
    end: &[f64],
    duration: f64,
    order: f64,
    cost_order: Option<f64>,
    max_control: Option<Vec<f64>>,
    start_time: f64,
    intervals: f64,
) -> Result<Plan> {
    let (start, end) = (convert::values("start", start)?, convert::values("end", end)?);
    let cost_order = cost_order.map(|value| convert::count("cost_order", value)).transpose()?;
    let bounds = match max_control {
        Some(stream) => convert::values("max_control", &stream)?.values.to_vec(),
        None => Vec::new(),
    };
    let intervals = convert::count("intervals", intervals)?;
    let (from, to, _) = request::positions(&start, &end)?;
    let n = request::integer_order(convert::order(order), "bounded-effort")?;
    let request = BoundedEffortRequest { start: &from, end: &to, start_time, duration, order: n, cost_order, max_control: &bounds, intervals };
    let planned = bounded_effort::plan(&request)?;
    Ok(Plan::new(planned.trajectory, Details::BoundedEffort { order: n, arcs: planned.arcs }))
}

/// `targetJump`: positions as values encodings, `second_duration` None for `duration`.
#[wasm_bindgen]
#[allow(clippy::too_many_arguments)]
pub fn target_jump(
    start: &[f64],
    first_target: &[f64],
    second_target: &[f64],
    duration: f64,
    jump_time: f64,
    order: f64,
    delay: f64,
    second_duration: Option<f64>,
) -> Result<Plan> {
    let start = convert::values("start", start)?;
    let first = convert::values("first_target", first_target)?;
    let second = convert::values("second_target", second_target)?;
    let n = request::integer_order(convert::order(order), "target-jump")?;
    let (trajectory, _) = reachplan_core::superposition::target_jump(&start, &first, &second, duration, jump_time, n, delay, second_duration)?;
    Ok(Plan::new(trajectory, Details::TargetJump { order: n }))
}

//! Bounded-control minimum effort (paper Section IV, comment 3; Ben-Itzhak and Karniel).
//!
//! Minimise J = 1/2 int_0^T (d^m x / dt^m)^2 dt (m = cost_order < n = order) for the n-th order
//! integrator x^(n) = u with |u| <= U (max_control), rest to rest, for a given duration
//! T >= T_min (eq. 42). With m = n - 1 this is the generalised minimum-acceleration model of
//! comment 3 (n = 3: minimum acceleration with bounded jerk).
//!
//! What the conjecture of comment 3 amounts to:
//! - at T = T_min it is trivially true for every n: the time-optimal control of the normal
//!   linear system is unique, so the feasible set is a single point, the bang-bang control of
//!   the minimum-time model, whatever the criterion. This case is returned exactly (the
//!   minimum-time profile, [`AxisControl::MinimumTime`](crate::minimum_time::AxisControl::MinimumTime)), without a solver;
//! - for T > T_min it is false: the optimum has singular arcs on which u is strictly inside
//!   the bounds (n = 3, m = 2: jerk +U, then a constant -c, then +U).
//!
//! # Method (docs/bounded-effort.md)
//! Each axis is planned on its own, in normalised units (s = t / T, position 0 -> 1,
//! |u| <= Ubar / theta^n with theta = T_axis / T). Pontryagin's principle gives, for the
//! cost order m = n - 1, bang arcs u = +-U and singular arcs on which u = r(t), one
//! polynomial of degree n - 3 (`arcs`). The arc structure comes from the large-duration
//! limit (bang, singular, bang) or, where that fails, from the discretised QP (Clarabel,
//! `solve`) or a continuation in the duration; the junction conditions are then solved by Newton's method (`exact`) and
//! the result is accepted only when the optimality conditions hold (sufficient: the problem
//! is convex). The trajectory is the exact piecewise polynomial of the arcs ([`ArcProfile`]);
//! its cost is the closed-form integral over the arcs.
//!
//! Cost orders m < n - 1 are rejected: their singular arcs have order n - m >= 2, and for
//! even order the optimum chatters (Fuller's phenomenon: infinitely many switchings
//! accumulating at each junction), which no finite arc table represents.
//!
//! A solution whose end state misses (1, 0, ..., 0) by more than 1e-12 of its scale, or
//! whose structure cannot be identified, is an [`ErrorKind::IllConditioned`] error, never a
//! silent wrong answer.

mod arcs;
mod continuation;
mod exact;
mod profile;
mod discretisation;
mod solve;

pub use arcs::ArcKind;
pub use profile::ArcProfile;

use crate::error::{require_finite, require_positive, CoreError, ErrorKind, Result};
use crate::minimum_time::{minimum_duration, minimum_time_profile, normalized_control, switch_fractions};
use crate::numerics::WideFloat;
use crate::profile::NormalizedProfile;
use crate::trajectory::{Axis, Trajectory};
use exact::Unresolved;
use std::sync::Arc;

/// Largest order n (cost order n - 1). Durations whose arc structure none of the starting
/// points resolves (docs/bounded-effort.md lists them) are an [`ErrorKind::IllConditioned`]
/// error.
pub const MAX_ORDER: usize = 12;

/// Largest number of intervals of the structure-identification QP.
pub const MAX_INTERVALS: usize = 100_000;

/// |T / T_min - 1| below which T counts as the minimum time (the bang-bang answer).
pub const RELATIVE_GAP: f64 = 1e-12;

/// The end state is met to this fraction of its scale (docs/accuracy.md).
pub const END_STATE_TOLERANCE: f64 = 1e-12;

/// A bounded-effort planning problem, in physical units.
#[derive(Clone, Copy, Debug)]
pub struct BoundedEffortRequest<'a> {
    /// Position at the start, one value per axis.
    pub start: &'a [f64],
    /// Position at the end, as many axes as `start`.
    pub end: &'a [f64],
    /// Time of the start, s.
    pub start_time: f64,
    /// Movement time T, s; at least the minimum time of every axis.
    pub duration: f64,
    /// Order n of the integrator whose n-th derivative is bounded, 2..=[`MAX_ORDER`].
    pub order: usize,
    /// Order m of the minimised derivative; must be n - 1 (None means n - 1).
    pub cost_order: Option<usize>,
    /// Bound U on |x^(n)|, m/s^n: one value for every axis, or one per axis.
    pub max_control: &'a [f64],
    /// Intervals of the structure-identification QP (used only when the large-duration
    /// structure fails), 4n..=[`MAX_INTERVALS`].
    pub intervals: usize,
}

/// The arcs of one axis: boundaries t_0 = start_time < ... < t_K = end time (s) and the kind
/// of each arc.
#[derive(Clone, Debug, PartialEq)]
pub struct AxisArcs {
    /// The arc boundaries t_0 = start_time < ... < t_K = end time, s (K + 1 values).
    pub switch_times: Vec<f64>,
    /// The kind of each arc (K values): u = +U, u = -U, or singular.
    pub kinds: Vec<ArcKind>,
}

/// A planned bounded-effort movement.
#[derive(Clone, Debug)]
pub struct BoundedEffort {
    /// The trajectory: per axis the exact piecewise polynomial of the optimum (or the
    /// minimum-time profile at T = T_min); its cost 1/2 sum_d int (x_d^(m))^2 dt is the
    /// closed-form integral over the arcs.
    pub trajectory: Trajectory,
    /// The cost order m used (order - 1).
    pub cost_order: usize,
    /// The minimum time T_d of each axis (eq. 42; 0 for an axis that does not move), s.
    pub minimum_times: Vec<f64>,
    /// The arcs of each axis (an axis that does not move: one singular arc, u = 0).
    pub arcs: Vec<AxisArcs>,
}

/// Plan the bounded-control minimum-effort movement of `request` (see the module docs).
///
/// Errors: [`ErrorKind::InvalidArgument`] for an argument outside its documented range
/// (including a cost order other than n - 1), [`ErrorKind::TooLarge`] for more than
/// [`MAX_INTERVALS`] intervals, [`ErrorKind::Infeasible`] for a duration below the minimum
/// time (the message states T_min), [`ErrorKind::IllConditioned`] where the arc structure is
/// not identified or the end state misses its contract.
pub fn plan(request: &BoundedEffortRequest) -> Result<BoundedEffort> {
    let checked = check(request)?;
    let n = request.order;
    let m = checked.cost_order;
    let duration = request.duration;
    let dims = request.start.len();
    let bound = |d: usize| if checked.bounds.len() == 1 { checked.bounds[0] } else { checked.bounds[d] };
    let lengths: Vec<f64> = request.start.iter().zip(request.end).map(|(a, b)| b - a).collect();
    let minimum_times: Vec<f64> = (0..dims).map(|d| minimum_duration(n, lengths[d].abs(), bound(d))).collect();
    let t_min = minimum_times.iter().copied().fold(0.0, f64::max);
    #[allow(clippy::neg_cmp_op_on_partial_ord)] // an infinite T_min must fail too
    if !(duration >= t_min * (1.0 - RELATIVE_GAP)) {
        return Err(CoreError::new(
            ErrorKind::Infeasible,
            "duration",
            format!("at least the minimum time T_min = {t_min} s (eq. 42) for order {n} and max_control {:?}", checked.bounds),
            duration,
        ));
    }
    let normalized_bound = normalized_control(n);
    let fractions = switch_fractions(n)?;
    let mut profiles: Vec<Arc<dyn NormalizedProfile>> = Vec::with_capacity(dims);
    let mut axes = Vec::with_capacity(dims);
    let mut arcs = Vec::with_capacity(dims);
    let mut cost = WideFloat::from_f64(0.0);
    let to_time = |s: f64| request.start_time + duration * s;
    for d in 0..dims {
        let length = lengths[d];
        let theta = minimum_times[d] / duration;
        let (profile, integral, axis_arcs): (Arc<dyn NormalizedProfile>, f64, AxisArcs) = if length == 0.0 {
            let still = Candidate::still(n);
            let profile = ArcProfile::new(n, 1.0, &still);
            let kinds = profile.kinds.clone();
            (Arc::new(profile), 0.0, AxisArcs { switch_times: vec![to_time(0.0), to_time(1.0)], kinds })
        } else if theta >= 1.0 - RELATIVE_GAP {
            let profile = minimum_time_profile(n)?;
            let integral = profile.integral_of_squared_derivative(m);
            let mut times = vec![to_time(0.0)];
            times.extend(fractions.iter().map(|f| to_time(*f)));
            times.push(to_time(1.0));
            let kinds = (0..n).map(|i| if i % 2 == 0 { ArcKind::Upper } else { ArcKind::Lower }).collect();
            (profile, integral, AxisArcs { switch_times: times, kinds })
        } else {
            let axis_bound = normalized_bound / theta.powi(n as i32);
            let special: Vec<f64> = fractions.iter().map(|tau| (1.0 - theta) / 2.0 + theta * tau).collect();
            let solution = exact::solve(n, 1.0 / theta, request.intervals, &special)
                .map_err(|failure| unresolved(failure, n, duration, t_min))?;
            let (simulated, end_rows, _, _) = arcs::simulate_with(n, axis_bound, &solution, true);
            let (scales, _, _) = arcs::scales(n, &simulated);
            let miss = end_rows.iter().zip(&scales).fold(0.0f64, |a, (r, s)| a.max((r / s).abs()));
            if !(miss <= END_STATE_TOLERANCE) {
                return Err(CoreError::ill_conditioned(
                    "duration",
                    "such that the exact solution meets the end state to 1e-12 of its scale",
                    duration,
                )
                .with_detail(format!("the end state is missed by {miss:.1e} of its scale (order {n})")));
            }
            let integral = 2.0 * arcs::half_squared_integral(m, &simulated);
            let profile = ArcProfile::new(n, axis_bound, &solution);
            let times = profile.nodes.iter().map(|s| to_time(*s)).collect();
            let kinds = profile.kinds.clone();
            (Arc::new(profile), integral, AxisArcs { switch_times: times, kinds })
        };
        let wide_length = WideFloat::from_f64(length);
        cost = cost.add(WideFloat::from_f64(0.5).mul(wide_length).mul(wide_length).mul(WideFloat::from_f64(integral)));
        profiles.push(profile);
        axes.push(Axis { profile: d, offset: request.start[d], scale: length });
        arcs.push(axis_arcs);
    }
    let cost = cost.mul(WideFloat::from_f64(duration).powi(1 - 2 * m as i64));
    let trajectory = Trajectory::new(request.start_time, duration, profiles, axes, cost)?;
    Ok(BoundedEffort { trajectory, cost_order: m, minimum_times, arcs })
}

use arcs::Candidate;

/// The canonical forms of the checked arguments.
struct Checked {
    cost_order: usize,
    bounds: Vec<f64>,
}

/// Every check of [`plan`], in the order of the signature.
fn check(request: &BoundedEffortRequest) -> Result<Checked> {
    let (start, end) = (request.start, request.end);
    if start.is_empty() {
        return Err(CoreError::invalid("start", "a position with at least one axis", "an empty vector"));
    }
    if end.len() != start.len() {
        return Err(CoreError::invalid(
            "end",
            format!("a position with as many axes as start ({})", start.len()),
            format!("{} axes", end.len()),
        ));
    }
    for (name, values) in [("start", start), ("end", end)] {
        for (d, v) in values.iter().enumerate() {
            if !v.is_finite() {
                let value = if values.len() == 1 { v.to_string() } else { format!("{v} on axis {d}") };
                return Err(CoreError::invalid(name, "finite", value));
            }
        }
    }
    for (d, (a, b)) in start.iter().zip(end).enumerate() {
        if !(b - a).is_finite() {
            return Err(CoreError::invalid("end", "at a finite distance from start", format!("{b} on axis {d}")));
        }
    }
    require_finite("start_time", request.start_time)?;
    require_positive("duration", request.duration)?;
    let n = request.order;
    if n < 2 {
        return Err(CoreError::invalid(
            "order",
            format!("an integer from 2 to {MAX_ORDER} for bounded_effort"),
            n,
        ));
    }
    if n > MAX_ORDER {
        return Err(CoreError::invalid("order", format!("an integer from 2 to {MAX_ORDER} for bounded_effort"), n));
    }
    let cost_order = request.cost_order.unwrap_or(n - 1);
    if cost_order != n - 1 {
        return Err(CoreError::invalid("cost_order", format!("order - 1 = {} (or None)", n - 1), cost_order).with_detail(
            "lower cost orders have singular arcs of order n - m >= 2, whose optimum chatters at the junctions \
             (Fuller's phenomenon) for even n - m; only m = n - 1 (comment 3) is solved exactly",
        ));
    }
    let bounds = request.max_control;
    if bounds.is_empty() {
        return Err(CoreError::invalid(
            "max_control",
            format!("a positive bound, or one per axis ({})", start.len()),
            "no bound",
        ));
    }
    if bounds.len() != 1 && bounds.len() != start.len() {
        return Err(CoreError::invalid(
            "max_control",
            format!("a scalar or one bound per axis ({})", start.len()),
            format!("{} values", bounds.len()),
        ));
    }
    for b in bounds {
        require_positive("max_control", *b)?;
    }
    let fewest = 4 * n;
    if request.intervals < fewest {
        return Err(CoreError::invalid(
            "intervals",
            format!("an integer from {fewest} (4 order) to {MAX_INTERVALS}"),
            request.intervals,
        ));
    }
    if request.intervals > MAX_INTERVALS {
        return Err(CoreError::new(
            ErrorKind::TooLarge,
            "intervals",
            format!("an integer from {fewest} (4 order) to {MAX_INTERVALS}"),
            request.intervals,
        ));
    }
    Ok(Checked { cost_order, bounds: bounds.to_vec() })
}

/// The error of an axis whose exact solution was not found.
fn unresolved(failure: Unresolved, order: usize, duration: f64, t_min: f64) -> CoreError {
    let error = CoreError::ill_conditioned(
        "duration",
        format!("a duration whose arc structure is identified (order {order}, T_min = {t_min} s)"),
        duration,
    );
    match failure {
        Unresolved::Structure(v) => error.with_detail(format!(
            "no arc structure met the optimality conditions (smallest violation {v:.1e}) from the \
             large-duration structure, the discretised QP or the continuation in the duration; try more \
             intervals, another duration, or duration = T_min"
        )),
        Unresolved::Identification(message) => {
            error.with_detail(format!("the structure-identification QP failed ({message}); try more intervals"))
        }
    }
}

#[cfg(test)]
mod tests;

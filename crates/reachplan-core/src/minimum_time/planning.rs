//! Planning minimum-time movements (rest to rest, synchronised axes) and trajectories of
//! given piecewise-constant controls.

use super::model::{
    cached_profile, minimum_duration, minimum_time_profile, require_minimum_time_order, smallest_bound,
    switch_fractions,
};
use super::piecewise::PiecewiseControl;
use crate::error::{require_finite, require_positive, CoreError, Result};
use crate::numerics::WideFloat;
use crate::profile::NormalizedProfile;
use crate::trajectory::{Axis, Trajectory};
use std::sync::Arc;

/// The 1-D rest-to-rest minimum-time movement with the bound `max_control` (the one-axis case
/// of [`plan`], same checks). The trajectory refers to the cached profile of its order.
pub fn plan_scalar(start: f64, end: f64, start_time: f64, order: usize, max_control: f64) -> Result<Trajectory> {
    require_finite("start", start)?;
    require_finite("end", end)?;
    require_finite("start_time", start_time)?;
    require_positive("max_control", max_control)?;
    let distance = (end - start).abs();
    if !distance.is_finite() {
        return Err(CoreError::invalid("end", "at a finite distance from start", "an overflowing distance"));
    }
    if distance == 0.0 {
        return Err(CoreError::invalid(
            "end",
            "different from start (a zero-length movement has no minimum-time trajectory: it takes no time)",
            format!("{end} == start"),
        ));
    }
    let profile: &'static PiecewiseControl = cached_profile(order)?;
    let duration = minimum_duration(order, distance, max_control);
    if !(duration.is_finite() && duration > 0.0) {
        return Err(CoreError::invalid(
            "max_control",
            "such that the minimal duration is a positive finite float",
            format!("{max_control} (duration {duration})"),
        ));
    }
    Trajectory::one_axis(start, end, start_time, duration, profile, duration)
        .map_err(|e| minimal_duration_context(e, duration))
}

/// A trajectory error about the duration, when the duration is the minimal one that the
/// bounds imply: say so.
fn minimal_duration_context(error: CoreError, duration: f64) -> CoreError {
    if error.argument != "duration" {
        return error;
    }
    let detail = error.detail.clone().unwrap_or_default();
    error.with_detail(format!("{detail} (the minimal duration {duration:?} s that max_control implies)"))
}

/// What limits the movement: a bound on |x^(n)| per axis (one value for every axis, or one
/// per axis), or the duration (then the smallest bound achieving it is computed).
#[derive(Clone, Copy, Debug)]
pub enum Limit<'a> {
    /// The bound U on |x^(n)|, units/s^n: one value for every axis, or one per axis.
    MaxControl(&'a [f64]),
    /// The movement time T, s.
    Duration(f64),
}

/// A planned minimum-time movement and its bang-bang data.
#[derive(Clone, Debug)]
pub struct MinimumTime {
    /// The trajectory; its cost is NaN (a minimum-time plan minimises the duration).
    pub trajectory: Trajectory,
    /// Normalised switching fractions tau_0 = 0 .. tau_n = 1.
    pub switch_fractions: Vec<f64>,
    /// The bound on |x^(n)| of each axis: the given one, or the smallest one achieving the
    /// given duration.
    pub max_control: Vec<f64>,
    /// |x^(n)| of each axis on every interval (equal to max_control on the limiting axis).
    pub control_magnitude: Vec<f64>,
}

/// Plan the rest-to-rest minimum-time movement of order n from `start` to `end`: a straight
/// line on which every axis follows the same normalised profile, synchronised to the slowest
/// axis (T = max_d T_d with T_d from eq. 42 for |end_d - start_d| and the axis's bound).
/// A zero-length movement (start == end) is an error.
pub fn plan(start: &[f64], end: &[f64], start_time: f64, order: usize, limit: Limit) -> Result<MinimumTime> {
    if start.is_empty() {
        return Err(CoreError::invalid("start", "a position with at least one axis", "an empty vector"));
    }
    if start.len() != end.len() {
        return Err(CoreError::invalid(
            "end",
            &format!("a position with as many axes as start ({})", start.len()),
            format!("{} axes", end.len()),
        ));
    }
    for (name, values) in [("start", start), ("end", end)] {
        for v in values {
            require_finite(name, *v)?;
        }
    }
    require_finite("start_time", start_time)?;
    let n = require_minimum_time_order(order)?;
    let dims = start.len();
    let distances: Vec<f64> = start.iter().zip(end).map(|(a, b)| (b - a).abs()).collect();
    if distances.iter().all(|d| *d == 0.0) {
        return Err(CoreError::invalid(
            "end",
            "different from start (a zero-length movement has no minimum-time trajectory: it takes no time)",
            format!("{end:?} == start"),
        ));
    }
    for d in &distances {
        if !d.is_finite() {
            return Err(CoreError::invalid("end", "at a finite distance from start", "an overflowing distance"));
        }
    }
    let (duration, max_control) = match limit {
        Limit::MaxControl(bounds) => {
            if bounds.len() != 1 && bounds.len() != dims {
                return Err(CoreError::invalid(
                    "max_control",
                    &format!("a scalar or one bound per axis ({dims})"),
                    format!("{} values", bounds.len()),
                ));
            }
            for b in bounds {
                require_positive("max_control", *b)?;
            }
            let bound = |d: usize| if bounds.len() == 1 { bounds[0] } else { bounds[d] };
            let duration = (0..dims)
                .map(|d| minimum_duration(n, distances[d], bound(d)))
                .fold(0.0, f64::max);
            (duration, (0..dims).map(bound).collect::<Vec<f64>>())
        }
        Limit::Duration(duration) => {
            require_positive("duration", duration)?;
            let bounds: Vec<f64> = distances.iter().map(|l| smallest_bound(n, *l, duration)).collect();
            for b in &bounds {
                if !b.is_finite() {
                    return Err(CoreError::invalid(
                        "duration",
                        "long enough for a finite bound on the control",
                        duration,
                    ));
                }
            }
            (duration, bounds)
        }
    };
    if !(duration.is_finite() && duration > 0.0) {
        return Err(CoreError::invalid(
            "max_control",
            "such that the minimal duration is a positive finite float",
            format!("{max_control:?} (duration {duration})"),
        ));
    }
    let control_magnitude: Vec<f64> = match limit {
        Limit::Duration(_) => max_control.clone(),
        // The limiting axis meets its bound exactly; the others stay below theirs.
        Limit::MaxControl(_) => (0..dims)
            .map(|d| {
                if minimum_duration(n, distances[d], max_control[d]) == duration {
                    max_control[d]
                } else {
                    smallest_bound(n, distances[d], duration).min(max_control[d])
                }
            })
            .collect(),
    };
    let profile: Arc<dyn NormalizedProfile> = minimum_time_profile(n)?;
    let axes = start.iter().zip(end).map(|(a, b)| Axis { profile: 0, offset: *a, scale: b - a }).collect();
    let trajectory = Trajectory::new(start_time, duration, vec![profile], axes, duration).map_err(|e| match limit {
        Limit::MaxControl(_) => minimal_duration_context(e, duration),
        Limit::Duration(_) => e,
    })?;
    Ok(MinimumTime { trajectory, switch_fractions: switch_fractions(n)?, max_control, control_magnitude })
}

/// The control of one axis of [`piecewise_control_trajectory`].
#[derive(Clone, Debug)]
pub enum AxisControl {
    /// Normalised piecewise-constant control `controls` on normalised `breakpoints` (0..1).
    Piecewise {
        /// Normalised breakpoints 0 = s_0 < ... < s_K = 1 (K + 1 values).
        breakpoints: Vec<f64>,
        /// The normalised control on each of the K intervals.
        controls: Vec<f64>,
    },
    /// The normalised minimum-time profile of the trajectory's order (the bang-bang control
    /// with the exact switchings; used when the duration equals the minimum time).
    MinimumTime,
}

/// A trajectory whose axis d follows `controls[d]` from `start[d]` to `end[d]`. `cost` is
/// 1/2 sum_d int (x_d^(m))^2 dt, computed exactly, with m = cost_order.
pub fn piecewise_control_trajectory(
    start: &[f64],
    end: &[f64],
    start_time: f64,
    duration: f64,
    order: usize,
    controls: &[AxisControl],
    cost_order: usize,
) -> Result<Trajectory> {
    require_finite("start_time", start_time)?;
    require_positive("duration", duration)?;
    if start.is_empty() {
        return Err(CoreError::invalid("start", "a position with at least one axis", "an empty vector"));
    }
    if start.len() != end.len() {
        return Err(CoreError::invalid(
            "end",
            format!("a position with as many axes as start ({})", start.len()),
            format!("{} axes", end.len()),
        ));
    }
    if controls.len() != start.len() {
        return Err(CoreError::invalid(
            "controls",
            format!("one control sequence per axis ({})", start.len()),
            format!("{} sequences", controls.len()),
        ));
    }
    for (a, b) in start.iter().zip(end) {
        require_finite("start", *a)?;
        require_finite("end", *b)?;
        if !(b - a).is_finite() {
            return Err(CoreError::invalid("end", "at a finite distance from start", "an overflowing distance"));
        }
    }
    if cost_order > order {
        return Err(CoreError::invalid("cost_order", &format!("at most order ({order})"), cost_order));
    }
    let mut profiles: Vec<Arc<dyn NormalizedProfile>> = Vec::with_capacity(start.len());
    let mut axes = Vec::with_capacity(start.len());
    let mut cost = WideFloat::from_f64(0.0);
    for (d, control) in controls.iter().enumerate() {
        let profile = match control {
            AxisControl::Piecewise { breakpoints, controls } => {
                PiecewiseControl::from_controls(order, breakpoints, controls)?
            }
            AxisControl::MinimumTime => PiecewiseControl::clone(minimum_time_profile(order)?.as_ref()),
        };
        let length = end[d] - start[d];
        let integral = profile.integral_of_squared_derivative(cost_order);
        let integral = if integral.is_finite() { integral } else { f64::INFINITY };
        let wide_length = WideFloat::from_f64(length);
        cost = cost.add(WideFloat::from_f64(0.5).mul(wide_length).mul(wide_length).mul(WideFloat::from_f64(integral)));
        profiles.push(Arc::new(profile));
        axes.push(Axis { profile: d, offset: start[d], scale: length });
    }
    let cost = cost.mul(WideFloat::from_f64(duration).powi(1 - 2 * cost_order as i64));
    Trajectory::new(start_time, duration, profiles, axes, cost)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ErrorKind;
    use super::super::MAX_ORDER;

    #[test]
    fn plan_rejects_bad_input() {
        let ok = plan(&[0.0], &[1.0], 0.0, 3, Limit::MaxControl(&[2.0])).unwrap();
        assert!((ok.trajectory.duration() - (32.0f64 / 2.0).cbrt()).abs() < 1e-15);
        assert!(plan(&[0.0], &[0.0], 0.0, 3, Limit::MaxControl(&[2.0])).is_err());
        assert!(plan(&[0.0], &[1.0], 0.0, 0, Limit::MaxControl(&[2.0])).is_err());
        let e = plan(&[0.0], &[1.0], 0.0, MAX_ORDER + 1, Limit::MaxControl(&[2.0])).unwrap_err();
        assert_eq!(e.kind, ErrorKind::IllConditioned);
        assert!(plan(&[0.0], &[1.0], 0.0, 3, Limit::MaxControl(&[-2.0])).is_err());
        assert!(plan(&[0.0], &[1.0], 0.0, 3, Limit::Duration(f64::NAN)).is_err());
        assert!(plan(&[0.0, 0.0], &[1.0, 1.0], 0.0, 3, Limit::MaxControl(&[1.0, 2.0, 3.0])).is_err());
    }
}

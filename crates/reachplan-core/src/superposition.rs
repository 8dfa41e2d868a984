//! Superposition of movements and the double-step target jump (Flash and Henis 1991).
//!
//! [`superpose`]: the movement whose displacement is the sum of the given movements'
//! displacements, starting at the first one's start: `x(t) = x_1(t_1) + sum_k (x_k(t) -
//! x_k(t_k))` with `t_k` the start time of part k. Each part holds its boundary state outside
//! its own interval (docs/notation.md), so the sum is defined at every time; the result spans
//! the earliest start to the latest end. A submovement model of a corrective movement is such
//! a sum of a primary movement and later, overlapping submovements.
//!
//! [`target_jump`]: the double-step model of Flash and Henis (1991, J. Cogn. Neurosci. 3(3),
//! 220-230): the minimum-jerk (order n) movement to the first target continues unmodified;
//! at `jump_time + delay` a second minimum-effort movement from the first target to the
//! second, of duration `second_duration`, is added. The end state is the second target at rest.

use crate::error::{require_finite, require_positive, CoreError, Result};
use crate::minimum_effort::{self, Movement};
use crate::profile::NormalizedProfile;
use crate::request::{self, Values};
use crate::trajectory::{Axis, TimeMap, Trajectory};
use std::sync::Arc;

/// Samples per block of the evaluation.
const BLOCK: usize = 512;

/// One axis of a superposition: the 1-D parts and their start positions, over the union's
/// interval `[start, start + duration]`.
#[derive(Clone, Debug)]
struct SuperposedAxis {
    parts: Vec<Trajectory>,
    starts: Vec<f64>,
    start: f64,
    end: f64,
    duration: f64,
}

impl SuperposedAxis {
    /// The physical times of the kernel's inputs: the trajectory's own map passes physical
    /// times; the identity map on normalised time passes s.
    fn physical(&self, t: f64, map: &TimeMap) -> f64 {
        if map.start == self.start && map.end == self.end {
            t
        } else {
            self.start + map.normalize(t) * self.duration
        }
    }

    /// Sum of the parts' nu-th derivatives (displacements for nu = 0), times T^nu (the
    /// derivative with respect to normalised time).
    fn sum_into(&self, t: &[f64], nu: usize, out: &mut [f64]) {
        let mut part = [0.0; BLOCK];
        let factor = self.duration.powi(nu as i32);
        for v in out.iter_mut() {
            *v = 0.0;
        }
        for (trajectory, start) in self.parts.iter().zip(&self.starts) {
            let values = &mut part[..t.len()];
            if trajectory.evaluate(t, nu, values).is_err() {
                values.fill(f64::NAN);
            }
            for (o, v) in out.iter_mut().zip(values.iter()) {
                *o += if nu == 0 { v - start } else { *v };
            }
        }
        for o in out.iter_mut() {
            *o *= factor;
        }
    }
}

impl NormalizedProfile for SuperposedAxis {
    fn evaluate(&self, s: f64, nu: usize) -> f64 {
        let mut out = [0.0];
        self.sum_into(&[self.start + s * self.duration], nu, &mut out);
        out[0]
    }

    fn derivative_bound(&self, nu: usize) -> Option<f64> {
        let mut total = 0.0;
        for part in &self.parts {
            let axis = part.axes()[0];
            let bound = part.profiles()[0].derivative_bound(nu)?;
            total += axis.scale.abs() * bound * (self.duration / part.duration()).powi(nu as i32);
        }
        Some(total)
    }

    fn max_derivative(&self) -> Option<usize> {
        self.parts.iter().filter_map(|p| p.profiles()[0].max_derivative()).min()
    }

    fn evaluate_mapped(&self, t: &[f64], nu: usize, map: &TimeMap, out: &mut [f64]) {
        let mut times = [0.0; BLOCK];
        let mut values = [0.0; BLOCK];
        for (tb, ob) in t.chunks(BLOCK).zip(out.chunks_mut(BLOCK)) {
            let count = tb.len();
            for (x, y) in times.iter_mut().zip(tb) {
                *x = self.physical(*y, map);
            }
            self.sum_into(&times[..count], nu, &mut values[..count]);
            for ((o, x), v) in ob.iter_mut().zip(tb).zip(&values[..count]) {
                *o = map.output(*x, *v);
            }
        }
    }
}

/// The superposition of `parts` (at least one, all of the same number of axes).
pub fn superpose(parts: &[Trajectory]) -> Result<Trajectory> {
    let Some(first) = parts.first() else {
        return Err(CoreError::invalid("trajectories", "at least one trajectory", "none"));
    };
    let dims = first.dims();
    for (k, part) in parts.iter().enumerate() {
        if part.dims() != dims {
            return Err(CoreError::invalid(
                &format!("trajectories[{k}]"),
                format!("a trajectory with as many axes as trajectories[0] ({dims})"),
                format!("{} axes", part.dims()),
            ));
        }
    }
    let start = parts.iter().map(|p| p.start_time()).fold(f64::INFINITY, f64::min);
    let end = parts.iter().map(|p| p.end_time()).fold(f64::NEG_INFINITY, f64::max);
    let duration = end - start;
    let mut profiles: Vec<Arc<dyn NormalizedProfile>> = Vec::with_capacity(dims);
    let mut axes = Vec::with_capacity(dims);
    let mut origin = vec![0.0; dims];
    first.evaluate_at(first.start_time(), 0, &mut origin)?;
    for (d, offset) in origin.iter().enumerate() {
        let mut views = Vec::with_capacity(parts.len());
        let mut starts = Vec::with_capacity(parts.len());
        for part in parts {
            let view = part.axis_trajectory(d)?;
            let mut at = [0.0];
            view.evaluate_at(view.start_time(), 0, &mut at)?;
            views.push(view);
            starts.push(at[0]);
        }
        profiles.push(Arc::new(SuperposedAxis { parts: views, starts, start, end: start + duration, duration }));
        axes.push(Axis { profile: d, offset: *offset, scale: 1.0 });
    }
    Trajectory::new(start, duration, profiles, axes, f64::NAN)
}

/// `target_jump(start, first_target, second_target, duration, jump_time, order, delay,
/// second_duration)`: the double-step model; returns the trajectory and whether its positions
/// were numbers (a 1-D movement).
#[allow(clippy::too_many_arguments)]
pub fn target_jump(
    start: &Values,
    first_target: &Values,
    second_target: &Values,
    duration: f64,
    jump_time: f64,
    order: usize,
    delay: f64,
    second_duration: Option<f64>,
) -> Result<(Trajectory, bool)> {
    require_positive("duration", duration)?;
    require_finite("jump_time", jump_time)?;
    if !(0.0..=duration).contains(&jump_time) {
        return Err(CoreError::invalid("jump_time", format!("within the first movement [0, duration] = [0, {duration:?}] s"), crate::error::show(jump_time)));
    }
    require_finite("delay", delay)?;
    if delay < 0.0 {
        return Err(CoreError::invalid("delay", ">= 0 s", crate::error::show(delay)));
    }
    let second_duration = match second_duration {
        Some(value) => require_positive("second_duration", value)?,
        None => duration,
    };
    let (from, to, scalar) = request::positions(start, first_target).map_err(|e| rename(e, "end", "first_target"))?;
    second_target.check_finite("second_target")?;
    let second = request::per_axis("second_target", second_target, from.len())?;
    let scalar = scalar && second_target.broadcast;
    let primary = minimum_effort::rest_to_rest(Movement { start: &from, end: &to, start_time: 0.0, duration }, order)?;
    let correction = minimum_effort::rest_to_rest(
        Movement { start: &to, end: &second, start_time: jump_time + delay, duration: second_duration },
        order,
    )
    .map_err(|e| if e.argument == "duration" { rename(e, "duration", "second_duration") } else { e })?;
    Ok((superpose(&[primary, correction])?, scalar))
}

fn rename(error: CoreError, from: &str, to: &str) -> CoreError {
    if error.argument == from {
        CoreError { argument: to.to_string(), ..error }
    } else {
        error
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(traj: &Trajectory, t: f64, nu: usize) -> Vec<f64> {
        let mut out = vec![0.0; traj.dims()];
        traj.evaluate_at(t, nu, &mut out).unwrap();
        out
    }

    #[test]
    fn superposition_is_the_sum_of_displacements() {
        let a = minimum_effort::rest_to_rest(Movement { start: &[1.0, 2.0], end: &[2.0, 2.5], start_time: 0.0, duration: 1.0 }, 3).unwrap();
        let b = minimum_effort::rest_to_rest(Movement { start: &[5.0, 5.0], end: &[4.0, 6.0], start_time: 0.4, duration: 0.8 }, 4).unwrap();
        let sum = superpose(&[a.clone(), b.clone()]).unwrap();
        assert_eq!((sum.start_time(), sum.end_time()), (0.0, 1.2000000000000002));
        for i in 0..=60 {
            let t = -0.1 + 1.4 * i as f64 / 60.0;
            for nu in 0..4 {
                let (x, y, z) = (at(&sum, t, nu), at(&a, t, nu), at(&b, t, nu));
                for d in 0..2 {
                    let expected = if nu == 0 { 1.0 + [0.0, 1.0][d] + (y[d] - [1.0, 2.0][d]) + (z[d] - 5.0) } else { y[d] + z[d] };
                    assert!((x[d] - expected).abs() <= 1e-12 * (1.0 + expected.abs()), "t={t} nu={nu} d={d}: {} vs {expected}", x[d]);
                }
            }
        }
        let mut out = vec![0.0; 2];
        sum.evaluate_at(f64::NAN, 0, &mut out).unwrap();
        assert!(out.iter().all(|v| v.is_nan()));
        let one = minimum_effort::rest_to_rest(Movement { start: &[0.0], end: &[1.0], start_time: 0.0, duration: 1.0 }, 3).unwrap();
        assert_eq!(superpose(&[a, one]).unwrap_err().argument, "trajectories[1]");
    }

    #[test]
    fn target_jump_ends_at_the_second_target_at_rest() {
        let (traj, scalar) =
            target_jump(&Values::scalar(0.0), &Values::scalar(0.2), &Values::scalar(-0.1), 0.5, 0.1, 3, 0.1, None).unwrap();
        assert!(scalar);
        assert!((at(&traj, traj.end_time(), 0)[0] + 0.1).abs() < 1e-15);
        assert_eq!(at(&traj, traj.end_time(), 1)[0], 0.0);
        assert!((traj.end_time() - 0.7).abs() < 1e-15);
        let e = target_jump(&Values::scalar(0.0), &Values::scalar(0.2), &Values::scalar(-0.1), 0.5, 0.6, 3, 0.0, None).unwrap_err();
        assert_eq!(e.argument, "jump_time");
    }
}

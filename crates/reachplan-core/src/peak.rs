//! The peak speed of a trajectory: where |v| is largest over the movement.

use crate::error::Result;
use crate::trajectory::Trajectory;

/// Samples of the coarse search over the movement.
const GRID: usize = 4097;

fn speed(trajectory: &Trajectory, t: f64, velocity: &mut [f64]) -> Result<f64> {
    trajectory.evaluate_at(t, 1, velocity)?;
    Ok(velocity.iter().map(|v| v * v).sum::<f64>().sqrt())
}

/// d|v|^2/dt / 2 = v . a, with an infinite value (next to a singular end) kept as its sign.
fn slope(trajectory: &Trajectory, t: f64, velocity: &mut [f64], acceleration: &mut [f64]) -> Result<f64> {
    trajectory.evaluate_at(t, 1, velocity)?;
    trajectory.evaluate_at(t, 2, acceleration)?;
    let value: f64 = velocity.iter().zip(acceleration.iter()).map(|(v, a)| v * a).sum();
    Ok(if value.is_infinite() { value.signum() * f64::MAX } else { value })
}

/// (time, speed) of the largest speed: the maximum over a grid of 4097 times, refined to the
/// root of `v . a` bracketed next to it by bisection down to adjacent floats (exact to
/// rounding; a maximum located from speed values alone is only good to sqrt(eps)). The ends
/// are sampled just inside (a Beta shape just above 1 is singular exactly at an end).
pub fn peak_speed(trajectory: &Trajectory) -> Result<(f64, f64)> {
    let dims = trajectory.dims();
    let (mut velocity, mut acceleration) = (vec![0.0; dims], vec![0.0; dims]);
    let (start, duration, end) = (trajectory.start_time(), trajectory.duration(), trajectory.end_time());
    let inward = |i: usize| -> f64 {
        let t = start + duration * (i as f64 / (GRID - 1) as f64);
        if i == 0 {
            start + (start.abs() * f64::EPSILON).max(duration * 2f64.powi(-64))
        } else if i == GRID - 1 {
            let below = f64::from_bits(end.to_bits() - if end > 0.0 { 1 } else { 0 });
            if end > 0.0 { below } else { end - end.abs() * f64::EPSILON }
        } else {
            t
        }
    };
    let (mut best_index, mut best_speed) = (0usize, f64::NEG_INFINITY);
    for i in 0..GRID {
        let s = speed(trajectory, inward(i), &mut velocity)?;
        if s > best_speed {
            best_index = i;
            best_speed = s;
        }
    }
    let mut best_time = inward(best_index);
    for (lo, hi) in [(best_index.wrapping_sub(1), best_index), (best_index, best_index + 1)] {
        if lo >= GRID || hi >= GRID {
            continue;
        }
        let (mut a, mut b) = (inward(lo), inward(hi));
        if !(slope(trajectory, a, &mut velocity, &mut acceleration)? > 0.0 && slope(trajectory, b, &mut velocity, &mut acceleration)? < 0.0) {
            continue;
        }
        for _ in 0..200 {
            let middle = 0.5 * (a + b);
            if middle <= a || middle >= b {
                break;
            }
            if slope(trajectory, middle, &mut velocity, &mut acceleration)? > 0.0 {
                a = middle;
            } else {
                b = middle;
            }
        }
        for candidate in [a, b] {
            let s = speed(trajectory, candidate, &mut velocity)?;
            if s >= best_speed {
                best_time = candidate;
                best_speed = s;
            }
        }
        break;
    }
    Ok((best_time, best_speed))
}

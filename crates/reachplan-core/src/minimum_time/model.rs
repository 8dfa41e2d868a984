//! The minimum-time model of paper Section IV: switching fractions (eq. 38, 43), the minimal
//! duration (eq. 42), the smallest bound for a given duration, and the normalised bang-bang
//! profile of each order (built once, in double-double).

use super::piecewise::PiecewiseControl;
use super::MAX_ORDER;
use crate::error::{CoreError, Result};
use crate::numerics::{dd, dd_divide, dd_powi, factorial_dd, TwoFloat};
use std::sync::{Arc, OnceLock};

/// cos(pi i / n) for 0 < i < n in double-double: the float64 cosine refined by Newton's
/// method on U_(n-1)(c) = sin(n theta) / sin(theta), whose simple roots are cos(pi i / n).
fn chebyshev_node(n: usize, i: usize) -> TwoFloat {
    if 2 * i == n {
        return dd(0.0);
    }
    let mut c = dd((std::f64::consts::PI * i as f64 / n as f64).cos());
    for _ in 0..3 {
        // U_0 = 1, U_1 = 2c, U_(k+1) = 2c U_k - U_(k-1); U'_(k+1) = 2 U_k + 2c U'_k - U'_(k-1).
        let two_c = c * 2.0;
        let (mut u_prev, mut u) = (dd(1.0), two_c);
        let (mut d_prev, mut d) = (dd(0.0), dd(2.0));
        for _ in 1..(n - 1) {
            let u_next = two_c * u - u_prev;
            let d_next = u * 2.0 + two_c * d - d_prev;
            u_prev = u;
            u = u_next;
            d_prev = d;
            d = d_next;
        }
        if n == 2 {
            // U_1 = 2c: the root is 0 (handled above); unreachable for 0 < i < 2.
            break;
        }
        let step = dd_divide(u, d);
        c -= step;
        if step.hi().abs() <= 1e-33 {
            break;
        }
    }
    c
}

/// The switching fractions tau_0 = 0, ..., tau_n = 1 in double-double, with
/// tau_(n-i) = 1 - tau_i exactly (to double-double rounding).
pub(super) fn switch_fractions_dd(n: usize) -> Vec<TwoFloat> {
    let mut tau = vec![dd(0.0); n + 1];
    tau[n] = dd(1.0);
    for i in 1..n {
        if 2 * i <= n {
            // (1 - cos(pi i / n)) / 2 = sin^2(pi i / 2n).
            tau[i] = (dd(1.0) - chebyshev_node(n, i)) * 0.5;
        }
    }
    for i in 1..n {
        if 2 * i > n {
            tau[i] = dd(1.0) - tau[n - i];
        }
    }
    tau
}

/// The normalised switching fractions tau_i = sin^2(pi i / (2n)), i = 0..n (eq. 38), each
/// correctly rounded to float64 (to ~1e-32 before rounding); tau_0 = 0, tau_n = 1.
pub fn switch_fractions(order: usize) -> Result<Vec<f64>> {
    require_minimum_time_order(order)?;
    Ok(switch_fractions_dd(order).into_iter().map(f64::from).collect())
}

/// The switch times (s) of a minimum-time movement of `order` that starts at `start_time` and
/// lasts `duration`: `start_time + duration tau_i`, i = 0..n (eq. 43), with the first exactly
/// `start_time` and the last exactly `start_time + duration` (the trajectory's end time).
pub fn switch_times(order: usize, start_time: f64, duration: f64) -> Result<Vec<f64>> {
    let mut times = switch_fractions(order)?;
    for time in times.iter_mut() {
        *time = start_time + duration * *time;
    }
    let last = times.len() - 1;
    times[0] = start_time;
    times[last] = start_time + duration;
    Ok(times)
}

/// The normalised control magnitude Ubar = 2^(2(n-1)) (n-1)! = U T^n / L (any order >= 1;
/// +inf from order 135 on, where it overflows float64).
pub fn normalized_control(order: usize) -> f64 {
    let mut value = 4f64.powi(saturating_i32(order).saturating_sub(1));
    for k in 1..order {
        if value.is_infinite() {
            break;
        }
        value *= k as f64;
    }
    value
}

/// An order as the exponent of `powi` (orders beyond i32 saturate; their powers are 0 or
/// infinite anyway).
fn saturating_i32(order: usize) -> i32 {
    i32::try_from(order).unwrap_or(i32::MAX)
}

/// normalized_control(order)^(1/order), computed once per order (planning is a hot path).
fn normalized_control_root(order: usize) -> f64 {
    static ROOTS: [OnceLock<f64>; MAX_ORDER + 1] = [const { OnceLock::new() }; MAX_ORDER + 1];
    match ROOTS.get(order) {
        Some(cell) => *cell.get_or_init(|| normalized_control(order).powf(1.0 / order as f64)),
        None => normalized_control(order).powf(1.0 / order as f64),
    }
}

/// Check the order of the minimum-time model: 1..=MAX_ORDER; above it the accuracy contract
/// does not hold (IllConditioned), 0 is invalid.
pub fn require_minimum_time_order(order: usize) -> Result<usize> {
    if order == 0 {
        return Err(CoreError::invalid("order", "an integer >= 1", order));
    }
    if order > MAX_ORDER {
        return Err(CoreError::ill_conditioned(
            "order",
            format!("at most {MAX_ORDER} for the minimum-time model"),
            order,
        )
        .with_detail(format!(
            "the accuracy contract, 1e-13 of each derivative's largest magnitude, is verified up to {MAX_ORDER}"
        )));
    }
    Ok(order)
}

/// The minimal duration (eq. 42) T = (2^(2(n-1)) (n-1)! L / U)^(1/n) for a distance L >= 0
/// and a bound U > 0, to a few ulps. The planners check its result; garbage in (order 0, a
/// negative bound) gives NaN or infinity out.
pub fn minimum_duration(order: usize, distance: f64, max_control: f64) -> f64 {
    if distance == 0.0 {
        return 0.0;
    }
    let inv = 1.0 / order as f64;
    let ratio = distance / max_control;
    let c = normalized_control_root(order);
    if ratio.is_finite() && ratio > 0.0 && ratio.is_normal() {
        // The n-th root; the common orders use the (faster, correctly rounded) sqrt / cbrt.
        c * match order {
            1 => ratio,
            2 => ratio.sqrt(),
            3 => ratio.cbrt(),
            _ => ratio.powf(inv),
        }
    } else {
        c * distance.powf(inv) / max_control.powf(inv)
    }
}

/// The smallest bound U that moves a distance L in the duration T: Ubar L / T^n.
pub fn smallest_bound(order: usize, distance: f64, duration: f64) -> f64 {
    let direct = normalized_control(order) * distance / duration.powi(saturating_i32(order));
    if direct.is_finite() && (direct.is_normal() || distance == 0.0) {
        return direct;
    }
    // Overflow or underflow of the intermediate powers: scale first.
    let scaled = normalized_control(order).powf(1.0 / order as f64) / duration;
    distance * scaled.powi(saturating_i32(order))
}

impl PiecewiseControl {
    /// The normalised minimum-time profile of order n (L = 1, T = 1): the states at the
    /// switchings of the first half are truncated-power sums in double-double, rounded once;
    /// the second half is the exact mirror image.
    pub fn minimum_time(order: usize) -> Result<Self> {
        let n = require_minimum_time_order(order)?;
        let tau = switch_fractions_dd(n);
        let ubar = factorial_dd(n - 1) * 4f64.powi(n as i32 - 1);
        // Nodes of the first half: tau_0..tau_floor(n/2), plus 1/2 when n is odd.
        let mut nodes: Vec<TwoFloat> = tau[..=n / 2].to_vec();
        if n % 2 == 1 {
            nodes.push(dd(0.5));
        }
        let mut states = Vec::with_capacity(nodes.len() * n);
        for (j, y) in nodes.iter().enumerate() {
            // Switchings strictly before y: tau_1..tau_(j-1) (tau_j = y contributes 0).
            let before = j.saturating_sub(1).min(n - 1);
            for k in 0..n {
                let p = n - k;
                let mut sum = dd_powi(*y, p);
                for (i, t) in tau.iter().enumerate().take(before + 1).skip(1) {
                    let term = dd_powi(*y - *t, p) * 2.0;
                    sum = if i % 2 == 1 { sum - term } else { sum + term };
                }
                states.push(f64::from(dd_divide(ubar * sum, factorial_dd(p))));
            }
        }
        // Exact symmetry at s = 1/2: position 1/2, even derivatives zero.
        let last = (nodes.len() - 1) * n;
        states[last] = 0.5;
        for k in (2..n).step_by(2) {
            states[last + k] = 0.0;
        }
        // At s = 0: the rest state, exactly.
        for value in states.iter_mut().take(n) {
            *value = 0.0;
        }
        let ubar = f64::from(ubar);
        let controls: Vec<f64> = (0..nodes.len() - 1).map(|j| if j % 2 == 0 { ubar } else { -ubar }).collect();
        let nodes: Vec<f64> = nodes.into_iter().map(f64::from).collect();
        Ok(PiecewiseControl::from_states(n, nodes, controls, states, true))
    }
}

/// The normalised minimum-time profile of each order, computed once.
static PROFILES: [OnceLock<Arc<PiecewiseControl>>; MAX_ORDER + 1] = [const { OnceLock::new() }; MAX_ORDER + 1];

/// The shared normalised minimum-time profile of order n (computed on first use).
pub fn minimum_time_profile(order: usize) -> Result<Arc<PiecewiseControl>> {
    Ok(cached_profile(order)?.clone())
}

/// The cached profile of order n, which lives as long as the program.
pub(super) fn cached_profile(order: usize) -> Result<&'static Arc<PiecewiseControl>> {
    let n = require_minimum_time_order(order)?;
    if let Some(p) = PROFILES[n].get() {
        return Ok(p);
    }
    let profile = Arc::new(PiecewiseControl::minimum_time(n)?);
    Ok(PROFILES[n].get_or_init(|| profile))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::NormalizedProfile;

    /// Orders far beyond the model (found by tests/no_panics.rs): 2^40 multiplications, and an
    /// exponent that overflowed i32, are now an immediate +inf (or 0).
    #[test]
    fn huge_orders_give_infinities_at_once() {
        assert_eq!(normalized_control(1 << 40), f64::INFINITY);
        assert_eq!(normalized_control(usize::MAX), f64::INFINITY);
        // 4^(n-1) (n-1)! first exceeds f64::MAX at n = 135 (log10 308.98).
        assert!(normalized_control(134).is_finite());
        assert_eq!(normalized_control(135), f64::INFINITY);
        assert!(!smallest_bound(1 << 40, 1.0, 2.0).is_finite());
        assert_eq!(minimum_duration(usize::MAX, 1.0, 1.0), f64::INFINITY);
        assert!(require_minimum_time_order(1 << 40).is_err());
    }

    #[test]
    fn switch_fractions_are_sin_squared() {
        for n in 1..=MAX_ORDER {
            let tau = switch_fractions(n).unwrap();
            assert_eq!(tau[0], 0.0);
            assert_eq!(tau[n], 1.0);
            for (i, t) in tau.iter().enumerate() {
                let expected = (std::f64::consts::PI * i as f64 / (2 * n) as f64).sin().powi(2);
                // The float64 sin^2 itself is good to a few ulps only.
                assert!((t - expected).abs() <= 2e-15 * expected, "n={n} i={i}");
            }
        }
    }

    #[test]
    fn end_state_is_rest_and_control_is_bang_bang() {
        for n in 1..=MAX_ORDER {
            let p = PiecewiseControl::minimum_time(n).unwrap();
            assert_eq!(p.evaluate(0.0, 0), 0.0);
            assert_eq!(p.evaluate(1.0, 0), 1.0);
            for k in 1..n {
                assert_eq!(p.evaluate(1.0, k), 0.0, "n={n} k={k}");
                assert_eq!(p.evaluate(0.0, k), 0.0, "n={n} k={k}");
            }
            let ubar = normalized_control(n);
            let tau = switch_fractions(n).unwrap();
            for i in 0..n {
                let mid = 0.5 * (tau[i] + tau[i + 1]);
                let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
                assert!((p.evaluate(mid, n) - sign * ubar).abs() <= 1e-15 * ubar, "n={n} i={i}");
                assert_eq!(p.evaluate(mid, n + 1), 0.0);
            }
        }
    }

    #[test]
    fn table_one_minimum_time_column() {
        // mpmath, 50 digits: 2^(n-1) (1 + 2 sum_(1<=s<n/2) (-1)^s cos(pi s/n)^(n-1)).
        let expected = [1.0, 2.0, 2.0, 2.3431457505076198, 2.5835921350012618, 2.8230854637602087];
        for (i, e) in expected.iter().enumerate() {
            let p = PiecewiseControl::minimum_time(i + 1).unwrap();
            let v = p.evaluate(0.5, 1);
            assert!((v - e).abs() <= 1e-14 * e, "n={} {v} vs {e}", i + 1);
        }
    }

    #[test]
    fn mirror_symmetry_holds() {
        for n in [2, 5, 12, 21] {
            let p = PiecewiseControl::minimum_time(n).unwrap();
            // Relative to each derivative's largest magnitude over the movement.
            let scale: Vec<f64> = (0..n)
                .map(|k| (0..=400).map(|i| p.evaluate(i as f64 / 400.0, k).abs()).fold(0.0, f64::max))
                .collect();
            for i in 1..50 {
                let s = i as f64 / 100.0 + 0.003;
                assert!((p.evaluate(s, 0) + p.evaluate(1.0 - s, 0) - 1.0).abs() < 1e-15);
                for k in 1..n {
                    let sign = if k % 2 == 1 { 1.0 } else { -1.0 };
                    let (a, b) = (p.evaluate(s, k), p.evaluate(1.0 - s, k));
                    assert!((a - sign * b).abs() <= 1e-14 * scale[k], "n={n} k={k} s={s} {a} {b}");
                }
            }
        }
    }
}

//! Tests of bounded-control minimum effort. The references are computed here, independently
//! of the code under test: states by plain forward integration of the chain, costs by
//! Gauss-Legendre quadrature of each piece's Taylor polynomial (exact for its degree), the
//! closed-form trapezoidal solution of order 2, and the closed-form bang-bang effort.

use super::discretisation::{end_state_moments, grid};
use super::solve::solve_axis;
use super::*;
use crate::minimum_time::{self, Limit};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use twofloat::TwoFloat;

/// A request with the documented defaults.
fn request<'a>(start: &'a [f64], end: &'a [f64], duration: f64, max_control: &'a [f64]) -> BoundedEffortRequest<'a> {
    BoundedEffortRequest {
        start,
        end,
        start_time: 0.0,
        duration,
        order: 3,
        cost_order: None,
        max_control,
        intervals: 1000,
    }
}

/// The normalised breakpoints and bound of one axis at T = ratio T_min (what `plan` builds).
fn axis_problem(order: usize, ratio: f64, intervals: usize) -> (Vec<f64>, f64) {
    let theta = 1.0 / ratio;
    let special: Vec<f64> = switch_fractions(order).unwrap().iter().map(|t| (1.0 - theta) / 2.0 + theta * t).collect();
    (grid(intervals, &special), normalized_control(order) / theta.powi(order as i32))
}

/// The states at every breakpoint of a piecewise-constant control, by forward integration
/// of x^(i)(s + h) = sum_p x^(i+p)(s) h^p / p! + u h^(n-i) / (n-i)! in double-double
/// arithmetic (twofloat), rounded once.
fn states(order: usize, breakpoints: &[f64], controls: &[f64]) -> Vec<Vec<f64>> {
    let mut z = vec![TwoFloat::from(0.0); order];
    let mut all = vec![vec![0.0; order]];
    let factorial = |k: usize| (1..=k).product::<usize>() as f64;
    for (k, u) in controls.iter().enumerate() {
        let h = TwoFloat::from(breakpoints[k + 1]) - breakpoints[k];
        let power = |p: usize| (0..p).fold(TwoFloat::from(1.0), |acc, _| acc * h);
        z = (0..order)
            .map(|i| {
                let shift = (0..order - i).fold(TwoFloat::from(0.0), |acc, p| acc + z[i + p] * power(p) / factorial(p));
                shift + power(order - i) * *u / factorial(order - i)
            })
            .collect();
        all.push(z.iter().map(|v| f64::from(*v)).collect());
    }
    all
}

/// 1/2 int_0^1 (x^(m))^2 ds of a piecewise-constant control, by 5-point Gauss-Legendre
/// quadrature on each piece (exact: the integrand has degree 2 (n - m) <= 8).
fn quadrature_cost(order: usize, cost_order: usize, breakpoints: &[f64], controls: &[f64]) -> f64 {
    let nodes = [0.0, -0.5384693101056831, 0.5384693101056831, -0.906179845938664, 0.906179845938664];
    let weights = [0.5688888888888889, 0.4786286704993665, 0.4786286704993665, 0.2369268850561891, 0.2369268850561891];
    let z = states(order, breakpoints, controls);
    let factorial = |k: usize| (1..=k).product::<usize>() as f64;
    let mut total = 0.0;
    for (k, u) in controls.iter().enumerate() {
        let h = breakpoints[k + 1] - breakpoints[k];
        for (x, w) in nodes.iter().zip(weights) {
            let tau = 0.5 * h * (1.0 + x);
            let value: f64 = (0..order - cost_order)
                .map(|p| z[k][cost_order + p] * tau.powi(p as i32) / factorial(p))
                .sum::<f64>()
                + u * tau.powi((order - cost_order) as i32) / factorial(order - cost_order);
            total += 0.5 * h * w * value * value;
        }
    }
    0.5 * total
}

#[test]
fn every_pair_meets_the_end_state_and_the_bound() {
    for n in 2..=MAX_ORDER {
        for m in 1..n {
            for ratio in [1.05, 1.5, 3.0] {
                let (breakpoints, bound) = axis_problem(n, ratio, 1000);
                let u = solve_axis(n, m, bound, &breakpoints).unwrap_or_else(|e| panic!("n={n} m={m} {ratio}: {e:?}"));
                assert!(u.iter().all(|v| v.abs() <= bound), "n={n} m={m} ratio={ratio}");
                let z = states(n, &breakpoints, &u);
                let end = z.last().unwrap().clone();
                let scale: Vec<f64> = (0..n).map(|j| z.iter().map(|z| z[j].abs()).fold(1.0, f64::max)).collect();
                assert!((end[0] - 1.0).abs() <= 1e-13, "n={n} m={m} ratio={ratio}: {end:?}");
                for j in 1..n {
                    assert!(end[j].abs() <= 1e-13 * scale[j], "n={n} m={m} ratio={ratio} j={j}: {end:?}");
                }
            }
        }
    }
}

#[test]
fn trajectory_cost_is_the_cost_of_the_discrete_optimum() {
    for (n, m, ratio) in [(3, 2, 1.2), (3, 1, 1.5), (5, 2, 2.0), (4, 3, 1.05)] {
        let (length, bound, start_time) = (0.7, 3.0, 0.25);
        let duration = ratio * minimum_duration(n, length, bound);
        let planned = plan(&BoundedEffortRequest {
            order: n,
            cost_order: Some(m),
            start_time,
            ..request(&[0.1], &[0.1 + length], duration, &[bound])
        })
        .unwrap();
        let (breakpoints, normalized_bound) = axis_problem(n, ratio, 1000);
        let u = solve_axis(n, m, normalized_bound, &breakpoints).unwrap();
        let expected = length * length * duration.powf(1.0 - 2.0 * m as f64) * quadrature_cost(n, m, &breakpoints, &u);
        let cost = planned.trajectory.cost();
        assert!((cost - expected).abs() <= 1e-12 * expected, "n={n} m={m}: {cost} vs {expected}");
        assert_eq!(planned.cost_order, m);
        // The control of the trajectory is the discrete optimum (physical units).
        let scale = length / duration.powi(n as i32);
        let mut out = [0.0];
        for (k, v) in u.iter().enumerate() {
            let t = start_time + duration * 0.5 * (breakpoints[k] + breakpoints[k + 1]);
            planned.trajectory.evaluate_at(t, n, &mut out).unwrap();
            assert!((out[0] - v * scale).abs() <= 1e-12 * bound, "piece {k}");
        }
    }
}

/// The cost along feasible directions: free pieces moved within the null space of the
/// end-state map, and each of a few active pieces moved inward with the end state restored
/// by the free pieces. At the optimum no such move lowers the cost.
#[test]
fn no_feasible_move_lowers_the_cost() {
    for (n, m, ratio) in [(3, 2, 1.2), (4, 3, 1.05), (5, 4, 1.5), (3, 1, 3.0)] {
        let (breakpoints, bound) = axis_problem(n, ratio, 300);
        let u = solve_axis(n, m, bound, &breakpoints).unwrap();
        let pieces = u.len();
        let cost = quadrature_cost(n, m, &breakpoints, &u);
        let free: Vec<usize> = (0..pieces).filter(|k| u[*k].abs() < bound).collect();
        let active: Vec<usize> = (0..pieces).filter(|k| u[*k].abs() == bound).collect();
        assert!(free.len() > n && !active.is_empty(), "n={n} m={m}");
        let moments: Vec<f64> = end_state_moments(n, &breakpoints).into_iter().map(f64::from).collect();
        let on_free = DMatrix::from_fn(n, free.len(), |j, f| moments[j * pieces + free[f]]);
        let restore = on_free.clone().svd(true, true);
        // The free-piece change that cancels an end-state change `delta`.
        let compensate = |delta: &DVector<f64>| restore.solve(&(-delta), 1e-14).unwrap();
        let mut state = 12345u64;
        let mut random = move || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        let slack = free.iter().map(|k| bound - u[*k].abs()).fold(f64::INFINITY, f64::min);
        for _ in 0..5 {
            let d = DVector::from_fn(free.len(), |_, _| random());
            let d = &d + compensate(&(&on_free * &d));
            let step = 0.5 * slack / d.amax();
            for direction in [1.0, -1.0] {
                let mut moved = u.clone();
                for (f, k) in free.iter().enumerate() {
                    moved[*k] += direction * step * d[f];
                }
                let changed = quadrature_cost(n, m, &breakpoints, &moved);
                assert!(changed >= cost * (1.0 - 1e-11), "n={n} m={m}: {changed} < {cost}");
            }
        }
        for &k in active.iter().step_by((active.len() / 4).max(1)) {
            let inward = -u[k].signum() * 1e-3 * bound;
            let delta = DVector::from_fn(n, |j, _| moments[j * pieces + k] * inward);
            let change = compensate(&delta);
            let mut moved = u.clone();
            moved[k] += inward;
            for (f, i) in free.iter().enumerate() {
                moved[*i] += change[f];
            }
            if moved.iter().all(|v| v.abs() <= bound) {
                let changed = quadrature_cost(n, m, &breakpoints, &moved);
                assert!(changed >= cost * (1.0 - 1e-11), "n={n} m={m} active piece {k}: {changed} < {cost}");
            }
        }
    }
}

#[test]
fn order_two_is_the_trapezoidal_velocity_profile() {
    // Minimum velocity energy with bounded acceleration: a = +U on [0, t1], 0, -U on
    // [T - t1, T], with U t1 (T - t1) = L, so t1 = (T - sqrt(T^2 - 4 L / U)) / 2 and
    // 1/2 int v^2 = 1/2 (2 U^2 t1^3 / 3 + U^2 t1^2 (T - 2 t1)).
    let (length, bound) = (0.5f64, 2.0f64);
    let t_min = (4.0 * length / bound).sqrt();
    for ratio in [1.1, 2.0] {
        let duration = ratio * t_min;
        let planned = plan(&BoundedEffortRequest {
            order: 2,
            ..request(&[0.0], &[length], duration, &[bound])
        })
        .unwrap();
        let t1 = (duration - (duration * duration - 4.0 * length / bound).sqrt()) / 2.0;
        let expected = 0.5 * bound * bound * (2.0 * t1.powi(3) / 3.0 + t1 * t1 * (duration - 2.0 * t1));
        let cost = planned.trajectory.cost();
        // The junctions at t1 fall inside a piece: an O(h^2) discretisation error.
        assert!((cost - expected).abs() <= 1e-6 * expected, "{ratio}: {cost} vs {expected}");
        let mut out = [0.0];
        for i in 0..200 {
            let t = duration * (i as f64 + 0.5) / 200.0;
            planned.trajectory.evaluate_at(t, 2, &mut out).unwrap();
            // The discrete optimum rings after each junction, decaying by ~3.7 per piece:
            // below 1e-10 U from 30 pieces on.
            let h = duration / 1000.0;
            let exact = if t < t1 - h {
                bound
            } else if t > duration - t1 + h {
                -bound
            } else if (t - t1).abs() > 30.0 * h && (t - duration + t1).abs() > 30.0 * h {
                0.0
            } else {
                continue;
            };
            assert!((out[0] - exact).abs() <= 1e-10 * bound, "t={t}: {} vs {exact}", out[0]);
        }
    }
}

#[test]
fn at_the_minimum_time_it_is_the_bang_bang_movement() {
    // Order 2, L = 1, U = 4: T_min = sqrt(4 L / U) = 1, velocity a triangle of height 2, so
    // 1/2 int v^2 = U^2 T^3 / 24 = 2/3.
    let planned = plan(&BoundedEffortRequest { order: 2, ..request(&[0.0], &[1.0], 1.0, &[4.0]) }).unwrap();
    assert_eq!(planned.minimum_times, vec![1.0]);
    assert!((planned.trajectory.cost() - 2.0 / 3.0).abs() <= 1e-15);
    for (n, m) in [(3, 2), (5, 1)] {
        let (length, bound) = (-0.4, 3.0);
        let t_min = minimum_duration(n, 0.4, bound);
        let reference = minimum_time::plan(&[0.2], &[0.2 + length], 0.0, n, Limit::MaxControl(&[bound])).unwrap();
        for duration in [t_min, t_min * (1.0 - 1e-13)] {
            let planned = plan(&BoundedEffortRequest {
                order: n,
                cost_order: Some(m),
                ..request(&[0.2], &[0.2 + length], duration, &[bound])
            })
            .unwrap();
            let s: Vec<f64> = (0..=100).map(|i| i as f64 / 100.0).collect();
            for nu in 0..n {
                let mut ours = vec![0.0; s.len()];
                let mut theirs = vec![0.0; s.len()];
                let t: Vec<f64> = s.iter().map(|s| s * duration).collect();
                planned.trajectory.evaluate(&t, nu, &mut ours).unwrap();
                let t: Vec<f64> = s.iter().map(|s| s * reference.trajectory.duration()).collect();
                reference.trajectory.evaluate(&t, nu, &mut theirs).unwrap();
                let scale = theirs.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                for (a, b) in ours.iter().zip(&theirs) {
                    assert!((a - b).abs() <= 1e-12 * scale, "n={n} nu={nu}: {a} vs {b}");
                }
            }
        }
    }
}

#[test]
fn axes_are_planned_on_their_own() {
    let planned = plan(&request(&[0.0, 1.0, 2.0], &[0.5, 1.0, 1.0], 3.0, &[1.0, 1.0, 2.0])).unwrap();
    let mut out = [0.0; 3];
    planned.trajectory.evaluate_at(3.0, 0, &mut out).unwrap();
    for (x, e) in out.iter().zip([0.5, 1.0, 1.0]) {
        assert!((x - e).abs() <= 1e-14, "{out:?}");
    }
    planned.trajectory.evaluate_at(1.3, 0, &mut out).unwrap();
    assert_eq!(out[1], 1.0);
    assert_eq!(planned.minimum_times[1], 0.0);
    let first = plan(&request(&[0.0], &[0.5], 3.0, &[1.0])).unwrap();
    let third = plan(&request(&[2.0], &[1.0], 3.0, &[2.0])).unwrap();
    let sum = first.trajectory.cost() + third.trajectory.cost();
    assert!((planned.trajectory.cost() - sum).abs() <= 1e-14 * sum);
}

#[test]
fn bad_input_is_a_clear_error() {
    let ok = request(&[0.0], &[1.0], 10.0, &[1.0]);
    let cases: Vec<(BoundedEffortRequest, ErrorKind, &str)> = vec![
        (BoundedEffortRequest { start: &[], end: &[], ..ok }, ErrorKind::InvalidArgument, "start"),
        (BoundedEffortRequest { end: &[1.0, 2.0], ..ok }, ErrorKind::InvalidArgument, "end"),
        (BoundedEffortRequest { start: &[f64::NAN], ..ok }, ErrorKind::InvalidArgument, "start"),
        (BoundedEffortRequest { end: &[f64::INFINITY], ..ok }, ErrorKind::InvalidArgument, "end"),
        (BoundedEffortRequest { start: &[-1e308], end: &[1e308], ..ok }, ErrorKind::InvalidArgument, "end"),
        (BoundedEffortRequest { start_time: f64::NAN, ..ok }, ErrorKind::InvalidArgument, "start_time"),
        (BoundedEffortRequest { duration: 0.0, ..ok }, ErrorKind::InvalidArgument, "duration"),
        (BoundedEffortRequest { duration: f64::INFINITY, ..ok }, ErrorKind::InvalidArgument, "duration"),
        (BoundedEffortRequest { order: 0, ..ok }, ErrorKind::InvalidArgument, "order"),
        (BoundedEffortRequest { order: 1, ..ok }, ErrorKind::InvalidArgument, "order"),
        (BoundedEffortRequest { order: 6, ..ok }, ErrorKind::IllConditioned, "order"),
        (BoundedEffortRequest { order: usize::MAX, ..ok }, ErrorKind::IllConditioned, "order"),
        (BoundedEffortRequest { cost_order: Some(0), ..ok }, ErrorKind::InvalidArgument, "cost_order"),
        (BoundedEffortRequest { cost_order: Some(3), ..ok }, ErrorKind::InvalidArgument, "cost_order"),
        (BoundedEffortRequest { max_control: &[], ..ok }, ErrorKind::InvalidArgument, "max_control"),
        (BoundedEffortRequest { max_control: &[1.0, 2.0], ..ok }, ErrorKind::InvalidArgument, "max_control"),
        (BoundedEffortRequest { max_control: &[0.0], ..ok }, ErrorKind::InvalidArgument, "max_control"),
        (BoundedEffortRequest { max_control: &[f64::NAN], ..ok }, ErrorKind::InvalidArgument, "max_control"),
        (BoundedEffortRequest { intervals: 11, ..ok }, ErrorKind::InvalidArgument, "intervals"),
        (BoundedEffortRequest { intervals: MAX_INTERVALS + 1, ..ok }, ErrorKind::TooLarge, "intervals"),
        (BoundedEffortRequest { duration: 1.0, ..ok }, ErrorKind::Infeasible, "duration"),
    ];
    for (case, kind, argument) in cases {
        let error = plan(&case).unwrap_err();
        assert_eq!((error.kind, error.argument.as_str()), (kind, argument), "{}", error.message());
        assert!(error.message().starts_with(argument), "{}", error.message());
    }
    // Below the minimum time: the message states T_min (eq. 42: (32 L / U)^(1/3) = 32^(1/3)).
    let error = plan(&BoundedEffortRequest { duration: 3.0, ..ok }).unwrap_err();
    assert!(error.message().contains("T_min = 3.17480210393639"), "{}", error.message());
    assert!(error.message().ends_with("got 3"), "{}", error.message());
    // The smallest and largest accepted values.
    assert!(plan(&BoundedEffortRequest { intervals: 12, ..ok }).is_ok());
    assert!(plan(&BoundedEffortRequest { order: 5, cost_order: Some(1), intervals: 20, ..ok }).is_ok());
}

proptest! {
    #![proptest_config(Config {
        cases: 48,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(20_261_213),
        ..Config::default()
    })]

    /// Any request gives a trajectory or an error, never a panic; a trajectory meets its end
    /// state and its bound.
    #[test]
    fn any_request_gives_a_trajectory_or_an_error(
        order in 0usize..8,
        cost_order in proptest::option::of(0usize..8),
        length in prop_oneof![Just(0.0), -1e3f64..1e3, Just(1e-300), Just(f64::NAN)],
        bound in prop_oneof![1e-6f64..1e6, Just(0.0), Just(f64::INFINITY), Just(1e300)],
        ratio in prop_oneof![0.5f64..0.999, 1.0f64..1.0 + 1e-10, 1.01f64..20.0, Just(1e6)],
        intervals in prop_oneof![0usize..40, 40usize..200],
    ) {
        let n = order.clamp(1, 5);
        let duration = ratio * minimum_duration(n, length.abs(), bound).max(1e-3);
        let result = plan(&BoundedEffortRequest {
            order,
            cost_order,
            intervals,
            ..request(&[1.0], &[1.0 + length], duration, &[bound])
        });
        if let Ok(planned) = result {
            let trajectory = &planned.trajectory;
            let mut out = [0.0];
            trajectory.evaluate_at(trajectory.end_time(), 0, &mut out).unwrap();
            prop_assert!((out[0] - (1.0 + length)).abs() <= 1e-12 * (1.0 + length.abs()));
            for i in 0..=50 {
                trajectory.evaluate_at(trajectory.duration() * (i as f64 + 0.5) / 51.0, order, &mut out).unwrap();
                prop_assert!(out[0].abs() <= bound * (1.0 + 1e-12), "{} > {bound}", out[0]);
            }
        }
    }
}

use super::*;
use crate::request::{Entry, State};

fn request(start: f64, end: f64, duration: f64, order: usize, via: &[f64], times: Option<&[f64]>) -> ViaRequest {
    ViaRequest {
        effort: EffortRequest {
            start: Entry::Value(Values::scalar(start)),
            end: Entry::Value(Values::scalar(end)),
            duration,
            order: Order::Integer(order),
            initial: State::AtRest,
            final_: State::AtRest,
            start_time: 0.5,
        },
        via: Some(via.iter().map(|v| Values::scalar(*v)).collect()),
        via_times: times.map(|t| t.to_vec()),
    }
}

fn at(traj: &Trajectory, t: f64, nu: usize) -> f64 {
    let mut out = [0.0];
    traj.evaluate_at(t, nu, &mut out).unwrap();
    out[0]
}

/// A via point on the rest-to-rest optimum changes nothing: the plan is I_s(n, n).
#[test]
fn a_via_point_on_the_straight_optimum_is_the_rest_to_rest_movement() {
    for n in 1..=12usize {
        let (duration, tau) = (2.0, 0.3);
        let straight = crate::minimum_effort::rest_to_rest(
            crate::minimum_effort::Movement { start: &[0.25], end: &[1.25], start_time: 0.5, duration },
            n,
        )
        .unwrap();
        let t1 = 0.5 + tau * duration;
        let p = at(&straight, t1, 0);
        let plan = plan_via_points(&request(0.25, 1.25, duration, n, &[p], Some(&[t1]))).unwrap();
        let mut worst = 0.0f64;
        for i in 0..=40 {
            let t = 0.5 + duration * i as f64 / 40.0;
            for nu in 0..n.min(4) {
                // docs/accuracy.md: |error of x^(nu)| <= 4^n 1e-15 N!/(N-nu)! L / T^nu.
                let (a, b) = (at(&plan.trajectory, t, nu), at(&straight, t, nu));
                let resolution = ((2 * n - nu)..2 * n).map(|k| k as f64).product::<f64>() / duration.powi(nu as i32);
                worst = worst.max((a - b).abs() / resolution);
                assert!((a - b).abs() <= 4f64.powi(n as i32) * 1e-15 * resolution, "n={n} nu={nu} t={t}: {a} vs {b}");
            }
        }
        eprintln!("order {n}: worst error {worst:.1e} of N!/(N-nu)! L/T^nu, condition {:.1e}", plan.condition);
        let (c, d) = (plan.trajectory.cost(), straight.cost());
        assert!((c - d).abs() <= 4f64.powi(n as i32) * 1e-15 * d, "n={n}: cost {c} vs {d}");
    }
}

/// The optimum is C^(2n-2) at a via point and its (2n-1)-th derivative jumps.
#[test]
fn continuity_at_the_via_points() {
    for n in [2usize, 3, 5, 8] {
        let plan = plan_via_points(&request(0.0, 1.0, 1.0, n, &[0.8, 0.2], Some(&[0.9, 1.1]))).unwrap();
        for &t in &[0.9, 1.1] {
            let h = 1e-7;
            for nu in 0..2 * n - 1 {
                let (left, right) = (at(&plan.trajectory, t - h, nu), at(&plan.trajectory, t + h, nu));
                let scale = at(&plan.trajectory, t, nu).abs().max(at(&plan.trajectory, t, nu + 1).abs() * h).max(1.0);
                let size = (0..=200).map(|k| at(&plan.trajectory, 0.5 + k as f64 / 200.0, nu + 1).abs()).fold(1.0, f64::max);
                assert!((left - right).abs() <= 4.0 * h * size + 1e-9 * scale, "n={n} nu={nu} t={t}: {left} vs {right}");
            }
            let top = 2 * n - 1;
            let jump = at(&plan.trajectory, t + h, top) - at(&plan.trajectory, t - h, top);
            assert!(jump.abs() > 1e-3 * at(&plan.trajectory, t + h, top).abs(), "n={n}: no jump of x^({top})");
        }
        assert!((at(&plan.trajectory, 0.9, 0) - 0.8).abs() < 1e-14);
        assert!((at(&plan.trajectory, 1.1, 0) - 0.2).abs() < 1e-14);
    }
}

/// Order 1: straight segments, J = 1/2 sum (dp)^2 / dt.
#[test]
fn order_one_is_piecewise_linear() {
    let plan = plan_via_points(&request(0.0, 1.0, 1.0, 1, &[2.0], Some(&[0.75]))).unwrap();
    assert!((at(&plan.trajectory, 0.625, 0) - 1.0).abs() < 1e-15);
    assert!((at(&plan.trajectory, 1.125, 0) - 1.5).abs() < 1e-15);
    let expected = 0.5 * (4.0 / 0.25 + 1.0 / 0.75);
    assert!((plan.trajectory.cost() - expected).abs() < 1e-14 * expected);
}

/// The closed-form gradient equals the derivative of the criterion (centred differences).
#[test]
fn passage_time_gradient_is_the_derivative_of_the_criterion() {
    for n in 1..=6usize {
        let via = vec![0.7, -0.2, 0.1, 0.5, 1.3, 0.4];
        let problem = Problem {
            order: n,
            dims: 2,
            ends: [
                End { entries: (0..n).map(|i| EndEntry::Fixed(smallvec::smallvec![if i == 0 { 0.1 } else { 0.0 }; 2])).collect(), matrix: None },
                End {
                    entries: (0..n)
                        .map(|i| if i == 0 { EndEntry::Fixed(smallvec::smallvec![1.0, 0.3]) } else { EndEntry::Natural })
                        .collect(),
                    matrix: None,
                },
            ],
            via,
            segment: hermite::Segment::of_order(n),
        };
        let knots = [0.0, 0.2, 0.45, 0.7, 1.0];
        let (_, gradient) = problem.solve(knots.to_vec()).unwrap().cost_and_gradient(&problem, &super::FloatWeights::new(problem.order.min(8)));
        for k in 1..4 {
            // Five-point centred difference (error O(h^4)).
            let h = 1e-4;
            let cost = |delta: f64| {
                let mut moved = knots;
                moved[k] += delta;
                problem.solve(moved.to_vec()).unwrap().cost_and_gradient(&problem, &super::FloatWeights::new(problem.order.min(8))).0
            };
            let numeric = (-cost(2.0 * h) + 8.0 * cost(h) - 8.0 * cost(-h) + cost(-2.0 * h)) / (12.0 * h);
            assert!((numeric - gradient[k - 1]).abs() <= 1e-6 * numeric.abs().max(1.0), "n={n} k={k}: {numeric} vs {}", gradient[k - 1]);
        }
    }
}

/// Optimal passage times of order 1 (closed form): times proportional to the distances.
#[test]
fn optimal_times_of_order_one_follow_the_distances() {
    let plan = plan_via_points(&request(0.0, 1.0, 2.0, 1, &[3.0], None)).unwrap();
    // |3 - 0| = 3 and |1 - 3| = 2: the passage at 3/5 of the duration.
    assert!((plan.via_times[0] - (0.5 + 0.6 * 2.0)).abs() < 1e-9, "{:?}", plan.via_times);
}

#[test]
fn bad_via_input_is_named() {
    let e = plan_via_points(&request(0.0, 1.0, 1.0, 3, &[0.5], Some(&[1.6]))).unwrap_err();
    assert_eq!(e.argument, "via_times[0]");
    let e = plan_via_points(&request(0.0, 1.0, 1.0, 3, &[0.5, 0.6], Some(&[1.0, 0.9]))).unwrap_err();
    assert_eq!(e.argument, "via_times[1]");
    let e = plan_via_points(&request(0.0, 1.0, 1.0, 3, &[f64::NAN], Some(&[1.0]))).unwrap_err();
    assert_eq!(e.argument, "via[0]");
    let mut r = request(0.0, 1.0, 1.0, 3, &[0.5], Some(&[1.0]));
    r.effort.order = Order::Real(2.5);
    assert_eq!(plan_via_points(&r).unwrap_err().argument, "order");
    let mut r = request(0.0, 1.0, 1.0, 3, &[0.5], Some(&[1.0]));
    r.via = Some(vec![Values::vector(&[0.5, 0.2])]);
    assert_eq!(plan_via_points(&r).unwrap_err().argument, "via[0]");
    let mut r = request(0.0, 1.0, 1.0, 3, &[0.5], Some(&[1.0]));
    r.via = None;
    assert_eq!(plan_via_points(&r).unwrap_err().argument, "via_times");
}

/// Natural ends with one via point: unique iff no nonzero polynomial of degree < n vanishes
/// at the via point and in the constrained orders.
#[test]
fn uniqueness_counts_the_via_points() {
    let mut r = request(0.0, 1.0, 1.0, 3, &[0.5], Some(&[1.0]));
    r.effort.initial = State::Entries(vec![Entry::Natural, Entry::Natural]);
    r.effort.final_ = State::Entries(vec![Entry::Natural, Entry::Natural]);
    // Positions at both ends and one via: three roots kill every quadratic.
    assert!(plan_via_points(&r).is_ok());
    r.effort.start = Entry::Natural;
    let e = plan_via_points(&r).unwrap_err();
    assert_eq!(e.kind, ErrorKind::IllPosed, "{e:?}");
}

/// Many via points and high orders stay within the condition limit.
#[test]
fn fifty_via_points_up_to_order_twelve() {
    for n in [3usize, 8, 12] {
        let m = 50;
        let via: Vec<f64> = (0..m).map(|k| (k as f64 * 0.7).sin()).collect();
        let times: Vec<f64> = (0..m).map(|k| 0.5 + (k + 1) as f64 / (m + 1) as f64).collect();
        let plan = plan_via_points(&request(0.0, 1.0, 1.0, n, &via, Some(&times))).unwrap();
        for (p, t) in via.iter().zip(&times) {
            assert!((at(&plan.trajectory, *t, 0) - p).abs() < 1e-12, "n={n}");
        }
        assert!(plan.condition < solve::CONDITION_LIMIT);
    }
}


/// An input that ran without end (found by tests/no_panics.rs): via points so far apart
/// that the criterion overflows float64 made the passage-time optimisation's scale infinite
/// and its line search never stop. Now an IllConditioned error naming `via_times`, at once;
/// given passage times still plan.
#[test]
fn an_overflowing_criterion_stops_the_passage_time_optimisation() {
    let mut far = request(-0.6410656013211367, 1.5356138346108141, 1.9008581514045142, 1, &[1.939317665850936, -f64::MAX, 1.7676561043892947], None);
    far.effort.end = Entry::Weighted { target: Values::vector(&[1.5356138346108141]), weight: crate::request::Weight::Physical(1.246420809596861) };
    far.effort.start_time = -1.0326102130930124;
    let error = plan_via_points(&far).unwrap_err();
    assert_eq!((error.kind, error.argument.as_str()), (ErrorKind::IllConditioned, "via_times"));
    let error = plan_via_points(&request(0.0, 1.0, 1.0, 3, &[0.5, -f64::MAX, 0.5], None)).unwrap_err();
    assert_eq!(error.argument, "via_times");
    let given = plan_via_points(&request(0.0, 1.0, 1.0, 1, &[0.5, -1e100, 0.5], Some(&[0.75, 1.0, 1.25])));
    assert!(given.is_ok(), "{:?}", given.unwrap_err().message());
}

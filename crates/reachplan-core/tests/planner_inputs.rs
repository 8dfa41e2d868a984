//! Every public planner takes raw values: for arbitrary float64 arguments (NaN, infinities,
//! huge, tiny, subnormal, negative, zero) and arbitrary orders it returns either a trajectory
//! whose positions and velocities are finite at every finite time (and NaN at a NaN time),
//! or a `CoreError`; never a panic, never NaN at a finite time (docs/accuracy.md, "Numerical
//! contract"). Fixed seeds, no failure persistence.

use proptest::prelude::*;
mod common;
use common::seeded;
use reachplan_core::minimum_effort::{self, Movement};
use reachplan_core::minimum_time::{self, AxisControl, Limit};
use reachplan_core::{Result, Trajectory};

/// Any float64, with the special values and the edges of the range drawn often.
fn raw() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -10.0f64..10.0,
        1 => any::<f64>(),
        1 => prop_oneof![
            Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY), Just(0.0), Just(-0.0),
            Just(f64::MAX), Just(-f64::MAX), Just(f64::MIN_POSITIVE), Just(5e-324), Just(1e17),
        ],
        1 => 1e290f64..1e308,
        1 => 1e-310f64..1e-290,
        1 => -1e-3f64..1e-3,
    ]
}

/// A positive number across the whole range (durations, bounds), sometimes not positive.
fn raw_positive() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => (-300.0f64..300.0).prop_map(|e| 10f64.powf(e)),
        1 => raw(),
    ]
}

fn positions() -> impl Strategy<Value = Vec<f64>> {
    prop_oneof![
        4 => prop::collection::vec(raw(), 1..=1),
        2 => prop::collection::vec(raw(), 2..=3),
        1 => prop::collection::vec(raw(), 0..=3),
    ]
}

/// Check a planner's result: an error, or finite positions and velocities at every finite
/// time (NaN at NaN); higher derivatives an error or never NaN at a finite time; the cost
/// a float64 or an error.
fn check(result: Result<Trajectory>) -> std::result::Result<(), TestCaseError> {
    let trajectory = match result {
        Ok(trajectory) => trajectory,
        Err(error) => {
            prop_assert!(!error.message().is_empty());
            return Ok(());
        }
    };
    let (t0, t1, duration) = (trajectory.start_time(), trajectory.end_time(), trajectory.duration());
    prop_assert!(t0.is_finite() && t1.is_finite() && duration > 0.0 && t1 > t0);
    let times = [t0, t0 + 0.25 * duration, t0 + 0.5 * duration, t1, t0 - 1.0, t1 + 1.0, f64::NAN, f64::INFINITY];
    let dims = trajectory.dims();
    let mut out = vec![0.0; times.len() * dims];
    for nu in 0..=4 {
        match trajectory.evaluate(&times, nu, &mut out) {
            Ok(()) => {}
            Err(error) => {
                // Positions and velocities were checked when the trajectory was built.
                prop_assert!(nu >= 2, "nu = {} refused: {}", nu, error);
                continue;
            }
        }
        for (i, t) in times.iter().enumerate() {
            for v in &out[i * dims..(i + 1) * dims] {
                if t.is_nan() {
                    prop_assert!(v.is_nan());
                } else if nu <= 1 {
                    prop_assert!(v.is_finite(), "nu = {} at t = {}: {}", nu, t, v);
                } else {
                    // Beta profiles of non-integer shape: a signed infinity at a singular end.
                    prop_assert!(!v.is_nan(), "nu = {} at t = {}: {}", nu, t, v);
                }
            }
        }
        let mut one = vec![0.0; dims];
        prop_assert!(trajectory.evaluate_at(times[1], nu, &mut one).is_ok());
        prop_assert_eq!(&one[..], &out[dims..2 * dims]);
    }
    match trajectory.checked_cost() {
        Ok(cost) => prop_assert!(cost.is_nan() || (cost.is_finite() && cost >= 0.0)),
        Err(error) => prop_assert_eq!(error.argument.as_str(), "duration"),
    }
    Ok(())
}

proptest! {
    #![proptest_config(seeded(512, 0x1A7A_0001))]

    #[test]
    fn rest_to_rest_never_panics(
        start in positions(), end in positions(), start_time in raw(), duration in raw_positive(),
        order in 0usize..110,
    ) {
        let movement = Movement { start: &start, end: &end, start_time, duration };
        check(minimum_effort::rest_to_rest(movement, order))?;
    }

    #[test]
    fn boundary_states_never_panic(
        start in positions(), end in positions(), start_time in raw(), duration in raw_positive(),
        order in 0usize..26,
        initial in prop::collection::vec(prop::collection::vec(raw(), 0..3), 0..4),
        final_ in prop::collection::vec(prop::collection::vec(raw(), 0..3), 0..4),
    ) {
        let movement = Movement { start: &start, end: &end, start_time, duration };
        check(minimum_effort::with_boundary_states(movement, order, &initial, &final_))?;
    }

    #[test]
    fn fractional_and_beta_never_panic(
        start in positions(), end in positions(), start_time in raw(), duration in raw_positive(),
        order in prop_oneof![raw(), 1.0f64..101.0], a in prop_oneof![raw(), 1.0f64..101.0],
        b in prop_oneof![raw(), 1.0f64..101.0],
    ) {
        let movement = Movement { start: &start, end: &end, start_time, duration };
        check(minimum_effort::fractional(movement, order))?;
        check(minimum_effort::beta(movement, a, b))?;
    }

    #[test]
    fn minimum_time_never_panics(
        start in positions(), end in positions(), start_time in raw(), order in 0usize..34,
        bounds in prop::collection::vec(raw_positive(), 0..4), duration in raw_positive(),
        scalar in (raw(), raw(), raw_positive()),
    ) {
        let planned = |limit| minimum_time::plan(&start, &end, start_time, order, limit).map(|p| p.trajectory);
        check(planned(Limit::MaxControl(&bounds)))?;
        check(planned(Limit::Duration(duration)))?;
        check(minimum_time::plan_scalar(scalar.0, scalar.1, start_time, order, scalar.2))?;
    }

    #[test]
    fn piecewise_controls_never_panic(
        start in positions(), end in positions(), start_time in raw(), duration in raw_positive(),
        order in 0usize..34, cost_order in 0usize..6,
        breakpoints in prop::collection::vec(prop_oneof![raw(), 0.0f64..1.0], 0..5),
        controls in prop::collection::vec(raw(), 0..5),
        regular in any::<bool>(), exact in any::<bool>(),
    ) {
        let dims = start.len();
        let axis = if exact {
            AxisControl::MinimumTime
        } else if regular {
            // A well-formed control of the right length, values raw.
            let k = controls.len().max(1);
            let breakpoints = (0..=k).map(|i| i as f64 / k as f64).collect();
            let controls = (0..k).map(|i| controls.get(i).copied().unwrap_or(1.0)).collect();
            AxisControl::Piecewise { breakpoints, controls }
        } else {
            AxisControl::Piecewise { breakpoints: breakpoints.clone(), controls: controls.clone() }
        };
        let axes = vec![axis; dims];
        check(minimum_time::piecewise_control_trajectory(&start, &end, start_time, duration, order, &axes, cost_order))?;
    }
}

proptest! {
    #![proptest_config(seeded(512, 0x1A7A_0002))]

    /// `request::plan_rest_to_rest` of slices is `plan_minimum_effort` of the same request:
    /// the same error (kind, argument, message), or the same samples bit for bit.
    #[test]
    fn rest_to_rest_slices_plan_as_the_request(
        start in positions(), end in positions(), start_time in raw(), duration in raw_positive(),
        order in prop_oneof![(0usize..110).prop_map(|n| n as f64), raw(), 1.0f64..101.0],
    ) {
        use reachplan_core::request::{self, EffortRequest, Entry, Order, State, Values};
        let values = |v: &[f64]| if v.len() == 1 { Values::scalar(v[0]) } else { Values::vector(v) };
        let given = EffortRequest {
            start: Entry::Value(values(&start)),
            end: Entry::Value(values(&end)),
            duration,
            order: Order::Real(order),
            initial: State::AtRest,
            final_: State::AtRest,
            start_time,
        };
        let from_slices = request::plan_rest_to_rest(&start, &end, duration, Order::Real(order), start_time);
        if start.len() != end.len() && (start.len() == 1 || end.len() == 1) {
            // A request broadcasts a number to the other position's axes; slices must agree.
            prop_assert!(from_slices.is_err());
            return Ok(());
        }
        match (from_slices, request::plan_minimum_effort(&given)) {
            (Err(a), Err(b)) => {
                prop_assert_eq!(a.kind, b.kind);
                prop_assert_eq!(&a.argument, &b.argument);
                prop_assert_eq!(a.message(), b.message());
            }
            (Ok(a), Ok(b)) => {
                prop_assert_eq!(a.order, b.order);
                prop_assert_eq!(a.scalar, b.scalar);
                let dims = a.trajectory.dims();
                prop_assert_eq!(dims, b.trajectory.dims());
                let (t0, t1) = (a.trajectory.start_time(), a.trajectory.end_time());
                let times = [t0, 0.5 * (t0 + t1), t1, f64::NAN];
                for nu in 0..=2 {
                    let (mut x, mut y) = (vec![0.0; times.len() * dims], vec![0.0; times.len() * dims]);
                    let (ra, rb) = (a.trajectory.evaluate(&times, nu, &mut x), b.trajectory.evaluate(&times, nu, &mut y));
                    prop_assert_eq!(ra.is_ok(), rb.is_ok());
                    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                    prop_assert_eq!(bits(&x), bits(&y));
                }
            }
            (a, b) => prop_assert!(false, "slices {:?} but request {:?}", a.map(|p| p.order), b.map(|p| p.order)),
        }
    }
}

//! No panic on any input, through the whole public API: every planner (minimum effort with
//! every kind of boundary entry, via points, Beta, minimum time, bounded effort, batches,
//! superposition, target jumps), every evaluator (into slices of any length, at any time, of
//! any derivative order) and the fitting kernels that return a `Result`, fed arbitrary float64
//! (NaN, +-inf, 0, -0, negatives, subnormals, 1e308), wrong lengths, empty slices and
//! out-of-range orders, return `Ok` or `Err` and never panic (`std::panic::catch_unwind`
//! around every call). docs/accuracy.md, "Numerical contract"; the finiteness of what is
//! returned is `planner_inputs.rs`'s subject.
//!
//! Fixed seeds, no failure persistence (the same cases on every machine, nothing written into
//! the tree); case counts are kept small (the whole file runs in a few seconds).

use proptest::prelude::*;
mod common;
use common::seeded;
use reachplan_core::bernstein::{self, Bernstein};
use reachplan_core::beta_profile::{self, BetaProfile};
use reachplan_core::boundary::{self, BatchEntry, BatchInput, BatchOutput, BatchPlan, BatchRequest, Kind, MatrixWeight, Side};
use reachplan_core::bounded_effort::{self, BoundedEffortRequest};
use reachplan_core::fitting::{self, DisplacementLimits, SpeedOperator, SubmovementKernel, Superposition};
use reachplan_core::minimum_effort::{self, Movement};
use reachplan_core::minimum_time::{self, PiecewiseControl};
use reachplan_core::profile::NormalizedProfile;
use reachplan_core::request::{self, EffortRequest, Entry, Order, State, Values, Weight, WeightedState};
use reachplan_core::superposition;
use reachplan_core::trajectory::TimeMap;
use reachplan_core::via_points::{self, ViaRequest};
use reachplan_core::{peak, sampling, Trajectory};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Run `call` and fail the case if it panics (its result, Ok or Err, is returned).
fn no_panic<T>(what: &str, call: impl FnOnce() -> T) -> std::result::Result<T, TestCaseError> {
    catch_unwind(AssertUnwindSafe(call)).map_err(|_| TestCaseError::fail(format!("{what} panicked")))
}

/// Keep a result, so that the optimiser cannot drop a call whose result is unused.
fn keep<T>(value: T) {
    std::hint::black_box(value);
}

/// Any float64, with the special values and the edges of the range drawn often.
fn raw() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -10.0f64..10.0,
        1 => any::<f64>(),
        2 => prop_oneof![
            Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY), Just(0.0), Just(-0.0),
            Just(f64::MAX), Just(-f64::MAX), Just(f64::MIN_POSITIVE), Just(5e-324), Just(1e17), Just(1.0),
        ],
        1 => 1e290f64..1e308,
        1 => 1e-310f64..1e-290,
    ]
}

/// A positive number across the whole range (durations, bounds), sometimes not positive.
fn raw_positive() -> impl Strategy<Value = f64> {
    prop_oneof![4 => (-300.0f64..300.0).prop_map(|e| 10f64.powf(e)), 1 => 0.05f64..5.0, 1 => raw()]
}

/// Usually a number of moderate size, sometimes any float64: a request with several
/// numbers is then often valid (and planned, and evaluated) and often not.
fn value() -> impl Strategy<Value = f64> {
    prop_oneof![12 => -2.0f64..2.0, 1 => raw()]
}

/// Usually a moderate positive number (durations, bounds, weights), sometimes any float64.
fn positive() -> impl Strategy<Value = f64> {
    prop_oneof![12 => 0.1f64..3.0, 1 => raw_positive()]
}

/// Lengths 0..=max (axes, entries, samples), usually 1.
fn numbers(max: usize) -> impl Strategy<Value = Vec<f64>> {
    prop_oneof![6 => prop::collection::vec(value(), 1..=1), 2 => prop::collection::vec(value(), 0..=max), 1 => prop::collection::vec(raw(), 0..=max)]
}

/// An order: usually within the models' ranges, sometimes at their edges or far outside.
fn order() -> impl Strategy<Value = usize> {
    prop_oneof![12 => 1usize..7, 1 => 0usize..1, 1 => 7usize..40, 1 => prop_oneof![Just(100usize), Just(101), Just(usize::MAX), Just(1 << 40)]]
}

/// A derivative order for an evaluation.
fn nu() -> impl Strategy<Value = usize> {
    prop_oneof![6 => 0usize..6, 1 => 6usize..40, 1 => prop_oneof![Just(usize::MAX), Just(1 << 32)]]
}

/// `Values` of any shape, including the malformed ones its public fields allow (a broadcast
/// with no number or several numbers).
fn values() -> impl Strategy<Value = Values> {
    prop_oneof![
        8 => value().prop_map(Values::scalar),
        2 => numbers(4).prop_map(|v| Values::vector(&v)),
        1 => (numbers(3), any::<bool>()).prop_map(|(v, broadcast)| Values { values: v.into_iter().collect(), broadcast }),
    ]
}

fn weight() -> impl Strategy<Value = Weight> {
    prop_oneof![positive().prop_map(Weight::Physical), positive().prop_map(Weight::Normalized)]
}

fn entry() -> impl Strategy<Value = Entry> {
    prop_oneof![
        6 => values().prop_map(Entry::Value),
        2 => Just(Entry::Natural),
        2 => (values(), weight()).prop_map(|(target, weight)| Entry::Weighted { target, weight }),
    ]
}

fn state() -> impl Strategy<Value = State> {
    prop_oneof![
        4 => Just(State::AtRest),
        4 => prop::collection::vec(entry(), 0..4).prop_map(State::Entries),
        1 => (prop::collection::vec(0usize..3, 1..3), prop::collection::vec(values(), 1..3), prop::collection::vec(0.0f64..2.0, 1..5), any::<bool>())
            .prop_map(|(orders, targets, matrix, normalized)| State::Matrix(WeightedState { orders, targets, matrix, normalized })),
    ]
}

fn effort_order() -> impl Strategy<Value = Order> {
    prop_oneof![6 => order().prop_map(Order::Integer), 1 => raw().prop_map(Order::Real), 1 => (1.0f64..12.0).prop_map(Order::Real)]
}

fn effort_request() -> impl Strategy<Value = EffortRequest> {
    (entry(), entry(), positive(), effort_order(), state(), state(), value()).prop_map(
        |(start, end, duration, order, initial, final_, start_time)| EffortRequest { start, end, duration, order, initial, final_, start_time },
    )
}

/// Evaluate a trajectory every way the API allows, into correct and wrong buffers, at any
/// times and derivative orders, and read its cost, peak and per-axis views.
fn exercise(trajectory: &Trajectory, times: &[f64], nu: usize, wrong: usize) -> std::result::Result<(), TestCaseError> {
    let dims = trajectory.dims();
    no_panic("evaluation", || {
        let mut out = vec![0.0; times.len() * dims];
        keep(trajectory.evaluate(times, nu, &mut out));
        keep(trajectory.evaluate_new(times, nu, &mut out));
        keep(trajectory.evaluate(times, nu.min(3), &mut out));
        let mut bad = vec![0.0; wrong];
        keep(trajectory.evaluate(times, nu, &mut bad));
        keep(trajectory.evaluate_new(times, nu, &mut bad));
        keep(trajectory.evaluate_at(times.first().copied().unwrap_or(0.5), nu, &mut bad));
        let mut one = vec![0.0; dims];
        for t in times.iter().chain(&[trajectory.start_time(), trajectory.end_time(), f64::NAN]) {
            keep(trajectory.evaluate_at(*t, nu, &mut one));
        }
        keep(trajectory.check_derivative(nu));
        keep((trajectory.cost(), trajectory.checked_cost()));
        for d in 0..dims {
            keep(trajectory.axis_trajectory(d).and_then(|axis| axis.evaluate_at(trajectory.start_time(), nu, &mut one[..1])));
        }
    })?;
    // The normalised profiles themselves, at any s (also outside [0, 1]) and any time map,
    // into outputs longer and shorter than the input (as many samples as both hold).
    no_panic("profile evaluation", || {
        let map = TimeMap {
            start: times.first().copied().unwrap_or(0.0),
            end: times.last().copied().unwrap_or(1.0),
            inverse_duration: times.get(1).copied().unwrap_or(1.0),
            scale: times.get(2).copied().unwrap_or(1.0),
            offset: 0.0,
            zero_outside: wrong % 2 == 0,
            stream: wrong % 3 == 0,
        };
        for profile in trajectory.profiles() {
            keep((profile.derivative_bound(nu), profile.max_derivative()));
            for s in times {
                keep(profile.evaluate(*s, nu));
            }
            for length in [times.len(), wrong, times.len() + wrong] {
                let mut out = vec![0.0; length];
                profile.evaluate_slice(times, nu, &mut out);
                profile.evaluate_mapped(times, nu, &map, &mut out);
                profile.evaluate_mapped(times, nu, &TimeMap::NORMALIZED, &mut out);
            }
        }
    })?;
    Ok(())
}

/// Peak speeds cost 4097 evaluations or more: only for some cases.
fn peak_of(trajectory: &Trajectory) -> std::result::Result<(), TestCaseError> {
    no_panic("peak_speed", || peak::peak_speed(trajectory).map(|_| ()))?.ok();
    Ok(())
}

proptest! {
    #![proptest_config(seeded(256, 0x0_5AFE_0001))]

    #[test]
    fn minimum_effort_requests_never_panic(
        request in effort_request(), times in numbers(4), nu in nu(), wrong in 0usize..5, peak in 0u8..8,
    ) {
        let plan = no_panic("plan_minimum_effort", || request::plan_minimum_effort(&request))?;
        if let Ok(plan) = plan {
            exercise(&plan.trajectory, &times, nu, wrong)?;
            if peak == 0 {
                peak_of(&plan.trajectory)?;
            }
        }
    }

    #[test]
    fn movements_never_panic(
        start in numbers(3), end in numbers(3), start_time in value(), duration in positive(),
        order in order(), real in prop_oneof![value(), 1.0f64..12.0], a in prop_oneof![value(), 1.0f64..12.0], b in prop_oneof![value(), 1.0f64..12.0],
        initial in prop::collection::vec(numbers(3), 0..4), final_ in prop::collection::vec(numbers(3), 0..4),
        times in numbers(4), nu in nu(),
    ) {
        let movement = Movement { start: &start, end: &end, start_time, duration };
        let planned = no_panic("minimum_effort planners", || [
            minimum_effort::rest_to_rest(movement, order),
            minimum_effort::with_boundary_states(movement, order, &initial, &final_),
            minimum_effort::fractional(movement, real),
            minimum_effort::beta(movement, a, b),
            minimum_effort::beta(movement, 1.0 + a.abs() % 9.0, 1.0 + b.abs() % 9.0),
        ])?;
        for trajectory in planned.iter().flatten() {
            exercise(trajectory, &times, nu, 1)?;
        }
        no_panic("profiles and checks", || {
            keep(minimum_effort::rest_to_rest_profile(order));
            keep(minimum_effort::require_order(order));
            keep(minimum_effort::integer_order(real));
            keep((movement.check(), movement.squared_distance()));
            if let Ok(profile) = BetaProfile::new(a, b) {
                keep((profile.peak_density(), profile.beta()));
                let mut out = vec![0.0; times.len()];
                profile.evaluate_slice(&times, nu, &mut out);
                keep(profile.evaluate(a, nu));
            }
            keep(sampling::sample_times(start_time, duration, real));
        })?;
    }

    #[test]
    fn via_point_requests_never_panic(
        request in effort_request(), via in prop::option::weighted(0.9, prop_oneof![4 => prop::collection::vec(values(), 1..4), 1 => prop::collection::vec(values(), 0..1)]),
        fractions in prop::option::of(prop::collection::vec(prop_oneof![9 => 0.0f64..1.0, 1 => raw()], 0..4)),
        small in any::<bool>(), matching in prop::bool::weighted(0.8), times in numbers(3), nu in nu(),
    ) {
        let mut effort = request;
        // Passage times mostly one per via point, inside the movement (a fraction of it) and
        // sorted; sometimes anything.
        let count = via.as_ref().map_or(0, Vec::len);
        let via_times = fractions.map(|mut f| {
            if matching {
                f.resize(count, 0.5);
                f.sort_by(f64::total_cmp);
            }
            f.iter().map(|x| if (0.0..=1.0).contains(x) { effort.start_time + x * effort.duration } else { *x }).collect()
        });
        if small {
            // Orders whose via-point plans succeed often enough to evaluate them.
            effort.order = Order::Integer(1 + effort.duration.to_bits() as usize % 4);
        }
        let request = ViaRequest { effort, via, via_times };
        let plan = no_panic("plan_via_points", || via_points::plan_via_points(&request))?;
        if let Ok(plan) = plan {
            exercise(&plan.trajectory, &times, nu, 0)?;
        }
    }

    #[test]
    fn minimum_time_never_panics(
        start in values(), end in values(), order in order(), bound in prop::option::of(values()),
        duration in prop::option::of(positive()), start_time in value(), real in value(),
        breakpoints in numbers(5), controls in numbers(5), times in numbers(3), nu in nu(), cost_order in order(),
    ) {
        let orders = [Order::Integer(order), Order::Real(real)];
        for order in orders {
            let plan = no_panic("plan_minimum_time", || request::plan_minimum_time(&start, &end, order, bound.as_ref(), duration, start_time))?;
            if let Ok(plan) = plan {
                exercise(&plan.trajectory, &times, nu, 2)?;
            }
        }
        no_panic("minimum-time kernels", || {
            keep(minimum_time::switch_fractions(order));
            keep(minimum_time::minimum_time_profile(order));
            keep(minimum_time::require_minimum_time_order(order));
            keep(minimum_time::minimum_duration(order, real, start_time));
            keep(minimum_time::smallest_bound(order, real, start_time));
            keep(minimum_time::normalized_control(order));
            if let Ok(control) = PiecewiseControl::from_controls(order, &breakpoints, &controls) {
                keep(control.integral_of_squared_derivative(cost_order));
                let mut out = vec![0.0; times.len()];
                control.evaluate_slice(&times, nu, &mut out);
            }
            let axes = vec![minimum_time::AxisControl::Piecewise { breakpoints: breakpoints.clone(), controls: controls.clone() }];
            keep(minimum_time::piecewise_control_trajectory(&[0.0], &[1.0], 0.0, 1.0, order, &axes, cost_order));
        })?;
    }
}

proptest! {
    #![proptest_config(seeded(96, 0x0_5AFE_0002))]

    #[test]
    fn bounded_effort_never_panics(
        start in prop_oneof![6 => prop::collection::vec(value(), 1..=2), 1 => numbers(2)], end in numbers(2), start_time in value(),
        factor in prop_oneof![4 => 1.0f64..4.0, 1 => Just(1.0), 1 => raw_positive()],
        order in prop_oneof![6 => 2usize..5, 1 => order()], cost_order in prop_oneof![4 => Just(None), 1 => prop::option::of(order())],
        max_control in prop_oneof![4 => prop::collection::vec(positive(), 1..=1), 1 => numbers(3)],
        intervals in prop_oneof![3 => 8usize..64, 1 => 0usize..8, 1 => prop_oneof![Just(usize::MAX), Just(100_001usize)]],
        times in numbers(3), nu in nu(), same_axes in prop::bool::weighted(0.85),
    ) {
        let mut end = end;
        if same_axes {
            end.resize(start.len(), 1.0);
        }
        // A duration of `factor` times the minimum time (eq. 42) of the slowest axis.
        let minimum = start.iter().zip(&end).enumerate().map(|(d, (a, b))| {
            let bound = max_control.get(d).or(max_control.first()).copied().unwrap_or(1.0);
            minimum_time::minimum_duration(order.min(40), (b - a).abs(), bound)
        }).fold(0.0, f64::max);
        let duration = if factor < 1.0 || !minimum.is_finite() || minimum == 0.0 { factor } else { factor * minimum };
        let request = BoundedEffortRequest {
            start: &start, end: &end, start_time, duration, order, cost_order, max_control: &max_control, intervals,
        };
        let plan = no_panic("bounded_effort::plan", || bounded_effort::plan(&request))?;
        if let Ok(plan) = plan {
            exercise(&plan.trajectory, &times, nu, 0)?;
        }
    }
}

fn batch_entry<'a>(values: &'a [f64], weights: &'a [f64], kind: u8, normalized: bool) -> BatchEntry<'a> {
    match kind % 3 {
        0 => BatchEntry::Value(values),
        1 => BatchEntry::Natural,
        _ => BatchEntry::Weighted { target: values, weight: weights, normalized },
    }
}

proptest! {
    #![proptest_config(seeded(192, 0x0_5AFE_0003))]

    #[test]
    fn batches_never_panic(
        order in order(), durations in prop_oneof![4 => prop::collection::vec(positive(), 1..3), 1 => numbers(3)], start_times in numbers(3),
        data in prop::collection::vec((numbers(3), numbers(3), any::<u8>(), any::<bool>()), 0..6),
        split in 0usize..6, times in numbers(4), nu in nu(), degree in order(), fractions in numbers(3),
        coefficients in numbers(8), start_length in 0usize..3, cost_length in 0usize..3,
    ) {
        let entries: Vec<BatchEntry> = data.iter().map(|(v, w, kind, normalized)| batch_entry(v, w, *kind, *normalized)).collect();
        let split = split.min(entries.len());
        let request = BatchRequest {
            order, durations: &durations, start_times: &start_times,
            entries: [entries[..split].to_vec(), entries[split..].to_vec()],
        };
        let plan = no_panic("plan_batch_request", || boundary::plan_batch_request(&request))?;
        if let Ok(plan) = plan {
            no_panic("evaluate_batch_at", || boundary::evaluate_batch_at(&plan, &times, nu).map(|_| ()))?.ok();
        }
        // A plan put together by hand (its fields are public), consistent or not.
        let plan = BatchPlan {
            order: degree,
            output: BatchOutput { coefficients: coefficients.clone(), cost: vec![0.0; cost_length], condition: vec![1.0] },
            durations: durations.clone(),
            start_times: start_times[..start_length.min(start_times.len())].to_vec(),
            weights: Vec::new(),
        };
        no_panic("evaluate_batch_at (assembled plan)", || boundary::evaluate_batch_at(&plan, &times, nu).map(|_| ()))?.ok();
        no_panic("evaluate_batch", || boundary::evaluate_batch(&coefficients, degree, &durations, &fractions, nu).map(|_| ()))?.ok();
        // The flat batch input.
        let kinds: Vec<Kind> = data.iter().map(|(_, _, kind, _)| [Kind::Fixed, Kind::Natural, Kind::Weighted][*kind as usize % 3]).collect();
        let values: Vec<&[f64]> = data.iter().map(|(v, _, _, _)| v.as_slice()).collect();
        let weights: Vec<&[f64]> = data.iter().map(|(_, w, _, _)| w.as_slice()).collect();
        let input = BatchInput {
            order,
            kinds: [&kinds[..split], &kinds[split..]],
            durations: &durations,
            values: [&values[..split], &values[split..]],
            weights: [&weights[..split], &weights[split..]],
        };
        no_panic("plan_batch", || boundary::plan_batch(&input).map(|_| ()))?.ok();
        no_panic("weight checks", || {
            keep(boundary::convert_weights(&coefficients, order, degree, &durations, nu % 2 == 0));
            let matrix = MatrixWeight { orders: (0..split).map(|i| i * degree.min(3)).collect(), weight: coefficients.clone() };
            keep(boundary::check_matrix_weight(Side::Start, &matrix, order));
            keep(boundary::normalized_weight(fractions.first().copied().unwrap_or(1.0), order, degree, 1.0));
            keep(boundary::physical_weight(fractions.first().copied().unwrap_or(1.0), order, degree, 1.0));
            let state = WeightedState { orders: matrix.orders.clone(), targets: vec![Values::scalar(0.0); split], matrix: coefficients.clone(), normalized: false };
            keep(boundary::check_weighted_state(&state));
        })?;
    }

    #[test]
    fn superposition_and_target_jumps_never_panic(
        start in values(), first in values(), second in values(), duration in positive(), jump_time in prop_oneof![0.0f64..0.5, raw()],
        order in order(), delay in prop_oneof![0.0f64..0.5, raw()], second_duration in prop::option::of(positive()),
        parts in prop::collection::vec((numbers(2), numbers(2), value(), positive(), 0usize..6), 0..4),
        times in numbers(3), nu in nu(),
    ) {
        let jump = no_panic("target_jump", || superposition::target_jump(&start, &first, &second, duration, jump_time, order, delay, second_duration))?;
        if let Ok((trajectory, _)) = jump {
            exercise(&trajectory, &times, nu, 0)?;
        }
        let planned: Vec<Trajectory> = parts
            .iter()
            .filter_map(|(a, b, t0, duration, n)| {
                minimum_effort::rest_to_rest(Movement { start: a, end: b, start_time: *t0, duration: *duration }, *n).ok()
            })
            .collect();
        let sum = no_panic("superpose", || superposition::superpose(&planned))?;
        if let Ok(trajectory) = sum {
            exercise(&trajectory, &times, nu, 1)?;
        }
    }

    #[test]
    fn fitting_kernels_never_panic(
        kernel in prop_oneof![Just("minimum_jerk"), Just("beta"), Just("lognormal"), Just("")],
        dims in 0usize..3, count in 0usize..3, time in numbers(8), params in numbers(12), nu in nu(),
        s in numbers(4), a in prop_oneof![value(), 1.0f64..6.0], b in prop_oneof![value(), 1.0f64..6.0],
        sos in numbers(13), columns in 4usize..8, pad in 0usize..4,
        values in numbers(6), amplitude in value(), duration in positive(), limit in numbers(3),
    ) {
        no_panic("fitting kernels", || {
            keep(SubmovementKernel::from_name(kernel));
            if let Ok(kernel) = SubmovementKernel::from_name(kernel) {
                if let Ok(layout) = Superposition::new(kernel, dims, count) {
                    keep(layout.evaluate(&time, &params, nu));
                    let (mut value, mut jacobian) = (vec![0.0; time.len() * dims], vec![0.0; params.len() * time.len() * dims]);
                    keep(layout.position_jacobian(&time, &params, &mut value, &mut jacobian));
                    keep(layout.position_jacobian(&time, &params, &mut value[..0], &mut jacobian));
                    keep(layout.peaks(&params));
                    keep(layout.full_parameters(&params, &values));
                    let limits = DisplacementLimits { limit: &limit, weight: amplitude };
                    keep(layout.project(&time, &values, &params, Some(limits)));
                    keep(layout.project(&time, &values, &params, None));
                }
            }
            let mut out = vec![0.0; s.len()];
            keep(fitting::beta_position_profile(&s, a, b, &mut out));
            keep(fitting::beta_position_profile(&s, a, b, &mut out[..0]));
            let operator = SpeedOperator::from_rows(pad % 2 == 0, &sos, columns, pad).ok();
            let mut buffer = Vec::new();
            keep(fitting::beta_speed_processed(&time, a, duration, amplitude, 1.0 + a.abs() % 5.0, b, operator.as_ref(), &mut buffer));
            let (mut value, mut jacobian) = (vec![0.0; time.len()], vec![0.0; 5 * time.len()]);
            keep(fitting::beta_speed_profile(&time, a, duration, amplitude, 2.0, 3.0, &mut value, &mut jacobian));
            keep(fitting::beta_speed_profile(&time, a, duration, amplitude, 2.0, 3.0, &mut value[..0], &mut jacobian));
            let shape = fitting::BetaShape::from_model("beta");
            if let Ok(shape) = shape {
                let free: Vec<usize> = (0..columns.min(shape.parameter_count())).collect();
                let problem = fitting::BetaSpeedProblem::new(time.clone(), values.clone(), None, operator.clone(), params.clone(), free, shape, pad == 0);
                if let Ok(mut problem) = problem {
                    keep(problem.evaluate(&s));
                    keep((problem.residual(), problem.jacobian().len()));
                }
            }
        })?;
    }
}

proptest! {
    #![proptest_config(seeded(256, 0x0_5AFE_0004))]

    /// The public polynomial kernels, with any coefficients (none included), any s and
    /// outputs of any length.
    #[test]
    fn bernstein_kernels_never_panic(
        coefficients in prop_oneof![numbers(8), prop::collection::vec(raw(), 0..24)], initial in numbers(6), final_ in numbers(6),
        s in numbers(9), nu in nu(), length in 0usize..12, a in 0usize..12, b in 0usize..12,
        map in (value(), value(), raw(), raw(), raw(), any::<bool>(), any::<bool>()),
    ) {
        let map = TimeMap { start: map.0, end: map.1, inverse_duration: map.2, scale: map.3, offset: map.4, zero_outside: map.5, stream: map.6 };
        no_panic("Bernstein kernels", || {
            for p in [
                Bernstein::new(coefficients.clone()),
                Bernstein::from_float(coefficients.clone()),
                Bernstein::from_endpoint_derivatives(&initial, &final_),
                beta_profile::integer_beta_bernstein(a, b),
            ] {
                keep((p.degree(), p.derivative_coefficients(nu), p.derivative_bound(nu), p.scaled_derivative(nu)));
                keep((p.integral_of_squared_derivative(nu.min(40)), p.integral_of_squared_derivative_float(nu.min(40))));
                for x in &s {
                    keep(p.evaluate(*x, nu));
                }
                let mut out = vec![0.0; length];
                p.evaluate_slice(&s, nu, &mut out);
                p.evaluate_mapped(&s, nu, &map, &mut out);
            }
            let mut out = vec![0.0; length];
            for x in &s {
                keep(bernstein::scaled_horner(&coefficients, *x));
            }
            bernstein::scaled_horner_slice(&coefficients, &s, &mut out);
            bernstein::scaled_horner_affine_slice(&coefficients, &s, &map, &mut out);
            bernstein::scaled_horner_piece_slice(&coefficients, &s, &map, &TimeMap::NORMALIZED, &mut out);
        })?;
    }
}

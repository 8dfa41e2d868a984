//! reachplan-core: the model mathematics and evaluation kernels of reachplan.
//!
//! Plans the human-like reaching movements of Svinin, Yamamoto and Goncharenko, "Simple
//! Models in Trajectory Planning of Human-Like Reaching Movements", with the corrections of
//! the repository's `docs/corrections.md`, and evaluates them over whole arrays. Pure Rust: it
//! knows nothing about Python; the Python package, and any other front-end, converts its
//! arguments to the plain values below and calls the same functions, which check everything.
//!
//! Notation (the repository's `docs/notation.md`): `s = (t - start_time) / duration` is
//! normalised time, `n` the order of the integrator `x^(n) = u`, `N = 2n - 1` the degree of
//! the minimum-effort polynomial, `L = end - start` the distance per axis, `x^(nu)` the nu-th
//! time derivative. Times are in seconds, positions in any length unit (the unit of `start`
//! and `end`), derivatives in that unit per s^nu.
//!
//! # Models and their entry points
//!
//! | model | entry point | result |
//! |---|---|---|
//! | minimum effort `1/2 int (x^(n))^2 dt`: integer and real orders, boundary states, natural and weighted boundary conditions (paper Sections II, III) | [`request::plan_minimum_effort`] with an [`request::EffortRequest`] | [`request::EffortPlan`] |
//! | minimum effort through via points, at given or optimal passage times | [`via_points::plan_via_points`] with a [`via_points::ViaRequest`] | [`via_points::ViaPlan`] |
//! | Beta profile `I_s(a, b)` (eq. 17) | [`minimum_effort::beta`] with a [`minimum_effort::Movement`] | [`Trajectory`] |
//! | minimum time under a bound on `|x^(n)|` (Section IV) | [`request::plan_minimum_time`] | [`request::MinimumTimePlan`] |
//! | minimum effort under a bound on `|x^(n)|` (Section IV, comment 3) | [`bounded_effort::plan`] with a [`bounded_effort::BoundedEffortRequest`] | [`bounded_effort::BoundedEffort`] |
//! | many 1-D plans of one structure | [`boundary::plan_batch_request`], [`boundary::evaluate_batch_at`] | [`boundary::BatchPlan`] |
//! | sums of movements, the double-step (target jump) model | [`superposition::superpose`], [`superposition::target_jump`] | [`Trajectory`] |
//!
//! Lower-level planners of one model each ([`minimum_effort::rest_to_rest`],
//! [`minimum_effort::with_boundary_states`], [`minimum_effort::fractional`],
//! [`minimum_time::plan`]) take plain slices; the kernels below them ([`bernstein`],
//! [`numerics`], [`profile`]) are public for tests and front-ends that need them.
//!
//! # Evaluation
//!
//! Every plan is an immutable [`Trajectory`], a function of time: [`Trajectory::evaluate`]
//! writes the nu-th derivative at every time of a slice into an output slice laid out
//! row-major `(t.len(), dims)`; [`Trajectory::evaluate_at`] does one time. Outside
//! `[start_time, end_time]` a trajectory holds its boundary state (positions stay at the
//! nearest end, derivatives are +0.0), a NaN time gives NaN, and no output is -0.0.
//! [`sampling::sample_times`] makes a time grid at a rate, [`peak::peak_speed`] finds the
//! largest speed.
//!
//! # Numerical contract
//!
//! Every planner checks its raw arguments itself; float64 results are accurate to the
//! tolerances of the repository's `docs/accuracy.md` over the input ranges listed there (for
//! example positions of rest-to-rest movements to 1e-14 of the distance up to order 100,
//! derivatives to 1e-13 of their largest value). Where a request is well posed but float64
//! cannot meet that contract the call fails with [`ErrorKind::IllConditioned`] instead of
//! returning inaccurate values. No public planner or evaluator panics on any input (property
//! tests `tests/no_panics.rs` and `tests/planner_inputs.rs`).
//!
//! # Errors
//!
//! Every fallible function returns [`Result`]: a [`CoreError`] names the `argument`, the
//! `requirement` it breaks and the `value` received, and [`CoreError::message`] reads
//! "`argument` must be `requirement`, got `value`". [`ErrorKind`] says which kind of failure
//! it is (invalid argument, ill posed, ill conditioned, infeasible, too large); a front-end
//! maps kinds to its own error classes and shows the message.
//!
//! # Examples
//!
//! Minimum jerk (order 3) from 0 to 0.3 in 0.5 s, and the fractional order 2.5:
//!
//! ```
//! use reachplan_core::request::{self, EffortKind, EffortRequest, Entry, Order, State, Values};
//!
//! let mut request = EffortRequest {
//!     start: Entry::Value(Values::scalar(0.0)),
//!     end: Entry::Value(Values::scalar(0.3)),
//!     duration: 0.5,
//!     order: Order::Integer(3),
//!     initial: State::AtRest,
//!     final_: State::AtRest,
//!     start_time: 0.0,
//! };
//! let plan = request::plan_minimum_effort(&request)?;
//! assert_eq!(plan.kind, EffortKind::RestToRest);
//! let reach = &plan.trajectory;
//! let mut velocity = [0.0];
//! reach.evaluate_at(0.25, 1, &mut velocity)?;
//! // Peak velocity of minimum jerk: 15/8 L / T (eq. 25).
//! assert!((velocity[0] - 15.0 / 8.0 * 0.3 / 0.5).abs() < 1e-14);
//! // Cost 1/2 L^2 T^(1-2n) (2n-1)! (2n-2)! / ((n-1)!)^2 = 1/2 0.09 0.5^-5 720.
//! assert!((reach.checked_cost()? / (0.5 * 0.09 * 32.0 * 720.0) - 1.0).abs() < 1e-13);
//!
//! // A real order: the profile I_s(2.5, 2.5) (docs/notation.md), symmetric about T / 2.
//! request.order = Order::Real(2.5);
//! let fractional = request::plan_minimum_effort(&request)?;
//! assert_eq!(fractional.kind, EffortKind::Fractional);
//! let mut middle = [0.0];
//! fractional.trajectory.evaluate_at(0.25, 0, &mut middle)?;
//! assert!((middle[0] - 0.15).abs() < 1e-14);
//! # Ok::<(), reachplan_core::CoreError>(())
//! ```
//!
//! Boundary states (eq. 5): a 2-D minimum-jerk movement that starts with a velocity and ends
//! at rest. `initial` and `final_` list the derivatives 1..n-1; a [`request::Values::scalar`]
//! applies to every axis, a [`request::Values::vector`] gives one number per axis:
//!
//! ```
//! use reachplan_core::request::{self, EffortKind, EffortRequest, Entry, Order, State, Values};
//!
//! let request = EffortRequest {
//!     start: Entry::Value(Values::vector(&[0.0, 0.0])),
//!     end: Entry::Value(Values::vector(&[0.2, 0.1])),
//!     duration: 0.8,
//!     order: Order::Integer(3),
//!     // Velocity (0.3, 0) m/s and acceleration 0 at the start; at rest at the end.
//!     initial: State::Entries(vec![Entry::Value(Values::vector(&[0.3, 0.0])), Entry::Value(Values::scalar(0.0))]),
//!     final_: State::AtRest,
//!     start_time: 1.0,
//! };
//! let plan = request::plan_minimum_effort(&request)?;
//! assert_eq!(plan.kind, EffortKind::BoundaryStates);
//! let mut velocity = [0.0; 2];
//! plan.trajectory.evaluate_at(1.0, 1, &mut velocity)?;
//! assert!((velocity[0] - 0.3).abs() < 1e-15 && velocity[1].abs() < 1e-15);
//! plan.trajectory.evaluate_at(1.8, 1, &mut velocity)?;
//! assert!(velocity.iter().all(|v| v.abs() < 1e-15));
//! # Ok::<(), reachplan_core::CoreError>(())
//! ```
//!
//! Natural and weighted boundary conditions (Section III, criterion 26): a [`request::Entry`]
//! is a value, [`request::Entry::Natural`] (free) or weighted (a soft penalty with a physical
//! or normalised weight). Eq. 30: minimum jerk with both accelerations weighted by
//! `wbar = 6` has the peak velocity `15 (wbar + 10) / (8 (wbar + 12)) L/T`; with the end's
//! velocity and acceleration natural the jerk vanishes at the end:
//!
//! ```
//! use reachplan_core::request::{self, EffortKind, EffortRequest, Entry, Order, State, Values, Weight};
//! use reachplan_core::request::NormalizedWeight;
//!
//! let at_rest = || Entry::Value(Values::scalar(0.0));
//! let soft = || Entry::Weighted { target: Values::scalar(0.0), weight: Weight::Normalized(6.0) };
//! let mut request = EffortRequest {
//!     start: Entry::Value(Values::scalar(0.0)),
//!     end: Entry::Value(Values::scalar(1.0)),
//!     duration: 1.0,
//!     order: Order::Integer(3),
//!     initial: State::Entries(vec![at_rest(), soft()]),
//!     final_: State::Entries(vec![at_rest(), soft()]),
//!     start_time: 0.0,
//! };
//! let plan = request::plan_minimum_effort(&request)?;
//! let mut velocity = [0.0];
//! plan.trajectory.evaluate_at(0.5, 1, &mut velocity)?;
//! assert!((velocity[0] - 15.0 * 16.0 / (8.0 * 18.0)).abs() < 1e-12);
//! let EffortKind::Conditions { weights, .. } = &plan.kind else { unreachable!() };
//! assert_eq!(weights[0], ("initial[1]".to_string(), NormalizedWeight::Entry(6.0)));
//!
//! request.initial = State::AtRest;
//! request.final_ = State::Entries(vec![Entry::Natural, Entry::Natural]);
//! let free_end = request::plan_minimum_effort(&request)?;
//! let mut jerk = [0.0];
//! free_end.trajectory.evaluate_at(1.0, 3, &mut jerk)?;
//! assert!(jerk[0].abs() < 1e-9);
//! # Ok::<(), reachplan_core::CoreError>(())
//! ```
//!
//! Via points (the repository's `docs/via-points.md`): the same request passes through
//! positions at given passage times, or at the optimal ones when `via_times` is `None`:
//!
//! ```
//! use reachplan_core::request::{EffortRequest, Entry, Order, State, Values};
//! use reachplan_core::via_points::{self, ViaRequest};
//!
//! let effort = EffortRequest {
//!     start: Entry::Value(Values::vector(&[0.0, 0.0])),
//!     end: Entry::Value(Values::vector(&[0.3, 0.0])),
//!     duration: 1.0,
//!     order: Order::Integer(3),
//!     initial: State::AtRest,
//!     final_: State::AtRest,
//!     start_time: 0.0,
//! };
//! let via = Some(vec![Values::vector(&[0.15, 0.1])]);
//! let given = via_points::plan_via_points(&ViaRequest { effort: effort.clone(), via: via.clone(), via_times: Some(vec![0.4]) })?;
//! let mut position = [0.0; 2];
//! given.trajectory.evaluate_at(0.4, 0, &mut position)?;
//! assert!((position[0] - 0.15).abs() < 1e-12 && (position[1] - 0.1).abs() < 1e-12);
//!
//! let optimal = via_points::plan_via_points(&ViaRequest { effort, via, via_times: None })?;
//! assert!(optimal.optimal_times);
//! // A symmetric via point is passed at the middle, and the optimum costs less.
//! assert!((optimal.via_times[0] - 0.5).abs() < 1e-6);
//! assert!(optimal.trajectory.cost() < given.trajectory.cost());
//! # Ok::<(), reachplan_core::CoreError>(())
//! ```
//!
//! The Beta profile `I_s(a, b)` (eq. 17) and its peak speed: `I_s(2, 3)` has the speed
//! `12 s (1 - s)^2 L/T`, largest at `s = 1/3` (16/9 L/T):
//!
//! ```
//! use reachplan_core::minimum_effort::{self, Movement};
//! use reachplan_core::peak::peak_speed;
//!
//! let movement = Movement { start: &[0.0], end: &[2.0], start_time: 0.0, duration: 0.5 };
//! let skewed = minimum_effort::beta(movement, 2.0, 3.0)?;
//! let (time, speed) = peak_speed(&skewed)?;
//! assert!((time - 0.5 / 3.0).abs() < 1e-9);
//! assert!((speed - 16.0 / 9.0 * 2.0 / 0.5).abs() < 1e-12);
//! # Ok::<(), reachplan_core::CoreError>(())
//! ```
//!
//! Minimum time under a bound on `|x^(n)|` (Section IV): the bang-bang control switches at
//! `tau_i = sin^2(pi i / 2n)` and the duration is `T = (2^(2(n-1)) (n-1)! L / U)^(1/n)`
//! (eq. 42); given a duration instead, the smallest bound achieving it is computed:
//!
//! ```
//! use reachplan_core::minimum_time::switch_fractions;
//! use reachplan_core::request::{self, Order, Values};
//!
//! let (start, end) = (Values::scalar(0.0), Values::scalar(1.0));
//! let bound = Values::scalar(1.0);
//! let fastest = request::plan_minimum_time(&start, &end, Order::Integer(3), Some(&bound), None, 0.0)?;
//! let duration = fastest.trajectory.duration();
//! assert!((duration - 32f64.cbrt()).abs() < 1e-14);
//! assert_eq!(switch_fractions(3)?, vec![0.0, 0.25, 0.75, 1.0]);
//! let mut jerk = [0.0];
//! fastest.trajectory.evaluate_at(0.1 * duration, 3, &mut jerk)?;
//! assert!((jerk[0] - 1.0).abs() < 1e-13); // +U on the first interval
//!
//! let timed = request::plan_minimum_time(&start, &end, Order::Integer(3), None, Some(2.0 * duration), 0.0)?;
//! assert!((timed.max_control[0] - 0.125).abs() < 1e-15);
//! # Ok::<(), reachplan_core::CoreError>(())
//! ```
//!
//! Minimum effort under a bound (Section IV, comment 3): minimum acceleration with the jerk
//! bounded by `U`, in 1.5 times the minimum time. The optimum is not bang-bang: a singular arc
//! lies between two arcs at the bound:
//!
//! ```
//! use reachplan_core::bounded_effort::{self, ArcKind, BoundedEffortRequest};
//! use reachplan_core::minimum_time::minimum_duration;
//!
//! let minimum = minimum_duration(3, 1.0, 1.0);
//! let request = BoundedEffortRequest {
//!     start: &[0.0],
//!     end: &[1.0],
//!     start_time: 0.0,
//!     duration: 1.5 * minimum,
//!     order: 3,
//!     cost_order: None,
//!     max_control: &[1.0],
//!     intervals: 400,
//! };
//! let plan = bounded_effort::plan(&request)?;
//! assert_eq!(plan.cost_order, 2);
//! assert_eq!(plan.arcs[0].kinds, [ArcKind::Upper, ArcKind::Singular, ArcKind::Upper]);
//! let mut jerk = [0.0];
//! plan.trajectory.evaluate_at(0.01, 3, &mut jerk)?;
//! assert!((jerk[0] - 1.0).abs() < 1e-12);
//! # Ok::<(), reachplan_core::CoreError>(())
//! ```
//!
//! Evaluation into slices: a 2-D movement sampled at 100 Hz, positions and velocities laid out
//! row-major `(times, axes)`, the boundary state held outside the movement and NaN at NaN:
//!
//! ```
//! use reachplan_core::minimum_effort::{self, Movement};
//! use reachplan_core::sampling::sample_times;
//!
//! let movement = Movement { start: &[0.0, 1.0], end: &[0.4, 0.7], start_time: 0.0, duration: 0.5 };
//! let reach = minimum_effort::rest_to_rest(movement, 3)?;
//! let times = sample_times(reach.start_time(), reach.duration(), 100.0)?;
//! assert_eq!(times.len(), 51);
//! let mut positions = vec![0.0; times.len() * reach.dims()];
//! reach.evaluate(&times, 0, &mut positions)?;
//! assert_eq!(&positions[..2], &[0.0, 1.0]);
//! assert!((positions[100] - 0.4).abs() < 1e-15 && (positions[101] - 0.7).abs() < 1e-15);
//!
//! let mut velocities = vec![0.0; 3 * 2];
//! reach.evaluate(&[-1.0, f64::NAN, 0.25], 1, &mut velocities)?;
//! assert_eq!(&velocities[..2], &[0.0, 0.0]);
//! assert!(velocities[2].is_nan() && velocities[3].is_nan());
//! assert!((velocities[4] - 15.0 / 8.0 * 0.4 / 0.5).abs() < 1e-14);
//! // An output of the wrong length is an error naming it.
//! assert_eq!(reach.evaluate(&times, 0, &mut velocities).unwrap_err().argument, "out");
//! # Ok::<(), reachplan_core::CoreError>(())
//! ```
//!
//! Errors: every failure names its argument; match on the [`ErrorKind`]:
//!
//! ```
//! use reachplan_core::minimum_effort::{self, Movement};
//! use reachplan_core::request::{self, EffortRequest, Entry, Order, State, Values};
//! use reachplan_core::ErrorKind;
//!
//! let movement = Movement { start: &[0.0], end: &[1.0], start_time: 0.0, duration: -1.0 };
//! let error = minimum_effort::rest_to_rest(movement, 3).unwrap_err();
//! assert_eq!((error.kind, error.argument.as_str()), (ErrorKind::InvalidArgument, "duration"));
//! assert_eq!(error.message(), "duration must be positive and finite, got -1.0");
//!
//! // Only positions fixed, every derivative natural: minimum jerk is not unique (any line
//! // has zero jerk; docs/corrections.md, point 2).
//! let free = EffortRequest {
//!     start: Entry::Value(Values::scalar(0.0)),
//!     end: Entry::Value(Values::scalar(1.0)),
//!     duration: 1.0,
//!     order: Order::Integer(3),
//!     initial: State::Entries(vec![Entry::Natural, Entry::Natural]),
//!     final_: State::Entries(vec![Entry::Natural, Entry::Natural]),
//!     start_time: 0.0,
//! };
//! let bound = Values::scalar(1.0);
//! let failures = [
//!     request::plan_minimum_effort(&free).unwrap_err(),
//!     // Non-rest boundary states above order 20: float64 cannot meet the contract.
//!     minimum_effort::with_boundary_states(Movement { duration: 1.0, ..movement }, 25, &[vec![1.0]], &[]).unwrap_err(),
//!     request::plan_minimum_time(&Values::scalar(0.0), &Values::scalar(0.0), Order::Integer(3), Some(&bound), None, 0.0).unwrap_err(),
//! ];
//! for error in &failures {
//!     match error.kind {
//!         ErrorKind::InvalidArgument => assert_eq!(error.argument, "end"),
//!         ErrorKind::IllPosed => assert_eq!(error.argument, "initial[0]"),
//!         ErrorKind::IllConditioned => assert_eq!(error.argument, "order"),
//!         ErrorKind::Infeasible | ErrorKind::TooLarge => unreachable!("{}", error.message()),
//!     }
//! }
//! # Ok::<(), reachplan_core::CoreError>(())
//! ```

#![deny(missing_docs)]

/// `f::<K>(K, args)` when `$value` is a constant K from 1 to 8, `f::<0>(value, args)`
/// otherwise: a routine written for any value (its loops over `k` of run-time length) is
/// called through a generic wrapper `f<const K: usize>(k, ...)` that uses
/// [`specialised::<K>(k)`](specialised), so that each copy of 1 to 8 has loops of constant
/// length. (A closure called from the nine arms would not do: a large body is not inlined
/// into them, and its value stays a run-time one.)
macro_rules! specialise {
    ($value:expr, $($function:ident)::+, ($($argument:expr),*)) => {
        match $value {
            1 => $($function)::+::<1>(1, $($argument),*),
            2 => $($function)::+::<2>(2, $($argument),*),
            3 => $($function)::+::<3>(3, $($argument),*),
            4 => $($function)::+::<4>(4, $($argument),*),
            5 => $($function)::+::<5>(5, $($argument),*),
            6 => $($function)::+::<6>(6, $($argument),*),
            7 => $($function)::+::<7>(7, $($argument),*),
            8 => $($function)::+::<8>(8, $($argument),*),
            other => $($function)::+::<0>(other, $($argument),*),
        }
    };
}

/// The value of a copy made by `specialise!`: the constant `K`, or the run-time `k` when K is 0.
#[inline(always)]
pub(crate) const fn specialised<const K: usize>(k: usize) -> usize {
    if K > 0 {
        K
    } else {
        k
    }
}

pub mod bernstein;
pub mod boundary;
pub mod bounded_effort;
pub mod beta_profile;
pub mod error;
pub mod fitting;
pub mod minimum_effort;
pub mod minimum_time;
pub mod numerics;
pub mod peak;
pub mod profile;
pub mod request;
pub mod sampling;
pub mod superposition;
pub mod trajectory;
pub mod via_points;

pub use error::{CoreError, ErrorKind, Result};

/// The examples of the crate's README.md, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeExamples;
pub use trajectory::Trajectory;

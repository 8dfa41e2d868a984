//! reachplan-core against the ruckig crate (Ruckig's C++ through cxx), in one criterion run.
//!
//! Cases (1 DoF, rest to rest, 0 -> 0.3):
//! - minimum time, order 3 (jerk bound 40 m/s^3): `minimum_time::plan_scalar` vs
//!   `Ruckig::calculate` with the same jerk bound and unbounded velocity and acceleration;
//! - one sample at t = 0.2 s of that movement: reachplan position only, and position, velocity
//!   and acceleration (three calls), vs `Trajectory::at_time` (which returns all three);
//! - minimum jerk in 0.5 s: `request::plan_minimum_effort` vs `Ruckig::calculate` of the same
//!   rest-to-rest move (max velocity 1, acceleration 10, jerk 100), as in
//!   benchmarks/bench_minimum_effort.py.
//! Criterion measures; afterwards the ratios of the mean times are printed from its estimates.
//!
//! Run: `cargo bench -p reachplan-benchmarks --bench ruckig_comparison`

use std::hint::black_box;
use std::path::PathBuf;

use criterion::Criterion;
use reachplan_core::minimum_time;
use reachplan_core::request::{plan_minimum_effort, EffortRequest, Entry, Order, State, Values};
use ruckig::{InputParameter, Ruckig, Trajectory as RuckigTrajectory};

const LENGTH: f64 = 0.3;
const JERK_BOUND: f64 = 40.0;
const SAMPLE_TIME: f64 = 0.2;
const GROUP: &str = "ruckig_comparison";

fn ruckig_input(max_velocity: f64, max_acceleration: f64, max_jerk: f64) -> InputParameter {
    let mut input = InputParameter::new(1);
    input.current_position = vec![0.0];
    input.current_velocity = vec![0.0];
    input.current_acceleration = vec![0.0];
    input.target_position = vec![LENGTH];
    input.target_velocity = vec![0.0];
    input.target_acceleration = vec![0.0];
    input.max_velocity = vec![max_velocity];
    input.max_acceleration = vec![max_acceleration];
    input.max_jerk = vec![max_jerk];
    input
}

fn minimum_jerk_request() -> EffortRequest {
    EffortRequest {
        start: Entry::Value(Values::scalar(0.0)),
        end: Entry::Value(Values::scalar(LENGTH)),
        duration: 0.5,
        order: Order::Integer(3),
        initial: State::AtRest,
        final_: State::AtRest,
        start_time: 0.0,
    }
}

fn benches(criterion: &mut Criterion) {
    let mut group = criterion.benchmark_group(GROUP);

    // Minimum time, order 3.
    let mut generator = Ruckig::new_direct_and_offline(1);
    let mut input = ruckig_input(f64::INFINITY, f64::INFINITY, JERK_BOUND);
    let mut ruckig_trajectory = RuckigTrajectory::new_direct(1);
    generator.calculate(&mut input, &mut ruckig_trajectory);
    let ours = minimum_time::plan_scalar(0.0, LENGTH, 0.0, 3, JERK_BOUND).expect("plan");
    let (ruckig_duration, ours_duration) = (ruckig_trajectory.get_duration(), ours.duration());
    assert!((ruckig_duration - ours_duration).abs() < 1e-9 * ours_duration,
            "the two minimum times differ: ruckig {ruckig_duration}, reachplan {ours_duration}");
    group.bench_function("reachplan minimum_time plan_scalar", |b| {
        b.iter(|| minimum_time::plan_scalar(black_box(0.0), black_box(LENGTH), 0.0, 3, black_box(JERK_BOUND)))
    });
    group.bench_function("ruckig calculate minimum time", |b| {
        b.iter(|| generator.calculate(black_box(&mut input), &mut ruckig_trajectory))
    });

    // One sample of that movement.
    let mut out = [0.0];
    group.bench_function("reachplan sample position", |b| {
        b.iter(|| ours.evaluate_at(black_box(SAMPLE_TIME), 0, &mut out).map(|_| out[0]))
    });
    let mut state = [0.0; 3];
    group.bench_function("reachplan sample position velocity acceleration", |b| {
        b.iter(|| {
            for nu in 0..3 {
                ours.evaluate_at(black_box(SAMPLE_TIME), nu, &mut state[nu..nu + 1]).expect("sample");
            }
            state
        })
    });
    group.bench_function("ruckig at_time", |b| b.iter(|| ruckig_trajectory.at_time(black_box(SAMPLE_TIME))));

    // Minimum jerk against Ruckig's plan of the same rest-to-rest move.
    let request = minimum_jerk_request();
    let mut limited_input = ruckig_input(1.0, 10.0, 100.0);
    let mut limited_trajectory = RuckigTrajectory::new_direct(1);
    group.bench_function("reachplan plan_minimum_effort minimum jerk", |b| {
        b.iter(|| plan_minimum_effort(black_box(&request)))
    });
    group.bench_function("ruckig calculate limited move", |b| {
        b.iter(|| generator.calculate(black_box(&mut limited_input), &mut limited_trajectory))
    });
    group.finish();
}

/// Criterion's mean estimate of one benchmark of the group, in nanoseconds.
fn mean_nanoseconds(name: &str) -> Option<f64> {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target"));
    let folder = name;
    let path = target.join("criterion").join(GROUP).join(folder).join("new/estimates.json");
    let text = std::fs::read_to_string(path).ok()?;
    let value: serde_json::Value = serde_json::from_str(&text).ok()?;
    value["mean"]["point_estimate"].as_f64()
}

fn print_ratios() {
    let rows = [
        ("minimum time plan / ruckig calculate", "reachplan minimum_time plan_scalar",
         "ruckig calculate minimum time", "<= 0.2 (5x faster)"),
        ("one sample (position) / ruckig at_time", "reachplan sample position", "ruckig at_time", "<= 0.5 (2x faster)"),
        ("one sample (pos, vel, acc) / ruckig at_time", "reachplan sample position velocity acceleration",
         "ruckig at_time", "<= 0.5 (2x faster)"),
        ("minimum jerk plan / ruckig calculate", "reachplan plan_minimum_effort minimum jerk",
         "ruckig calculate limited move", "<= 0.2 (5x faster)"),
    ];
    println!("\nratios of criterion's mean times (this run):");
    for (label, ours, theirs, target) in rows {
        match (mean_nanoseconds(ours), mean_nanoseconds(theirs)) {
            (Some(a), Some(b)) => println!("  {label:<46} {a:8.1} ns / {b:8.1} ns = {:.3}  (target {target})", a / b),
            _ => println!("  {label:<46} (no estimate: run without a filter)"),
        }
    }
}

fn main() {
    let mut criterion = Criterion::default().configure_from_args();
    benches(&mut criterion);
    criterion.final_summary();
    print_ratios();
}

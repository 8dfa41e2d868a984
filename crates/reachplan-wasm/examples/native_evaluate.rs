//! The native side of benchmarks/bench_wasm.mjs: the per-sample time of evaluating 10^6
//! samples through the core, best of repeats, for the same movements the script evaluates in
//! WebAssembly: `Trajectory::evaluate` into a reused buffer ("reused") and
//! `Trajectory::evaluate_new` into a freshly allocated one, allocation included ("fresh"; what
//! the Python binding does for `traj(t)`). Prints one JSON line per movement. Threads: rayon's
//! default pool (all cores), or RAYON_NUM_THREADS=1.
//!
//! Run: cargo run --release -p reachplan-wasm --example native_evaluate -- [samples] [repeats]

use reachplan_core::request::{self, EffortRequest, Entry, Order, State, Values};
use std::time::Instant;

/// A rest-to-rest minimum-effort movement from 0 to `end` (every axis) in 1 s.
fn movement(end: &[f64], order: Order) -> reachplan_core::Trajectory {
    let request = EffortRequest {
        start: Entry::Value(Values::vector(&vec![0.0; end.len()])),
        end: Entry::Value(Values::vector(end)),
        duration: 1.0,
        order,
        initial: State::AtRest,
        final_: State::AtRest,
        start_time: 0.0,
    };
    request::plan_minimum_effort(&request).expect("a valid movement").trajectory
}

fn main() {
    let arguments: Vec<String> = std::env::args().collect();
    let samples: usize = arguments.get(1).map_or(1_000_000, |s| s.parse().expect("a sample count"));
    let repeats: usize = arguments.get(2).map_or(20, |s| s.parse().expect("a repeat count"));
    // The same times as the script: evenly spaced over [-0.1, 1.1] s (both ends held outside).
    let times: Vec<f64> = (0..samples).map(|i| -0.1 + 1.2 * i as f64 / (samples - 1) as f64).collect();
    let cases = [
        ("minimum jerk 1-D", movement(&[0.3], Order::Integer(3))),
        ("minimum snap 3-D", movement(&[0.1, 0.2, 0.3], Order::Integer(4))),
        ("fractional order 3.5 1-D", movement(&[0.3], Order::Real(3.5))),
    ];
    let threads = rayon_threads();
    for (name, trajectory) in &cases {
        let length = samples * trajectory.dims();
        let mut out = vec![0.0; length];
        let (mut reused, mut fresh) = (f64::INFINITY, f64::INFINITY);
        for _ in 0..repeats {
            let started = Instant::now();
            trajectory.evaluate(&times, 0, &mut out).expect("evaluation");
            reused = reused.min(started.elapsed().as_secs_f64());
            let started = Instant::now();
            let mut new = vec![0.0; length];
            trajectory.evaluate_new(&times, 0, &mut new).expect("evaluation");
            std::hint::black_box(&new);
            drop(new);
            fresh = fresh.min(started.elapsed().as_secs_f64());
        }
        std::hint::black_box(&out);
        let per_sample = |seconds: f64| seconds / samples as f64 * 1e9;
        println!(
            "{{\"case\": \"{name}\", \"threads\": {threads}, \"samples\": {samples}, \"reused_ns\": {:.4}, \"fresh_ns\": {:.4}}}",
            per_sample(reused),
            per_sample(fresh)
        );
    }
}

/// The number of threads of rayon's global pool (RAYON_NUM_THREADS, or the cores).
fn rayon_threads() -> usize {
    std::env::var("RAYON_NUM_THREADS")
        .ok()
        .and_then(|s| s.parse().ok())
        .filter(|n| *n > 0)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

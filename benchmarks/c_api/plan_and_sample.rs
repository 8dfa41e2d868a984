//! Planning call plus one sample through the core's Rust API (reachplan-core:
//! `request::plan_rest_to_rest`, `request::plan_minimum_time`), best of repeats:
//! the same loop and clock (CLOCK_MONOTONIC, std::time::Instant) as plan_and_sample.c. Built as
//! the example `c_api_rust_baseline` of reachplan-c; benchmarks/c_api/run.sh runs both.
//! Every number passes through `std::hint::black_box`, as the C library receives its numbers at
//! run time (no constant folding of the inputs on either side).
//! Prints one line per case: "<case> <best ns per plan + sample>".

use reachplan_core::request::{self, Order, Values};
use std::hint::black_box;
use std::time::Instant;

const REPEATS: usize = 5;

/// Plan and sample one movement of case `which` (as the C program).
fn plan_and_sample(which: usize, i: usize) -> f64 {
    let (start, end, bound) = (black_box([0.0, 0.0, 0.0]), black_box([0.3, 0.2, 0.1]), black_box([40.0, 40.0, 40.0]));
    let dims = if which == 1 { 3 } else { 1 };
    let time = black_box(0.1 + 1e-7 * (i % 1000) as f64);
    let (order, start_time) = (black_box(3.0), black_box(0.0));
    let values = |v: &[f64]| if dims == 1 { Values::scalar(v[0]) } else { Values::vector(&v[..dims]) };
    let trajectory = if which == 2 {
        request::plan_minimum_time(&values(&start), &values(&end), Order::Real(order), Some(&values(&bound)), None, start_time)
            .expect("plan")
            .trajectory
    } else {
        // The core's entry for rest-to-rest positions given as slices (the one the C API calls).
        request::plan_rest_to_rest(&start[..dims], &end[..dims], black_box(0.5), Order::Real(order), start_time).expect("plan").trajectory
    };
    let mut sample = [0.0; 3];
    trajectory.evaluate_at(time, 0, &mut sample[..dims]).expect("sample");
    sample[0]
}

fn main() {
    let names = ["minimum_jerk_1d", "minimum_jerk_3d", "minimum_time_order_3_1d"];
    // Usage: c_api_rust_baseline [CASE [ITERATIONS]]   (every case, 200000 iterations by default)
    let only = std::env::args().nth(1);
    let iterations: usize = std::env::args().nth(2).map_or(200_000, |n| n.parse().expect("a number of iterations"));
    let mut sink = 0.0;
    for (which, name) in names.iter().enumerate() {
        if only.as_deref().is_some_and(|case| case != *name) {
            continue;
        }
        let mut best = f64::INFINITY;
        for _ in 0..REPEATS {
            let begin = Instant::now();
            for i in 0..iterations {
                sink += plan_and_sample(which, i);
            }
            best = best.min(begin.elapsed().as_secs_f64() / iterations as f64);
        }
        println!("{name} {:.2}", best * 1e9);
    }
    black_box(sink);
}

//! Time of one via-point plan through the core's Rust API (`via_points::plan_via_points`):
//! order 3, rest to rest, `count` via points near the straight line on `dims` axes, the
//! passage times given (the case of `benchmarks/bench_via_points.py`).
//!
//! Run: `cargo run --release -p reachplan-benchmarks --bin via_points_plan -- DIMS COUNT PLANS`
//! prints the best time per plan over batches of 50 plans. Instructions per plan:
//! `valgrind --tool=callgrind` on PLANS = 400 minus PLANS = 200, divided by 200
//! (docs/performance.md).

use reachplan_core::request::{EffortRequest, Entry, Order, State, Values};
use reachplan_core::via_points::{plan_via_points, ViaRequest};
use std::time::Instant;

fn main() {
    let arguments: Vec<usize> = std::env::args().skip(1).map(|a| a.parse().expect("DIMS COUNT PLANS: three integers")).collect();
    let [dims, count, plans] = arguments[..] else {
        panic!("usage: via_points_plan DIMS COUNT PLANS");
    };
    // A fixed pseudo-random sequence in [-0.5, 0.5) (64-bit LCG).
    let mut state = 12345u64;
    let mut random = || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    };
    let values = |v: &[f64]| if dims == 1 { Values::scalar(v[0]) } else { Values::vector(v) };
    let via: Vec<Values> = (0..count)
        .map(|k| {
            let fraction = (k + 1) as f64 / (count + 1) as f64;
            let position: Vec<f64> = (0..dims).map(|_| 0.3 * fraction + 0.05 * random()).collect();
            values(&position)
        })
        .collect();
    let times: Vec<f64> = (0..count).map(|k| 0.8 * (k + 1) as f64 / (count + 1) as f64).collect();
    let request = ViaRequest {
        effort: EffortRequest {
            start: Entry::Value(values(&vec![0.0; dims])),
            end: Entry::Value(values(&vec![0.3; dims])),
            duration: 0.8,
            order: Order::Integer(3),
            initial: State::AtRest,
            final_: State::AtRest,
            start_time: 0.0,
        },
        via: Some(via),
        via_times: Some(times),
    };
    let mut checksum = 0.0;
    let mut best = f64::INFINITY;
    for _ in 0..(plans / 50).max(1) {
        let start = Instant::now();
        for _ in 0..50 {
            checksum += plan_via_points(&request).expect("a valid request").condition;
        }
        best = best.min(start.elapsed().as_secs_f64() / 50.0);
    }
    println!("{dims}-D, {count} via points: {:.2} us per plan (best of batches of 50; checksum {checksum:.3})", best * 1e6);
}

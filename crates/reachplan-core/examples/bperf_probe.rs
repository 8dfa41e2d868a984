use reachplan_core::boundary::{plan_scalar, Kind};
use reachplan_core::bernstein::Bernstein;
use std::time::Instant;
fn main() {
    let kinds = [Kind::Fixed, Kind::Fixed, Kind::Weighted, Kind::Fixed, Kind::Fixed, Kind::Weighted];
    let t = 0.5;
    let w = 12.0 / t;
    let weights = [0.0, 0.0, w, 0.0, 0.0, w];
    let values = [0.0, 0.0, 0.0, 0.3, 0.0, 0.0];
    let n = 400000;
    for _ in 0..3 {
        let start = Instant::now();
        let mut acc = 0.0;
        for k in 0..n {
            let p = plan_scalar(3, 0.0, t + 1e-9 * (k % 7) as f64, &kinds, &weights, &values).unwrap();
            acc += p.condition;
        }
        println!("plan_scalar {:.3} us {}", start.elapsed().as_secs_f64() / n as f64 * 1e6, acc > 0.0);
        let p = plan_scalar(3, 0.0, t, &kinds, &weights, &values).unwrap();
        let c = p.coefficients[0].clone();
        let start = Instant::now();
        let mut acc = 0.0;
        for _ in 0..n {
            let b = Bernstein::new(std::hint::black_box(c.clone()));
            acc += b.coefficients()[1];
        }
        println!("bernstein {:.3} us {}", start.elapsed().as_secs_f64() / n as f64 * 1e6, acc);
    }
}

//! Tests of the exact bounded-effort solutions. References computed here independently of
//! the code under test: the closed-form trapezoid of order 2, plain forward integration of
//! the planned control, Gauss-Legendre quadrature of the cost.

use super::*;

fn request<'a>(end: &'a [f64], duration: f64, order: usize, max_control: &'a [f64]) -> BoundedEffortRequest<'a> {
    const START: [f64; 3] = [0.0, 0.0, 0.0];
    BoundedEffortRequest {
        start: &START[..end.len()],
        end,
        start_time: 0.0,
        duration,
        order,
        cost_order: None,
        max_control,
        intervals: 1000,
    }
}

/// T = ratio T_min for a unit movement with U = 1.
fn planned(order: usize, ratio: f64) -> Result<BoundedEffort> {
    let t_min = minimum_duration(order, 1.0, 1.0);
    plan(&request(&[1.0], ratio * t_min, order, &[1.0]))
}

/// The planned control x^(n)(t) sampled densely, with the states at t = T.
fn samples(p: &BoundedEffort, nu: usize, count: usize) -> Vec<f64> {
    let t: Vec<f64> = (0..=count).map(|i| p.trajectory.duration() * i as f64 / count as f64).collect();
    column(p, 0, &t, nu)
}

/// Axis `axis` of the nu-th derivative at times t.
fn column(p: &BoundedEffort, axis: usize, t: &[f64], nu: usize) -> Vec<f64> {
    let dims = p.trajectory.dims();
    let mut out = vec![0.0; t.len() * dims];
    p.trajectory.evaluate(t, nu, &mut out).unwrap();
    out.iter().skip(axis).step_by(dims).copied().collect()
}

#[test]
fn order_two_is_the_trapezoid() {
    // x'' = +-U, cruise at constant speed V in between: V = (T - sqrt(T^2 - 4 L / U)) U / 2,
    // cost 1/2 int v^2 = 1/2 (V^2 T - 4/3 V^3 / U).
    let (length, bound, duration) = (1.0f64, 1.0f64, 3.0f64);
    let p = plan(&request(&[length], duration, 2, &[bound])).unwrap();
    let speed = (duration - (duration * duration - 4.0 * length / bound).sqrt()) * bound / 2.0;
    let cost = 0.5 * (speed * speed * duration - 4.0 / 3.0 * speed.powi(3) / bound);
    assert!((p.trajectory.cost() - cost).abs() < 1e-12 * cost, "{} {cost}", p.trajectory.cost());
    let times = &p.arcs[0].switch_times;
    assert!((times[1] - speed / bound).abs() < 1e-12 && (times[2] - (duration - speed / bound)).abs() < 1e-12);
    assert_eq!(p.arcs[0].kinds, vec![ArcKind::Upper, ArcKind::Singular, ArcKind::Lower]);
}

#[test]
fn round_trips_over_orders_and_durations() {
    // End state met, |u| <= U, cost equal to Simpson quadrature of the sampled x^(m).
    // (Near T_min the structure comes from the identification QP: n = 4 at 1.0005 T_min, and
    // the orders from 6 with 7 to 13 arcs.)
    for (n, ratio) in [(2usize, 1.01f64), (3, 1.01), (3, 1.2), (3, 100.0), (4, 1.0005), (4, 1.01), (4, 1.2), (4, 100.0), (5, 1.001), (5, 1.2), (5, 3.0), (6, 1.001), (6, 5.0), (7, 1.01), (8, 1.001), (8, 1.2), (9, 1.5), (10, 1.001), (11, 1.01), (11, 1.2), (12, 100.0)] {
        let t_min = minimum_duration(n, 1.0, 1.0);
        let p = plan(&request(&[1.0], ratio * t_min, n, &[1.0])).unwrap();
        let duration = p.trajectory.duration();
        for nu in 0..n {
            let dense = samples(&p, nu, 2000);
            let end = dense[2000];
            let target = if nu == 0 { 1.0 } else { 0.0 };
            let scale = dense.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            assert!((end - target).abs() <= 1e-11 * scale, "n={n} ratio={ratio} nu={nu} {end} {scale}");
        }
        let control = samples(&p, n, 20_000);
        assert!(control.iter().all(|u| u.abs() <= 1.0 + 1e-9), "n={n} ratio={ratio}");
        let count = 200_000;
        let values = samples(&p, n - 1, count);
        let h = duration / count as f64;
        let simpson: f64 = values
            .iter()
            .enumerate()
            .map(|(i, v)| v * v * if i == 0 || i == count { 1.0 } else if i % 2 == 1 { 4.0 } else { 2.0 })
            .sum::<f64>()
            * h
            / 3.0;
        let cost = p.trajectory.cost();
        // (The bang arcs at 100 T_min are shorter than the quadrature step.)
        let shortest = p.arcs[0].switch_times.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min);
        let tolerance = if shortest < 50.0 * h { 1e-4 } else { 1e-6 };
        assert!((0.5 * simpson - cost).abs() < tolerance * cost, "n={n} ratio={ratio} {} {cost}", 0.5 * simpson);
    }
}

#[test]
fn rest_of_the_range_fails_loudly() {
    let t_min = minimum_duration(4, 1.0, 1.0);
    let e = plan(&request(&[1.0], 0.99 * t_min, 4, &[1.0])).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Infeasible);
    assert!(e.requirement.contains("T_min"));
    let mut r = request(&[1.0], 2.0 * t_min, 4, &[1.0]);
    r.cost_order = Some(2);
    assert_eq!(plan(&r).unwrap_err().kind, ErrorKind::InvalidArgument);
    assert_eq!(plan(&request(&[1.0], 2.0 * t_min, 13, &[1.0])).unwrap_err().kind, ErrorKind::InvalidArgument);
    assert_eq!(plan(&request(&[1.0], 2.0 * t_min, 4, &[-1.0])).unwrap_err().kind, ErrorKind::InvalidArgument);
    // Order 12 close to T_min: the structure is not identified, an error (not an answer).
    let t12 = minimum_duration(12, 1.0, 1.0);
    assert_eq!(plan(&request(&[1.0], 1.2 * t12, 12, &[1.0])).unwrap_err().kind, ErrorKind::IllConditioned);
}

#[test]
fn minimum_time_and_multi_axis() {
    let t_min = minimum_duration(3, 1.0, 1.0);
    let p = plan(&request(&[1.0], t_min, 3, &[1.0])).unwrap();
    assert_eq!(p.arcs[0].kinds.len(), 3);
    let q = plan(&request(&[1.0, 0.0, -0.5], 1.5 * t_min, 3, &[1.0])).unwrap();
    assert_eq!(q.arcs[1].kinds, vec![ArcKind::Singular]);
    let single = plan(&request(&[-0.5], 1.5 * t_min, 3, &[1.0])).unwrap();
    let t = [0.1, 0.5, 1.0, 2.0, 3.0];
    let a = column(&q, 2, &t, 1);
    let b = column(&single, 0, &t, 1);
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() < 1e-13);
    }
}


#[test]
fn order_four_just_above_the_minimum_time_has_five_arcs() {
    // + - singular + -: the singular control (degree n - 3 = 1) reaches the bound at the
    // junctions of the large-duration structure + singular - as T decreases.
    let p = planned(4, 1.05).unwrap();
    assert_eq!(
        p.arcs[0].kinds,
        vec![ArcKind::Upper, ArcKind::Lower, ArcKind::Singular, ArcKind::Upper, ArcKind::Lower]
    );
    // Symmetric about T / 2.
    let t = &p.arcs[0].switch_times;
    let duration = p.trajectory.duration();
    for (a, b) in t.iter().zip(t.iter().rev()) {
        assert!((a + b - duration).abs() < 1e-9 * duration);
    }
}

#[test]
fn the_singular_control_is_a_chebyshev_series() {
    // r(s) = sum_k c_k T_k(2s - 1) with T_k(y) = cos(k acos y), and its derivative against a
    // central difference.
    let c = [0.3, -1.2, 0.7, 2.5, -0.4, 1.1, -0.9, 0.2, 0.05, -0.6];
    for s in [0.0, 0.13, 0.5, 0.77, 1.0] {
        let y: f64 = 2.0 * s - 1.0;
        let direct: f64 = c.iter().enumerate().map(|(k, ck)| ck * (k as f64 * y.acos()).cos()).sum();
        let derivatives = arcs::singular_derivatives(&c, s);
        assert!((derivatives[0] - direct).abs() < 1e-12, "{s}: {} {direct}", derivatives[0]);
        let h = 1e-6;
        let slope = (arcs::singular_derivatives(&c, s + h)[0] - arcs::singular_derivatives(&c, s - h)[0]) / (2.0 * h);
        assert!((derivatives[1] - slope).abs() < 1e-5 * derivatives[1].abs().max(1.0), "{s}: {} {slope}", derivatives[1]);
    }
}

#[test]
fn high_orders_just_above_the_minimum_time_are_symmetric_with_singular_arcs_at_the_switchings() {
    // Orders 6 to 10 at 1.001 T_min: the minimum-time arcs with singular arcs inserted at
    // interior switchings, symmetric about T / 2 (u(T - t) = (-1)^(n+1) u(t)).
    for n in [6usize, 8, 10] {
        let p = planned(n, 1.001).unwrap();
        let kinds = &p.arcs[0].kinds;
        assert!(kinds.len() > n && kinds.contains(&ArcKind::Singular), "n={n}: {kinds:?}");
        let mirror = |k: ArcKind| if n % 2 == 0 { match k { ArcKind::Upper => ArcKind::Lower, ArcKind::Lower => ArcKind::Upper, k => k } } else { k };
        assert!(kinds.iter().zip(kinds.iter().rev()).all(|(a, b)| *a == mirror(*b)), "n={n}: {kinds:?}");
        let t = &p.arcs[0].switch_times;
        let duration = p.trajectory.duration();
        for (a, b) in t.iter().zip(t.iter().rev()) {
            assert!((a + b - duration).abs() < 1e-12 * duration, "n={n}");
        }
    }
}


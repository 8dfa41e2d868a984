//! Property tests of the core kernels and trajectories.
//!
//! Every proptest runs from a fixed seed ([`seeded`]) and writes no failure file, so a run is
//! the same run on every machine and never touches the tree. Tolerances are those of
//! docs/accuracy.md, cited at each use.
//!
//! References written here, independent of the code under test: de Casteljau's algorithm for
//! Bernstein evaluation, repeated differencing for derivatives, and the symmetry identities of
//! the regularized incomplete Beta function.

use proptest::prelude::*;
mod common;
use common::seeded;
use reachplan_core::bernstein::{scaled_horner, scaled_horner_slice, Bernstein};
use reachplan_core::beta_profile::{integer_beta_bernstein, BetaProfile};
use reachplan_core::minimum_effort::{self, Movement};
use reachplan_core::profile::NormalizedProfile;

const EPS: f64 = f64::EPSILON;

/// de Casteljau evaluation of sum b_j B_j^N(s) (the textbook algorithm, stable).
fn de_casteljau(b: &[f64], s: f64) -> f64 {
    let mut work = b.to_vec();
    for level in 1..b.len() {
        for j in 0..b.len() - level {
            work[j] = (1.0 - s) * work[j] + s * work[j + 1];
        }
    }
    work[0]
}

/// Bernstein coefficients of the derivative, by differencing in float64.
fn derivative(b: &[f64]) -> Vec<f64> {
    let m = (b.len() - 1) as f64;
    b.windows(2).map(|w| m * (w[1] - w[0])).collect()
}

/// The float64 rounding of the times themselves (docs/accuracy.md, "Input ranges": "an
/// evaluation time t carries an error of eps |t|"): the normalised time of two recipes may
/// differ by up to this much.
fn time_rounding(start_time: f64, duration: f64) -> f64 {
    4.0 * EPS * (start_time.abs() + duration) / duration
}

proptest! {
    #![proptest_config(seeded(256, 0x5EED_0001))]

    /// The Hermite-data map meets every endpoint derivative to a few ulps of the data.
    #[test]
    fn hermite_round_trip(
        initial in prop::collection::vec(-10.0f64..10.0, 1..13),
        final_ in prop::collection::vec(-10.0f64..10.0, 1..13),
    ) {
        let p = Bernstein::from_endpoint_derivatives(&initial, &final_);
        // Rounded once from double-double: a few ulps of the value, plus the double-double
        // residual (~1e-32 times the cancellation) relative to the data.
        let data = initial.iter().chain(&final_).fold(0.0f64, |m, v| m.max(v.abs()));
        // The differences behind the nu-th derivative cancel terms up to N!/(N-nu)! 2^nu data.
        let degree = initial.len() + final_.len() - 1;
        let floor = |nu: usize| 1e-28 * data * (0..nu).fold(1.0, |m, i| m * 2.0 * (degree - i) as f64);
        prop_assert_eq!(p.degree(), initial.len() + final_.len() - 1);
        for (i, v) in initial.iter().enumerate() {
            let got = p.evaluate(0.0, i);
            prop_assert!((got - v).abs() <= 8.0 * EPS * v.abs() + floor(i), "s=0 nu={} {} {}", i, got, v);
        }
        for (i, v) in final_.iter().enumerate() {
            let got = p.evaluate(1.0, i);
            prop_assert!((got - v).abs() <= 8.0 * EPS * v.abs() + floor(i), "s=1 nu={} {} {}", i, got, v);
        }
    }

    /// Scalar kernel, slice kernel (AVX2 when available) and de Casteljau agree within the
    /// rounding bound of docs/accuracy.md ("General boundary states": `~2N eps sum_j
    /// |b_j^(nu)| B_j(s)` for each of the two recipes, and the float64 differencing of the
    /// reference, a factor 2 per derivative), and the scalar and array kernels give the same
    /// bits ("Numerical contract": no fused multiply-add).
    #[test]
    fn kernels_agree_with_de_casteljau(
        b in prop::collection::vec(-100.0f64..100.0, 1..32),
        s in prop::collection::vec(0.0f64..=1.0, 1..40),
        nu in 0usize..4,
    ) {
        let p = Bernstein::new(b.clone());
        let mut reference = b.clone();
        for _ in 0..nu.min(b.len() - 1) {
            reference = derivative(&reference);
        }
        if nu >= b.len() {
            reference = vec![0.0];
        }
        let absolute: Vec<f64> = reference.iter().map(|x| x.abs()).collect();
        let m = reference.len() as f64;
        let mut out = vec![0.0; s.len()];
        match p.scaled_derivative(nu) {
            Some(c) => scaled_horner_slice(c, &s, &mut out),
            None => p.evaluate_slice(&s, nu, &mut out),
        }
        for (x, o) in s.iter().zip(&out) {
            let exact = de_casteljau(&reference, *x);
            let bound = 8.0 * (m + 1.0) * EPS * de_casteljau(&absolute, *x) * (1u64 << nu) as f64 + 1e-300;
            prop_assert!((o - exact).abs() <= bound, "s={} nu={} {} {}", x, nu, o, exact);
            let scalar = p.evaluate(*x, nu);
            // + 0.0: the kernels' outputs are never -0.0 (docs/accuracy.md, "Evaluation rules").
            prop_assert_eq!((scalar + 0.0).to_bits(), o.to_bits());
            if let Some(c) = p.scaled_derivative(nu) {
                prop_assert_eq!(scaled_horner(c, *x).to_bits(), scalar.to_bits());
            }
        }
    }

    /// Rest-to-rest symmetry I_s(n, n) = 1 - I_(1-s)(n, n), and the Beta identity
    /// I_s(a, b) = 1 - I_(1-s)(b, a) for real shapes.
    #[test]
    fn symmetry(n in 1usize..40, s in 0.0f64..=1.0, a in 1.0f64..10.0, b in 1.0f64..10.0) {
        let p = integer_beta_bernstein(n, n);
        prop_assert!((p.evaluate(s, 0) + p.evaluate(1.0 - s, 0) - 1.0).abs() <= 1e-14);
        let left = BetaProfile::new(a, b).unwrap();
        let right = BetaProfile::new(b, a).unwrap();
        let sum = left.evaluate(s, 0) + right.evaluate(1.0 - s, 0);
        prop_assert!((sum - 1.0).abs() <= 1e-12, "{} {} {}", a, b, sum);
        // Velocities mirror: d/ds I_s(a, b) = d/ds I_(1-s)(b, a) evaluated at 1 - s.
        if s > 1e-3 && s < 1.0 - 1e-3 {
            let v1 = left.evaluate(s, 1);
            let v2 = right.evaluate(1.0 - s, 1);
            prop_assert!((v1 - v2).abs() <= 1e-12 * v1.abs().max(1.0));
        }
    }

    /// Integer shapes: the real-parameter Beta code agrees with the exact Bernstein form.
    #[test]
    fn integer_beta_matches_bernstein(a in 1usize..12, b in 1usize..12, s in 0.0f64..=1.0, nu in 0usize..4) {
        let exact = integer_beta_bernstein(a, b).evaluate(s, nu);
        let real = BetaProfile::new(a as f64, b as f64).unwrap().evaluate(s, nu);
        let scale = integer_beta_bernstein(a, b).derivative_coefficients(nu).iter().fold(1.0f64, |m, c| m.max(c.abs()));
        prop_assert!((exact - real).abs() <= 1e-11 * scale, "{} {} {} {}", a, b, exact, real);
    }

    /// Trajectories: the array path, the point path, NaN in, NaN out; outside the interval
    /// the boundary state is held.
    #[test]
    fn trajectory_paths_agree(
        n in 1usize..15,
        t in prop::collection::vec(-2.0f64..4.0, 1..600),
        nu in 0usize..5,
        start_time in -10.0f64..10.0,
        duration in 0.01f64..10.0,
    ) {
        let start = [0.5, -1.0];
        let end = [1.5, 3.0];
        let movement = Movement { start: &start, end: &end, start_time, duration };
        let traj = minimum_effort::rest_to_rest(movement, n).unwrap();
        let times: Vec<f64> = t.iter().map(|x| start_time + x * duration).chain([f64::NAN]).collect();
        let mut out = vec![0.0; times.len() * 2];
        traj.evaluate(&times, nu, &mut out).unwrap();
        let mut one = [0.0; 2];
        for (i, x) in times.iter().enumerate() {
            traj.evaluate_at(*x, nu, &mut one).unwrap();
            for d in 0..2 {
                let value = out[2 * i + d];
                if x.is_nan() {
                    prop_assert!(value.is_nan() && one[d].is_nan());
                    continue;
                }
                prop_assert_eq!(value.to_bits(), one[d].to_bits());
                if *x < start_time || *x > traj.end_time() {
                    let held = if nu > 0 { 0.0 } else if *x < start_time { start[d] } else { end[d] };
                    prop_assert!((value - held).abs() <= 4.0 * EPS * 3.0, "{} {}", value, held);
                }
            }
        }
    }

    /// General boundary states: the effort integral (double-double Gram sum) is invariant
    /// under reversing time, x(t) -> x(T - t), which flips the sign of odd derivatives.
    #[test]
    fn effort_is_time_reversal_invariant(
        n in 2usize..13,
        initial in prop::collection::vec(-3.0f64..3.0, 1..12),
        final_ in prop::collection::vec(-3.0f64..3.0, 1..12),
    ) {
        let k = (n - 1).min(initial.len()).min(final_.len());
        let initial: Vec<Vec<f64>> = initial[..k].iter().map(|v| vec![*v]).collect();
        let final_: Vec<Vec<f64>> = final_[..k].iter().map(|v| vec![*v]).collect();
        let flip = |states: &[Vec<f64>]| -> Vec<Vec<f64>> {
            states.iter().enumerate().map(|(i, v)| vec![if i % 2 == 0 { -v[0] } else { v[0] }]).collect()
        };
        let forward = minimum_effort::with_boundary_states(
            Movement { start: &[0.0], end: &[1.0], start_time: 0.0, duration: 1.0 }, n, &initial, &final_).unwrap();
        let backward = minimum_effort::with_boundary_states(
            Movement { start: &[1.0], end: &[0.0], start_time: 0.0, duration: 1.0 }, n, &flip(&final_), &flip(&initial)).unwrap();
        let (a, b) = (forward.cost(), backward.cost());
        prop_assert!((a - b).abs() <= 1e-13 * a.abs(), "{} {}", a, b);
        let mut x = [0.0];
        let mut y = [0.0];
        for s in [0.1, 0.35, 0.5, 0.9] {
            forward.evaluate_at(s, 0, &mut x).unwrap();
            backward.evaluate_at(1.0 - s, 0, &mut y).unwrap();
            prop_assert!((x[0] - y[0]).abs() <= 1e-12 * (1.0 + x[0].abs()));
        }
    }
}

#[test]
fn nan_and_beyond_degree() {
    let p = Bernstein::new(vec![0.0, 0.0, 1.0, 1.0]);
    for nu in 0..6 {
        assert!(p.evaluate(f64::NAN, nu).is_nan(), "nu={nu}");
    }
    assert_eq!(p.evaluate(0.3, 4), 0.0);
    let beta = BetaProfile::new(2.5, 3.5).unwrap();
    for nu in 0..5 {
        assert!(beta.evaluate(f64::NAN, nu).is_nan());
    }
    // Singular ends of fractional shapes: signed infinities, never NaN.
    assert_eq!(beta.evaluate(0.0, 3), f64::INFINITY * (1.5f64 * 0.5).signum());
    assert_eq!(beta.evaluate(0.0, 4), -f64::INFINITY); // (a-1)(a-2)(a-3) = 1.5 * 0.5 * -0.5 < 0
    assert!(beta.evaluate(1.0, 5).is_infinite());
    assert_eq!(beta.evaluate(0.0, 2), 0.0);
}

#[test]
fn boundary_states_above_the_contract_are_ill_conditioned() {
    let movement = Movement { start: &[0.0], end: &[1.0], start_time: 0.0, duration: 1.0 };
    let limit = minimum_effort::MAX_BOUNDARY_STATE_ORDER;
    assert!(minimum_effort::with_boundary_states(movement, limit, &[vec![1.0]], &[]).is_ok());
    let error = minimum_effort::with_boundary_states(movement, limit + 1, &[vec![1.0]], &[]).unwrap_err();
    assert_eq!(error.kind, reachplan_core::ErrorKind::IllConditioned);
    assert_eq!(error.argument, "order");
}

proptest! {
    #![proptest_config(seeded(512, 0x5EED_0002))]

    /// The end time maps to s = 1 exactly in the fused kernel (the reciprocal of the duration
    /// alone can give s = 1 - eps): the end position is the end, every derivative is 0.
    #[test]
    fn end_time_reaches_the_end_state_exactly(
        start_time in -1.0e3f64..1.0e3,
        duration in 1.0e-3f64..1.0e3,
        end in -1.0e3f64..1.0e3,
        order in 1usize..=12,
    ) {
        let movement = reachplan_core::minimum_effort::Movement {
            start: &[0.0], end: &[end], start_time, duration,
        };
        let trajectory = reachplan_core::minimum_effort::rest_to_rest(movement, order).unwrap();
        let t = [trajectory.end_time()];
        let mut out = [f64::NAN];
        trajectory.evaluate(&t, 0, &mut out).unwrap();
        prop_assert_eq!(out[0], end);
        for nu in 1..order {
            trajectory.evaluate(&t, nu, &mut out).unwrap();
            prop_assert_eq!(out[0], 0.0);
        }
    }
}

proptest! {
    #![proptest_config(seeded(256, 0x5EED_0003))]

    /// Minimum-time trajectories (piecewise polynomials): the fused kernel over arrays and
    /// the point path give the same bits; both agree with the profile evaluated at the
    /// normalised time (the stepwise recipe) within the contract of docs/accuracy.md
    /// ("Numerical contract", minimum time: 1e-13 of each derivative's scale) once the two
    /// recipes' normalised times, which differ by the rounding of the times themselves
    /// ([`time_rounding`]), are allowed for: the value must lie between the profile's values
    /// at s -+ that rounding (x^(n) jumps at the switchings); outside the movement the
    /// boundary state is held; the end time reaches the end state exactly.
    #[test]
    fn minimum_time_paths_agree(
        order in 1usize..=12,
        t in prop::collection::vec(-0.2f64..1.2, 1..300),
        nu in 0usize..6,
        start_time in -10.0f64..10.0,
        end in prop_oneof![-5.0f64..-0.01, 0.01f64..5.0],
        bound in 0.1f64..100.0,
    ) {
        use reachplan_core::minimum_time::{minimum_time_profile, plan_scalar};
        let traj = plan_scalar(0.0, end, start_time, order, bound).unwrap();
        let (t0, t1, duration) = (traj.start_time(), traj.end_time(), traj.duration());
        let mut times: Vec<f64> = t.iter().map(|x| t0 + x * duration).collect();
        times.sort_by(f64::total_cmp);
        times.extend([f64::NAN, t0, t1]);
        let mut out = vec![0.0; times.len()];
        traj.evaluate(&times, nu, &mut out).unwrap();
        let profile = minimum_time_profile(order).unwrap();
        let time_scale = duration.powi(-(nu as i32));
        let delta = time_rounding(t0, duration);
        let size = end.abs() * time_scale * profile.derivative_bound(nu).unwrap();
        let mut one = [0.0];
        for (x, value) in times.iter().zip(&out) {
            traj.evaluate_at(*x, nu, &mut one).unwrap();
            if x.is_nan() {
                prop_assert!(value.is_nan() && one[0].is_nan());
                continue;
            }
            prop_assert_eq!(value.to_bits(), one[0].to_bits(), "t = {}", x);
            if *x < t0 || *x > t1 {
                let held = if nu > 0 { 0.0 } else if *x < t0 { 0.0 } else { end };
                prop_assert!((value - held).abs() <= 8.0 * EPS * end.abs(), "{} {}", value, held);
                continue;
            }
            let s = ((x - t0) / duration).clamp(0.0, 1.0);
            let at = |s: f64| end * profile.evaluate(s.clamp(0.0, 1.0), nu) * time_scale;
            let candidates = [at(s - delta), at(s), at(s + delta)];
            let lo = candidates.iter().cloned().fold(f64::INFINITY, f64::min);
            let hi = candidates.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            let tolerance = 1e-13 * size;
            prop_assert!(*value >= lo - tolerance && *value <= hi + tolerance,
                         "t = {} value {} not in [{}, {}]", x, value, lo, hi);
        }
        let mut last = [0.0];
        traj.evaluate(&[t1], 0, &mut last).unwrap();
        prop_assert_eq!(last[0], end);
        for k in 1..order {
            traj.evaluate(&[t1], k, &mut last).unwrap();
            prop_assert_eq!(last[0], 0.0);
        }
    }
}

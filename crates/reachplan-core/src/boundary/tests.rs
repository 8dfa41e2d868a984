//! Unit tests of the boundary-condition solver.

use super::*;

fn end(conditions: Vec<Condition>, values: Vec<f64>) -> EndData {
    EndData {
        conditions: EndConditions { conditions, matrix: None },
        values: values.into_iter().map(|v| smallvec::smallvec![v]).collect(),
        matrix_targets: vec![],
    }
}

/// Eq. 30: x = tau^2 (30 + 10 w tau - 15 (2 + w) tau^2 + 6 (2 + w) tau^3) / (12 + w).
#[test]
fn equation_30() {
    for w in [0.0, 1.0, 6.0, 12.0, 60.0, 1000.0] {
        let start = end(vec![Condition::Fixed, Condition::Fixed, Condition::Weighted(w)], vec![0.0, 0.0, 0.0]);
        let stop = end(vec![Condition::Fixed, Condition::Fixed, Condition::Weighted(w)], vec![1.0, 0.0, 0.0]);
        let plan = plan(3, 0.0, 1.0, &start, &stop).unwrap();
        for i in 0..=10 {
            let s = i as f64 / 10.0;
            let exact = s * s * (30.0 + 10.0 * w * s - 15.0 * (2.0 + w) * s * s + 6.0 * (2.0 + w) * s * s * s) / (12.0 + w);
            let mut out = [0.0];
            plan.trajectory.evaluate_at(s, 0, &mut out).unwrap();
            assert!((out[0] - exact).abs() < 1e-13, "w={w} s={s}: {} vs {exact}", out[0]);
        }
        let cost = 360.0 * (w + 2.0) / (w + 12.0);
        assert!((plan.trajectory.cost() - cost).abs() < 1e-10 * cost, "{} vs {cost}", plan.trajectory.cost());
    }
}

/// docs/corrections.md, point 1: the counter-example: n = 2, velocities fixed at 0, weight w on both positions.
#[test]
fn notes_counter_example() {
    for w in [0.5, 24.0, 100.0] {
        let start = end(vec![Condition::Weighted(w), Condition::Fixed], vec![0.0, 0.0]);
        let stop = end(vec![Condition::Weighted(w), Condition::Fixed], vec![1.0, 0.0]);
        let plan = plan(2, 0.0, 1.0, &start, &stop).unwrap();
        let mut out = [0.0];
        plan.trajectory.evaluate_at(0.0, 0, &mut out).unwrap();
        assert!((out[0] - 12.0 / (w + 24.0)).abs() < 1e-13);
        plan.trajectory.evaluate_at(1.0, 0, &mut out).unwrap();
        assert!((out[0] - (w + 12.0) / (w + 24.0)).abs() < 1e-13);
    }
}

#[test]
fn ill_posed_is_an_error() {
    let start = end(vec![Condition::Fixed, Condition::Natural, Condition::Natural], vec![0.0, 0.0, 0.0]);
    let stop = end(vec![Condition::Fixed, Condition::Natural, Condition::Natural], vec![1.0, 0.0, 0.0]);
    let error = plan(3, 0.0, 1.0, &start, &stop).unwrap_err();
    assert_eq!(error.kind, ErrorKind::IllPosed);
    assert!(error.message().contains("velocity"), "{}", error.message());
    // Degenerate but unique (2(k+1) = n): minimum snap with position and velocity fixed.
    let start = end(vec![Condition::Fixed, Condition::Fixed, Condition::Natural, Condition::Natural], vec![0.0; 4]);
    let stop = end(vec![Condition::Fixed, Condition::Fixed, Condition::Natural, Condition::Natural], vec![1.0, 0.0, 0.0, 0.0]);
    let plan = plan(4, 0.0, 1.0, &start, &stop).unwrap();
    let mut out = [0.0];
    plan.trajectory.evaluate_at(0.3, 0, &mut out).unwrap();
    assert!((out[0] - (3.0 * 0.09 - 2.0 * 0.027)).abs() < 1e-13);
}

#[test]
fn rational_rank_matches_the_contiguous_rule() {
    for n in 1..=8 {
        for k0 in 0..=n {
            for kt in 0..=n {
                let a: Vec<bool> = (0..n).map(|i| i < k0).collect();
                let b: Vec<bool> = (0..n).map(|i| i < kt).collect();
                let exact = rank_of(n, [&a, &b], [None, None]) == n;
                assert_eq!(exact, k0 + kt >= n, "n={n} k0={k0} kt={kt}");
            }
        }
    }
}

/// Both formulations, and the batch kernels, give the same optimum (order 6, mixed
/// fixed / natural / weighted entries).
#[test]
fn formulations_and_kernels_agree() {
    let n = 6;
    let start = EndConditions {
        conditions: vec![Condition::Fixed, Condition::Weighted(2.0), Condition::Natural, Condition::Fixed, Condition::Natural, Condition::Weighted(0.5)],
        matrix: None,
    };
    let end = EndConditions {
        conditions: vec![Condition::Fixed, Condition::Fixed, Condition::Weighted(8.0), Condition::Natural, Condition::Natural, Condition::Natural],
        matrix: None,
    };
    let solver = Solver::new(n, &start, &end).unwrap();
    // f: fixed (start 0, start 3, end 0, end 1); t: weighted (start 1, start 5, end 2).
    let f = [0.1, -0.5, 1.0, 0.2];
    let t = [0.3, 2.0, -1.0];
    let mut results = Vec::new();
    let bases = bases_cache(n);
    let fixed = vec![0, 3, 6, 7];
    let weighted = vec![(1, 2.0), (5, 0.5), (8, 8.0)];
    let (prows, prt) = penalty_rows(n, &weighted, &[]);
    for formulation in [Formulation::Bernstein, Formulation::Control] {
        let asm = assemble(&bases, formulation, &fixed, &prows, &prt).unwrap();
        let (yf, yt, _) = reduce(&asm, &fixed).unwrap();
        let y = &yf * DVector::from_column_slice(&f) + &yt * DVector::from_column_slice(&t);
        let b: Vec<f64> = match &asm.to_b {
            None => y.iter().copied().collect(),
            Some(m) => (m * &y).iter().copied().collect(),
        };
        results.push(b);
    }
    let solution = solver.solve(&f, &t).unwrap();
    for b in &results {
        for (x, y) in b.iter().zip(&solution.coefficients) {
            assert!((x - y).abs() < 1e-10, "{x} vs {y}");
        }
    }
    // The batch kernels (general group and allocation-free) on the same plan.
    let keyed_fixed = fixed.clone();
    let keyed_weighted: Vec<usize> = weighted.iter().map(|w| w.0).collect();
    for formulation in [Formulation::Bernstein, Formulation::Control] {
        let group = BatchGroup::new(n, formulation, keyed_fixed.clone(), keyed_weighted.clone()).unwrap();
        let (b, cost, _) = group.solve(&f, &t, &[2.0, 0.5, 8.0]).unwrap();
        for (x, y) in b.iter().zip(&solution.coefficients) {
            assert!((x - y).abs() < 1e-10, "{formulation:?}: {x} vs {y}");
        }
        assert!((cost - solution.cost).abs() < 1e-9 * solution.cost);
    }
}

#[test]
fn rejects_bad_weights() {
    let start = end(vec![Condition::Fixed, Condition::Fixed, Condition::Weighted(-1.0)], vec![0.0; 3]);
    let stop = end(vec![Condition::Fixed, Condition::Fixed, Condition::Natural], vec![1.0, 0.0, 0.0]);
    let e = plan(3, 0.0, 1.0, &start, &stop).unwrap_err();
    assert_eq!(e.argument, "initial[1].weight");
    let start = end(vec![Condition::Fixed, Condition::Fixed, Condition::Weighted(f64::NAN)], vec![0.0; 3]);
    assert!(plan(3, 0.0, 1.0, &start, &stop).is_err());
}

/// Inputs that panicked (found by tests/no_panics.rs): a batch plan assembled by hand whose
/// parts disagree, a degree whose coefficient count overflows, a matrix weight checked against
/// order 0.
#[test]
fn malformed_batch_plans_and_orders_are_errors() {
    let plan = BatchPlan {
        order: 2,
        output: BatchOutput { coefficients: vec![0.0, 0.0, 1.0, 1.0], cost: vec![], condition: vec![1.0] },
        durations: vec![1.0],
        start_times: vec![],
        weights: vec![],
    };
    assert_eq!(evaluate_batch_at(&plan, &[0.5], 0).unwrap_err().argument, "plan");
    let plan = BatchPlan { order: 0, ..plan };
    assert_eq!(evaluate_batch_at(&plan, &[0.5], 0).unwrap_err().argument, "plan.order");
    assert_eq!(evaluate_batch(&[], usize::MAX, &[1.0], &[0.5], 0).unwrap_err().argument, "coefficients");
    let matrix = MatrixWeight { orders: vec![0], weight: vec![1.0] };
    assert_eq!(check_matrix_weight(Side::Start, &matrix, 0).unwrap_err().argument, "order");
    // The duration's exponent of orders beyond i32 saturates (its negation overflowed).
    assert_eq!(physical_weight(1.0, usize::MAX, 0, 2.0), 0.0);
    assert_eq!(normalized_weight(1.0, usize::MAX, 0, 2.0), f64::INFINITY);
    assert!(evaluate_batch(&[0.0, 1.0], 1, &[1.0], &[0.5], 1 << 31).is_ok());
}

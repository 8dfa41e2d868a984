//! Solving the junction conditions of one axis (m = n - 1) exactly: starting structures and
//! values, Newton's method on the scaled residuals of [`super::arcs`], and the optimality
//! check.
//!
//! The structure comes first from the large-duration limit: the unconstrained minimum-effort
//! solution of order n - 1 (the Beta function I_s(n - 1, n - 1)) misses the end values of
//! x^(n-1), which a short bang arc at each end restores, so the candidate is
//! bang, singular, bang with the singular control r = d/ds of that solution's x^(n-1). When
//! that candidate does not converge to a point meeting the optimality conditions (durations
//! closer to T_min, where r reaches the bound), the structure is read off the discretised QP
//! ([`super::solve::solve_axis`]): its runs of pieces at +U, at -U and inside the bounds, with
//! r and psi refitted to its durations; failing that, it is continued from a longer duration
//! ([`super::continuation`]).

use super::arcs::{chebyshev_values, coefficient_count, residuals_with, row_scales, singular_derivatives, violation, ArcKind, Candidate};
use super::discretisation::grid;
use super::continuation;
use super::solve::solve_axis;
use crate::minimum_time::normalized_control;
use crate::numerics::binomial;
use nalgebra::{DMatrix, DVector};

/// Newton iterations before a candidate is abandoned.
const ITERATIONS: usize = 60;

/// The scaled residual below which Newton's method has converged.
const RESIDUAL: f64 = 1e-14;

/// The optimality conditions hold to this fraction of their scales.
pub(super) const OPTIMALITY: f64 = 1e-9;

/// Why an axis has no exact solution.
#[derive(Clone, Debug)]
pub(super) enum Unresolved {
    /// No structure satisfied the optimality conditions; the smallest violation found.
    Structure(f64),
    /// The QP of the structure identification failed (its message).
    Identification(String),
}

/// The exact optimum of one axis at T = `ratio` T_min (normalised units), or why there is
/// none. Starting points, in order: the large-duration structure; the arcs of the discretised
/// QP on `intervals` pieces (grid containing `special`), then on four times as many (up to
/// [`super::MAX_INTERVALS`]); the continuation in the duration from a longer one.
pub(super) fn solve(order: usize, ratio: f64, intervals: usize, special: &[f64]) -> Result<Candidate, Unresolved> {
    let minimum_time_bound = normalized_control(order);
    let bound = minimum_time_bound * ratio.powi(order as i32);
    let mut best = f64::INFINITY;
    let accept = |solution: Option<Candidate>, best: &mut f64| -> Option<Candidate> {
        let solution = solution?;
        let v = violation(order, bound, &solution);
        if v <= OPTIMALITY && solution.unknowns[..solution.kinds.len()].iter().all(|d| *d > 0.0) {
            return Some(solution);
        }
        *best = best.min(v);
        None
    };
    if let Some(solution) = accept(newton(order, bound, three_arcs(order, bound)), &mut best) {
        return Ok(solution);
    }
    let mut failure = None;
    let finer = (4 * intervals).min(super::MAX_INTERVALS);
    let sizes = if finer > intervals { vec![intervals, finer] } else { vec![intervals] };
    for pieces in sizes {
        let breakpoints = grid(pieces, special);
        match solve_axis(order, order - 1, bound, &breakpoints) {
            Ok(controls) => {
                let guess = from_pieces(order, bound, &breakpoints, &controls);
                if let Some(solution) = accept(newton(order, bound, guess), &mut best) {
                    return Ok(solution);
                }
            }
            Err(e) => failure = Some(format!("{e:?}")),
        }
    }
    // The continuation among the symmetric candidates first; where it loses its way, without
    // the symmetry (each path meets structure changes the other misses).
    for symmetric in [true, false] {
        let rough = continuation::solve(order, ratio, |r| minimum_time_bound * r.powi(order as i32), symmetric);
        if let Some(solution) = accept(rough.and_then(|rough| newton(order, bound, rough)), &mut best) {
            return Ok(solution);
        }
    }
    match failure {
        Some(message) if !best.is_finite() => Err(Unresolved::Identification(message)),
        _ => Err(Unresolved::Structure(best)),
    }
}

/// Newton's method on the scaled residuals (central-difference Jacobian, SVD with column
/// equilibration, steps damped to keep every duration positive). None if it does not
/// converge.
///
/// A candidate whose arc kinds are the mirror image of themselves is solved among the
/// symmetric candidates (mirrored durations equal, r of the optimum's parity; see
/// [`directions`]): the optimum is symmetric, and the directions that break the symmetry move
/// the residuals so little at high orders that they leave the Jacobian nearly singular (order
/// 6 stalled at residuals of a few 1e-12 with them).
///
/// The residuals are those of the double-double simulation; the Jacobian is float64 until
/// its rounding stops the progress, then double-double (at order 12 the float64 chain of
/// arcs is only good to about 1e-10 of the end state's scale).
pub(super) fn newton(order: usize, bound: f64, candidate: Candidate) -> Option<Candidate> {
    newton_with(order, bound, candidate, true, true)
}

/// [`newton`] in float64 only, converged to 1e-11 of the scales, among the symmetric
/// candidates or not (the steps of the continuation in the duration, which [`newton`]
/// polishes at the end).
pub(super) fn rough_newton(order: usize, bound: f64, candidate: Candidate, symmetric: bool) -> Option<Candidate> {
    newton_with(order, bound, candidate, false, symmetric)
}

fn newton_with(order: usize, bound: f64, mut candidate: Candidate, precise: bool, symmetric: bool) -> Option<Candidate> {
    let arcs = candidate.kinds.len();
    let directions = directions(order, &candidate, symmetric);
    if directions.len() < candidate.unknowns.len() {
        symmetrise(order, &mut candidate);
    }
    let mut precise_jacobian = false;
    for _ in 0..ITERATIONS {
        let scales = row_scales(order, bound, &candidate);
        let f = residuals_with(order, bound, &candidate, &scales, precise);
        if !f.iter().all(|v| v.is_finite()) {
            return None;
        }
        let norm = f.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        if norm <= RESIDUAL {
            return Some(candidate);
        }
        let mut jacobian = DMatrix::<f64>::zeros(f.len(), directions.len());
        let mut column_scale = vec![1.0; directions.len()];
        for (i, direction) in directions.iter().enumerate() {
            let lead = direction[0];
            let z = candidate.unknowns[lead];
            // Double-double residuals have no float64 noise: a shorter difference step.
            let relative = if precise_jacobian { 1e-10 } else { 1e-7 };
            let step = if lead < arcs { relative * z.abs().max(1e-300) } else { relative * z.abs().max(1e-3) };
            let mut plus = candidate.clone();
            let mut minus = candidate.clone();
            for k in direction {
                plus.unknowns[*k] += step;
                minus.unknowns[*k] -= step;
            }
            let fp = residuals_with(order, bound, &plus, &scales, precise_jacobian);
            let fm = residuals_with(order, bound, &minus, &scales, precise_jacobian);
            let column: Vec<f64> = fp.iter().zip(&fm).map(|(a, b)| (a - b) / (2.0 * step)).collect();
            let largest = column.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            column_scale[i] = if largest > 0.0 && largest.is_finite() { 1.0 / largest } else { 1.0 };
            for (row, v) in column.iter().enumerate() {
                jacobian[(row, i)] = v * column_scale[i];
            }
        }
        let rhs = DVector::from_iterator(f.len(), f.iter().map(|v| -v));
        // SVD: the least-squares step stays defined where the structure is nearly
        // degenerate (an arc of almost zero length).
        let step = jacobian.svd(true, true).solve(&rhs, 1e-13).ok()?;
        let mut delta = vec![0.0; candidate.unknowns.len()];
        for ((direction, s), c) in directions.iter().zip(step.iter()).zip(&column_scale) {
            for k in direction {
                delta[*k] = s * c;
            }
        }
        // Damping: no duration may shrink by more than 90 % in one step.
        let mut factor = 1.0f64;
        for j in 0..arcs {
            let d = candidate.unknowns[j];
            if delta[j] < -0.9 * d {
                factor = factor.min(-0.9 * d / delta[j]);
            }
        }
        // Backtracking on the Euclidean norm of the scaled residuals.
        let two_norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let current_norm = two_norm(&f);
        let mut next = candidate.clone();
        let mut next_norm = f64::INFINITY;
        for _ in 0..12 {
            next = candidate.clone();
            for (z, d) in next.unknowns.iter_mut().zip(&delta) {
                *z += factor * d;
            }
            next_norm = two_norm(&residuals_with(order, bound, &next, &scales, precise));
            if next_norm.is_finite() && next_norm < current_norm {
                break;
            }
            factor *= 0.5;
        }
        if !next_norm.is_finite() {
            return None;
        }
        if precise && !precise_jacobian && (next_norm >= current_norm || (next_norm > 0.5 * current_norm && norm < 1e-8)) {
            // The float64 Jacobian's rounding stops or slows the progress: double-double from
            // here (from the better of the two points).
            precise_jacobian = true;
            if next_norm >= current_norm {
                continue;
            }
        }
        if next_norm >= current_norm && norm < 1e-11 {
            // Converged to rounding: the Jacobian's error limits the last digits.
            return Some(candidate);
        }
        candidate = next;
    }
    let f = residuals_with(order, bound, &candidate, &row_scales(order, bound, &candidate), precise);
    let norm = f.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    (norm <= 1e-11).then_some(candidate)
}

/// The singular coefficients and psi(0), psi'(0) of a candidate refitted to its durations:
/// every residual row (end state, switching conditions) is affine in them (the chain and
/// psi'' = r - u are linear in r), so the best ones in the least-squares sense of the scaled
/// rows come from one linear solve. Starting values from the discretised QP give the
/// durations well but r and psi poorly (psi not at all without a singular arc second).
fn fit_linear_unknowns(order: usize, bound: f64, candidate: &mut Candidate) {
    let arcs = candidate.kinds.len();
    let size = candidate.unknowns.len();
    let scales = row_scales(order, bound, candidate);
    let base = residuals_with(order, bound, candidate, &scales, false);
    let linear: Vec<usize> = (arcs..size).collect();
    let mut columns = Vec::with_capacity(linear.len());
    for &i in &linear {
        let step = candidate.unknowns[i].abs().max(if i < size - 2 { bound } else { 1.0 });
        let mut moved = candidate.clone();
        moved.unknowns[i] += step;
        let f = residuals_with(order, bound, &moved, &scales, false);
        columns.push(f.iter().zip(&base).map(|(a, b)| (a - b) / step).collect::<Vec<f64>>());
    }
    let norms: Vec<f64> = columns.iter().map(|c| c.iter().fold(0.0f64, |a, v| a.max(v.abs()))).collect();
    let matrix = DMatrix::from_fn(base.len(), linear.len(), |r, k| if norms[k] > 0.0 { columns[k][r] / norms[k] } else { 0.0 });
    let rhs = DVector::from_iterator(base.len(), base.iter().map(|v| -v));
    let Ok(delta) = matrix.svd(true, true).solve(&rhs, 1e-13) else { return };
    let mut fitted = candidate.clone();
    for (k, &i) in linear.iter().enumerate() {
        if norms[k] > 0.0 {
            fitted.unknowns[i] += delta[k] / norms[k];
        }
    }
    let after = residuals_with(order, bound, &fitted, &scales, false);
    let two_norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    if two_norm(&after) < two_norm(&base) {
        *candidate = fitted;
    }
}

/// Whether the arc kinds of a candidate are their own mirror image (u(1 - s) = (-1)^(n+1)
/// u(s): the same kinds read backwards for odd n, upper and lower exchanged for even n).
fn mirrored_kinds(order: usize, kinds: &[ArcKind]) -> bool {
    let mirror = |kind: ArcKind| match (kind, order % 2) {
        (ArcKind::Upper, 0) => ArcKind::Lower,
        (ArcKind::Lower, 0) => ArcKind::Upper,
        (kind, _) => kind,
    };
    kinds.iter().zip(kinds.iter().rev()).all(|(a, b)| *a == mirror(*b))
}

/// The directions Newton's method moves a candidate in: each a set of unknowns moved
/// together by the same amount. For mirrored kinds ([`mirrored_kinds`]), the symmetric
/// candidates: each pair of mirrored durations together (the middle arc alone), the
/// Chebyshev coefficients c_k of r (in 2s - 1) of the optimum's parity (k even for odd n, k odd
/// for even n: r(1 - s) = (-1)^(n+1) r(s)), psi(0) and psi'(0). Otherwise (or when not
/// `symmetric`) every unknown alone.
pub(super) fn directions(order: usize, candidate: &Candidate, symmetric: bool) -> Vec<Vec<usize>> {
    let arcs = candidate.kinds.len();
    let size = candidate.unknowns.len();
    if !symmetric || !mirrored_kinds(order, &candidate.kinds) {
        return (0..size).map(|i| vec![i]).collect();
    }
    let mut directions: Vec<Vec<usize>> = (0..arcs.div_ceil(2))
        .map(|j| if j == arcs - 1 - j { vec![j] } else { vec![j, arcs - 1 - j] })
        .collect();
    let count = coefficient_count(order);
    let parity = (order + 1) % 2;
    directions.extend((0..count).filter(|k| k % 2 == parity).map(|k| vec![arcs + k]));
    directions.extend([vec![arcs + count], vec![arcs + count + 1]]);
    directions
}

/// A candidate with mirrored kinds made exactly symmetric: mirrored durations replaced by
/// their mean, the coefficients of r of the other parity set to zero.
fn symmetrise(order: usize, candidate: &mut Candidate) {
    let arcs = candidate.kinds.len();
    for j in 0..arcs / 2 {
        let mean = 0.5 * (candidate.unknowns[j] + candidate.unknowns[arcs - 1 - j]);
        candidate.unknowns[j] = mean;
        candidate.unknowns[arcs - 1 - j] = mean;
    }
    let parity = (order + 1) % 2;
    for k in (0..coefficient_count(order)).filter(|k| k % 2 != parity) {
        candidate.unknowns[arcs + k] = 0.0;
    }
}

/// The coefficients c_k of sum_k c_k T_k(2 s - 1) interpolating `value` at count Chebyshev
/// points of [0, 1] (a square solve).
fn fit_singular(count: usize, value: impl Fn(f64) -> f64) -> Vec<f64> {
    if count == 0 {
        return Vec::new();
    }
    let ys: Vec<f64> = (0..count).map(|i| (std::f64::consts::PI * (i as f64 + 0.5) / count as f64).cos()).collect();
    let rows: Vec<Vec<f64>> = ys.iter().map(|y| chebyshev_values(*y, count)).collect();
    let matrix = DMatrix::from_fn(count, count, |i, k| rows[i][k]);
    let rhs = DVector::from_iterator(count, ys.iter().map(|y| value(0.5 * (1.0 + y))));
    matrix.lu().solve(&rhs).map(|c| c.iter().copied().collect()).unwrap_or_else(|| vec![0.0; count])
}

/// psi(0), psi'(0) that make psi = psi' = 0 at the end `a` of a first bang arc of sign
/// `sign` (psi'' = r - u, r taken constant at its start value).
fn switching_start(sign: f64, bound: f64, r0: f64, a: f64) -> [f64; 2] {
    let w = r0 - sign * bound;
    [0.5 * w * a * a, -w * a]
}

/// The large-duration candidate bang, singular, bang (see the module docs).
pub(super) fn three_arcs(order: usize, bound: f64) -> Candidate {
    let n = order;
    let m = n - 1;
    // v(s) = s^(m-1) (1-s)^(m-1) / B(m, m) in monomials (m <= 11: well within float64 for a
    // starting value); x^(n-1) = v^(m-1), r = v^(m).
    let beta_inverse = (m as f64) * binomial(2 * m - 1, m);
    let mut v = vec![0.0; 2 * m - 1];
    for j in 0..m {
        let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
        v[m - 1 + j] = sign * binomial(m - 1, j) * beta_inverse;
    }
    let derivative = |p: &[f64]| -> Vec<f64> { p.iter().enumerate().skip(1).map(|(k, c)| k as f64 * c).collect() };
    let mut top = v;
    for _ in 0..m - 1 {
        top = derivative(&top);
    }
    let control = derivative(&top);
    let value = |p: &[f64], s: f64| p.iter().rev().fold(0.0, |acc, c| acc * s + c);
    let (x0, x1) = (value(&top, 0.0), value(&top, 1.0));
    let first = if x0 >= 0.0 { ArcKind::Upper } else { ArcKind::Lower };
    let last = if x1 >= 0.0 { ArcKind::Lower } else { ArcKind::Upper };
    let (d0, d2) = (x0.abs() / bound, x1.abs() / bound);
    let count = coefficient_count(n);
    let c = fit_singular(count, |s| value(&control, s));
    let r0 = if count > 0 { singular_derivatives(&c, 0.0)[0] } else { 0.0 };
    let mut unknowns = vec![d0, 1.0 - d0 - d2, d2];
    unknowns.extend(c);
    unknowns.extend(switching_start(first.sign(), bound, r0, d0));
    Candidate { kinds: vec![first, ArcKind::Singular, last], unknowns }
}

/// A candidate from the controls of the discretised QP: its runs of pieces at +U, at -U and
/// inside the bounds (runs inside the bounds of at most two pieces between bang runs are the
/// ringing of a switching, not arcs), r fitted to the inside pieces.
fn from_pieces(order: usize, bound: f64, breakpoints: &[f64], controls: &[f64]) -> Candidate {
    let classify = |u: f64| {
        if u >= bound * (1.0 - 1e-9) {
            ArcKind::Upper
        } else if u <= -bound * (1.0 - 1e-9) {
            ArcKind::Lower
        } else {
            ArcKind::Singular
        }
    };
    let mut runs: Vec<(ArcKind, f64, usize)> = Vec::new();
    for (k, u) in controls.iter().enumerate() {
        let kind = classify(*u);
        let h = breakpoints[k + 1] - breakpoints[k];
        match runs.last_mut() {
            Some(last) if last.0 == kind => {
                last.1 += h;
                last.2 += 1;
            }
            _ => runs.push((kind, h, 1)),
        }
    }
    // Short inside runs between bang runs: a switching (split) or nothing (merge).
    let mut cleaned: Vec<(ArcKind, f64)> = Vec::new();
    let mut i = 0;
    while i < runs.len() {
        let (kind, h, pieces) = runs[i];
        let between = i > 0 && i + 1 < runs.len() && runs[i - 1].0 != ArcKind::Singular && runs[i + 1].0 != ArcKind::Singular;
        if kind == ArcKind::Singular && pieces <= 2 && between {
            if let Some(last) = cleaned.last_mut() {
                last.1 += 0.5 * h;
            }
            runs[i + 1].1 += 0.5 * h;
        } else if let Some(last) = cleaned.last_mut().filter(|l| l.0 == kind) {
            last.1 += h;
        } else {
            cleaned.push((kind, h));
        }
        i += 1;
    }
    let inside: Vec<(f64, f64)> = controls
        .iter()
        .enumerate()
        .filter(|(_, u)| classify(**u) == ArcKind::Singular)
        .map(|(k, u)| (0.5 * (breakpoints[k] + breakpoints[k + 1]), *u))
        .collect();
    let count = coefficient_count(order);
    let c = if count > 0 && inside.len() >= count {
        let rows: Vec<Vec<f64>> = inside.iter().map(|p| chebyshev_values(2.0 * p.0 - 1.0, count)).collect();
        let matrix = DMatrix::from_fn(inside.len(), count, |i, k| rows[i][k]);
        let rhs = DVector::from_iterator(inside.len(), inside.iter().map(|p| p.1));
        matrix.svd(true, true).solve(&rhs, 1e-12).map(|c| c.iter().copied().collect()).unwrap_or_else(|_| vec![0.0; count])
    } else {
        vec![0.0; count]
    };
    let kinds: Vec<ArcKind> = cleaned.iter().map(|r| r.0).collect();
    let mut unknowns: Vec<f64> = cleaned.iter().map(|r| r.1).collect();
    let r0 = if count > 0 { singular_derivatives(&c, 0.0)[0] } else { 0.0 };
    unknowns.extend(c);
    let psi = match (kinds.first(), kinds.get(1)) {
        (Some(first), Some(ArcKind::Singular)) if *first != ArcKind::Singular => {
            switching_start(first.sign(), bound, r0, unknowns[0])
        }
        _ => [0.0, 0.0],
    };
    unknowns.extend(psi);
    let mut candidate = Candidate { kinds, unknowns };
    fit_linear_unknowns(order, bound, &mut candidate);
    candidate
}

//! The discrete problem of one axis, whose controls identify the arc structure of the exact
//! optimum: Clarabel's interior-point solution (in scaled unknowns) fixes the active set
//! (pieces at +-U), one banded KKT solve gives the exact discrete optimum for that set,
//! primal-dual active-set steps correct it if it is inconsistent, and a minimum-norm change of
//! the free pieces makes the end state exact to rounding. Where that refinement loses the end
//! state (from order 6), the interior-point controls themselves are returned: only their runs
//! at +U, at -U and inside the bounds are used.

use crate::numerics::banded::BandMatrix;
use super::discretisation::{cost_blocks, end_state, end_state_moments, equalities};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::{DMatrix, DVector};

/// Stopping tolerances of the interior-point method (absolute and relative gap, feasibility).
const INTERIOR_POINT_TOLERANCE: f64 = 1e-10;

/// |u| at or above (1 - this) U counts as a piece on its bound in the interior-point solution.
const ACTIVE_FRACTION: f64 = 1e-6;

/// Primal-dual active-set steps before the interior-point solution is kept as it is.
const ACTIVE_SET_STEPS: usize = 8;

/// The contract on the end state: every component within this fraction of its scale.
pub(super) const END_STATE_TOLERANCE: f64 = 1e-10;

/// Why an axis could not be solved within the accuracy contract.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum AxisFailure {
    /// The interior-point method ended without a usable solution (its status).
    Solver(String),
    /// The end state is missed by this fraction of its scale.
    EndState(f64),
}

/// The discrete problem of one axis in normalised units.
struct AxisProblem {
    order: usize,
    /// Piece lengths h_k (K of them).
    h: Vec<f64>,
    bound: f64,
    /// Equality rows as (row, unknown, value) and their right-hand side.
    equalities: Vec<(usize, usize, f64)>,
    equality_rhs: Vec<f64>,
    /// Cost blocks (size^2 per piece) and the unknowns of each block (size per piece).
    blocks: Vec<f64>,
    local: Vec<usize>,
    size: usize,
}

impl AxisProblem {
    fn new(order: usize, cost_order: usize, bound: f64, breakpoints: &[f64]) -> Self {
        let h: Vec<f64> = breakpoints.windows(2).map(|w| w[1] - w[0]).collect();
        let (equalities, equality_rhs) = equalities(order, &h);
        let (blocks, local) = cost_blocks(order, cost_order, &h);
        AxisProblem { order, h, bound, equalities, equality_rhs, blocks, local, size: order - cost_order + 1 }
    }

    fn pieces(&self) -> usize {
        self.h.len()
    }

    fn unknowns(&self) -> usize {
        self.order * (self.pieces() + 1)
    }

    /// The entries of the cost matrix P (both triangles, duplicates not summed).
    fn cost_entries(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        let size = self.size;
        (0..self.pieces()).flat_map(move |k| {
            let local = &self.local[k * size..(k + 1) * size];
            let block = &self.blocks[k * size * size..(k + 1) * size * size];
            (0..size).flat_map(move |a| (0..size).map(move |b| (local[a], local[b], block[a * size + b])))
        })
    }

    /// The unknown z_k[n-1] (the top state of breakpoint k).
    fn top(&self, k: usize) -> usize {
        self.order * k + self.order - 1
    }

    /// The controls u_k = (z_(k+1)[n-1] - z_k[n-1]) / h_k of a vector of states.
    fn controls(&self, states: &[f64]) -> Vec<f64> {
        (0..self.pieces()).map(|k| (states[self.top(k + 1)] - states[self.top(k)]) / self.h[k]).collect()
    }
}

/// The normalised control on each piece of `breakpoints` of the optimum of the discrete
/// problem (T = 1, position 0 -> 1 at rest, |u| <= `bound`, cost order n - 1), with the end
/// state exact to the contract where the active-set refinement succeeds, else the
/// interior-point controls; every |u_k| <= bound.
pub(super) fn solve_axis(
    order: usize,
    cost_order: usize,
    bound: f64,
    breakpoints: &[f64],
) -> std::result::Result<Vec<f64>, AxisFailure> {
    let problem = AxisProblem::new(order, cost_order, bound, breakpoints);
    let (states, status) = interior_point(&problem)?;
    let u = problem.controls(&states);
    // The interior-point controls clamped to the bounds: the arc structure where the exact
    // discrete optimum is not reached (from order 6 its KKT solves lose the end state).
    let clamped: Vec<f64> = u.iter().map(|v| v.clamp(-bound, bound)).collect();
    let usable = matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved);
    let or_interior = |result: std::result::Result<Vec<f64>, AxisFailure>| match result {
        Err(AxisFailure::EndState(_)) if usable => Ok(clamped.clone()),
        other => other,
    };
    let threshold = bound * (1.0 - ACTIVE_FRACTION);
    let mut active: Vec<bool> = u.iter().map(|v| v.abs() >= threshold).collect();
    let mut sign: Vec<f64> = u.iter().map(|v| if *v >= 0.0 { 1.0 } else { -1.0 }).collect();
    for _ in 0..ACTIVE_SET_STEPS {
        let Some((refined, multipliers)) = equality_optimum(&problem, &active, &sign) else { break };
        let u_new = problem.controls(&refined);
        // Stationarity P z + C' lambda = 0 with each active bound row written as
        // sign (z_(k+1)[n-1] - z_k[n-1]) <= U h_k: a valid active bound has lambda >= 0.
        let over: Vec<bool> =
            (0..u_new.len()).map(|k| !active[k] && u_new[k].abs() > bound * (1.0 + 1e-12)).collect();
        let scale = 1.0 + multipliers.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let wrong: Vec<bool> = multipliers.iter().map(|v| *v < -1e-9 * scale).collect();
        if !over.iter().any(|o| *o) && !wrong.iter().any(|w| *w) {
            let free: Vec<bool> = active.iter().map(|a| !a).collect();
            let controls =
                u_new.iter().zip(&active).zip(&sign).map(|((v, a), s)| if *a { s * bound } else { *v }).collect();
            return or_interior(meet_end_state(order, controls, &free, breakpoints, bound));
        }
        let indices: Vec<usize> = (0..active.len()).filter(|k| active[*k]).collect();
        for k in 0..active.len() {
            if over[k] {
                sign[k] = if u_new[k] >= 0.0 { 1.0 } else { -1.0 };
                active[k] = true;
            }
        }
        for (index, w) in indices.iter().zip(&wrong) {
            if *w {
                active[*index] = false;
            }
        }
    }
    // No consistent active set (e.g. chattering near the junctions of higher-order singular
    // arcs, Fuller's phenomenon): keep the interior-point solution, accurate to its
    // tolerance, with the end state made exact.
    if !matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
        return Err(AxisFailure::Solver(status.to_string()));
    }
    let active: Vec<bool> = u.iter().map(|v| v.abs() >= threshold).collect();
    let free: Vec<bool> = active.iter().map(|a| !a).collect();
    let controls = u
        .iter()
        .zip(&active)
        .map(|(v, a)| if !*a { *v } else if *v >= 0.0 { bound } else { -bound })
        .collect();
    or_interior(meet_end_state(order, controls, &free, breakpoints, bound))
}

/// The QP of `problem` (cost order n - 1) solved by Clarabel's interior-point method, in
/// scaled unknowns: the states `z_k[i] = x^(i)(s_k) / S_i` (S_i the largest |x^(i)| of the
/// minimum-time profile, from 1 to about 1e13 at order 12) and the controls `w_k = u_k / U`
/// with `|w_k| <= 1`; the exact transition of the chain over each piece as equality rows, the
/// exact cost of each piece (x^(n-1) is linear on it). Unscaled, the interior-point method
/// fails from order 6. Returns the (unscaled) states and the solver status, or the status when
/// the solution is unusable (infeasible, not finite).
fn interior_point(problem: &AxisProblem) -> std::result::Result<(Vec<f64>, SolverStatus), AxisFailure> {
    debug_assert_eq!(problem.size, 2, "the cost order is n - 1");
    let n = problem.order;
    let pieces = problem.pieces();
    let states = n * (pieces + 1);
    let nv = states + pieces;
    let bound = problem.bound;
    let profile = crate::minimum_time::minimum_time_profile(n).map_err(|e| AxisFailure::Solver(e.to_string()))?;
    let scale: Vec<f64> = (0..n)
        .map(|i| {
            let b = crate::profile::NormalizedProfile::derivative_bound(&*profile, i).unwrap_or(1.0);
            if b > 0.0 && b.is_finite() { b } else { 1.0 }
        })
        .collect();
    let inverse_factorial = crate::numerics::inverse_factorials(n + 1);
    let top = n - 1;
    let w = |k: usize| states + k;
    let z = |k: usize, i: usize| n * k + i;
    // Cost / S_(n-1)^2: per piece h (z_top + c h / 2 w)^2 + c^2 h^3 / 12 w^2, c = U / S_(n-1),
    // as 1/2 x' P x (upper triangle).
    let c = bound / scale[top];
    let (mut rows, mut cols, mut values) = (Vec::new(), Vec::new(), Vec::new());
    for (k, &h) in problem.h.iter().enumerate() {
        let half = c * h / 2.0;
        rows.extend([z(k, top), z(k, top), w(k)]);
        cols.extend([z(k, top), w(k), w(k)]);
        values.extend([2.0 * h, 2.0 * h * half, 2.0 * h * (half * half + c * c * h * h / 12.0)]);
    }
    let cost = CscMatrix::new_from_triplets(nv, nv, rows, cols, values);
    // Equalities: rest at both ends, then the transitions.
    let (mut rows, mut cols, mut values) = (Vec::new(), Vec::new(), Vec::new());
    let mut rhs = Vec::new();
    for (row, k) in [(0, 0), (n, pieces)] {
        for i in 0..n {
            rows.push(row + i);
            cols.push(z(k, i));
            values.push(1.0);
            rhs.push(if k == pieces && i == 0 { 1.0 / scale[0] } else { 0.0 });
        }
    }
    for (k, &h) in problem.h.iter().enumerate() {
        for i in 0..n {
            let row = rhs.len();
            rows.push(row);
            cols.push(z(k + 1, i));
            values.push(1.0);
            for j in i..n {
                rows.push(row);
                cols.push(z(k, j));
                values.push(-h.powi((j - i) as i32) * inverse_factorial[j - i] * scale[j] / scale[i]);
            }
            rows.push(row);
            cols.push(w(k));
            values.push(-bound * h.powi((n - i) as i32) * inverse_factorial[n - i] / scale[i]);
            rhs.push(0.0);
        }
    }
    let n_eq = rhs.len();
    for k in 0..pieces {
        for (offset, sign) in [(0, 1.0), (pieces, -1.0)] {
            rows.push(n_eq + offset + k);
            cols.push(w(k));
            values.push(sign);
        }
    }
    rhs.extend(std::iter::repeat_n(1.0, 2 * pieces));
    let constraints = CscMatrix::new_from_triplets(n_eq + 2 * pieces, nv, rows, cols, values);
    let cones = [SupportedConeT::ZeroConeT(n_eq), SupportedConeT::NonnegativeConeT(2 * pieces)];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(INTERIOR_POINT_TOLERANCE)
        .tol_gap_rel(INTERIOR_POINT_TOLERANCE)
        .tol_feas(INTERIOR_POINT_TOLERANCE)
        .build()
        .map_err(|e| AxisFailure::Solver(format!("settings rejected: {e}")))?;
    let mut solver = DefaultSolver::new(&cost, &vec![0.0; nv], &constraints, &rhs, &cones, settings)
        .map_err(|e| AxisFailure::Solver(format!("problem rejected: {e}")))?;
    solver.solve();
    let status = solver.solution.status;
    let infeasible = matches!(
        status,
        SolverStatus::PrimalInfeasible
            | SolverStatus::DualInfeasible
            | SolverStatus::AlmostPrimalInfeasible
            | SolverStatus::AlmostDualInfeasible
    );
    let x = std::mem::take(&mut solver.solution.x);
    if infeasible || x.len() != nv || !x.iter().all(|v| v.is_finite()) {
        return Err(AxisFailure::Solver(status.to_string()));
    }
    let states: Vec<f64> = x[..states].iter().enumerate().map(|(v, zv)| zv * scale[v % n]).collect();
    Ok((states, status))
}

/// The exact optimum of the discrete problem with the pieces in `active` held at their bound
/// `sign[k] U` and no other bound: the KKT system [P C'; C 0] [z; lambda] = [0; d], solved
/// as a band matrix (unknowns ordered stage by stage) with one step of iterative refinement.
/// Returns the states and the multipliers of the active bound rows, or None if singular.
fn equality_optimum(problem: &AxisProblem, active: &[bool], sign: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
    let n = problem.order;
    let pieces = problem.pieces();
    let nv = problem.unknowns();
    let n_eq = problem.equality_rhs.len();
    let bound_rows: Vec<usize> = (0..pieces).filter(|k| active[*k]).collect();
    let size = nv + n_eq + bound_rows.len();
    // KKT index: states 0..nv, equality multipliers nv.., bound multipliers nv + n_eq...
    // Position in the band: z_0, its rest rows, then per piece k its transition rows, its
    // bound row (if active) and z_(k+1); the end rows last.
    let mut position = vec![0usize; size];
    let mut next = 0usize;
    let mut place = |index: usize, position: &mut Vec<usize>| {
        position[index] = next;
        next += 1;
    };
    for i in 0..n {
        place(i, &mut position);
    }
    for i in 0..n {
        place(nv + i, &mut position);
    }
    let mut bound_index = nv + n_eq;
    for k in 0..pieces {
        for i in 0..n - 1 {
            place(nv + 2 * n + (n - 1) * k + i, &mut position);
        }
        if active[k] {
            place(bound_index, &mut position);
            bound_index += 1;
        }
        for i in 0..n {
            place(n * (k + 1) + i, &mut position);
        }
    }
    for i in 0..n {
        place(nv + n + i, &mut position);
    }
    let mut entries: Vec<(usize, usize, f64)> = problem.cost_entries().collect();
    for &(r, c, v) in &problem.equalities {
        entries.push((nv + r, c, v));
        entries.push((c, nv + r, v));
    }
    for (j, &k) in bound_rows.iter().enumerate() {
        let row = nv + n_eq + j;
        for (column, value) in [(problem.top(k + 1), sign[k]), (problem.top(k), -sign[k])] {
            entries.push((row, column, value));
            entries.push((column, row, value));
        }
    }
    let bandwidth = entries.iter().map(|(r, c, _)| position[*r].abs_diff(position[*c])).max().unwrap_or(0);
    let mut matrix = BandMatrix::zeros(size, bandwidth, bandwidth);
    for (r, c, v) in entries {
        matrix.add(position[r], position[c], v);
    }
    let mut rhs = vec![0.0; size];
    for (i, v) in problem.equality_rhs.iter().enumerate() {
        rhs[position[nv + i]] = *v;
    }
    for (j, &k) in bound_rows.iter().enumerate() {
        rhs[position[nv + n_eq + j]] = problem.bound * problem.h[k];
    }
    let original = matrix.clone();
    let lu = matrix.factor()?;
    let mut solution = rhs.clone();
    lu.solve(&mut solution);
    // One step of iterative refinement (the system is badly scaled: h^(2n) next to 1).
    let product = original.multiply(&solution);
    let mut correction: Vec<f64> = rhs.iter().zip(&product).map(|(b, p)| b - p).collect();
    lu.solve(&mut correction);
    for (s, c) in solution.iter_mut().zip(&correction) {
        *s += c;
    }
    if !solution.iter().all(|v| v.is_finite()) {
        return None;
    }
    let states = (0..nv).map(|i| solution[position[i]]).collect();
    let multipliers = (0..bound_rows.len()).map(|j| solution[position[nv + n_eq + j]]).collect();
    Some((states, multipliers))
}

/// The minimum-norm change of the `free` pieces that makes the end state (1, 0, ..., 0)
/// exact to rounding (the KKT solve leaves ~1e-14; the end state is evaluated in
/// double-double, and a second pass removes the rounding of the first), the controls clipped
/// to +-bound, and the check of the end-state contract.
fn meet_end_state(
    order: usize,
    mut controls: Vec<f64>,
    free: &[bool],
    breakpoints: &[f64],
    bound: f64,
) -> std::result::Result<Vec<f64>, AxisFailure> {
    let n = order;
    let pieces = controls.len();
    let moments = end_state_moments(n, breakpoints);
    let target = |j: usize| if j == 0 { 1.0 } else { 0.0 };
    let free_pieces: Vec<usize> = (0..pieces).filter(|k| free[*k]).collect();
    if free_pieces.len() >= n {
        let matrix = DMatrix::from_fn(n, free_pieces.len(), |j, f| f64::from(moments[j * pieces + free_pieces[f]]));
        let svd = matrix.svd(true, true);
        let largest = svd.singular_values.iter().fold(0.0f64, |a, s| a.max(*s));
        // numpy's lstsq cut-off: eps max(rows, columns) times the largest singular value.
        let cutoff = f64::EPSILON * free_pieces.len().max(n) as f64 * largest;
        for _ in 0..2 {
            let reached = end_state(n, &moments, &controls);
            let missing = DVector::from_fn(n, |j, _| f64::from(-(reached[j] - target(j))));
            match svd.solve(&missing, cutoff) {
                Ok(change) if change.iter().all(|v| v.is_finite()) => {
                    for (f, k) in free_pieces.iter().enumerate() {
                        controls[*k] += change[f];
                    }
                }
                _ => break,
            }
        }
    }
    for u in controls.iter_mut() {
        *u = u.clamp(-bound, bound);
    }
    // Fail loudly rather than return a trajectory that misses its end state: each component
    // within END_STATE_TOLERANCE of its scale, sum_k |u_k moment_k| (at least 1).
    let reached = end_state(n, &moments, &controls);
    let mut worst = 0.0f64;
    for j in 0..n {
        let scale = (0..pieces)
            .map(|k| (f64::from(moments[j * pieces + k]) * controls[k]).abs())
            .sum::<f64>()
            .max(1.0);
        let residual = f64::from(reached[j] - target(j)).abs() / scale;
        worst = if residual.is_nan() { f64::INFINITY } else { worst.max(residual) };
    }
    if worst > END_STATE_TOLERANCE {
        return Err(AxisFailure::EndState(worst));
    }
    Ok(controls)
}

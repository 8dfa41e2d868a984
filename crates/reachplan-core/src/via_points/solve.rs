//! The optimality system of a via-point movement with given passage times: unknowns are the
//! free derivatives at the knots (1..n-1 at every via point, the free or weighted boundary
//! entries at the two ends), the criterion is a sum of per-segment quadratic forms (the
//! exact stiffness of `super::hermite`) plus the boundary penalties, and its normal
//! equations are block tridiagonal by knot: one symmetric positive definite system, assembled
//! block by block in its lower half, equilibrated (Jacobi) and solved by the block LDL^T of
//! `crate::numerics::block_tridiagonal`, with one step of iterative refinement when its pivot
//! ratio exceeds [`REFINEMENT_ABOVE`].
//!
//! Scaling: the unknown of order i at knot k is `c_k^i X^(i)(s_k)` with `c_k` the shorter of
//! the two adjacent segment widths, so that every segment sees its data as
//! `(w_j / c_k)^i <= 1` times an unknown (bounded conditioning at high orders).

use super::hermite::Segment;
use crate::error::{CoreError, Result};
use crate::numerics::banded::BandLu;
use crate::numerics::block_tridiagonal::{BlockLdl, BlockTridiagonal};
use super::MAX_VIA_ORDER;
use std::sync::Arc;

/// Above this pivot ratio of the equilibrated system float64 cannot meet the accuracy
/// contract (docs/via-points.md).
pub const CONDITION_LIMIT: f64 = 1e12;

/// Above this pivot ratio the solve takes one step of iterative refinement. Below it the
/// backward-stable LDL^T solution of the equilibrated system is accurate to a few ulps times
/// the ratio, which the step does not improve measurably (docs/via-points.md).
pub const REFINEMENT_ABOVE: f64 = 1e3;

/// One number per axis (inline up to three axes).
pub(crate) type Numbers = smallvec::SmallVec<[f64; 3]>;

/// One boundary entry in normalised units (derivative X^(i) = T^i x^(i)).
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum EndEntry {
    /// A hard condition: the value on each axis.
    Fixed(Numbers),
    /// Free.
    Natural,
    /// The penalty `1/2 wbar (X^(i) - target)^2` (0 < wbar < inf), one target per axis.
    Weighted { weight: f64, targets: Numbers },
}

/// A normalised matrix weight over some orders of one end, one target row per order.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct EndMatrix {
    pub orders: Vec<usize>,
    /// Row-major k x k.
    pub weight: Vec<f64>,
    /// targets[r][d]: order `orders[r]`, axis d.
    pub targets: Vec<Vec<f64>>,
}

/// The two ends of the movement in normalised units.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct End {
    /// One entry per order 0..n-1.
    pub entries: Vec<EndEntry>,
    pub matrix: Option<EndMatrix>,
}

/// The problem without its passage times.
#[derive(Clone, Debug)]
pub(crate) struct Problem {
    pub order: usize,
    pub dims: usize,
    pub ends: [End; 2],
    /// The via positions, row-major (m, dims): `via[k * dims + d]`.
    pub via: Vec<f64>,
    pub segment: Arc<Segment>,
}

/// The optimum for given knots.
#[derive(Clone, Debug)]
pub(crate) struct Solution {
    /// 0 = s_0 < s_1 < ... < s_(m+1) = 1.
    pub knots: Vec<f64>,
    /// `data[(k * n + i) * dims + d] = X_d^(i)(s_k)`, normalised derivatives.
    pub data: Vec<f64>,
    /// The pivot ratio `max d / min d` of the LDL^T factors of the equilibrated system (1
    /// when there is no unknown).
    pub condition: f64,
}

/// Marks a fixed entry in the index of the unknowns.
const FIXED: usize = usize::MAX;

impl Problem {
    /// The optimum through the via points at the normalised passage times `knots` (0 and 1
    /// included, strictly increasing: checked by the caller).
    ///
    /// The unknown of order i at knot k is `c_k^i X^(i)(s_k)` (module documentation); the
    /// normal equations are assembled segment by segment into one symmetric block-tridiagonal
    /// matrix (one block per knot), equilibrated, factored once and solved for every axis at
    /// once, with one step of iterative refinement above [`REFINEMENT_ABOVE`].
    pub(crate) fn solve(&self, knots: &[f64]) -> Result<Solution> {
        specialise!(self.order, Problem::solve_for, (self, knots))
    }

    /// [`Problem::solve_with`] for the order N (0: any order `n`), see `specialise!`.
    fn solve_for<const N: usize>(n: usize, problem: &Problem, knots: &[f64]) -> Result<Solution> {
        problem.solve_with(crate::specialised::<N>(n), knots)
    }

    /// The slots of the unknowns of each kind of knot (the left end, an interior knot, the
    /// right end): `slots[kind][i]`, the row of order i in the knot's block (FIXED for a known
    /// entry), and the orders of each kind that are free and known ([`Pattern`]).
    fn slots(&self, n: usize) -> ([[usize; MAX_VIA_ORDER]; 3], [Pattern; 3]) {
        let mut slots = [[FIXED; MAX_VIA_ORDER]; 3];
        let mut patterns = [Pattern { free: [0; MAX_VIA_ORDER], free_count: 0, known: [0; MAX_VIA_ORDER], known_count: 0 }; 3];
        for (kind, (row, pattern)) in slots.iter_mut().zip(&mut patterns).enumerate() {
            for (i, slot) in row.iter_mut().enumerate().take(n) {
                let is_free = match kind {
                    0 => !matches!(self.ends[0].entries[i], EndEntry::Fixed(_)),
                    2 => !matches!(self.ends[1].entries[i], EndEntry::Fixed(_)),
                    _ => i > 0,
                };
                if is_free {
                    *slot = pattern.free_count;
                    pattern.free[pattern.free_count] = i;
                    pattern.free_count += 1;
                } else {
                    pattern.known[pattern.known_count] = i;
                    pattern.known_count += 1;
                }
            }
        }
        (slots, patterns)
    }

    /// [`Problem::solve`] for the order `n` (a constant in each specialised copy).
    #[inline(always)]
    fn solve_with(&self, n: usize, knots: &[f64]) -> Result<Solution> {
        let dims = self.dims;
        let count = knots.len();
        let (slots, patterns) = self.slots(n);
        let free = patterns.map(|p| p.free_count);
        let kind = |k: usize| if k == 0 { 0 } else if k + 1 == count { 2 } else { 1 };
        // One block per knot, all of the largest size (the others padded with the identity).
        let size = if count > 2 { free[0].max(free[1]).max(free[2]) } else { free[0].max(free[2]) };
        let rows = count * size;
        // The known values (an end's value or a via position) and the powers c_k^-i of the knot
        // scales c_k (the shorter adjacent width).
        let mut data = vec![0.0; count * n * dims];
        let mut inverse_powers = vec![0.0; count * n];
        for k in 0..count {
            let left = if k > 0 { knots[k] - knots[k - 1] } else { f64::INFINITY };
            let right = if k + 1 < count { knots[k + 1] - knots[k] } else { f64::INFINITY };
            let inverse_scale = 1.0 / left.min(right);
            for (i, power) in inverse_powers[k * n..(k + 1) * n].iter_mut().enumerate() {
                *power = crate::numerics::powi(inverse_scale, i as i32);
            }
            let known = &mut data[k * n * dims..(k + 1) * n * dims];
            match kind(k) {
                1 => known[..dims].copy_from_slice(&self.via[(k - 1) * dims..k * dims]),
                e => {
                    for (i, entry) in self.ends[e / 2].entries.iter().enumerate() {
                        if let EndEntry::Fixed(values) = entry {
                            known[i * dims..(i + 1) * dims].copy_from_slice(values);
                        }
                    }
                }
            }
        }
        let mut matrix = BlockTridiagonal::zeros(count, size);
        let mut g = vec![0.0; rows * dims];
        self.add_segments(n, knots, &patterns, &inverse_powers, &data, &mut matrix, &mut g);
        for (e, end) in self.ends.iter().enumerate() {
            let knot = if e == 0 { 0 } else { count - 1 };
            let end_slots = &slots[2 * e];
            for (i, entry) in end.entries.iter().enumerate() {
                if let EndEntry::Weighted { weight, targets } = entry {
                    let target = |_: usize, d: usize| targets[d];
                    self.add_penalty(knot, &[i], &[*weight], &target, end_slots, &inverse_powers[knot * n..(knot + 1) * n], &data, &mut matrix, &mut g);
                }
            }
            if let Some(m) = &end.matrix {
                let target = |r: usize, d: usize| m.targets[r][d];
                self.add_penalty(knot, &m.orders, &m.weight, &target, end_slots, &inverse_powers[knot * n..(knot + 1) * n], &data, &mut matrix, &mut g);
            }
        }
        // The padding rows: the identity.
        for k in 0..count {
            let block = matrix.diagonal_block(k);
            for p in free[kind(k)]..size {
                block[p * size + p] = 1.0;
            }
        }
        let mut condition = 1.0;
        if rows > 0 {
            if !matrix.diagonal_is_positive() || g.iter().any(|v| !v.is_finite()) {
                return Err(ill_conditioned(f64::INFINITY));
            }
            // Equilibrated (Jacobi, `F A F` with `F = diag(a_jj^-1/2)`) before the pivoted LU,
            // whose pivot choices depend on the row scales. L D L^T needs no scaling: its
            // factors of `F A F` are `F L F^-1` and `F^2 D`, and its rounding errors are bounded
            // independently of the diagonal scaling (van der Sluis); the pivot ratio of the
            // equilibrated matrix is that of `d_j / a_jj`.
            let equilibrate: Vec<f64> = if n > SYMMETRIC_FACTOR_ORDER {
                let factors: Vec<f64> = matrix.diagonal_entries().map(|v| 1.0 / v.sqrt()).collect();
                matrix.scale(&factors);
                factors
            } else {
                Vec::new()
            };
            let factors = Factors::of(&matrix, n).ok_or_else(|| ill_conditioned(f64::INFINITY))?;
            condition = factors.pivot_ratio(&matrix);
            if !(condition <= CONDITION_LIMIT) {
                return Err(ill_conditioned(condition));
            }
            // Every axis at once: column d of the row-major (rows, dims) right-hand side.
            let mut x = g;
            for (r, e) in equilibrate.iter().enumerate() {
                for v in &mut x[r * dims..(r + 1) * dims] {
                    *v *= e;
                }
            }
            let refine = condition > REFINEMENT_ABOVE;
            let rhs = if refine { x.clone() } else { Vec::new() };
            factors.solve_columns(&mut x, dims);
            if refine {
                // One step of iterative refinement.
                let mut residual = matrix.multiply_columns(&x, dims);
                for (res, b) in residual.iter_mut().zip(&rhs) {
                    *res = b - *res;
                }
                factors.solve_columns(&mut residual, dims);
                for (v, correction) in x.iter_mut().zip(&residual) {
                    *v += correction;
                }
            }
            for (r, e) in equilibrate.iter().enumerate() {
                for v in &mut x[r * dims..(r + 1) * dims] {
                    *v *= e;
                }
            }
            for k in 0..count {
                for (i, slot) in slots[kind(k)].iter().enumerate().take(n) {
                    if *slot != FIXED {
                        let r = k * size + slot;
                        for d in 0..dims {
                            data[(k * n + i) * dims + d] = x[r * dims + d] * inverse_powers[k * n + i];
                        }
                    }
                }
            }
        }
        if data.iter().any(|v| !v.is_finite()) {
            return Err(ill_conditioned(f64::INFINITY));
        }
        Ok(Solution { knots: knots.to_vec(), data, condition })
    }

    /// Add every segment's effort `1/2 w^(1-2n) y^T K y` to the normal equations: the free
    /// pairs into the lower half of `matrix`, the known data into `g`. `n` is the order (a
    /// constant in each specialised copy, see `specialise!`). The segments between two
    /// interior knots take [`Problem::add_interior_segment`], the same arithmetic with their
    /// pattern of free and known orders written out.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn add_segments(
        &self,
        n: usize,
        knots: &[f64],
        patterns: &[Pattern; 3],
        inverse_powers: &[f64],
        data: &[f64],
        matrix: &mut BlockTridiagonal,
        g: &mut [f64],
    ) {
        let count = knots.len();
        let segments = count - 1;
        let interior: Side = (&ORDERS[1..n], &ORDERS[..1]);
        debug_assert!(count <= 2 || patterns[1].side() == interior);
        let side = |k: usize| if k == 0 { patterns[0].side() } else if k + 1 == count { patterns[2].side() } else { interior };
        self.add_segment(n, 0, knots, side(0), side(1), inverse_powers, data, matrix, g);
        // (At order 1 an interior segment has no free entry: nothing to add.)
        if segments > 2 && n > 1 {
            // The interior segments' known data (the two positions) enter g axis by axis,
            // through the products `e_a m_ab` of each free row a with each position b.
            let per_segment = 4 * (n - 1);
            let mut weights = vec![0.0; (segments - 2) * per_segment];
            for (j, segment_weights) in (1..segments - 1).zip(weights.chunks_exact_mut(per_segment)) {
                self.add_interior_segment(n, j, knots, inverse_powers, matrix, segment_weights);
            }
            let (dims, size) = (self.dims, matrix.block_size());
            for d in 0..dims {
                for (j, segment_weights) in (1..segments - 1).zip(weights.chunks_exact(per_segment)) {
                    let positions = [data[j * n * dims + d], data[(j + 1) * n * dims + d]];
                    for (side, side_weights) in segment_weights.chunks_exact(2 * (n - 1)).enumerate() {
                        for (pa, pair) in side_weights.chunks_exact(2).enumerate() {
                            let gd = &mut g[((j + side) * size + pa) * dims + d];
                            *gd += pair[0] * (0.0 - positions[0]);
                            *gd += pair[1] * (0.0 - positions[1]);
                        }
                    }
                }
            }
        }
        if segments > 1 {
            let j = segments - 1;
            self.add_segment(n, j, knots, side(j), side(j + 1), inverse_powers, data, matrix, g);
        }
    }

    /// Add the effort of segment j (knots j and j + 1, whose free and known orders are `left`
    /// and `right`).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn add_segment(
        &self,
        n: usize,
        j: usize,
        knots: &[f64],
        left: Side,
        right: Side,
        inverse_powers: &[f64],
        data: &[f64],
        matrix: &mut BlockTridiagonal,
        g: &mut [f64],
    ) {
        let dims = self.dims;
        let size = matrix.block_size();
        let stiffness = &self.segment.stiffness;
        let locals = 2 * n;
        let (multiplier, factors, scaled) = segment_scales(n, j, knots, inverse_powers);
        let (first, second, coupling) = matrix.segment_blocks(j);
        let sides = [left, right];
        for (side_a, (free_a, _)) in sides.iter().enumerate() {
            let block = if side_a == 0 { &mut *first } else { &mut *second };
            for (pa, &ia) in free_a.iter().enumerate() {
                let a = side_a * n + ia;
                let row = (j + side_a) * size + pa;
                let ea = scaled[a];
                let stiffness_row = &stiffness[a * locals..(a + 1) * locals];
                for (pb, &ib) in free_a[..=pa].iter().enumerate() {
                    let b = side_a * n + ib;
                    block[pa * size + pb] += ea * (multiplier * stiffness_row[b]) * scaled[b];
                }
                if side_a == 1 {
                    for (pb, &ib) in left.0.iter().enumerate() {
                        coupling[pa * size + pb] += ea * (multiplier * stiffness_row[ib]) * scaled[ib];
                    }
                }
                for (side_b, (_, known_b)) in sides.iter().enumerate() {
                    for &ib in known_b.iter() {
                        let b = side_b * n + ib;
                        let m = multiplier * stiffness_row[b];
                        let known = &data[((j + side_b) * n + ib) * dims..][..dims];
                        for (gd, value) in g[row * dims..(row + 1) * dims].iter_mut().zip(known) {
                            *gd += ea * m * (0.0 - factors[b] * value);
                        }
                    }
                }
            }
        }
    }

    /// [`Problem::add_segment`] for a segment between two interior knots (free orders 1..n-1,
    /// known position at each end), the same operations with the loops over the orders of
    /// constant length (`n` a constant in each specialised copy): the blocks into `matrix`,
    /// and for each free row (left side, then right) the products `e_a m_ab` with the two
    /// positions into `weights`, which [`Problem::add_segments`] applies to g axis by axis
    /// (the same terms in the same order).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn add_interior_segment(
        &self,
        n: usize,
        j: usize,
        knots: &[f64],
        inverse_powers: &[f64],
        matrix: &mut BlockTridiagonal,
        weights: &mut [f64],
    ) {
        let size = matrix.block_size();
        let locals = 2 * n;
        let stiffness = &self.segment.stiffness[..locals * locals];
        let (multiplier, _, scaled) = segment_scales(n, j, knots, inverse_powers);
        let (first, second, coupling) = matrix.segment_blocks(j);
        let free = n - 1;
        for side in 0..2 {
            let block = if side == 0 { &mut *first } else { &mut *second };
            for pa in 0..free {
                let a = side * n + 1 + pa;
                let ea = scaled[a];
                let stiffness_row = &stiffness[a * locals..][..locals];
                for pb in 0..=pa {
                    let b = side * n + 1 + pb;
                    block[pa * size + pb] += ea * (multiplier * stiffness_row[b]) * scaled[b];
                }
                if side == 1 {
                    for pb in 0..free {
                        let b = 1 + pb;
                        coupling[pa * size + pb] += ea * (multiplier * stiffness_row[b]) * scaled[b];
                    }
                }
                // The positions' factors w^0 are 1: `e_a m_ab (0 - 1 x_b)` is `e_a m_ab (0 - x_b)`.
                let pair = &mut weights[(side * free + pa) * 2..][..2];
                pair[0] = ea * (multiplier * stiffness_row[0]);
                pair[1] = ea * (multiplier * stiffness_row[n]);
            }
        }
    }

    /// Add the boundary penalty `1/2 (v - t)^T M (v - t)` of the variables `v_r =
    /// X^(orders[r])` of one end knot (M row-major, targets `target(row, axis)`) to the normal
    /// equations.
    #[allow(clippy::too_many_arguments)]
    fn add_penalty(
        &self,
        knot: usize,
        orders: &[usize],
        weight: &[f64],
        target: &dyn Fn(usize, usize) -> f64,
        slots: &[usize; MAX_VIA_ORDER],
        inverse_powers: &[f64],
        data: &[f64],
        matrix: &mut BlockTridiagonal,
        g: &mut [f64],
    ) {
        let n = self.order;
        let dims = self.dims;
        let size = matrix.block_size();
        let k = orders.len();
        let power = |order: usize| inverse_powers[order];
        let block = matrix.diagonal_block(knot);
        for (a, order_a) in orders.iter().enumerate() {
            let sa = slots[*order_a];
            if sa == FIXED {
                continue;
            }
            let row = knot * size + sa;
            let ea = power(*order_a);
            for (b, order_b) in orders.iter().enumerate() {
                let m = weight[a * k + b];
                if m == 0.0 {
                    continue;
                }
                let sb = slots[*order_b];
                if sb != FIXED {
                    if sb <= sa {
                        block[sa * size + sb] += ea * m * power(*order_b);
                    }
                    for d in 0..dims {
                        g[row * dims + d] += ea * m * target(b, d);
                    }
                } else {
                    for d in 0..dims {
                        let known = data[(knot * n + order_b) * dims + d];
                        g[row * dims + d] += ea * m * (target(b, d) - known);
                    }
                }
            }
        }
    }
}

/// The scales of segment j (`n` a constant in each specialised copy): the multiplier
/// `w^(1-2n)` of its effort, and for each local a = (side, order i) the factor `w^i` on its data
/// and `w^i / c^i` on its unknown (entry `j n + a` of the knot tables `inverse_powers`).
#[inline(always)]
fn segment_scales(n: usize, j: usize, knots: &[f64], inverse_powers: &[f64]) -> (f64, [f64; 2 * MAX_VIA_ORDER], [f64; 2 * MAX_VIA_ORDER]) {
    let w = knots[j + 1] - knots[j];
    let multiplier = crate::numerics::powi(w, 1 - 2 * n as i32);
    let mut factors = [0.0; 2 * MAX_VIA_ORDER];
    let mut scaled = [0.0; 2 * MAX_VIA_ORDER];
    let mut factor = 1.0;
    for i in 0..n {
        factors[i] = factor;
        factors[n + i] = factor;
        factor *= w;
    }
    let powers = &inverse_powers[j * n..(j + 2) * n];
    for a in 0..2 * n {
        scaled[a] = factors[a] * powers[a];
    }
    (multiplier, factors, scaled)
}

/// The orders 0, 1, 2, ...: an interior knot's free orders are `ORDERS[1..n]` (its rows 0 to
/// n - 2), its known one `ORDERS[..1]` (the position).
const ORDERS: [usize; MAX_VIA_ORDER] = {
    let mut orders = [0; MAX_VIA_ORDER];
    let mut i = 0;
    while i < MAX_VIA_ORDER {
        orders[i] = i;
        i += 1;
    }
    orders
};

/// The free orders of a knot (their rows in its block in this order) and its known orders.
type Side<'a> = (&'a [usize], &'a [usize]);

/// The free and the known orders of one kind of knot.
#[derive(Clone, Copy)]
struct Pattern {
    free: [usize; MAX_VIA_ORDER],
    free_count: usize,
    known: [usize; MAX_VIA_ORDER],
    known_count: usize,
}

impl Pattern {
    fn side(&self) -> Side<'_> {
        (&self.free[..self.free_count], &self.known[..self.known_count])
    }
}

impl Solution {
    /// `X_d^(i)(s_k)`.
    pub(crate) fn value(&self, n: usize, dims: usize, knot: usize, order: usize, d: usize) -> f64 {
        self.data[(knot * n + order) * dims + d]
    }

    /// The scaled Hermite data of segment j on axis d: `(w^i X^(i)(s_j), w^i X^(i)(s_(j+1)))`.
    pub(crate) fn segment_data(&self, n: usize, dims: usize, j: usize, d: usize) -> (Vec<f64>, Vec<f64>) {
        let w = self.knots[j + 1] - self.knots[j];
        let side = |k: usize| (0..n).map(|i| w.powi(i as i32) * self.value(n, dims, k, i, d)).collect();
        (side(j), side(j + 1))
    }

    /// The normalised criterion (plus the penalties) and its gradient with respect to the
    /// interior knots: for n >= 2,
    /// `dJ/ds_k = (-1)^(n-1) sum_d X_d'(s_k) [X_d^(2n-1)(s_k+) - X_d^(2n-1)(s_k-)]`, for n = 1
    /// `1/2 sum_d (X_d'(s_k+)^2 - X_d'(s_k-)^2)` (docs/via-points.md). The effort is the
    /// Bernstein Gram sum of the segments (the trajectory's arithmetic) up to order 8, the
    /// stiffness form `y^T K y` above; `weights` are those of the order (for orders up to 8).
    pub(crate) fn cost_and_gradient(&self, problem: &Problem, weights: &super::FloatWeights) -> (f64, Vec<f64>) {
        let n = problem.order;
        let dims = problem.dims;
        let segment = &problem.segment;
        let count = self.knots.len();
        let float = n <= super::FLOAT_TABLE_ORDER;
        let mut cost = if float { super::float_effort(self, n, dims, weights) } else { 0.0 };
        // top[j * dims + d]: the (2n-1)-th derivative on segment j.
        let mut top = vec![0.0; (count - 1) * dims];
        for j in 0..count - 1 {
            let w = self.knots[j + 1] - self.knots[j];
            for d in 0..dims {
                let (a, b) = self.segment_data(n, dims, j, d);
                let y: Vec<f64> = a.into_iter().chain(b).collect();
                if !float {
                    let mut quadratic = 0.0;
                    for r in 0..2 * n {
                        let row: f64 = (0..2 * n).map(|c| segment.stiffness[r * 2 * n + c] * y[c]).sum();
                        quadratic += y[r] * row;
                    }
                    cost += 0.5 * w.powi(1 - 2 * n as i32) * quadratic;
                }
                let t: f64 = segment.top.iter().zip(&y).map(|(l, v)| l * v).sum();
                top[j * dims + d] = t * w.powi(1 - 2 * n as i32);
            }
        }
        cost += penalties(problem, self);
        let sign = if n % 2 == 1 { 1.0 } else { -1.0 };
        let gradient = (1..count - 1)
            .map(|k| {
                (0..dims)
                    .map(|d| {
                        if n == 1 {
                            0.5 * (top[k * dims + d].powi(2) - top[(k - 1) * dims + d].powi(2))
                        } else {
                            sign * self.value(n, dims, k, 1, d) * (top[k * dims + d] - top[(k - 1) * dims + d])
                        }
                    })
                    .sum()
            })
            .collect();
        (cost, gradient)
    }
}

/// The boundary penalties of a solution (normalised units).
pub(crate) fn penalties(problem: &Problem, solution: &Solution) -> f64 {
    let n = problem.order;
    let dims = problem.dims;
    let count = solution.knots.len();
    let mut total = 0.0;
    for (e, end) in problem.ends.iter().enumerate() {
        let knot = if e == 0 { 0 } else { count - 1 };
        for (i, entry) in end.entries.iter().enumerate() {
            if let EndEntry::Weighted { weight, targets } = entry {
                for d in 0..dims {
                    let deviation = solution.value(n, dims, knot, i, d) - targets[d];
                    total += 0.5 * weight * deviation * deviation;
                }
            }
        }
        if let Some(m) = &end.matrix {
            let k = m.orders.len();
            for d in 0..dims {
                let deviation: Vec<f64> =
                    m.orders.iter().enumerate().map(|(r, o)| solution.value(n, dims, knot, *o, d) - m.targets[r][d]).collect();
                for r in 0..k {
                    for c in 0..k {
                        total += 0.5 * deviation[r] * m.weight[r * k + c] * deviation[c];
                    }
                }
            }
        }
    }
    total
}

/// Up to this order the equilibrated system is factored as `L D L^T` without pivoting; above
/// it the float64 rounding of the stiffness (entries up to ~1e13 that cancel) leaves its
/// smallest directions indefinite, and it is factored by the band LU with partial pivoting.
pub const SYMMETRIC_FACTOR_ORDER: usize = 8;

/// The factors of the equilibrated optimality system.
enum Factors {
    Symmetric(BlockLdl),
    Pivoted(BandLu),
}

impl Factors {
    /// The factors of `matrix` for the order `n` (None: a zero, negative or non-finite pivot).
    fn of(matrix: &BlockTridiagonal, n: usize) -> Option<Factors> {
        if n <= SYMMETRIC_FACTOR_ORDER {
            matrix.factor().map(Factors::Symmetric)
        } else {
            matrix.to_band().factor().map(Factors::Pivoted)
        }
    }

    /// The pivot ratio of the equilibrated matrix (`matrix`, the one factored: unscaled for
    /// L D L^T, equilibrated for the LU).
    fn pivot_ratio(&self, matrix: &BlockTridiagonal) -> f64 {
        match self {
            Factors::Symmetric(f) => f.equilibrated_pivot_ratio(matrix),
            Factors::Pivoted(f) => f.pivot_ratio(),
        }
    }

    fn solve_columns(&self, b: &mut [f64], columns: usize) {
        match self {
            Factors::Symmetric(f) => f.solve_columns(b, columns),
            Factors::Pivoted(f) => f.solve_columns(b, columns),
        }
    }
}

fn ill_conditioned(estimate: f64) -> CoreError {
    CoreError::ill_conditioned(
        "via_times",
        format!("passage times whose optimality system has a condition estimate of at most {CONDITION_LIMIT:e}"),
        format!("times with an estimate of {estimate:e}"),
    )
    .with_detail("float64 cannot meet the accuracy contract (docs/via-points.md): lower the order or spread the passage times")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::test_sequence;

    /// The interior segments' written-out assembly gives the bits of the general one: the
    /// same blocks, and the same right-hand side once its weights are applied.
    #[test]
    fn interior_segments_assemble_the_bits_of_the_general_segment() {
        let mut random = test_sequence(5);
        for n in 2..=MAX_VIA_ORDER {
            let dims = 2;
            let at_rest = || End { entries: (0..n).map(|_| EndEntry::Fixed(Numbers::from_slice(&[0.0, 0.0]))).collect(), matrix: None };
            let problem = Problem {
                order: n,
                dims,
                ends: [at_rest(), at_rest()],
                via: (0..3 * dims).map(|_| random()).collect(),
                segment: super::super::hermite::Segment::of_order(n),
            };
            let knots = [0.0, 0.21, 0.43, 0.6, 1.0];
            let count = knots.len();
            let data: Vec<f64> = (0..count * n * dims).map(|_| random()).collect();
            let inverse_powers: Vec<f64> = (0..count * n).map(|_| 1.0 + random()).collect();
            let interior: Side = (&ORDERS[1..n], &ORDERS[..1]);
            for j in 1..count - 2 {
                let mut general = BlockTridiagonal::zeros(count, n - 1);
                let mut general_g = vec![0.0; count * (n - 1) * dims];
                problem.add_segment(n, j, &knots, interior, interior, &inverse_powers, &data, &mut general, &mut general_g);
                let mut written = BlockTridiagonal::zeros(count, n - 1);
                let mut weights = vec![0.0; 4 * (n - 1)];
                problem.add_interior_segment(n, j, &knots, &inverse_powers, &mut written, &mut weights);
                let mut written_g = vec![0.0; count * (n - 1) * dims];
                for d in 0..dims {
                    let positions = [data[j * n * dims + d], data[(j + 1) * n * dims + d]];
                    for (side, side_weights) in weights.chunks_exact(2 * (n - 1)).enumerate() {
                        for (pa, pair) in side_weights.chunks_exact(2).enumerate() {
                            let gd = &mut written_g[((j + side) * (n - 1) + pa) * dims + d];
                            *gd += pair[0] * (0.0 - positions[0]);
                            *gd += pair[1] * (0.0 - positions[1]);
                        }
                    }
                }
                let x: Vec<f64> = (0..count * (n - 1)).map(|_| random()).collect();
                let (a, b) = (general.multiply_columns(&x, 1), written.multiply_columns(&x, 1));
                assert!(a.iter().zip(&b).all(|(u, v)| u.to_bits() == v.to_bits()), "n={n} j={j}: blocks differ");
                assert!(general_g.iter().zip(&written_g).all(|(u, v)| u.to_bits() == v.to_bits()), "n={n} j={j}: right-hand sides differ");
            }
        }
    }
}

//! The optimality system of a via-point movement with given passage times: unknowns are the
//! free derivatives at the knots (1..n-1 at every via point, the free or weighted boundary
//! entries at the two ends), the criterion is a sum of per-segment quadratic forms (the
//! exact stiffness of `super::hermite`) plus the boundary penalties, and its normal
//! equations are block tridiagonal by knot: one symmetric positive definite system, assembled
//! block row by block row (knot by knot) in its lower half. Up to
//! [`SYMMETRIC_FACTOR_ORDER`] each block row is eliminated as soon as it is assembled, by the
//! block LDL^T of `crate::numerics::block_tridiagonal` (no storage of the whole matrix before
//! the factorisation); above it the system is assembled whole, equilibrated (Jacobi) and
//! factored by the pivoted band LU. One step of iterative refinement follows when the pivot
//! ratio exceeds [`REFINEMENT_ABOVE`].
//!
//! Scaling: the unknown of order i at knot k is `c_k^i X^(i)(s_k)` with `c_k` the shorter of
//! the two adjacent segment widths, so that every segment sees its data as
//! `(w_j / c_k)^i <= 1` times an unknown (bounded conditioning at high orders).

use super::hermite::Segment;
use crate::error::{CoreError, Result};
use crate::numerics::banded::BandLu;
use crate::numerics::block_tridiagonal::{column_group, BlockLdl, BlockTridiagonal};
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
    /// normal equations are assembled knot by knot into one symmetric block-tridiagonal matrix
    /// (one block per knot), factored once (as it is assembled up to
    /// [`SYMMETRIC_FACTOR_ORDER`]) and solved for every axis at once, with one step of
    /// iterative refinement above [`REFINEMENT_ABOVE`].
    pub(crate) fn solve(&self, knots: Vec<f64>) -> Result<Solution> {
        specialise!(self.order, Problem::solve_for, (self, knots))
    }

    /// [`Problem::solve_with`] for the order N (0: any order `n`), see `specialise!`.
    fn solve_for<const N: usize>(n: usize, problem: &Problem, knots: Vec<f64>) -> Result<Solution> {
        problem.solve_with(crate::specialised::<N>(n), knots)
    }

    /// The unknowns' rows of a problem of `count` knots ([`Layout`]): the slots of the
    /// unknowns of each kind of knot (the left end, an interior knot, the right end),
    /// `slots[kind][i]`, the row of order i in the knot's block (FIXED for a known entry), the
    /// orders of each kind that are free and known ([`Pattern`]), and one block size for every
    /// knot, the largest (the others padded with the identity). (Built in place: it is a
    /// kilobyte.)
    fn layout(&self, n: usize, count: usize) -> Layout {
        let mut layout = Layout {
            slots: [[FIXED; MAX_VIA_ORDER]; 3],
            patterns: [Pattern { free: [0; MAX_VIA_ORDER], free_count: 0, known: [0; MAX_VIA_ORDER], known_count: 0 }; 3],
            size: 0,
        };
        for (kind, (row, pattern)) in layout.slots.iter_mut().zip(&mut layout.patterns).enumerate() {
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
        let free = layout.patterns.map(|p| p.free_count);
        layout.size = if count > 2 { free[0].max(free[1]).max(free[2]) } else { free[0].max(free[2]) };
        layout
    }

    /// [`Problem::solve`] for the order `n` (a constant in each specialised copy).
    ///
    /// Up to [`SYMMETRIC_FACTOR_ORDER`], with blocks of n - 1 or n unknowns (every plan with
    /// a via point), the system is eliminated knot by knot as it is assembled
    /// ([`Problem::eliminate_by_knot`]); otherwise it is assembled whole and factored
    /// ([`Problem::solve_assembled`]). Both assemble it by [`Problem::assemble_knot`] and
    /// factor it by the same arithmetic.
    #[inline(always)]
    fn solve_with(&self, n: usize, knots: Vec<f64>) -> Result<Solution> {
        let (data, condition) = self.knot_data(n, &knots)?;
        Ok(Solution { knots, data, condition })
    }

    /// The derivatives at every knot (`Solution::data`) and the pivot ratio
    /// ([`Problem::solve_with`]).
    #[inline(always)]
    fn knot_data(&self, n: usize, knots: &[f64]) -> Result<(Vec<f64>, f64)> {
        let dims = self.dims;
        let count = knots.len();
        let layout = self.layout(n, count);
        let size = layout.size;
        let mut data = self.known_data(n, knots);
        let mut condition = 1.0;
        let rows = count * size;
        if rows > 0 {
            // The right-hand sides (row-major (rows, dims): every axis at once), then the solution.
            let mut x = vec![0.0; rows * dims];
            // (The block size a constant in each copy of the knot-by-knot elimination.)
            condition = if n <= SYMMETRIC_FACTOR_ORDER && size == n - 1 {
                self.eliminate_by_knot(n, n - 1, knots, &layout, &data, &mut x)?
            } else if n <= SYMMETRIC_FACTOR_ORDER && size == n {
                self.eliminate_by_knot(n, n, knots, &layout, &data, &mut x)?
            } else {
                self.solve_assembled(n, knots, &layout, &data, &mut x)?
            };
            // (The number of axes a constant for one to three.)
            match dims {
                1 => store_solution::<1>(n, size, 1, knots, &layout, &x, &mut data),
                2 => store_solution::<2>(n, size, 2, knots, &layout, &x, &mut data),
                3 => store_solution::<3>(n, size, 3, knots, &layout, &x, &mut data),
                _ => store_solution::<0>(n, size, dims, knots, &layout, &x, &mut data),
            }
        }
        if !data.iter().fold(true, |all, v| all & crate::numerics::finite(*v)) {
            return Err(ill_conditioned(f64::INFINITY));
        }
        Ok((data, condition))
    }

    /// The data of every knot (`Solution::data`'s layout) with the known values written (an
    /// end's fixed entries, a via position) and zeros for the unknowns.
    fn known_data(&self, n: usize, knots: &[f64]) -> Vec<f64> {
        let dims = self.dims;
        let count = knots.len();
        let mut data = vec![0.0; count * n * dims];
        for (k, known) in data.chunks_exact_mut(n * dims).enumerate() {
            match knot_kind(k, count) {
                1 => crate::numerics::copy_short(&mut known[..dims], &self.via[(k - 1) * dims..k * dims]),
                e => {
                    for (i, entry) in self.ends[e / 2].entries.iter().enumerate() {
                        if let EndEntry::Fixed(values) = entry {
                            crate::numerics::copy_short(&mut known[i * dims..(i + 1) * dims], values);
                        }
                    }
                }
            }
        }
        data
    }

    /// The system solved while it is assembled (orders up to [`SYMMETRIC_FACTOR_ORDER`];
    /// `size`, the block size, a constant in each copy): knot by knot, its block row is
    /// assembled ([`Problem::assemble_knot`]), checked, eliminated and its right-hand sides
    /// `x` forward-substituted, while the next block row is still open. Then the pivot ratio,
    /// the back substitution into `x` and, above [`REFINEMENT_ABOVE`], one step of iterative
    /// refinement (with the system assembled again, whole, for its residual). The arithmetic
    /// is that of [`Problem::solve_assembled`]'s `L D L^T`, in another order of the blocks.
    /// Returns the pivot ratio.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn eliminate_by_knot(&self, n: usize, size: usize, knots: &[f64], layout: &Layout, data: &[f64], x: &mut [f64]) -> Result<f64> {
        let count = knots.len();
        let dims = self.dims;
        let mut factors = BlockLdl::in_place(BlockTridiagonal::zeros(count, size));
        let mut powers = KnotPowers::new(n, knots);
        for k in 0..count {
            let positions = self.assemble_knot(n, size, k, knots, layout, powers.of_knot(n, knots, k), data, factors.blocks_mut(), x);
            // (The elimination checks the diagonal of the block.)
            if !factors.eliminate_block(size, k) {
                return Err(ill_conditioned(f64::INFINITY));
            }
            // The right-hand sides by groups of columns (the loops over them of constant length;
            // one group for up to three axes).
            let positions = positions.as_ref();
            let finite = match dims {
                1 => self.finish_rows::<1>(n, size, k, positions, data, &factors, x, 0),
                2 => self.finish_rows::<2>(n, size, k, positions, data, &factors, x, 0),
                3 => self.finish_rows::<3>(n, size, k, positions, data, &factors, x, 0),
                _ => {
                    let mut finite = true;
                    let mut offset = 0;
                    while offset < dims {
                        let group = column_group(offset, dims);
                        finite &= match group {
                            1 => self.finish_rows::<1>(n, size, k, positions, data, &factors, x, offset),
                            2 => self.finish_rows::<2>(n, size, k, positions, data, &factors, x, offset),
                            _ => self.finish_rows::<3>(n, size, k, positions, data, &factors, x, offset),
                        };
                        offset += group;
                    }
                    finite
                }
            };
            if !finite {
                return Err(ill_conditioned(f64::INFINITY));
            }
        }
        let condition = factors.equilibrated_pivot_ratio();
        if !(condition <= CONDITION_LIMIT) {
            return Err(ill_conditioned(condition));
        }
        factors.backward(size, x, dims);
        if condition > REFINEMENT_ABOVE {
            let mut rhs = vec![0.0; x.len()];
            let matrix = self.assemble(n, knots, layout, data, &mut rhs);
            refine(&matrix, &rhs, x, dims, |residual| factors.solve_columns(residual, dims));
        }
        Ok(condition)
    }

    /// The columns `offset..offset + C` of the rows of knot k once its block is eliminated
    /// (`positions`: the weights of the known positions of segment k when it lies between two
    /// interior knots, which [`Problem::assemble_knot`] left to add): those positions added
    /// ([`add_positions`]), the rows of knot k checked and forward-substituted. Whether they
    /// were finite.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn finish_rows<const C: usize>(
        &self,
        n: usize,
        size: usize,
        k: usize,
        positions: Option<&PositionWeights>,
        data: &[f64],
        factors: &BlockLdl,
        x: &mut [f64],
        offset: usize,
    ) -> bool {
        let dims = self.dims;
        if let Some(weights) = positions {
            add_positions::<C>(n, size, dims, k, weights, data, x, offset);
        }
        let mut finite = true;
        for p in 0..size {
            for v in &x[(k * size + p) * dims + offset..][..C] {
                finite &= crate::numerics::finite(*v);
            }
        }
        factors.forward_group::<C>(size, k, x, dims, offset);
        finite
    }

    /// The system assembled whole ([`Problem::assemble`]) and then solved: equilibrated
    /// (Jacobi, `F A F` with `F = diag(a_jj^-1/2)`) before the pivoted LU above
    /// [`SYMMETRIC_FACTOR_ORDER`], whose pivot choices depend on the row scales; factored as
    /// `L D L^T` up to it, which needs no scaling: its factors of `F A F` are `F L F^-1` and
    /// `F^2 D`, and its rounding errors are bounded independently of the diagonal scaling (van
    /// der Sluis); the pivot ratio of the equilibrated matrix is that of `d_j / a_jj`. One step
    /// of iterative refinement above [`REFINEMENT_ABOVE`]. `x` holds the right-hand sides'
    /// storage (zeros) and receives the solution. Returns the pivot ratio. (One copy for every
    /// order: it solves the systems of the orders above [`SYMMETRIC_FACTOR_ORDER`] and a few
    /// others.)
    #[inline(never)]
    fn solve_assembled(&self, n: usize, knots: &[f64], layout: &Layout, data: &[f64], x: &mut [f64]) -> Result<f64> {
        let count = knots.len();
        let dims = self.dims;
        let mut matrix = self.assemble(n, knots, layout, data, x);
        if !(0..count).all(|k| matrix.diagonal_is_positive(k) && rows_are_finite(layout.size, k, x, dims)) {
            return Err(ill_conditioned(f64::INFINITY));
        }
        let equilibrate: Vec<f64> = if n > SYMMETRIC_FACTOR_ORDER {
            let factors: Vec<f64> = matrix.diagonal_entries().map(|v| 1.0 / v.sqrt()).collect();
            matrix.scale(&factors);
            factors
        } else {
            Vec::new()
        };
        let factors = Factors::of(&matrix, n).ok_or_else(|| ill_conditioned(f64::INFINITY))?;
        let condition = factors.pivot_ratio();
        if !(condition <= CONDITION_LIMIT) {
            return Err(ill_conditioned(condition));
        }
        // Every axis at once: column d of the row-major (rows, dims) right-hand side.
        for (r, e) in equilibrate.iter().enumerate() {
            for v in &mut x[r * dims..(r + 1) * dims] {
                *v *= e;
            }
        }
        let refine_step = condition > REFINEMENT_ABOVE;
        let rhs = if refine_step { x.to_vec() } else { Vec::new() };
        factors.solve_columns(x, dims);
        if refine_step {
            refine(&matrix, &rhs, x, dims, |residual| factors.solve_columns(residual, dims));
        }
        for (r, e) in equilibrate.iter().enumerate() {
            for v in &mut x[r * dims..(r + 1) * dims] {
                *v *= e;
            }
        }
        Ok(condition)
    }

    /// The whole system: the matrix, returned, and the right-hand sides added to `g` (zeros),
    /// block row by block row ([`Problem::assemble_knot`]). (One copy for every order.)
    #[inline(never)]
    fn assemble(&self, n: usize, knots: &[f64], layout: &Layout, data: &[f64], g: &mut [f64]) -> BlockTridiagonal {
        let count = knots.len();
        let mut matrix = BlockTridiagonal::zeros(count, layout.size);
        let mut powers = KnotPowers::new(n, knots);
        for k in 0..count {
            if let Some(weights) = self.assemble_knot(n, layout.size, k, knots, layout, powers.of_knot(n, knots, k), data, &mut matrix, g) {
                add_positions_of_every_axis(n, layout.size, self.dims, k, &weights, data, g);
            }
        }
        matrix
    }

    /// Complete the block row of knot k of the normal equations: add the effort of segment k
    /// (knots k and k + 1; the segment before it was added with knot k - 1) and the penalties
    /// of knot k (an end), then set the padding rows of its block to the identity. The
    /// diagonal block of knot k and the block (k, k - 1) are then complete, and so are the rows
    /// of knot k in `g` but for the known positions of a segment between two interior knots:
    /// their weights are returned, for the caller to add ([`add_positions`]). Segment k's
    /// terms of knot k + 1 are in place. The free pairs go into the lower half of `matrix`, the
    /// known data into `g`; `powers` are the powers `c^-i` of knots k and k + 1
    /// ([`knot_inverse_powers`]). `n` is the order and `size` the block size (constants in each
    /// specialised copy, see `specialise!`). Segments between two interior knots take
    /// [`Problem::add_interior_blocks`], the same arithmetic as [`Problem::add_segment`] with
    /// their pattern of free and known orders written out.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn assemble_knot(
        &self,
        n: usize,
        size: usize,
        k: usize,
        knots: &[f64],
        layout: &Layout,
        powers: [&[f64; MAX_VIA_ORDER]; 2],
        data: &[f64],
        matrix: &mut BlockTridiagonal,
        g: &mut [f64],
    ) -> Option<PositionWeights> {
        let count = knots.len();
        let interior: Side = (&ORDERS[1..n], &ORDERS[..1]);
        debug_assert!(count <= 2 || layout.patterns[1].side() == interior);
        let side = |k: usize| match knot_kind(k, count) {
            1 => interior,
            kind => layout.patterns[kind].side(),
        };
        let mut positions = None;
        if k > 0 && k + 2 < count {
            // (At order 1 an interior segment has no free entry: nothing to add.)
            if n > 1 {
                positions = Some(self.add_interior_blocks(n, size, k, knots, powers, matrix));
            }
        } else if k + 1 < count {
            self.add_segment(n, size, k, knots, side(k), side(k + 1), powers, data, matrix, g);
        }
        let kind = knot_kind(k, count);
        if kind != 1 {
            let end = &self.ends[kind / 2];
            let end_slots = &layout.slots[kind];
            for (i, entry) in end.entries.iter().enumerate() {
                if let EndEntry::Weighted { weight, targets } = entry {
                    let target = |_: usize, d: usize| targets[d];
                    self.add_penalty(k, &[i], &[*weight], &target, end_slots, &powers[0][..n], data, matrix, g);
                }
            }
            if let Some(m) = &end.matrix {
                let target = |r: usize, d: usize| m.targets[r][d];
                self.add_penalty(k, &m.orders, &m.weight, &target, end_slots, &powers[0][..n], data, matrix, g);
            }
        }
        // The padding rows: the identity.
        let block = matrix.diagonal_block(k);
        for p in layout.patterns[kind].free_count..size {
            block[p * size + p] = 1.0;
        }
        positions
    }

    /// Add the effort `1/2 w^(1-2n) y^T K y` of segment j (knots j and j + 1, whose free and
    /// known orders are `left` and `right`; `powers` those of its knots).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn add_segment(
        &self,
        n: usize,
        size: usize,
        j: usize,
        knots: &[f64],
        left: Side,
        right: Side,
        powers: [&[f64; MAX_VIA_ORDER]; 2],
        data: &[f64],
        matrix: &mut BlockTridiagonal,
        g: &mut [f64],
    ) {
        let dims = self.dims;
        let stiffness = &self.segment.stiffness;
        let locals = 2 * n;
        let (multiplier, factors, scaled) = segment_scales(n, j, knots, powers);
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

    /// The blocks of [`Problem::add_segment`] for a segment between two interior knots (free
    /// orders 1..n-1, known position at each end), the same operations with the loops over the
    /// orders of constant length (`n` a constant in each specialised copy), into `matrix`; and
    /// for each free row a (left side, then right) the products `e_a m_ab` with the two known
    /// positions b, returned: [`add_positions`] adds their terms to the right-hand sides (the
    /// same terms in the same order as `add_segment`).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn add_interior_blocks(
        &self,
        n: usize,
        size: usize,
        j: usize,
        knots: &[f64],
        powers: [&[f64; MAX_VIA_ORDER]; 2],
        matrix: &mut BlockTridiagonal,
    ) -> PositionWeights {
        let locals = 2 * n;
        let stiffness = &self.segment.stiffness[..locals * locals];
        let (multiplier, _, scaled) = segment_scales(n, j, knots, powers);
        let (first, second, coupling) = matrix.segment_blocks(j);
        let free = n - 1;
        let mut weights = [[0.0; 2]; 2 * MAX_VIA_ORDER];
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
                weights[side * free + pa] = [ea * (multiplier * stiffness_row[0]), ea * (multiplier * stiffness_row[n])];
            }
        }
        weights
    }

    /// Add the boundary penalty `1/2 (v - t)^T M (v - t)` of the variables `v_r =
    /// X^(orders[r])` of one end knot (M row-major, targets `target(row, axis)`;
    /// `inverse_powers` the knot's powers `c^-i`) to the normal equations.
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

/// The derivatives X^(i) = c_k^-i (c_k^i X^(i)) of the unknowns of the solution `x`
/// (row-major, `dims` columns, blocks of `size` rows) into `data` (`Solution::data`'s layout),
/// axis by axis (`D` the number of axes, 0: any `dims`).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn store_solution<const D: usize>(n: usize, size: usize, dims: usize, knots: &[f64], layout: &Layout, x: &[f64], data: &mut [f64]) {
    let dims = crate::specialised::<D>(dims);
    let count = knots.len();
    for (k, (solved, values)) in x.chunks_exact(size * dims).zip(data.chunks_exact_mut(n * dims)).enumerate() {
        let slots = &layout.slots[knot_kind(k, count)];
        let mut inverse_powers = [0.0; MAX_VIA_ORDER];
        knot_inverse_powers(n, knots, k, &mut inverse_powers);
        for d in 0..dims {
            for i in 0..n {
                if slots[i] != FIXED {
                    values[i * dims + d] = solved[slots[i] * dims + d] * inverse_powers[i];
                }
            }
        }
    }
}

/// Where the unknowns of a problem sit (orders up to n): for each kind of knot
/// ([`knot_kind`]) the row of each order in the knot's block (`slots[kind][i]`, FIXED for a
/// known entry) and its free and known orders, and the size of every block.
struct Layout {
    slots: [[usize; MAX_VIA_ORDER]; 3],
    patterns: [Pattern; 3],
    size: usize,
}

/// The kind of knot k of `count`: 0 the left end, 1 an interior knot (a via point), 2 the
/// right end.
#[inline(always)]
fn knot_kind(k: usize, count: usize) -> usize {
    if k == 0 {
        0
    } else if k + 1 == count {
        2
    } else {
        1
    }
}

/// The powers `c_k^-i`, i < n, of the scale `c_k` of knot k (the shorter of its adjacent
/// widths, module documentation) into `powers`.
#[inline(always)]
fn knot_inverse_powers(n: usize, knots: &[f64], k: usize, powers: &mut [f64; MAX_VIA_ORDER]) {
    let left = if k > 0 { knots[k] - knots[k - 1] } else { f64::INFINITY };
    let right = if k + 1 < knots.len() { knots[k + 1] - knots[k] } else { f64::INFINITY };
    // (A comparison: the widths are positive.)
    let inverse_scale = 1.0 / if left < right { left } else { right };
    for (i, power) in powers.iter_mut().enumerate().take(n) {
        *power = crate::numerics::powi(inverse_scale, i as i32);
    }
}

/// The powers `c^-i` of knots k and k + 1 ([`knot_inverse_powers`]) for a loop over the
/// knots in order: each knot's are computed once, in the step of the knot before it, into
/// the entry of its parity.
struct KnotPowers {
    storage: [[f64; MAX_VIA_ORDER]; 2],
}

impl KnotPowers {
    /// Ready for the step of knot 0 (`n` the order).
    #[inline(always)]
    fn new(n: usize, knots: &[f64]) -> Self {
        let mut powers = KnotPowers { storage: [[0.0; MAX_VIA_ORDER]; 2] };
        knot_inverse_powers(n, knots, 0, &mut powers.storage[0]);
        powers
    }

    /// The step of knot k (called for k = 0, 1, ... in turn): the powers of knots k and k + 1,
    /// those of k + 1 computed now (after the last knot, the second entry is not used).
    #[inline(always)]
    fn of_knot(&mut self, n: usize, knots: &[f64], k: usize) -> [&[f64; MAX_VIA_ORDER]; 2] {
        let (this, following) = (k % 2, (k + 1) % 2);
        if k + 1 < knots.len() {
            knot_inverse_powers(n, knots, k + 1, &mut self.storage[following]);
        }
        [&self.storage[this], &self.storage[following]]
    }
}

/// The known positions of a segment j between two interior knots as they enter the
/// right-hand sides ([`Problem::add_interior_blocks`]): for its free row a (left side, then
/// right; `a = side (n - 1) + order - 1`) the products `e_a m_ab` with its positions b (left,
/// right).
type PositionWeights = [[f64; 2]; 2 * MAX_VIA_ORDER];

/// Add the terms `e_a m_ab (0 - x_b)` of the known positions of segment j (its `weights`,
/// [`PositionWeights`]) to the columns `offset..offset + C` of the rows of knots j and j + 1 in
/// `g` (row-major, `dims` columns; blocks of `size` rows; `n` the order).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn add_positions<const C: usize>(n: usize, size: usize, dims: usize, j: usize, weights: &PositionWeights, data: &[f64], g: &mut [f64], offset: usize) {
    let free = n - 1;
    let mut left = [0.0; C];
    let mut right = [0.0; C];
    left.copy_from_slice(&data[j * n * dims + offset..][..C]);
    right.copy_from_slice(&data[(j + 1) * n * dims + offset..][..C]);
    for side in 0..2 {
        for pa in 0..free {
            let pair = weights[side * free + pa];
            let row = &mut g[((j + side) * size + pa) * dims + offset..][..C];
            for d in 0..C {
                row[d] += pair[0] * (0.0 - left[d]);
                row[d] += pair[1] * (0.0 - right[d]);
            }
        }
    }
}

/// [`add_positions`] for every column.
fn add_positions_of_every_axis(n: usize, size: usize, dims: usize, j: usize, weights: &PositionWeights, data: &[f64], g: &mut [f64]) {
    let mut offset = 0;
    while offset < dims {
        let group = column_group(offset, dims);
        match group {
            1 => add_positions::<1>(n, size, dims, j, weights, data, g, offset),
            2 => add_positions::<2>(n, size, dims, j, weights, data, g, offset),
            _ => add_positions::<3>(n, size, dims, j, weights, data, g, offset),
        }
        offset += group;
    }
}

/// Whether the right-hand sides of the rows of knot k in `g` (row-major, `dims` columns;
/// blocks of `size` rows) are finite.
fn rows_are_finite(size: usize, k: usize, g: &[f64], dims: usize) -> bool {
    g[k * size * dims..][..size * dims].iter().fold(true, |all, v| all & crate::numerics::finite(*v))
}

/// One step of iterative refinement of `x`, a solution of `matrix x = rhs` (`dims` columns),
/// with the solve of the factored matrix.
fn refine(matrix: &BlockTridiagonal, rhs: &[f64], x: &mut [f64], dims: usize, solve: impl Fn(&mut [f64])) {
    let mut residual = matrix.multiply_columns(x, dims);
    for (res, b) in residual.iter_mut().zip(rhs) {
        *res = b - *res;
    }
    solve(&mut residual);
    for (v, correction) in x.iter_mut().zip(&residual) {
        *v += correction;
    }
}

/// The scales of segment j (`n` a constant in each specialised copy): the multiplier
/// `w^(1-2n)` of its effort, and for each local a = (side, order i) the factor `w^i` on its data
/// and `w^i / c^i` on its unknown (`powers[side][i]`, the powers `c^-i` of its two knots).
#[inline(always)]
fn segment_scales(n: usize, j: usize, knots: &[f64], powers: [&[f64; MAX_VIA_ORDER]; 2]) -> (f64, [f64; 2 * MAX_VIA_ORDER], [f64; 2 * MAX_VIA_ORDER]) {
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
    for i in 0..n {
        scaled[i] = factors[i] * powers[0][i];
        scaled[n + i] = factors[n + i] * powers[1][i];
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

    /// The pivot ratio of the equilibrated matrix (of the unscaled matrix's L D L^T, or of the
    /// equilibrated matrix's LU).
    fn pivot_ratio(&self) -> f64 {
        match self {
            Factors::Symmetric(f) => f.equilibrated_pivot_ratio(),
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
    /// same blocks and the same right-hand side.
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
            let interior: Side = (&ORDERS[1..n], &ORDERS[..1]);
            for j in 1..count - 2 {
                let mut powers = [[0.0; MAX_VIA_ORDER]; 2];
                for power in powers.iter_mut().flat_map(|p| p[..n].iter_mut()) {
                    *power = 1.0 + random();
                }
                let mut general = BlockTridiagonal::zeros(count, n - 1);
                let mut general_g = vec![0.0; count * (n - 1) * dims];
                problem.add_segment(n, n - 1, j, &knots, interior, interior, [&powers[0], &powers[1]], &data, &mut general, &mut general_g);
                let mut written = BlockTridiagonal::zeros(count, n - 1);
                let mut written_g = vec![0.0; count * (n - 1) * dims];
                let weights = problem.add_interior_blocks(n, n - 1, j, &knots, [&powers[0], &powers[1]], &mut written);
                add_positions_of_every_axis(n, n - 1, dims, j, &weights, &data, &mut written_g);
                let x: Vec<f64> = (0..count * (n - 1)).map(|_| random()).collect();
                let (a, b) = (general.multiply_columns(&x, 1), written.multiply_columns(&x, 1));
                assert!(a.iter().zip(&b).all(|(u, v)| u.to_bits() == v.to_bits()), "n={n} j={j}: blocks differ");
                assert!(general_g.iter().zip(&written_g).all(|(u, v)| u.to_bits() == v.to_bits()), "n={n} j={j}: right-hand sides differ");
            }
        }
    }

    /// The knot-by-knot elimination gives the bits of the system assembled whole and then
    /// factored (the solution and the pivot ratio), with and without the refinement step,
    /// for fixed, natural and weighted ends and one to three axes.
    #[test]
    fn knot_by_knot_elimination_gives_the_bits_of_the_assembled_solve() {
        let mut random = test_sequence(11);
        let mut refined = 0;
        for n in 1..=SYMMETRIC_FACTOR_ORDER {
            for (case, dims) in [(0, 1), (1, 2), (2, 3), (3, 1), (4, 3)] {
                let entry = |i: usize, random: &mut dyn FnMut() -> f64| -> EndEntry {
                    let values = Numbers::from_iter((0..dims).map(|_| random()));
                    match (case + i) % 3 {
                        _ if i == 0 || case == 0 => EndEntry::Fixed(values),
                        0 => EndEntry::Natural,
                        1 => EndEntry::Weighted { weight: 0.5 + random(), targets: values },
                        _ => EndEntry::Fixed(values),
                    }
                };
                let ends = [0, 1].map(|_| End { entries: (0..n).map(|i| entry(i, &mut random)).collect(), matrix: None });
                let via_count = 3 + case * 4;
                let problem = Problem {
                    order: n,
                    dims,
                    ends,
                    via: (0..via_count * dims).map(|_| random()).collect(),
                    segment: super::super::hermite::Segment::of_order(n),
                };
                // Even widths, then widths that differ by up to 1e3 (larger pivot ratios).
                for spread in [0.0, 3.0] {
                    let widths: Vec<f64> = (0..=via_count).map(|_| 10f64.powf(spread * random())).collect();
                    let total: f64 = widths.iter().sum();
                    let mut knots = vec![0.0];
                    for w in &widths[..via_count] {
                        knots.push(knots[knots.len() - 1] + w / total);
                    }
                    knots.push(1.0);
                    let layout = problem.layout(n, knots.len());
                    let size = layout.size;
                    if size == 0 {
                        continue;
                    }
                    let data = problem.known_data(n, &knots);
                    let rows = knots.len() * size * dims;
                    let (mut fused, mut whole) = (vec![0.0; rows], vec![0.0; rows]);
                    let a = problem.eliminate_by_knot(n, size, &knots, &layout, &data, &mut fused);
                    let b = problem.solve_assembled(n, &knots, &layout, &data, &mut whole);
                    match (a, b) {
                        (Ok(a), Ok(b)) => {
                            assert_eq!(a.to_bits(), b.to_bits(), "n={n} case={case}: pivot ratios differ");
                            refined += usize::from(a > REFINEMENT_ABOVE);
                            assert!(fused.iter().zip(&whole).all(|(u, v)| u.to_bits() == v.to_bits()), "n={n} case={case}: solutions differ");
                        }
                        (a, b) => assert_eq!(a.is_ok(), b.is_ok(), "n={n} case={case}"),
                    }
                }
            }
        }
        assert!(refined > 0, "no case took the refinement step");
    }
}

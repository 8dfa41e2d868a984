//! The LDL^T factorisation of a symmetric positive definite block-tridiagonal matrix (no
//! pivoting: the factorisation of an SPD matrix is backward stable without it, like
//! Cholesky's).
//!
//! Used by the via-point optimality systems: one block of unknowns per knot, coupled to the
//! neighbouring knots only. Every block has the same size B; a knot with fewer unknowns is
//! padded with rows of the identity, which are uncoupled (their factors are the identity and
//! the other rows' factors do not change). Diagonal block k is stored in its lower half,
//! row-major B x B (its strict upper half is unused); the block (k + 1, k) below it whole,
//! row-major (rows of knot k + 1, columns of knot k).
//!
//! The factors keep the layout: `L` unit lower triangular with diagonal blocks `L_k` (in the
//! strict lower halves) and blocks `P_k` below them, `D` diagonal (on the diagonals; its
//! inverses are kept, and the factorisation and the solves multiply by them). Block by block:
//! `G = C_(k-1) L_(k-1)^-T`, `P_k = G D_(k-1)^-1`, `L_k D_k L_k^T = A_k - G P_k^T`. This is the
//! elimination of the band LDL^T in the same order of unknowns. A factorisation costs about
//! `2 K B^3` multiply-adds for K blocks, a solve `4 K B^2` per right-hand side.
//!
//! Block k is eliminated as soon as its own blocks (diagonal block k and the block (k, k - 1))
//! are complete: [`BlockLdl::in_place`] factors a matrix in its own storage block by block
//! ([`BlockLdl::eliminate_block`]), and the forward substitution of a right-hand side runs
//! block by block too ([`BlockLdl::forward_block`]), so that a caller that assembles the
//! matrix block row by block row can eliminate each block row while the next is assembled.
//! [`BlockTridiagonal::factor`] and [`BlockLdl::solve_columns`] are the same steps over all the
//! blocks.
//!
//! The routines are written once, for any block size, and inlined into one copy per block size
//! up to 8 and per group of 1 to 3 right-hand sides (the loops over a block have a constant
//! length and the sums stay in registers).

use super::banded::BandMatrix;

/// The largest block size (the via-point order 16 with every boundary entry free).
pub const MAX_BLOCK: usize = 16;

/// A symmetric block-tridiagonal matrix (see the module documentation for the layout).
#[derive(Clone, Debug)]
pub struct BlockTridiagonal {
    blocks: usize,
    size: usize,
    /// Diagonal block k at `k * B * B`: entry (p, q), q <= p, at `p * B + q`.
    diagonal: Vec<f64>,
    /// Block (k + 1, k) at `k * B * B`: entry (p, q) at `p * B + q`.
    lower: Vec<f64>,
}

/// The factors of a [`BlockTridiagonal`] matrix: `A = L D L^T` (module documentation), or
/// the factors of its first blocks while it is factored block by block.
#[derive(Clone, Debug)]
pub struct BlockLdl {
    /// The factors of the blocks before `eliminated`, the matrix's blocks from there on.
    factors: BlockTridiagonal,
    /// `1 / d_j`, row by row (the factorisation and the solves multiply by them).
    inverse_pivots: Vec<f64>,
    /// The number of blocks eliminated.
    eliminated: usize,
    /// The smallest and the largest `d_j / a_jj` of the eliminated blocks.
    ratios: (f64, f64),
}

/// Right-hand sides are processed in groups of at most this many columns (their sums held in
/// registers; each column's arithmetic does not depend on the others).
pub const GROUP: usize = 3;

/// The length of the group of right-hand sides that starts at column `offset` of `columns`
/// (at most [`GROUP`]; a caller that handles the columns group by group has one copy of its
/// code per length).
#[inline(always)]
pub fn column_group(offset: usize, columns: usize) -> usize {
    GROUP.min(columns - offset)
}

impl BlockTridiagonal {
    /// A zero matrix of `blocks` diagonal blocks of size `size` (at most [`MAX_BLOCK`]).
    pub fn zeros(blocks: usize, size: usize) -> Self {
        assert!(size <= MAX_BLOCK, "block size {size} above {MAX_BLOCK}");
        let area = size * size;
        BlockTridiagonal { blocks, size, diagonal: vec![0.0; blocks * area], lower: vec![0.0; blocks.saturating_sub(1) * area] }
    }

    /// The size B of every block.
    pub fn block_size(&self) -> usize {
        self.size
    }

    /// The number of rows, `blocks * size`.
    pub fn rows(&self) -> usize {
        self.blocks * self.size
    }

    /// Diagonal block k, row-major (its lower half is the matrix).
    #[inline(always)]
    pub fn diagonal_block(&mut self, k: usize) -> &mut [f64] {
        let area = self.size * self.size;
        &mut self.diagonal[k * area..(k + 1) * area]
    }

    /// The block (k + 1, k), row-major.
    #[inline(always)]
    #[cfg(test)]
    pub fn lower_block(&mut self, k: usize) -> &mut [f64] {
        let area = self.size * self.size;
        &mut self.lower[k * area..(k + 1) * area]
    }

    /// The blocks a segment between knots k and k + 1 touches: diagonal block k, diagonal
    /// block k + 1 and the block (k + 1, k).
    #[inline(always)]
    pub fn segment_blocks(&mut self, k: usize) -> (&mut [f64], &mut [f64], &mut [f64]) {
        let area = self.size * self.size;
        let (first, second) = self.diagonal[k * area..(k + 2) * area].split_at_mut(area);
        (first, second, &mut self.lower[k * area..(k + 1) * area])
    }

    /// The diagonal entries, row by row.
    pub fn diagonal_entries(&self) -> impl Iterator<Item = f64> + '_ {
        let b = self.size;
        // (Size 0: no blocks to chunk; the storage is empty.)
        self.diagonal.chunks_exact((b * b).max(1)).flat_map(move |block| (0..b).map(move |p| block[p * b + p]))
    }

    /// Whether every diagonal entry of diagonal block k is positive and finite.
    #[inline(always)]
    pub fn diagonal_is_positive(&self, k: usize) -> bool {
        let b = self.size;
        let block = &self.diagonal[k * b * b..][..b * b];
        let mut positive = true;
        for p in 0..b {
            let v = block[p * b + p];
            positive &= v > 0.0 && v <= f64::MAX;
        }
        positive
    }

    /// `A <- F A F` for the diagonal matrix F of `factors` (length `rows`).
    pub fn scale(&mut self, factors: &[f64]) {
        if self.size > 0 {
            specialise!(self.size, BlockTridiagonal::scale_for, (self, factors))
        }
    }

    fn scale_for<const B: usize>(b: usize, matrix: &mut BlockTridiagonal, factors: &[f64]) {
        let b = crate::specialised::<B>(b);
        for (k, block) in matrix.diagonal.chunks_exact_mut(b * b).enumerate() {
            let f = &factors[k * b..(k + 1) * b];
            for p in 0..b {
                for q in 0..=p {
                    block[p * b + q] *= f[p] * f[q];
                }
            }
        }
        for (k, block) in matrix.lower.chunks_exact_mut(b * b).enumerate() {
            let (columns, rows) = (&factors[k * b..(k + 1) * b], &factors[(k + 1) * b..(k + 2) * b]);
            for p in 0..b {
                for q in 0..b {
                    block[p * b + q] *= rows[p] * columns[q];
                }
            }
        }
    }

    /// `A X` for `columns` right-hand sides, X row-major `(rows, columns)`.
    pub fn multiply_columns(&self, x: &[f64], columns: usize) -> Vec<f64> {
        let b = self.size;
        let mut out = vec![0.0; self.rows() * columns];
        for k in 0..self.blocks {
            let block = &self.diagonal[k * b * b..][..b * b];
            for p in 0..b {
                for d in 0..columns {
                    let mut sum = 0.0;
                    for q in 0..b {
                        let v = if q <= p { block[p * b + q] } else { block[q * b + p] };
                        sum += v * x[(k * b + q) * columns + d];
                    }
                    if k > 0 {
                        let below = &self.lower[(k - 1) * b * b..][..b * b];
                        for q in 0..b {
                            sum += below[p * b + q] * x[((k - 1) * b + q) * columns + d];
                        }
                    }
                    if k + 1 < self.blocks {
                        let next = &self.lower[k * b * b..][..b * b];
                        for q in 0..b {
                            sum += next[q * b + p] * x[((k + 1) * b + q) * columns + d];
                        }
                    }
                    out[(k * b + p) * columns + d] = sum;
                }
            }
        }
        out
    }

    /// The same matrix as a general band matrix (both halves; half bandwidths 2B - 1).
    pub fn to_band(&self) -> BandMatrix {
        let b = self.size;
        let reach = (2 * b).saturating_sub(1);
        let mut band = BandMatrix::zeros(self.rows(), reach, reach);
        for k in 0..self.blocks {
            let block = &self.diagonal[k * b * b..][..b * b];
            for p in 0..b {
                for q in 0..=p {
                    let v = block[p * b + q];
                    band.add(k * b + p, k * b + q, v);
                    if q != p {
                        band.add(k * b + q, k * b + p, v);
                    }
                }
            }
            if k + 1 < self.blocks {
                let below = &self.lower[k * b * b..][..b * b];
                for p in 0..b {
                    for q in 0..b {
                        let v = below[p * b + q];
                        band.add((k + 1) * b + p, k * b + q, v);
                        band.add(k * b + q, (k + 1) * b + p, v);
                    }
                }
            }
        }
        band
    }

    /// The factorisation `A = L D L^T`, or None when a pivot of D is not positive and finite
    /// (A is not positive definite to working precision, or overflowed).
    pub fn factor(&self) -> Option<BlockLdl> {
        let mut factors = BlockLdl::in_place(self.clone());
        specialise!(self.size, BlockLdl::eliminate_all, (&mut factors)).then_some(factors)
    }
}

impl BlockLdl {
    /// The factorisation of `matrix` in its own storage, none of its blocks eliminated yet: its
    /// blocks may still be assembled ([`BlockLdl::blocks_mut`]) until they are eliminated, in
    /// order, by [`BlockLdl::eliminate_block`].
    pub fn in_place(matrix: BlockTridiagonal) -> BlockLdl {
        let rows = matrix.rows();
        BlockLdl { factors: matrix, inverse_pivots: vec![0.0; rows], eliminated: 0, ratios: (f64::INFINITY, 0.0) }
    }

    /// The storage: the factors of the eliminated blocks, the matrix's blocks after them (the
    /// only ones to change).
    #[inline(always)]
    pub fn blocks_mut(&mut self) -> &mut BlockTridiagonal {
        &mut self.factors
    }

    /// Every block of a matrix factored in place (`B` the block size, 0: any `b`; see
    /// `specialise!`); false when a pivot is not positive and finite.
    fn eliminate_all<const B: usize>(b: usize, factors: &mut BlockLdl) -> bool {
        let b = crate::specialised::<B>(b);
        (0..factors.factors.blocks).all(|k| factors.eliminate_block(b, k))
    }

    /// Eliminate block k, the next one (`b` the block size, a constant where the caller's is):
    /// its diagonal block and the block (k, k - 1) must be complete, those after it need not
    /// be. `G = C_(k-1) L_(k-1)^-T`, `P_k = G D_(k-1)^-1`, `L_k D_k L_k^T = A_k - G P_k^T`.
    /// False when an entry of the diagonal of A_k or a pivot is not positive and finite (the
    /// factors are then unusable).
    #[inline(always)]
    pub fn eliminate_block(&mut self, b: usize, k: usize) -> bool {
        debug_assert!(k == self.eliminated && b == self.factors.size);
        let area = b * b;
        let (done, rest) = self.factors.diagonal.split_at_mut(k * area);
        let block = &mut rest[..area];
        // The diagonal of A_k, for the pivot ratio; comparisons (NaN fails too).
        let mut diagonal = [0.0; MAX_BLOCK];
        let mut positive = true;
        for p in 0..b {
            let v = block[p * b + p];
            positive &= v > 0.0 && v <= f64::MAX;
            diagonal[p] = v;
        }
        if !positive {
            return false;
        }
        if k > 0 {
            // G = C_(k-1) L_(k-1)^-T, row-major.
            let mut g = [0.0; MAX_BLOCK * MAX_BLOCK];
            let previous = &done[(k - 1) * area..];
            let coupling = &mut self.factors.lower[(k - 1) * area..][..area];
            for p in 0..b {
                for q in 0..b {
                    let mut sum = coupling[p * b + q];
                    for l in 0..q {
                        sum -= g[p * b + l] * previous[q * b + l];
                    }
                    g[p * b + q] = sum;
                }
            }
            let inverse = &self.inverse_pivots[(k - 1) * b..k * b];
            for p in 0..b {
                for q in 0..b {
                    coupling[p * b + q] = g[p * b + q] * inverse[q];
                }
            }
            for p in 0..b {
                for q in 0..=p {
                    let mut sum = block[p * b + q];
                    for l in 0..b {
                        sum -= g[p * b + l] * coupling[q * b + l];
                    }
                    block[p * b + q] = sum;
                }
            }
        }
        // The products L[r][c] D[c] of the current row.
        let mut weighted = [0.0; MAX_BLOCK];
        let inverse_pivots = &mut self.inverse_pivots[k * b..(k + 1) * b];
        let (mut small, mut large) = self.ratios;
        for r in 0..b {
            for c in 0..r {
                let mut sum = block[r * b + c];
                for l in 0..c {
                    sum -= weighted[l] * block[c * b + l];
                }
                weighted[c] = sum;
                block[r * b + c] = sum * inverse_pivots[c];
            }
            let mut pivot = block[r * b + r];
            for c in 0..r {
                pivot -= weighted[c] * block[r * b + c];
            }
            // Comparisons (NaN must fail too).
            #[allow(clippy::neg_cmp_op_on_partial_ord)]
            if !(pivot > 0.0 && pivot <= f64::MAX) {
                return false;
            }
            block[r * b + r] = pivot;
            inverse_pivots[r] = 1.0 / pivot;
            // Comparisons: the pivot and the diagonal are positive and finite.
            let v = pivot / diagonal[r];
            small = if v < small { v } else { small };
            large = if v > large { v } else { large };
        }
        self.ratios = (small, large);
        self.eliminated = k + 1;
        true
    }

    /// `max d_j / min d_j` over the pivots of the equilibrated matrix `F A F` (`F =
    /// diag(a_jj^-1/2)`, `A` the matrix factored), `d_j / a_jj`: a cheap lower estimate of its
    /// condition number (1 without rows).
    pub fn equilibrated_pivot_ratio(&self) -> f64 {
        if self.factors.rows() > 0 {
            self.ratios.1 / self.ratios.0
        } else {
            1.0
        }
    }

    /// Solve `A X = B` in place for `columns` right-hand sides, B row-major `(rows, columns)`.
    pub fn solve_columns(&self, rhs: &mut [f64], columns: usize) {
        if self.factors.size > 0 {
            specialise!(self.factors.size, BlockLdl::solve_for, (self, rhs, columns))
        }
    }

    fn solve_for<const B: usize>(b: usize, factors: &BlockLdl, rhs: &mut [f64], columns: usize) {
        let b = crate::specialised::<B>(b);
        for k in 0..factors.factors.blocks {
            factors.forward_block(b, k, rhs, columns);
        }
        factors.backward(b, rhs, columns);
    }

    /// The forward substitution of block k of `columns` right-hand sides (row-major `(rows,
    /// columns)`; `b` the block size, a constant where the caller's is), once the blocks before
    /// it are done and block k is eliminated: its rows become `z_k = L_k^-1 (rhs_k - P_k
    /// z_(k-1))`. ([`BlockLdl::backward`] scales them by `D_k^-1` when it reads them.)
    #[inline(always)]
    pub fn forward_block(&self, b: usize, k: usize, rhs: &mut [f64], columns: usize) {
        let mut offset = 0;
        while offset < columns {
            let group = column_group(offset, columns);
            match group {
                1 => self.forward_group::<1>(b, k, rhs, columns, offset),
                2 => self.forward_group::<2>(b, k, rhs, columns, offset),
                _ => self.forward_group::<3>(b, k, rhs, columns, offset),
            }
            offset += group;
        }
    }

    /// The columns `offset..offset + C` (C at most [`GROUP`]) of [`BlockLdl::forward_block`]
    /// (each row's sums held in registers, stored once).
    #[inline(always)]
    pub fn forward_group<const C: usize>(&self, b: usize, k: usize, rhs: &mut [f64], stride: usize, offset: usize) {
        let a = &self.factors;
        let area = b * b;
        let at = |row: usize| row * stride + offset;
        // The values of block k before it (the rows of block k - 1, done) and of block k.
        let mut previous = [[0.0; C]; MAX_BLOCK];
        if k > 0 {
            for (q, values) in previous[..b].iter_mut().enumerate() {
                values.copy_from_slice(&rhs[at((k - 1) * b + q)..][..C]);
            }
        }
        let mut current = [[0.0; C]; MAX_BLOCK];
        let block = &a.diagonal[k * area..][..area];
        for p in 0..b {
            let mut sums = [0.0; C];
            sums.copy_from_slice(&rhs[at(k * b + p)..][..C]);
            if k > 0 {
                let coupling = &a.lower[(k - 1) * area..][..area];
                for q in 0..b {
                    let l = coupling[p * b + q];
                    for d in 0..C {
                        sums[d] -= l * previous[q][d];
                    }
                }
            }
            for q in 0..p {
                let l = block[p * b + q];
                for d in 0..C {
                    sums[d] -= l * current[q][d];
                }
            }
            current[p] = sums;
            rhs[at(k * b + p)..][..C].copy_from_slice(&sums);
        }
    }

    /// The backward substitution of `columns` right-hand sides after the forward substitution
    /// of every block (`b` the block size, a constant where the caller's is): `y = D^-1 z`,
    /// then `L^T x = y` from the last row up, `x_k = L_k^-T (y_k - P_(k+1)^T x_(k+1))`.
    #[inline(always)]
    pub fn backward(&self, b: usize, rhs: &mut [f64], columns: usize) {
        let mut offset = 0;
        while offset < columns {
            let group = column_group(offset, columns);
            match group {
                1 => self.backward_group::<1>(b, rhs, columns, offset),
                2 => self.backward_group::<2>(b, rhs, columns, offset),
                _ => self.backward_group::<3>(b, rhs, columns, offset),
            }
            offset += group;
        }
    }

    /// The columns `offset..offset + C` (C at most [`GROUP`]) of [`BlockLdl::backward`].
    #[inline(always)]
    fn backward_group<const C: usize>(&self, b: usize, rhs: &mut [f64], stride: usize, offset: usize) {
        let a = &self.factors;
        let area = b * b;
        let at = |row: usize| row * stride + offset;
        // The values of block k + 1 (copied at the end of each block: b rows of C values, held
        // in registers when b and C are constants) and of block k.
        let mut previous = [[0.0; C]; MAX_BLOCK];
        let mut current = [[0.0; C]; MAX_BLOCK];
        for k in (0..a.blocks).rev() {
            let block = &a.diagonal[k * area..][..area];
            for p in (0..b).rev() {
                let inverse = self.inverse_pivots[k * b + p];
                let mut sums = [0.0; C];
                for (sum, z) in sums.iter_mut().zip(&rhs[at(k * b + p)..][..C]) {
                    *sum = z * inverse;
                }
                if k + 1 < a.blocks {
                    let coupling = &a.lower[k * area..][..area];
                    for q in 0..b {
                        let l = coupling[q * b + p];
                        for d in 0..C {
                            sums[d] -= l * previous[q][d];
                        }
                    }
                }
                for q in p + 1..b {
                    let l = block[q * b + p];
                    for d in 0..C {
                        sums[d] -= l * current[q][d];
                    }
                }
                current[p] = sums;
                rhs[at(k * b + p)..][..C].copy_from_slice(&sums);
            }
            previous[..b].copy_from_slice(&current[..b]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    use crate::numerics::test_sequence as sequence;

    /// A random SPD block-tridiagonal matrix `F F^T + I` (F block lower bidiagonal with lower
    /// triangular diagonal blocks) and its dense copy.
    fn random_spd(blocks: usize, size: usize, random: &mut impl FnMut() -> f64) -> (BlockTridiagonal, DMatrix<f64>) {
        let rows = blocks * size;
        let mut factor = DMatrix::<f64>::zeros(rows, rows);
        for k in 0..blocks {
            for p in 0..size {
                for q in 0..=p {
                    factor[(k * size + p, k * size + q)] = random();
                }
                if k > 0 {
                    for q in 0..size {
                        factor[(k * size + p, (k - 1) * size + q)] = random();
                    }
                }
            }
        }
        let dense = &factor * factor.transpose() + DMatrix::<f64>::identity(rows, rows);
        let mut matrix = BlockTridiagonal::zeros(blocks, size);
        for k in 0..blocks {
            let block = matrix.diagonal_block(k);
            for p in 0..size {
                for q in 0..=p {
                    block[p * size + q] = dense[(k * size + p, k * size + q)];
                }
            }
            if k + 1 < blocks {
                let below = matrix.lower_block(k);
                for p in 0..size {
                    for q in 0..size {
                        below[p * size + q] = dense[((k + 1) * size + p, k * size + q)];
                    }
                }
            }
        }
        (matrix, dense)
    }

    #[test]
    fn solves_like_a_dense_cholesky_on_random_spd_block_tridiagonal_matrices() {
        let mut random = sequence(17);
        for (blocks, size) in [(1, 1), (5, 1), (40, 2), (41, 3), (60, 7), (20, 8), (9, 11), (3, 16), (1, 5)] {
            let (matrix, dense) = random_spd(blocks, size, &mut random);
            let rows = blocks * size;
            for columns in 1..=4 {
                let x: Vec<f64> = (0..rows * columns).map(|_| random()).collect();
                let product = matrix.multiply_columns(&x, columns);
                let dense_product = &dense * DMatrix::from_row_slice(rows, columns, &x);
                for r in 0..rows {
                    for d in 0..columns {
                        assert!((product[r * columns + d] - dense_product[(r, d)]).abs() < 1e-12);
                    }
                }
                let ldl = matrix.factor().expect("positive definite");
                let mut solution = product.clone();
                ldl.solve_columns(&mut solution, columns);
                let cholesky = dense.clone().cholesky().expect("positive definite");
                for d in 0..columns {
                    let rhs = DVector::from_iterator(rows, (0..rows).map(|r| product[r * columns + d]));
                    let expected = cholesky.solve(&rhs);
                    for r in 0..rows {
                        let (s, e) = (solution[r * columns + d], expected[r]);
                        assert!((s - e).abs() <= 1e-11 * (1.0 + e.abs()), "{blocks} blocks of {size}: {s} vs {e}");
                    }
                }
            }
            // The band copy holds the same matrix.
            let band = matrix.to_band();
            let x: Vec<f64> = (0..rows).map(|_| random()).collect();
            let (from_band, from_blocks) = (band.multiply(&x), matrix.multiply_columns(&x, 1));
            for (u, v) in from_band.iter().zip(&from_blocks) {
                assert!((u - v).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn several_columns_give_the_bits_of_one_column_at_a_time() {
        let mut random = sequence(23);
        let (matrix, _) = random_spd(19, 2, &mut random);
        let ldl = matrix.factor().expect("positive definite");
        let rows = matrix.rows();
        for columns in 2..=5 {
            let b: Vec<f64> = (0..rows * columns).map(|_| random()).collect();
            let mut together = b.clone();
            ldl.solve_columns(&mut together, columns);
            let product = matrix.multiply_columns(&b, columns);
            for d in 0..columns {
                let mut alone: Vec<f64> = (0..rows).map(|r| b[r * columns + d]).collect();
                let alone_product = matrix.multiply_columns(&alone, 1);
                ldl.solve_columns(&mut alone, 1);
                for r in 0..rows {
                    assert_eq!(together[r * columns + d].to_bits(), alone[r].to_bits());
                    assert_eq!(product[r * columns + d].to_bits(), alone_product[r].to_bits());
                }
            }
        }
    }

    #[test]
    fn an_indefinite_singular_or_nan_matrix_has_no_factors() {
        let mut indefinite = BlockTridiagonal::zeros(2, 1);
        indefinite.diagonal_block(0)[0] = 1.0;
        indefinite.lower_block(0)[0] = 2.0;
        indefinite.diagonal_block(1)[0] = 1.0;
        assert!(indefinite.factor().is_none());
        let mut singular = BlockTridiagonal::zeros(1, 2);
        singular.diagonal_block(0).copy_from_slice(&[1.0, 0.0, 1.0, 1.0]);
        assert!(singular.factor().is_none());
        let mut nan = BlockTridiagonal::zeros(1, 1);
        nan.diagonal_block(0)[0] = f64::NAN;
        assert!(nan.factor().is_none());
    }

    #[test]
    fn the_pivot_ratio_is_that_of_the_equilibrated_matrix() {
        // [[4, 2], [2, 9]] equilibrated is [[1, 1/3], [1/3, 1]]: pivots 1 and 8/9.
        let mut matrix = BlockTridiagonal::zeros(1, 2);
        matrix.diagonal_block(0).copy_from_slice(&[4.0, 0.0, 2.0, 9.0]);
        let ratio = matrix.factor().expect("positive definite").equilibrated_pivot_ratio();
        assert!((ratio - 9.0 / 8.0).abs() < 1e-15, "{ratio}");
        // A diagonal matrix equilibrates to the identity.
        let mut diagonal = BlockTridiagonal::zeros(1, 3);
        diagonal.diagonal_block(0).copy_from_slice(&[4.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.5]);
        assert_eq!(diagonal.factor().expect("positive definite").equilibrated_pivot_ratio(), 1.0);
        for empty in [BlockTridiagonal::zeros(0, 3), BlockTridiagonal::zeros(4, 0)] {
            assert_eq!(empty.factor().expect("empty").equilibrated_pivot_ratio(), 1.0);
        }
    }
}

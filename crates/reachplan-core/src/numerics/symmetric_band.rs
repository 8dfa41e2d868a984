//! The LDL^T factorisation of a symmetric positive definite band matrix (no pivoting: the
//! factorisation of an SPD matrix is backward stable without it, like Cholesky's, LAPACK's
//! `dpbtrf`).
//!
//! Used by the via-point optimality systems (block tridiagonal by knot, equilibrated to a unit
//! diagonal). Only the lower half is stored, by rows: row r holds the columns
//! `r - bandwidth ..= r` (the leading entries of the first rows are padding). A factorisation
//! costs about `N b^2 / 2` multiply-adds for N unknowns and half bandwidth b, a solve `2 N b`
//! per right-hand side.
//!
//! The routines are written once, for any bandwidth, and inlined into one copy per half
//! bandwidth up to 7 and per group of 1 to 3 right-hand sides (so the loops over a row have
//! a constant length and the sums stay in registers).

/// A symmetric band matrix of size `size` and half bandwidth `bandwidth`, lower half by rows.
#[derive(Clone, Debug)]
pub struct SymmetricBand {
    size: usize,
    bandwidth: usize,
    /// Row r, column c (r - bandwidth <= c <= r): `values[r * (bandwidth + 1) + c + bandwidth - r]`.
    values: Vec<f64>,
}

/// The factors of a [`SymmetricBand`]: `A = L D L^T` with L unit lower triangular (its
/// strict lower band where A's was) and D diagonal (on A's diagonal).
#[derive(Clone, Debug)]
pub struct BandLdl {
    matrix: SymmetricBand,
}

/// `specialise!` over the number of columns of a group (1 to [`GROUP`]).
macro_rules! by_columns {
    ($group:expr, $call:expr) => {
        specialise!($group, [1, 2, 3], $call)
    };
}

/// `specialise!` over the half bandwidths 0 to 7 (the loops over a row of constant length).
macro_rules! by_bandwidth {
    ($bandwidth:expr, $call:expr) => {
        specialise!($bandwidth, [0, 1, 2, 3, 4, 5, 6, 7], $call)
    };
}

impl SymmetricBand {
    /// A zero matrix.
    pub fn zeros(size: usize, bandwidth: usize) -> Self {
        SymmetricBand { size, bandwidth, values: vec![0.0; size * (bandwidth + 1)] }
    }

    /// The number of rows.
    pub fn size(&self) -> usize {
        self.size
    }

    /// The half bandwidth.
    pub fn bandwidth(&self) -> usize {
        self.bandwidth
    }

    /// The entry at (row, column), `column <= row` within the bandwidth.
    pub fn get(&self, row: usize, column: usize) -> f64 {
        self.values[self.index(row, column)]
    }

    #[inline(always)]
    fn index(&self, row: usize, column: usize) -> usize {
        debug_assert!(column <= row && row - column <= self.bandwidth && row < self.size);
        row * (self.bandwidth + 1) + column + self.bandwidth - row
    }

    /// Add `value` at (row, column) and, by symmetry, at (column, row): `column <= row`, within
    /// the bandwidth.
    #[inline(always)]
    pub fn add(&mut self, row: usize, column: usize, value: f64) {
        let i = self.index(row, column);
        self.values[i] += value;
    }

    /// The diagonal entry of `row`.
    #[inline(always)]
    pub fn diagonal(&self, row: usize) -> f64 {
        self.values[self.index(row, row)]
    }

    /// `A <- F A F` for the diagonal matrix F of `factors` (length `size`).
    pub fn scale(&mut self, factors: &[f64]) {
        let width = self.bandwidth + 1;
        for (r, row) in self.values.chunks_exact_mut(width).enumerate() {
            let first = r.saturating_sub(self.bandwidth);
            let row = &mut row[first + self.bandwidth - r..];
            for (v, f) in row.iter_mut().zip(&factors[first..=r]) {
                *v *= factors[r] * f;
            }
        }
    }

    /// `A X` for `columns` right-hand sides, X row-major `(size, columns)`.
    pub fn multiply_columns(&self, x: &[f64], columns: usize) -> Vec<f64> {
        let mut out = vec![0.0; self.size * columns];
        for (offset, group) in column_groups(columns) {
            by_bandwidth!(self.bandwidth, |bw| by_columns!(group, |g| self.multiply_group(x, &mut out, bw, columns, offset, g)));
        }
        out
    }

    /// The columns `offset..offset + group` (group at most [`GROUP`]) of [`SymmetricBand::multiply_columns`],
    /// row by row: the stored entries of the row, then those of its column below the diagonal.
    #[inline(always)]
    fn multiply_group(&self, x: &[f64], out: &mut [f64], bw: usize, stride: usize, offset: usize, group: usize) {
        let n = self.size;
        let width = bw + 1;
        for r in 0..n {
            let first = r.saturating_sub(bw);
            let last = (r + bw).min(n.saturating_sub(1));
            let mut sums = [0.0; GROUP];
            for c in first..=r {
                let v = self.values[r * width + c + bw - r];
                for d in 0..group {
                    sums[d] += v * x[c * stride + offset + d];
                }
            }
            for c in r + 1..=last {
                let v = self.values[c * width + r + bw - c];
                for d in 0..group {
                    sums[d] += v * x[c * stride + offset + d];
                }
            }
            out[r * stride + offset..][..group].copy_from_slice(&sums[..group]);
        }
    }

    /// The factorisation `A = L D L^T`, or None when a pivot of D is not positive and finite
    /// (A is not positive definite to working precision, or overflowed).
    pub fn factor(self) -> Option<BandLdl> {
        by_bandwidth!(self.bandwidth, |bw| self.factor_with(bw))
    }

    #[inline(always)]
    fn factor_with(mut self, bw: usize) -> Option<BandLdl> {
        let width = bw + 1;
        // The products L[r][k] D[k] of the current row.
        let mut weighted = vec![0.0; width];
        for r in 0..self.size {
            let first = r.saturating_sub(bw);
            let (done, rest) = self.values.split_at_mut(r * width);
            let row = &mut rest[first + bw - r..width];
            let count = r - first;
            for j in 0..count {
                let c = first + j;
                // L[c][k] for k = first..c sits in row c at k + bw - c.
                let row_c = &done[c * width..][..width];
                let mut sum = row[j];
                for (w, l) in weighted[..j].iter().zip(&row_c[first + bw - c..]) {
                    sum -= w * l;
                }
                weighted[j] = sum;
                row[j] = sum / row_c[bw];
            }
            let mut pivot = row[count];
            for (w, l) in weighted[..count].iter().zip(&row[..count]) {
                pivot -= w * l;
            }
            #[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN must fail too
            if !(pivot > 0.0 && pivot.is_finite()) {
                return None;
            }
            row[count] = pivot;
        }
        Some(BandLdl { matrix: self })
    }
}

impl BandLdl {
    /// `max d_j / min d_j` over D: a cheap lower estimate of the condition number of an
    /// equilibrated matrix (1 without rows).
    pub fn pivot_ratio(&self) -> f64 {
        let a = &self.matrix;
        let (mut small, mut large) = (f64::INFINITY, 0.0f64);
        for j in 0..a.size {
            let v = a.diagonal(j);
            small = small.min(v);
            large = large.max(v);
        }
        if a.size == 0 {
            1.0
        } else {
            large / small
        }
    }

    /// Solve `A X = B` in place for `columns` right-hand sides, B row-major `(size, columns)`.
    pub fn solve_columns(&self, b: &mut [f64], columns: usize) {
        for (offset, group) in column_groups(columns) {
            by_bandwidth!(self.matrix.bandwidth, |bw| by_columns!(group, |g| self.solve_group(b, bw, columns, offset, g)));
        }
    }

    /// The columns `offset..offset + group` (group at most [`GROUP`]) of [`BandLdl::solve_columns`]
    /// (each row's sums held in registers, stored once).
    #[inline(always)]
    fn solve_group(&self, b: &mut [f64], bw: usize, stride: usize, offset: usize, group: usize) {
        let a = &self.matrix;
        let width = bw + 1;
        let n = a.size;
        // L z = b, row by row.
        for r in 0..n {
            let first = r.saturating_sub(bw);
            let mut sums = [0.0; GROUP];
            sums[..group].copy_from_slice(&b[r * stride + offset..][..group]);
            for c in first..r {
                let l = a.values[r * width + c + bw - r];
                for d in 0..group {
                    sums[d] -= l * b[c * stride + offset + d];
                }
            }
            b[r * stride + offset..][..group].copy_from_slice(&sums[..group]);
        }
        // D y = z.
        for r in 0..n {
            let pivot = a.values[r * width + bw];
            for v in &mut b[r * stride + offset..][..group] {
                *v /= pivot;
            }
        }
        // L^T x = y, from the last row up: row r of L^T is column r of L.
        for r in (0..n).rev() {
            let last = (r + bw).min(n - 1);
            let mut sums = [0.0; GROUP];
            sums[..group].copy_from_slice(&b[r * stride + offset..][..group]);
            for c in r + 1..=last {
                let l = a.values[c * width + r + bw - c];
                for d in 0..group {
                    sums[d] -= l * b[c * stride + offset + d];
                }
            }
            b[r * stride + offset..][..group].copy_from_slice(&sums[..group]);
        }
    }
}

/// Right-hand sides are processed in groups of at most this many columns (their sums held in
/// registers; each column's arithmetic does not depend on the others).
const GROUP: usize = 3;

/// The groups `(offset, length)` of `columns` right-hand sides.
fn column_groups(columns: usize) -> impl Iterator<Item = (usize, usize)> {
    (0..columns).step_by(GROUP).map(move |offset| (offset, GROUP.min(columns - offset)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    use crate::numerics::test_sequence as sequence;

    /// A random SPD band matrix `B B^T + I` (B lower band of half the bandwidth) and its dense copy.
    fn random_spd(size: usize, bandwidth: usize, random: &mut impl FnMut() -> f64) -> (SymmetricBand, DMatrix<f64>) {
        let half = bandwidth / 2;
        let mut factor = DMatrix::<f64>::zeros(size, size);
        for r in 0..size {
            for c in r.saturating_sub(half)..=r {
                factor[(r, c)] = random();
            }
        }
        let dense = &factor * factor.transpose() + DMatrix::<f64>::identity(size, size);
        let mut band = SymmetricBand::zeros(size, bandwidth);
        for r in 0..size {
            for c in r.saturating_sub(bandwidth)..=r {
                band.add(r, c, dense[(r, c)]);
            }
        }
        (band, dense)
    }

    #[test]
    fn solves_like_a_dense_cholesky_on_random_spd_band_matrices() {
        let mut random = sequence(17);
        for (size, bandwidth) in [(1, 0), (5, 1), (40, 3), (41, 4), (200, 7), (60, 29), (3, 5)] {
            let (band, dense) = random_spd(size, bandwidth, &mut random);
            for columns in 1..=4 {
                let x: Vec<f64> = (0..size * columns).map(|_| random()).collect();
                let product = band.multiply_columns(&x, columns);
                let dense_x = DMatrix::from_row_slice(size, columns, &x);
                let dense_product = &dense * &dense_x;
                for r in 0..size {
                    for d in 0..columns {
                        assert!((product[r * columns + d] - dense_product[(r, d)]).abs() < 1e-13);
                    }
                }
                let ldl = band.clone().factor().expect("positive definite");
                let mut solution = product.clone();
                ldl.solve_columns(&mut solution, columns);
                let cholesky = dense.clone().cholesky().expect("positive definite");
                for d in 0..columns {
                    let rhs = DVector::from_iterator(size, (0..size).map(|r| product[r * columns + d]));
                    let expected = cholesky.solve(&rhs);
                    for r in 0..size {
                        let (s, e) = (solution[r * columns + d], expected[r]);
                        assert!((s - e).abs() <= 1e-11 * (1.0 + e.abs()), "size {size}, bw {bandwidth}: {s} vs {e}");
                    }
                }
            }
        }
    }

    #[test]
    fn several_columns_give_the_bits_of_one_column_at_a_time() {
        let mut random = sequence(23);
        let (band, _) = random_spd(37, 3, &mut random);
        let ldl = band.clone().factor().expect("positive definite");
        for columns in 2..=5 {
            let b: Vec<f64> = (0..37 * columns).map(|_| random()).collect();
            let mut together = b.clone();
            ldl.solve_columns(&mut together, columns);
            let product = band.multiply_columns(&b, columns);
            for d in 0..columns {
                let mut alone: Vec<f64> = (0..37).map(|r| b[r * columns + d]).collect();
                let alone_product = band.multiply_columns(&alone, 1);
                ldl.solve_columns(&mut alone, 1);
                for r in 0..37 {
                    assert_eq!(together[r * columns + d].to_bits(), alone[r].to_bits());
                    assert_eq!(product[r * columns + d].to_bits(), alone_product[r].to_bits());
                }
            }
        }
    }

    #[test]
    fn an_indefinite_or_singular_matrix_has_no_factors() {
        let mut band = SymmetricBand::zeros(3, 1);
        band.add(0, 0, 1.0);
        band.add(1, 0, 2.0);
        band.add(1, 1, 1.0);
        band.add(2, 2, 1.0);
        assert!(band.factor().is_none());
        let mut singular = SymmetricBand::zeros(2, 1);
        singular.add(0, 0, 1.0);
        singular.add(1, 0, 1.0);
        singular.add(1, 1, 1.0);
        assert!(singular.factor().is_none());
        let mut nan = SymmetricBand::zeros(1, 0);
        nan.add(0, 0, f64::NAN);
        assert!(nan.factor().is_none());
    }

    #[test]
    fn the_pivot_ratio_of_a_diagonal_matrix_is_its_condition_number() {
        let mut band = SymmetricBand::zeros(3, 2);
        for (r, v) in [4.0, 1.0, 0.5].iter().enumerate() {
            band.add(r, r, *v);
        }
        assert_eq!(band.factor().expect("positive definite").pivot_ratio(), 8.0);
        assert_eq!(SymmetricBand::zeros(0, 3).factor().expect("empty").pivot_ratio(), 1.0);
    }
}

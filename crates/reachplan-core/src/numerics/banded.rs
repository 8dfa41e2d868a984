//! LU factorisation with partial pivoting of a square band matrix (the layout of LAPACK's
//! `dgbtrf`: row interchanges applied step by step, multipliers kept where they were made).
//!
//! Used by the KKT systems of the bounded-effort active-set refinement (banded once their
//! unknowns are ordered stage by stage: half bandwidth about 3n; indefinite) and by the
//! via-point systems above order 8 (block tridiagonal by knot; symmetric positive definite in
//! exact arithmetic, but the float64 rounding of their stiffness leaves the smallest
//! directions indefinite, so they are factored with pivoting; lower orders use
//! `super::block_tridiagonal`). A factorisation costs O(N b^2) for N unknowns and half
//! bandwidth b.

/// A band matrix of size `size` with `lower` subdiagonals and `upper` superdiagonals, stored
/// by rows: row r holds the columns r - lower ..= r + upper + lower (the extra `lower`
/// columns receive the fill of the row interchanges).
#[derive(Clone, Debug)]
pub struct BandMatrix {
    size: usize,
    lower: usize,
    upper: usize,
    width: usize,
    values: Vec<f64>,
}

/// The LU factors of a [`BandMatrix`] and its row interchanges.
#[derive(Clone, Debug)]
pub struct BandLu {
    matrix: BandMatrix,
    pivots: Vec<usize>,
}

impl BandMatrix {
    /// A zero matrix.
    pub fn zeros(size: usize, lower: usize, upper: usize) -> Self {
        let width = 2 * lower + upper + 1;
        BandMatrix { size, lower, upper, width, values: vec![0.0; size * width] }
    }

    /// The storage index of (row, column), which must lie in the stored window of the row.
    #[inline]
    fn index(&self, row: usize, column: usize) -> usize {
        debug_assert!(column + self.lower >= row && column <= row + self.upper + self.lower);
        row * self.width + (column + self.lower - row)
    }

    /// Add `value` at (row, column), inside the band (|row - column| within the bandwidths).
    pub fn add(&mut self, row: usize, column: usize, value: f64) {
        debug_assert!(row < self.size && column < self.size);
        debug_assert!(column + self.lower >= row && column <= row + self.upper);
        let i = self.index(row, column);
        self.values[i] += value;
    }

    /// y = A x for the matrix as built (before factorisation).
    pub fn multiply(&self, x: &[f64]) -> Vec<f64> {
        self.multiply_fixed::<1>(x)
    }

    /// `A X` for `C` right-hand sides, X row-major `(size, C)`, column by column the sums of
    /// `Iterator::sum`.
    fn multiply_fixed<const C: usize>(&self, x: &[f64]) -> Vec<f64> {
        let (xs, _) = x.as_chunks::<C>();
        let mut out = vec![0.0; self.size * C];
        let (rows, _) = out.as_chunks_mut::<C>();
        for (r, sums) in rows.iter_mut().enumerate() {
            let first = r.saturating_sub(self.lower);
            let last = (r + self.upper).min(self.size - 1);
            let row = &self.values[self.index(r, first)..=self.index(r, last)];
            // The sums of `Iterator::sum` (which start from -0.0), column by column.
            let mut total = [-0.0; C];
            for (v, xc) in row.iter().zip(&xs[first..=last]) {
                for d in 0..C {
                    total[d] += v * xc[d];
                }
            }
            *sums = total;
        }
        out
    }

    /// The LU factorisation with partial pivoting, or None when a pivot is exactly zero or
    /// not finite (a singular system, or overflow).
    pub fn factor(mut self) -> Option<BandLu> {
        let n = self.size;
        let (lower, width) = (self.lower, self.width);
        let reach = self.lower + self.upper;
        let mut pivots = Vec::with_capacity(n);
        for j in 0..n {
            let last_row = (j + lower).min(n - 1);
            let mut pivot = j;
            let mut largest = self.values[self.index(j, j)].abs();
            for r in j + 1..=last_row {
                let v = self.values[self.index(r, j)].abs();
                if v > largest {
                    largest = v;
                    pivot = r;
                }
            }
            #[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN must fail too
            if !(largest > 0.0 && largest.is_finite()) {
                return None;
            }
            pivots.push(pivot);
            let last_column = (j + reach).min(n - 1);
            if pivot != j {
                for c in j..=last_column {
                    let (a, b) = (self.index(j, c), self.index(pivot, c));
                    self.values.swap(a, b);
                }
            }
            let diagonal = self.values[self.index(j, j)];
            let span = last_column - j;
            // The pivot row's columns j + 1 ..= last_column, and every row below it.
            let (above, below) = self.values.split_at_mut((j + 1) * width);
            let pivot_row = &above[j * width + lower + 1..][..span];
            for r in j + 1..=last_row {
                let row = &mut below[(r - j - 1) * width..][..width];
                let at = j + lower - r;
                let multiplier = row[at] / diagonal;
                row[at] = multiplier;
                if multiplier != 0.0 {
                    for (v, p) in row[at + 1..at + 1 + span].iter_mut().zip(pivot_row) {
                        *v -= multiplier * p;
                    }
                }
            }
        }
        Some(BandLu { matrix: self, pivots })
    }
}

impl BandLu {
    /// `max |u_jj| / min |u_jj|` over the diagonal of the U factor: a cheap lower estimate of
    /// the condition number of an equilibrated matrix.
    pub fn pivot_ratio(&self) -> f64 {
        let a = &self.matrix;
        let (mut small, mut large) = (f64::INFINITY, 0.0f64);
        for j in 0..a.size {
            let v = a.values[a.index(j, j)].abs();
            small = small.min(v);
            large = large.max(v);
        }
        large / small
    }

    /// Solve A X = B in place for `columns` right-hand sides, B row-major `(size, columns)`:
    /// each column with the arithmetic of [`BandLu::solve`].
    pub fn solve_columns(&self, b: &mut [f64], columns: usize) {
        match columns {
            1 => self.solve_fixed::<1>(b),
            2 => self.solve_fixed::<2>(b),
            3 => self.solve_fixed::<3>(b),
            _ => self.solve_any(b, columns),
        }
    }

    /// [`BandLu::solve_columns`] for a number of columns known at compile time.
    fn solve_fixed<const C: usize>(&self, b: &mut [f64]) {
        let a = &self.matrix;
        let n = a.size;
        let reach = a.lower + a.upper;
        let (lower, width) = (a.lower, a.width);
        let (rows, _) = b.as_chunks_mut::<C>();
        for j in 0..n {
            rows.swap(j, self.pivots[j]);
            let pivot = rows[j];
            let last = (j + lower).min(n - 1);
            for r in j + 1..=last {
                let l = a.values[r * width + (j + lower - r)];
                let row = &mut rows[r];
                for d in 0..C {
                    if pivot[d] != 0.0 {
                        row[d] -= l * pivot[d];
                    }
                }
            }
        }
        for j in (0..n).rev() {
            let last = (j + reach).min(n - 1);
            let row = &a.values[a.index(j, j)..=a.index(j, last)];
            let mut sums = rows[j];
            for (v, known) in row[1..].iter().zip(&rows[j + 1..=last]) {
                for d in 0..C {
                    sums[d] -= v * known[d];
                }
            }
            for d in 0..C {
                sums[d] /= row[0];
            }
            rows[j] = sums;
        }
    }

    /// [`BandLu::solve_columns`] for any number of columns.
    fn solve_any(&self, b: &mut [f64], columns: usize) {
        let a = &self.matrix;
        let n = a.size;
        let reach = a.lower + a.upper;
        let (lower, width) = (a.lower, a.width);
        for j in 0..n {
            let p = self.pivots[j];
            if p != j {
                for d in 0..columns {
                    b.swap(j * columns + d, p * columns + d);
                }
            }
            let last = (j + lower).min(n - 1);
            let (head, tail) = b.split_at_mut((j + 1) * columns);
            let pivot = &head[j * columns..];
            for r in j + 1..=last {
                let l = a.values[r * width + (j + lower - r)];
                for (x, bj) in tail[(r - j - 1) * columns..][..columns].iter_mut().zip(pivot) {
                    if *bj != 0.0 {
                        *x -= l * bj;
                    }
                }
            }
        }
        for j in (0..n).rev() {
            let last = (j + reach).min(n - 1);
            let row = &a.values[a.index(j, j)..=a.index(j, last)];
            let (head, tail) = b.split_at_mut((j + 1) * columns);
            let out = &mut head[j * columns..];
            for (v, known) in row[1..].iter().zip(tail.chunks_exact(columns)) {
                for (sum, x) in out.iter_mut().zip(known) {
                    *sum -= v * x;
                }
            }
            for sum in out.iter_mut() {
                *sum /= row[0];
            }
        }
    }

    /// Solve A x = b in place.
    pub fn solve(&self, b: &mut [f64]) {
        self.solve_fixed::<1>(b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    use crate::numerics::test_sequence as sequence;

    #[test]
    fn solves_like_a_dense_lu_on_random_band_matrices() {
        let mut random = sequence(7);
        for (size, lower, upper) in [(1, 0, 0), (5, 1, 1), (40, 3, 5), (200, 7, 7), (60, 0, 4), (60, 4, 0)] {
            let mut band = BandMatrix::zeros(size, lower, upper);
            let mut dense = DMatrix::<f64>::zeros(size, size);
            for r in 0..size {
                for c in r.saturating_sub(lower)..=(r + upper).min(size - 1) {
                    // Zero diagonal entries every few rows: pivoting is needed. (A triangular
                    // matrix cannot pivot: a dominant diagonal keeps it well conditioned.)
                    let triangular = lower == 0 || upper == 0;
                    let v = if r == c && r % 3 == 0 && !triangular {
                        0.0
                    } else if r == c && triangular {
                        3.0 + random()
                    } else {
                        random()
                    };
                    band.add(r, c, v);
                    dense[(r, c)] = v;
                }
            }
            let x: Vec<f64> = (0..size).map(|_| random()).collect();
            let b = band.multiply(&x);
            let dense_b = &dense * DVector::from_vec(x.clone());
            for (u, v) in b.iter().zip(dense_b.iter()) {
                assert!((u - v).abs() < 1e-13);
            }
            let expected = dense.clone().lu().solve(&DVector::from_vec(b.clone())).unwrap();
            let lu = band.factor().expect("nonsingular");
            let mut solution = b.clone();
            lu.solve(&mut solution);
            for (s, e) in solution.iter().zip(expected.iter()) {
                assert!((s - e).abs() <= 1e-9 * (1.0 + e.abs()), "size {size}: {s} vs {e}");
            }
        }
    }

    #[test]
    fn several_columns_give_the_bits_of_one_column_at_a_time() {
        let mut random = sequence(11);
        for (size, lower, upper) in [(1, 0, 0), (7, 2, 2), (40, 3, 3), (33, 1, 4)] {
            let mut band = BandMatrix::zeros(size, lower, upper);
            for r in 0..size {
                for c in r.saturating_sub(lower)..=(r + upper).min(size - 1) {
                    // Zero diagonal entries every few rows (pivoting), dominant otherwise.
                    let v = if r == c && r % 4 == 1 && lower > 0 { 0.0 } else if r == c { 4.0 + random() } else { random() };
                    band.add(r, c, v);
                }
            }
            let lu = band.clone().factor().expect("nonsingular");
            for columns in 1..=5 {
                // Exact zeros among the right-hand sides exercise the skipped updates.
                let b: Vec<f64> = (0..size * columns).map(|i| if i % 3 == 0 { 0.0 } else { random() }).collect();
                let mut together = b.clone();
                lu.solve_columns(&mut together, columns);
                for d in 0..columns {
                    let mut alone: Vec<f64> = (0..size).map(|r| b[r * columns + d]).collect();
                    lu.solve(&mut alone);
                    for r in 0..size {
                        assert_eq!(together[r * columns + d].to_bits(), alone[r].to_bits(), "solve: size {size}, columns {columns}");
                    }
                }
            }
        }
    }

    #[test]
    fn a_singular_matrix_is_reported() {
        let mut band = BandMatrix::zeros(3, 1, 1);
        band.add(0, 0, 1.0);
        band.add(1, 0, 1.0);
        assert!(band.factor().is_none());
        let mut band = BandMatrix::zeros(2, 1, 1);
        band.add(0, 0, f64::NAN);
        band.add(1, 1, 1.0);
        assert!(band.factor().is_none());
    }
}

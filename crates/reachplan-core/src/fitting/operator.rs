//! The preprocessing of recorded speeds (central difference, zero-phase Butterworth low-pass)
//! as a linear operator on model velocities along a uniform time grid.

use crate::error::{CoreError, Result};

/// The preprocessing of recorded speeds as a linear operator on model velocities along a
/// uniform time grid: optionally the central difference (as Simpson's rule on velocities,
/// `(v[i-1] + 4 v[i] + v[i+1]) / 6`, exact to O(h^4)), then a zero-phase forward-backward pass of a
/// cascade of second-order sections (the Butterworth low-pass, coefficients from scipy) with
/// zero initial state and `pad` zeros after the end: for a signal that is zero before the
/// window this equals the convolution with the filter's impulse response.
#[derive(Clone, Debug)]
pub struct SpeedOperator {
    /// Whether the speed is first taken by the central (Simpson-weighted) difference.
    pub central: bool,
    /// Sections [b0, b1, b2, a0, a1, a2] with a0 = 1.
    pub sections: Vec<[f64; 6]>,
    /// Zeros appended after the window before the backward pass (samples).
    pub pad: usize,
}

impl SpeedOperator {
    /// An operator from finite second-order sections normalised to a0 = 1 (InvalidArgument,
    /// argument `sos`, otherwise).
    pub fn new(central: bool, sections: Vec<[f64; 6]>, pad: usize) -> Result<Self> {
        for section in &sections {
            if let Some(bad) = section.iter().find(|c| !c.is_finite()) {
                return Err(CoreError::invalid("sos", "finite second-order sections", bad));
            }
            if (section[3] - 1.0).abs() > 1e-12 {
                return Err(CoreError::invalid("sos", "sections normalised to a0 = 1", section[3]));
            }
        }
        Ok(SpeedOperator { central, sections, pad })
    }

    /// [`SpeedOperator::new`] from the sections as a row-major (k, `columns`) array, as scipy's
    /// `butter(..., output="sos")` gives them (`columns` must be 6).
    pub fn from_rows(central: bool, sos: &[f64], columns: usize, pad: usize) -> Result<Self> {
        if columns != 6 || sos.len() % 6 != 0 {
            return Err(CoreError::invalid("sos", "an array of shape (k, 6)", format!("{columns} columns")));
        }
        let sections = sos
            .chunks_exact(6)
            .map(|r| [r[0], r[1], r[2], r[3], r[4], r[5]])
            .collect();
        SpeedOperator::new(central, sections, pad)
    }

    /// One causal pass of every section over a row-major (len, m) buffer, the m columns
    /// side by side (independent recursions interleaved: the loop is latency bound).
    fn filter_pass(&self, buffer: &mut [f64], m: usize, reverse: bool) {
        macro_rules! fixed {
            ($($width:literal)*) => {
                match m {
                    $($width => {
                        for s in &self.sections {
                            section_pass::<$width>(s, buffer, reverse);
                        }
                    })*
                    _ => {
                        for s in &self.sections {
                            section_pass_any(s, buffer, m, reverse);
                        }
                    }
                }
            };
        }
        fixed!(1 2 3 4 5 6 7 8)
    }

    /// Apply to every column of a row-major (n, m) array in place.
    ///
    /// # Panics
    /// When `values` holds fewer than `n * m` numbers.
    pub(crate) fn apply(&self, values: &mut [f64], n: usize, m: usize) {
        if n == 0 || m == 0 {
            return;
        }
        // Zeros after the data only: leading zeros with a zero initial state change nothing
        // (the forward pass stays zero there, the backward pass reaches them last).
        let total = n + self.pad;
        let mut buffer = vec![0.0; total * m];
        buffer[..n * m].copy_from_slice(&values[..n * m]);
        self.apply_padded(&mut buffer, n, m);
        values[..n * m].copy_from_slice(&buffer[..n * m]);
    }

    /// [`SpeedOperator::apply`] on a buffer of (n + pad, m) rows whose last `pad` rows are
    /// zero: the result is in its first n rows.
    ///
    /// # Panics
    /// When `buffer` holds fewer than `(n + pad) * m` numbers.
    pub(crate) fn apply_padded(&self, buffer: &mut [f64], n: usize, m: usize) {
        if n == 0 || m == 0 {
            return;
        }
        debug_assert_eq!(buffer.len(), (n + self.pad) * m);
        if self.central && n >= 3 {
            // Simpson's (1, 4, 1) / 6 in place, keeping the original previous row
            let mut previous = buffer[..m].to_vec();
            let mut current = vec![0.0; m];
            for i in 1..n - 1 {
                current.copy_from_slice(&buffer[i * m..(i + 1) * m]);
                for c in 0..m {
                    buffer[i * m + c] =
                        (previous[c] + 4.0 * current[c] + buffer[(i + 1) * m + c]) / 6.0;
                }
                std::mem::swap(&mut previous, &mut current);
            }
        }
        if !self.sections.is_empty() {
            self.filter_pass(buffer, m, false);
            self.filter_pass(buffer, m, true);
        }
    }

    /// |speed| in column 0 of the first n rows, flipping the Jacobian row's sign where the
    /// processed model velocity is negative.
    ///
    /// # Panics
    /// When `values` holds fewer than `n * m` numbers.
    pub(crate) fn flip_negative_speed(&self, values: &mut [f64], n: usize, m: usize) {
        for row in values[..n * m].chunks_exact_mut(m) {
            if row[0] < 0.0 {
                row.iter_mut().for_each(|x| *x = -*x);
            }
        }
    }

    /// Apply to a speed column 0 and its Jacobian columns 1..m of a row-major (n, m) array in
    /// place, then take |speed| (flipping the Jacobian row's sign where the processed model
    /// velocity is negative). An `InvalidArgument` error names `values` when it does not hold
    /// exactly `n * m` numbers.
    pub fn apply_to_speed(&self, values: &mut [f64], n: usize, m: usize) -> Result<()> {
        if n.checked_mul(m) != Some(values.len()) {
            return Err(CoreError::invalid("values", format!("of n * m = {n} * {m} numbers"), format!("{} numbers", values.len())));
        }
        self.apply(values, n, m);
        self.flip_negative_speed(values, n, m);
        Ok(())
    }

    /// The adjoint M^T of the map from white position noise to processed speeds (`central`)
    /// or positions, applied to the columns of a row-major (n, m) matrix zero-padded by
    /// `pad + 2` rows on each side (so that nothing spills): the zero-phase filter (its own
    /// adjoint) then, for speeds, the central difference 0.5 (x[i+1] - x[i-1]) (zero in the
    /// first and last rows). Returns the (n + 2 pad + 4, m) result, row-major.
    ///
    /// An `InvalidArgument` error names `matrix` when it does not hold exactly `n * m` numbers.
    pub fn noise_adjoint(&self, matrix: &[f64], n: usize, m: usize, central: bool) -> Result<Vec<f64>> {
        if n.checked_mul(m) != Some(matrix.len()) {
            return Err(CoreError::invalid("matrix", format!("of n * m = {n} * {m} numbers"), format!("{} numbers", matrix.len())));
        }
        let margin = self.pad + 2;
        let rows = n + 2 * margin;
        let filtered = !self.sections.is_empty();
        let mut buffer = vec![0.0; (rows + if filtered { self.pad } else { 0 }) * m];
        buffer[margin * m..(margin + n) * m].copy_from_slice(&matrix[..n * m]);
        if filtered && m > 0 {
            self.filter_pass(&mut buffer, m, false);
            self.filter_pass(&mut buffer, m, true);
        }
        buffer.truncate(rows * m);
        if !central || rows < 2 {
            return Ok(buffer);
        }
        let mut out = vec![0.0; rows * m];
        for i in 1..rows - 1 {
            for c in 0..m {
                out[i * m + c] = 0.5 * (buffer[(i + 1) * m + c] - buffer[(i - 1) * m + c]);
            }
        }
        Ok(out)
    }
}

/// One causal pass of one section over M interleaved columns (state in registers).
fn section_pass<const M: usize>(s: &[f64; 6], buffer: &mut [f64], reverse: bool) {
    let (b0, b1, b2, a1, a2) = (s[0], s[1], s[2], s[4], s[5]);
    let mut z1 = [0.0; M];
    let mut z2 = [0.0; M];
    let mut step = |values: &mut [f64]| {
        let values: &mut [f64; M] = values.try_into().expect("row of M values");
        for c in 0..M {
            let input = values[c];
            let y = b0 * input + z1[c];
            z1[c] = b1 * input - a1 * y + z2[c];
            z2[c] = b2 * input - a2 * y;
            values[c] = y;
        }
    };
    if reverse {
        buffer.chunks_exact_mut(M).rev().for_each(&mut step);
    } else {
        buffer.chunks_exact_mut(M).for_each(&mut step);
    }
}

/// [`section_pass`] for any number of columns.
fn section_pass_any(s: &[f64; 6], buffer: &mut [f64], m: usize, reverse: bool) {
    let (b0, b1, b2, a1, a2) = (s[0], s[1], s[2], s[4], s[5]);
    let rows = buffer.len() / m;
    let mut z1 = vec![0.0; m];
    let mut z2 = vec![0.0; m];
    for step in 0..rows {
        let row = if reverse { rows - 1 - step } else { step };
        let values = &mut buffer[row * m..(row + 1) * m];
        for c in 0..m {
            let input = values[c];
            let y = b0 * input + z1[c];
            z1[c] = b1 * input - a1 * y + z2[c];
            z2[c] = b2 * input - a2 * y;
            values[c] = y;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn buffers_of_another_length_are_errors_naming_them() {
        let op = SpeedOperator::new(true, vec![], 3).unwrap();
        let error = op.apply_to_speed(&mut [0.0; 5], 3, 2).unwrap_err();
        assert_eq!((error.kind, error.argument.as_str()), (crate::ErrorKind::InvalidArgument, "values"));
        let error = op.noise_adjoint(&[0.0; 5], 3, 2, true).unwrap_err();
        assert_eq!(error.argument, "matrix");
        assert_eq!(op.noise_adjoint(&[0.0; 6], 3, 2, true).unwrap().len(), (3 + 2 * 5) * 2);
    }

    #[test]
    fn operator_matches_direct_convolution_of_simpson() {
        // Without sections the operator is Simpson's (1, 4, 1) / 6 smoothing in the interior.
        let op = SpeedOperator::new(true, vec![], 3).unwrap();
        let mut v: Vec<f64> = (0..6).map(|i| (i * i) as f64).collect();
        op.apply(&mut v, 6, 1);
        assert_eq!(v[0], 0.0);
        assert!((v[2] - (1.0 + 16.0 + 9.0) / 6.0).abs() < 1e-15);
        // A first-order section y = x + 0.5 y[-1] forward and backward: impulse response
        // 0.5^|k| * 4/3 at the centre of a long zero-padded signal.
        let op = SpeedOperator::new(false, vec![[1.0, 0.0, 0.0, 1.0, -0.5, 0.0]], 60).unwrap();
        let mut x = vec![0.0; 21];
        x[10] = 1.0;
        op.apply(&mut x, 21, 1);
        for k in 0..=10usize {
            let expected = 0.5f64.powi(k as i32) * 4.0 / 3.0;
            assert!((x[10 + k] - expected).abs() < 1e-12, "{k} {} {expected}", x[10 + k]);
            assert!((x[10 - k] - expected).abs() < 1e-12);
        }
    }

    #[test]
    fn rejects_bad_sections() {
        let error = SpeedOperator::from_rows(true, &[1.0; 10], 5, 0).unwrap_err();
        assert_eq!(error.argument, "sos");
        assert!(SpeedOperator::from_rows(true, &[1.0, 0.0, 0.0, 2.0, 0.0, 0.0], 6, 0).is_err());
        assert!(SpeedOperator::from_rows(true, &[f64::NAN, 0.0, 0.0, 1.0, 0.0, 0.0], 6, 0).is_err());
        assert!(SpeedOperator::from_rows(true, &[1.0, 0.0, 0.0, 1.0, 0.0, 0.0], 6, 0).is_ok());
    }

}

//! Model and analytic Jacobian of the Beta speed profile over a sample array (fitting).
//!
//! The fitted speed model is v(t) = (L / T) f(s; a, b) with s = (t - t0) / T and f the Beta
//! density s^(a-1) (1-s)^(b-1) / B(a, b) on 0 < s < 1, zero outside (rest). It covers the
//! rest-to-rest minimum-effort family (a = b = order, minimum jerk a = b = 3) and the
//! asymmetric Beta profile I_s(a, b) of eq. 17, whose time derivative it is.
//!
//! Partial derivatives (f' = df/ds = f ((a-1)/s - (b-1)/(1-s)), psi the digamma function):
//!   dv/dt0 = -(L/T^2) f'(s)
//!   dv/dT  = -(L/T^2) (f(s) + s f'(s))
//!   dv/dL  = f(s) / T
//!   dv/da  = (L/T) f(s) (ln s - psi(a) + psi(a+b))
//!   dv/db  = (L/T) f(s) (ln(1-s) - psi(b) + psi(a+b))
//! At the ends (s = 0 or 1) and outside the movement every entry is 0: the model is at rest
//! there, and f' may be unbounded at the ends for 1 < a < 2 (a set of measure zero).

use crate::beta_profile::require_shape;
use crate::error::{CoreError, Result};
use statrs::function::beta::ln_beta;
use statrs::function::gamma::digamma;

/// Number of Jacobian columns: (start_time, duration, amplitude, a, b).
pub const BETA_SPEED_PARAMETERS: usize = 5;

/// Check the parameters of the Beta speed model (the errors of [`beta_speed_profile`]).
fn check_beta_speed(start_time: f64, duration: f64, amplitude: f64, a: f64, b: f64) -> Result<()> {
    if !start_time.is_finite() {
        return Err(CoreError::invalid("start_time", "finite", start_time));
    }
    if !(duration.is_finite() && duration > 0.0) {
        return Err(CoreError::invalid("duration", "positive and finite", duration));
    }
    if !amplitude.is_finite() {
        return Err(CoreError::invalid("amplitude", "finite", amplitude));
    }
    require_shape("a", a)?;
    require_shape("b", b)?;
    Ok(())
}

/// The Beta speed model into rows of `out` (row-major, `stride` >= 6 columns per row, row i
/// for `time[i]`): column 0 the speed, columns 1..6 the Jacobian (start_time, duration,
/// amplitude, a, b). Parameters must have passed `check_beta_speed`.
fn beta_speed_rows(
    time: &[f64],
    start_time: f64,
    duration: f64,
    amplitude: f64,
    a: f64,
    b: f64,
    out: &mut [f64],
    stride: usize,
) {
    let log_beta = ln_beta(a, b);
    let psi_ab = digamma(a + b);
    let psi_a = digamma(a) - psi_ab;
    let psi_b = digamma(b) - psi_ab;
    let scale = amplitude / duration;
    let scale2 = amplitude / (duration * duration);
    for (&t, row) in time.iter().zip(out.chunks_exact_mut(stride)) {
        let s = (t - start_time) / duration;
        if !(s > 0.0 && s < 1.0) {
            row[0] = if t.is_nan() { f64::NAN } else { 0.0 };
            row[1..1 + BETA_SPEED_PARAMETERS].iter_mut().for_each(|x| *x = 0.0);
            continue;
        }
        let ln_s = s.ln();
        let ln_r = (-s).ln_1p();
        let f = ((a - 1.0) * ln_s + (b - 1.0) * ln_r - log_beta).exp();
        let fs = f * ((a - 1.0) / s - (b - 1.0) / (1.0 - s));
        row[0] = scale * f;
        row[1] = -scale2 * fs;
        row[2] = -scale2 * (f + s * fs);
        row[3] = f / duration;
        row[4] = scale * f * (ln_s - psi_a);
        row[5] = scale * f * (ln_r - psi_b);
    }
}

/// Evaluate the Beta speed model at `time` into `value` (length N) and its Jacobian into
/// `jacobian` (row-major N x 5: start_time, duration, amplitude, a, b).
pub fn beta_speed_profile(
    time: &[f64],
    start_time: f64,
    duration: f64,
    amplitude: f64,
    a: f64,
    b: f64,
    value: &mut [f64],
    jacobian: &mut [f64],
) -> Result<()> {
    check_beta_speed(start_time, duration, amplitude, a, b)?;
    let n = time.len();
    if value.len() != n || jacobian.len() != n * BETA_SPEED_PARAMETERS {
        return Err(CoreError::invalid(
            "value",
            "arrays of length N and N x 5 for N times",
            value.len() as f64,
        ));
    }
    let mut rows = vec![0.0; n * BETA_SPEED_ROW];
    beta_speed_rows(time, start_time, duration, amplitude, a, b, &mut rows, BETA_SPEED_ROW);
    split_rows(&rows, value, jacobian);
    Ok(())
}

/// Columns of one row of [`beta_speed_processed`]: speed and the 5 Jacobian columns.
pub const BETA_SPEED_ROW: usize = BETA_SPEED_PARAMETERS + 1;

/// Speed and Jacobian rows (N x 6, row-major) of the Beta speed model at `time`, passed
/// through the preprocessing `operator` if given (uniform times), in the first N rows of
/// `buffer` (resized; it keeps the operator's padding rows after them). Same values as
/// [`beta_speed_profile`] followed by [`SpeedOperator::apply_to_speed`].
pub fn beta_speed_processed(
    time: &[f64],
    start_time: f64,
    duration: f64,
    amplitude: f64,
    a: f64,
    b: f64,
    operator: Option<&SpeedOperator>,
    buffer: &mut Vec<f64>,
) -> Result<()> {
    check_beta_speed(start_time, duration, amplitude, a, b)?;
    let n = time.len();
    let pad = operator.map_or(0, |op| op.pad);
    buffer.clear();
    buffer.resize((n + pad) * BETA_SPEED_ROW, 0.0);
    beta_speed_rows(time, start_time, duration, amplitude, a, b, buffer, BETA_SPEED_ROW);
    if let Some(op) = operator {
        op.apply_padded(buffer, n, BETA_SPEED_ROW);
        op.flip_negative_speed(buffer, n, BETA_SPEED_ROW);
    }
    Ok(())
}

/// Split rows [value, jacobian...] into the value column and the row-major Jacobian.
pub fn split_rows(rows: &[f64], value: &mut [f64], jacobian: &mut [f64]) {
    for ((row, v), j) in rows
        .chunks_exact(BETA_SPEED_ROW)
        .zip(value.iter_mut())
        .zip(jacobian.chunks_exact_mut(BETA_SPEED_PARAMETERS))
    {
        *v = row[0];
        j.copy_from_slice(&row[1..]);
    }
}

/// The position profile I_s(a, b) (regularized incomplete Beta function, statrs) at every s,
/// clamped to [0, 1] (rest outside the movement); NaN stays NaN.
pub fn beta_position_profile(s: &[f64], a: f64, b: f64, out: &mut [f64]) -> Result<()> {
    require_shape("a", a)?;
    require_shape("b", b)?;
    if out.len() != s.len() {
        return Err(CoreError::invalid("out", "an array as long as s", out.len() as f64));
    }
    for (o, &x) in out.iter_mut().zip(s) {
        *o = if x.is_nan() {
            f64::NAN
        } else if x <= 0.0 {
            0.0
        } else if x >= 1.0 {
            1.0
        } else {
            statrs::function::beta::beta_reg(a, b, x)
        };
    }
    Ok(())
}

/// The preprocessing of recorded speeds as a linear operator on model velocities along a
/// uniform time grid: optionally the central difference (as Simpson's rule on velocities,
/// (v[i-1] + 4 v[i] + v[i+1]) / 6, exact to O(h^4)), then a zero-phase forward-backward pass of a
/// cascade of second-order sections (the Butterworth low-pass, coefficients from scipy) with
/// zero initial state and `pad` zeros after the end: for a signal that is zero before the
/// window this equals the convolution with the filter's impulse response.
#[derive(Clone, Debug)]
pub struct SpeedOperator {
    pub central: bool,
    /// Sections [b0, b1, b2, a0, a1, a2] with a0 = 1.
    pub sections: Vec<[f64; 6]>,
    pub pad: usize,
}

impl SpeedOperator {
    pub fn new(central: bool, sections: Vec<[f64; 6]>, pad: usize) -> Result<Self> {
        for section in &sections {
            if section.iter().any(|c| !c.is_finite()) || (section[3] - 1.0).abs() > 1e-12 {
                return Err(CoreError::invalid("sos", "finite sections with a0 = 1", section[3]));
            }
        }
        Ok(SpeedOperator { central, sections, pad })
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
    pub fn apply(&self, values: &mut [f64], n: usize, m: usize) {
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
    pub fn apply_padded(&self, buffer: &mut [f64], n: usize, m: usize) {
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
    pub fn flip_negative_speed(&self, values: &mut [f64], n: usize, m: usize) {
        for row in values[..n * m].chunks_exact_mut(m) {
            if row[0] < 0.0 {
                row.iter_mut().for_each(|x| *x = -*x);
            }
        }
    }

    /// Apply to a speed column 0 and its Jacobian columns 1..m, then take |speed| (flipping
    /// the Jacobian row's sign where the processed model velocity is negative).
    pub fn apply_to_speed(&self, values: &mut [f64], n: usize, m: usize) {
        self.apply(values, n, m);
        self.flip_negative_speed(values, n, m);
    }

    /// The adjoint M^T of the map from white position noise to processed speeds (`central`)
    /// or positions, applied to the columns of a row-major (n, m) matrix zero-padded by
    /// `pad + 2` rows on each side (so that nothing spills): the zero-phase filter (its own
    /// adjoint) then, for speeds, the central difference 0.5 (x[i+1] - x[i-1]) (zero in the
    /// first and last rows). Returns the (n + 2 pad + 4, m) result, row-major.
    pub fn noise_adjoint(&self, matrix: &[f64], n: usize, m: usize, central: bool) -> Vec<f64> {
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
            return buffer;
        }
        let mut out = vec![0.0; rows * m];
        for i in 1..rows - 1 {
            for c in 0..m {
                out[i * m + c] = 0.5 * (buffer[(i + 1) * m + c] - buffer[(i - 1) * m + c]);
            }
        }
        out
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

    fn model(p: &[f64; 5], t: &[f64]) -> Vec<f64> {
        let mut v = vec![0.0; t.len()];
        let mut j = vec![0.0; t.len() * 5];
        beta_speed_profile(t, p[0], p[1], p[2], p[3], p[4], &mut v, &mut j).unwrap();
        v
    }

    #[test]
    fn jacobian_matches_central_differences() {
        let t: Vec<f64> = (0..50).map(|i| 0.1 + 0.013 * i as f64).collect();
        let p = [0.12, 0.55, 0.3, 2.3, 4.1];
        let mut v = vec![0.0; t.len()];
        let mut j = vec![0.0; t.len() * 5];
        beta_speed_profile(&t, p[0], p[1], p[2], p[3], p[4], &mut v, &mut j).unwrap();
        for k in 0..5 {
            let h = 1e-6 * p[k].abs().max(1.0);
            let (mut hi, mut lo) = (p, p);
            hi[k] += h;
            lo[k] -= h;
            let (vh, vl) = (model(&hi, &t), model(&lo, &t));
            for i in 0..t.len() {
                let numeric = (vh[i] - vl[i]) / (2.0 * h);
                let analytic = j[i * 5 + k];
                assert!((numeric - analytic).abs() < 1e-6 * (1.0 + analytic.abs()), "k={k} i={i} {numeric} {analytic}");
            }
        }
    }

    #[test]
    fn density_integrates_to_amplitude() {
        // Riemann sum of v over the movement = L (the density has unit mass).
        let m = 200_000;
        let t: Vec<f64> = (0..m).map(|i| (i as f64 + 0.5) / m as f64).collect();
        let v = model(&[0.0, 1.0, 0.25, 2.5, 3.5], &t);
        let total: f64 = v.iter().sum::<f64>() / m as f64;
        assert!((total - 0.25).abs() < 1e-7, "{total}");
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
    fn fused_rows_equal_kernel_then_operator_and_widths_agree() {
        let t: Vec<f64> = (0..80).map(|i| i as f64 / 100.0).collect();
        let sections = vec![[0.02, 0.04, 0.02, 1.0, -1.56, 0.64], [1.0, 2.0, 1.0, 1.0, -1.4, 0.5]];
        let op = SpeedOperator::new(true, sections, 40).unwrap();
        let (n, m) = (t.len(), BETA_SPEED_ROW);
        let mut value = vec![0.0; n];
        let mut jac = vec![0.0; n * 5];
        beta_speed_profile(&t, 0.1, 0.5, 0.3, 2.5, 3.5, &mut value, &mut jac).unwrap();
        let mut both = vec![0.0; n * m];
        for i in 0..n {
            both[i * m] = value[i];
            both[i * m + 1..(i + 1) * m].copy_from_slice(&jac[i * 5..(i + 1) * 5]);
        }
        let mut by_columns = both.clone();
        op.apply_to_speed(&mut both, n, m);
        let mut rows = Vec::new();
        beta_speed_processed(&t, 0.1, 0.5, 0.3, 2.5, 3.5, Some(&op), &mut rows).unwrap();
        assert_eq!(&rows[..n * m], &both[..]);
        // one column at a time (width 1) and all twelve side by side (the general loop)
        let mut wide = vec![0.0; n * 2 * m];
        for i in 0..n {
            for c in 0..m {
                wide[i * 2 * m + c] = by_columns[i * m + c];
                wide[i * 2 * m + m + c] = by_columns[i * m + c];
            }
        }
        op.apply(&mut wide, n, 2 * m);
        for c in 0..m {
            let mut column: Vec<f64> = (0..n).map(|i| by_columns[i * m + c]).collect();
            op.apply(&mut column, n, 1);
            for i in 0..n {
                assert_eq!(column[i], wide[i * 2 * m + c]);
                assert_eq!(column[i], wide[i * 2 * m + m + c]);
                by_columns[i * m + c] = column[i];
            }
        }
        op.flip_negative_speed(&mut by_columns, n, m);
        assert_eq!(by_columns, both);
    }

    #[test]
    fn rejects_bad_arguments() {
        let mut v = vec![0.0; 1];
        let mut j = vec![0.0; 5];
        assert!(beta_speed_profile(&[0.0], 0.0, -1.0, 1.0, 3.0, 3.0, &mut v, &mut j).is_err());
        assert!(beta_speed_profile(&[0.0], 0.0, 1.0, 1.0, 0.5, 3.0, &mut v, &mut j).is_err());
        assert!(beta_speed_profile(&[0.0], 0.0, 1.0, 1.0, 3.0, 3.0, &mut v, &mut [0.0; 4]).is_err());
    }
}

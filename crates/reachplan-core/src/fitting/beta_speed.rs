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
use super::operator::SpeedOperator;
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

/// Split rows `[value, jacobian...]` (of [`BETA_SPEED_ROW`] numbers) into the value column and
/// the row-major Jacobian, for as many rows as `rows`, `value` and `jacobian` all hold.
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
        *o = position_profile_at(x, a, b);
    }
    Ok(())
}

/// I_s(a, b) at one s, clamped to [0, 1] (rest outside the movement); NaN stays NaN. Shapes
/// must have passed `require_shape`.
pub(crate) fn position_profile_at(s: f64, a: f64, b: f64) -> f64 {
    if s.is_nan() {
        f64::NAN
    } else if s <= 0.0 {
        0.0
    } else if s >= 1.0 {
        1.0
    } else {
        statrs::function::beta::beta_reg(a, b, s)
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
        op.apply_to_speed(&mut both, n, m).unwrap();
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

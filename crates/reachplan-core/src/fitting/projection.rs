//! Variable projection of the superposition of submovements (Golub & Pereyra 1973).
//!
//! The model x_j(t) = x0_j + sum_k D_kj I(s_k) ([`super::submovements`]) is linear in the
//! start position x0 and the displacements D: with the basis matrix
//! Phi = [1, I(s_1), .., I(s_K)] (N x (1 + K), the same for every axis) and the observed
//! positions Y (N x dims), the linear parameters C = [x0; D] ((1 + K) x dims) for given
//! nonlinear parameters theta (per submovement: onset, duration, shape...) are the
//! least-squares solution C = Phi^+ Y, and what remains is the projected residual
//!
//!   r(theta) = Phi C - Y = -(I - P) Y,   P = Phi Phi^+,
//!
//! a function of the 2 to 4 nonlinear parameters per submovement only. Its Jacobian (the full
//! Golub-Pereyra form, not Kaufman's approximation), column l of submovement k, axis j:
//!
//!   dr_j/dtheta_l = (I - P) phi'_l C_{k+1, j} - (Phi^+)^T e_{k+1} (phi'_l . r_j),
//!
//! phi'_l the derivative of Phi's column k + 1 in theta_l (the rows of
//! `Superposition::kernel_columns`). Phi^+ comes from nalgebra's thin SVD; singular values
//! below [`RANK_TOLERANCE`] times the largest are dropped (the minimum-norm solution: a
//! submovement pushed out of the samples, whose column is then zero or constant, leaves the
//! residual continuous instead of failing the optimizer). Its contract: residual and Jacobian
//! equal those of the full model at (theta, C(theta)), tested against central differences of
//! the projected residual.
//!
//! Displacement limits (optional): the linear solve leaves D free, so a limit |D_kj| <= L_j
//! cannot be a bound of the optimizer; instead each component beyond its limit adds the
//! exterior penalty row w (|D_kj| - L_j) to the residual (zero inside: the penalised cost is
//! continuously differentiable), with the derivative of the solution
//!
//!   dC/dtheta_l = (Phi^T Phi)^+ (e_{k+1} (phi'_l . (Y - Phi C)) - Phi^T phi'_l C_{k+1}),
//!
//! ((Phi^T Phi)^+ = V_r S_r^-2 V_r^T). The penalty rows follow the N dims residual rows, one
//! per displacement component (submovement-major), zero where the component is inside.
//!
//! Nonlinear parameter vector (length K (2 + S)): per submovement `onset, duration, shape...`;
//! the full parameter vector of [`Superposition`] follows by inserting x0 and D.

use super::submovements::Superposition;
use crate::error::{CoreError, Result};
use nalgebra::DMatrix;

/// Singular values of Phi below this fraction of the largest are treated as zero.
pub const RANK_TOLERANCE: f64 = 1e-10;

/// Limits of the displacement components and the weight of their penalty rows.
#[derive(Clone, Copy, Debug)]
pub struct DisplacementLimits<'a> {
    /// `|D_kj| <= limit[j]`, one positive limit per axis.
    pub limit: &'a [f64],
    /// Weight w of a penalty row `w (|D_kj| - limit[j])`; 0 counts the violations only.
    pub weight: f64,
}

/// The projected residual, its Jacobian and the linear solution at one theta.
#[derive(Clone, Debug)]
pub struct Projection {
    /// Model minus observed positions, row-major (N, dims) (entry i dims + j), then with
    /// limits K dims penalty rows.
    pub residual: Vec<f64>,
    /// d residual / d theta, row-major (rows of `residual`, nonlinear_count).
    pub jacobian: Vec<f64>,
    /// The full parameter vector (x0, then per submovement onset, duration, D, shape).
    pub params: Vec<f64>,
    /// Numerical rank of Phi (1 + K when every submovement is seen by the samples).
    pub rank: usize,
    /// Displacement components beyond their limits.
    pub violations: usize,
}

impl Superposition {
    /// Nonlinear parameters per submovement: onset, duration, shape...
    pub fn nonlinear_per_submovement(&self) -> usize {
        2 + self.kernel.shape_count()
    }

    /// Length of the nonlinear parameter vector.
    pub fn nonlinear_count(&self) -> usize {
        self.count * self.nonlinear_per_submovement()
    }

    /// The full parameter vector from the nonlinear parameters and the linear ones
    /// (`linear` row-major ((1 + K), dims): x0, then D of each submovement).
    pub fn full_parameters(&self, nonlinear: &[f64], linear: &[f64]) -> Result<Vec<f64>> {
        let (d, q) = (self.dims, self.nonlinear_per_submovement());
        if nonlinear.len() != self.nonlinear_count() {
            return Err(CoreError::invalid("nonlinear", format!("{} values (count (2 + shape))", self.nonlinear_count()), nonlinear.len()));
        }
        if linear.len() != (1 + self.count) * d {
            return Err(CoreError::invalid("linear", format!("{} values ((1 + count) dims)", (1 + self.count) * d), linear.len()));
        }
        let mut params = Vec::with_capacity(self.parameter_count());
        params.extend_from_slice(&linear[..d]);
        for (k, theta) in nonlinear.chunks_exact(q).enumerate() {
            params.extend_from_slice(&theta[..2]);
            params.extend_from_slice(&linear[(k + 1) * d..(k + 2) * d]);
            params.extend_from_slice(&theta[2..]);
        }
        Ok(params)
    }

    /// The projected residual and its Jacobian at `nonlinear` for the observed positions
    /// `observed` (row-major (N, dims), finite) at finite `time` (N), with the penalty rows of
    /// `limits` if given.
    pub fn project(&self, time: &[f64], observed: &[f64], nonlinear: &[f64], limits: Option<DisplacementLimits<'_>>) -> Result<Projection> {
        let (n, d, m, q) = (time.len(), self.dims, 1 + self.count, self.nonlinear_count());
        if observed.len() != n * d {
            return Err(CoreError::invalid("observed", format!("N dims = {} values", n * d), observed.len()));
        }
        if n < m {
            return Err(CoreError::invalid("time", format!("at least {m} samples (1 + count)"), n));
        }
        if let Some(bad) = time.iter().find(|t| !t.is_finite()) {
            return Err(CoreError::invalid("time", "finite sample times (missing samples left out)", bad));
        }
        if let Some(bad) = observed.iter().find(|x| !x.is_finite()) {
            return Err(CoreError::invalid("observed", "finite positions (missing samples left out)", bad));
        }
        if let Some(l) = &limits {
            if l.limit.len() != d {
                return Err(CoreError::invalid("limit", format!("{d} values (one per axis)"), l.limit.len()));
            }
            if let Some(bad) = l.limit.iter().find(|x| !(x.is_finite() && **x > 0.0)) {
                return Err(CoreError::invalid("limit", "positive, finite limits", bad));
            }
            if !(l.weight.is_finite() && l.weight >= 0.0) {
                return Err(CoreError::invalid("weight", "non-negative and finite", l.weight));
            }
        }
        let zeros = vec![0.0; m * d];
        let checked = self.full_parameters(nonlinear, &zeros)?;
        let subs = self.submovements(&checked)?;
        self.require_fitted_shapes(&subs)?;
        let columns: Vec<_> = subs.iter().map(|sub| self.kernel_columns(time, sub)).collect();

        let phi = DMatrix::from_fn(n, m, |i, c| if c == 0 { 1.0 } else { columns[c - 1].profile[i] });
        let y = DMatrix::from_row_slice(n, d, observed);
        let svd = phi.clone().svd(true, true);
        let (u, v_t) = match (&svd.u, &svd.v_t) {
            (Some(u), Some(v_t)) => (u, v_t),
            _ => return Err(CoreError::ill_conditioned("nonlinear", "a basis matrix with an SVD", "none").with_detail("nalgebra's SVD returned no singular vectors")),
        };
        let largest = svd.singular_values.max();
        if !(largest.is_finite() && largest > 0.0) {
            return Err(CoreError::ill_conditioned("nonlinear", "a finite, nonzero basis matrix", largest));
        }
        let kept: Vec<usize> = (0..m).filter(|&i| svd.singular_values[i] > RANK_TOLERANCE * largest).collect();
        let rank = kept.len();
        // U_r (n x r), V_r^T (r x m), 1 / S_r
        let u_r = u.select_columns(&kept);
        let v_t_r = v_t.select_rows(&kept);
        let inverse: Vec<f64> = kept.iter().map(|&i| 1.0 / svd.singular_values[i]).collect();
        // C = V_r S_r^-1 U_r^T Y
        let mut projected = u_r.transpose() * &y;
        for (r, &w) in inverse.iter().enumerate() {
            projected.row_mut(r).scale_mut(w);
        }
        let linear = v_t_r.transpose() * &projected;
        let residual = &phi * &linear - &y;
        // (Phi^+)^T e_{c} = U_r S_r^-1 V_r^T e_c, one column per basis column c
        let mut scaled_v = v_t_r.clone();
        for (r, &w) in inverse.iter().enumerate() {
            scaled_v.row_mut(r).scale_mut(w);
        }
        let pinv_t = &u_r * scaled_v;

        // (Phi^T Phi)^+ = V_r S_r^-2 V_r^T, for the derivative of the solution
        let mut gram_factor = v_t_r.clone();
        for (r, &w) in inverse.iter().enumerate() {
            gram_factor.row_mut(r).scale_mut(w * w);
        }
        let gram_inverse = v_t_r.transpose() * gram_factor;
        let outside: Vec<(usize, usize, f64)> = match &limits {
            None => Vec::new(),
            Some(l) => (0..self.count)
                .flat_map(|k| (0..d).map(move |j| (k, j)))
                .filter_map(|(k, j)| {
                    let value = linear[(k + 1, j)];
                    (value.abs() > l.limit[j]).then(|| (k, j, value.signum()))
                })
                .collect(),
        };
        let extra = if limits.is_some() { self.count * d } else { 0 };
        let rows = n * d + extra;

        let per = self.nonlinear_per_submovement();
        let mut jacobian = vec![0.0; rows * q];
        for (k, cols) in columns.iter().enumerate() {
            for (l, derivative) in cols.derivatives.iter().enumerate() {
                let column = k * per + l;
                let dphi = nalgebra::DVector::from_column_slice(derivative);
                // (I - P) phi'
                let orthogonal = &dphi - &u_r * (u_r.transpose() * &dphi);
                // phi' . r_j
                let along = residual.transpose() * &dphi;
                for j in 0..d {
                    let (c, g) = (linear[(k + 1, j)], along[j]);
                    for i in 0..n {
                        jacobian[(i * d + j) * q + column] = orthogonal[i] * c - pinv_t[(i, k + 1)] * g;
                    }
                }
                if let (Some(lim), false) = (&limits, outside.is_empty()) {
                    // dC = (Phi^T Phi)^+ (e_{k+1} (phi' . e_j) - Phi^T phi' C_{k+1, j}), e = -r
                    let phi_dphi = phi.transpose() * &dphi;
                    for &(kk, j, sign) in &outside {
                        let rhs_row = kk + 1;
                        let mut derivative_c = -along[j] * gram_inverse[(rhs_row, k + 1)];
                        for c in 0..m {
                            derivative_c -= gram_inverse[(rhs_row, c)] * phi_dphi[c] * linear[(k + 1, j)];
                        }
                        jacobian[(n * d + kk * d + j) * q + column] = lim.weight * sign * derivative_c;
                    }
                }
            }
        }
        let linear_rows: Vec<f64> = (0..m).flat_map(|r| (0..d).map(move |j| (r, j))).map(|(r, j)| linear[(r, j)]).collect();
        let mut flat_residual = vec![0.0; rows];
        for i in 0..n {
            for j in 0..d {
                flat_residual[i * d + j] = residual[(i, j)];
            }
        }
        if let Some(lim) = &limits {
            for &(k, j, _) in &outside {
                flat_residual[n * d + k * d + j] = lim.weight * (linear[(k + 1, j)].abs() - lim.limit[j]);
            }
        }
        Ok(Projection {
            residual: flat_residual,
            jacobian,
            params: self.full_parameters(nonlinear, &linear_rows)?,
            rank,
            violations: outside.len(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::submovements::SubmovementKernel;
    use super::*;

    /// Two axes, three submovements, the observed positions a superposition plus a
    /// deterministic wiggle (so the residual is not zero).
    fn problem(kernel: SubmovementKernel) -> (Superposition, Vec<f64>, Vec<f64>, Vec<f64>) {
        let sup = Superposition::new(kernel, 2, 3).unwrap();
        let time: Vec<f64> = (0..150).map(|i| 0.0031 + i as f64 / 100.0).collect();
        let observed: Vec<f64> = time
            .iter()
            .flat_map(|&t| {
                let x = 0.2 * (1.0 / (1.0 + (-8.0 * (t - 0.5)).exp())) + 0.003 * (17.0 * t).sin();
                [x + 0.01, -0.5 * x + 0.002 * (11.0 * t).cos()]
            })
            .collect();
        let mut nonlinear = Vec::new();
        for k in 0..3 {
            nonlinear.extend([0.1 + 0.3 * k as f64, 0.5 + 0.1 * k as f64]);
            match kernel {
                SubmovementKernel::MinimumJerk => {}
                SubmovementKernel::MinimumEffort => nonlinear.push(2.5 + 0.7 * k as f64),
                SubmovementKernel::Beta => nonlinear.extend([1.4 + k as f64, 3.1 - 0.5 * k as f64]),
            }
        }
        (sup, time, observed, nonlinear)
    }

    /// The Jacobian rows `rows` at `nonlinear` equal central differences of the residual.
    fn assert_central_differences(
        sup: &Superposition,
        time: &[f64],
        observed: &[f64],
        nonlinear: &[f64],
        limits: Option<DisplacementLimits<'_>>,
        rows: std::ops::Range<usize>,
        tolerance: f64,
    ) {
        let projection = sup.project(time, observed, nonlinear, limits).unwrap();
        let q = sup.nonlinear_count();
        for c in 0..q {
            let h = 1e-6;
            let (mut hi, mut lo) = (nonlinear.to_vec(), nonlinear.to_vec());
            hi[c] += h;
            lo[c] -= h;
            let up = sup.project(time, observed, &hi, limits).unwrap().residual;
            let down = sup.project(time, observed, &lo, limits).unwrap().residual;
            for r in rows.clone() {
                let numeric = (up[r] - down[r]) / (2.0 * h);
                let analytic = projection.jacobian[r * q + c];
                assert!((numeric - analytic).abs() < tolerance * (1.0 + analytic.abs()), "{:?} column {c} row {r}: {numeric} vs {analytic}", sup.kernel);
            }
        }
    }

    #[test]
    fn residual_is_the_full_model_at_the_least_squares_solution() {
        for kernel in [SubmovementKernel::MinimumJerk, SubmovementKernel::MinimumEffort, SubmovementKernel::Beta] {
            let (sup, time, observed, nonlinear) = problem(kernel);
            let projection = sup.project(&time, &observed, &nonlinear, None).unwrap();
            assert_eq!(projection.rank, 4);
            let model = sup.evaluate(&time, &projection.params, 0).unwrap();
            for (r, (&x, &y)) in model.iter().zip(&observed).enumerate() {
                assert!((projection.residual[r] - (x - y)).abs() < 1e-12, "{kernel:?} row {r}");
            }
            // least squares: the residual is orthogonal to the linear columns of the full
            // model's Jacobian (x0 and every displacement)
            let p = sup.parameter_count();
            let (mut value, mut full) = (vec![0.0; model.len()], vec![0.0; model.len() * p]);
            sup.position_jacobian(&time, &projection.params, &mut value, &mut full).unwrap();
            let width = sup.per_submovement();
            let linear: Vec<usize> = (0..2).chain((0..3).flat_map(|k| (0..2).map(move |j| 2 + k * width + 2 + j))).collect();
            for c in linear {
                let dot: f64 = (0..model.len()).map(|r| full[r * p + c] * projection.residual[r]).sum();
                assert!(dot.abs() < 1e-11, "{kernel:?} column {c}: {dot}");
            }
        }
    }

    #[test]
    fn jacobian_matches_central_differences_of_the_projected_residual() {
        for kernel in [SubmovementKernel::MinimumJerk, SubmovementKernel::MinimumEffort, SubmovementKernel::Beta] {
            let (sup, time, observed, nonlinear) = problem(kernel);
            assert_central_differences(&sup, &time, &observed, &nonlinear, None, 0..observed.len(), 1e-7);
        }
    }

    #[test]
    fn penalty_rows_and_their_jacobian_match_central_differences() {
        for kernel in [SubmovementKernel::MinimumJerk, SubmovementKernel::Beta] {
            let (sup, time, observed, nonlinear) = problem(kernel);
            let free = sup.project(&time, &observed, &nonlinear, None).unwrap();
            // limits below some displacement components: those rows are active
            let width = sup.per_submovement();
            let largest = (0..2).map(|j| (0..3).map(|k| free.params[2 + k * width + 2 + j].abs()).fold(0.0, f64::max)).collect::<Vec<_>>();
            let limit: Vec<f64> = largest.iter().map(|x| 0.7 * x).collect();
            let limits = Some(DisplacementLimits { limit: &limit, weight: 3.0 });
            let projection = sup.project(&time, &observed, &nonlinear, limits).unwrap();
            assert!(projection.violations >= 2);
            assert_eq!(projection.residual.len(), observed.len() + 6);
            assert_eq!(&projection.residual[..observed.len()], &free.residual[..]);
            assert_central_differences(&sup, &time, &observed, &nonlinear, limits, observed.len()..projection.residual.len(), 1e-6);
            let bad = [1.0];
            assert_eq!(sup.project(&time, &observed, &nonlinear, Some(DisplacementLimits { limit: &bad, weight: 1.0 })).unwrap_err().argument, "limit");
        }
    }

    #[test]
    fn a_submovement_outside_the_samples_drops_the_rank_and_stays_finite() {
        let (sup, time, observed, mut nonlinear) = problem(SubmovementKernel::MinimumJerk);
        nonlinear[4] = 5.0; // the third submovement starts after the last sample: zero column
        let projection = sup.project(&time, &observed, &nonlinear, None).unwrap();
        assert_eq!(projection.rank, 3);
        assert!(projection.residual.iter().chain(&projection.jacobian).all(|x| x.is_finite()));
        assert_eq!(&projection.params[2 + 2 * 4 + 2..2 + 2 * 4 + 4], &[0.0, 0.0]);
    }

    #[test]
    fn rejects_bad_input() {
        let (sup, time, observed, nonlinear) = problem(SubmovementKernel::Beta);
        assert_eq!(sup.project(&time, &observed[1..], &nonlinear, None).unwrap_err().argument, "observed");
        assert_eq!(sup.project(&time, &observed, &nonlinear[1..], None).unwrap_err().argument, "nonlinear");
        let mut nan = observed.clone();
        nan[3] = f64::NAN;
        assert_eq!(sup.project(&time, &nan, &nonlinear, None).unwrap_err().argument, "observed");
        let mut wide = nonlinear.clone();
        wide[2] = 25.0;
        assert_eq!(sup.project(&time, &observed, &wide, None).unwrap_err().argument, "params");
        assert_eq!(sup.project(&time[..3], &observed[..6], &nonlinear, None).unwrap_err().argument, "time");
    }
}

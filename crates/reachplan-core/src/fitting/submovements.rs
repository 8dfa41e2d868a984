//! A superposition of K overlapping submovements in `dims` dimensions and its analytic
//! Jacobian over a sample array (submovement decomposition).
//!
//! Model, per axis j at time t:
//!
//!   x_j(t) = x0_j + sum_k D_kj I(s_k; a_k, b_k),   s_k = (t - t0_k) / T_k,
//!
//! with I the Beta-family position profile of the fitting kernels (eq. 17, regularized
//! incomplete Beta function, clamped to 0 before the onset and 1 after the end): minimum jerk
//! a = b = 3, minimum effort of a fitted order a = b = n (the rest-to-rest minimum-effort
//! profile of order n), Beta a, b free. Velocity and acceleration follow from the Beta speed
//! rows of [`super::beta_speed`] (density f and its slope).
//!
//! Parameter vector (length dims + K (2 + dims + S), S shape parameters per submovement):
//! `[x0_1 .. x0_dims, then per submovement: onset, duration, D_1 .. D_dims, shape...]`.
//!
//! Jacobian of x_j at one sample (f = density at s, zero outside 0 < s < 1):
//!   dx_j/dx0_j = 1,  dx_j/dt0_k = -D_kj f / T_k,  dx_j/dT_k = -D_kj s f / T_k,
//!   dx_j/dD_kj = I(s),  dx_j/da_k = D_kj dI/da,  dx_j/db_k = D_kj dI/db
//! (minimum effort: dx_j/dn_k = D_kj (dI/da + dI/db)). The shape derivatives
//!   dI/da = int_0^s f(u) (ln u - psi(a) + psi(a + b)) du,
//!   dI/db = int_0^s f(u) (ln(1 - u) - psi(b) + psi(a + b)) du
//! have no closed form; they are integrated by Gauss-Legendre quadrature (nodes and weights
//! from the Golub-Welsch eigenproblem, nalgebra) after the substitution u = s w^4 (for s <= 1/2)
//! or from the other end, -int_s^1 with u = 1 - (1 - s) w^4 (each integrand integrates to 0
//! over [0, 1]), which smooths the logarithmic end singularities: absolute accuracy 1e-7 or
//! better for shapes in [1, [`MAX_FITTED_SHAPE`]] (tested against central differences of I);
//! larger shapes (narrow densities the fixed rule resolves poorly) are refused by the Jacobian.

use super::beta_speed::{beta_speed_profile, position_profile_at as position_profile, BETA_SPEED_PARAMETERS};
use crate::beta_profile::{require_shape, BetaProfile};
use crate::error::{CoreError, Result};
use nalgebra::{DMatrix, SymmetricEigen};
use statrs::function::beta::ln_beta;
use statrs::function::gamma::digamma;
use std::sync::OnceLock;

/// The largest shape parameter (a, b or order) the Jacobian accepts (its accuracy contract).
pub const MAX_FITTED_SHAPE: f64 = 20.0;

/// The kernel of every submovement of a superposition.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SubmovementKernel {
    /// I_s(3, 3), no shape parameter.
    MinimumJerk,
    /// I_s(n, n), one shape parameter: the order n.
    MinimumEffort,
    /// I_s(a, b), two shape parameters.
    Beta,
}

impl SubmovementKernel {
    /// `"minimum_jerk"`, `"minimum_effort"` or `"beta"` (the names of `reachplan.decompose`).
    pub fn from_name(name: &str) -> Result<Self> {
        match name {
            "minimum_jerk" => Ok(SubmovementKernel::MinimumJerk),
            "minimum_effort" => Ok(SubmovementKernel::MinimumEffort),
            "beta" => Ok(SubmovementKernel::Beta),
            other => Err(CoreError::invalid("kernel", "one of \"minimum_jerk\", \"minimum_effort\", \"beta\"", format!("{other:?}"))),
        }
    }

    /// Number of shape parameters per submovement (0, 1 or 2).
    pub fn shape_count(self) -> usize {
        match self {
            SubmovementKernel::MinimumJerk => 0,
            SubmovementKernel::MinimumEffort => 1,
            SubmovementKernel::Beta => 2,
        }
    }

    /// (a, b) from a submovement's shape parameters (checked to be in [1, MAX_SHAPE]).
    fn shape(self, shape: &[f64]) -> Result<(f64, f64)> {
        match self {
            SubmovementKernel::MinimumJerk => Ok((3.0, 3.0)),
            SubmovementKernel::MinimumEffort => {
                let n = require_shape("order", shape[0])?;
                Ok((n, n))
            }
            SubmovementKernel::Beta => Ok((require_shape("a", shape[0])?, require_shape("b", shape[1])?)),
        }
    }
}

/// The layout of a superposition's parameter vector.
#[derive(Clone, Copy, Debug)]
pub struct Superposition {
    /// The kernel (shape family) of every submovement.
    pub kernel: SubmovementKernel,
    /// The number of coordinates of each displacement (>= 1).
    pub dims: usize,
    /// The number of submovements (>= 1).
    pub count: usize,
}

/// One submovement read from the parameter vector, checked.
pub(super) struct Submovement<'a> {
    pub(super) onset: f64,
    pub(super) duration: f64,
    pub(super) displacement: &'a [f64],
    pub(super) a: f64,
    pub(super) b: f64,
}

/// One submovement's unit kernel at the samples: its position profile I(s) and the
/// derivatives of I in its nonlinear parameters (onset, duration, shape...), one column each.
pub(super) struct KernelColumns {
    pub(super) profile: Vec<f64>,
    pub(super) derivatives: Vec<Vec<f64>>,
}

impl Superposition {
    /// Check the layout: `dims` >= 1, `count` >= 1 submovements.
    pub fn new(kernel: SubmovementKernel, dims: usize, count: usize) -> Result<Self> {
        if dims == 0 {
            return Err(CoreError::invalid("dims", "at least 1 coordinate", dims));
        }
        if count == 0 {
            return Err(CoreError::invalid("count", "at least 1 submovement", count));
        }
        Ok(Superposition { kernel, dims, count })
    }

    /// Parameters per submovement: onset, duration, dims displacements, shape.
    pub fn per_submovement(&self) -> usize {
        2 + self.dims + self.kernel.shape_count()
    }

    /// Length of the parameter vector.
    pub fn parameter_count(&self) -> usize {
        self.dims + self.count * self.per_submovement()
    }

    pub(super) fn submovements<'a>(&self, params: &'a [f64]) -> Result<Vec<Submovement<'a>>> {
        if params.len() != self.parameter_count() {
            return Err(CoreError::invalid(
                "params",
                format!("{} values (dims + count (2 + dims + shape))", self.parameter_count()),
                params.len(),
            ));
        }
        if let Some(bad) = params.iter().find(|p| !p.is_finite()) {
            return Err(CoreError::invalid("params", "finite values", bad));
        }
        let width = self.per_submovement();
        params[self.dims..]
            .chunks_exact(width)
            .map(|chunk| {
                let (onset, duration) = (chunk[0], chunk[1]);
                if duration <= 0.0 {
                    return Err(CoreError::invalid("duration", "positive", duration));
                }
                let (a, b) = self.kernel.shape(&chunk[2 + self.dims..])?;
                Ok(Submovement { onset, duration, displacement: &chunk[2..2 + self.dims], a, b })
            })
            .collect()
    }

    /// The `nu`-th time derivative (0 position, 1 velocity, 2 acceleration) of the
    /// superposition at `time`, row-major (N, dims); NaN times give NaN rows.
    pub fn evaluate(&self, time: &[f64], params: &[f64], nu: usize) -> Result<Vec<f64>> {
        if nu > 2 {
            return Err(CoreError::invalid("nu", "0, 1 or 2", nu));
        }
        let subs = self.submovements(params)?;
        let (n, d) = (time.len(), self.dims);
        let mut out = vec![0.0; n * d];
        if nu == 0 {
            for row in out.chunks_exact_mut(d) {
                row.copy_from_slice(&params[..d]);
            }
        }
        let mut speed = vec![0.0; n];
        let mut rows = vec![0.0; n * BETA_SPEED_PARAMETERS];
        for sub in &subs {
            let profile: Vec<f64> = match nu {
                0 => time.iter().map(|&t| position_profile((t - sub.onset) / sub.duration, sub.a, sub.b)).collect(),
                _ => {
                    beta_speed_profile(time, sub.onset, sub.duration, 1.0, sub.a, sub.b, &mut speed, &mut rows)?;
                    if nu == 1 {
                        speed.clone()
                    } else {
                        // acceleration = -d(speed)/d(onset)
                        rows.chunks_exact(BETA_SPEED_PARAMETERS).map(|r| -r[0]).collect()
                    }
                }
            };
            for ((row, &p), &t) in out.chunks_exact_mut(d).zip(&profile).zip(time) {
                for (x, &dj) in row.iter_mut().zip(sub.displacement) {
                    *x = if t.is_nan() { f64::NAN } else { *x + dj * p };
                }
            }
        }
        Ok(out)
    }

    /// Positions at `time` (row-major (N, dims), into `value`) and their Jacobian in the
    /// parameters (row-major (N dims, parameter_count), row i dims + j for axis j of sample i,
    /// into `jacobian`). Times must be finite.
    pub fn position_jacobian(&self, time: &[f64], params: &[f64], value: &mut [f64], jacobian: &mut [f64]) -> Result<()> {
        let subs = self.submovements(params)?;
        let (n, d, p) = (time.len(), self.dims, self.parameter_count());
        if value.len() != n * d || jacobian.len() != n * d * p {
            return Err(CoreError::invalid("value", "arrays of N dims and N dims x parameters values", value.len()));
        }
        if let Some(bad) = time.iter().find(|t| !t.is_finite()) {
            return Err(CoreError::invalid("time", "finite sample times (missing samples left out)", bad));
        }
        jacobian.iter_mut().for_each(|x| *x = 0.0);
        for (i, row) in value.chunks_exact_mut(d).enumerate() {
            row.copy_from_slice(&params[..d]);
            for j in 0..d {
                jacobian[(i * d + j) * p + j] = 1.0;
            }
        }
        let width = self.per_submovement();
        let shapes = self.kernel.shape_count();
        self.require_fitted_shapes(&subs)?;
        for (k, sub) in subs.iter().enumerate() {
            let column = d + k * width;
            let columns = self.kernel_columns(time, sub);
            for i in 0..n {
                for j in 0..d {
                    let dj = sub.displacement[j];
                    value[i * d + j] += dj * columns.profile[i];
                    let jrow = &mut jacobian[(i * d + j) * p..(i * d + j + 1) * p];
                    jrow[column] = dj * columns.derivatives[0][i];
                    jrow[column + 1] = dj * columns.derivatives[1][i];
                    jrow[column + 2 + j] = columns.profile[i];
                    for l in 0..shapes {
                        jrow[column + 2 + d + l] = dj * columns.derivatives[2 + l][i];
                    }
                }
            }
        }
        Ok(())
    }

    /// Refuse shapes above [`MAX_FITTED_SHAPE`] (the quadrature's accuracy contract).
    pub(super) fn require_fitted_shapes(&self, subs: &[Submovement<'_>]) -> Result<()> {
        match subs.iter().find(|s| s.a.max(s.b) > MAX_FITTED_SHAPE) {
            Some(sub) => Err(CoreError::ill_conditioned("params", format!("shapes at most {MAX_FITTED_SHAPE:?}"), sub.a.max(sub.b))
                .with_detail("the quadrature of the shape derivatives is accurate to 1e-7 up to there")),
            None => Ok(()),
        }
    }

    /// The unit kernel of `sub` at finite `time` and its derivatives in onset, duration and
    /// the kernel's shape parameters (minimum effort: dI/dn = dI/da + dI/db).
    pub(super) fn kernel_columns(&self, time: &[f64], sub: &Submovement<'_>) -> KernelColumns {
        let shapes = self.kernel.shape_count();
        let n = time.len();
        let mut profile = vec![0.0; n];
        let mut derivatives = vec![vec![0.0; n]; 2 + shapes];
        let quadrature = (shapes > 0).then(|| ShapeDerivatives::new(sub.a, sub.b));
        for (i, &t) in time.iter().enumerate() {
            let s = (t - sub.onset) / sub.duration;
            profile[i] = position_profile(s, sub.a, sub.b);
            if !(s > 0.0 && s < 1.0) {
                continue;
            }
            let f = density(s, sub.a, sub.b);
            derivatives[0][i] = -f / sub.duration;
            derivatives[1][i] = -s * f / sub.duration;
            if let Some(q) = &quadrature {
                let (da, db) = q.at(s);
                match self.kernel {
                    SubmovementKernel::MinimumEffort => derivatives[2][i] = da + db,
                    _ => {
                        derivatives[2][i] = da;
                        derivatives[3][i] = db;
                    }
                }
            }
        }
        KernelColumns { profile, derivatives }
    }

    /// Per submovement: (time of its peak speed, its peak speed |D| max f / T), from the Beta
    /// profile's mode and peak density.
    pub fn peaks(&self, params: &[f64]) -> Result<Vec<(f64, f64)>> {
        self.submovements(params)?
            .iter()
            .map(|sub| {
                let profile = BetaProfile::new(sub.a, sub.b)?;
                let (p, q) = (sub.a - 1.0, sub.b - 1.0);
                let mode = if p + q == 0.0 { 0.5 } else { p / (p + q) };
                let norm = sub.displacement.iter().map(|x| x * x).sum::<f64>().sqrt();
                Ok((sub.onset + mode * sub.duration, norm * profile.peak_density() / sub.duration))
            })
            .collect()
    }
}

/// The Beta density s^(a-1) (1-s)^(b-1) / B(a, b) for 0 < s < 1.
fn density(s: f64, a: f64, b: f64) -> f64 {
    ((a - 1.0) * s.ln() + (b - 1.0) * (-s).ln_1p() - ln_beta(a, b)).exp()
}

/// Gauss-Legendre nodes on [0, 1] and their weights.
const QUADRATURE_NODES: usize = 24;

/// The Gauss-Legendre rule on [0, 1] after the substitution u = length w^4, per node w: the
/// offset factor w^4, its logarithm 4 ln w (so ln u = ln length + 4 ln w costs one logarithm
/// per sample, not per node) and the weight times the substitution's derivative, 4 w^3.
struct SubstitutedRule {
    offset: [f64; QUADRATURE_NODES],
    log_offset: [f64; QUADRATURE_NODES],
    weight: [f64; QUADRATURE_NODES],
}

fn substituted_rule() -> &'static SubstitutedRule {
    static RULE: OnceLock<SubstitutedRule> = OnceLock::new();
    RULE.get_or_init(|| {
        // Golub-Welsch: the Jacobi matrix of the Legendre recurrence, off-diagonal
        // k / sqrt(4 k^2 - 1); nodes are its eigenvalues, weights 2 v_0^2 on [-1, 1].
        let m = QUADRATURE_NODES;
        let jacobi = DMatrix::from_fn(m, m, |i, j| {
            if i + 1 == j || j + 1 == i {
                let k = i.max(j) as f64;
                k / (4.0 * k * k - 1.0).sqrt()
            } else {
                0.0
            }
        });
        let eigen = SymmetricEigen::new(jacobi);
        let mut rule = SubstitutedRule { offset: [0.0; QUADRATURE_NODES], log_offset: [0.0; QUADRATURE_NODES], weight: [0.0; QUADRATURE_NODES] };
        for i in 0..m {
            let w = 0.5 * (eigen.eigenvalues[i] + 1.0);
            let weight = eigen.eigenvectors[(0, i)].powi(2);
            rule.offset[i] = w.powi(4);
            rule.log_offset[i] = 4.0 * w.ln();
            rule.weight[i] = 4.0 * w.powi(3) * weight;
        }
        rule
    })
}

/// dI/da and dI/db at s for one (a, b) (see the module documentation).
struct ShapeDerivatives {
    a: f64,
    b: f64,
    log_beta: f64,
    psi_a: f64,
    psi_b: f64,
}

impl ShapeDerivatives {
    fn new(a: f64, b: f64) -> Self {
        let psi_ab = digamma(a + b);
        ShapeDerivatives { a, b, log_beta: ln_beta(a, b), psi_a: digamma(a) - psi_ab, psi_b: digamma(b) - psi_ab }
    }

    fn at(&self, s: f64) -> (f64, f64) {
        let rule = substituted_rule();
        let (from_start, length) = if s <= 0.5 { (true, s) } else { (false, 1.0 - s) };
        let log_length = length.ln();
        let (mut da, mut db) = (0.0, 0.0);
        for ((&factor, &log_factor), &weight) in rule.offset.iter().zip(&rule.log_offset).zip(&rule.weight) {
            let offset = length * factor;
            let (ln_u, ln_r) = if from_start {
                (log_length + log_factor, (-offset).ln_1p())
            } else {
                ((-offset).ln_1p(), log_length + log_factor)
            };
            let f = ((self.a - 1.0) * ln_u + (self.b - 1.0) * ln_r - self.log_beta).exp();
            let jacobian = length * weight * f;
            da += jacobian * (ln_u - self.psi_a);
            db += jacobian * (ln_r - self.psi_b);
        }
        if from_start {
            (da, db)
        } else {
            (-da, -db)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use statrs::function::beta::beta_reg;

    fn layout(kernel: SubmovementKernel, count: usize) -> (Superposition, Vec<f64>) {
        let sup = Superposition::new(kernel, 2, count).unwrap();
        let mut params = vec![0.01, -0.02];
        for k in 0..count {
            params.extend([0.05 + 0.17 * k as f64, 0.4 + 0.05 * k as f64, 0.2 / (k + 1) as f64, -0.05 * k as f64]);
            match kernel {
                SubmovementKernel::MinimumJerk => {}
                SubmovementKernel::MinimumEffort => params.push(2.6 + 0.5 * k as f64),
                SubmovementKernel::Beta => params.extend([1.3 + k as f64, 2.7]),
            }
        }
        (sup, params)
    }

    #[test]
    fn jacobian_matches_central_differences() {
        let time: Vec<f64> = (0..120).map(|i| 0.0031 + i as f64 / 100.0).collect();
        for kernel in [SubmovementKernel::MinimumJerk, SubmovementKernel::MinimumEffort, SubmovementKernel::Beta] {
            let (sup, params) = layout(kernel, 3);
            let p = sup.parameter_count();
            let n = time.len() * 2;
            let mut value = vec![0.0; n];
            let mut jacobian = vec![0.0; n * p];
            sup.position_jacobian(&time, &params, &mut value, &mut jacobian).unwrap();
            assert_eq!(value, sup.evaluate(&time, &params, 0).unwrap());
            for c in 0..p {
                let h = 1e-6;
                let (mut hi, mut lo) = (params.clone(), params.clone());
                hi[c] += h;
                lo[c] -= h;
                let (up, down) = (sup.evaluate(&time, &hi, 0).unwrap(), sup.evaluate(&time, &lo, 0).unwrap());
                for r in 0..n {
                    let numeric = (up[r] - down[r]) / (2.0 * h);
                    let analytic = jacobian[r * p + c];
                    assert!((numeric - analytic).abs() < 1e-7 * (1.0 + analytic.abs()), "{kernel:?} column {c} row {r}: {numeric} vs {analytic}");
                }
            }
        }
    }

    #[test]
    fn shape_derivatives_at_unit_shapes_and_large_shapes() {
        // a = 1 and b = 1 (log singularities at the ends) and shapes near the contract's top
        for (a, b) in [(1.0, 1.0), (1.0, 4.0), (4.0, 1.0), (1.5, 2.5), (14.0, 20.0)] {
            let q = ShapeDerivatives::new(a, b);
            for s in [1e-4, 0.1, 0.37, 0.5, 0.63, 0.9, 1.0 - 1e-4] {
                let h = 1e-6;
                // central differences (I is smooth in a, b > 0, so below 1 too)
                let numeric_a = (beta_reg(a + h, b, s) - beta_reg(a - h, b, s)) / (2.0 * h);
                let numeric_b = (beta_reg(a, b + h, s) - beta_reg(a, b - h, s)) / (2.0 * h);
                let (da, db) = q.at(s);
                assert!((da - numeric_a).abs() < 1e-7 * (1.0 + da.abs()), "a={a} b={b} s={s}: {da} vs {numeric_a}");
                assert!((db - numeric_b).abs() < 1e-7 * (1.0 + db.abs()), "a={a} b={b} s={s}: {db} vs {numeric_b}");
            }
        }
    }

    #[test]
    fn velocity_and_acceleration_are_derivatives_of_position() {
        let (sup, params) = layout(SubmovementKernel::Beta, 2);
        let time: Vec<f64> = (1..99).map(|i| 0.0031 + i as f64 / 100.0).collect();
        let h = 1e-6;
        let shifted = |delta: f64| time.iter().map(|t| t + delta).collect::<Vec<_>>();
        for nu in 0..2 {
            let (up, down) = (sup.evaluate(&shifted(h), &params, nu).unwrap(), sup.evaluate(&shifted(-h), &params, nu).unwrap());
            let next = sup.evaluate(&time, &params, nu + 1).unwrap();
            for r in 0..next.len() {
                let numeric = (up[r] - down[r]) / (2.0 * h);
                assert!((numeric - next[r]).abs() < 1e-5 * (1.0 + next[r].abs()), "nu={nu} row {r}: {numeric} vs {}", next[r]);
            }
        }
        // rest before the first onset and after the last end: start position, then the sum
        let end = sup.evaluate(&[-1.0, 5.0], &params, 0).unwrap();
        assert_eq!(&end[..2], &params[..2]);
        assert!((end[2] - (0.01 + 0.2 + 0.1)).abs() < 1e-15 && (end[3] - (-0.02 - 0.05)).abs() < 1e-15);
    }

    #[test]
    fn peaks_of_minimum_jerk_are_at_mid_movement() {
        let sup = Superposition::new(SubmovementKernel::MinimumJerk, 2, 1).unwrap();
        let peaks = sup.peaks(&[0.0, 0.0, 0.1, 0.5, 0.3, 0.4]).unwrap();
        assert!((peaks[0].0 - 0.35).abs() < 1e-15);
        assert!((peaks[0].1 - 1.875 * 0.5 / 0.5).abs() < 1e-12);
    }

    #[test]
    fn rejects_bad_parameters() {
        let sup = Superposition::new(SubmovementKernel::MinimumEffort, 1, 1).unwrap();
        assert_eq!(sup.evaluate(&[0.0], &[0.0, 0.0, 1.0], 0).unwrap_err().argument, "params");
        assert_eq!(sup.evaluate(&[0.0], &[0.0, 0.0, -1.0, 1.0, 3.0], 0).unwrap_err().argument, "duration");
        assert_eq!(sup.evaluate(&[0.0], &[0.0, 0.0, 1.0, 1.0, 0.5], 0).unwrap_err().argument, "order");
        assert_eq!(sup.evaluate(&[0.0], &[0.0, 0.0, 1.0, 1.0, 3.0], 3).unwrap_err().argument, "nu");
        let (mut v, mut j) = (vec![0.0; 1], vec![0.0; 5]);
        assert_eq!(sup.position_jacobian(&[f64::NAN], &[0.0, 0.0, 1.0, 1.0, 3.0], &mut v, &mut j).unwrap_err().argument, "time");
        assert_eq!(SubmovementKernel::from_name("gauss").unwrap_err().argument, "kernel");
        assert_eq!(Superposition::new(SubmovementKernel::Beta, 0, 1).unwrap_err().argument, "dims");
    }
}

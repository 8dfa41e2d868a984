//! The least-squares problem of a Beta-family speed fit: the model speed at the usable samples
//! of a uniform grid (passed through the preprocessing operator), its residual against the
//! observed speed and the Jacobian in the varied parameters.
//!
//! Parameters, in order: `start_time`, then `duration` or (with `use_end`) `end_time`, then
//! `amplitude` and the model's shape parameters (none for minimum jerk, `order` for minimum
//! effort, `a`, `b` for the Beta profile). With `use_end` the duration is
//! `end_time - start_time`, so the `start_time` column at fixed `end_time` is
//! d/d start_time - d/d duration. The last evaluation is kept: evaluating the same parameters
//! again (bit for bit) costs nothing, so an optimizer may ask for the residual and the
//! Jacobian at one point in two calls.

use super::beta_speed::{beta_speed_processed, BETA_SPEED_ROW};
use super::operator::SpeedOperator;
use crate::error::{CoreError, Result};

/// How a Beta-family model's shape parameters give the density's exponents (a, b).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BetaShape {
    /// Minimum jerk: a = b = 3, no shape parameter.
    MinimumJerk,
    /// Rest-to-rest minimum effort of real order n: a = b = n (shape parameter `order`).
    MinimumEffort,
    /// The asymmetric Beta profile I_s(a, b) of eq. 17 (shape parameters `a`, `b`).
    BetaProfile,
}

impl BetaShape {
    /// The shape of a fit model name: `"minimum_jerk"`, `"minimum_effort"`, `"beta_profile"`.
    pub fn from_model(model: &str) -> Result<Self> {
        match model {
            "minimum_jerk" => Ok(BetaShape::MinimumJerk),
            "minimum_effort" => Ok(BetaShape::MinimumEffort),
            "beta_profile" => Ok(BetaShape::BetaProfile),
            other => Err(CoreError::invalid(
                "model",
                "one of the Beta-family models 'minimum_jerk', 'minimum_effort', 'beta_profile'",
                format!("{other:?}"),
            )),
        }
    }

    /// Number of parameters: start_time, duration (or end_time), amplitude and the shape.
    pub fn parameter_count(self) -> usize {
        match self {
            BetaShape::MinimumJerk => 3,
            BetaShape::MinimumEffort => 4,
            BetaShape::BetaProfile => 5,
        }
    }

    /// (a, b) of the density from the parameter values.
    fn exponents(self, values: &[f64]) -> (f64, f64) {
        match self {
            BetaShape::MinimumJerk => (3.0, 3.0),
            BetaShape::MinimumEffort => (values[3], values[3]),
            BetaShape::BetaProfile => (values[3], values[4]),
        }
    }

    /// The model's derivative in parameter `q` from one row [speed, d/dt0, d/dT, d/dL, d/da, d/db]
    /// of the Beta speed kernel (d/d order = d/da + d/db for the symmetric family).
    fn column(self, row: &[f64], q: usize) -> f64 {
        match (self, q) {
            (BetaShape::MinimumEffort, 3) => row[4] + row[5],
            _ => row[1 + q],
        }
    }
}

/// A Beta-family speed fit (see the module documentation).
#[derive(Clone, Debug)]
pub struct BetaSpeedProblem {
    time: Vec<f64>,
    observed: Vec<f64>,
    usable: Option<Vec<usize>>,
    operator: Option<SpeedOperator>,
    values: Vec<f64>,
    free: Vec<usize>,
    shape: BetaShape,
    use_end: bool,
    rows: Vec<f64>,
    last: Option<Vec<u64>>,
    speed: Vec<f64>,
    jacobian: Vec<f64>,
}

impl BetaSpeedProblem {
    /// A problem on the uniform grid `time` (N,) with the observed speed at its usable samples
    /// (`usable`: a mask of N entries, or None for all), the preprocessing `operator` applied
    /// to the model (None: the raw model), the parameter `values` (`shape.parameter_count()`
    /// of them; the ones not in `free` stay as given) and the indices `free` of the varied
    /// parameters, in the order of the optimizer's vector.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        time: Vec<f64>,
        observed: Vec<f64>,
        usable: Option<&[bool]>,
        operator: Option<SpeedOperator>,
        values: Vec<f64>,
        free: Vec<usize>,
        shape: BetaShape,
        use_end: bool,
    ) -> Result<Self> {
        let usable = match usable {
            None => None,
            Some(mask) => {
                if mask.len() != time.len() {
                    return Err(CoreError::invalid(
                        "usable",
                        format!("a mask with one entry per grid time ({})", time.len()),
                        format!("{} entries", mask.len()),
                    ));
                }
                Some(mask.iter().enumerate().filter(|(_, &u)| u).map(|(i, _)| i).collect::<Vec<_>>())
            }
        };
        let count = usable.as_ref().map_or(time.len(), Vec::len);
        if observed.len() != count {
            return Err(CoreError::invalid(
                "observed",
                format!("one speed per usable sample ({count})"),
                format!("{} speeds", observed.len()),
            ));
        }
        let needed = shape.parameter_count();
        if values.len() != needed {
            return Err(CoreError::invalid(
                "values",
                format!("{needed} parameter values for this model"),
                format!("{} values", values.len()),
            ));
        }
        if let Some(bad) = values.iter().find(|v| !v.is_finite()) {
            return Err(CoreError::invalid("values", "finite", bad));
        }
        for (k, &q) in free.iter().enumerate() {
            if q >= needed || free[..k].contains(&q) {
                return Err(CoreError::invalid(
                    "free",
                    format!("distinct parameter indices below {needed}"),
                    format!("{free:?}"),
                ));
            }
        }
        Ok(BetaSpeedProblem {
            time,
            observed,
            usable,
            operator,
            values,
            free,
            shape,
            use_end,
            rows: Vec::new(),
            last: None,
            speed: Vec::new(),
            jacobian: Vec::new(),
        })
    }

    /// Number of usable samples (residuals).
    pub fn samples(&self) -> usize {
        self.observed.len()
    }

    /// Number of varied parameters (Jacobian columns).
    pub fn free_count(&self) -> usize {
        self.free.len()
    }

    /// The observed speed at the usable samples.
    pub fn observed(&self) -> &[f64] {
        &self.observed
    }

    /// Evaluate the model at the varied parameters `x` (one value per entry of `free`). Fails
    /// (InvalidArgument naming `a`, `b`, `order` as `a`/`b`, or `duration`) where `x` lies
    /// outside the model's domain; the problem is then left without an evaluation.
    pub fn evaluate(&mut self, x: &[f64]) -> Result<()> {
        if x.len() != self.free.len() {
            return Err(CoreError::invalid(
                "x",
                format!("one value per varied parameter ({})", self.free.len()),
                format!("{} values", x.len()),
            ));
        }
        let bits: Vec<u64> = x.iter().map(|v| v.to_bits()).collect();
        if self.last.as_ref() == Some(&bits) {
            return Ok(());
        }
        self.last = None;
        self.speed.clear();
        self.jacobian.clear();
        for (&q, &v) in self.free.iter().zip(x) {
            self.values[q] = v;
        }
        let v = &self.values;
        let duration = if self.use_end { v[1] - v[0] } else { v[1] };
        let (a, b) = self.shape.exponents(v);
        beta_speed_processed(&self.time, v[0], duration, v[2], a, b, self.operator.as_ref(), &mut self.rows)?;
        let (shape, use_end, free) = (self.shape, self.use_end, &self.free);
        let (speed, jacobian) = (&mut self.speed, &mut self.jacobian);
        let mut push = |row: &[f64]| {
            speed.push(row[0]);
            for &q in free {
                jacobian.push(if q == 0 && use_end {
                    shape.column(row, 0) - shape.column(row, 1)
                } else {
                    shape.column(row, q)
                });
            }
        };
        match &self.usable {
            None => self.rows.chunks_exact(BETA_SPEED_ROW).take(self.time.len()).for_each(&mut push),
            Some(index) => index.iter().for_each(|&i| push(&self.rows[i * BETA_SPEED_ROW..(i + 1) * BETA_SPEED_ROW])),
        }
        self.last = Some(bits);
        Ok(())
    }

    /// The model speed at the usable samples (last evaluation; empty before the first).
    pub fn speed(&self) -> &[f64] {
        &self.speed
    }

    /// Model speed minus observed speed at the usable samples (last evaluation).
    pub fn residual(&self) -> Vec<f64> {
        self.speed.iter().zip(&self.observed).map(|(m, o)| m - o).collect()
    }

    /// The Jacobian of the residual in the varied parameters, row-major (samples x free).
    pub fn jacobian(&self) -> &[f64] {
        &self.jacobian
    }
}

#[cfg(test)]
mod tests {
    use super::super::beta_speed::beta_speed_profile;
    use super::*;

    fn grid(n: usize) -> Vec<f64> {
        (0..n).map(|i| i as f64 / (n - 1) as f64).collect()
    }

    /// The residual's Jacobian equals central differences of the residual, for every model
    /// shape, with and without the end-time parametrisation, a preprocessing operator and
    /// unusable samples.
    #[test]
    fn jacobian_matches_central_differences_of_the_residual() {
        let time = grid(120);
        let sections = vec![[0.02, 0.04, 0.02, 1.0, -1.56, 0.64]];
        let mask: Vec<bool> = (0..time.len()).map(|i| i % 7 != 3).collect();
        for shape in [BetaShape::MinimumJerk, BetaShape::MinimumEffort, BetaShape::BetaProfile] {
            for use_end in [false, true] {
                for filtered in [false, true] {
                    let mut values = vec![0.1234, 0.61, 0.3, 2.4, 3.7];
                    values.truncate(shape.parameter_count());
                    if use_end {
                        values[1] += values[0];
                    }
                    let free: Vec<usize> = (0..values.len()).rev().collect();
                    let operator = filtered.then(|| SpeedOperator::new(true, sections.clone(), 80).unwrap());
                    let usable = filtered.then_some(&mask[..]);
                    let count = if filtered { mask.iter().filter(|&&u| u).count() } else { time.len() };
                    let observed = vec![0.05; count];
                    let mut problem = BetaSpeedProblem::new(
                        time.clone(), observed, usable, operator, values.clone(), free.clone(), shape, use_end,
                    )
                    .unwrap();
                    let x: Vec<f64> = free.iter().map(|&q| values[q]).collect();
                    problem.evaluate(&x).unwrap();
                    let jacobian = problem.jacobian().to_vec();
                    let k = free.len();
                    for c in 0..k {
                        let h = 1e-6;
                        let (mut hi, mut lo) = (x.clone(), x.clone());
                        hi[c] += h;
                        lo[c] -= h;
                        problem.evaluate(&hi).unwrap();
                        let up = problem.residual();
                        problem.evaluate(&lo).unwrap();
                        let down = problem.residual();
                        for i in 0..count {
                            let numeric = (up[i] - down[i]) / (2.0 * h);
                            let analytic = jacobian[i * k + c];
                            assert!(
                                (numeric - analytic).abs() < 1e-5 * (1.0 + analytic.abs()),
                                "{shape:?} use_end={use_end} filtered={filtered} column {c} row {i}: {numeric} vs {analytic}"
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn fixed_parameters_keep_their_values_and_speed_equals_the_kernel() {
        let time = grid(50);
        let mut problem = BetaSpeedProblem::new(
            time.clone(), vec![0.0; 50], None, None, vec![0.1, 0.9, 1.0, 2.0, 3.0], vec![2, 4],
            BetaShape::BetaProfile, true,
        )
        .unwrap();
        problem.evaluate(&[0.7, 3.5]).unwrap();
        let mut value = vec![0.0; 50];
        let mut jacobian = vec![0.0; 250];
        beta_speed_profile(&time, 0.1, 0.8, 0.7, 2.0, 3.5, &mut value, &mut jacobian).unwrap();
        assert_eq!(problem.speed(), &value[..]);
        for i in 0..50 {
            assert_eq!(problem.jacobian()[2 * i], jacobian[5 * i + 2]);
            assert_eq!(problem.jacobian()[2 * i + 1], jacobian[5 * i + 4]);
        }
        assert_eq!(problem.residual(), value);
    }

    #[test]
    fn outside_the_domain_is_an_error_naming_the_parameter() {
        let mut problem = BetaSpeedProblem::new(
            grid(20), vec![0.0; 20], None, None, vec![0.1, 0.9, 1.0, 2.0, 3.0], vec![0, 1, 2, 3, 4],
            BetaShape::BetaProfile, true,
        )
        .unwrap();
        assert_eq!(problem.evaluate(&[0.1, 0.9, 1.0, 0.5, 3.0]).unwrap_err().argument, "a");
        assert!(problem.speed().is_empty());
        assert_eq!(problem.evaluate(&[0.5, 0.4, 1.0, 2.0, 3.0]).unwrap_err().argument, "duration");
        assert_eq!(problem.evaluate(&[0.1, 0.9]).unwrap_err().argument, "x");
        problem.evaluate(&[0.1, 0.9, 1.0, 2.0, 3.0]).unwrap();
        assert_eq!(problem.speed().len(), 20);
    }

    #[test]
    fn rejects_inconsistent_construction() {
        let make = |observed: usize, usable: Option<&[bool]>, values: Vec<f64>, free: Vec<usize>| {
            BetaSpeedProblem::new(grid(10), vec![0.0; observed], usable, None, values, free, BetaShape::MinimumEffort, false)
        };
        assert_eq!(make(9, None, vec![0.0, 1.0, 1.0, 3.0], vec![0]).unwrap_err().argument, "observed");
        assert_eq!(make(10, Some(&[true; 9]), vec![0.0, 1.0, 1.0, 3.0], vec![0]).unwrap_err().argument, "usable");
        assert_eq!(make(10, None, vec![0.0, 1.0, 1.0], vec![0]).unwrap_err().argument, "values");
        assert_eq!(make(10, None, vec![0.0, 1.0, 1.0, f64::NAN], vec![0]).unwrap_err().argument, "values");
        assert_eq!(make(10, None, vec![0.0, 1.0, 1.0, 3.0], vec![4]).unwrap_err().argument, "free");
        assert_eq!(make(10, None, vec![0.0, 1.0, 1.0, 3.0], vec![1, 1]).unwrap_err().argument, "free");
        assert!(make(10, None, vec![0.0, 1.0, 1.0, 3.0], vec![3, 0]).is_ok());
        assert_eq!(BetaShape::from_model("beta").unwrap_err().argument, "model");
    }
}

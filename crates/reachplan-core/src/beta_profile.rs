//! The asymmetric Beta profile I_s(a, b) (paper eq. 17) for real a, b >= 1.
//!
//! For integer a and b it is the Bernstein polynomial of degree a + b - 1 with a zeros
//! followed by b ones (exact, see [`integer_beta_bernstein`]). For real parameters the
//! position uses the regularized incomplete Beta function of `statrs`, and the derivatives
//! are the Leibniz expansion of d^(nu-1)/ds^(nu-1) [s^(a-1) (1-s)^(b-1)] / B(a, b).
//!
//! I_s(a, b) minimises `int_0^1 xdot(s)^2 / (s^(a-1) (1-s)^(b-1)) ds` with x(0) = 0,
//! x(1) = 1 (its Euler-Lagrange equation gives xdot proportional to the weight), with the
//! minimal value 1 / B(a, b). It does not minimise the effort criterion (1) unless a = b is
//! an integer (NOTES.md, "Claims that need care").

use crate::bernstein::{binomial, falling_factorial, Bernstein};
use crate::error::{CoreError, Result};
use crate::profile::NormalizedProfile;
use statrs::function::beta::{beta_reg, ln_beta};

/// I_s(a, b) for integer a, b >= 1 in exact Bernstein form.
pub fn integer_beta_bernstein(a: usize, b: usize) -> Bernstein {
    let mut coefficients = vec![0.0; a + b];
    for c in coefficients.iter_mut().skip(a) {
        *c = 1.0;
    }
    Bernstein::new(coefficients)
}

/// I_s(a, b) for real a, b >= 1.
#[derive(Clone, Debug, PartialEq)]
pub struct BetaProfile {
    a: f64,
    b: f64,
    ln_beta: f64,
}

/// Check a shape parameter of the Beta profile.
pub fn require_shape(argument: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 1.0 {
        Ok(value)
    } else {
        Err(CoreError::invalid(argument, "a finite real number >= 1", value))
    }
}

impl BetaProfile {
    pub fn new(a: f64, b: f64) -> Result<Self> {
        require_shape("a", a)?;
        require_shape("b", b)?;
        Ok(BetaProfile { a, b, ln_beta: ln_beta(a, b) })
    }

    pub fn a(&self) -> f64 {
        self.a
    }

    pub fn b(&self) -> f64 {
        self.b
    }

    /// The Beta function B(a, b).
    pub fn beta(&self) -> f64 {
        self.ln_beta.exp()
    }
}

impl NormalizedProfile for BetaProfile {
    fn evaluate(&self, s: f64, nu: usize) -> f64 {
        if s.is_nan() {
            return f64::NAN;
        }
        let s = s.clamp(0.0, 1.0);
        if nu == 0 {
            return beta_reg(self.a, self.b, s);
        }
        // d^m/ds^m [s^p (1-s)^q] with m = nu - 1, p = a - 1, q = b - 1 (Leibniz rule).
        let m = nu - 1;
        let (p, q) = (self.a - 1.0, self.b - 1.0);
        // At an end where the derivative is singular (nu > a at s = 0, nu > b at s = 1, for a
        // non-integer shape) return the one-sided limit: the sign of the most singular term
        // times infinity (the Leibniz sum would give inf - inf = NaN for some shapes).
        if s == 0.0 && p.fract() != 0.0 && (m as f64) > p {
            return falling_factorial(p, m).signum() * f64::INFINITY;
        }
        if s == 1.0 && q.fract() != 0.0 && (m as f64) > q {
            let sign = if m % 2 == 0 { 1.0 } else { -1.0 };
            return sign * falling_factorial(q, m).signum() * f64::INFINITY;
        }
        let r = 1.0 - s;
        let mut total = 0.0;
        for j in 0..=m {
            let k = m - j;
            let left = falling_factorial(p, j);
            let right = falling_factorial(q, k);
            if left == 0.0 || right == 0.0 {
                continue;
            }
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            total += binomial(m, j) * left * right * sign * s.powf(p - j as f64) * r.powf(q - k as f64);
        }
        total * (-self.ln_beta).exp()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integer_parameters_agree_with_bernstein() {
        let beta = BetaProfile::new(3.0, 5.0).unwrap();
        let bern = integer_beta_bernstein(3, 5);
        for i in 0..=20 {
            let s = i as f64 / 20.0;
            for nu in 0..4 {
                let x = NormalizedProfile::evaluate(&beta, s, nu);
                let y = bern.evaluate(s, nu);
                assert!((x - y).abs() < 1e-11 * (1.0 + y.abs()), "s={s} nu={nu} {x} {y}");
            }
        }
    }

    #[test]
    fn rejects_shapes_below_one() {
        assert!(BetaProfile::new(0.5, 2.0).is_err());
        assert!(BetaProfile::new(2.0, f64::NAN).is_err());
    }
}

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
//! an integer (docs/notation.md).
//!
//! Contract (docs/accuracy.md): shapes in [1, [`MAX_SHAPE`]], derivatives up to
//! [`MAX_DERIVATIVE`] for non-integer shapes (integer shapes are polynomials and take any nu).

use crate::bernstein::Bernstein;
use crate::error::{CoreError, Result};
use crate::numerics::{beta_function, falling_factorial, WideFloat};
use crate::profile::NormalizedProfile;
use statrs::function::beta::beta_reg;

/// The largest Beta shape (and real order) within the accuracy contract: positions and
/// velocities to 1e-12 measured up to here (statrs' continued fraction starts failing near
/// 1000, where it returns NaN).
pub const MAX_SHAPE: f64 = 100.0;

/// The highest derivative of a non-integer-shape profile within the accuracy contract. The
/// Leibniz sum of the nu-th derivative cancels more with every order (at shapes near 100,
/// ~1e-10 of the derivative's size at nu = 8, 1e-9 at nu = 10, every digit lost near
/// nu = 30; docs/accuracy.md); beyond this the trajectory refuses `nu` (IllConditioned).
pub const MAX_DERIVATIVE: usize = 8;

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
    /// B(a, b) and 1 / B(a, b), each rounded once from extended range.
    beta: f64,
    inverse_beta: f64,
}

/// Check a shape parameter of the Beta profile: a real number >= 1 (InvalidArgument
/// otherwise), at most [`MAX_SHAPE`] (IllConditioned above: outside the accuracy contract).
pub fn require_shape(argument: &str, value: f64) -> Result<f64> {
    if !(value.is_finite() && value >= 1.0) {
        return Err(CoreError::invalid(argument, "a finite real number >= 1", value));
    }
    if value > MAX_SHAPE {
        return Err(CoreError::ill_conditioned(argument, format!("at most {MAX_SHAPE:?}"), format!("{value:?}"))
            .with_detail("the accuracy contract of the Beta profile covers shapes 1..100 (docs/accuracy.md)"));
    }
    Ok(value)
}

impl BetaProfile {
    /// The profile I_s(a, b) for shapes `a`, `b` in [1, [`MAX_SHAPE`]] (see
    /// [`require_shape`] for the errors).
    pub fn new(a: f64, b: f64) -> Result<Self> {
        require_shape("a", a)?;
        require_shape("b", b)?;
        let beta = beta_function(a, b);
        let inverse_beta = WideFloat::from_f64(1.0).div(beta).to_f64();
        Ok(BetaProfile { a, b, beta: beta.to_f64(), inverse_beta })
    }

    /// The shape a (the order of contact at s = 0).
    pub fn a(&self) -> f64 {
        self.a
    }

    /// The shape b (the order of contact at s = 1).
    pub fn b(&self) -> f64 {
        self.b
    }

    /// The Beta function B(a, b) (>= 2.2e-61 for shapes up to [`MAX_SHAPE`]).
    pub fn beta(&self) -> f64 {
        self.beta
    }

    /// 1 / B(a, b), the density's normalisation.
    pub fn inverse_beta(&self) -> f64 {
        self.inverse_beta
    }

    /// The largest velocity `max_s dI_s/ds`: the density at its mode (a - 1) / (a + b - 2)
    /// (at s = 0 or 1 when a or b is 1).
    pub fn peak_density(&self) -> f64 {
        let (p, q) = (self.a - 1.0, self.b - 1.0);
        if p + q == 0.0 {
            return 1.0;
        }
        let mode = p / (p + q);
        // 0 ln 0 = 0 at a mode on an end.
        let term = |power: f64, base: f64| if power == 0.0 { 0.0 } else { power * base.ln() };
        (term(p, mode) + term(q, 1.0 - mode)).exp() * self.inverse_beta
    }
}

impl NormalizedProfile for BetaProfile {
    /// The nu-th derivative (NaN beyond [`MAX_DERIVATIVE`], which a trajectory refuses).
    fn evaluate(&self, s: f64, nu: usize) -> f64 {
        if s.is_nan() || nu > MAX_DERIVATIVE {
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
        let mut binomial = 1.0; // C(m, j), exact for m <= MAX_DERIVATIVE
        for j in 0..=m {
            if j > 0 {
                binomial = binomial * (m - j + 1) as f64 / j as f64;
            }
            let k = m - j;
            let left = falling_factorial(p, j);
            let right = falling_factorial(q, k);
            if left == 0.0 || right == 0.0 {
                continue;
            }
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            total += binomial * left * right * sign * s.powf(p - j as f64) * r.powf(q - k as f64);
        }
        total * self.inverse_beta
    }

    fn derivative_bound(&self, nu: usize) -> Option<f64> {
        match nu {
            0 => Some(1.0),
            1 => Some(self.peak_density()),
            // Unbounded at an end for nu > a or nu > b; no bound is computed.
            _ => None,
        }
    }

    fn max_derivative(&self) -> Option<usize> {
        Some(MAX_DERIVATIVE)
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
    fn rejects_shapes_outside_the_contract() {
        assert!(BetaProfile::new(0.5, 2.0).is_err());
        assert!(BetaProfile::new(2.0, f64::NAN).is_err());
        let error = BetaProfile::new(2.0, 100.5).unwrap_err();
        assert_eq!((error.kind, error.argument.as_str()), (crate::ErrorKind::IllConditioned, "b"));
        assert!(BetaProfile::new(100.0, 1.0).is_ok());
    }

    #[test]
    fn peak_density_is_the_density_at_the_mode() {
        // a = b = 2: 6 s (1 - s) peaks at 1.5; a = 1, b = 3: 3 (1 - s)^2 peaks at 3 (s = 0);
        // a = 3, b = 2: 12 s^2 (1 - s) peaks at s = 2/3 with 16/9 (exact rationals).
        for (a, b, peak) in [(2.0, 2.0, 1.5), (1.0, 3.0, 3.0), (3.0, 2.0, 16.0 / 9.0), (1.0, 1.0, 1.0)] {
            let p = BetaProfile::new(a, b).unwrap().peak_density();
            assert!((p - peak).abs() <= 1e-14 * peak, "{a} {b} {p}");
        }
    }
}

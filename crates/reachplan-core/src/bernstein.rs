//! Polynomials on [0, 1] in the Bernstein basis of degree N.
//!
//! This is the numerically safe representation of the minimum-effort solutions (NOTES.md,
//! "Numerics that stay accurate"): the rest-to-rest optimum of order n has the coefficients
//! `n` zeros followed by `n` ones, and the map from boundary derivatives (Hermite data) to
//! coefficients is triangular and exact. No monomial coefficients, no Hilbert inverse.
//!
//! Evaluation uses the scaled Horner scheme
//! `p(s) = sum_j b_j C(N, j) s^j (1 - s)^(N - j)`, computed as
//! `acc <- acc (1 - s) + b_j C(N, j) s^j`: O(N) per sample, with the same rounding bound as
//! de Casteljau, `|error| <= ~2N eps * sum_j |b_j| B_j(s)`.

use twofloat::TwoFloat;

/// Binomial coefficient C(n, k) as a float: exact integer arithmetic while it fits in u128
/// (correctly rounded to f64), a floating-point product beyond.
pub fn binomial(n: usize, k: usize) -> f64 {
    if k > n {
        return 0.0;
    }
    let k = k.min(n - k);
    let mut exact: Option<u128> = Some(1);
    for i in 0..k {
        // C(n, i+1) = C(n, i) * (n - i) / (i + 1), exact at every step.
        exact = exact.and_then(|v| v.checked_mul((n - i) as u128)).map(|v| v / (i as u128 + 1));
    }
    match exact {
        Some(v) => v as f64,
        None => (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64),
    }
}

/// Falling factorial n (n - 1) ... (n - k + 1) as a float.
pub fn falling_factorial(n: f64, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i as f64))
}

/// A polynomial of degree N on [0, 1] in the Bernstein basis, with all its derivatives
/// precomputed in the scaled form used by the evaluation kernel.
#[derive(Clone, Debug, PartialEq)]
pub struct Bernstein {
    coefficients: Vec<f64>,
    /// The coefficients in double-double (exact for data given in float64 up to ~1e-32).
    exact: Vec<TwoFloat>,
    /// `scaled[nu][j] = C(N - nu, j) * b^(nu)_j`, the coefficients of the nu-th derivative
    /// (degree N - nu) multiplied by the binomials, for nu = 0..=N.
    scaled: Vec<Vec<f64>>,
}

impl Bernstein {
    /// A polynomial from its Bernstein coefficients b_0..b_N (at least one).
    pub fn new(coefficients: Vec<f64>) -> Self {
        assert!(!coefficients.is_empty(), "a Bernstein polynomial needs a coefficient");
        match Bernstein::integer_table(&coefficients) {
            Some(scaled) => {
                let exact = coefficients.iter().map(|b| TwoFloat::from(*b)).collect();
                Bernstein { coefficients, exact, scaled }
            }
            None => Bernstein::from_exact(coefficients.into_iter().map(TwoFloat::from).collect()),
        }
    }

    /// The derivative table in plain float64 when that is exact: integer coefficients whose
    /// differences, factors and binomial products all stay integers below 2^53 (e.g. the
    /// rest-to-rest profiles of moderate order). `None` otherwise.
    fn integer_table(coefficients: &[f64]) -> Option<Vec<Vec<f64>>> {
        const LIMIT: f64 = 9007199254740992.0; // 2^53
        let exact = |v: f64| v.fract() == 0.0 && v.abs() < LIMIT;
        if !coefficients.iter().all(|v| exact(*v)) {
            return None;
        }
        let degree = coefficients.len() - 1;
        let mut scaled = Vec::with_capacity(degree + 1);
        let mut current = coefficients.to_vec();
        for nu in 0..=degree {
            let m = degree - nu;
            let mut row = Vec::with_capacity(m + 1);
            let mut binomial = 1.0f64;
            for (j, b) in current.iter().enumerate() {
                if j > 0 {
                    binomial = binomial * (m - j + 1) as f64 / j as f64;
                }
                let value = b * binomial;
                if !(exact(binomial * (m - j) as f64) && exact(value)) {
                    return None;
                }
                row.push(value);
            }
            scaled.push(row);
            if m > 0 {
                current = current.windows(2).map(|w| m as f64 * (w[1] - w[0])).collect();
                if !current.iter().all(|v| exact(*v)) {
                    return None;
                }
            }
        }
        Some(scaled)
    }

    /// A polynomial from double-double coefficients. The derivative table is differenced in
    /// double-double and rounded once per entry, so the nu-th derivative's coefficients are
    /// correctly rounded up to an error of ~1e-32 times the cancellation of the differences
    /// (instead of 1e-16 times it in float64; see docs/accuracy.md).
    fn from_exact(exact: Vec<TwoFloat>) -> Self {
        assert!(!exact.is_empty(), "a Bernstein polynomial needs a coefficient");
        let degree = exact.len() - 1;
        let mut scaled = Vec::with_capacity(degree + 1);
        let mut current = exact.clone();
        for nu in 0..=degree {
            let m = degree - nu;
            let binomials = binomial_row_dd(m);
            scaled.push(current.iter().zip(&binomials).map(|(b, c)| f64::from(*b * *c)).collect());
            if m > 0 {
                current = difference(&current);
            }
        }
        let coefficients = exact.iter().map(|b| f64::from(*b)).collect();
        Bernstein { coefficients, exact, scaled }
    }

    /// The unique polynomial of degree `initial.len() + final_.len() - 1` whose derivatives
    /// 0..initial.len()-1 at s = 0 are `initial` and 0..final_.len()-1 at s = 1 are `final_`
    /// (derivatives with respect to s). Exact triangular map (NOTES.md), evaluated in
    /// double-double: `b_j = sum_{i<=j} C(j,i) (N-i)!/N! x^(i)(0)`,
    /// `b_(N-j) = sum_{i<=j} C(j,i) (-1)^i (N-i)!/N! x^(i)(1)`.
    pub fn from_endpoint_derivatives(initial: &[f64], final_: &[f64]) -> Self {
        assert!(!initial.is_empty() && !final_.is_empty());
        let degree = initial.len() + final_.len() - 1;
        let zero = TwoFloat::from(0.0);
        let mut coefficients = vec![zero; degree + 1];
        // (N-i)!/N! by successive divisions by float64 integers (exact to ~1e-32).
        let mut inverse_falling = Vec::with_capacity(degree + 1);
        let mut current = TwoFloat::from(1.0);
        for i in 0..=degree {
            inverse_falling.push(current);
            if i < degree {
                current /= (degree - i) as f64;
            }
        }
        for j in 0..initial.len() {
            coefficients[j] = (0..=j).fold(zero, |acc, i| {
                acc + binomial_dd(j, i) * inverse_falling[i] * initial[i]
            });
        }
        for j in 0..final_.len() {
            coefficients[degree - j] = (0..=j).fold(zero, |acc, i| {
                let term = binomial_dd(j, i) * inverse_falling[i] * final_[i];
                if i % 2 == 0 { acc + term } else { acc - term }
            });
        }
        Bernstein::from_exact(coefficients)
    }

    /// Degree N.
    pub fn degree(&self) -> usize {
        self.coefficients.len() - 1
    }

    /// Bernstein coefficients b_0..b_N.
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients
    }

    /// Bernstein coefficients of the nu-th derivative (degree N - nu; `[0.0]` beyond N).
    pub fn derivative_coefficients(&self, nu: usize) -> Vec<f64> {
        match self.scaled.get(nu) {
            Some(scaled) => {
                let m = scaled.len() - 1;
                scaled.iter().enumerate().map(|(j, c)| c / binomial(m, j)).collect()
            }
            None => vec![0.0],
        }
    }

    /// The scaled coefficients of the nu-th derivative, or `None` when it is identically zero.
    pub fn scaled_derivative(&self, nu: usize) -> Option<&[f64]> {
        self.scaled.get(nu).map(|v| v.as_slice())
    }

    /// The nu-th derivative at s (any real s; the polynomial is extended outside [0, 1]).
    pub fn evaluate(&self, s: f64, nu: usize) -> f64 {
        match self.scaled.get(nu) {
            Some(c) => scaled_horner(c, s),
            None => 0.0 * s,
        }
    }

    /// `int_0^1 p^(nu)(s)^2 ds` from the coefficients (no quadrature), in double-double:
    /// `int B_i^m B_j^m = C(m,i) C(m,j) / ((2m+1) C(2m, i+j))`. The Gram sum cancels
    /// (alternating derivative coefficients), which double-double absorbs for the documented
    /// orders (docs/accuracy.md).
    pub fn integral_of_squared_derivative(&self, nu: usize) -> f64 {
        if nu > self.degree() {
            return 0.0;
        }
        let mut d = self.exact.clone();
        for _ in 0..nu {
            d = difference(&d);
        }
        let m = d.len() - 1;
        // sum_k (sum_{i+j=k} C(m,i) d_i C(m,j) d_j) / C(2m, k), then / (2m + 1).
        let weighted: Vec<TwoFloat> =
            d.iter().zip(binomial_row_dd(m)).map(|(v, c)| *v * c).collect();
        let wide = binomial_row_dd(2 * m);
        let mut total = TwoFloat::from(0.0);
        for k in 0..=2 * m {
            let lo = k.saturating_sub(m);
            let hi = k.min(m);
            let mut inner = TwoFloat::from(0.0);
            for i in lo..=hi {
                inner += weighted[i] * weighted[k - i];
            }
            total += divide(inner, wide[k]);
        }
        f64::from(total / (2 * m + 1) as f64)
    }
}

/// a / b in double-double. (twofloat's own TwoFloat / TwoFloat, Joldes et al. Algorithm 18,
/// computes 1 - b.hi * th without a fused multiply-add and is only float64-accurate, so it
/// is not used: one quotient by b.hi, then one correction step.)
fn divide(a: TwoFloat, b: TwoFloat) -> TwoFloat {
    let first = a / b.hi();
    let remainder = a - first * b;
    first + remainder / b.hi()
}

/// The Bernstein coefficients of the derivative: `m (b_(j+1) - b_j)`, degree m - 1.
fn difference(b: &[TwoFloat]) -> Vec<TwoFloat> {
    let m = (b.len() - 1) as f64;
    b.windows(2).map(|w| (w[1] - w[0]) * m).collect()
}

/// The row C(m, 0..=m) in double-double: exact integer recurrence while it fits in i128,
/// a double-double recurrence beyond (relative error ~1e-32 per step).
fn binomial_row_dd(m: usize) -> Vec<TwoFloat> {
    let mut row = Vec::with_capacity(m + 1);
    let mut exact: Option<i128> = Some(1);
    let mut value = TwoFloat::from(1.0);
    row.push(value);
    for j in 0..m {
        exact = exact.and_then(|v| v.checked_mul((m - j) as i128)).map(|v| v / (j as i128 + 1));
        value = match exact {
            Some(v) => TwoFloat::from(v),
            None => value * (m - j) as f64 / (j + 1) as f64,
        };
        row.push(value);
    }
    row
}

/// C(n, k) in double-double: exact while it fits in i128 (C(n, k) < 2^106 is then exactly
/// representable), a double-double product beyond.
fn binomial_dd(n: usize, k: usize) -> TwoFloat {
    if k > n {
        return TwoFloat::from(0.0);
    }
    let k = k.min(n - k);
    let mut exact: Option<i128> = Some(1);
    for i in 0..k {
        exact = exact.and_then(|v| v.checked_mul((n - i) as i128)).map(|v| v / (i as i128 + 1));
    }
    match exact {
        Some(v) => TwoFloat::from(v),
        None => (0..k).fold(TwoFloat::from(1.0), |acc, i| acc * (n - i) as f64 / (i + 1) as f64),
    }
}

/// `sum_j c_j s^j (1 - s)^(M - j)` for scaled coefficients c (M = c.len() - 1).
#[inline(always)]
pub fn scaled_horner(c: &[f64], s: f64) -> f64 {
    if c.len() == 1 {
        // A constant: still NaN for a NaN s.
        return c[0] + 0.0 * s;
    }
    let r = 1.0 - s;
    let mut acc = c[0];
    let mut power = 1.0;
    for &cj in &c[1..] {
        power *= s;
        acc = acc * r + cj * power;
    }
    acc
}

const LANES: usize = 8;

#[inline(always)]
fn scaled_horner_slice_generic(c: &[f64], s: &[f64], out: &mut [f64]) {
    let mut s_chunks = s.chunks_exact(LANES);
    let mut out_chunks = out.chunks_exact_mut(LANES);
    for (sc, oc) in (&mut s_chunks).zip(&mut out_chunks) {
        let mut r = [0.0; LANES];
        let mut acc = [c[0]; LANES];
        let mut power = [1.0; LANES];
        for l in 0..LANES {
            r[l] = 1.0 - sc[l];
        }
        for &cj in &c[1..] {
            for l in 0..LANES {
                power[l] *= sc[l];
                acc[l] = acc[l] * r[l] + cj * power[l];
            }
        }
        oc.copy_from_slice(&acc);
    }
    for (x, o) in s_chunks.remainder().iter().zip(out_chunks.into_remainder()) {
        *o = scaled_horner(c, *x);
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn scaled_horner_slice_avx2(c: &[f64], s: &[f64], out: &mut [f64]) {
    scaled_horner_slice_generic(c, s, out)
}

/// Evaluate the scaled Horner sum at every s into out (same length), using AVX2/FMA when
/// the processor has them.
pub fn scaled_horner_slice(c: &[f64], s: &[f64], out: &mut [f64]) {
    debug_assert_eq!(s.len(), out.len());
    if c.len() == 1 {
        // A constant (the top derivative): still NaN for a NaN s.
        for (x, o) in s.iter().zip(out.iter_mut()) {
            *o = c[0] + 0.0 * x;
        }
        return;
    }
    #[cfg(target_arch = "x86_64")]
    {
        if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
            // SAFETY: the features were detected at run time.
            unsafe { scaled_horner_slice_avx2(c, s, out) };
            return;
        }
    }
    scaled_horner_slice_generic(c, s, out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binomials_are_exact_integers() {
        assert_eq!(binomial(5, 2), 10.0);
        assert_eq!(binomial(59, 29), 59132290782430712.0_f64);
        assert_eq!(binomial(3, 5), 0.0);
    }

    #[test]
    fn hermite_data_round_trip() {
        let initial = [0.3, -1.2, 4.0];
        let final_ = [1.5, 0.7, -2.0, 9.0];
        let p = Bernstein::from_endpoint_derivatives(&initial, &final_);
        for (i, v) in initial.iter().enumerate() {
            assert!((p.evaluate(0.0, i) - v).abs() < 1e-12);
        }
        for (i, v) in final_.iter().enumerate() {
            assert!((p.evaluate(1.0, i) - v).abs() < 1e-12);
        }
    }

    #[test]
    fn slice_kernel_matches_scalar_kernel() {
        let p = Bernstein::new(vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
        let s: Vec<f64> = (0..37).map(|i| i as f64 / 36.0).collect();
        let mut out = vec![0.0; s.len()];
        scaled_horner_slice(p.scaled_derivative(0).unwrap(), &s, &mut out);
        for (x, o) in s.iter().zip(&out) {
            let exact = x * x * x * (10.0 - 15.0 * x + 6.0 * x * x);
            assert!((o - exact).abs() < 1e-15);
        }
    }
}

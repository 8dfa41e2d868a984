//! One of each: double-double arithmetic, binomial coefficients, factorials and
//! extended-range products. Every other module of the core takes these from here.
//!
//! - **Double-double** is [`twofloat::TwoFloat`] (~106 bits: `hi + lo`, `|lo| <= ulp(hi)/2`).
//!   Its sums, products and quotients by a float64 are accurate to ~1e-32 relative; its
//!   quotient of two double-doubles is not (it forms `1 - b.hi / b.hi` without a fused
//!   multiply-add and is only float64-accurate), so divide with [`dd_divide`].
//!   Converting to float64 (`f64::from`) returns `hi`, the value rounded to nearest.
//! - **Binomials** C(n, k): exact in 128-bit integers while they fit, double-double beyond
//!   ([`binomial_dd`], [`binomial_row`]); [`binomial`] is the same value rounded to float64.
//! - **Factorials** k! and 1/k! in double-double ([`factorial_dd`]), rounded once to float64
//!   ([`inverse_factorials`]).
//! - **Gamma and Beta functions** of real arguments >= 1 in extended range
//!   ([`gamma_wide`], [`beta_function`]): statrs' `gamma` on [1, 2) times the exact product of
//!   the recurrence, so that B(100, 100) ~ 2.2e-61 keeps ~5e-15 relative accuracy (the statrs
//!   `ln_beta` loses ~|ln B| ulps in its exponential).
//! - **Extended range**: [`WideFloat`], a float64 mantissa with its own binary exponent,
//!   for products such as the effort cost `L^2 (2n-1)!(2n-2)!/((n-1)!)^2 T^(1-2n)` or the
//!   derivative scale `L / T^nu`, whose factors overflow or underflow float64 although the
//!   product may not (docs/accuracy.md, "Numerical contract").

pub(crate) mod banded;
pub(crate) mod block_tridiagonal;

/// A reproducible pseudo-random sequence in [-1, 1) for tests (a 64-bit LCG; fixed seed).
#[cfg(test)]
pub(crate) fn test_sequence(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

use std::borrow::Cow;
use std::sync::OnceLock;
pub use twofloat::TwoFloat;

/// `x` as a double-double (exact).
#[inline]
pub fn dd(x: f64) -> TwoFloat {
    TwoFloat::from(x)
}

/// `a / b` in double-double, accurate to ~1e-32: one float64 quotient by `b.hi`, then one
/// correction step with the exact remainder (instead of twofloat's own `TwoFloat / TwoFloat`,
/// which is only float64-accurate).
#[inline]
pub fn dd_divide(a: TwoFloat, b: TwoFloat) -> TwoFloat {
    let first = a / b.hi();
    let remainder = a - first * b;
    first + remainder / b.hi()
}

/// `x^p` in double-double by `p` successive products (exact order of rounding, p small).
pub fn dd_powi(x: TwoFloat, p: usize) -> TwoFloat {
    (0..p).fold(dd(1.0), |acc, _| acc * x)
}

/// C(n, k) in double-double: from the exact integer while it fits in i128 (exact below
/// 2^106, rounded once to ~1e-32 above), a double-double product of the ratios
/// `(n - i) / (i + 1)` beyond (relative error ~1e-32 per step). 0 for k > n.
pub fn binomial_dd(n: usize, k: usize) -> TwoFloat {
    if k > n {
        return dd(0.0);
    }
    let k = k.min(n - k);
    let mut exact: Option<i128> = Some(1);
    for i in 0..k {
        // C(n, i+1) = C(n, i) * (n - i) / (i + 1), an integer at every step.
        exact = exact.and_then(|v| v.checked_mul((n - i) as i128)).map(|v| v / (i as i128 + 1));
    }
    match exact {
        Some(v) => TwoFloat::from(v),
        None => (0..k).fold(dd(1.0), |acc, i| acc * (n - i) as f64 / (i + 1) as f64),
    }
}

/// Whether `x` is finite, by one comparison of its magnitude (NaN compares false): the
/// standard `is_finite` compiles to an integer classification of the bits here, several times
/// the instructions, which counts in the loops that check every value they produce.
#[inline(always)]
pub fn finite(x: f64) -> bool {
    x.abs() <= f64::MAX
}

/// `to.copy_from_slice(from)` (slices of the same length) without a call to `memcpy` for one
/// to three values, the axes of most movements: the call costs more than such a copy, and one
/// is made per point or knot.
#[inline(always)]
pub fn copy_short(to: &mut [f64], from: &[f64]) {
    match (to, from) {
        ([a], [x]) => *a = *x,
        ([a, b], [x, y]) => (*a, *b) = (*x, *y),
        ([a, b, c], [x, y, z]) => (*a, *b, *c) = (*x, *y, *z),
        (to, from) => to.copy_from_slice(from),
    }
}

/// `x.powi(i)` with the same bits, without the call to the runtime's power routine for the
/// exponents 0 to 3 (its repeated squaring gives 1, x, x x and x (x x) there).
#[inline(always)]
pub fn powi(x: f64, i: i32) -> f64 {
    match i {
        0 => 1.0,
        1 => x,
        2 => x * x,
        3 => x * (x * x),
        _ => x.powi(i),
    }
}

/// C(n, k) rounded to float64 (correctly rounded while the exact value fits in i128); 0 for
/// k > n.
pub fn binomial(n: usize, k: usize) -> f64 {
    f64::from(binomial_dd(n, k))
}

/// The row C(m, 0..=m) in double-double, computed by the recurrence of [`binomial_dd`].
fn compute_binomial_row(m: usize) -> Vec<TwoFloat> {
    let mut row = Vec::with_capacity(m + 1);
    let mut exact: Option<i128> = Some(1);
    let mut value = dd(1.0);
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

/// Rows up to this `m` of [`binomial_row`] are computed once and shared.
const CACHED_BINOMIAL_ROWS: usize = 400;

/// The row C(m, 0..=m) in double-double: from a table built once for m <= 400 (every
/// degree and Gram row the models use), computed for larger m.
pub fn binomial_row(m: usize) -> Cow<'static, [TwoFloat]> {
    static ROWS: OnceLock<Vec<Vec<TwoFloat>>> = OnceLock::new();
    if m > CACHED_BINOMIAL_ROWS {
        return Cow::Owned(compute_binomial_row(m));
    }
    let rows = ROWS.get_or_init(|| (0..=CACHED_BINOMIAL_ROWS).map(compute_binomial_row).collect());
    Cow::Borrowed(rows[m].as_slice())
}

/// k! in double-double (exact up to 32!, relative error ~1e-32 beyond; overflows to
/// infinity above 170!).
pub fn factorial_dd(k: usize) -> TwoFloat {
    (2..=k).fold(dd(1.0), |acc, i| acc * i as f64)
}

/// 1/k! rounded once to float64 from double-double.
pub fn inverse_factorial(k: usize) -> f64 {
    f64::from(dd_divide(dd(1.0), factorial_dd(k)))
}

/// `[1/0!, 1/1!, ..., 1/n!]`, each rounded once to float64 from double-double.
pub fn inverse_factorials(n: usize) -> Vec<f64> {
    (0..=n).map(inverse_factorial).collect()
}

/// The falling factorial x (x - 1) ... (x - k + 1) in float64 (1 for k = 0).
pub fn falling_factorial(x: f64, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (x - i as f64))
}

/// Gamma(x) for x >= 1 (finite): Gamma(f) (statrs, f in [1, 2)) times the product
/// f (f + 1) ... (x - 1) in double-double, in extended range (no overflow up to any x).
pub fn gamma_wide(x: f64) -> WideFloat {
    let steps = (x.floor() - 1.0).max(0.0) as usize;
    let f = x - steps as f64; // exact: steps is an integer below x
    WideFloat::from_f64(statrs::function::gamma::gamma(f)).mul(wide_product((0..steps).map(|k| dd(f) + k as f64)))
}

/// The product of double-double factors, accumulated in double-double (renormalised by
/// exact powers of two, so it never overflows) and rounded once.
pub fn wide_product(factors: impl Iterator<Item = TwoFloat>) -> WideFloat {
    let mut mantissa = dd(1.0);
    let mut exponent = 0i64;
    for factor in factors {
        mantissa = mantissa * factor;
        let hi = mantissa.hi();
        if hi == 0.0 || !hi.is_finite() {
            return WideFloat::from_f64(hi);
        }
        let (_, e) = split_exponent(hi);
        mantissa = mantissa * scale_by_power_of_two(1.0, -e);
        exponent += e;
    }
    WideFloat::normalized(mantissa.hi(), exponent)
}

/// The Beta function B(a, b) = Gamma(a) Gamma(b) / Gamma(a + b) for a, b >= 1, in extended
/// range: three statrs Gamma values on [1, 2) (~2e-15 each), the rest exact products; so
/// ~5e-15 relative at any shape (the statrs `ln_beta` loses ~|ln B| ulps: 2e-13 at 100).
pub fn beta_function(a: f64, b: f64) -> WideFloat {
    // a + b in double-double: exact, so Gamma(a + b) is of the true sum.
    let sum = dd(a) + b;
    let whole = f64::from(sum);
    // Gamma(a + b) = Gamma(a + b - k) prod: with the low part of the sum folded in by one
    // first-order correction (|lo| <= ulp / 2, Gamma'/Gamma = digamma).
    let correction = 1.0 + sum.lo() * statrs::function::gamma::digamma(whole);
    gamma_wide(a).mul(gamma_wide(b)).div(gamma_wide(whole).mul(WideFloat::from_f64(correction)))
}

/// `x * 2^exponent`, rounded once (only the last of the scaling steps can be inexact: the
/// earlier ones keep the value normal).
pub fn scale_by_power_of_two(x: f64, exponent: i64) -> f64 {
    let power = |e: i64| f64::from_bits(((e + 1023) as u64) << 52);
    let mut x = x;
    let mut e = exponent.clamp(-4000, 4000);
    while e > 1000 {
        x *= power(1000);
        e -= 1000;
    }
    while e < -1000 {
        x *= power(-1000);
        e += 1000;
    }
    if e < -1022 {
        // 2^e is subnormal itself: two steps, the first exact for x in [1, 2).
        x *= power(-1022);
        e += 1022;
    }
    x * power(e)
}

/// `x = m 2^e` with `|m|` in [1, 2) for a finite non-zero x (subnormals included).
#[inline]
fn split_exponent(x: f64) -> (f64, i64) {
    const EXPONENT_MASK: u64 = 0x7ff << 52;
    let bits = x.to_bits();
    let biased = ((bits & EXPONENT_MASK) >> 52) as i64;
    if biased == 0 {
        // Subnormal: normalise first (exact).
        let (m, e) = split_exponent(x * 18446744073709551616.0); // 2^64
        return (m, e - 64);
    }
    (f64::from_bits((bits & !EXPONENT_MASK) | (1023u64 << 52)), biased - 1023)
}

/// A number `mantissa * 2^exponent` with a float64 mantissa and an unbounded binary
/// exponent: float64 arithmetic (each operation rounded once, to half an ulp) whose products
/// and powers cannot overflow or underflow on the way; rounded to float64 once at the end.
/// The mantissa is 0, not finite, or of magnitude in [2^-500, 2^500]: it is rescaled by a
/// power of two (exactly) only when a result leaves that range, so that in-range arithmetic
/// costs what float64 costs and gives the same bits. `powi(p)` by binary powering is good to
/// ~|p| ulps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WideFloat {
    mantissa: f64,
    exponent: i64,
}

impl WideFloat {
    /// Not a number (e.g. the cost of a trajectory whose model minimises nothing).
    pub const NAN: WideFloat = WideFloat { mantissa: f64::NAN, exponent: 0 };

    const ONE: WideFloat = WideFloat { mantissa: 1.0, exponent: 0 };

    /// `mantissa * 2^exponent`, the mantissa rescaled into [2^-500, 2^500] when it is not.
    #[inline]
    fn normalized(mantissa: f64, exponent: i64) -> WideFloat {
        const LOW: f64 = 3.054936363499605e-151; // 2^-500
        const HIGH: f64 = 3.273390607896142e150; // 2^500
        let magnitude = mantissa.abs();
        if (LOW..=HIGH).contains(&magnitude) {
            return WideFloat { mantissa, exponent };
        }
        if mantissa == 0.0 || !mantissa.is_finite() {
            return WideFloat { mantissa, exponent: 0 };
        }
        let (m, e) = split_exponent(mantissa);
        WideFloat { mantissa: m, exponent: exponent + e }
    }

    /// The same number with `|mantissa|` in [1, 2) (for alignment in sums).
    fn fully_normalized(self) -> WideFloat {
        if self.mantissa == 0.0 || !self.mantissa.is_finite() {
            return self;
        }
        let (m, e) = split_exponent(self.mantissa);
        WideFloat { mantissa: m, exponent: self.exponent + e }
    }

    /// A float64 value (exact).
    #[inline]
    pub fn from_f64(x: f64) -> WideFloat {
        WideFloat::normalized(x, 0)
    }

    /// A double-double value rounded to a float64 mantissa (`hi`, the nearest).
    pub fn from_dd(x: TwoFloat) -> WideFloat {
        WideFloat::from_f64(x.hi())
    }

    /// The product (one rounding).
    #[inline]
    pub fn mul(self, other: WideFloat) -> WideFloat {
        WideFloat::normalized(self.mantissa * other.mantissa, self.exponent + other.exponent)
    }

    /// The quotient (one rounding).
    #[inline]
    pub fn div(self, other: WideFloat) -> WideFloat {
        WideFloat::normalized(self.mantissa / other.mantissa, self.exponent - other.exponent)
    }

    /// The sum (one rounding; a term below 2^-1100 of the other is dropped).
    pub fn add(self, other: WideFloat) -> WideFloat {
        let (x, y) = (self.fully_normalized(), other.fully_normalized());
        let (a, b) = if x.exponent >= y.exponent { (x, y) } else { (y, x) };
        if b.mantissa == 0.0 {
            return a;
        }
        if a.mantissa == 0.0 {
            return b;
        }
        let aligned = scale_by_power_of_two(b.mantissa, (b.exponent - a.exponent).max(-1100));
        WideFloat::normalized(a.mantissa + aligned, a.exponent)
    }

    /// `self^p` for any integer p, by binary powering (~|p| ulps; a reciprocal at the end
    /// for p < 0).
    #[inline]
    pub fn powi(self, p: i64) -> WideFloat {
        let mut result = WideFloat::ONE;
        let mut base = self;
        let mut remaining = p.unsigned_abs();
        while remaining > 0 {
            if remaining & 1 == 1 {
                result = result.mul(base);
            }
            remaining >>= 1;
            if remaining > 0 {
                base = base.mul(base);
            }
        }
        if p < 0 {
            WideFloat::ONE.div(result)
        } else {
            result
        }
    }

    /// The product of the integers `from..to` (1 for an empty range), in double-double and
    /// rounded once.
    pub fn product_of_integers(from: usize, to: usize) -> WideFloat {
        wide_product((from..to).map(|k| dd(k as f64)))
    }

    /// Rounded to float64: infinity above `f64::MAX`, gradual underflow below
    /// `f64::MIN_POSITIVE`.
    #[inline]
    pub fn to_f64(self) -> f64 {
        if self.exponent == 0 || self.mantissa == 0.0 || !self.mantissa.is_finite() {
            return self.mantissa;
        }
        if (-1022..=1023).contains(&self.exponent) {
            // 2^exponent is a normal float64: one product, rounded once.
            return self.mantissa * f64::from_bits(((self.exponent + 1023) as u64) << 52);
        }
        let full = self.fully_normalized();
        scale_by_power_of_two(full.mantissa, full.exponent)
    }

    /// Rounded to float64 when the result is a normal float64 (or zero, or NaN as given),
    /// None when it overflows or is non-zero below `f64::MIN_POSITIVE` (where float64 keeps
    /// fewer than 53 bits).
    #[inline]
    pub fn to_normal_f64(self) -> Option<f64> {
        if self.mantissa == 0.0 || self.mantissa.is_nan() {
            return Some(self.mantissa);
        }
        let value = self.to_f64();
        (value.is_finite() && value.abs() >= f64::MIN_POSITIVE).then_some(value)
    }

    /// The decimal logarithm (approximate, for messages), -inf for 0.
    pub fn log10(self) -> f64 {
        self.mantissa.abs().log10() + self.exponent as f64 * std::f64::consts::LOG10_2
    }

    /// Whether the value is NaN.
    pub fn is_nan(self) -> bool {
        self.mantissa.is_nan()
    }
}

impl From<f64> for WideFloat {
    fn from(x: f64) -> Self {
        WideFloat::from_f64(x)
    }
}

/// `|x|` rendered for a message: the float64 value when it is finite and non-zero, else
/// `~1e<exponent>`.
pub fn describe_magnitude(x: WideFloat) -> String {
    let value = x.to_f64();
    if value.is_finite() && value != 0.0 {
        format!("{value:e}")
    } else {
        format!("~1e{:.0}", x.log10())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binomials_are_exact_integers() {
        assert_eq!(binomial(5, 2), 10.0);
        // C(59, 29) = 59132290782430712 (exact integer arithmetic, Python math.comb).
        assert_eq!(binomial(59, 29), 59132290782430712.0_f64);
        assert_eq!(binomial(3, 5), 0.0);
        // math.comb(200, 100) = 90548514656103281165404177077484163874504589675413336841320
        // (exceeds i128): float64 9.054851465610328e58.
        assert_eq!(binomial(200, 100), 9.054851465610328e58);
        let row = binomial_row(200);
        assert_eq!(f64::from(row[100]), 9.054851465610328e58);
        assert_eq!(row.len(), 201);
        assert_eq!(binomial_row(500).len(), 501);
    }

    #[test]
    fn double_double_division_is_accurate() {
        // 1/3 in double-double: hi = 0.3333333333333333 (float64), residual below 1e-32.
        let third = dd_divide(dd(1.0), dd(3.0));
        let residual = third * 3.0 - 1.0;
        assert!(residual.hi().abs() < 1e-31, "{residual:?}");
        // 1/7! = 1/5040 rounded to float64 (fractions.Fraction(1, 5040) -> float).
        assert_eq!(inverse_factorial(7), 1.0 / 5040.0);
        assert_eq!(inverse_factorials(3), vec![1.0, 1.0, 0.5, 1.0 / 6.0]);
    }

    #[test]
    fn beta_function_keeps_float64_accuracy_far_below_one() {
        // mpmath.beta at 40 digits, rounded to float64.
        for (a, b, expected) in [
            (3.5, 3.5, 0.015339807878856412),
            (100.0, 100.0, 2.2087606931995024e-61),
            (57.25, 99.5, 8.648074702823552e-46),
            (1.0, 100.0, 0.01),
            (2.5, 7.25, 0.007406949344527435),
            (1.5, 1.0000000000000002, 0.6666666666666665),
        ] {
            let got = beta_function(a, b).to_f64();
            // statrs' Lanczos gamma on [1, 2) is good to ~2e-15; the products are exact.
            assert!((got - expected).abs() <= 1e-14 * expected, "{a} {b}: {got} vs {expected}");
        }
        // Gamma(200) = 199!, log10 = 372.595858644376 (mpmath), beyond float64.
        assert!((gamma_wide(200.0).log10() - 372.595858644376).abs() < 1e-9);
    }

    #[test]
    fn wide_floats_leave_the_float64_range_and_come_back() {
        // 1e-3^-199 = 1e597, times 1e-500 = 1e97 (exact decimal arithmetic).
        let big = WideFloat::from_f64(1e-3).powi(-199);
        assert!(big.to_f64().is_infinite());
        assert!(big.to_normal_f64().is_none());
        let back = big.mul(WideFloat::from_f64(1e-300)).mul(WideFloat::from_f64(1e-200)).to_f64();
        assert!((back / 1e97 - 1.0).abs() < 1e-14, "{back}");
        assert_eq!(WideFloat::from_f64(2.0).powi(-1074).to_f64(), 5e-324);
        assert!(WideFloat::from_f64(2.0).powi(-1074).to_normal_f64().is_none());
        assert_eq!(WideFloat::from_f64(0.0).to_normal_f64(), Some(0.0));
        assert_eq!(WideFloat::product_of_integers(1, 21).to_f64(), 2432902008176640000.0);
        assert!((WideFloat::from_f64(10.0).powi(400).log10() - 400.0).abs() < 1e-9);
        assert_eq!(scale_by_power_of_two(1.5, -1074), 5e-324 * 2.0);
        let sum = WideFloat::from_f64(1e300).powi(2).add(WideFloat::from_f64(3e299).mul(WideFloat::from_f64(1e300)));
        assert!((sum.log10() - 600.1139433523068).abs() < 1e-9, "{}", sum.log10());
        // 199 squarings and products: within 199 ulps of 0.001^-199 = 1e597 (exact decimal).
        let power = WideFloat::from_f64(1e-3).powi(-199).mul(WideFloat::from_f64(1e-300)).mul(WideFloat::from_f64(1e-290));
        assert!((power.to_f64() / 1e7 - 1.0).abs() < 199.0 * f64::EPSILON, "{:?}", power);
        assert_eq!(WideFloat::from_f64(0.25).add(WideFloat::from_f64(0.5)).to_f64(), 0.75);
    }
}

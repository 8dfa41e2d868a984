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
    /// `scaled[offset(nu) + j] = C(N - nu, j) * b^(nu)_j`, the coefficients of the nu-th
    /// derivative (degree N - nu) multiplied by the binomials, for nu = 0..=N, row after row
    /// in one allocation (row nu starts at [`row_offset`]`(N, nu)`).
    scaled: Vec<f64>,
}

/// Start of row `nu` (N - nu + 1 entries) in the flat derivative table of degree `degree`.
#[inline]
fn row_offset(degree: usize, nu: usize) -> usize {
    nu * (degree + 1) - nu * nu.saturating_sub(1) / 2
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
    fn integer_table(coefficients: &[f64]) -> Option<Vec<f64>> {
        const LIMIT: f64 = 9007199254740992.0; // 2^53
        let exact = |v: f64| v.fract() == 0.0 && v.abs() < LIMIT;
        if !coefficients.iter().all(|v| exact(*v)) {
            return None;
        }
        let degree = coefficients.len() - 1;
        let mut scaled = Vec::with_capacity(row_offset(degree, degree + 1));
        let mut current = coefficients.to_vec();
        for nu in 0..=degree {
            let m = degree - nu;
            let row = &mut scaled;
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
        let mut scaled = Vec::with_capacity(row_offset(degree, degree + 1));
        let mut current = exact.clone();
        for nu in 0..=degree {
            let m = degree - nu;
            let mut row = |binomials: &[TwoFloat]| {
                scaled.extend(current[..=m].iter().zip(binomials).map(|(b, c)| f64::from(*b * *c)))
            };
            match cached_binomial_row_dd(m) {
                Some(binomials) => row(binomials),
                None => row(&binomial_row_dd(m)),
            }
            if m > 0 {
                // In place: the same differences as `difference`, without a new vector.
                let factor = m as f64;
                for j in 0..m {
                    current[j] = (current[j + 1] - current[j]) * factor;
                }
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
        match self.scaled_derivative(nu) {
            Some(scaled) => {
                let m = scaled.len() - 1;
                scaled.iter().enumerate().map(|(j, c)| c / binomial(m, j)).collect()
            }
            None => vec![0.0],
        }
    }

    /// The scaled coefficients of the nu-th derivative, or `None` when it is identically zero.
    pub fn scaled_derivative(&self, nu: usize) -> Option<&[f64]> {
        let degree = self.degree();
        (nu <= degree).then(|| &self.scaled[row_offset(degree, nu)..row_offset(degree, nu + 1)])
    }

    /// The nu-th derivative at s (any real s; the polynomial is extended outside [0, 1]).
    pub fn evaluate(&self, s: f64, nu: usize) -> f64 {
        match self.scaled_derivative(nu) {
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

/// Rows up to this `m` of [`binomial_row_dd`] are computed once and shared.
const CACHED_BINOMIAL_ROWS: usize = 128;

/// The row C(m, 0..=m) of [`binomial_row_dd`] from a table built once (None beyond
/// [`CACHED_BINOMIAL_ROWS`]): the per-polynomial work is then only the differences.
fn cached_binomial_row_dd(m: usize) -> Option<&'static [TwoFloat]> {
    static ROWS: std::sync::OnceLock<Vec<Vec<TwoFloat>>> = std::sync::OnceLock::new();
    if m > CACHED_BINOMIAL_ROWS {
        return None;
    }
    let rows = ROWS.get_or_init(|| (0..=CACHED_BINOMIAL_ROWS).map(binomial_row_dd).collect());
    Some(rows[m].as_slice())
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

/// The affine map of the fused evaluation kernel: `out = offset + scale * p(s)` with
/// `s = clamp((t - start) * inverse_duration, 0, 1)`; with `zero_outside`, a time outside
/// `[start, end]` gives 0 (the derivatives of a trajectory holding its boundary state).
/// NaN times give NaN.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeMap {
    pub start: f64,
    pub end: f64,
    /// 1 / duration, rounded up (see [`end_exact_inverse`]) so that the end time maps to
    /// s = 1 exactly.
    pub inverse_duration: f64,
    pub scale: f64,
    pub offset: f64,
    pub zero_outside: bool,
    /// Write the output with non-temporal (streaming) stores: for outputs much larger than
    /// the caches, which then are not read for ownership nor evicted into (AVX2 path only).
    pub stream: bool,
}

/// `1 / (end - start)`, raised by the few ulps needed for `(end - start) * inverse >= 1`:
/// with the plain reciprocal of the duration the end time can map to s = 1 - eps (or
/// further from 1 when |start| >> duration) and miss the final boundary state. Every other
/// s moves by at most that rounding of the time itself.
pub fn end_exact_inverse(start: f64, end: f64, duration: f64) -> f64 {
    // The interval as the floats represent it: end - start differs from duration by the
    // rounding of start + duration when |start| >> duration.
    let span = end - start;
    let mut inverse = 1.0 / if span > 0.0 { span } else { duration };
    for _ in 0..4 {
        if !((end - start) * inverse < 1.0) {
            break;
        }
        inverse = inverse.next_up();
    }
    inverse
}

impl TimeMap {
    /// The identity map on normalised time s (no clamping effect inside [0, 1]).
    pub const NORMALIZED: TimeMap = TimeMap {
        start: 0.0,
        end: 1.0,
        inverse_duration: 1.0,
        scale: 1.0,
        offset: 0.0,
        zero_outside: false,
        stream: false,
    };
}

/// Index of the first nonzero coefficient, or 0 when all are zero (then the full sum runs,
/// so that NaN times still give NaN).
#[inline(always)]
fn first_nonzero(c: &[f64]) -> usize {
    c.iter().position(|x| *x != 0.0).unwrap_or(0)
}

/// `a * b + c`, fused (one rounding) when the kernel is compiled for FMA.
#[inline(always)]
fn multiply_add<const FMA: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FMA {
        a.mul_add(b, c)
    } else {
        a * b + c
    }
}

/// One block of LANES samples: the scaled Horner sum of the normalised times, mapped.
/// Written branch-free (compare and select) so that it vectorises.
///
/// `first` is the index of the first nonzero coefficient (0 if all are zero): the terms
/// before it are exactly zero, so starting there (with `power = s^first`) gives the same
/// result bit for bit with fewer operations (rest-to-rest profiles start with n zeros).
#[inline(always)]
fn lanes<const FMA: bool>(
    c: &[f64],
    first: usize,
    t: &[f64; LANES],
    map: &TimeMap,
    out: &mut [f64; LANES],
) {
    let (start, end, inverse) = (map.start, map.end, map.inverse_duration);
    let (scale, offset) = (map.scale, map.offset);
    let mut s = [0.0; LANES];
    let mut r = [0.0; LANES];
    let mut acc = [0.0; LANES];
    let mut power = [1.0; LANES];
    for l in 0..LANES {
        // Clamp to [0, 1]; NaN fails both comparisons and stays NaN. (A time at or after the
        // end maps to s = 1 exactly: see TimeMap::inverse_duration.)
        let x = (t[l] - start) * inverse;
        let x = if x < 0.0 { 0.0 } else { x };
        s[l] = if x > 1.0 { 1.0 } else { x };
        r[l] = 1.0 - s[l];
        // Exactly 1 for every s in [0, 1], NaN for a NaN time: a constant (the top
        // derivative) must still give NaN at a NaN time.
        power[l] = 1.0 + 0.0 * s[l];
    }
    for _ in 0..first {
        for l in 0..LANES {
            power[l] *= s[l];
        }
    }
    for l in 0..LANES {
        acc[l] = c[first] * power[l];
    }
    for &cj in &c[first + 1..] {
        for l in 0..LANES {
            power[l] *= s[l];
            acc[l] = multiply_add::<FMA>(acc[l], r[l], cj * power[l]);
        }
    }
    if map.zero_outside {
        for l in 0..LANES {
            let value = multiply_add::<FMA>(scale, acc[l], offset);
            let outside = (t[l] < start) | (t[l] > end);
            out[l] = if outside { 0.0 } else { value };
        }
    } else {
        for l in 0..LANES {
            out[l] = multiply_add::<FMA>(scale, acc[l], offset);
        }
    }
}

#[inline(always)]
fn affine_slice_generic<const FMA: bool>(c: &[f64], t: &[f64], map: &TimeMap, out: &mut [f64]) {
    let first = first_nonzero(c);
    let mut t_chunks = t.chunks_exact(LANES);
    let mut out_chunks = out.chunks_exact_mut(LANES);
    for (tc, oc) in (&mut t_chunks).zip(&mut out_chunks) {
        let tc: &[f64; LANES] = tc.try_into().expect("chunks_exact gives LANES elements");
        let oc: &mut [f64; LANES] = oc.try_into().expect("chunks_exact gives LANES elements");
        lanes::<FMA>(c, first, tc, map, oc);
    }
    // The remainder runs through the same lane arithmetic (padded), so every sample of every
    // call, including a single one, is computed identically.
    let rest = t_chunks.remainder();
    if !rest.is_empty() {
        let mut padded = [map.start; LANES];
        padded[..rest.len()].copy_from_slice(rest);
        let mut values = [0.0; LANES];
        lanes::<FMA>(c, first, &padded, map, &mut values);
        out_chunks.into_remainder().copy_from_slice(&values[..rest.len()]);
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn affine_slice_avx2(c: &[f64], t: &[f64], map: &TimeMap, out: &mut [f64]) {
    affine_slice_generic::<true>(c, t, map, out)
}

/// The AVX2 kernel with streaming stores of the aligned middle part.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn affine_slice_avx2_stream(c: &[f64], t: &[f64], map: &TimeMap, out: &mut [f64]) {
    use std::arch::x86_64::{_mm256_loadu_pd, _mm256_stream_pd, _mm_sfence};
    // Streaming stores need 32-byte aligned addresses: the head up to that runs normally.
    let misaligned = (out.as_ptr() as usize / 8) % 4;
    let head = ((4 - misaligned) % 4).min(out.len());
    affine_slice_generic::<true>(c, &t[..head], map, &mut out[..head]);
    let (t, out) = (&t[head..], &mut out[head..]);
    let full = t.len() / LANES * LANES;
    let first = first_nonzero(c);
    let mut values = [0.0; LANES];
    for i in (0..full).step_by(LANES) {
        let block: &[f64; LANES] = t[i..i + LANES].try_into().expect("LANES elements");
        lanes::<true>(c, first, block, map, &mut values);
        // SAFETY: i + LANES <= out.len() and out[i] is 32-byte aligned (head skipped above;
        // LANES is a multiple of 4).
        unsafe {
            let target = out.as_mut_ptr().add(i);
            _mm256_stream_pd(target, _mm256_loadu_pd(values.as_ptr()));
            _mm256_stream_pd(target.add(4), _mm256_loadu_pd(values.as_ptr().add(4)));
        }
    }
    _mm_sfence();
    affine_slice_generic::<true>(c, &t[full..], map, &mut out[full..]);
}

#[cfg(target_arch = "x86_64")]
fn has_avx2_fma() -> bool {
    std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
}

/// The fused evaluation kernel: `out[i] = map(p(s_i))` for the scaled coefficients `c` of a
/// polynomial (see [`TimeMap`]), in one pass, with AVX2/FMA when the processor has them
/// (detected at run time; the portable path gives the same values up to the FMA rounding).
pub fn scaled_horner_affine_slice(c: &[f64], t: &[f64], map: &TimeMap, out: &mut [f64]) {
    debug_assert_eq!(t.len(), out.len());
    #[cfg(target_arch = "x86_64")]
    {
        if has_avx2_fma() {
            // SAFETY: the features were detected at run time.
            unsafe {
                if map.stream {
                    affine_slice_avx2_stream(c, t, map, out)
                } else {
                    affine_slice_avx2(c, t, map, out)
                }
            };
            return;
        }
    }
    affine_slice_generic::<false>(c, t, map, out)
}

/// Evaluate the scaled Horner sum at every normalised time s (in [0, 1], or NaN) into out
/// (same length); the kernel of [`scaled_horner_affine_slice`] with the identity map.
pub fn scaled_horner_slice(c: &[f64], s: &[f64], out: &mut [f64]) {
    scaled_horner_affine_slice(c, s, &TimeMap::NORMALIZED, out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The derivative table as first written (a new vector per difference and per binomial
    /// row, rows in separate vectors): the flat, cached implementation must equal it bit for
    /// bit, within and beyond the cached binomial rows.
    #[test]
    fn flat_derivative_table_equals_the_row_by_row_recipe() {
        for degree in [0usize, 1, 5, 11, 23, 130] {
            let coefficients: Vec<f64> =
                (0..=degree).map(|j| ((j as f64 + 0.37) * 1.618).sin() * 3.0 + 0.1 * j as f64).collect();
            let p = Bernstein::new(coefficients.clone());
            let mut current: Vec<TwoFloat> = coefficients.iter().map(|b| TwoFloat::from(*b)).collect();
            for nu in 0..=degree {
                let m = degree - nu;
                let row: Vec<f64> =
                    current.iter().zip(binomial_row_dd(m)).map(|(b, c)| f64::from(*b * c)).collect();
                let got = p.scaled_derivative(nu).unwrap();
                assert_eq!(got.len(), m + 1);
                for (a, b) in got.iter().zip(&row) {
                    assert_eq!(a.to_bits(), b.to_bits(), "degree {degree}, nu {nu}");
                }
                if m > 0 {
                    current = difference(&current);
                }
            }
            assert!(p.scaled_derivative(degree + 1).is_none());
            assert_eq!(p.evaluate(0.3, degree + 1), 0.0);
        }
        // The exact integer table (rest-to-rest profiles) keeps its rows too.
        let p = Bernstein::new(vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
        assert_eq!(p.scaled_derivative(0).unwrap(), &[0.0, 0.0, 0.0, 10.0, 5.0, 1.0]);
        assert_eq!(p.scaled_derivative(5).unwrap().len(), 1);
    }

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
            // The monomial formula itself loses ~10 ulp near s = 1 (10 - 15 s + 6 s^2
            // cancels), so the bound is that of the reference, not of the kernel (which is
            // within 1 ulp of the exact rational value at s = 35/36).
            let monomial = x * x * x * (10.0 - 15.0 * x + 6.0 * x * x);
            assert!((o - monomial).abs() < 2e-15, "s={x}: {o} vs {monomial}");
        }
        // s = 35/36 rounded to float: exact rational value of the quintic 0.9997944966786059...
        let mut one = [0.0];
        scaled_horner_slice(p.scaled_derivative(0).unwrap(), &[35.0 / 36.0], &mut one);
        assert!((one[0] - 0.9997944966786059).abs() <= 2.3e-16, "{}", one[0]);
    }
}

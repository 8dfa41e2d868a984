//! Polynomials on [0, 1] in the Bernstein basis of degree N.
//!
//! This is the numerically safe representation of the minimum-effort solutions
//! (docs/notation.md): the rest-to-rest optimum of order n has the coefficients
//! `n` zeros followed by `n` ones, and the map from boundary derivatives (Hermite data) to
//! coefficients is triangular and exact. No monomial coefficients, no Hilbert inverse.
//!
//! Evaluation uses the scaled Horner scheme
//! `p(s) = sum_j b_j C(N, j) s^j (1 - s)^(N - j)`, computed as
//! `acc <- acc (1 - s) + b_j C(N, j) s^j`: O(N) per sample, with the same rounding bound as
//! de Casteljau, `|error| <= ~2N eps * sum_j |b_j| B_j(s)`.

use crate::numerics::{binomial_dd, binomial_row, dd, dd_divide, TwoFloat};
use crate::profile::NormalizedProfile;
use crate::trajectory::TimeMap;

/// The binomial coefficient and falling factorial of [`crate::numerics`] (one definition,
/// also reachable here).
pub use crate::numerics::{binomial, falling_factorial};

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
    /// `bounds[nu] = max_j |b^(nu)_j|`, which bounds `|p^(nu)|` on [0, 1] (the convex hull
    /// property); +inf where a coefficient is not finite.
    bounds: Vec<f64>,
}

/// Start of row `nu` (N - nu + 1 entries) in the flat derivative table of degree `degree`.
#[inline]
fn row_offset(degree: usize, nu: usize) -> usize {
    nu * (degree + 1) - nu * nu.saturating_sub(1) / 2
}

/// The largest magnitude of a row of coefficients, +inf if one is not finite.
#[inline(always)]
fn largest_magnitude(row: impl Iterator<Item = f64>) -> f64 {
    // Branch-free: one comparison per value (`f64::max`'s NaN rule is not needed: a value that
    // is not finite gives +inf whatever the others are).
    let (mut largest, mut finite) = (0.0f64, true);
    for v in row {
        let magnitude = v.abs();
        finite &= magnitude <= f64::MAX;
        largest = if magnitude > largest { magnitude } else { largest };
    }
    if finite {
        largest
    } else {
        f64::INFINITY
    }
}

impl Bernstein {
    /// A polynomial from its Bernstein coefficients b_0..b_N (none: the zero polynomial).
    pub fn new(coefficients: Vec<f64>) -> Self {
        let coefficients = if coefficients.is_empty() { vec![0.0] } else { coefficients };
        match Bernstein::integer_table(&coefficients) {
            Some((scaled, bounds)) => {
                let exact = coefficients.iter().map(|b| dd(*b)).collect();
                Bernstein { coefficients, exact, scaled, bounds }
            }
            None => Bernstein::from_exact(coefficients.into_iter().map(dd).collect()),
        }
    }

    /// The derivative table in plain float64 when that is exact: integer coefficients whose
    /// differences, factors and binomial products all stay integers below 2^53 (e.g. the
    /// rest-to-rest profiles of moderate order). `None` otherwise.
    fn integer_table(coefficients: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
        const LIMIT: f64 = 9007199254740992.0; // 2^53
        let exact = |v: f64| v.fract() == 0.0 && v.abs() < LIMIT;
        if !coefficients.iter().all(|v| exact(*v)) {
            return None;
        }
        Bernstein::float_table(coefficients, exact)
    }

    /// The derivative table (scaled rows `b^(nu)_j C(N-nu, j)` and each row's largest
    /// magnitude) differenced in float64; `None` as soon as a value fails `keep` (a binomial
    /// factor, a scaled entry or a difference).
    fn float_table(coefficients: &[f64], keep: impl Fn(f64) -> bool) -> Option<(Vec<f64>, Vec<f64>)> {
        let degree = coefficients.len() - 1;
        let mut scaled = Vec::with_capacity(row_offset(degree, degree + 1));
        let mut bounds = Vec::with_capacity(degree + 1);
        let mut current = coefficients.to_vec();
        difference_table(&mut current, keep, |v| scaled.push(v), |b| bounds.push(b)).then_some((scaled, bounds))
    }

    /// A polynomial from double-double coefficients. The derivative table is differenced in
    /// double-double and rounded once per entry, so the nu-th derivative's coefficients are
    /// correctly rounded up to an error of ~1e-32 times the cancellation of the differences
    /// (instead of 1e-16 times it in float64; see docs/accuracy.md).
    fn from_exact(exact: Vec<TwoFloat>) -> Self {
        let degree = exact.len() - 1;
        let mut scaled = Vec::with_capacity(row_offset(degree, degree + 1));
        let mut bounds = Vec::with_capacity(degree + 1);
        let mut current = exact.clone();
        for nu in 0..=degree {
            let m = degree - nu;
            let binomials = binomial_row(m);
            scaled.extend(current[..=m].iter().zip(binomials.iter()).map(|(b, c)| f64::from(*b * *c)));
            bounds.push(largest_magnitude(current[..=m].iter().map(|b| f64::from(*b))));
            if m > 0 {
                // In place: the same differences as `difference`, without a new vector.
                let factor = m as f64;
                for j in 0..m {
                    current[j] = (current[j + 1] - current[j]) * factor;
                }
            }
        }
        let coefficients = exact.iter().map(|b| f64::from(*b)).collect();
        Bernstein { coefficients, exact, scaled, bounds }
    }

    /// A polynomial from float64 coefficients with its derivative table differenced in
    /// float64 (no double-double): the nu-th derivative's coefficients carry an error of about
    /// `2^nu eps N!/(N-nu)! max |b_j|`, which the via-point profiles' contract allows
    /// (docs/accuracy.md); the other models keep [`Bernstein::new`].
    pub fn from_float(coefficients: Vec<f64>) -> Self {
        let coefficients = if coefficients.is_empty() { vec![0.0] } else { coefficients };
        let (scaled, bounds) = Bernstein::float_table(&coefficients, |_| true).expect("every value is kept");
        let exact = coefficients.iter().map(|b| dd(*b)).collect();
        Bernstein { coefficients, exact, scaled, bounds }
    }

    /// `int_0^1 p^(nu)(s)^2 ds` in float64 from the derivative table (the Gram sum of
    /// [`Bernstein::integral_of_squared_derivative`] without double-double).
    pub fn integral_of_squared_derivative_float(&self, nu: usize) -> f64 {
        match self.scaled_derivative(nu) {
            Some(c) => integral_of_square_scaled(c),
            None => 0.0,
        }
    }

    /// The unique polynomial of degree `initial.len() + final_.len() - 1` whose derivatives
    /// 0..initial.len()-1 at s = 0 are `initial` and 0..final_.len()-1 at s = 1 are `final_`
    /// (derivatives with respect to s; an empty side counts as one zero value). Exact
    /// triangular map (docs/notation.md), evaluated in double-double:
    /// `b_j = sum_{i<=j} C(j,i) (N-i)!/N! x^(i)(0)`,
    /// `b_(N-j) = sum_{i<=j} C(j,i) (-1)^i (N-i)!/N! x^(i)(1)`.
    pub fn from_endpoint_derivatives(initial: &[f64], final_: &[f64]) -> Self {
        let initial = if initial.is_empty() { &[0.0][..] } else { initial };
        let final_ = if final_.is_empty() { &[0.0][..] } else { final_ };
        let degree = initial.len() + final_.len() - 1;
        let zero = dd(0.0);
        let mut coefficients = vec![zero; degree + 1];
        // (N-i)!/N! by successive divisions by float64 integers (exact to ~1e-32).
        let mut inverse_falling = Vec::with_capacity(degree + 1);
        let mut current = dd(1.0);
        for i in 0..=degree {
            inverse_falling.push(current);
            if i < degree {
                current /= (degree - i) as f64;
            }
        }
        for j in 0..initial.len() {
            coefficients[j] = (0..=j).fold(zero, |acc, i| acc + binomial_dd(j, i) * inverse_falling[i] * initial[i]);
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
                let binomials = binomial_row(m);
                scaled.iter().zip(binomials.iter()).map(|(c, b)| c / f64::from(*b)).collect()
            }
            None => vec![0.0],
        }
    }

    /// The scaled coefficients of the nu-th derivative, or `None` beyond the degree.
    pub fn scaled_derivative(&self, nu: usize) -> Option<&[f64]> {
        let degree = self.degree();
        (nu <= degree).then(|| &self.scaled[row_offset(degree, nu)..row_offset(degree, nu + 1)])
    }

    /// `max_j |b^(nu)_j|`, a bound of `|p^(nu)|` on [0, 1] (0 beyond the degree, +inf when
    /// the derivative's coefficients overflow float64).
    pub fn derivative_bound(&self, nu: usize) -> f64 {
        self.bounds.get(nu).copied().unwrap_or(0.0)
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
        let weighted: Vec<TwoFloat> = d.iter().zip(binomial_row(m).iter()).map(|(v, c)| *v * *c).collect();
        let wide = binomial_row(2 * m);
        let mut total = dd(0.0);
        for k in 0..=2 * m {
            let lo = k.saturating_sub(m);
            let hi = k.min(m);
            let mut inner = dd(0.0);
            for i in lo..=hi {
                inner += weighted[i] * weighted[k - i];
            }
            total += dd_divide(inner, wide[k]);
        }
        f64::from(total / (2 * m + 1) as f64)
    }
}

impl NormalizedProfile for Bernstein {
    fn evaluate(&self, s: f64, nu: usize) -> f64 {
        Bernstein::evaluate(self, s, nu)
    }

    fn derivative_bound(&self, nu: usize) -> Option<f64> {
        Some(Bernstein::derivative_bound(self, nu))
    }

    /// One time (a sample of a control loop) through the scalar sum, without the lane
    /// kernel's set-up; more through the lane kernel. Both give the same bits (the lanes skip
    /// leading zero coefficients, whose terms are exact zeros in the scalar sum).
    fn evaluate_mapped(&self, t: &[f64], nu: usize, map: &TimeMap, out: &mut [f64]) {
        match self.scaled_derivative(nu) {
            Some(c) if t.len() == 1 && !out.is_empty() => out[0] = map.output(t[0], scaled_horner(c, map.normalize(t[0]))),
            Some(c) => scaled_horner_affine_slice(c, t, map, out),
            None => {
                for (x, o) in t.iter().zip(out.iter_mut()) {
                    *o = map.constant(*x);
                }
            }
        }
    }
}

/// The float64 derivative table of the coefficients in `current` (overwritten by the
/// differences): `scaled(C(N - nu, j) b^(nu)_j)` for nu = 0..=N and j = 0..=N - nu in that
/// order, and `bound(max_j |b^(nu)_j|)` once per row (+inf where one is not finite). Returns
/// false as soon as a value fails `keep` (a binomial factor, a scaled entry or a difference).
/// The one arithmetic of [`Bernstein::from_float`] and the via-point profiles.
#[inline]
pub(crate) fn difference_table(
    current: &mut [f64],
    keep: impl Fn(f64) -> bool,
    mut scaled: impl FnMut(f64),
    mut bound: impl FnMut(f64),
) -> bool {
    let degree = current.len() - 1;
    for nu in 0..=degree {
        let m = degree - nu;
        if !scale_row(&current[..=m], &keep, &mut scaled) {
            return false;
        }
        bound(largest_magnitude(current[..=m].iter().copied()));
        difference_step(&mut current[..=m]);
        if !current[..m].iter().all(|v| keep(*v)) {
            return false;
        }
    }
    true
}

/// The scaled row `C(m, j) b_j` of coefficients b_0..b_m, into `scaled`, with the binomials
/// built by the exact float64 recurrence; false as soon as a value fails `keep`.
#[inline(always)]
pub(crate) fn scale_row(row: &[f64], keep: &impl Fn(f64) -> bool, scaled: &mut impl FnMut(f64)) -> bool {
    let m = row.len() - 1;
    let mut binomial = 1.0f64;
    for (j, b) in row.iter().enumerate() {
        if j > 0 {
            binomial = binomial * (m - j + 1) as f64 / j as f64;
        }
        let value = b * binomial;
        if !(keep(binomial * (m - j) as f64) && keep(value)) {
            return false;
        }
        scaled(value);
    }
    true
}

/// The binomials `C(width - 1, j)`, j < width, by the recurrence of [`scale_row`] (the same
/// bits), for rows of at most 32 coefficients (the via-point degrees).
#[inline]
pub(crate) fn row_binomials(width: usize) -> [f64; 32] {
    debug_assert!(width <= 32);
    let mut binomials = [0.0; 32];
    let mut next = 0;
    scale_row(&[1.0; 32][..width], &|_| true, &mut |v| {
        binomials[next] = v;
        next += 1;
    });
    binomials
}

/// One differencing step in place: `b_j <- m (b_(j+1) - b_j)` for j < m (the first m entries
/// then hold the derivative's coefficients, degree m - 1).
#[inline(always)]
pub(crate) fn difference_step(row: &mut [f64]) {
    let m = row.len() - 1;
    let factor = m as f64;
    for j in 0..m {
        row[j] = (row[j + 1] - row[j]) * factor;
    }
}

/// The largest magnitude of a row of coefficients, +inf if one is not finite.
#[inline(always)]
pub(crate) fn row_bound(row: &[f64]) -> f64 {
    largest_magnitude(row.iter().copied())
}

/// `int_0^1 p(s)^2 ds` in float64 for the scaled coefficients `c_j = C(m, j) b_j` of a
/// polynomial of degree m = c.len() - 1 (the Gram sum; empty: 0).
#[inline]
pub(crate) fn integral_of_square_scaled(c: &[f64]) -> f64 {
    if c.is_empty() {
        return 0.0;
    }
    let m = c.len() - 1;
    let mut wide = vec![0.0; 2 * m + 1];
    fill_wide_binomials(m, &mut wide);
    integral_of_square_with(c, &wide)
}

/// `wide[k] = C(2m, k)`, k = 0..=2m, by the exact float64 recurrence.
#[inline]
fn fill_wide_binomials(m: usize, wide: &mut [f64]) {
    let mut value = 1.0f64;
    for (k, w) in wide.iter_mut().enumerate().take(2 * m + 1) {
        if k > 0 {
            value = value * (2 * m - k + 1) as f64 / k as f64;
        }
        *w = value;
    }
}

/// The binomials `C(2m, k)` of [`integral_of_square_with`] for m at most 15 (the via-point
/// orders), without an allocation.
#[inline]
pub(crate) fn wide_binomials(m: usize) -> [f64; 31] {
    debug_assert!(m <= 15);
    let mut wide = [0.0; 31];
    fill_wide_binomials(m, &mut wide);
    wide
}

/// [`integral_of_square_scaled`] of a non-empty row of m + 1 coefficients with the binomials
/// `wide[k] = C(2m, k)` given (computed once for many rows).
#[inline]
pub(crate) fn integral_of_square_with(c: &[f64], wide: &[f64]) -> f64 {
    let m = c.len() - 1;
    let mut total = 0.0;
    for (k, w) in wide.iter().enumerate().take(2 * m + 1) {
        total += square_coefficient(c, k) / w;
    }
    total / (2 * m + 1) as f64
}

/// `(2m + 1) int_0^1 p(u)^2 du` for a non-empty row of m + 1 scaled coefficients with the
/// inverse binomials `inverse_wide[k] = 1 / C(2m, k)` given: the sum of
/// [`integral_of_square_with`] with products for its quotients and without its last division
/// (a caller summing many rows divides once).
#[inline(always)]
pub(crate) fn gram_sum(c: &[f64], inverse_wide: &[f64]) -> f64 {
    let m = c.len() - 1;
    let mut total = 0.0;
    for (k, w) in inverse_wide.iter().enumerate().take(2 * m + 1) {
        total += square_coefficient(c, k) * w;
    }
    total
}

/// `sum_(i+j=k) c_i c_j` over a row of m + 1 coefficients (k <= 2m).
#[inline(always)]
fn square_coefficient(c: &[f64], k: usize) -> f64 {
    let m = c.len() - 1;
    let mut inner = 0.0;
    for i in k.saturating_sub(m)..=k.min(m) {
        inner += c[i] * c[k - i];
    }
    inner
}

/// The Bernstein coefficients of the derivative: `m (b_(j+1) - b_j)`, degree m - 1.
fn difference(b: &[TwoFloat]) -> Vec<TwoFloat> {
    let m = (b.len() - 1) as f64;
    b.windows(2).map(|w| (w[1] - w[0]) * m).collect()
}

/// `sum_j c_j s^j (1 - s)^(M - j)` for scaled coefficients c (M = c.len() - 1; no
/// coefficient is the zero polynomial).
#[inline(always)]
pub fn scaled_horner(c: &[f64], s: f64) -> f64 {
    let c = or_zero(c);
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

/// The coefficients, or those of the zero polynomial when there are none.
#[inline(always)]
fn or_zero(c: &[f64]) -> &[f64] {
    if c.is_empty() { &[0.0] } else { c }
}

/// Index of the first nonzero coefficient, or 0 when all are zero (then the full sum runs,
/// so that NaN times still give NaN).
#[inline(always)]
fn first_nonzero(c: &[f64]) -> usize {
    c.iter().position(|x| *x != 0.0).unwrap_or(0)
}

/// One block of LANES samples: the scaled Horner sum at the normalised times, mapped by
/// [`TimeMap::output`]. Branch-free (compare and select) so that it vectorises; separate
/// multiplications and additions (no fused multiply-add, docs/accuracy.md), so that
/// [`scaled_horner`] and every processor give the same bits.
///
/// `first` is the index of the first nonzero coefficient (0 if all are zero): the terms
/// before it are exactly zero, so starting there (with `power = s^first`) gives the same
/// result bit for bit with fewer operations (rest-to-rest profiles start with n zeros).
#[inline(always)]
fn lanes(c: &[f64], first: usize, t: &[f64; LANES], map: &TimeMap, out: &mut [f64; LANES]) {
    if map.zero_outside {
        lanes_as::<true>(c, first, t, map, out)
    } else {
        lanes_as::<false>(c, first, t, map, out)
    }
}

#[inline(always)]
fn lanes_as<const ZERO_OUTSIDE: bool>(c: &[f64], first: usize, t: &[f64; LANES], map: &TimeMap, out: &mut [f64; LANES]) {
    let mut s = [0.0; LANES];
    for l in 0..LANES {
        s[l] = map.normalize(t[l]);
    }
    let mut acc = [0.0; LANES];
    horner_lanes(c, first, &s, &mut acc);
    for l in 0..LANES {
        out[l] = map.output_as::<ZERO_OUTSIDE>(t[l], acc[l]);
    }
}

/// The scaled Horner sum at LANES normalised times s (in [0, 1], or NaN) into acc, the
/// arithmetic of [`scaled_horner`] (the same bits).
#[inline(always)]
fn horner_lanes(c: &[f64], first: usize, s: &[f64; LANES], acc: &mut [f64; LANES]) {
    let mut r = [0.0; LANES];
    let mut power = [1.0; LANES];
    for l in 0..LANES {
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
            acc[l] = acc[l] * r[l] + cj * power[l];
        }
    }
}

/// The scaled Horner sum at LANES local times u (in [0, 1], or NaN) into acc with the very
/// steps of [`scaled_horner`] (the full sum from c_0: `acc = c_0`, then `acc * r + c_j u^j`
/// with r = 1 - u; a constant is `c_0 + 0 u`), so the same bits. No leading zeros are
/// skipped: a via-point movement's pieces start with a nonzero coefficient (but the first
/// piece of a start at rest), and the sum without a start index measured faster.
#[inline(always)]
fn horner_lanes_full(c: &[f64], u: &[f64; LANES], acc: &mut [f64; LANES]) {
    if c.len() == 1 {
        for l in 0..LANES {
            acc[l] = c[0] + 0.0 * u[l];
        }
        return;
    }
    let mut r = [0.0; LANES];
    let mut power = *u;
    for l in 0..LANES {
        r[l] = 1.0 - u[l];
        acc[l] = c[0] * r[l] + c[1] * power[l];
    }
    for &cj in &c[2..] {
        for l in 0..LANES {
            power[l] *= u[l];
            acc[l] = acc[l] * r[l] + cj * power[l];
        }
    }
}

/// One block of LANES samples of one piece for `A` axes: `out[l * A + a] =
/// outer[a].output(t_l, local.output(s_l, p_a(local.normalize(s_l))))`, the movement's time
/// map around the piece's local time map (the operations of the point path, so its bits).
/// The local time u is computed once for all axes, then each axis' sum
/// ([`horner_lanes_full`]).
#[inline(always)]
fn piece_lanes<const A: usize, const ZERO_OUTSIDE: bool>(
    c: &[&[f64]; A],
    local: &TimeMap,
    t: &[f64; LANES],
    s: &[f64; LANES],
    outer: &[TimeMap; A],
    out: &mut [f64],
) {
    let mut u = [0.0; LANES];
    for l in 0..LANES {
        u[l] = local.normalize(s[l]);
    }
    let mut acc = [[0.0; LANES]; A];
    for a in 0..A {
        horner_lanes_full(c[a], &u, &mut acc[a]);
    }
    let out = &mut out[..LANES * A];
    for l in 0..LANES {
        for a in 0..A {
            out[l * A + a] = outer[a].output_as::<ZERO_OUTSIDE>(t[l], local.output_as::<false>(s[l], acc[a][l]));
        }
    }
}

/// The fused kernel of one piece of a piecewise profile for `A` axes whose pieces share the
/// breakpoints, over a run of samples inside the piece: for every sample i and axis a,
/// `out[i * A + a] = outer[a].output(t_i, local.output(s_i, p_a(local.normalize(s_i))))`.
///
/// - `c[a]`: the scaled coefficients of axis a's piece (at least one each);
/// - `local`: the piece's time map (local time u = (s - s_k) / w_k and the derivative factor
///   w_k^-nu; not `zero_outside`);
/// - `t`: the times (s), `s`: their normalised times (`outer[a].normalize(t_i)`, one value for
///   every axis), of one length;
/// - `outer[a]`: the movement's time map of axis a; `ZERO_OUTSIDE` must equal every
///   `outer[a].zero_outside`;
/// - `out`: row-major `(t.len(), A)`.
///
/// The local time is computed once per sample for all axes, then one Horner sum per axis
/// (each with its own powers of u: sharing them measured slower, the compiler then mixes the
/// axes into shuffled vectors); each axis' value has the bits of the axis alone and of the
/// point path (the sum takes the steps of [`scaled_horner`]). Compiled for the caller's
/// target features (the callers dispatch to AVX2).
#[inline(always)]
pub(crate) fn piece_run<const A: usize, const ZERO_OUTSIDE: bool>(
    c: &[&[f64]; A],
    local: &TimeMap,
    t: &[f64],
    s: &[f64],
    outer: &[TimeMap; A],
    out: &mut [f64],
) {
    debug_assert!(!local.zero_outside && t.len() == s.len() && out.len() == t.len() * A);
    let mut t_chunks = t.chunks_exact(LANES);
    let mut s_chunks = s.chunks_exact(LANES);
    let mut out_chunks = out.chunks_exact_mut(LANES * A);
    for ((tc, sc), oc) in (&mut t_chunks).zip(&mut s_chunks).zip(&mut out_chunks) {
        let tc: &[f64; LANES] = tc.try_into().expect("chunks_exact gives LANES elements");
        let sc: &[f64; LANES] = sc.try_into().expect("chunks_exact gives LANES elements");
        piece_lanes::<A, ZERO_OUTSIDE>(c, local, tc, sc, outer, oc);
    }
    // The remainder runs through the same lane arithmetic (padded with the piece's start).
    let rest = t_chunks.remainder().len();
    if rest > 0 {
        let mut t_padded = [outer[0].start; LANES];
        let mut s_padded = [local.start; LANES];
        t_padded[..rest].copy_from_slice(t_chunks.remainder());
        s_padded[..rest].copy_from_slice(s_chunks.remainder());
        let mut values = [[0.0; A]; LANES];
        let values = values.as_flattened_mut();
        piece_lanes::<A, ZERO_OUTSIDE>(c, local, &t_padded, &s_padded, outer, values);
        out_chunks.into_remainder().copy_from_slice(&values[..rest * A]);
    }
}

/// [`scaled_horner_piece_slice`] block by block: the normalised times of a block, then
/// [`piece_run`] over them.
#[inline(always)]
fn piece_slice_generic(c: &[f64], t: &[f64], outer: &TimeMap, local: &TimeMap, out: &mut [f64]) {
    let mut s = [0.0; 256];
    for (tb, ob) in t.chunks(s.len()).zip(out.chunks_mut(s.len())) {
        let s = &mut s[..tb.len()];
        for (si, ti) in s.iter_mut().zip(tb) {
            *si = outer.normalize(*ti);
        }
        if outer.zero_outside {
            piece_run::<1, true>(&[c], local, tb, s, &[*outer], ob)
        } else {
            piece_run::<1, false>(&[c], local, tb, s, &[*outer], ob)
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn piece_slice_avx2(c: &[f64], t: &[f64], outer: &TimeMap, local: &TimeMap, out: &mut [f64]) {
    piece_slice_generic(c, t, outer, local, out)
}

/// The fused kernel of one piece of a piecewise profile over times `t` of one movement:
/// `out[i] = outer.output(t_i, local.output(s_i, p(local.normalize(s_i))))` with
/// `s_i = outer.normalize(t_i)` (`outer` the movement's time map, `local` the piece's, which
/// must not be `zero_outside`); AVX2 when the processor has it (the same bits). Evaluates as
/// many samples as both `t` and `out` hold (like `zip`). (The via-point profiles run the
/// kernel below it on the normalised times they already have, for all their axes at once.)
pub fn scaled_horner_piece_slice(c: &[f64], t: &[f64], outer: &TimeMap, local: &TimeMap, out: &mut [f64]) {
    let samples = t.len().min(out.len());
    let (c, t, out) = (or_zero(c), &t[..samples], &mut out[..samples]);
    #[cfg(target_arch = "x86_64")]
    {
        if std::is_x86_feature_detected!("avx2") {
            // SAFETY: the feature was detected at run time.
            unsafe { piece_slice_avx2(c, t, outer, local, out) };
            return;
        }
    }
    piece_slice_generic(c, t, outer, local, out)
}

#[inline(always)]
fn affine_slice_generic(c: &[f64], t: &[f64], map: &TimeMap, out: &mut [f64]) {
    let first = first_nonzero(c);
    let mut t_chunks = t.chunks_exact(LANES);
    let mut out_chunks = out.chunks_exact_mut(LANES);
    for (tc, oc) in (&mut t_chunks).zip(&mut out_chunks) {
        let tc: &[f64; LANES] = tc.try_into().expect("chunks_exact gives LANES elements");
        let oc: &mut [f64; LANES] = oc.try_into().expect("chunks_exact gives LANES elements");
        lanes(c, first, tc, map, oc);
    }
    // The remainder runs through the same lane arithmetic (padded), so every sample of every
    // call, including a single one, is computed identically.
    let rest = t_chunks.remainder();
    if !rest.is_empty() {
        let mut padded = [map.start; LANES];
        padded[..rest.len()].copy_from_slice(rest);
        let mut values = [0.0; LANES];
        lanes(c, first, &padded, map, &mut values);
        out_chunks.into_remainder().copy_from_slice(&values[..rest.len()]);
    }
}

/// The kernel compiled for AVX2 (4 lanes per instruction; still no fused multiply-add).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn affine_slice_avx2(c: &[f64], t: &[f64], map: &TimeMap, out: &mut [f64]) {
    affine_slice_generic(c, t, map, out)
}

/// The AVX2 kernel with streaming stores of the aligned middle part.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn affine_slice_avx2_stream(c: &[f64], t: &[f64], map: &TimeMap, out: &mut [f64]) {
    use std::arch::x86_64::{_mm256_loadu_pd, _mm256_stream_pd, _mm_sfence};
    // Streaming stores need 32-byte aligned addresses: the head up to that runs normally.
    let misaligned = (out.as_ptr() as usize / 8) % 4;
    let head = ((4 - misaligned) % 4).min(out.len());
    affine_slice_generic(c, &t[..head], map, &mut out[..head]);
    let (t, out) = (&t[head..], &mut out[head..]);
    let full = t.len() / LANES * LANES;
    let first = first_nonzero(c);
    let mut values = [0.0; LANES];
    for i in (0..full).step_by(LANES) {
        let block: &[f64; LANES] = t[i..i + LANES].try_into().expect("LANES elements");
        lanes(c, first, block, map, &mut values);
        // SAFETY: i + LANES <= out.len() and out[i] is 32-byte aligned (head skipped above;
        // LANES is a multiple of 4).
        unsafe {
            let target = out.as_mut_ptr().add(i);
            _mm256_stream_pd(target, _mm256_loadu_pd(values.as_ptr()));
            _mm256_stream_pd(target.add(4), _mm256_loadu_pd(values.as_ptr().add(4)));
        }
    }
    _mm_sfence();
    affine_slice_generic(c, &t[full..], map, &mut out[full..]);
}

/// The fused evaluation kernel: `out[i] = map.output(t_i, p(map.normalize(t_i)))` for the
/// scaled coefficients `c` of a polynomial, in one pass; compiled for AVX2 when the
/// processor has it (detected at run time; the same bits either way). Evaluates as many
/// samples as both `t` and `out` hold (like `zip`).
pub fn scaled_horner_affine_slice(c: &[f64], t: &[f64], map: &TimeMap, out: &mut [f64]) {
    let samples = t.len().min(out.len());
    let (c, t, out) = (or_zero(c), &t[..samples], &mut out[..samples]);
    #[cfg(target_arch = "x86_64")]
    {
        if std::is_x86_feature_detected!("avx2") {
            // SAFETY: the feature was detected at run time.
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
    affine_slice_generic(c, t, map, out)
}

/// Evaluate the scaled Horner sum at every normalised time s (in [0, 1], or NaN) into out
/// (as many samples as both slices hold); the kernel of [`scaled_horner_affine_slice`] with
/// the identity map.
pub fn scaled_horner_slice(c: &[f64], s: &[f64], out: &mut [f64]) {
    scaled_horner_affine_slice(c, s, &TimeMap::NORMALIZED, out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Inputs that panicked (found by tests/no_panics.rs): no coefficients, and outputs
    /// shorter or longer than the times. As many samples as both slices hold are evaluated.
    #[test]
    fn kernels_take_empty_coefficients_and_outputs_of_any_length() {
        assert_eq!(scaled_horner(&[], 0.5), 0.0);
        assert!(scaled_horner(&[], f64::NAN).is_nan());
        let s = [0.0, 0.25, 0.5, 0.75, 1.0, 0.1, 0.2, 0.3, 0.4, 0.6, 0.7];
        let mut empty = [7.0; 3];
        scaled_horner_slice(&[], &s, &mut empty);
        assert_eq!(empty, [0.0; 3]);
        let p = Bernstein::new(vec![0.0, 0.0, 1.0, 1.0]);
        let mut full = [0.0; 11];
        p.evaluate_slice(&s, 1, &mut full);
        for length in [0, 3, 9, 11, 14] {
            let mut out = vec![-1.0; length];
            p.evaluate_slice(&s, 1, &mut out);
            let written = length.min(s.len());
            assert_eq!(&out[..written], &full[..written], "length {length}");
            assert!(out[written..].iter().all(|v| *v == -1.0));
            let mut piece = vec![-1.0; length];
            scaled_horner_piece_slice(p.scaled_derivative(1).unwrap(), &s, &TimeMap::NORMALIZED, &TimeMap::NORMALIZED, &mut piece);
            assert_eq!(&piece[..written], &full[..written], "length {length}");
        }
    }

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
                    current.iter().zip(binomial_row(m).iter()).map(|(b, c)| f64::from(*b * *c)).collect();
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
    fn derivative_bounds_are_the_largest_coefficients() {
        // Minimum jerk: b = [0,0,0,1,1,1]; b^(1) = 5 [0,0,1,0,0]; b^(2) = 20 [0,1,-1,0];
        // b^(3) = 60 [1,-2,1]; b^(4) = 120 [-3,3]; b^(5) = [720] (exact integers).
        let p = Bernstein::new(vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
        let bounds: Vec<f64> = (0..7).map(|nu| p.derivative_bound(nu)).collect();
        assert_eq!(bounds, [1.0, 5.0, 20.0, 120.0, 360.0, 720.0, 0.0]);
        let q = Bernstein::from_endpoint_derivatives(&[0.0, 1.0], &[1.0, 0.0]);
        assert_eq!(q.derivative_bound(4), 0.0);
        // An overflowing table is reported as unbounded, never NaN.
        let r = Bernstein::new(vec![1e308, -1e308, 1e308]);
        assert_eq!(r.derivative_bound(1), f64::INFINITY);
    }

    /// One FMA policy (none): the array kernel (AVX2 or portable) and the scalar Horner sum
    /// give the same bits.
    #[test]
    fn array_kernel_and_scalar_sum_give_the_same_bits() {
        let p = Bernstein::from_endpoint_derivatives(&[0.3, -1.2, 4.0, 0.5], &[1.5, 0.7, -2.0]);
        let s: Vec<f64> = (0..=1001).map(|i| (i as f64 / 1001.0).powf(1.3)).collect();
        for nu in 0..=6 {
            let c = p.scaled_derivative(nu).unwrap();
            let mut out = vec![0.0; s.len()];
            scaled_horner_slice(c, &s, &mut out);
            for (x, o) in s.iter().zip(&out) {
                assert_eq!(o.to_bits(), (scaled_horner(c, *x) + 0.0).to_bits(), "nu={nu} s={x}");
            }
        }
    }

    /// A single time and the same time inside an array give the same bits, for profiles with
    /// leading zero coefficients (rest to rest) and without, at the ends, outside and at NaN.
    #[test]
    fn one_time_and_an_array_give_the_same_bits() {
        let profiles = [
            Bernstein::new(vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0]),
            Bernstein::from_endpoint_derivatives(&[0.3, -1.2, 4.0, 0.5], &[1.5, 0.7, -2.0]),
            Bernstein::new(vec![-0.0, 0.0, -2.5, 1e-300, 7.0]),
        ];
        let t: Vec<f64> = [-1.0, 0.5, 0.5 + 1e-17, 0.9, 1.3, 2.5 - 1e-16, 2.5, 3.0, f64::NAN]
            .into_iter()
            .chain((0..40).map(|i| 0.5 + 2.0 * i as f64 / 39.0))
            .collect();
        for p in &profiles {
            for nu in 0..=p.degree() + 1 {
                for zero_outside in [false, true] {
                    let map = TimeMap { start: 0.5, end: 2.5, inverse_duration: 0.5, scale: -1.75, offset: 0.25, zero_outside, stream: false };
                    let mut array = vec![0.0; t.len()];
                    p.evaluate_mapped(&t, nu, &map, &mut array);
                    for (x, a) in t.iter().zip(&array) {
                        let mut one = [0.0];
                        p.evaluate_mapped(&[*x], nu, &map, &mut one);
                        assert_eq!(one[0].to_bits(), a.to_bits(), "nu={nu} t={x}");
                    }
                }
            }
        }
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

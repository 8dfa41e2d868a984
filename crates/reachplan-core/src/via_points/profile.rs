//! The normalised profile of a via-point movement: a piecewise polynomial on [0, 1] with
//! breakpoints (the normalised passage times), each piece a Bernstein polynomial in its own
//! local time u = (s - s_k) / w_k.

use crate::bernstein::{self, scaled_horner};
use crate::profile::{NormalizedProfile, Piecewise};
use crate::trajectory::TimeMap;
use std::sync::{Arc, OnceLock};

/// Samples per block of the evaluation kernel.
const BLOCK: usize = 256;
/// Samples per block for short arrays.
const SMALL_BLOCK: usize = 8;
/// The most axes evaluated in one pass (the kernel is compiled for one, two and three axes;
/// a trajectory with more evaluates them in groups).
pub(crate) const MAX_SHARED_AXES: usize = 3;

/// The breakpoints of a via-point movement, shared by the profiles of its axes.
#[derive(Debug)]
pub(crate) struct Knots {
    /// 0 = s_0 < s_1 < ... < s_K = 1.
    breakpoints: Vec<f64>,
    /// 1 / (s_(k+1) - s_k).
    inverse_widths: Vec<f64>,
}

impl Knots {
    /// The knots of breakpoints strictly increasing from 0 to 1 (checked by the caller).
    pub(crate) fn new(breakpoints: &[f64]) -> Self {
        let inverse_widths = breakpoints.windows(2).map(|w| 1.0 / (w[1] - w[0])).collect();
        Knots { breakpoints: breakpoints.to_vec(), inverse_widths }
    }

    /// The number of pieces.
    pub(crate) fn pieces(&self) -> usize {
        self.inverse_widths.len()
    }
}

/// A piecewise polynomial profile: pieces of one degree N on `[breakpoints[k], breakpoints[k+1]]`,
/// each in the Bernstein basis of its own local time.
///
/// The derivative tables are built when a derivative is first asked for (each row from the
/// coefficients by the float64 differences of [`crate::bernstein::Bernstein::from_float`],
/// the same bits), or all at construction (double-double tables of high orders).
///
/// At an interior breakpoint the piece that starts there is evaluated (the derivatives up to
/// 2n - 2 of a via-point optimum are continuous there, the (2n-1)-th jumps); at s = 1, the
/// last piece.
#[derive(Debug)]
pub(crate) struct PiecewiseBernstein {
    knots: Arc<Knots>,
    degree: usize,
    /// The Bernstein coefficients, piece after piece (N + 1 each).
    coefficients: Vec<f64>,
    /// Row nu: the scaled coefficients `C(N - nu, j) b^(nu)_j` of every piece (N - nu + 1
    /// each), and the bound of `|P^(nu)|` over [0, 1] (the largest `|b^(nu)_j| / w_k^nu`).
    rows: Box<[OnceLock<Row>]>,
    /// The bounds of rows 0 and 1 (positions and velocities, which every trajectory checks
    /// when it is built), known before those rows are.
    first_bounds: [f64; 2],
}

/// One derivative order of every piece.
#[derive(Debug)]
struct Row {
    scaled: Vec<f64>,
    bound: f64,
}

/// The bound of a derivative over the pieces: the largest `piece_bound * w^-nu`, +inf when one
/// is not finite.
#[inline(always)]
fn fold_bound(bound: f64, piece_bound: f64, inverse_width: f64, nu: usize) -> f64 {
    let b = piece_bound * crate::numerics::powi(inverse_width, nu as i32);
    // Comparisons (b >= 0: finite exactly when at most f64::MAX; NaN gives +inf too).
    if !(b <= f64::MAX) {
        f64::INFINITY
    } else if b > bound {
        b
    } else {
        bound
    }
}

impl PiecewiseBernstein {
    /// A profile of float64 pieces: `coefficients` holds the N + 1 Bernstein coefficients of
    /// each piece in its local time, piece after piece, times `scale` (the profile's are
    /// `coefficients * (1 / scale)`, or `coefficients` when `scale` is 0); the derivative tables
    /// are built when first used. The degree N = 2n - 1 is odd.
    pub(crate) fn from_float(knots: Arc<Knots>, degree: usize, coefficients: Vec<f64>, scale: f64) -> Self {
        debug_assert!(degree % 2 == 1 && coefficients.len() == knots.pieces() * (degree + 1));
        let rows: Box<[OnceLock<Row>]> = (0..=degree).map(|_| OnceLock::new()).collect();
        let mut profile = PiecewiseBernstein { knots, degree, coefficients, rows, first_bounds: [0.0; 2] };
        let inverse = if scale > 0.0 { 1.0 / scale } else { 1.0 };
        profile.first_bounds = specialise!(degree.div_ceil(2), PiecewiseBernstein::normalise_for, (&mut profile, inverse));
        profile
    }

    /// Multiply the coefficients by `inverse` and return the bounds of rows 0 and 1 in the
    /// same pass, the values of [`PiecewiseBernstein::build_rows`] (the same bits): positions
    /// and velocities are checked when the trajectory is built, their tables are needed only
    /// when it is evaluated. Order N (0: any order `n`), see `specialise!`.
    ///
    /// The bounds are gathered position by position across the pieces (the largest `|b_j|`,
    /// and `|b'_j| / w_k` for the velocities, over k for each j), then over the positions: the
    /// largest of the products is the product of the largest magnitude (rounding is monotone),
    /// a maximum does not depend on its order, and a value that is not finite makes the bound
    /// +inf either way, as [`fold_bound`] does; the pieces do not wait for one another.
    fn normalise_for<const N: usize>(n: usize, profile: &mut PiecewiseBernstein, inverse: f64) -> [f64; 2] {
        let degree = 2 * crate::specialised::<N>(n) - 1;
        // Per position: the largest magnitude of the positions' row, of the velocities' row
        // times the inverse width, and whether they are finite (comparisons; NaN is not).
        let mut largest = [[0.0f64; 2 * super::MAX_VIA_ORDER]; 2];
        let mut finite = [true; 2];
        let mut current = [0.0; 2 * super::MAX_VIA_ORDER];
        for (c, iw) in profile.coefficients.chunks_exact_mut(degree + 1).zip(&profile.knots.inverse_widths) {
            let current = &mut current[..=degree];
            for (j, (v, normalised)) in c.iter_mut().zip(current.iter_mut()).enumerate() {
                *v *= inverse;
                *normalised = *v;
                let magnitude = v.abs();
                finite[0] &= magnitude <= f64::MAX;
                largest[0][j] = if magnitude > largest[0][j] { magnitude } else { largest[0][j] };
            }
            bernstein::difference_step(current);
            for (j, v) in current[..degree].iter().enumerate() {
                let steepness = v.abs() * iw;
                finite[1] &= steepness <= f64::MAX;
                largest[1][j] = if steepness > largest[1][j] { steepness } else { largest[1][j] };
            }
        }
        let bound = |row: &[f64], finite: bool| if finite { row.iter().fold(0.0f64, |m, v| if *v > m { *v } else { m }) } else { f64::INFINITY };
        [bound(&largest[0][..=degree], finite[0]), bound(&largest[1][..degree], finite[1])]
    }

    /// The order n of a via-point profile (degree 2n - 1) and its effort
    /// `1/2 sum_k w_k^(1-2n) int_0^1 (P_k^(n))^2 du` in float64: the Gram sums of row n of the
    /// derivative table (built on first use), as [`super::float_effort`] sums them (float64
    /// profiles: orders up to [`super::FLOAT_TABLE_ORDER`]).
    pub(crate) fn effort(&self) -> (usize, f64) {
        let n = (self.degree + 1) / 2;
        let width = self.degree - n + 1;
        let inverse_wide = &super::FloatWeights::of_order(n).inverse_wide;
        let row = self.row(n);
        let mut effort = 0.0;
        for (piece, iw) in row.scaled.chunks_exact(width).zip(&self.knots.inverse_widths) {
            effort += crate::numerics::powi(*iw, 2 * n as i32 - 1) * bernstein::gram_sum(piece, inverse_wide);
        }
        (n, 0.5 * effort / (2 * n - 1) as f64)
    }

    /// A profile from pieces whose whole derivative tables are given (`table(k, nu)`: the
    /// scaled row nu of piece k and its largest unscaled coefficient).
    pub(crate) fn from_tables(knots: Arc<Knots>, degree: usize, coefficients: Vec<f64>, table: impl Fn(usize, usize) -> (Vec<f64>, f64)) -> Self {
        let pieces = knots.pieces();
        let rows: Box<[OnceLock<Row>]> = (0..=degree)
            .map(|nu| {
                let mut scaled = Vec::with_capacity(pieces * (degree - nu + 1));
                let mut bound = 0.0f64;
                for k in 0..pieces {
                    let (row, piece_bound) = table(k, nu);
                    scaled.extend_from_slice(&row);
                    bound = fold_bound(bound, piece_bound, knots.inverse_widths[k], nu);
                }
                OnceLock::from(Row { scaled, bound })
            })
            .collect();
        let first_bounds = std::array::from_fn(|nu| rows.get(nu).and_then(|r| r.get()).map_or(0.0, |r| r.bound));
        PiecewiseBernstein { knots, degree, coefficients, rows, first_bounds }
    }

    /// Row nu of the derivative table (built on first use).
    #[inline(always)]
    fn row(&self, nu: usize) -> &Row {
        self.rows[nu].get_or_init(|| self.build_row(nu))
    }

    /// Row nu from the coefficients (built on first use).
    #[cold]
    fn build_row(&self, nu: usize) -> Row {
        let [row] = self.build_rows::<1>(nu);
        row
    }

    /// Rows `first..first + R` from the coefficients in one pass over the pieces: the
    /// differencing steps and the scaling of [`crate::bernstein::difference_table`] (the same
    /// operations, so the same bits). `first + R - 1` must not exceed the degree.
    fn build_rows<const R: usize>(&self, first: usize) -> [Row; R] {
        let degree = self.degree;
        let pieces = self.knots.pieces();
        let mut rows: [Row; R] = std::array::from_fn(|i| Row { scaled: Vec::with_capacity(pieces * (degree - first - i + 1)), bound: 0.0 });
        let binomials: [[f64; 32]; R] = std::array::from_fn(|i| bernstein::row_binomials(degree - first - i + 1));
        let mut current = [0.0; 2 * super::MAX_VIA_ORDER];
        for (k, c) in self.coefficients.chunks_exact(degree + 1).enumerate() {
            let current = &mut current[..=degree];
            current.copy_from_slice(c);
            for step in 0..first {
                bernstein::difference_step(&mut current[..=degree - step]);
            }
            let iw = self.knots.inverse_widths[k];
            for i in 0..R {
                let width = degree - first - i + 1;
                if i > 0 {
                    bernstein::difference_step(&mut current[..=width]);
                }
                rows[i].scaled.extend(current[..width].iter().zip(&binomials[i][..width]).map(|(b, c)| b * c));
                rows[i].bound = fold_bound(rows[i].bound, bernstein::row_bound(&current[..width]), iw, first + i);
            }
        }
        rows
    }

    /// The scaled coefficients of the nu-th derivative of piece k (`None` beyond the degree).
    #[inline(always)]
    fn scaled_derivative(&self, k: usize, nu: usize) -> Option<&[f64]> {
        if nu > self.degree {
            return None;
        }
        let width = self.degree - nu + 1;
        Some(&self.row(nu).scaled[k * width..][..width])
    }

    /// The piece of s (NaN: the first).
    #[inline(always)]
    fn piece_of(&self, s: f64, last: usize) -> usize {
        let b = &self.knots.breakpoints;
        let pieces = self.knots.pieces();
        if b[last] <= s && (s < b[last + 1] || last + 1 == pieces) {
            return last;
        }
        b[1..pieces].partition_point(|x| *x <= s)
    }

    /// The time map of piece k: local time u = (s - s_k) / w_k clamped to [0, 1] (1 at the
    /// piece's end), output factor w_k^-nu. The point and the array path use it alike.
    #[inline(always)]
    fn local_map(&self, k: usize, nu: usize) -> TimeMap {
        let knots = &*self.knots;
        TimeMap {
            start: knots.breakpoints[k],
            end: knots.breakpoints[k + 1],
            inverse_duration: knots.inverse_widths[k],
            scale: crate::numerics::powi(knots.inverse_widths[k], nu as i32),
            ..TimeMap::NORMALIZED
        }
    }
}

impl NormalizedProfile for PiecewiseBernstein {
    fn evaluate(&self, s: f64, nu: usize) -> f64 {
        let k = self.piece_of(s, 0);
        match self.scaled_derivative(k, nu) {
            Some(c) => {
                let local = self.local_map(k, nu);
                local.output(s, scaled_horner(c, local.normalize(s)))
            }
            None => 0.0 * s,
        }
    }

    fn derivative_bound(&self, nu: usize) -> Option<f64> {
        Some(if nu > self.degree {
            0.0
        } else if nu < 2 {
            self.first_bounds[nu]
        } else {
            self.row(nu).bound
        })
    }

    /// The fused path of one axis: [`PiecewiseBernstein::evaluate_shared`].
    fn evaluate_mapped(&self, t: &[f64], nu: usize, map: &TimeMap, out: &mut [f64]) {
        PiecewiseBernstein::evaluate_shared([self], t, nu, &[*map], out)
    }

    fn as_piecewise(&self) -> Option<Piecewise<'_>> {
        Some(Piecewise(self))
    }
}

impl PiecewiseBernstein {
    /// Whether `other` has the same breakpoints (the same shared knots) and degree, so that
    /// the two are evaluated in one pass ([`PiecewiseBernstein::evaluate_shared`]).
    pub(crate) fn shares_pieces_with(&self, other: &PiecewiseBernstein) -> bool {
        Arc::ptr_eq(&self.knots, &other.knots) && self.degree == other.degree
    }

    /// The fused path of `A` axes (1 to [`MAX_SHARED_AXES`]) whose profiles share their
    /// pieces ([`PiecewiseBernstein::shares_pieces_with`]): `out[i * A + a] =
    /// maps[a].output(t_i, P_a^(nu)(maps[a].normalize(t_i)))`, row-major `(samples, A)`, for
    /// as many samples as `t` and `out` hold. The maps must differ in their scale and offset
    /// only (one movement: one normalised time for every axis, one `zero_outside`).
    ///
    /// Block by block: the normalised times, once for all axes; then each run of samples
    /// inside one piece through one kernel ([`crate::bernstein::piece_run`]: the piece's local
    /// time once per sample, one Horner sum per axis, each axis' output map).
    /// The piece index carries over from run to run and block to block, so sorted times
    /// search nothing. Each value has the bits of its axis evaluated alone and of the point
    /// path ([`NormalizedProfile::evaluate`] through the map).
    pub(crate) fn evaluate_shared<const A: usize>(profiles: [&PiecewiseBernstein; A], t: &[f64], nu: usize, maps: &[TimeMap; A], out: &mut [f64]) {
        debug_assert!((1..=MAX_SHARED_AXES).contains(&A) && profiles.iter().all(|p| p.shares_pieces_with(profiles[0])));
        debug_assert!(maps.iter().all(|m| (m.start, m.end, m.inverse_duration, m.zero_outside) == (maps[0].start, maps[0].end, maps[0].inverse_duration, maps[0].zero_outside)));
        let samples = t.len().min(out.len() / A);
        let (t, out) = (&t[..samples], &mut out[..samples * A]);
        // A few samples (one, in a control loop) use a small block, which is not cleared for
        // nothing; each sample's arithmetic does not depend on the block's length.
        if samples <= SMALL_BLOCK {
            Self::dispatch_blocks(&profiles, t, nu, maps, out, &mut [0.0; SMALL_BLOCK]);
        } else {
            Self::dispatch_blocks(&profiles, t, nu, maps, out, &mut [0.0; BLOCK]);
        }
    }

    /// [`PiecewiseBernstein::evaluate_blocks`] compiled for AVX2 when the processor has it
    /// (the same bits either way), with `zero_outside` known at compile time.
    #[inline(always)]
    fn dispatch_blocks<const A: usize>(profiles: &[&Self; A], t: &[f64], nu: usize, maps: &[TimeMap; A], out: &mut [f64], s: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx2") {
                // SAFETY: the feature was detected at run time.
                unsafe {
                    if maps[0].zero_outside {
                        Self::evaluate_blocks_avx2::<A, true>(profiles, t, nu, maps, out, s)
                    } else {
                        Self::evaluate_blocks_avx2::<A, false>(profiles, t, nu, maps, out, s)
                    }
                }
                return;
            }
        }
        if maps[0].zero_outside {
            Self::evaluate_blocks::<A, true>(profiles, t, nu, maps, out, s)
        } else {
            Self::evaluate_blocks::<A, false>(profiles, t, nu, maps, out, s)
        }
    }

    /// The blocks compiled for AVX2 (4 lanes per instruction; still no fused multiply-add).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn evaluate_blocks_avx2<const A: usize, const ZERO_OUTSIDE: bool>(
        profiles: &[&Self; A],
        t: &[f64],
        nu: usize,
        maps: &[TimeMap; A],
        out: &mut [f64],
        s: &mut [f64],
    ) {
        Self::evaluate_blocks::<A, ZERO_OUTSIDE>(profiles, t, nu, maps, out, s)
    }

    /// The body of [`PiecewiseBernstein::evaluate_shared`], block by block of `s.len()` samples
    /// (`s` holds a block's normalised times; `out.len() == t.len() * A`).
    #[inline(always)]
    fn evaluate_blocks<const A: usize, const ZERO_OUTSIDE: bool>(
        profiles: &[&Self; A],
        t: &[f64],
        nu: usize,
        maps: &[TimeMap; A],
        out: &mut [f64],
        s: &mut [f64],
    ) {
        let lead = profiles[0];
        // The width of a piece's row and the rows of every axis (none beyond the degree:
        // exact zeros).
        let rows = (nu <= lead.degree).then(|| (lead.degree - nu + 1, profiles.map(|p| p.row(nu).scaled.as_slice())));
        let block = s.len();
        let mut piece = 0;
        for (tb, ob) in t.chunks(block).zip(out.chunks_mut(block * A)) {
            let s = &mut s[..tb.len()];
            for (si, ti) in s.iter_mut().zip(tb) {
                *si = maps[0].normalize(*ti);
            }
            let mut i = 0;
            while i < s.len() {
                piece = lead.piece_of(s[i], piece);
                let j = i + 1 + lead.run_length(piece, &s[i + 1..]);
                let (tr, sr, or) = (&tb[i..j], &s[i..j], &mut ob[i * A..j * A]);
                match rows {
                    Some((width, rows)) => {
                        let c = rows.map(|row| &row[piece * width..][..width]);
                        crate::bernstein::piece_run::<A, ZERO_OUTSIDE>(&c, &lead.local_map(piece, nu), tr, sr, maps, or);
                    }
                    None => {
                        for ((o, ti), si) in or.chunks_exact_mut(A).zip(tr).zip(sr) {
                            for (o, map) in o.iter_mut().zip(maps) {
                                *o = map.output_as::<ZERO_OUTSIDE>(*ti, 0.0 * si);
                            }
                        }
                    }
                }
                i = j;
            }
        }
    }

    /// How many of the leading normalised times `s` lie in piece k (NaN joins the run it
    /// meets): eight at a time while all eight do, then one by one. (The test of a time is
    /// branch-free, so that the eight compare as lanes.)
    #[inline(always)]
    fn run_length(&self, k: usize, s: &[f64]) -> usize {
        let (low, high) = (self.knots.breakpoints[k], self.knots.breakpoints[k + 1]);
        // The last piece takes s = 1 (and nothing lies above 1).
        let high = if k + 1 == self.knots.pieces() { f64::INFINITY } else { high };
        let inside = |x: f64| x.is_nan() | ((low <= x) & (x < high));
        let mut j = 0;
        for chunk in s.chunks_exact(8) {
            if !chunk.iter().fold(true, |all, x| all & inside(*x)) {
                break;
            }
            j += 8;
        }
        while j < s.len() && inside(s[j]) {
            j += 1;
        }
        j
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bernstein::Bernstein;

    /// The rows built on first use are the derivative tables of `Bernstein::from_float`, bit for
    /// bit, and the bounds the largest scaled coefficient over the pieces.
    #[test]
    fn lazy_rows_are_the_float_tables_of_the_pieces() {
        let mut state = 5u64;
        let mut random = move || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        for degree in [1usize, 3, 5, 9, 15] {
            let knots = Arc::new(Knots::new(&[0.0, 0.125, 0.5, 0.625, 1.0]));
            let coefficients: Vec<f64> = (0..4 * (degree + 1)).map(|_| random()).collect();
            let profile = PiecewiseBernstein::from_float(knots.clone(), degree, coefficients.clone(), 1.0);
            let pieces: Vec<Bernstein> = coefficients.chunks(degree + 1).map(|c| Bernstein::from_float(c.to_vec())).collect();
            for nu in (0..=degree + 1).rev() {
                let mut bound = 0.0f64;
                for (k, piece) in pieces.iter().enumerate() {
                    let mine = profile.scaled_derivative(k, nu);
                    let theirs = piece.scaled_derivative(nu);
                    assert_eq!(mine.map(|c| c.iter().map(|v| v.to_bits()).collect::<Vec<_>>()), theirs.map(|c| c.iter().map(|v| v.to_bits()).collect()));
                    bound = bound.max(piece.derivative_bound(nu) * knots.inverse_widths[k].powi(nu as i32));
                }
                assert_eq!(profile.derivative_bound(nu), Some(bound), "degree {degree}, nu {nu}");
            }
        }
    }

    /// A generator of uniform numbers in [-1, 1) (a fixed sequence).
    fn uniform(seed: u64) -> impl FnMut() -> f64 {
        let mut state = seed;
        move || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        }
    }

    /// The times of the bits tests through the map `start 0.5, duration 2`: every breakpoint
    /// exactly (s = 0.125 is t = 0.75) and the floats next to it, the ends, outside, NaN,
    /// then sorted and unsorted times inside, `length` in all.
    fn test_times(knots: &[f64], length: usize) -> Vec<f64> {
        let mut random = uniform(length as u64 + 11);
        let mut t: Vec<f64> = Vec::new();
        for b in knots {
            let at = 0.5 + 2.0 * b;
            t.extend([at, f64::from_bits(at.to_bits() - 1), f64::from_bits(at.to_bits() + 1)]);
        }
        t.extend([-1.0, 2.5 + 1e-9, 7.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.5, 2.5]);
        t.extend((0..length).map(|i| 0.4 + 2.2 * i as f64 / length as f64));
        t.extend((0..length).map(|_| 1.5 + 1.1 * random()));
        t.truncate(length);
        t
    }

    /// Several axes over the same breakpoints evaluated in one pass give every sample the bits
    /// of each axis alone (its fused path) and of the point path (`evaluate` through the
    /// map), for array lengths around the lane and block sizes, unsorted times, NaN, times
    /// outside, at and next to the breakpoints, every derivative order up to beyond the
    /// degree (rows built on first use), with and without `zero_outside`. One axis' first
    /// piece starts with zero coefficients (like a start at rest), whose signed zeros the sums
    /// run through.
    #[test]
    fn shared_pieces_give_the_bits_of_each_axis_alone() {
        let breakpoints = [0.0, 0.125, 0.5, 0.625, 0.75, 1.0];
        let knots = Arc::new(Knots::new(&breakpoints));
        let mut random = uniform(17);
        for degree in [5usize, 9] {
            let width = degree + 1;
            let profiles: Vec<PiecewiseBernstein> = (0..3)
                .map(|axis| {
                    let mut c: Vec<f64> = (0..knots.pieces() * width).map(|_| random()).collect();
                    if axis == 1 {
                        c[..width / 2].fill(0.0);
                    }
                    PiecewiseBernstein::from_float(knots.clone(), degree, c, 1.0)
                })
                .collect();
            let [p, q, r] = [&profiles[0], &profiles[1], &profiles[2]];
            for length in [0usize, 1, 7, 8, 9, 255, 256, 257, 1000] {
                let t = test_times(&breakpoints, length);
                for nu in (0..=degree + 2).rev() {
                    for zero_outside in [false, true] {
                        let map = |scale: f64, offset: f64| TimeMap { start: 0.5, end: 2.5, inverse_duration: 0.5, scale, offset, zero_outside, stream: false };
                        let maps = [map(-1.75, 0.25), map(0.5, if zero_outside { 0.0 } else { -3.0 }), map(3e-3, 0.0)];
                        let mut shared = vec![0.0; t.len() * 3];
                        PiecewiseBernstein::evaluate_shared([p, q, r], &t, nu, &maps, &mut shared);
                        let mut pair = vec![0.0; t.len() * 2];
                        PiecewiseBernstein::evaluate_shared([q, r], &t, nu, &[maps[1], maps[2]], &mut pair);
                        for (a, (profile, m)) in [p, q, r].into_iter().zip(&maps).enumerate() {
                            let mut alone = vec![0.0; t.len()];
                            profile.evaluate_mapped(&t, nu, m, &mut alone);
                            for (i, x) in t.iter().enumerate() {
                                let point = m.output(*x, profile.evaluate(m.normalize(*x), nu));
                                let bits = [shared[i * 3 + a], alone[i], point].map(f64::to_bits);
                                assert_eq!(bits, [point.to_bits(); 3], "degree {degree}, length {length}, nu {nu}, axis {a}, t {x}");
                                if a > 0 {
                                    assert_eq!(pair[i * 2 + a - 1].to_bits(), point.to_bits());
                                }
                            }
                        }
                    }
                }
            }
        }
    }

    /// The piece of a normalised time: an interior breakpoint takes the piece that starts
    /// there, s = 1 the last piece (the values are the pieces' end coefficients).
    #[test]
    fn a_breakpoint_takes_the_piece_that_starts_there() {
        let knots = Arc::new(Knots::new(&[0.0, 0.25, 1.0]));
        // Piece 0 runs from 1 to 2, piece 1 from 5 to 7 (a jump at s = 0.25).
        let profile = PiecewiseBernstein::from_float(knots, 1, vec![1.0, 2.0, 5.0, 7.0], 1.0);
        let s = [0.0, f64::from_bits(0.25f64.to_bits() - 1), 0.25, 1.0, f64::NAN];
        let mut out = [0.0; 5];
        profile.evaluate_slice(&s, 0, &mut out);
        assert_eq!([out[0], out[2], out[3]], [1.0, 5.0, 7.0]);
        assert!((out[1] - 2.0).abs() < 1e-15 && out[4].is_nan(), "{out:?}");
        for (x, o) in s.iter().zip(&out) {
            assert_eq!(profile.evaluate(*x, 0).to_bits(), o.to_bits());
        }
    }
}

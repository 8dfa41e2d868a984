//! The normalised profile of a via-point movement: a piecewise polynomial on [0, 1] with
//! breakpoints (the normalised passage times), each piece a Bernstein polynomial in its own
//! local time u = (s - s_k) / w_k.

use crate::bernstein::{self, scaled_horner};
use crate::profile::NormalizedProfile;
use crate::trajectory::TimeMap;
use std::sync::{Arc, OnceLock};

/// Samples per block of the evaluation kernel.
const BLOCK: usize = 256;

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
    if b.is_finite() {
        bound.max(b)
    } else {
        f64::INFINITY
    }
}

impl PiecewiseBernstein {
    /// A profile of float64 pieces: `coefficients` holds the N + 1 Bernstein coefficients of
    /// each piece in its local time, piece after piece; the derivative tables are built when
    /// first used.
    pub(crate) fn from_float(knots: Arc<Knots>, degree: usize, coefficients: Vec<f64>) -> Self {
        debug_assert!(degree >= 1 && coefficients.len() == knots.pieces() * (degree + 1));
        let rows: Box<[OnceLock<Row>]> = (0..=degree).map(|_| OnceLock::new()).collect();
        let profile = PiecewiseBernstein { knots, degree, coefficients, rows };
        // Positions and velocities are checked when the trajectory is built: both rows now,
        // in one pass over the pieces (the degree 2n - 1 is at least 1).
        let [position, velocity] = profile.build_rows::<2>(0);
        let _ = profile.rows[0].set(position);
        let _ = profile.rows[1].set(velocity);
        profile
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
        PiecewiseBernstein { knots, degree, coefficients, rows }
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
        Some(if nu > self.degree { 0.0 } else { self.row(nu).bound })
    }

    /// Block by block: the normalised times (for the piece search), then each run of samples
    /// in one piece through one fused pass from the times to the outputs (the movement's
    /// time map, the piece's local time map and derivative factor, the Bernstein kernel).
    /// The piece index carries over from run to run and block to block, so sorted times
    /// search nothing.
    fn evaluate_mapped(&self, t: &[f64], nu: usize, map: &TimeMap, out: &mut [f64]) {
        let mut s = [0.0; BLOCK];
        let mut piece = 0;
        for (tb, ob) in t.chunks(BLOCK).zip(out.chunks_mut(BLOCK)) {
            let count = tb.len();
            for (si, ti) in s.iter_mut().zip(tb) {
                *si = map.normalize(*ti);
            }
            let mut i = 0;
            while i < count {
                piece = self.piece_of(s[i], piece);
                let j = i + 1 + self.run_length(piece, &s[i + 1..count]);
                match self.scaled_derivative(piece, nu) {
                    Some(c) => {
                        let local = self.local_map(piece, nu);
                        crate::bernstein::scaled_horner_piece_slice(c, &tb[i..j], map, &local, &mut ob[i..j]);
                    }
                    None => {
                        for ((o, ti), si) in ob[i..j].iter_mut().zip(&tb[i..j]).zip(&s[i..j]) {
                            *o = map.output(*ti, 0.0 * si);
                        }
                    }
                }
                i = j;
            }
        }
    }
}

impl PiecewiseBernstein {
    /// How many of the leading normalised times `s` lie in piece k (NaN joins the run it
    /// meets): eight at a time while all eight do, then one by one.
    #[inline(always)]
    fn run_length(&self, k: usize, s: &[f64]) -> usize {
        let (low, high) = (self.knots.breakpoints[k], self.knots.breakpoints[k + 1]);
        let last = k + 1 == self.knots.pieces();
        let inside = |x: f64| x.is_nan() || (low <= x && (x < high || last));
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
            let profile = PiecewiseBernstein::from_float(knots.clone(), degree, coefficients.clone());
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
}

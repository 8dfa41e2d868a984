//! The normalised profile of a via-point movement: a piecewise polynomial on [0, 1] with
//! breakpoints (the normalised passage times), each piece a [`Bernstein`] polynomial in its own
//! local time u = (s - s_k) / w_k.

use crate::bernstein::{scaled_horner, Bernstein};
use crate::profile::NormalizedProfile;
use crate::trajectory::TimeMap;

/// Samples per block of the evaluation kernel.
const BLOCK: usize = 256;

/// A piecewise polynomial profile: pieces on `[breakpoints[k], breakpoints[k+1]]`.
///
/// At an interior breakpoint the piece that starts there is evaluated (the derivatives up to
/// 2n - 2 of a via-point optimum are continuous there, the (2n-1)-th jumps); at s = 1, the
/// last piece.
#[derive(Clone, Debug)]
pub(crate) struct PiecewiseBernstein {
    /// 0 = s_0 < s_1 < ... < s_K = 1.
    breakpoints: Vec<f64>,
    /// 1 / (s_(k+1) - s_k).
    inverse_widths: Vec<f64>,
    pieces: Vec<Bernstein>,
    /// `bounds[nu]` >= |P^(nu)| over [0, 1].
    bounds: Vec<f64>,
}

impl PiecewiseBernstein {
    /// A profile from its breakpoints (strictly increasing from 0 to 1, checked by the caller)
    /// and one polynomial per piece in local time.
    pub(crate) fn new(breakpoints: Vec<f64>, pieces: Vec<Bernstein>) -> Self {
        debug_assert_eq!(breakpoints.len(), pieces.len() + 1);
        let inverse_widths: Vec<f64> = breakpoints.windows(2).map(|w| 1.0 / (w[1] - w[0])).collect();
        let degree = pieces.iter().map(|p| p.degree()).max().unwrap_or(0);
        let bounds = (0..=degree)
            .map(|nu| {
                pieces
                    .iter()
                    .zip(&inverse_widths)
                    .map(|(p, iw)| p.derivative_bound(nu) * iw.powi(nu as i32))
                    .fold(0.0, |a: f64, b| if b.is_finite() { a.max(b) } else { f64::INFINITY })
            })
            .collect();
        PiecewiseBernstein { breakpoints, inverse_widths, pieces, bounds }
    }

    /// The piece of s (NaN: the first).
    #[inline(always)]
    fn piece_of(&self, s: f64, last: usize) -> usize {
        let b = &self.breakpoints;
        let pieces = self.pieces.len();
        if b[last] <= s && (s < b[last + 1] || last + 1 == pieces) {
            return last;
        }
        b[1..pieces].partition_point(|x| *x <= s)
    }

    /// The time map of piece k: local time u = (s - s_k) / w_k clamped to [0, 1] (1 at the
    /// piece's end), output factor w_k^-nu. The point and the array path use it alike.
    #[inline(always)]
    fn local_map(&self, k: usize, nu: usize) -> TimeMap {
        TimeMap {
            start: self.breakpoints[k],
            end: self.breakpoints[k + 1],
            inverse_duration: self.inverse_widths[k],
            scale: self.inverse_widths[k].powi(nu as i32),
            ..TimeMap::NORMALIZED
        }
    }
}

impl NormalizedProfile for PiecewiseBernstein {
    fn evaluate(&self, s: f64, nu: usize) -> f64 {
        let k = self.piece_of(s, 0);
        let piece = &self.pieces[k];
        match piece.scaled_derivative(nu) {
            Some(c) => {
                let local = self.local_map(k, nu);
                local.output(s, scaled_horner(c, local.normalize(s)))
            }
            None => 0.0 * s,
        }
    }

    fn derivative_bound(&self, nu: usize) -> Option<f64> {
        Some(self.bounds.get(nu).copied().unwrap_or(0.0))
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
                match self.pieces[piece].scaled_derivative(nu) {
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
        let (low, high) = (self.breakpoints[k], self.breakpoints[k + 1]);
        let last = k + 1 == self.pieces.len();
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

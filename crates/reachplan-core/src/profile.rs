//! Normalised movement profiles: functions of normalised time s in [0, 1].
//!
//! A [`crate::trajectory::Trajectory`] maps physical time to s = (t - start_time) / duration
//! and scales a profile to physical units. Every model supplies its profile through this trait;
//! derivatives are with respect to s (the trajectory divides by duration^nu).

use crate::trajectory::TimeMap;
use crate::via_points::profile::PiecewiseBernstein;
use std::fmt::Debug;

/// A normalised profile on [0, 1]. Implementations must accept any s in [0, 1] and NaN
/// (returning NaN), and never panic.
pub trait NormalizedProfile: Send + Sync + Debug {
    /// The nu-th derivative with respect to s at one s in [0, 1].
    fn evaluate(&self, s: f64, nu: usize) -> f64;

    /// An upper bound of `|P^(nu)(s)|` over [0, 1] (finite, or +inf when the derivative's
    /// table overflowed), `Some(0.0)` exactly when the nu-th derivative is identically zero,
    /// `None` when no bound is known (the derivative may be unbounded at the ends). The
    /// trajectory checks `scale / T^nu` times this bound against float64's range.
    fn derivative_bound(&self, nu: usize) -> Option<f64>;

    /// The largest `nu` evaluated within the accuracy contract, or `None` when every `nu` is
    /// (polynomials: exact zeros beyond their degree).
    fn max_derivative(&self) -> Option<usize> {
        None
    }

    /// The fused path from times: `out[i] = map.output(t_i, P^(nu)(map.normalize(t_i)))`
    /// (see [`TimeMap`], the one evaluation rule). This default applies the rule sample by
    /// sample; the polynomial profiles override it with lane-parallel kernels that compute
    /// the same thing.
    fn evaluate_mapped(&self, t: &[f64], nu: usize, map: &TimeMap, out: &mut [f64]) {
        for (x, o) in t.iter().zip(out.iter_mut()) {
            *o = map.output(*x, self.evaluate(map.normalize(*x), nu));
        }
    }

    /// The nu-th derivative at every s (in [0, 1], or NaN) into `out`: the fused path with
    /// the identity map.
    fn evaluate_slice(&self, s: &[f64], nu: usize, out: &mut [f64]) {
        self.evaluate_mapped(s, nu, &TimeMap::NORMALIZED, out)
    }

    /// This profile as a piecewise polynomial of the crate (see [`Piecewise`]), whose pieces
    /// a multi-axis trajectory evaluates together with the other axes' pieces over the same
    /// breakpoints; `None` (the default): the profile is evaluated on its own.
    fn as_piecewise(&self) -> Option<Piecewise<'_>> {
        None
    }
}

/// A piecewise polynomial profile of the crate (the profile of a via-point movement's axis),
/// as a multi-axis trajectory sees it: the axes whose profiles are piecewise over the same
/// breakpoints and of one degree are evaluated in one pass (one normalised time, one piece
/// search and one local time per sample for all of them, then one Horner sum per axis), with
/// the bits of each axis evaluated alone. Opaque: only the crate's profiles make one.
#[derive(Clone, Copy, Debug)]
pub struct Piecewise<'a>(pub(crate) &'a PiecewiseBernstein);

//! The minimum-time model of paper Section IV and piecewise-constant-control profiles.
//!
//! Rest-to-rest time-optimal control of the n-th order integrator x^(n) = u, |u| <= U, over a
//! distance L > 0 (eqs. 31-43): the control is bang-bang, u = (-1)^i U on [t_i, t_(i+1)],
//! i = 0..n-1, with the n - 1 interior switchings
//!
//!   tau_i = t_i / T = sin^2(pi i / (2n))                                    (eq. 38, 43)
//!
//! and the duration T = (2^(2(n-1)) (n-1)! L / U)^(1/n) (eq. 42). In normalised units
//! (s = t / T, x = L xbar) the control is +-Ubar with Ubar = 2^(2(n-1)) (n-1)!.
//!
//! # Numerics
//! The normalised state at a switching is a truncated-power sum
//! `xbar^(k)(tau_j) = Ubar/(n-k)! [tau_j^(n-k) + 2 sum_(i<j) (-1)^i (tau_j - tau_i)^(n-k)]`
//! whose terms cancel (by a factor ~1e5 at n = 20), and the end state is very sensitive to the
//! switching times (d xbar(1)/d tau_1 ~ 2^(2n-1)). Float64 forward integration loses 1e-10 at
//! n = 20. So:
//! - the switching fractions are computed in double-double arithmetic ([`crate::numerics`]): cos(pi i / n) is the
//!   float64 cosine refined by Newton's method on the Chebyshev polynomial U_(n-1), whose roots
//!   they are, and tau_i = (1 - cos(pi i / n)) / 2;
//! - the states at the switchings of the first half [0, 1/2] (and at s = 1/2) are the
//!   truncated-power sums in double-double, rounded once to float64;
//! - the second half is the exact mirror image x(s) = 1 - x(1 - s),
//!   x^(k)(s) = (-1)^(k+1) x^(k)(1 - s), so the end state is exactly the rest state at 1;
//! - each piece is evaluated as the exact Taylor polynomial (degree n) around the nearer of
//!   its two end nodes (a segment table over [0, 1]).
//!
//! Measured against mpmath at 50 digits (tests/test_minimum_time.py): every derivative to
//! ~6e-15 of its largest magnitude over the movement, for n = 1..MAX_ORDER.
//!
//! [`PiecewiseControl::from_controls`] builds the same kind of profile for an arbitrary
//! piecewise-constant control on given breakpoints (the zero-order-hold solutions of the
//! bounded-control minimum-effort problem), integrating the chain in double-double.

//!
//! # Layout
//! - [`model`]: the switching fractions, the minimal duration and the smallest bound, the
//!   normalised minimum-time profile (built once per order);
//! - [`piecewise`]: [`PiecewiseControl`], a profile with piecewise-constant n-th
//!   derivative, its segment table and evaluation kernels;
//! - [`planning`]: planning a movement (and trajectories of given piecewise controls).

pub mod model;
pub mod piecewise;
pub mod planning;

pub use model::{
    minimum_duration, minimum_time_profile, normalized_control, require_minimum_time_order, smallest_bound,
    switch_fractions, switch_times,
};
pub use piecewise::PiecewiseControl;
pub use planning::{piecewise_control_trajectory, plan, plan_scalar, AxisControl, Limit, MinimumTime};

/// The largest order of the minimum-time model within the accuracy contract (every
/// derivative to 1e-13 of its largest magnitude; measured ~1e-15 up to this order).
pub const MAX_ORDER: usize = 30;

/// The largest order accepted by [`PiecewiseControl::from_controls`].
pub const MAX_CONTROL_ORDER: usize = 30;

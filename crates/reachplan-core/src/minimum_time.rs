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
//! - the switching fractions are computed in double-double arithmetic: cos(pi i / n) is the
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

use crate::bernstein::TimeMap;
use crate::error::{require_finite, require_positive, CoreError, Result};
use crate::profile::NormalizedProfile;
use crate::trajectory::{Axis, Trajectory};
use std::sync::{Arc, OnceLock};

/// The largest order of the minimum-time model within the accuracy contract (every
/// derivative to 1e-13 of its largest magnitude; measured ~1e-15 up to this order).
pub const MAX_ORDER: usize = 30;

/// The largest order accepted by [`PiecewiseControl::from_controls`].
pub const MAX_CONTROL_ORDER: usize = 30;

// ------------------------------------------------------------------------------- double-double
/// A double-double number hi + lo (|lo| <= ulp(hi)/2), ~106 bits. Only what the switching
/// states need: +, -, *, / (Dekker / Knuth error-free transformations with FMA).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Dd {
    hi: f64,
    lo: f64,
}

#[inline]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

#[inline]
fn quick_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

impl Dd {
    const ZERO: Dd = Dd { hi: 0.0, lo: 0.0 };

    fn new(x: f64) -> Dd {
        Dd { hi: x, lo: 0.0 }
    }

    fn add(self, o: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, o.hi);
        let (t, f) = two_sum(self.lo, o.lo);
        let (s, e) = quick_two_sum(s, e + t);
        let (hi, lo) = quick_two_sum(s, e + f);
        Dd { hi, lo }
    }

    fn neg(self) -> Dd {
        Dd { hi: -self.hi, lo: -self.lo }
    }

    fn sub(self, o: Dd) -> Dd {
        self.add(o.neg())
    }

    fn mul(self, o: Dd) -> Dd {
        let p = self.hi * o.hi;
        let e = self.hi.mul_add(o.hi, -p);
        let e = e + (self.hi * o.lo + self.lo * o.hi);
        let (hi, lo) = quick_two_sum(p, e);
        Dd { hi, lo }
    }

    fn mul_f64(self, o: f64) -> Dd {
        self.mul(Dd::new(o))
    }

    fn div(self, o: Dd) -> Dd {
        let q1 = self.hi / o.hi;
        let r = self.sub(o.mul_f64(q1));
        let q2 = r.hi / o.hi;
        let r = r.sub(o.mul_f64(q2));
        let q3 = r.hi / o.hi;
        let (hi, lo) = quick_two_sum(q1, q2);
        Dd { hi, lo }.add(Dd::new(q3))
    }

    fn powi(self, p: usize) -> Dd {
        let mut result = Dd::new(1.0);
        for _ in 0..p {
            result = result.mul(self);
        }
        result
    }

    fn to_f64(self) -> f64 {
        self.hi + self.lo
    }
}

fn factorial_dd(k: usize) -> Dd {
    (2..=k).fold(Dd::new(1.0), |acc, i| acc.mul_f64(i as f64))
}

/// cos(pi i / n) for 0 < i < n in double-double: the float64 cosine refined by Newton's
/// method on U_(n-1)(c) = sin(n theta) / sin(theta), whose simple roots are cos(pi i / n).
fn chebyshev_node(n: usize, i: usize) -> Dd {
    if 2 * i == n {
        return Dd::ZERO;
    }
    let mut c = Dd::new((std::f64::consts::PI * i as f64 / n as f64).cos());
    for _ in 0..3 {
        // U_0 = 1, U_1 = 2c, U_(k+1) = 2c U_k - U_(k-1); U'_(k+1) = 2 U_k + 2c U'_k - U'_(k-1).
        let two_c = c.mul_f64(2.0);
        let (mut u_prev, mut u) = (Dd::new(1.0), two_c);
        let (mut d_prev, mut d) = (Dd::ZERO, Dd::new(2.0));
        for _ in 1..(n - 1) {
            let u_next = two_c.mul(u).sub(u_prev);
            let d_next = u.mul_f64(2.0).add(two_c.mul(d)).sub(d_prev);
            u_prev = u;
            u = u_next;
            d_prev = d;
            d = d_next;
        }
        if n == 2 {
            // U_1 = 2c: the root is 0 (handled above); unreachable for 0 < i < 2.
            break;
        }
        let step = u.div(d);
        c = c.sub(step);
        if step.hi.abs() <= 1e-33 {
            break;
        }
    }
    c
}

/// The switching fractions tau_0 = 0, ..., tau_n = 1 in double-double, with
/// tau_(n-i) = 1 - tau_i exactly (to double-double rounding).
fn switch_fractions_dd(n: usize) -> Vec<Dd> {
    let mut tau = vec![Dd::ZERO; n + 1];
    tau[n] = Dd::new(1.0);
    for i in 1..n {
        if 2 * i <= n {
            // (1 - cos(pi i / n)) / 2 = sin^2(pi i / 2n).
            tau[i] = Dd::new(1.0).sub(chebyshev_node(n, i)).mul_f64(0.5);
        }
    }
    for i in 1..n {
        if 2 * i > n {
            tau[i] = Dd::new(1.0).sub(tau[n - i]);
        }
    }
    tau
}

/// The normalised switching fractions tau_i = sin^2(pi i / (2n)), i = 0..n (eq. 38), each
/// correctly rounded to float64 (to ~1e-32 before rounding); tau_0 = 0, tau_n = 1.
pub fn switch_fractions(order: usize) -> Result<Vec<f64>> {
    require_minimum_time_order(order)?;
    Ok(switch_fractions_dd(order).into_iter().map(Dd::to_f64).collect())
}

/// The normalised control magnitude Ubar = 2^(2(n-1)) (n-1)! = U T^n / L.
pub fn normalized_control(order: usize) -> f64 {
    let power = 4f64.powi(order as i32 - 1);
    (1..order).fold(power, |acc, k| acc * k as f64)
}

/// normalized_control(order)^(1/order), computed once per order (planning is a hot path).
fn normalized_control_root(order: usize) -> f64 {
    static ROOTS: [OnceLock<f64>; MAX_ORDER + 1] = [const { OnceLock::new() }; MAX_ORDER + 1];
    match ROOTS.get(order) {
        Some(cell) => *cell.get_or_init(|| normalized_control(order).powf(1.0 / order as f64)),
        None => normalized_control(order).powf(1.0 / order as f64),
    }
}

/// Check the order of the minimum-time model: 1..=MAX_ORDER; above it the accuracy contract
/// does not hold (IllConditioned), 0 is invalid.
pub fn require_minimum_time_order(order: usize) -> Result<usize> {
    if order == 0 {
        return Err(CoreError::invalid("order", "an integer >= 1", order));
    }
    if order > MAX_ORDER {
        return Err(CoreError::ill_conditioned(
            "order",
            format!("at most {MAX_ORDER} for the minimum-time model"),
            order,
        )
        .with_detail(format!(
            "the accuracy contract, 1e-13 of each derivative's largest magnitude, is verified up to {MAX_ORDER}"
        )));
    }
    Ok(order)
}

/// The minimal duration (eq. 42) T = (2^(2(n-1)) (n-1)! L / U)^(1/n) for a distance L >= 0
/// and a bound U > 0, to a few ulps.
pub fn minimum_duration(order: usize, distance: f64, max_control: f64) -> f64 {
    if distance == 0.0 {
        return 0.0;
    }
    let inv = 1.0 / order as f64;
    let ratio = distance / max_control;
    let c = normalized_control_root(order);
    if ratio.is_finite() && ratio > 0.0 && ratio.is_normal() {
        // The n-th root; the common orders use the (faster, correctly rounded) sqrt / cbrt.
        c * match order {
            1 => ratio,
            2 => ratio.sqrt(),
            3 => ratio.cbrt(),
            _ => ratio.powf(inv),
        }
    } else {
        c * distance.powf(inv) / max_control.powf(inv)
    }
}

/// The smallest bound U that moves a distance L in the duration T: Ubar L / T^n.
pub fn smallest_bound(order: usize, distance: f64, duration: f64) -> f64 {
    let direct = normalized_control(order) * distance / duration.powi(order as i32);
    if direct.is_finite() && (direct.is_normal() || distance == 0.0) {
        return direct;
    }
    // Overflow or underflow of the intermediate powers: scale first.
    let scaled = normalized_control(order).powf(1.0 / order as f64) / duration;
    distance * scaled.powi(order as i32)
}

// ------------------------------------------------------------------------ piecewise control
/// A normalised profile with piecewise-constant n-th derivative: nodes s_0 = 0 < ... < s_K,
/// the control (n-th derivative) on each piece, and the state (derivatives 0..n-1) at every
/// node. Each piece is evaluated as its exact Taylor polynomial around the nearer end node.
///
/// When `mirrored`, the data cover [0, 1/2] (s_K = 1/2) and the second half is the mirror
/// image x(s) = 1 - x(1 - s), x^(k)(s) = (-1)^(k+1) x^(k)(1 - s) (the minimum-time profile).
///
/// Derivatives: x^(n) is the piecewise-constant control (at a breakpoint, the value of the
/// piece that starts there; at s = 1 the last piece's); every derivative above n is 0 (the
/// Dirac impulses at the switchings are not represented).
#[derive(Clone, Debug, PartialEq)]
pub struct PiecewiseControl {
    order: usize,
    nodes: Vec<f64>,
    controls: Vec<f64>,
    /// (nodes.len()) x order, row-major.
    states: Vec<f64>,
    mirrored: bool,
    inverse_factorials: Vec<f64>,
    table: SegmentTable,
}

/// The evaluation table over the whole of [0, 1]: every piece split at its midpoint into two
/// segments, each with the Taylor coefficients x^(nu+p)(centre) / p! of every derivative nu
/// about the segment's own end node (the mirrored half gets exactly sign-flipped
/// coefficients). Evaluating is then a binary search and one Horner sum.
#[derive(Clone, Debug, PartialEq)]
struct SegmentTable {
    /// Interior segment boundaries (sorted); segment k is [boundaries[k-1], boundaries[k]].
    boundaries: Vec<f64>,
    /// -inf, boundaries..., +inf (segment k is padded[k] <= s < padded[k+1]).
    padded: Vec<f64>,
    centres: Vec<f64>,
    /// coefficients[nu][k * (n - nu + 1) + p], p = 0..=n-nu.
    coefficients: Vec<Vec<f64>>,
}

impl SegmentTable {
    /// Segments from (start, end, centre, state at centre with the control appended,
    /// mirrored) descriptions, in increasing order.
    fn new(order: usize, segments: &[(f64, f64, f64, Vec<f64>, bool)], inverse_factorials: &[f64]) -> Self {
        let n = order;
        let boundaries: Vec<f64> = segments.iter().skip(1).map(|seg| seg.0).collect();
        let mut padded = Vec::with_capacity(boundaries.len() + 2);
        padded.push(f64::NEG_INFINITY);
        padded.extend(&boundaries);
        padded.push(f64::INFINITY);
        let centres = segments.iter().map(|seg| seg.2).collect();
        let mut coefficients = Vec::with_capacity(n + 1);
        for nu in 0..=n {
            let mut table = Vec::with_capacity(segments.len() * (n - nu + 1));
            for (_, _, _, x, mirrored) in segments {
                for p in 0..=(n - nu) {
                    let c = x[nu + p] * inverse_factorials[p];
                    // Mirror: x~(s) = 1 - x(1 - s), x~^(nu)(s) = (-1)^(nu+1) x^(nu)(1 - s); in
                    // y = s - (1 - centre): x^(nu)(centre - y) = sum_p x^(nu+p) (-y)^p / p!.
                    let value = if !*mirrored {
                        c
                    } else {
                        let sign = if (nu + 1 + p) % 2 == 0 { 1.0 } else { -1.0 };
                        if nu == 0 && p == 0 {
                            1.0 - c
                        } else {
                            sign * c
                        }
                    };
                    table.push(value);
                }
            }
            coefficients.push(table);
        }
        SegmentTable { boundaries, padded, centres, coefficients }
    }

    /// The segment of s, trying the last one (`k`) and the next first (sorted times).
    #[inline(always)]
    fn locate(&self, s: f64, k: usize) -> usize {
        let padded = &self.padded;
        if padded[k] <= s && s < padded[k + 1] {
            k
        } else if k + 2 < padded.len() && padded[k + 1] <= s && s < padded[k + 2] {
            k + 1
        } else {
            self.boundaries.partition_point(|b| *b <= s).min(self.centres.len() - 1)
        }
    }

    #[inline(always)]
    fn evaluate(&self, coefficients: &[f64], degree: usize, s: f64) -> f64 {
        let k = self.boundaries.partition_point(|b| *b <= s);
        horner(&coefficients[k * (degree + 1)..(k + 1) * (degree + 1)], degree, s - self.centres[k])
    }
}

fn inverse_factorials(order: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity(order + 1);
    let mut f = 1.0f64;
    for k in 0..=order {
        if k > 0 {
            f *= k as f64;
        }
        out.push(1.0 / f);
    }
    out
}

impl PiecewiseControl {
    /// The segment table of the stored data (and of its mirror image).
    fn build_table(order: usize, nodes: &[f64], controls: &[f64], states: &[f64], mirrored: bool, f: &[f64]) -> SegmentTable {
        let n = order;
        let state = |k: usize, u: f64| {
            let mut x = states[k * n..(k + 1) * n].to_vec();
            x.push(u);
            x
        };
        let mut segments = Vec::with_capacity(4 * controls.len());
        for (k, u) in controls.iter().enumerate() {
            let (a, b) = (nodes[k], nodes[k + 1]);
            let mid = 0.5 * (a + b);
            segments.push((a, mid, a, state(k, *u), false));
            segments.push((mid, b, b, state(k + 1, *u), false));
        }
        if mirrored {
            for (k, u) in controls.iter().enumerate().rev() {
                let (a, b) = (nodes[k], nodes[k + 1]);
                let mid = 0.5 * (a + b);
                // Mirror of [mid, b] (about b) then of [a, mid] (about a); the control of the
                // mirrored piece is (-1)^(n+1) u, which the sign rule applies to x[n].
                segments.push((1.0 - b, 1.0 - mid, 1.0 - b, state(k + 1, *u), true));
                segments.push((1.0 - mid, 1.0 - a, 1.0 - a, state(k, *u), true));
            }
        }
        SegmentTable::new(n, &segments, f)
    }

    /// The normalised minimum-time profile of order n (L = 1, T = 1).
    pub fn minimum_time(order: usize) -> Result<Self> {
        let n = require_minimum_time_order(order)?;
        let tau = switch_fractions_dd(n);
        let ubar = factorial_dd(n - 1).mul_f64(4f64.powi(n as i32 - 1));
        // Nodes of the first half: tau_0..tau_floor(n/2), plus 1/2 when n is odd.
        let mut nodes: Vec<Dd> = tau[..=n / 2].to_vec();
        if n % 2 == 1 {
            nodes.push(Dd::new(0.5));
        }
        let mut states = Vec::with_capacity(nodes.len() * n);
        for (j, y) in nodes.iter().enumerate() {
            // Switchings strictly before y: tau_1..tau_(j-1) (tau_j = y contributes 0).
            let before = j.saturating_sub(1).min(n - 1);
            for k in 0..n {
                let p = n - k;
                let mut sum = y.powi(p);
                for (i, t) in tau.iter().enumerate().take(before + 1).skip(1) {
                    let term = y.sub(*t).powi(p).mul_f64(2.0);
                    sum = if i % 2 == 1 { sum.sub(term) } else { sum.add(term) };
                }
                states.push(ubar.mul(sum).div(factorial_dd(p)).to_f64());
            }
        }
        // Exact symmetry at s = 1/2: position 1/2, even derivatives zero.
        let last = (nodes.len() - 1) * n;
        states[last] = 0.5;
        for k in (2..n).step_by(2) {
            states[last + k] = 0.0;
        }
        // At s = 0: the rest state, exactly.
        for value in states.iter_mut().take(n) {
            *value = 0.0;
        }
        let ubar = ubar.to_f64();
        let controls: Vec<f64> = (0..nodes.len() - 1).map(|j| if j % 2 == 0 { ubar } else { -ubar }).collect();
        let nodes: Vec<f64> = nodes.into_iter().map(Dd::to_f64).collect();
        let f = inverse_factorials(n);
        let table = Self::build_table(n, &nodes, &controls, &states, true, &f);
        Ok(PiecewiseControl { order: n, nodes, controls, states, mirrored: true, inverse_factorials: f, table })
    }

    /// The profile of the piecewise-constant control `controls[k]` on
    /// [breakpoints[k], breakpoints[k+1]], starting at rest at position 0, integrated exactly
    /// (Taylor shifts in double-double). `breakpoints` must increase strictly from 0 to 1.
    pub fn from_controls(order: usize, breakpoints: &[f64], controls: &[f64]) -> Result<Self> {
        if !(1..=MAX_CONTROL_ORDER).contains(&order) {
            return Err(CoreError::invalid(
                "order",
                &format!("an integer from 1 to {MAX_CONTROL_ORDER}"),
                order,
            ));
        }
        if controls.is_empty() || breakpoints.len() != controls.len() + 1 {
            return Err(CoreError::invalid(
                "breakpoints",
                &format!("one more breakpoint than controls ({})", controls.len() + 1),
                format!("{} breakpoints", breakpoints.len()),
            ));
        }
        if breakpoints[0] != 0.0 || *breakpoints.last().unwrap() != 1.0 {
            return Err(CoreError::invalid(
                "breakpoints",
                "increasing from 0 to 1",
                format!("[{}, ..., {}]", breakpoints[0], breakpoints.last().unwrap()),
            ));
        }
        for w in breakpoints.windows(2) {
            #[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN must fail too
            if !(w[1] > w[0]) {
                return Err(CoreError::invalid("breakpoints", "strictly increasing", format!("{} then {}", w[0], w[1])));
            }
        }
        for u in controls {
            require_finite("controls", *u)?;
        }
        let n = order;
        let inv_fact: Vec<Dd> = (0..=n).map(|k| Dd::new(1.0).div(factorial_dd(k))).collect();
        let mut state = vec![Dd::ZERO; n];
        let mut states = Vec::with_capacity(breakpoints.len() * n);
        states.extend(state.iter().map(|d| d.to_f64()));
        for (k, u) in controls.iter().enumerate() {
            let (a, b) = two_sum(breakpoints[k + 1], -breakpoints[k]);
            let h = Dd { hi: a, lo: b };
            let mut next = vec![Dd::ZERO; n];
            for (i, slot) in next.iter_mut().enumerate() {
                // x^(i)(s + h) = sum_(p=0)^(n-1-i) x^(i+p)(s) h^p / p! + u h^(n-i) / (n-i)!.
                let mut acc = Dd::new(*u).mul(inv_fact[n - i]);
                for p in (0..n - i).rev() {
                    acc = acc.mul(h).add(state[i + p].mul(inv_fact[p]));
                }
                *slot = acc;
            }
            state = next;
            states.extend(state.iter().map(|d| d.to_f64()));
        }
        let f = inverse_factorials(n);
        let table = Self::build_table(n, breakpoints, controls, &states, false, &f);
        Ok(PiecewiseControl {
            order: n,
            nodes: breakpoints.to_vec(),
            controls: controls.to_vec(),
            states,
            mirrored: false,
            inverse_factorials: f,
            table,
        })
    }

    pub fn order(&self) -> usize {
        self.order
    }

    /// The nodes (breakpoints) of the stored part: [0, 1/2] when mirrored, else [0, 1].
    pub fn nodes(&self) -> &[f64] {
        &self.nodes
    }

    /// The control on each stored piece.
    pub fn controls(&self) -> &[f64] {
        &self.controls
    }

    /// The state (derivatives 0..n-1) at the stored node k.
    pub fn state(&self, k: usize) -> &[f64] {
        &self.states[k * self.order..(k + 1) * self.order]
    }

    /// The piece containing s: the last k with nodes[k] <= s (right-continuous), or, when
    /// `left` is set, the first k with s <= nodes[k+1].
    #[inline]
    fn locate(&self, s: f64, left: bool) -> usize {
        let pieces = self.controls.len();
        let interior = &self.nodes[1..pieces];
        let k = if left {
            interior.partition_point(|x| *x < s)
        } else {
            interior.partition_point(|x| *x <= s)
        };
        k.min(pieces - 1)
    }

    /// The nu-th derivative on the stored part (s inside it, or NaN).
    #[inline]
    fn evaluate_stored(&self, s: f64, nu: usize, left: bool) -> f64 {
        let n = self.order;
        if nu > n {
            return 0.0 * s;
        }
        let k = self.locate(s, left);
        if nu == n {
            return self.controls[k] + 0.0 * s;
        }
        let (a, b) = (self.nodes[k], self.nodes[k + 1]);
        let (node, h) = if s - a <= b - s { (k, s - a) } else { (k + 1, s - b) };
        let state = &self.states[node * n..(node + 1) * n];
        let f = &self.inverse_factorials;
        let mut acc = self.controls[k] * f[n - nu];
        for p in (nu..n).rev() {
            acc = acc * h + state[p] * f[p - nu];
        }
        acc
    }

    /// The integral over [0, 1] of the squared m-th derivative (m <= n), exact up to
    /// rounding: per piece, the centred Taylor coefficients and the closed-form moments.
    pub fn integral_of_squared_derivative(&self, m: usize) -> f64 {
        let n = self.order;
        if m > n {
            return 0.0;
        }
        let f = &self.inverse_factorials;
        let mut total = 0.0;
        for k in 0..self.controls.len() {
            let (a, b) = (self.nodes[k], self.nodes[k + 1]);
            let centre = 0.5 * (a + b);
            let w = 0.5 * (b - a);
            let degree = n - m;
            let d: Vec<f64> = (0..=degree)
                .map(|p| {
                    let value = if m + p == n {
                        self.controls[k]
                    } else {
                        self.evaluate_stored(centre, m + p, false)
                    };
                    value * f[p]
                })
                .collect();
            let mut piece = 0.0;
            for p in 0..=degree {
                for q in 0..=degree {
                    if (p + q) % 2 == 0 {
                        let e = (p + q + 1) as i32;
                        piece += d[p] * d[q] * 2.0 * w.powi(e) / e as f64;
                    }
                }
            }
            total += piece;
        }
        if self.mirrored {
            2.0 * total
        } else {
            total
        }
    }
}

impl NormalizedProfile for PiecewiseControl {
    #[inline]
    fn evaluate(&self, s: f64, nu: usize) -> f64 {
        if nu > self.order {
            return 0.0 * s;
        }
        let degree = self.order - nu;
        self.table.evaluate(&self.table.coefficients[nu], degree, s)
    }

    fn evaluate_slice(&self, s: &[f64], nu: usize, out: &mut [f64]) {
        // The fused kernel with the identity map (s in [0, 1] is left as it is).
        if !self.evaluate_mapped(s, nu, &TimeMap::NORMALIZED, out) {
            for (x, o) in s.iter().zip(out.iter_mut()) {
                *o = 0.0 * x;
            }
        }
    }

    fn evaluate_mapped(&self, t: &[f64], nu: usize, map: &TimeMap, out: &mut [f64]) -> bool {
        if nu > self.order {
            return false;
        }
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
                // SAFETY: the features were detected at run time.
                unsafe { evaluate_mapped_avx2(&self.table, self.order - nu, nu, t, map, out) };
                return true;
            }
        }
        evaluate_mapped_generic(&self.table, self.order - nu, nu, t, map, out);
        true
    }
}

const LANES: usize = 8;

/// The fused kernel from times (see [`TimeMap`]): per block of LANES samples the normalised
/// times (clamped to [0, 1], NaN kept), one segment lookup when the block lies in one
/// segment (the common case for sorted times), the Horner sum and the affine map, all
/// lane-parallel; blocks across a segment boundary, and the remainder, sample by sample
/// with the same arithmetic (so one sample and the same sample inside an array give the
/// same bits). No fused multiply-add: the result does not depend on the processor.
#[inline(always)]
fn evaluate_mapped_generic(table: &SegmentTable, degree: usize, nu: usize, t: &[f64], map: &TimeMap, out: &mut [f64]) {
    let coefficients = &table.coefficients[nu];
    let width = degree + 1;
    let mut k = 0usize;
    let mut t_chunks = t.chunks_exact(LANES);
    let mut out_chunks = out.chunks_exact_mut(LANES);
    for (tc, oc) in (&mut t_chunks).zip(&mut out_chunks) {
        let tc: &[f64; LANES] = tc.try_into().expect("chunks_exact gives LANES elements");
        let oc: &mut [f64; LANES] = oc.try_into().expect("chunks_exact gives LANES elements");
        let mut s = [0.0; LANES];
        for l in 0..LANES {
            s[l] = normalized(tc[l], map);
        }
        k = table.locate(s[0], k);
        let (lo, hi) = (table.padded[k], table.padded[k + 1]);
        let mut inside = true;
        for &v in &s {
            inside &= (lo <= v) & (v < hi);
        }
        let mut acc = [0.0; LANES];
        if inside {
            let centre = table.centres[k];
            let c = &coefficients[k * width..(k + 1) * width];
            let mut y = [0.0; LANES];
            for l in 0..LANES {
                y[l] = s[l] - centre;
                // + 0 y: a constant (the top derivative) still gives NaN at a NaN time.
                acc[l] = c[degree] + 0.0 * y[l];
            }
            for p in (0..degree).rev() {
                let cp = c[p];
                for l in 0..LANES {
                    acc[l] = acc[l] * y[l] + cp;
                }
            }
        } else {
            for l in 0..LANES {
                k = table.locate(s[l], k);
                acc[l] = horner(&coefficients[k * width..(k + 1) * width], degree, s[l] - table.centres[k]);
            }
        }
        if map.zero_outside {
            for l in 0..LANES {
                let value = map.scale * acc[l] + map.offset;
                let outside = (tc[l] < map.start) | (tc[l] > map.end);
                oc[l] = if outside { 0.0 } else { value };
            }
        } else {
            for l in 0..LANES {
                oc[l] = map.scale * acc[l] + map.offset;
            }
        }
    }
    for (x, o) in t_chunks.remainder().iter().zip(out_chunks.into_remainder()) {
        let s = normalized(*x, map);
        k = table.locate(s, k);
        let value = map.scale * horner(&coefficients[k * width..(k + 1) * width], degree, s - table.centres[k]) + map.offset;
        let outside = (*x < map.start) | (*x > map.end);
        *o = if map.zero_outside & outside { 0.0 } else { value };
    }
}

/// The normalised time of `t`, clamped to [0, 1]; NaN fails both comparisons and stays NaN.
/// A time at or after the end maps to s = 1 exactly (TimeMap::inverse_duration).
#[inline(always)]
fn normalized(t: f64, map: &TimeMap) -> f64 {
    let s = (t - map.start) * map.inverse_duration;
    let s = if s < 0.0 { 0.0 } else { s };
    if s > 1.0 { 1.0 } else { s }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn evaluate_mapped_avx2(table: &SegmentTable, degree: usize, nu: usize, t: &[f64], map: &TimeMap, out: &mut [f64]) {
    evaluate_mapped_generic(table, degree, nu, t, map, out)
}

#[inline(always)]
fn horner(c: &[f64], degree: usize, y: f64) -> f64 {
    // + 0 y: a constant (the top derivative) still gives NaN at a NaN time.
    let mut acc = c[degree] + 0.0 * y;
    for p in (0..degree).rev() {
        acc = acc * y + c[p];
    }
    acc
}


/// The normalised minimum-time profile of each order, computed once.
static PROFILES: [OnceLock<Arc<PiecewiseControl>>; MAX_ORDER + 1] = [const { OnceLock::new() }; MAX_ORDER + 1];

/// The shared normalised minimum-time profile of order n (computed on first use).
pub fn minimum_time_profile(order: usize) -> Result<Arc<PiecewiseControl>> {
    Ok(cached_profile(order)?.clone())
}

/// The cached profile of order n, which lives as long as the program.
fn cached_profile(order: usize) -> Result<&'static Arc<PiecewiseControl>> {
    let n = require_minimum_time_order(order)?;
    if let Some(p) = PROFILES[n].get() {
        return Ok(p);
    }
    let profile = Arc::new(PiecewiseControl::minimum_time(n)?);
    Ok(PROFILES[n].get_or_init(|| profile))
}

/// The 1-D rest-to-rest minimum-time movement with the bound `max_control` (the fast path
/// of [`plan`], same checks). The trajectory refers to the cached profile of its order.
pub fn plan_scalar(start: f64, end: f64, start_time: f64, order: usize, max_control: f64) -> Result<Trajectory> {
    require_finite("start", start)?;
    require_finite("end", end)?;
    require_finite("start_time", start_time)?;
    require_positive("max_control", max_control)?;
    let distance = (end - start).abs();
    if distance == 0.0 {
        return Err(CoreError::invalid(
            "end",
            "different from start (a zero-length movement has no minimum-time trajectory: it takes no time)",
            format!("{end} == start"),
        ));
    }
    let profile: &'static PiecewiseControl = cached_profile(order)?;
    let duration = minimum_duration(order, distance, max_control);
    if !(duration.is_finite() && duration > 0.0) {
        return Err(CoreError::invalid(
            "max_control",
            "such that the minimal duration is a positive finite float",
            format!("{max_control} (duration {duration})"),
        ));
    }
    Ok(Trajectory::one_axis(start, end, start_time, duration, profile, duration))
}

// ------------------------------------------------------------------------------ planning
/// What limits the movement: a bound on |x^(n)| per axis (one value for every axis, or one
/// per axis), or the duration (then the smallest bound achieving it is computed).
#[derive(Clone, Copy, Debug)]
pub enum Limit<'a> {
    MaxControl(&'a [f64]),
    Duration(f64),
}

/// A planned minimum-time movement and its bang-bang data.
#[derive(Clone, Debug)]
pub struct MinimumTime {
    pub trajectory: Trajectory,
    /// Normalised switching fractions tau_0 = 0 .. tau_n = 1.
    pub switch_fractions: Vec<f64>,
    /// The bound on |x^(n)| of each axis: the given one, or the smallest one achieving the
    /// given duration.
    pub max_control: Vec<f64>,
    /// |x^(n)| of each axis on every interval (equal to max_control on the limiting axis).
    pub control_magnitude: Vec<f64>,
}

/// Plan the rest-to-rest minimum-time movement of order n from `start` to `end`: a straight
/// line on which every axis follows the same normalised profile, synchronised to the slowest
/// axis (T = max_d T_d with T_d from eq. 42 for |end_d - start_d| and the axis's bound).
/// A zero-length movement (start == end) is an error.
pub fn plan(start: &[f64], end: &[f64], start_time: f64, order: usize, limit: Limit) -> Result<MinimumTime> {
    if start.is_empty() {
        return Err(CoreError::invalid("start", "a position with at least one axis", "an empty vector"));
    }
    if start.len() != end.len() {
        return Err(CoreError::invalid(
            "end",
            &format!("a position with as many axes as start ({})", start.len()),
            format!("{} axes", end.len()),
        ));
    }
    for (name, values) in [("start", start), ("end", end)] {
        for v in values {
            require_finite(name, *v)?;
        }
    }
    require_finite("start_time", start_time)?;
    let n = require_minimum_time_order(order)?;
    let dims = start.len();
    let distances: Vec<f64> = start.iter().zip(end).map(|(a, b)| (b - a).abs()).collect();
    if distances.iter().all(|d| *d == 0.0) {
        return Err(CoreError::invalid(
            "end",
            "different from start (a zero-length movement has no minimum-time trajectory: it takes no time)",
            format!("{end:?} == start"),
        ));
    }
    for d in &distances {
        if !d.is_finite() {
            return Err(CoreError::invalid("end", "at a finite distance from start", "an overflowing distance"));
        }
    }
    let (duration, max_control) = match limit {
        Limit::MaxControl(bounds) => {
            if bounds.len() != 1 && bounds.len() != dims {
                return Err(CoreError::invalid(
                    "max_control",
                    &format!("a scalar or one bound per axis ({dims})"),
                    format!("{} values", bounds.len()),
                ));
            }
            for b in bounds {
                require_positive("max_control", *b)?;
            }
            let bound = |d: usize| if bounds.len() == 1 { bounds[0] } else { bounds[d] };
            let duration = (0..dims)
                .map(|d| minimum_duration(n, distances[d], bound(d)))
                .fold(0.0, f64::max);
            (duration, (0..dims).map(bound).collect::<Vec<f64>>())
        }
        Limit::Duration(duration) => {
            require_positive("duration", duration)?;
            let bounds: Vec<f64> = distances.iter().map(|l| smallest_bound(n, *l, duration)).collect();
            for b in &bounds {
                if !b.is_finite() {
                    return Err(CoreError::invalid(
                        "duration",
                        "long enough for a finite bound on the control",
                        duration,
                    ));
                }
            }
            (duration, bounds)
        }
    };
    if !(duration.is_finite() && duration > 0.0) {
        return Err(CoreError::invalid(
            "max_control",
            "such that the minimal duration is a positive finite float",
            format!("{max_control:?} (duration {duration})"),
        ));
    }
    let control_magnitude: Vec<f64> = match limit {
        Limit::Duration(_) => max_control.clone(),
        // The limiting axis meets its bound exactly; the others stay below theirs.
        Limit::MaxControl(_) => (0..dims)
            .map(|d| {
                if minimum_duration(n, distances[d], max_control[d]) == duration {
                    max_control[d]
                } else {
                    smallest_bound(n, distances[d], duration).min(max_control[d])
                }
            })
            .collect(),
    };
    let profile: Arc<dyn NormalizedProfile> = minimum_time_profile(n)?;
    let axes = start.iter().zip(end).map(|(a, b)| Axis { profile: 0, offset: *a, scale: b - a }).collect();
    let trajectory = Trajectory::new(start_time, duration, vec![profile], axes, duration)?;
    Ok(MinimumTime { trajectory, switch_fractions: switch_fractions(n)?, max_control, control_magnitude })
}

/// The control of one axis of [`piecewise_control_trajectory`].
#[derive(Clone, Debug)]
pub enum AxisControl {
    /// Normalised piecewise-constant control `controls` on normalised `breakpoints` (0..1).
    Piecewise { breakpoints: Vec<f64>, controls: Vec<f64> },
    /// The normalised minimum-time profile of the trajectory's order (the bang-bang control
    /// with the exact switchings; used when the duration equals the minimum time).
    MinimumTime,
}

/// A trajectory whose axis d follows `controls[d]` from `start[d]` to `end[d]`. `cost` is
/// 1/2 sum_d int (x_d^(m))^2 dt, computed exactly, with m = cost_order.
pub fn piecewise_control_trajectory(
    start: &[f64],
    end: &[f64],
    start_time: f64,
    duration: f64,
    order: usize,
    controls: &[AxisControl],
    cost_order: usize,
) -> Result<Trajectory> {
    require_finite("start_time", start_time)?;
    require_positive("duration", duration)?;
    if controls.len() != start.len() || start.len() != end.len() || start.is_empty() {
        return Err(CoreError::invalid(
            "controls",
            &format!("one control sequence per axis ({})", start.len()),
            format!("{} sequences", controls.len()),
        ));
    }
    if cost_order > order {
        return Err(CoreError::invalid("cost_order", &format!("at most order ({order})"), cost_order));
    }
    let mut profiles: Vec<Arc<dyn NormalizedProfile>> = Vec::with_capacity(start.len());
    let mut axes = Vec::with_capacity(start.len());
    let mut cost = 0.0;
    for (d, control) in controls.iter().enumerate() {
        let profile = match control {
            AxisControl::Piecewise { breakpoints, controls } => {
                PiecewiseControl::from_controls(order, breakpoints, controls)?
            }
            AxisControl::MinimumTime => PiecewiseControl::clone(minimum_time_profile(order)?.as_ref()),
        };
        let length = end[d] - start[d];
        cost += 0.5 * length * length * profile.integral_of_squared_derivative(cost_order);
        profiles.push(Arc::new(profile));
        axes.push(Axis { profile: d, offset: start[d], scale: length });
    }
    cost *= duration.powf(1.0 - 2.0 * cost_order as f64);
    Trajectory::new(start_time, duration, profiles, axes, cost)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::ErrorKind;

    #[test]
    fn switch_fractions_are_sin_squared() {
        for n in 1..=MAX_ORDER {
            let tau = switch_fractions(n).unwrap();
            assert_eq!(tau[0], 0.0);
            assert_eq!(tau[n], 1.0);
            for (i, t) in tau.iter().enumerate() {
                let expected = (std::f64::consts::PI * i as f64 / (2 * n) as f64).sin().powi(2);
                // The float64 sin^2 itself is good to a few ulps only.
                assert!((t - expected).abs() <= 2e-15 * expected, "n={n} i={i}");
            }
        }
    }

    #[test]
    fn end_state_is_rest_and_control_is_bang_bang() {
        for n in 1..=MAX_ORDER {
            let p = PiecewiseControl::minimum_time(n).unwrap();
            assert_eq!(p.evaluate(0.0, 0), 0.0);
            assert_eq!(p.evaluate(1.0, 0), 1.0);
            for k in 1..n {
                assert_eq!(p.evaluate(1.0, k), 0.0, "n={n} k={k}");
                assert_eq!(p.evaluate(0.0, k), 0.0, "n={n} k={k}");
            }
            let ubar = normalized_control(n);
            let tau = switch_fractions(n).unwrap();
            for i in 0..n {
                let mid = 0.5 * (tau[i] + tau[i + 1]);
                let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
                assert!((p.evaluate(mid, n) - sign * ubar).abs() <= 1e-15 * ubar, "n={n} i={i}");
                assert_eq!(p.evaluate(mid, n + 1), 0.0);
            }
        }
    }

    #[test]
    fn table_one_minimum_time_column() {
        // mpmath, 50 digits: 2^(n-1) (1 + 2 sum_(1<=s<n/2) (-1)^s cos(pi s/n)^(n-1)).
        let expected = [1.0, 2.0, 2.0, 2.3431457505076198, 2.5835921350012618, 2.8230854637602087];
        for (i, e) in expected.iter().enumerate() {
            let p = PiecewiseControl::minimum_time(i + 1).unwrap();
            let v = p.evaluate(0.5, 1);
            assert!((v - e).abs() <= 1e-14 * e, "n={} {v} vs {e}", i + 1);
        }
    }

    #[test]
    fn slice_kernel_agrees_with_point_evaluation() {
        for n in [1, 2, 3, 6, 13, MAX_ORDER] {
            let p = PiecewiseControl::minimum_time(n).unwrap();
            let sorted: Vec<f64> = (0..=1003).map(|i| i as f64 / 1003.0).collect();
            let shuffled: Vec<f64> = (0..=1003).map(|i| ((i * 617) % 1004) as f64 / 1003.0).collect();
            for s in [&sorted, &shuffled] {
                for nu in 0..=n + 1 {
                    let mut out = vec![0.0; s.len()];
                    p.evaluate_slice(s, nu, &mut out);
                    for (x, o) in s.iter().zip(&out) {
                        assert_eq!(*o, p.evaluate(*x, nu), "n={n} nu={nu} s={x}");
                    }
                }
            }
            let mut out = [0.0];
            p.evaluate_slice(&[f64::NAN], 0, &mut out);
            assert!(out[0].is_nan());
        }
    }

    #[test]
    fn mirror_symmetry_holds() {
        for n in [2, 5, 12, 21] {
            let p = PiecewiseControl::minimum_time(n).unwrap();
            // Relative to each derivative's largest magnitude over the movement.
            let scale: Vec<f64> = (0..n)
                .map(|k| (0..=400).map(|i| p.evaluate(i as f64 / 400.0, k).abs()).fold(0.0, f64::max))
                .collect();
            for i in 1..50 {
                let s = i as f64 / 100.0 + 0.003;
                assert!((p.evaluate(s, 0) + p.evaluate(1.0 - s, 0) - 1.0).abs() < 1e-15);
                for k in 1..n {
                    let sign = if k % 2 == 1 { 1.0 } else { -1.0 };
                    let (a, b) = (p.evaluate(s, k), p.evaluate(1.0 - s, k));
                    assert!((a - sign * b).abs() <= 1e-14 * scale[k], "n={n} k={k} s={s} {a} {b}");
                }
            }
        }
    }

    #[test]
    fn zoh_profile_integrates_exactly() {
        // Minimum time of order 2 as a zero-order hold: +4 on [0, 1/2], -4 on [1/2, 1].
        let p = PiecewiseControl::from_controls(2, &[0.0, 0.5, 1.0], &[4.0, -4.0]).unwrap();
        assert!((p.evaluate(1.0, 0) - 1.0).abs() < 1e-15);
        assert!(p.evaluate(1.0, 1).abs() < 1e-15);
        assert!((p.evaluate(0.5, 1) - 2.0).abs() < 1e-15);
        // int xdot^2 = 2 int_0^(1/2) (4 s)^2 ds = 32/3 / 8 = 4/3.
        assert!((p.integral_of_squared_derivative(1) - 4.0 / 3.0).abs() < 1e-14);
        assert!(PiecewiseControl::from_controls(2, &[0.0, 0.5], &[4.0, -4.0]).is_err());
        assert!(PiecewiseControl::from_controls(2, &[0.0, 0.7, 0.5, 1.0], &[1.0, 1.0, 1.0]).is_err());
    }

    #[test]
    fn plan_rejects_bad_input() {
        let ok = plan(&[0.0], &[1.0], 0.0, 3, Limit::MaxControl(&[2.0])).unwrap();
        assert!((ok.trajectory.duration() - (32.0f64 / 2.0).cbrt()).abs() < 1e-15);
        assert!(plan(&[0.0], &[0.0], 0.0, 3, Limit::MaxControl(&[2.0])).is_err());
        assert!(plan(&[0.0], &[1.0], 0.0, 0, Limit::MaxControl(&[2.0])).is_err());
        let e = plan(&[0.0], &[1.0], 0.0, MAX_ORDER + 1, Limit::MaxControl(&[2.0])).unwrap_err();
        assert_eq!(e.kind, ErrorKind::IllConditioned);
        assert!(plan(&[0.0], &[1.0], 0.0, 3, Limit::MaxControl(&[-2.0])).is_err());
        assert!(plan(&[0.0], &[1.0], 0.0, 3, Limit::Duration(f64::NAN)).is_err());
        assert!(plan(&[0.0, 0.0], &[1.0, 1.0], 0.0, 3, Limit::MaxControl(&[1.0, 2.0, 3.0])).is_err());
    }
}

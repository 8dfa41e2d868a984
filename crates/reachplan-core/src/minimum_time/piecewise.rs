//! Profiles with a piecewise-constant n-th derivative ([`PiecewiseControl`]): the
//! minimum-time bang-bang profile and the zero-order-hold controls of the bounded-effort
//! problem. Each piece is stored as the exact Taylor polynomials around its end nodes, in a
//! segment table over [0, 1] that the evaluation kernels search.

use super::MAX_CONTROL_ORDER;
use crate::error::{require_finite, CoreError, Result};
use crate::numerics::{dd, dd_divide, factorial_dd, inverse_factorials, TwoFloat};
use crate::profile::NormalizedProfile;
use crate::trajectory::TimeMap;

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
pub(crate) struct SegmentTable {
    /// Interior segment boundaries (sorted); segment k is [boundaries[k-1], boundaries[k]].
    boundaries: Vec<f64>,
    /// -inf, boundaries..., +inf (segment k is padded[k] <= s < padded[k+1]).
    padded: Vec<f64>,
    centres: Vec<f64>,
    /// coefficients[nu][k * (n - nu + 1) + p], p = 0..=n-nu.
    coefficients: Vec<Vec<f64>>,
    /// bounds[nu] >= |x^(nu)| over [0, 1]: the largest `sum_p |c_p| h^p` of a segment
    /// (h its largest distance from the centre); +inf if a coefficient is not finite.
    bounds: Vec<f64>,
}

impl SegmentTable {
    /// Segments from (start, end, centre, state at centre with the control appended,
    /// mirrored) descriptions, in increasing order. `order` is the highest derivative in
    /// the descriptions (the degree of the position polynomial): n here, more for the
    /// polynomial controls of the bounded-effort arcs.
    pub(crate) fn new(order: usize, segments: &[(f64, f64, f64, Vec<f64>, bool)], inverse_factorials: &[f64]) -> Self {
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
        let bounds = coefficients
            .iter()
            .enumerate()
            .map(|(nu, table)| {
                let width = n - nu + 1;
                segments.iter().enumerate().fold(0.0f64, |bound, (k, (start, end, centre, _, _))| {
                    let h = (start - centre).abs().max((end - centre).abs());
                    let c = &table[k * width..(k + 1) * width];
                    let sum = c.iter().rev().fold(0.0, |acc, cp| acc * h + cp.abs());
                    if sum.is_finite() { bound.max(sum) } else { f64::INFINITY }
                })
            })
            .collect();
        SegmentTable { boundaries, padded, centres, coefficients, bounds }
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

    /// The nu-th derivative at one s of a table whose highest derivative is `order`
    /// (0 above it).
    pub(crate) fn evaluate_derivative(&self, order: usize, s: f64, nu: usize) -> f64 {
        if nu > order {
            return 0.0 * s;
        }
        self.evaluate(&self.coefficients[nu], order - nu, s)
    }

    /// An upper bound of |x^(nu)| over [0, 1] (see `bounds`; 0 above the table's order).
    pub(crate) fn bound(&self, nu: usize) -> f64 {
        self.bounds.get(nu).copied().unwrap_or(0.0)
    }

    /// The fused evaluation from times (see [`NormalizedProfile::evaluate_mapped`]) of a
    /// table whose highest derivative is `order`.
    pub(crate) fn evaluate_mapped(&self, order: usize, t: &[f64], nu: usize, map: &TimeMap, out: &mut [f64]) {
        if nu > order {
            for (x, o) in t.iter().zip(out.iter_mut()) {
                *o = map.constant(*x);
            }
            return;
        }
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx2") {
                // SAFETY: the feature was detected at run time.
                unsafe { evaluate_mapped_avx2(self, order - nu, nu, t, map, out) };
                return;
            }
        }
        evaluate_mapped_generic(self, order - nu, nu, t, map, out);
    }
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

    /// A profile from its stored data (see the type's documentation): the state
    /// (derivatives 0..n-1) at every node, row after row.
    pub(super) fn from_states(order: usize, nodes: Vec<f64>, controls: Vec<f64>, states: Vec<f64>, mirrored: bool) -> Self {
        let f = inverse_factorials(order);
        let table = Self::build_table(order, &nodes, &controls, &states, mirrored, &f);
        PiecewiseControl { order, nodes, controls, states, mirrored, inverse_factorials: f, table }
    }

    /// The profile of the piecewise-constant control `controls[k]` on
    /// `[breakpoints[k], breakpoints[k+1]]`, starting at rest at position 0, integrated exactly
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
        let inv_fact: Vec<TwoFloat> = (0..=n).map(|k| dd_divide(dd(1.0), factorial_dd(k))).collect();
        let mut state = vec![dd(0.0); n];
        let mut states = Vec::with_capacity(breakpoints.len() * n);
        states.extend(state.iter().map(|d| f64::from(*d)));
        for (k, u) in controls.iter().enumerate() {
            let h = TwoFloat::new_sub(breakpoints[k + 1], breakpoints[k]);
            let mut next = vec![dd(0.0); n];
            for (i, slot) in next.iter_mut().enumerate() {
                // x^(i)(s + h) = sum_(p=0)^(n-1-i) x^(i+p)(s) h^p / p! + u h^(n-i) / (n-i)!.
                let mut acc = inv_fact[n - i] * *u;
                for p in (0..n - i).rev() {
                    acc = acc * h + state[i + p] * inv_fact[p];
                }
                *slot = acc;
            }
            state = next;
            states.extend(state.iter().map(|d| f64::from(*d)));
        }
        // |x^(i)| <= max |u| on [0, 1]: finite controls give finite states.
        Ok(PiecewiseControl::from_states(n, breakpoints.to_vec(), controls.to_vec(), states, false))
    }

    /// The order n of the integrator whose n-th derivative is the control.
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
    ///
    /// None when `k` is not below `nodes().len()`.
    pub fn state(&self, k: usize) -> Option<&[f64]> {
        let start = k.checked_mul(self.order)?;
        self.states.get(start..start.checked_add(self.order)?)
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
        self.table.evaluate_derivative(self.order, s, nu)
    }

    fn derivative_bound(&self, nu: usize) -> Option<f64> {
        Some(self.table.bound(nu))
    }

    fn evaluate_mapped(&self, t: &[f64], nu: usize, map: &TimeMap, out: &mut [f64]) {
        self.table.evaluate_mapped(self.order, t, nu, map, out)
    }
}

const LANES: usize = 8;

/// The fused kernel from times (see [`TimeMap`]): per block of LANES samples the normalised
/// times (clamped to [0, 1], NaN kept), one segment lookup when the block lies in one
/// segment (the common case for sorted times), the Horner sum and the affine map, all
/// lane-parallel; blocks across a segment boundary, and the remainder, sample by sample
/// with the same arithmetic (so one sample and the same sample inside an array give the
/// same bits). No fused multiply-add (docs/accuracy.md): the result does not depend on
/// the processor.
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
            s[l] = map.normalize(tc[l]);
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
                oc[l] = map.output_as::<true>(tc[l], acc[l]);
            }
        } else {
            for l in 0..LANES {
                oc[l] = map.output_as::<false>(tc[l], acc[l]);
            }
        }
    }
    for (x, o) in t_chunks.remainder().iter().zip(out_chunks.into_remainder()) {
        let s = map.normalize(*x);
        k = table.locate(s, k);
        *o = map.output(*x, horner(&coefficients[k * width..(k + 1) * width], degree, s - table.centres[k]));
    }
}

#[cfg(target_arch = "x86_64")]
/// The kernel compiled for AVX2 (still no fused multiply-add).
#[target_feature(enable = "avx2")]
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::minimum_time::MAX_ORDER;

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
    fn derivative_bounds_cover_the_profile() {
        for n in [1, 2, 5, 12, 30] {
            let p = PiecewiseControl::minimum_time(n).unwrap();
            for nu in 0..=n + 1 {
                let bound = p.derivative_bound(nu).unwrap();
                let largest = (0..=2000).map(|i| p.evaluate(i as f64 / 2000.0, nu).abs()).fold(0.0, f64::max);
                assert!(largest <= bound && bound.is_finite(), "n={n} nu={nu} {largest} {bound}");
                assert_eq!(bound == 0.0, nu > n);
            }
        }
    }
}

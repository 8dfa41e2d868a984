//! The optimality system of a via-point movement with given passage times: unknowns are the
//! free derivatives at the knots (1..n-1 at every via point, the free or weighted boundary
//! entries at the two ends), the criterion is a sum of per-segment quadratic forms (the
//! exact stiffness of `super::hermite`) plus the boundary penalties, and its normal
//! equations are block tridiagonal by knot: one symmetric positive definite band system,
//! assembled in its lower half, equilibrated (Jacobi) and solved by the band LDL^T of
//! `crate::numerics::symmetric_band`, with one step of iterative refinement when its pivot
//! ratio exceeds [`REFINEMENT_ABOVE`].
//!
//! Scaling: the unknown of order i at knot k is `c_k^i X^(i)(s_k)` with `c_k` the shorter of
//! the two adjacent segment widths, so that every segment sees its data as
//! `(w_j / c_k)^i <= 1` times an unknown (bounded conditioning at high orders).

use super::hermite::Segment;
use crate::error::{CoreError, Result};
use crate::numerics::banded::{BandLu, BandMatrix};
use crate::numerics::symmetric_band::{BandLdl, SymmetricBand};
use std::sync::Arc;

/// Above this pivot ratio of the equilibrated system float64 cannot meet the accuracy
/// contract (docs/via-points.md).
pub const CONDITION_LIMIT: f64 = 1e12;

/// Above this pivot ratio the solve takes one step of iterative refinement. Below it the
/// backward-stable LDL^T solution of the equilibrated system is accurate to a few ulps times
/// the ratio, which the step does not improve measurably (docs/via-points.md).
pub const REFINEMENT_ABOVE: f64 = 1e3;

/// One number per axis (inline up to three axes).
pub(crate) type Numbers = smallvec::SmallVec<[f64; 3]>;

/// One boundary entry in normalised units (derivative X^(i) = T^i x^(i)).
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum EndEntry {
    /// A hard condition: the value on each axis.
    Fixed(Numbers),
    /// Free.
    Natural,
    /// The penalty `1/2 wbar (X^(i) - target)^2` (0 < wbar < inf), one target per axis.
    Weighted { weight: f64, targets: Numbers },
}

/// A normalised matrix weight over some orders of one end, one target row per order.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct EndMatrix {
    pub orders: Vec<usize>,
    /// Row-major k x k.
    pub weight: Vec<f64>,
    /// targets[r][d]: order `orders[r]`, axis d.
    pub targets: Vec<Vec<f64>>,
}

/// The two ends of the movement in normalised units.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct End {
    /// One entry per order 0..n-1.
    pub entries: Vec<EndEntry>,
    pub matrix: Option<EndMatrix>,
}

/// The problem without its passage times.
#[derive(Clone, Debug)]
pub(crate) struct Problem {
    pub order: usize,
    pub dims: usize,
    pub ends: [End; 2],
    /// The via positions, row-major (m, dims): `via[k * dims + d]`.
    pub via: Vec<f64>,
    pub segment: Arc<Segment>,
}

/// The optimum for given knots.
#[derive(Clone, Debug)]
pub(crate) struct Solution {
    /// 0 = s_0 < s_1 < ... < s_(m+1) = 1.
    pub knots: Vec<f64>,
    /// `data[(k * n + i) * dims + d] = X_d^(i)(s_k)`, normalised derivatives.
    pub data: Vec<f64>,
    /// The pivot ratio `max d / min d` of the LDL^T factors of the equilibrated system (1
    /// when there is no unknown).
    pub condition: f64,
}

/// One local variable of a boundary penalty: `v = X^(order)(s_knot)`.
#[derive(Clone, Copy)]
struct Local {
    knot: usize,
    order: usize,
}

/// Marks a fixed entry in the index of the unknowns.
const FIXED: usize = usize::MAX;

impl Problem {
    fn entry(&self, knot: usize, order: usize, knots: usize) -> Option<&EndEntry> {
        if knot == 0 {
            Some(&self.ends[0].entries[order])
        } else if knot + 1 == knots {
            Some(&self.ends[1].entries[order])
        } else {
            None
        }
    }

    fn is_free(&self, knot: usize, order: usize, knots: usize) -> bool {
        match self.entry(knot, order, knots) {
            Some(EndEntry::Fixed(_)) => false,
            Some(_) => true,
            None => order > 0,
        }
    }

    /// The known value of a fixed entry (an end's value or a via position).
    fn fixed_value(&self, knot: usize, order: usize, knots: usize, d: usize) -> f64 {
        match self.entry(knot, order, knots) {
            Some(EndEntry::Fixed(values)) => values[d],
            _ => self.via[(knot - 1) * self.dims + d],
        }
    }

    /// The optimum through the via points at the normalised passage times `knots` (0 and 1
    /// included, strictly increasing: checked by the caller).
    ///
    /// The unknown of order i at knot k is `c_k^i X^(i)(s_k)` (module documentation); the
    /// normal equations are assembled segment by segment into one symmetric band (half
    /// bandwidth: the unknowns of two neighbouring knots), equilibrated, factored once and
    /// solved for every axis at once, with one step of iterative refinement.
    pub(crate) fn solve(&self, knots: &[f64]) -> Result<Solution> {
        by_order!(self.order, |n| self.solve_with(n, knots))
    }

    /// [`Problem::solve`] for the order `n` (a constant in each specialised copy).
    #[inline(always)]
    fn solve_with(&self, n: usize, knots: &[f64]) -> Result<Solution> {
        let dims = self.dims;
        let count = knots.len();
        // The layout: the index of every unknown (FIXED for a known entry), the powers c_k^-i
        // of the knot scales c_k (the shorter adjacent width), and the known values.
        let mut index = vec![FIXED; count * n];
        let mut inverse_powers = vec![0.0; count * n];
        let mut data = vec![0.0; count * n * dims];
        let mut size = 0;
        let mut bandwidth = 0;
        let mut previous_first = 0;
        for k in 0..count {
            let first = size;
            let left = if k > 0 { knots[k] - knots[k - 1] } else { f64::INFINITY };
            let right = if k + 1 < count { knots[k + 1] - knots[k] } else { f64::INFINITY };
            let inverse_scale = 1.0 / left.min(right);
            for i in 0..n {
                inverse_powers[k * n + i] = crate::numerics::powi(inverse_scale, i as i32);
                if self.is_free(k, i, count) {
                    index[k * n + i] = size;
                    size += 1;
                } else {
                    for d in 0..dims {
                        data[(k * n + i) * dims + d] = self.fixed_value(k, i, count, d);
                    }
                }
            }
            if k > 0 {
                bandwidth = bandwidth.max(size.saturating_sub(previous_first + 1));
            }
            previous_first = first;
        }
        let bw = bandwidth;
        // The lower half of the symmetric band, assembled in place.
        let mut band = SymmetricBand::zeros(size, bw);
        let mut g = vec![0.0; size * dims];
        self.add_segments(n, knots, &index, &inverse_powers, &data, &mut band, &mut g);
        for (e, end) in self.ends.iter().enumerate() {
            let knot = if e == 0 { 0 } else { count - 1 };
            for (i, entry) in end.entries.iter().enumerate() {
                if let EndEntry::Weighted { weight, targets } = entry {
                    let target = |_: usize, d: usize| targets[d];
                    self.add_penalty(&[Local { knot, order: i }], &[*weight], &target, &index, &inverse_powers, &data, &mut band, &mut g);
                }
            }
            if let Some(m) = &end.matrix {
                let locals: Vec<Local> = m.orders.iter().map(|o| Local { knot, order: *o }).collect();
                let target = |r: usize, d: usize| m.targets[r][d];
                self.add_penalty(&locals, &m.weight, &target, &index, &inverse_powers, &data, &mut band, &mut g);
            }
        }
        let mut condition = 1.0;
        if size > 0 {
            let mut equilibrate = vec![0.0; size];
            for (r, e) in equilibrate.iter_mut().enumerate() {
                let v = band.diagonal(r);
                if !(v.is_finite() && v > 0.0) {
                    return Err(ill_conditioned(f64::INFINITY));
                }
                *e = 1.0 / v.sqrt();
            }
            if g.iter().any(|v| !v.is_finite()) {
                return Err(ill_conditioned(f64::INFINITY));
            }
            band.scale(&equilibrate);
            let ldl = Factors::of(&band, n).ok_or_else(|| ill_conditioned(f64::INFINITY))?;
            let original = band;
            condition = ldl.pivot_ratio();
            if !(condition <= CONDITION_LIMIT) {
                return Err(ill_conditioned(condition));
            }
            // Every axis at once: column d of the row-major (size, dims) right-hand side.
            let mut rhs = g;
            for (r, e) in equilibrate.iter().enumerate() {
                for v in &mut rhs[r * dims..(r + 1) * dims] {
                    *v *= e;
                }
            }
            let mut x = rhs.clone();
            ldl.solve_columns(&mut x, dims);
            if condition > REFINEMENT_ABOVE {
                // One step of iterative refinement.
                let mut residual = original.multiply_columns(&x, dims);
                for (res, b) in residual.iter_mut().zip(&rhs) {
                    *res = b - *res;
                }
                ldl.solve_columns(&mut residual, dims);
                for (v, correction) in x.iter_mut().zip(&residual) {
                    *v += correction;
                }
            }
            for k in 0..count {
                for i in 0..n {
                    let r = index[k * n + i];
                    if r == FIXED {
                        continue;
                    }
                    for d in 0..dims {
                        let v = equilibrate[r] * x[r * dims + d];
                        data[(k * n + i) * dims + d] = v * inverse_powers[k * n + i];
                    }
                }
            }
        }
        if data.iter().any(|v| !v.is_finite()) {
            return Err(ill_conditioned(f64::INFINITY));
        }
        Ok(Solution { knots: knots.to_vec(), data, condition })
    }

    /// Add every segment's effort `1/2 w^(1-2n) y^T K y` to the normal equations: the free
    /// pairs into the lower half of `band`, the known data into `g`. `n` is the order (a
    /// constant in each specialised copy, see `by_order!`).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn add_segments(&self, n: usize, knots: &[f64], index: &[usize], inverse_powers: &[f64], data: &[f64], band: &mut SymmetricBand, g: &mut [f64]) {
        let dims = self.dims;
        let count = knots.len();
        let stiffness = &self.segment.stiffness;
        let locals = 2 * n;
        let mut factors = [0.0; 2 * super::MAX_VIA_ORDER];
        let mut rows = [FIXED; 2 * super::MAX_VIA_ORDER];
        let mut scaled = [0.0; 2 * super::MAX_VIA_ORDER];
        for j in 0..count - 1 {
            let w = knots[j + 1] - knots[j];
            let multiplier = w.powi(1 - 2 * n as i32);
            // Local variable a = (knot, order i): its factor w^i on the data and 1 / c^i on
            // the unknown.
            for side in 0..2 {
                let knot = j + side;
                let mut factor = 1.0;
                for i in 0..n {
                    let a = side * n + i;
                    factors[a] = factor;
                    rows[a] = index[knot * n + i];
                    factor *= w;
                }
            }
            for a in 0..locals {
                // Local a is (knot j + a / n, order a % n): entry j n + a of the knot tables.
                scaled[a] = factors[a] * inverse_powers[j * n + a];
            }
            for a in 0..locals {
                let ra = rows[a];
                if ra == FIXED {
                    continue;
                }
                let ea = scaled[a];
                let stiffness_row = &stiffness[a * locals..(a + 1) * locals];
                for b in 0..locals {
                    let m = multiplier * stiffness_row[b];
                    let rb = rows[b];
                    if rb == FIXED {
                        let known = &data[(j * n + b) * dims..][..dims];
                        for (gd, value) in g[ra * dims..(ra + 1) * dims].iter_mut().zip(known) {
                            *gd += ea * m * (0.0 - factors[b] * value);
                        }
                    } else if rb <= ra {
                        band.add(ra, rb, ea * m * scaled[b]);
                    }
                }
            }
        }
    }

    /// Add the boundary penalty `1/2 (v - t)^T M (v - t)` of the end variables `locals` (M
    /// row-major, targets `target(row, axis)`) to the normal equations.
    #[allow(clippy::too_many_arguments)]
    fn add_penalty(
        &self,
        locals: &[Local],
        matrix: &[f64],
        target: &dyn Fn(usize, usize) -> f64,
        index: &[usize],
        inverse_powers: &[f64],
        data: &[f64],
        band: &mut SymmetricBand,
        g: &mut [f64],
    ) {
        let n = self.order;
        let dims = self.dims;
        let k = locals.len();
        for (a, la) in locals.iter().enumerate() {
            let ra = index[la.knot * n + la.order];
            if ra == FIXED {
                continue;
            }
            let ea = inverse_powers[la.knot * n + la.order];
            for (b, lb) in locals.iter().enumerate() {
                let m = matrix[a * k + b];
                if m == 0.0 {
                    continue;
                }
                let rb = index[lb.knot * n + lb.order];
                if rb != FIXED {
                    let eb = inverse_powers[lb.knot * n + lb.order];
                    if rb <= ra {
                        band.add(ra, rb, ea * m * eb);
                    }
                    for d in 0..dims {
                        g[ra * dims + d] += ea * m * target(b, d);
                    }
                } else {
                    for d in 0..dims {
                        let known = data[(lb.knot * n + lb.order) * dims + d];
                        g[ra * dims + d] += ea * m * (target(b, d) - known);
                    }
                }
            }
        }
    }
}

impl Solution {
    /// `X_d^(i)(s_k)`.
    pub(crate) fn value(&self, n: usize, dims: usize, knot: usize, order: usize, d: usize) -> f64 {
        self.data[(knot * n + order) * dims + d]
    }

    /// The scaled Hermite data of segment j on axis d: `(w^i X^(i)(s_j), w^i X^(i)(s_(j+1)))`.
    pub(crate) fn segment_data(&self, n: usize, dims: usize, j: usize, d: usize) -> (Vec<f64>, Vec<f64>) {
        let w = self.knots[j + 1] - self.knots[j];
        let side = |k: usize| (0..n).map(|i| w.powi(i as i32) * self.value(n, dims, k, i, d)).collect();
        (side(j), side(j + 1))
    }

    /// The normalised criterion (plus the penalties) and its gradient with respect to the
    /// interior knots: for n >= 2,
    /// `dJ/ds_k = (-1)^(n-1) sum_d X_d'(s_k) [X_d^(2n-1)(s_k+) - X_d^(2n-1)(s_k-)]`, for n = 1
    /// `1/2 sum_d (X_d'(s_k+)^2 - X_d'(s_k-)^2)` (docs/via-points.md). The effort is the
    /// Bernstein Gram sum of the segments (the trajectory's arithmetic) up to order 8, the
    /// stiffness form `y^T K y` above; `weights` are those of the order (for orders up to 8).
    pub(crate) fn cost_and_gradient(&self, problem: &Problem, weights: &super::FloatWeights) -> (f64, Vec<f64>) {
        let n = problem.order;
        let dims = problem.dims;
        let segment = &problem.segment;
        let count = self.knots.len();
        let float = n <= super::FLOAT_TABLE_ORDER;
        let mut cost = if float { super::float_effort(self, n, dims, weights) } else { 0.0 };
        // top[j * dims + d]: the (2n-1)-th derivative on segment j.
        let mut top = vec![0.0; (count - 1) * dims];
        for j in 0..count - 1 {
            let w = self.knots[j + 1] - self.knots[j];
            for d in 0..dims {
                let (a, b) = self.segment_data(n, dims, j, d);
                let y: Vec<f64> = a.into_iter().chain(b).collect();
                if !float {
                    let mut quadratic = 0.0;
                    for r in 0..2 * n {
                        let row: f64 = (0..2 * n).map(|c| segment.stiffness[r * 2 * n + c] * y[c]).sum();
                        quadratic += y[r] * row;
                    }
                    cost += 0.5 * w.powi(1 - 2 * n as i32) * quadratic;
                }
                let t: f64 = segment.top.iter().zip(&y).map(|(l, v)| l * v).sum();
                top[j * dims + d] = t * w.powi(1 - 2 * n as i32);
            }
        }
        cost += penalties(problem, self);
        let sign = if n % 2 == 1 { 1.0 } else { -1.0 };
        let gradient = (1..count - 1)
            .map(|k| {
                (0..dims)
                    .map(|d| {
                        if n == 1 {
                            0.5 * (top[k * dims + d].powi(2) - top[(k - 1) * dims + d].powi(2))
                        } else {
                            sign * self.value(n, dims, k, 1, d) * (top[k * dims + d] - top[(k - 1) * dims + d])
                        }
                    })
                    .sum()
            })
            .collect();
        (cost, gradient)
    }
}

/// The boundary penalties of a solution (normalised units).
pub(crate) fn penalties(problem: &Problem, solution: &Solution) -> f64 {
    let n = problem.order;
    let dims = problem.dims;
    let count = solution.knots.len();
    let mut total = 0.0;
    for (e, end) in problem.ends.iter().enumerate() {
        let knot = if e == 0 { 0 } else { count - 1 };
        for (i, entry) in end.entries.iter().enumerate() {
            if let EndEntry::Weighted { weight, targets } = entry {
                for d in 0..dims {
                    let deviation = solution.value(n, dims, knot, i, d) - targets[d];
                    total += 0.5 * weight * deviation * deviation;
                }
            }
        }
        if let Some(m) = &end.matrix {
            let k = m.orders.len();
            for d in 0..dims {
                let deviation: Vec<f64> =
                    m.orders.iter().enumerate().map(|(r, o)| solution.value(n, dims, knot, *o, d) - m.targets[r][d]).collect();
                for r in 0..k {
                    for c in 0..k {
                        total += 0.5 * deviation[r] * m.weight[r * k + c] * deviation[c];
                    }
                }
            }
        }
    }
    total
}

/// Up to this order the equilibrated system is factored as `L D L^T` without pivoting; above
/// it the float64 rounding of the stiffness (entries up to ~1e13 that cancel) leaves its
/// smallest directions indefinite, and it is factored by the band LU with partial pivoting.
pub const SYMMETRIC_FACTOR_ORDER: usize = 8;

/// The factors of the equilibrated optimality system.
enum Factors {
    Symmetric(BandLdl),
    Pivoted(BandLu),
}

impl Factors {
    /// The factors of `band` for the order `n` (None: a zero, negative or non-finite pivot).
    fn of(band: &SymmetricBand, n: usize) -> Option<Factors> {
        if n <= SYMMETRIC_FACTOR_ORDER {
            return band.clone().factor().map(Factors::Symmetric);
        }
        let (size, bw) = (band.size(), band.bandwidth());
        let mut general = BandMatrix::zeros(size, bw, bw);
        for r in 0..size {
            for c in r.saturating_sub(bw)..=r {
                let v = band.get(r, c);
                if v != 0.0 {
                    general.add(r, c, v);
                    if c != r {
                        general.add(c, r, v);
                    }
                }
            }
        }
        general.factor().map(Factors::Pivoted)
    }

    fn pivot_ratio(&self) -> f64 {
        match self {
            Factors::Symmetric(f) => f.pivot_ratio(),
            Factors::Pivoted(f) => f.pivot_ratio(),
        }
    }

    fn solve_columns(&self, b: &mut [f64], columns: usize) {
        match self {
            Factors::Symmetric(f) => f.solve_columns(b, columns),
            Factors::Pivoted(f) => f.solve_columns(b, columns),
        }
    }
}

fn ill_conditioned(estimate: f64) -> CoreError {
    CoreError::ill_conditioned(
        "via_times",
        format!("passage times whose optimality system has a condition estimate of at most {CONDITION_LIMIT:e}"),
        format!("times with an estimate of {estimate:e}"),
    )
    .with_detail("float64 cannot meet the accuracy contract (docs/via-points.md): lower the order or spread the passage times")
}

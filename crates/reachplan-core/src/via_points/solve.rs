//! The optimality system of a via-point movement with given passage times: unknowns are the
//! free derivatives at the knots (1..n-1 at every via point, the free or weighted boundary
//! entries at the two ends), the criterion is a sum of per-segment quadratic forms (the
//! exact stiffness of `super::hermite`) plus the boundary penalties, and its normal
//! equations are block tridiagonal by knot: one symmetric positive definite band system,
//! equilibrated (Jacobi) and solved by the band LU of `crate::numerics::banded` with one
//! step of iterative refinement.
//!
//! Scaling: the unknown of order i at knot k is `c_k^i X^(i)(s_k)` with `c_k` the shorter of
//! the two adjacent segment widths, so that every segment sees its data as
//! `(w_j / c_k)^i <= 1` times an unknown (bounded conditioning at high orders).

use super::hermite::Segment;
use crate::error::{CoreError, Result};
use crate::numerics::banded::BandMatrix;
use std::sync::Arc;

/// Above this pivot ratio of the equilibrated system float64 cannot meet the accuracy
/// contract (docs/via-points.md).
pub const CONDITION_LIMIT: f64 = 1e12;

/// One boundary entry in normalised units (derivative X^(i) = T^i x^(i)).
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum EndEntry {
    /// A hard condition: the value on each axis.
    Fixed(Vec<f64>),
    /// Free.
    Natural,
    /// The penalty `1/2 wbar (X^(i) - target)^2` (0 < wbar < inf), one target per axis.
    Weighted { weight: f64, targets: Vec<f64> },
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
    /// via[k][d], k = 0..m.
    pub via: Vec<Vec<f64>>,
    pub segment: Arc<Segment>,
}

/// The optimum for given knots.
#[derive(Clone, Debug)]
pub(crate) struct Solution {
    /// 0 = s_0 < s_1 < ... < s_(m+1) = 1.
    pub knots: Vec<f64>,
    /// `data[(k * n + i) * dims + d] = X_d^(i)(s_k)`, normalised derivatives.
    pub data: Vec<f64>,
    /// The pivot ratio of the equilibrated system (1 when there is no unknown).
    pub condition: f64,
}

/// One local variable of a quadratic term: `v = factor * X^(order)(s_knot)`.
#[derive(Clone, Copy)]
struct Local {
    knot: usize,
    order: usize,
    factor: f64,
}

/// The index of every unknown, and the knot scales.
struct Layout {
    index: Vec<Option<usize>>,
    scales: Vec<f64>,
    size: usize,
    bandwidth: usize,
}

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
            _ => self.via[knot - 1][d],
        }
    }

    fn layout(&self, knots: &[f64]) -> Layout {
        let n = self.order;
        let count = knots.len();
        let mut index = vec![None; count * n];
        let mut size = 0;
        let mut first = vec![0usize; count + 1];
        for k in 0..count {
            first[k] = size;
            for i in 0..n {
                if self.is_free(k, i, count) {
                    index[k * n + i] = Some(size);
                    size += 1;
                }
            }
        }
        first[count] = size;
        let bandwidth = (0..count - 1).map(|k| (first[k + 2] - first[k]).saturating_sub(1)).max().unwrap_or(0);
        let widths: Vec<f64> = knots.windows(2).map(|w| w[1] - w[0]).collect();
        let scales = (0..count)
            .map(|k| {
                let left = if k > 0 { widths[k - 1] } else { f64::INFINITY };
                let right = if k + 1 < count { widths[k] } else { f64::INFINITY };
                left.min(right)
            })
            .collect();
        Layout { index, scales, size, bandwidth }
    }

    /// The optimum through the via points at the normalised passage times `knots` (0 and 1
    /// included, strictly increasing: checked by the caller).
    pub(crate) fn solve(&self, knots: &[f64]) -> Result<Solution> {
        let n = self.order;
        let dims = self.dims;
        let count = knots.len();
        let layout = self.layout(knots);
        let size = layout.size;
        let bw = layout.bandwidth;
        // Symmetric band storage: h[r * (2 bw + 1) + (c + bw - r)].
        let stride = 2 * bw + 1;
        let mut h = vec![0.0; size * stride];
        let mut g = vec![0.0; size * dims];
        // The factor of each local variable on its unknown (computed once per term).
        let mut factors = [0.0; 2 * super::MAX_VIA_ORDER];
        let mut add = |locals: &[Local], matrix: &[f64], scale: f64, targets: Option<&dyn Fn(usize, usize) -> f64>| {
            let k = locals.len();
            for (l, e) in locals.iter().zip(factors.iter_mut()) {
                *e = l.factor / layout.scales[l.knot].powi(l.order as i32);
            }
            for (a, la) in locals.iter().enumerate() {
                let Some(ra) = layout.index[la.knot * n + la.order] else { continue };
                let ea = factors[a];
                for (b, lb) in locals.iter().enumerate() {
                    let m = scale * matrix[a * k + b];
                    if m == 0.0 {
                        continue;
                    }
                    match layout.index[lb.knot * n + lb.order] {
                        Some(rb) => {
                            let eb = factors[b];
                            h[ra * stride + (rb + bw - ra)] += ea * m * eb;
                            if let Some(targets) = targets {
                                for d in 0..dims {
                                    g[ra * dims + d] += ea * m * targets(b, d);
                                }
                            }
                        }
                        None => {
                            for d in 0..dims {
                                let known = lb.factor * self.fixed_value(lb.knot, lb.order, count, d);
                                let target = targets.map_or(0.0, |targets| targets(b, d));
                                g[ra * dims + d] += ea * m * (target - known);
                            }
                        }
                    }
                }
            }
        };
        let mut locals = Vec::with_capacity(2 * n);
        for j in 0..count - 1 {
            let w = knots[j + 1] - knots[j];
            locals.clear();
            for knot in [j, j + 1] {
                let mut factor = 1.0;
                for i in 0..n {
                    locals.push(Local { knot, order: i, factor });
                    factor *= w;
                }
            }
            add(&locals, &self.segment.stiffness, w.powi(1 - 2 * n as i32), None);
        }
        for (e, end) in self.ends.iter().enumerate() {
            let knot = if e == 0 { 0 } else { count - 1 };
            for (i, entry) in end.entries.iter().enumerate() {
                if let EndEntry::Weighted { weight, targets } = entry {
                    let target = |_: usize, d: usize| targets[d];
                    add(&[Local { knot, order: i, factor: 1.0 }], &[*weight], 1.0, Some(&target));
                }
            }
            if let Some(m) = &end.matrix {
                let locals: Vec<Local> = m.orders.iter().map(|o| Local { knot, order: *o, factor: 1.0 }).collect();
                let target = |r: usize, d: usize| m.targets[r][d];
                add(&locals, &m.weight, 1.0, Some(&target));
            }
        }
        let mut values = vec![0.0; size * dims];
        let mut condition = 1.0;
        if size > 0 {
            let diagonal: Vec<f64> = (0..size).map(|r| h[r * stride + bw]).collect();
            if diagonal.iter().any(|v| !(v.is_finite() && *v > 0.0)) || g.iter().any(|v| !v.is_finite()) {
                return Err(ill_conditioned(f64::INFINITY));
            }
            let equilibrate: Vec<f64> = diagonal.iter().map(|v| 1.0 / v.sqrt()).collect();
            let mut band = BandMatrix::zeros(size, bw, bw);
            for r in 0..size {
                for c in r.saturating_sub(bw)..(r + bw + 1).min(size) {
                    let v = h[r * stride + (c + bw - r)];
                    if v != 0.0 {
                        band.add(r, c, equilibrate[r] * v * equilibrate[c]);
                    }
                }
            }
            let original = band.clone();
            let lu = band.factor().ok_or_else(|| ill_conditioned(f64::INFINITY))?;
            condition = lu.pivot_ratio();
            if !(condition <= CONDITION_LIMIT) {
                return Err(ill_conditioned(condition));
            }
            let mut rhs = vec![0.0; size];
            for d in 0..dims {
                for r in 0..size {
                    rhs[r] = equilibrate[r] * g[r * dims + d];
                }
                let mut x = rhs.clone();
                lu.solve(&mut x);
                // One step of iterative refinement.
                let ax = original.multiply(&x);
                let mut residual: Vec<f64> = rhs.iter().zip(&ax).map(|(b, a)| b - a).collect();
                lu.solve(&mut residual);
                for r in 0..size {
                    values[r * dims + d] = equilibrate[r] * (x[r] + residual[r]);
                }
            }
        }
        let mut data = vec![0.0; count * n * dims];
        for k in 0..count {
            for i in 0..n {
                for d in 0..dims {
                    data[(k * n + i) * dims + d] = match layout.index[k * n + i] {
                        Some(r) => values[r * dims + d] / layout.scales[k].powi(i as i32),
                        None => self.fixed_value(k, i, count, d),
                    };
                }
            }
        }
        if data.iter().any(|v| !v.is_finite()) {
            return Err(ill_conditioned(f64::INFINITY));
        }
        Ok(Solution { knots: knots.to_vec(), data, condition })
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

    /// The normalised criterion (effort in float64 from the stiffness, plus the penalties) and
    /// its gradient with respect to the interior knots: for n >= 2,
    /// `dJ/ds_k = (-1)^(n-1) sum_d X_d'(s_k) [X_d^(2n-1)(s_k+) - X_d^(2n-1)(s_k-)]`, for n = 1
    /// `1/2 sum_d (X_d'(s_k+)^2 - X_d'(s_k-)^2)` (docs/via-points.md).
    pub(crate) fn cost_and_gradient(&self, problem: &Problem) -> (f64, Vec<f64>) {
        let n = problem.order;
        let dims = problem.dims;
        let segment = &problem.segment;
        let count = self.knots.len();
        let mut cost = 0.0;
        // top[j * dims + d]: the (2n-1)-th derivative on segment j.
        let mut top = vec![0.0; (count - 1) * dims];
        for j in 0..count - 1 {
            let w = self.knots[j + 1] - self.knots[j];
            for d in 0..dims {
                let (a, b) = self.segment_data(n, dims, j, d);
                let y: Vec<f64> = a.into_iter().chain(b).collect();
                let mut quadratic = 0.0;
                for r in 0..2 * n {
                    let row: f64 = (0..2 * n).map(|c| segment.stiffness[r * 2 * n + c] * y[c]).sum();
                    quadratic += y[r] * row;
                }
                cost += 0.5 * w.powi(1 - 2 * n as i32) * quadratic;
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

fn ill_conditioned(estimate: f64) -> CoreError {
    CoreError::ill_conditioned(
        "via_times",
        format!("passage times whose optimality system has a condition estimate of at most {CONDITION_LIMIT:e}"),
        format!("times with an estimate of {estimate:e}"),
    )
    .with_detail("float64 cannot meet the accuracy contract (docs/via-points.md): lower the order or spread the passage times")
}

//! Optimal passage times (Flash and Hogan 1985): the normalised times s_1 < ... < s_m that
//! minimise the criterion of the optimum through the via points. The criterion is smooth in
//! the times and its gradient has a closed form (`Solution::cost_and_gradient`); the
//! minimisation is argmin's L-BFGS with a More-Thuente line search over unconstrained
//! parameters theta (the segment widths are `softmax(theta)`, so every iterate keeps the
//! times ordered inside (0, 1)).

use super::solve::{Problem, Solution};
use crate::error::{CoreError, Result};
use argmin::core::{CostFunction, Executor, Gradient, State};
use argmin::solver::linesearch::MoreThuenteLineSearch;
use argmin::solver::quasinewton::LBFGS;
use std::cell::RefCell;

/// Stop when the gradient with respect to the normalised times, relative to the criterion,
/// is below this (docs/via-points.md gives the accuracy reached).
pub const GRADIENT_TOLERANCE: f64 = 1e-9;
/// Iteration limit of the L-BFGS run.
pub const MAX_ITERATIONS: u64 = 500;

/// Smallest normalised segment width an iterate can reach: `w = FLOOR + (1 - (m+1) FLOOR)
/// softmax(theta)` keeps every trial point of the line search a valid, ordered set of times.
const FLOOR: f64 = 1e-6;

/// The widths of theta, the interior knots and the factor `dw/dsoftmax`.
fn knots_of(free: &[f64]) -> (Vec<f64>, Vec<f64>, f64) {
    // The last segment's logit is 0 (softmax is invariant under a common shift).
    let theta: Vec<f64> = free.iter().copied().chain(std::iter::once(0.0)).collect();
    let top = theta.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let e: Vec<f64> = theta.iter().map(|t| (t - top).exp()).collect();
    let total: f64 = e.iter().sum();
    let stretch = 1.0 - theta.len() as f64 * FLOOR;
    let softmax: Vec<f64> = e.iter().map(|v| v / total).collect();
    let mut knots = Vec::with_capacity(theta.len() + 1);
    knots.push(0.0);
    let mut sum = 0.0;
    for p in &softmax[..softmax.len() - 1] {
        sum += FLOOR + stretch * p;
        knots.push(sum);
    }
    knots.push(1.0);
    (softmax, knots, stretch)
}

struct Criterion<'a> {
    problem: &'a Problem,
    /// The float64 effort weights of the order (orders up to 8).
    weights: &'static super::FloatWeights,
    /// The criterion is divided by this (its value at the start), so tolerances are relative.
    scale: f64,
    last: RefCell<Option<(Vec<f64>, f64, Vec<f64>)>>,
}

impl Criterion<'_> {
    fn evaluate(&self, theta: &[f64]) -> std::result::Result<(f64, Vec<f64>), argmin::core::Error> {
        if let Some((p, c, g)) = self.last.borrow().as_ref() {
            if p.as_slice() == theta {
                return Ok((*c, g.clone()));
            }
        }
        let (softmax, knots, stretch) = knots_of(theta);
        // A trial point that float64 cannot resolve or solve is worse than any other: the
        // line search steps back from it.
        let solution = match knots.windows(2).all(|w| w[1] > w[0]) {
            true => self.problem.solve(knots).ok(),
            false => None,
        };
        let Some(solution) = solution else { return Ok((f64::MAX, vec![0.0; theta.len()])) };
        let (cost, by_knot) = solution.cost_and_gradient(self.problem, self.weights);
        // dJ/dw_j = sum_{k > j} dJ/ds_k; with p = softmax(theta) and w = FLOOR + stretch p,
        // dJ/dtheta_i = stretch p_i (dJ/dw_i - sum_j p_j dJ/dw_j).
        let m = by_knot.len();
        let mut by_width = vec![0.0; m + 1];
        let mut running = 0.0;
        for j in (0..m).rev() {
            running += by_knot[j];
            by_width[j] = running;
        }
        let mean: f64 = softmax.iter().zip(&by_width).map(|(p, g)| p * g).sum();
        let gradient: Vec<f64> = softmax[..m].iter().zip(&by_width).map(|(p, g)| stretch * p * (g - mean) / self.scale).collect();
        let value = cost / self.scale;
        if !(value.is_finite() && gradient.iter().all(|g| g.is_finite())) {
            // A criterion or gradient float64 cannot represent: as unsolvable (a NaN would
            // keep the line search from ever bracketing a step).
            return Ok((f64::MAX, vec![0.0; theta.len()]));
        }
        *self.last.borrow_mut() = Some((theta.to_vec(), value, gradient.clone()));
        Ok((value, gradient))
    }
}

impl CostFunction for Criterion<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, theta: &Self::Param) -> std::result::Result<f64, argmin::core::Error> {
        Ok(self.evaluate(theta)?.0)
    }
}

impl Gradient for Criterion<'_> {
    type Param = Vec<f64>;
    type Gradient = Vec<f64>;

    fn gradient(&self, theta: &Self::Param) -> std::result::Result<Vec<f64>, argmin::core::Error> {
        Ok(self.evaluate(theta)?.1)
    }
}

/// The optimal normalised knots (0, s_1, ..., s_m, 1), starting from `initial` widths
/// (positive, summing to 1), with the optimum there. The run stops when the relative gradient
/// is below [`GRADIENT_TOLERANCE`] or when the line search can make no more progress (the
/// criterion is then at its float64 resolution); the best iterate is used.
pub(crate) fn optimise(problem: &Problem, initial: &[f64]) -> Result<Solution> {
    let last = initial[initial.len() - 1].max(2.0 * FLOOR).ln();
    let theta0: Vec<f64> = initial[..initial.len() - 1].iter().map(|w| w.max(2.0 * FLOOR).ln() - last).collect();
    let (_, knots, _) = knots_of(&theta0);
    let start = problem.solve(knots)?;
    let weights = super::FloatWeights::of_order(problem.order.min(super::FLOAT_TABLE_ORDER));
    let (cost0, _) = start.cost_and_gradient(problem, weights);
    if problem.via.is_empty() || cost0 == 0.0 {
        return Ok(start);
    }
    if !(cost0.is_finite() && cost0 > 0.0) {
        // Relative tolerances need a finite, positive scale (an infinite one made the line
        // search run without end).
        return Err(CoreError::ill_conditioned(
            "via_times",
            "None (optimal passage times) for a problem whose criterion is a finite float64",
            "None",
        )
        .with_detail(format!(
            "the criterion at the starting passage times is {cost0:e}: give via_times, or plan in units of moderate size"
        )));
    }
    let criterion = Criterion { problem, weights, scale: cost0, last: RefCell::new(None) };
    let failed = |detail: String| {
        CoreError::ill_conditioned("via_times", "None (optimal passage times) for a problem whose optimisation converges", "None")
            .with_detail(format!("the L-BFGS minimisation of the passage times failed: {detail}"))
    };
    let solver = LBFGS::new(MoreThuenteLineSearch::new(), 10)
        .with_tolerance_grad(GRADIENT_TOLERANCE)
        .and_then(|s| s.with_tolerance_cost(0.0))
        .map_err(|e| failed(e.to_string()))?;
    let result = Executor::new(criterion, solver)
        .configure(|state| state.param(theta0).max_iters(MAX_ITERATIONS))
        .run()
        .map_err(|e| failed(e.to_string()))?;
    let best = result.state().get_best_param().cloned().ok_or_else(|| failed("no iterate".into()))?;
    let (_, knots, _) = knots_of(&best);
    problem.solve(knots)
}

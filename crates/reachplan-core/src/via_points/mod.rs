//! Via points (Flash and Hogan 1985, generalised to every order n): the movement of least
//! effort `1/2 int (x^(n))^2 dt` (plus the boundary penalties of criterion 26) that passes
//! through given positions at given, or optimal, interior times.
//!
//! **Optimality conditions** (docs/via-points.md). Between passage times the Euler-Lagrange
//! equation is `x^(2n) = 0`: each segment is a polynomial of degree 2n - 1. Integrating the
//! first variation by parts on each segment leaves, at a via point t_k,
//! `sum_{i<n} (-1)^(n-1-i) [x^(2n-1-i)(t_k-) - x^(2n-1-i)(t_k+)] dx^(i)(t_k)`; the variations
//! dx^(i)(t_k), i = 1..n-1, are free (dx(t_k) = 0), so x^(n), ..., x^(2n-2) are continuous:
//! the optimum is C^(2n-2), and only x^(2n-1) jumps (by the multiplier of the via
//! constraint). The ends obey the corrected natural conditions of Section III.
//!
//! **Computation** ([`solve`]): the unknowns are the free derivatives 0..n-1 at the knots in
//! Hermite form (the continuity of the orders n..2n-2 then follows from optimality), the
//! criterion is a sum of exact per-segment quadratic forms (`hermite`), and the normal
//! equations are one block-tridiagonal SPD band system. The profile of each axis is a
//! `PiecewiseBernstein` (module `profile`).
//!
//! **Optimal passage times** ([`passage_times`]): the criterion's derivative with respect to a
//! passage time is the jump of the segment Hamiltonian,
//! `dJ/dt_k = (-1)^(n-1) x'(t_k) [x^(2n-1)(t_k+) - x^(2n-1)(t_k-)]` (n >= 2), minimised by L-BFGS.

pub(crate) mod hermite;
pub mod passage_times;
pub(crate) mod profile;
pub mod solve;

use crate::boundary::{self, Condition, EndConditions, EndData};
use crate::error::{require_finite, require_positive, CoreError, ErrorKind, Result};
use crate::bernstein::{self, Bernstein};
use crate::numerics::WideFloat;
use crate::profile::{NormalizedProfile, Piecewise};
use crate::request::{self, EffortRequest, NormalizedWeight, Order, Values};
use crate::trajectory::{check_time_map, Axis, Cost, Trajectory};
use solve::{End, EndEntry, EndMatrix, Problem, Solution};
use std::sync::Arc;

/// Largest order with via points (the accuracy contract of docs/accuracy.md is measured to it).
pub const MAX_VIA_ORDER: usize = 16;
/// Largest number of via points of one movement.
pub const MAX_VIA_POINTS: usize = 10_000;

/// `minimum_effort(..., via, via_times)` as plain values.
#[derive(Clone, Debug, PartialEq)]
pub struct ViaRequest {
    /// The movement without via points: positions, boundary states, duration, order
    /// (an integer from 1 to [`MAX_VIA_ORDER`]), start time.
    pub effort: EffortRequest,
    /// The positions to pass through (a number for every axis, or one per axis); `None`
    /// when not given.
    pub via: Option<Vec<Values>>,
    /// Absolute passage times, s; `None`: the optimal ones.
    pub via_times: Option<Vec<f64>>,
}

/// A planned via-point movement.
#[derive(Clone, Debug)]
pub struct ViaPlan {
    /// The planned movement; its cost is the criterion (effort plus penalties).
    pub trajectory: Trajectory,
    /// Whether every position was given as a number (a 1-D movement with scalar outputs).
    pub scalar: bool,
    /// The integer order n.
    pub order: usize,
    /// The via positions, row-major (m, dims): `via[k * dims + d]` for point k on axis d.
    pub via: Vec<f64>,
    /// Absolute passage times, s (as given, or the optimal ones).
    pub via_times: Vec<f64>,
    /// start_time, the passage times, end_time.
    pub segment_boundaries: Vec<f64>,
    /// Whether the passage times were optimised.
    pub optimal_times: bool,
    /// The pivot ratio of the equilibrated optimality system.
    pub condition: f64,
    /// Normalised weights of soft boundary entries by name.
    pub weights: Vec<(String, NormalizedWeight)>,
}

fn invalid_order(request: &EffortRequest) -> CoreError {
    let value = match request.order {
        Order::Real(x) => crate::error::show(x),
        Order::Integer(n) => n.to_string(),
    };
    CoreError::invalid("order", "an integer with via points (a fractional order has no via-point optimum)", value)
}

/// The order of a via request: an integer from 1 to [`MAX_VIA_ORDER`].
fn via_order(request: &EffortRequest) -> Result<usize> {
    match request.order.canonical() {
        Ok(Order::Integer(n)) if n <= MAX_VIA_ORDER => Ok(n),
        Ok(Order::Integer(n)) => Err(CoreError::ill_conditioned("order", format!("at most {MAX_VIA_ORDER} with via points"), n)
            .with_detail("float64 cannot meet the accuracy contract of via-point plans above it (docs/accuracy.md)")),
        Ok(Order::Real(_)) => Err(invalid_order(request)),
        Err(e) => Err(e),
    }
}

/// The via positions, row-major `(m, dims)`: one row per point with one value per axis.
fn via_positions(via: &[Values], dims: Option<usize>) -> Result<Vec<f64>> {
    if via.len() > MAX_VIA_POINTS {
        return Err(CoreError::new(ErrorKind::TooLarge, "via", format!("at most {MAX_VIA_POINTS} positions"), format!("{} positions", via.len())));
    }
    let axes = dims.unwrap_or(1);
    let mut positions = vec![0.0; via.len() * axes];
    for (k, values) in via.iter().enumerate() {
        let numbers: &[f64] = &values.values;
        if numbers.is_empty() || (!values.broadcast && numbers.len() != axes) {
            let requirement = match dims {
                Some(d) => format!("a number or one value per axis of the movement ({d})"),
                None => "a number (start and end are numbers: a 1-D movement)".to_string(),
            };
            return Err(CoreError::invalid(&format!("via[{k}]"), requirement, format!("{} values", numbers.len())));
        }
        if let Some(v) = numbers.iter().find(|v| !crate::numerics::finite(**v)) {
            return Err(CoreError::invalid(&format!("via[{k}]"), "finite", crate::error::show(*v)));
        }
        let row = &mut positions[k * axes..(k + 1) * axes];
        if values.broadcast {
            row.fill(numbers[0]);
        } else {
            crate::numerics::copy_short(row, numbers);
        }
    }
    Ok(positions)
}

/// The normalised knots of given absolute passage times, checked: 0, the normalised passage
/// times, 1.
fn normalized_knots(times: &[f64], count: usize, start_time: f64, duration: f64, end_time: f64) -> Result<Vec<f64>> {
    if times.len() != count {
        return Err(CoreError::invalid("via_times", format!("one time per via point ({count})"), format!("{} times", times.len())));
    }
    let mut previous = start_time;
    let mut normalized = Vec::with_capacity(count + 2);
    normalized.push(0.0);
    for (k, t) in times.iter().enumerate() {
        let name = || format!("via_times[{k}]");
        if !crate::numerics::finite(*t) {
            require_finite(&name(), *t)?;
        }
        if !(*t > start_time && *t < end_time) {
            return Err(CoreError::invalid(&name(), format!("strictly inside the movement ({start_time:?}, {end_time:?}) s"), crate::error::show(*t)));
        }
        if !(*t > previous) {
            return Err(CoreError::invalid(&name(), format!("after via_times[{}] = {previous:?} (strictly increasing)", k - 1), crate::error::show(*t)));
        }
        let s = (t - start_time) / duration;
        let last = normalized[normalized.len() - 1];
        if !(s > last && s < 1.0) {
            return Err(CoreError::ill_conditioned(&name(), "resolvable from the neighbouring passage times in float64", crate::error::show(*t)));
        }
        normalized.push(s);
        previous = *t;
    }
    normalized.push(1.0);
    Ok(normalized)
}

/// The canonical normalised ends: values `T^i x^(i)`, weights `wbar`, a weight of +inf fixed.
fn normalized_ends(ends: &[EndData], n: usize, duration: f64) -> [End; 2] {
    let power = |i: usize| crate::numerics::powi(duration, i as i32);
    let convert = |data: &EndData| {
        let entries = data
            .conditions
            .conditions
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let values: solve::Numbers = data.values[i].iter().map(|v| v * power(i)).collect();
                match c {
                    Condition::Fixed => EndEntry::Fixed(values),
                    Condition::Natural => EndEntry::Natural,
                    Condition::Weighted(w) => {
                        let weight = boundary::normalized_weight(*w, n, i, duration);
                        if weight.is_infinite() {
                            EndEntry::Fixed(values)
                        } else if weight == 0.0 {
                            EndEntry::Natural
                        } else {
                            EndEntry::Weighted { weight, targets: values }
                        }
                    }
                }
            })
            .collect();
        let matrix = data.conditions.matrix.as_ref().map(|m| EndMatrix {
            orders: m.orders.clone(),
            weight: boundary::normalized_matrix_weight(m, n, duration).weight,
            targets: m.orders.iter().zip(&data.matrix_targets).map(|(o, row)| row.iter().map(|v| v * power(*o)).collect()).collect(),
        });
        End { entries, matrix }
    };
    [convert(&ends[0]), convert(&ends[1])]
}

/// Check that the optimum through the `interior` passage times is unique
/// ([`boundary::check_unique_through`]). With n or more distinct passage times it always is
/// (no nonzero polynomial of degree < n has n roots): the ends' structure is not built then.
fn check_unique(problem: &Problem, interior: &[f64]) -> Result<()> {
    if interior.len() >= problem.order {
        return Ok(());
    }
    boundary::check_unique_through(problem.order, &structure(&problem.ends[0]), &structure(&problem.ends[1]), interior)
}

/// The structure of one end for the uniqueness test (normalised weights).
fn structure(end: &End) -> EndConditions {
    EndConditions {
        conditions: end
            .entries
            .iter()
            .map(|e| match e {
                EndEntry::Fixed(_) => Condition::Fixed,
                EndEntry::Natural => Condition::Natural,
                EndEntry::Weighted { weight, .. } => Condition::Weighted(*weight),
            })
            .collect(),
        matrix: end.matrix.as_ref().map(|m| boundary::MatrixWeight { orders: m.orders.clone(), weight: m.weight.clone() }),
    }
}

/// Starting widths of the passage-time optimisation: proportional to the chord lengths
/// between consecutive positions (an end without a fixed or weighted position uses its
/// neighbouring via point), floored at a tenth of their mean.
fn chord_widths(problem: &Problem) -> Vec<f64> {
    if problem.via.is_empty() {
        return vec![1.0];
    }
    let position = |end: &End| match &end.entries[0] {
        EndEntry::Fixed(v) => Some(v.to_vec()),
        EndEntry::Weighted { targets, .. } => Some(targets.to_vec()),
        EndEntry::Natural => None,
    };
    let dims = problem.dims;
    let via: Vec<Vec<f64>> = problem.via.chunks(dims).map(|p| p.to_vec()).collect();
    let mut points: Vec<Vec<f64>> = Vec::with_capacity(via.len() + 2);
    points.push(position(&problem.ends[0]).unwrap_or_else(|| via[0].clone()));
    points.extend(via.iter().cloned());
    points.push(position(&problem.ends[1]).unwrap_or_else(|| via[via.len() - 1].clone()));
    let chords: Vec<f64> =
        points.windows(2).map(|w| w[0].iter().zip(&w[1]).map(|(a, b)| (b - a) * (b - a)).sum::<f64>().sqrt()).collect();
    let mean = chords.iter().sum::<f64>() / chords.len() as f64;
    let floored: Vec<f64> = if mean > 0.0 && mean.is_finite() { chords.iter().map(|c| c.max(0.1 * mean)).collect() } else { vec![1.0; chords.len()] };
    let total: f64 = floored.iter().sum();
    floored.iter().map(|c| c / total).collect()
}

/// Plan a via-point movement: every check, the canonical form, the solve (and the passage
/// times' optimisation when they are not given).
///
/// `via_times`, when given, are one absolute time per via point, strictly increasing and
/// strictly inside the movement. Errors: InvalidArgument (`via`, `via_times`, or the
/// [`EffortRequest`]'s arguments) for values outside their ranges, IllPosed where the entries
/// leave the optimum undetermined, IllConditioned for orders above [`MAX_VIA_ORDER`] or an
/// optimality system whose condition estimate exceeds [`solve::CONDITION_LIMIT`],
/// TooLarge for more than [`MAX_VIA_POINTS`] via points.
pub fn plan_via_points(request: &ViaRequest) -> Result<ViaPlan> {
    let effort = &request.effort;
    let Some(via) = &request.via else {
        return Err(CoreError::invalid("via_times", "None when via is None (passage times need via points)", "a sequence of times"));
    };
    require_positive("duration", effort.duration)?;
    require_finite("start_time", effort.start_time)?;
    let end_time = check_time_map(effort.start_time, effort.duration)?;
    let n = via_order(effort)?;
    let axes = request::axes_of(effort)?;
    let scalar = axes.is_none();
    let dims = axes.unwrap_or(1);
    let positions = via_positions(via, axes)?;
    let given = match &request.via_times {
        Some(times) => Some(normalized_knots(times, via.len(), effort.start_time, effort.duration, end_time)?),
        None => None,
    };
    let (ends, weights) = request::end_data(effort, n, dims)?;
    let problem = Problem {
        order: n,
        dims,
        ends: normalized_ends(&ends, n, effort.duration),
        via: positions,
        segment: hermite::Segment::of_order(n),
    };
    let solution = match given {
        Some(knots) => {
            check_unique(&problem, &knots[1..knots.len() - 1])?;
            problem.solve(knots)?
        }
        None => {
            let initial = chord_widths(&problem);
            let mut interior = Vec::with_capacity(initial.len());
            let mut sum = 0.0;
            for w in &initial[..initial.len() - 1] {
                sum += w;
                interior.push(sum);
            }
            // Uniqueness does not depend on where the distinct passage times are.
            check_unique(&problem, &interior)?;
            passage_times::optimise(&problem, &initial)?
        }
    };
    let trajectory = trajectory_of(&problem, &solution, effort.start_time, effort.duration)?;
    let via_times = match &request.via_times {
        Some(times) => times.clone(),
        None => solution.knots[1..solution.knots.len() - 1].iter().map(|s| effort.start_time + s * effort.duration).collect(),
    };
    let mut segment_boundaries = Vec::with_capacity(via_times.len() + 2);
    segment_boundaries.push(effort.start_time);
    segment_boundaries.extend(&via_times);
    segment_boundaries.push(trajectory.end_time());
    Ok(ViaPlan {
        trajectory,
        scalar,
        order: n,
        via: problem.via,
        via_times,
        segment_boundaries,
        optimal_times: request.via_times.is_none(),
        condition: solution.condition,
        weights,
    })
}

/// Up to this order the Bernstein coefficients, derivative tables and effort of the pieces are computed in
/// float64 (within the accuracy contract with the measured margin of docs/via-points.md);
/// above it in double-double, where the `4^n eps` growth leaves less room.
pub(crate) const FLOAT_TABLE_ORDER: usize = 8;

/// The trajectory of a solution: per axis a piecewise Bernstein profile of
/// `(x_d - x_d(start_time)) / S_d` (S_d the largest Bernstein coefficient), the cost
/// `T^(1-2n)` times the normalised criterion. The Hermite-to-Bernstein map, the derivative
/// tables and the effort (Gram sums of the n-th derivative) are computed in float64 up to
/// [`FLOAT_TABLE_ORDER`], in double-double above (docs/via-points.md). In float64 the cost is
/// deferred ([`deferred_cost`]): the effort is summed from the profiles when it is asked for.
fn trajectory_of(problem: &Problem, solution: &Solution, start_time: f64, duration: f64) -> Result<Trajectory> {
    let n = problem.order;
    let dims = problem.dims;
    let segments = solution.knots.len() - 1;
    let degree = 2 * n - 1;
    let knots = Arc::new(profile::Knots::new(&solution.knots));
    let penalty = solve::penalties(problem, solution);
    if n <= FLOAT_TABLE_ORDER {
        let weights = FloatWeights::of_order(n);
        let pieces = specialise!(n, float_pieces, (solution, dims, weights));
        let axes: smallvec::SmallVec<[Axis; 3]> =
            pieces.iter().enumerate().map(|(d, (_, scale))| Axis { profile: d, offset: solution.value(n, dims, 0, 0, d), scale: *scale }).collect();
        let profiles = pieces.into_iter().map(|(coefficients, scale)| {
            Arc::new(profile::PiecewiseBernstein::from_float(knots.clone(), degree, coefficients, scale)) as Arc<dyn NormalizedProfile>
        });
        let cost = Cost::Deferred { compute: deferred_cost, parameter: penalty.to_bits() };
        return Trajectory::from_iters(start_time, duration, profiles, axes, cost);
    }
    let mut profiles: Vec<Arc<dyn NormalizedProfile>> = Vec::with_capacity(dims);
    let mut axes = Vec::with_capacity(dims);
    let width = degree + 1;
    let mut effort = 0.0;
    for d in 0..dims {
        let offset = solution.value(n, dims, 0, 0, d);
        // The map and the tables in double-double (their binomial weights grow like 4^n).
        let mut raw = vec![0.0; segments * width];
        for (j, b) in raw.chunks_exact_mut(width).enumerate() {
            let (mut start, mut end) = solution.segment_data(n, dims, j, d);
            start[0] -= offset;
            end[0] -= offset;
            b.copy_from_slice(Bernstein::from_endpoint_derivatives(&start, &end).coefficients());
        }
        let scale = raw.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let normalized: Vec<f64> = raw.iter().map(|v| if scale > 0.0 { v / scale } else { *v }).collect();
        let exact: Vec<Bernstein> = normalized.chunks_exact(width).map(|c| Bernstein::new(c.to_vec())).collect();
        for (j, piece) in exact.iter().enumerate() {
            let w = solution.knots[j + 1] - solution.knots[j];
            effort += 0.5 * scale * scale * w.powi(1 - 2 * n as i32) * piece.integral_of_squared_derivative(n);
        }
        axes.push(Axis { profile: d, offset, scale });
        let profile = profile::PiecewiseBernstein::from_tables(knots.clone(), degree, normalized, |k, nu| {
            let piece = &exact[k];
            (piece.scaled_derivative(nu).expect("nu is within the degree").to_vec(), piece.derivative_bound(nu))
        });
        profiles.push(Arc::new(profile));
    }
    let cost = WideFloat::from_f64(duration).powi(1 - 2 * n as i64).mul(WideFloat::from_f64(effort + penalty));
    Trajectory::new(start_time, duration, profiles, axes, cost)
}

/// The cost of a via-point trajectory of float64 pieces: `T^(1-2n)` times the effort of its
/// profiles (`1/2 sum_d S_d^2 sum_k w_k^(1-2n) int_0^1 (P_k^(n))^2 du`, the Gram sums of
/// their row n) plus the normalised boundary penalty whose bits are `penalty`.
fn deferred_cost(trajectory: &Trajectory, penalty: u64) -> WideFloat {
    let mut effort = 0.0;
    let mut order = 0;
    for axis in trajectory.axes() {
        let Some(Piecewise(profile)) = trajectory.profiles()[axis.profile].as_piecewise() else {
            return WideFloat::NAN;
        };
        let (n, axis_effort) = profile.effort();
        order = n;
        effort += axis.scale * axis.scale * axis_effort;
    }
    let normalized = effort + f64::from_bits(penalty);
    WideFloat::from_f64(trajectory.duration()).powi(1 - 2 * order as i64).mul(WideFloat::from_f64(normalized))
}

/// The float64 effort weights of an order n (up to [`FLOAT_TABLE_ORDER`]): the
/// Hermite-to-Bernstein factors `C(r, i) (N-i)!/N!` (`factors[r * n + i]`), the binomials
/// `C(n - 1, j)` of row n and the inverse Gram weights `1 / C(2n - 2, k)`.
pub(crate) struct FloatWeights {
    pub factors: [f64; MAX_VIA_ORDER * MAX_VIA_ORDER],
    pub binomials: [f64; 32],
    pub inverse_wide: [f64; 2 * MAX_VIA_ORDER],
}

impl FloatWeights {
    /// The weights of order n (1 to [`FLOAT_TABLE_ORDER`]), computed once per order.
    pub(crate) fn of_order(n: usize) -> &'static FloatWeights {
        static CACHE: [std::sync::OnceLock<FloatWeights>; FLOAT_TABLE_ORDER + 1] = [const { std::sync::OnceLock::new() }; FLOAT_TABLE_ORDER + 1];
        CACHE[n].get_or_init(|| FloatWeights::new(n))
    }

    fn new(n: usize) -> Self {
        let degree = 2 * n - 1;
        let mut factors = [0.0; MAX_VIA_ORDER * MAX_VIA_ORDER];
        for j in 0..n {
            for i in 0..=j {
                let inverse_falling: f64 = (0..i).map(|r| 1.0 / (degree - r) as f64).product();
                factors[j * n + i] = crate::numerics::binomial(j, i) * inverse_falling;
            }
        }
        let mut inverse_wide = [0.0; 2 * MAX_VIA_ORDER];
        for (inverse, wide) in inverse_wide.iter_mut().zip(bernstein::wide_binomials(n - 1)) {
            *inverse = 1.0 / wide;
        }
        FloatWeights { factors, binomials: bernstein::row_binomials(n), inverse_wide }
    }
}

/// The Bernstein coefficients `b` (2n) of one segment from its scaled Hermite data `start`,
/// `end` (`w^i X^(i)`, i < n) (`n` a constant in each specialised copy).
#[inline(always)]
fn segment_coefficients(n: usize, start: &[f64], end: &[f64], weights: &FloatWeights, b: &mut [f64]) {
    let degree = 2 * n - 1;
    for r in 0..n {
        let (mut first, mut last) = (0.0, 0.0);
        for i in 0..=r {
            let factor = weights.factors[r * n + i];
            first += factor * start[i];
            let term = factor * end[i];
            last += if i % 2 == 1 { -term } else { term };
        }
        b[r] = first;
        b[degree - r] = last;
    }
}

/// [`segment_coefficients`] into `b`, and `(2n - 1) int_0^1 (P^(n))^2 du`, the Gram sum of
/// row n of the segment's float64 derivative table.
#[inline(always)]
fn segment_tables(n: usize, start: &[f64], end: &[f64], weights: &FloatWeights, b: &mut [f64]) -> f64 {
    let width = 2 * n;
    segment_coefficients(n, start, end, weights, b);
    let mut current = [0.0; 2 * MAX_VIA_ORDER];
    current[..width].copy_from_slice(&b[..width]);
    for step in 0..n {
        bernstein::difference_step(&mut current[..width - step]);
    }
    let mut row = [0.0; MAX_VIA_ORDER];
    for i in 0..n {
        row[i] = weights.binomials[i] * current[i];
    }
    bernstein::gram_sum(&row[..n], &weights.inverse_wide)
}

/// The normalised effort `1/2 sum_j w_j^(1-2n) int_0^1 (P_j^(n))^2 du` of every axis of a
/// solution, in float64 from the Bernstein coefficients of the segments (orders up to
/// [`FLOAT_TABLE_ORDER`]): accurate to about `eps |x| / |x^(n)|` relative, where the
/// stiffness form `y^T K y` loses the square of that ratio.
pub(crate) fn float_effort(solution: &Solution, n: usize, dims: usize, weights: &FloatWeights) -> f64 {
    specialise!(n, float_effort_with, (solution, dims, weights))
}

fn float_effort_with<const N: usize>(n: usize, solution: &Solution, dims: usize, weights: &FloatWeights) -> f64 {
    let n = crate::specialised::<N>(n);
    let mut effort = 0.0;
    let mut b = [0.0; 2 * MAX_VIA_ORDER];
    for (j, k) in solution.knots.windows(2).enumerate() {
        let w = k[1] - k[0];
        let mut sum = 0.0;
        for d in 0..dims {
            let (mut start, mut end) = ([0.0; MAX_VIA_ORDER], [0.0; MAX_VIA_ORDER]);
            for i in 0..n {
                let power = crate::numerics::powi(w, i as i32);
                start[i] = power * solution.data[(j * n + i) * dims + d];
                end[i] = power * solution.data[((j + 1) * n + i) * dims + d];
            }
            // The effort does not depend on the offset: positions relative to the segment's start.
            end[0] -= start[0];
            start[0] = 0.0;
            sum += segment_tables(n, &start, &end, weights, &mut b);
        }
        effort += w.powi(1 - 2 * n as i32) * sum;
    }
    0.5 * effort / (2 * n - 1) as f64
}

/// The coefficients and the scale of each axis' pieces ([`float_pieces`]; inline up to three
/// axes).
type Pieces = smallvec::SmallVec<[(Vec<f64>, f64); 3]>;

/// The float64 pieces of every axis (orders up to [`FLOAT_TABLE_ORDER`]; `n` a constant in
/// each specialised copy, see `specialise!`), in one pass over the segments: per axis d the
/// Bernstein coefficients of every piece of `x_d - x_d(0)` (piece after piece, 2n each) and
/// S_d, their largest magnitude (the profile divides them by it).
fn float_pieces<const N: usize>(n: usize, solution: &Solution, dims: usize, weights: &FloatWeights) -> Pieces {
    // (The number of axes a constant for one to three.)
    match dims {
        1 => float_pieces_of::<N, 1>(n, solution, 1, weights),
        2 => float_pieces_of::<N, 2>(n, solution, 2, weights),
        3 => float_pieces_of::<N, 3>(n, solution, 3, weights),
        _ => float_pieces_of::<N, 0>(n, solution, dims, weights),
    }
}

/// [`float_pieces`] for `D` axes (0: any `dims`).
#[inline(always)]
fn float_pieces_of<const N: usize, const D: usize>(n: usize, solution: &Solution, dims: usize, weights: &FloatWeights) -> Pieces {
    let n = crate::specialised::<N>(n);
    let dims = crate::specialised::<D>(dims);
    let width = 2 * n;
    let segments = solution.knots.len() - 1;
    let data = &solution.data;
    let mut pieces: Pieces = (0..dims).map(|_| (vec![0.0; segments * width], 0.0)).collect();
    for (j, k) in solution.knots.windows(2).enumerate() {
        let w = k[1] - k[0];
        let mut powers = [0.0; MAX_VIA_ORDER];
        for (i, power) in powers.iter_mut().enumerate().take(n) {
            *power = crate::numerics::powi(w, i as i32);
        }
        let (start_data, end_data) = (&data[j * n * dims..][..n * dims], &data[(j + 1) * n * dims..][..n * dims]);
        for (d, (coefficients, largest)) in pieces.iter_mut().enumerate() {
            // The scaled Hermite data w^i X^(i) at both ends, relative to the offset x_d(0).
            let mut start = [0.0; MAX_VIA_ORDER];
            let mut end = [0.0; MAX_VIA_ORDER];
            for i in 0..n {
                start[i] = powers[i] * start_data[i * dims + d];
                end[i] = powers[i] * end_data[i * dims + d];
            }
            start[0] -= data[d];
            end[0] -= data[d];
            let b = &mut coefficients[j * width..(j + 1) * width];
            segment_coefficients(n, &start, &end, weights, b);
            // The segment's largest magnitude, then the running one, by comparisons (which
            // drop a NaN, as `f64::max` does: the profile's bounds catch it).
            let segment_largest = b.iter().fold(0.0f64, |m, v| if v.abs() > m { v.abs() } else { m });
            *largest = if segment_largest > *largest { segment_largest } else { *largest };
        }
    }
    pieces
}

#[cfg(test)]
mod tests;

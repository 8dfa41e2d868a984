//! The canonical form of a minimum-effort request (paper Sections II and III) and its one
//! entry point, [`plan_minimum_effort`].
//!
//! Every front-end converts its arguments to an [`EffortRequest`] (plain values, no checks) and
//! calls [`plan_minimum_effort`], which checks everything, normalises the boundary entries once
//! (scalars broadcast to every axis, missing derivatives at rest, weights to their normalised
//! form `wbar_i = w_i T^(2n-1-2i)`) and dispatches to the model: rest to rest (Bernstein
//! coefficients n zeros and n ones), arbitrary boundary states (eq. 5), the fractional profile
//! `I_s(a, a)`, or the boundary-condition solver of criterion (26) when some entry is natural or
//! weighted.

use crate::boundary::{self, Condition, EndConditions, EndData, Formulation, MatrixWeight, Side};
use crate::error::{require_finite, require_positive, CoreError, ErrorKind, Result};
use crate::minimum_effort::{self, Movement, MAX_ORDER};
use crate::trajectory::Trajectory;
use smallvec::SmallVec;

/// A position or derivative: one number for every axis (`broadcast`, a scalar as given) or one
/// number per axis.
#[derive(Clone, Debug, PartialEq)]
pub struct Values {
    /// The numbers (one, when broadcast).
    pub values: SmallVec<[f64; 3]>,
    /// Whether the single number applies to every axis.
    pub broadcast: bool,
}

impl Values {
    /// One number for every axis.
    pub fn scalar(value: f64) -> Values {
        Values { values: SmallVec::from_buf_and_len([value, 0.0, 0.0], 1), broadcast: true }
    }

    /// One number per axis.
    pub fn vector(values: &[f64]) -> Values {
        // Up to three numbers without a call to `memcpy` (it costs more than the copy).
        let values = match *values {
            [x] => SmallVec::from_buf_and_len([x, 0.0, 0.0], 1),
            [x, y] => SmallVec::from_buf_and_len([x, y, 0.0], 2),
            [x, y, z] => SmallVec::from_buf([x, y, z]),
            _ => SmallVec::from_slice(values),
        };
        Values { values, broadcast: false }
    }

    /// The value on axis `d` (the single value when broadcast).
    ///
    /// (Crate-private: indexes like a slice; the planners check [`Values`] before they read
    /// them.)
    pub(crate) fn on_axis(&self, d: usize) -> f64 {
        if self.broadcast {
            self.values[0]
        } else {
            self.values[d]
        }
    }

    /// Check that the values are a non-empty list of finite numbers.
    pub fn check_finite(&self, argument: &str) -> Result<()> {
        self.check(argument, "position")
    }

    #[inline(always)]
    fn check(&self, argument: &str, what: &str) -> Result<()> {
        if !self.values.is_empty() && self.values.iter().all(|v| v.is_finite()) {
            return Ok(());
        }
        self.failure(argument, what)
    }

    #[cold]
    #[inline(never)]
    fn failure(&self, argument: &str, what: &str) -> Result<()> {
        if self.values.is_empty() {
            return Err(CoreError::invalid(argument, "a number or a non-empty vector of numbers", "an empty vector"));
        }
        if let Some(v) = self.values.iter().find(|v| !v.is_finite()) {
            let shown = if self.broadcast { crate::error::show(*v) } else { format!("{:?}", self.values.as_slice()) };
            return Err(CoreError::invalid(argument, "finite", shown).with_detail(format!("every {what} must be a finite number")));
        }
        Ok(())
    }
}

/// How the weight of a soft entry is given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Weight {
    /// The physical weight w (units such that the penalty adds to the effort).
    Physical(f64),
    /// The dimensionless `wbar_i = w_i T^(2n-1-2i)`.
    Normalized(f64),
}

impl Weight {
    /// The number as given.
    pub fn value(self) -> f64 {
        match self {
            Weight::Physical(w) | Weight::Normalized(w) => w,
        }
    }

    /// Check that the weight is >= 0 (inf allowed, NaN not).
    pub fn check(self, argument: &str) -> Result<Weight> {
        if self.value() >= 0.0 {
            Ok(self)
        } else {
            Err(CoreError::invalid(argument, ">= 0 (0 = natural, inf = fixed)", crate::error::show(self.value())))
        }
    }

    /// The (physical, normalised) pair for derivative `derivative` of a problem of order `order`.
    /// Fails (IllConditioned) when the conversion overflows or underflows float64.
    pub fn both(self, argument: &str, order: usize, derivative: usize, duration: f64) -> Result<(f64, f64)> {
        let (physical, normalized) = match self {
            Weight::Physical(w) => (w, boundary::normalized_weight(w, order, derivative, duration)),
            Weight::Normalized(wbar) => (boundary::physical_weight(wbar, order, derivative, duration), wbar),
        };
        let given = self.value();
        let broken = |x: f64| x.is_nan() || (x.is_infinite() && given.is_finite()) || (x == 0.0 && given != 0.0);
        if broken(physical) || broken(normalized) {
            return Err(CoreError::ill_conditioned(
                argument,
                "a weight whose normalised form w T^(2n-1-2i) is a finite nonzero float64",
                given,
            )
            .with_detail(format!("with order {order} and duration {duration} s it is {normalized:e} (physical {physical:e})")));
        }
        Ok((physical, normalized))
    }
}

/// One boundary entry (one derivative order at one end) as given.
#[derive(Clone, Debug, PartialEq)]
pub enum Entry {
    /// A hard condition: the derivative equals this value.
    Value(Values),
    /// Free, settled by the optimisation.
    Natural,
    /// The soft penalty `1/2 weight (x^(i) - target)^2` of criterion (26).
    Weighted {
        /// The value the penalty pulls the derivative towards.
        target: Values,
        /// The weight (>= 0; 0 is natural, +inf is fixed).
        weight: Weight,
    },
}

/// A matrix weight over several orders at one end: penalty
/// `1/2 (x_S - targets)^T W (x_S - targets)`.
#[derive(Clone, Debug, PartialEq)]
pub struct WeightedState {
    /// Distinct derivative orders of the rows (0 = position).
    pub orders: Vec<usize>,
    /// One target per order (a number for every axis, or one per axis).
    pub targets: Vec<Values>,
    /// Row-major k x k matrix, physical or normalised.
    pub matrix: Vec<f64>,
    /// Whether `matrix` is the normalised `Wbar_ij = W_ij T^(2n-1-i-j)`.
    pub normalized: bool,
}

/// The derivatives 1..n-1 at one end.
#[derive(Clone, Debug, PartialEq)]
pub enum State {
    /// Every derivative zero.
    AtRest,
    /// Derivatives 1, 2, ... in order; missing trailing ones are zero.
    Entries(Vec<Entry>),
    /// Every derivative natural except the penalty of the matrix weight.
    Matrix(WeightedState),
}

/// The order of the criterion: an integer, or a real number (the fractional profile).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Order {
    /// An integer order n >= 1 (n = 3: minimum jerk).
    Integer(usize),
    /// A real order a >= 1: the fractional profile `I_s(a, a)` (an integral value is the
    /// integer order).
    Real(f64),
}

impl Order {
    /// The canonical order: an integral real becomes an integer; checked against 1..MAX_ORDER.
    #[inline(always)]
    pub fn canonical(self) -> Result<Order> {
        match self {
            Order::Integer(n) if (1..=MAX_ORDER).contains(&n) => Ok(self),
            Order::Real(x) if x.is_finite() && (1.0..=MAX_ORDER as f64).contains(&x) => {
                Ok(if x.fract() == 0.0 { Order::Integer(x as usize) } else { self })
            }
            _ => self.refused(),
        }
    }

    /// The error of an order outside 1..MAX_ORDER.
    #[cold]
    #[inline(never)]
    fn refused(self) -> Result<Order> {
        match self {
            Order::Integer(n) => minimum_effort::require_order(n).map(Order::Integer),
            Order::Real(x) => Err(CoreError::invalid("order", format!("a number from 1 to {MAX_ORDER}"), crate::error::show(x))),
        }
    }
}

/// `minimum_effort(start, end, duration, order, initial, final, start_time)` as plain values.
#[derive(Clone, Debug, PartialEq)]
pub struct EffortRequest {
    /// The position at the start: a value, natural, or weighted.
    pub start: Entry,
    /// The position at the end: a value, natural, or weighted.
    pub end: Entry,
    /// Movement time T, s.
    pub duration: f64,
    /// The order n of the criterion `1/2 int (x^(n))^2 dt`, integer or real.
    pub order: Order,
    /// The derivatives 1..n-1 at the start.
    pub initial: State,
    /// The derivatives 1..n-1 at the end.
    pub final_: State,
    /// Time of the start, s.
    pub start_time: f64,
}

/// A normalised weight reported by a plan with soft entries.
#[derive(Clone, Debug, PartialEq)]
pub enum NormalizedWeight {
    /// `wbar_i` of one entry.
    Entry(f64),
    /// `Wbar` of a matrix weight, row-major k x k.
    Matrix {
        /// The number k of orders of the matrix.
        size: usize,
        /// Row-major k x k values.
        values: Vec<f64>,
    },
}

/// Which model a minimum-effort plan is.
#[derive(Clone, Debug, PartialEq)]
pub enum EffortKind {
    /// Rest to rest, integer order: `I_s(n, n)`.
    RestToRest,
    /// Arbitrary (hard) boundary states, eq. 5.
    BoundaryStates,
    /// The fractional profile `I_s(a, a)` of a real order.
    Fractional,
    /// Natural or weighted entries: criterion (26).
    Conditions {
        /// The least-squares formulation that solved the plan.
        formulation: Formulation,
        /// Its condition estimate (at most [`boundary::CONDITION_LIMIT`]).
        condition: f64,
        /// Normalised weights by entry name (`"initial[1]"`, `"final.weight_matrix"`, ...).
        weights: Vec<(String, NormalizedWeight)>,
    },
}

/// A planned minimum-effort movement.
#[derive(Clone, Debug)]
pub struct EffortPlan {
    /// The planned movement; its cost is the criterion's value in physical units (effort
    /// plus penalties; for a fractional order the weighted-velocity criterion that
    /// `I_s(a, a)` minimises, see [`minimum_effort::fractional`]).
    pub trajectory: Trajectory,
    /// Whether every position was given as a number (a 1-D movement with scalar outputs).
    pub scalar: bool,
    /// The canonical order.
    pub order: Order,
    /// Which model planned it, with the model's data.
    pub kind: EffortKind,
}

fn entry_of(state: &State, i: usize) -> Option<&Entry> {
    match state {
        State::Entries(entries) => entries.get(i),
        _ => None,
    }
}

/// The number of axes implied by the entries (None when every entry is a number for every
/// axis), checking that the vectors agree.
pub(crate) fn axes_of(request: &EffortRequest) -> Result<Option<usize>> {
    // Names are formatted only for an error.
    let mut dims: Option<(usize, Side, usize, &str)> = None;
    let mut see = |side: Side, i: usize, suffix: &'static str, values: &Values| -> Result<()> {
        if values.broadcast {
            return Ok(());
        }
        match dims {
            None => dims = Some((values.values.len(), side, i, suffix)),
            Some((d, first_side, first_i, first_suffix)) if d != values.values.len() => {
                let base = |side: Side, i: usize| if i == usize::MAX { side.state_name().to_string() } else { side.entry_name(i) };
                let name = format!("{}{suffix}", base(side, i));
                let first = format!("{}{first_suffix}", base(first_side, first_i));
                return Err(CoreError::invalid(
                    &name,
                    format!("a number or one value per axis ({d}), as many axes as {first} ({d})"),
                    format!("{} values", values.values.len()),
                ));
            }
            _ => {}
        }
        Ok(())
    };
    for (side, position, state) in [(Side::Start, &request.start, &request.initial), (Side::End, &request.end, &request.final_)] {
        let listed: &[Entry] = match state {
            State::Entries(list) => list,
            _ => &[],
        };
        for (i, entry) in std::iter::once(position).chain(listed.iter()).enumerate() {
            match entry {
                Entry::Value(values) => see(side, i, "", values)?,
                Entry::Weighted { target, .. } => see(side, i, ".target", target)?,
                Entry::Natural => {}
            }
        }
        if let State::Matrix(m) = state {
            for target in &m.targets {
                see(side, usize::MAX, ".targets", target)?;
            }
        }
    }
    Ok(dims.map(|(d, ..)| d))
}

fn uses_conditions(request: &EffortRequest) -> bool {
    let soft = |e: &Entry| !matches!(e, Entry::Value(_));
    soft(&request.start)
        || soft(&request.end)
        || [&request.initial, &request.final_].into_iter().any(|s| match s {
            State::AtRest => false,
            State::Entries(list) => list.iter().any(soft),
            State::Matrix(_) => true,
        })
}

/// The hard derivatives 1..k of one end as rows of one value per axis.
fn state_rows(name: &str, state: &State, order_limit: usize, dims: usize) -> Result<Vec<Vec<f64>>> {
    let State::Entries(list) = state else { return Ok(Vec::new()) };
    if list.len() > order_limit {
        return Err(CoreError::invalid(
            name,
            format!("at most order - 1 = {order_limit} derivatives (1..{order_limit})"),
            format!("{} entries", list.len()),
        ));
    }
    list.iter()
        .enumerate()
        .map(|(i, entry)| match entry {
            Entry::Value(values) => {
                values.check(&format!("{name}[{i}]"), "value")?;
                Ok((0..dims).map(|d| values.on_axis(d)).collect())
            }
            _ => unreachable!("soft entries take the boundary-condition path"),
        })
        .collect()
}

/// Plan a minimum-effort movement: every check, every canonical form, the dispatch (see the
/// module documentation).
///
/// Errors name the argument as the public API spells it (`"duration"`, `"initial[1].weight"`,
/// ...): InvalidArgument for a value outside its documented range (a duration that is not
/// positive and finite, an order outside 1..=[`MAX_ORDER`], axes that disagree, a fractional
/// order with boundary states or conditions), IllPosed for natural and weighted entries that
/// leave the optimum undetermined (docs/corrections.md, point 2), IllConditioned where float64
/// cannot meet the accuracy contract (docs/accuracy.md).
#[inline]
pub fn plan_minimum_effort(request: &EffortRequest) -> Result<EffortPlan> {
    require_positive("duration", request.duration)?;
    require_finite("start_time", request.start_time)?;
    let order = request.order.canonical()?;
    if let (Entry::Value(a), Entry::Value(b), State::AtRest, State::AtRest) =
        (&request.start, &request.end, &request.initial, &request.final_)
    {
        // Rest to rest with positions only (the common call): the same checks, fewer steps.
        if a.broadcast && b.broadcast {
            // Two numbers: a 1-D movement, positions checked as by `positions`, no copies.
            a.check("start", "position")?;
            b.check("end", "position")?;
            let (start, end) = (std::slice::from_ref(&a.values[0]), std::slice::from_ref(&b.values[0]));
            return checked_rest_to_rest(start, end, request.duration, order, request.start_time, true);
        }
        let (start, end, scalar) = positions(a, b)?;
        return checked_rest_to_rest(&start, &end, request.duration, order, request.start_time, scalar);
    }
    plan_general(request, order)
}

/// Plan the rest-to-rest movement from `start` to `end` (one number per axis, the same number
/// of axes) in `duration` s, starting at `start_time`: [`plan_minimum_effort`] of a request
/// with these positions and no boundary entries, with the same checks and errors, for
/// front-ends whose positions are plain arrays (no [`EffortRequest`] to build and drop). The
/// plan's `scalar` is true for one axis.
#[inline(always)]
pub fn plan_rest_to_rest(start: &[f64], end: &[f64], duration: f64, order: Order, start_time: f64) -> Result<EffortPlan> {
    require_positive("duration", duration)?;
    require_finite("start_time", start_time)?;
    let order = order.canonical()?;
    check_position_slice("start", start)?;
    check_position_slice("end", end)?;
    if start.len() != end.len() {
        return Err(CoreError::invalid(
            "end",
            format!("a position with as many axes as start ({})", start.len()),
            format!("{} axes", end.len()),
        ));
    }
    checked_rest_to_rest(start, end, duration, order, start_time, start.len() == 1)
}

/// A position given as a slice: non-empty, finite (the errors of [`Values::check_finite`], a
/// single number shown as a number).
#[inline(always)]
fn check_position_slice(argument: &str, values: &[f64]) -> Result<()> {
    if !values.is_empty() && values.iter().all(|v| v.is_finite()) {
        return Ok(());
    }
    Values { values: SmallVec::from_slice(values), broadcast: values.len() == 1 }.failure(argument, "position")
}

/// The rest-to-rest plan of checked positions (non-empty, as many axes, finite), duration,
/// start time and canonical order.
#[inline(always)]
fn checked_rest_to_rest(start: &[f64], end: &[f64], duration: f64, order: Order, start_time: f64, scalar: bool) -> Result<EffortPlan> {
    let movement = Movement { start, end, start_time, duration };
    let (trajectory, kind) = match order {
        Order::Integer(n) => (minimum_effort::rest_to_rest_of_checked(movement, n)?, EffortKind::RestToRest),
        Order::Real(x) => (minimum_effort::fractional(movement, x)?, EffortKind::Fractional),
    };
    Ok(EffortPlan { trajectory, scalar, order, kind })
}

/// Every request that is not rest to rest with positions only.
#[inline(never)]
fn plan_general(request: &EffortRequest, order: Order) -> Result<EffortPlan> {
    let axes = axes_of(request)?;
    let scalar = axes.is_none();
    let dims = axes.unwrap_or(1);
    if uses_conditions(request) {
        let Order::Integer(n) = order else {
            return Err(CoreError::invalid(
                "order",
                "an integer for natural or weighted boundary conditions",
                match request.order {
                    Order::Real(x) => x,
                    Order::Integer(n) => n as f64,
                },
            ));
        };
        return plan_conditions(request, n, dims, scalar);
    }
    let position = |entry: &Entry, name: &str| -> Result<SmallVec<[f64; 3]>> {
        let Entry::Value(values) = entry else { unreachable!() };
        values.check(name, "position")?;
        Ok((0..dims).map(|d| values.on_axis(d)).collect())
    };
    let start = position(&request.start, "start")?;
    let end = position(&request.end, "end")?;
    let movement = Movement { start: &start, end: &end, start_time: request.start_time, duration: request.duration };
    match order {
        Order::Real(a) => {
            let limit = a.ceil() as usize - 1;
            for (name, state) in [("initial", &request.initial), ("final", &request.final_)] {
                let rows = state_rows(name, state, limit, dims)?;
                if rows.iter().flatten().any(|v| *v != 0.0) {
                    return Err(CoreError::invalid(name, "None (at rest) for a non-integer order", "a non-rest state")
                        .with_detail(format!("only integer orders take boundary states; order is {a}")));
                }
            }
            let trajectory = minimum_effort::fractional(movement, a)?;
            Ok(EffortPlan { trajectory, scalar, order, kind: EffortKind::Fractional })
        }
        Order::Integer(n) => {
            let initial = state_rows("initial", &request.initial, n - 1, dims)?;
            let final_ = state_rows("final", &request.final_, n - 1, dims)?;
            if initial.iter().chain(&final_).flatten().all(|v| *v == 0.0) {
                let trajectory = minimum_effort::rest_to_rest(movement, n)?;
                return Ok(EffortPlan { trajectory, scalar, order, kind: EffortKind::RestToRest });
            }
            let trajectory = minimum_effort::with_boundary_states(movement, n, &initial, &final_)?;
            Ok(EffortPlan { trajectory, scalar, order, kind: EffortKind::BoundaryStates })
        }
    }
}

/// The checked canonical data of both ends (a condition and a value per axis for every order
/// 0..n-1, matrix weights) and the normalised weights to report: the boundary-condition and
/// the via-point paths share it.
pub(crate) fn end_data(request: &EffortRequest, n: usize, dims: usize) -> Result<(Vec<EndData>, Vec<(String, NormalizedWeight)>)> {
    let duration = request.duration;
    let mut weights = Vec::new();
    let mut ends = Vec::with_capacity(2);
    for (side, position, state) in [(Side::Start, &request.start, &request.initial), (Side::End, &request.end, &request.final_)] {
        let state_name = side.state_name();
        if let State::Entries(list) = state {
            if list.len() > n - 1 {
                return Err(CoreError::invalid(
                    state_name,
                    format!("at most order - 1 = {} derivatives (1..{})", n - 1, n - 1),
                    format!("{} entries", list.len()),
                ));
            }
        }
        let mut conditions = Vec::with_capacity(n);
        let mut values = Vec::with_capacity(n);
        for i in 0..n {
            // Entry names are formatted only for errors and reported weights.
            let rename = |suffix: &'static str| move |e: CoreError| CoreError { argument: format!("{}{suffix}", side.entry_name(i)), ..e };
            let rest = Entry::Value(Values::scalar(0.0));
            let entry = if i == 0 {
                position
            } else if matches!(state, State::Matrix(_)) {
                &Entry::Natural
            } else {
                entry_of(state, i - 1).unwrap_or(&rest)
            };
            match entry {
                Entry::Value(v) => {
                    v.check("", if i == 0 { "position" } else { "value" }).map_err(rename(""))?;
                    conditions.push(Condition::Fixed);
                    values.push((0..dims).map(|d| v.on_axis(d)).collect());
                }
                Entry::Natural => {
                    conditions.push(Condition::Natural);
                    values.push(smallvec::smallvec![0.0; dims]);
                }
                Entry::Weighted { target, weight } => {
                    target.check("", "target").map_err(rename(".target"))?;
                    weight.check("").map_err(rename(".weight"))?;
                    let (physical, normalized) = weight.both("", n, i, duration).map_err(rename(".weight"))?;
                    weights.push((side.entry_name(i), NormalizedWeight::Entry(normalized)));
                    conditions.push(Condition::Weighted(physical));
                    values.push((0..dims).map(|d| target.on_axis(d)).collect());
                }
            }
        }
        let (matrix, matrix_targets) = match state {
            State::Matrix(m) => {
                let (physical, normalized) = matrix_weights(side, m, n, duration)?;
                if m.targets.len() != m.orders.len() {
                    return Err(CoreError::invalid(
                        &format!("{state_name}.targets"),
                        format!("one target per order of {:?}", m.orders),
                        format!("{} targets", m.targets.len()),
                    ));
                }
                for target in &m.targets {
                    target.check(&format!("{state_name}.targets"), "target")?;
                }
                weights.push((format!("{state_name}.weight_matrix"), NormalizedWeight::Matrix { size: m.orders.len(), values: normalized }));
                let targets = m.targets.iter().map(|t| (0..dims).map(|d| t.on_axis(d)).collect()).collect();
                (Some(MatrixWeight { orders: m.orders.clone(), weight: physical }), targets)
            }
            _ => (None, Vec::new()),
        };
        ends.push(EndData { conditions: EndConditions { conditions, matrix }, values, matrix_targets });
    }
    Ok((ends, weights))
}

/// The boundary-condition path: natural, weighted and matrix-weighted entries (criterion 26).
#[inline(never)]
fn plan_conditions(request: &EffortRequest, n: usize, dims: usize, scalar: bool) -> Result<EffortPlan> {
    let duration = request.duration;
    let (ends, weights) = end_data(request, n, dims)?;
    let plan = if dims == 1 && ends.iter().all(|e| e.conditions.matrix.is_none()) {
        // One axis, no matrix weight: the entry with the cached per-structure kernel.
        let mut kinds = Vec::with_capacity(2 * n);
        let mut physical = Vec::with_capacity(2 * n);
        let mut values = Vec::with_capacity(2 * n);
        for end in &ends {
            for (condition, value) in end.conditions.conditions.iter().zip(&end.values) {
                let (kind, weight) = match condition {
                    Condition::Fixed => (boundary::Kind::Fixed, 0.0),
                    Condition::Natural => (boundary::Kind::Natural, 0.0),
                    Condition::Weighted(w) => (boundary::Kind::Weighted, *w),
                };
                kinds.push(kind);
                physical.push(weight);
                values.push(value[0]);
            }
        }
        boundary::plan_scalar(n, request.start_time, duration, &kinds, &physical, &values)?
    } else {
        boundary::plan(n, request.start_time, duration, &ends[0], &ends[1])?
    };
    Ok(EffortPlan {
        trajectory: plan.trajectory,
        scalar,
        order: Order::Integer(n),
        kind: EffortKind::Conditions { formulation: plan.formulation, condition: plan.condition, weights },
    })
}

/// The (physical, normalised) matrices of a matrix weight, checked (orders, shape,
/// symmetry, semi-definiteness) and finite after the conversion.
fn matrix_weights(side: Side, state: &WeightedState, n: usize, duration: f64) -> Result<(Vec<f64>, Vec<f64>)> {
    let given = MatrixWeight { orders: state.orders.clone(), weight: state.matrix.clone() };
    let checked = boundary::check_matrix_weight(side, &given, n)?;
    let k = checked.orders.len();
    let mut converted = checked.weight.clone();
    for r in 0..k {
        for c in 0..k {
            let exponent = 2 * n as i32 - 1 - checked.orders[r] as i32 - checked.orders[c] as i32;
            let factor = duration.powi(if state.normalized { -exponent } else { exponent });
            converted[r * k + c] *= factor;
        }
    }
    if converted.iter().any(|v| !v.is_finite()) {
        return Err(CoreError::new(
            ErrorKind::IllConditioned,
            &format!("{}.weight_matrix", side.state_name()),
            "a matrix whose normalised form W_ij T^(2n-1-i-j) is finite in float64",
            "a matrix that overflows",
        )
        .with_detail("use a duration or weights of moderate size"));
    }
    Ok(if state.normalized { (converted, checked.weight) } else { (checked.weight, converted) })
}

/// Start and end positions of a straight-line movement with their axes matched: a number is
/// broadcast to the other's axes. Returns (start, end, scalar) with `scalar` true when both
/// were numbers (a 1-D movement with scalar outputs).
#[inline(always)]
pub fn positions(start: &Values, end: &Values) -> Result<(SmallVec<[f64; 3]>, SmallVec<[f64; 3]>, bool)> {
    start.check("start", "position")?;
    end.check("end", "position")?;
    if start.broadcast && end.broadcast {
        // A 1-D movement given by two numbers (the common call).
        let one = |v: &Values| SmallVec::from_buf_and_len([v.values[0], 0.0, 0.0], 1);
        return Ok((one(start), one(end), true));
    }
    spread_positions(start, end)
}

/// [`positions`] of vectors (and a number broadcast to a vector's axes).
#[inline(never)]
fn spread_positions(start: &Values, end: &Values) -> Result<(SmallVec<[f64; 3]>, SmallVec<[f64; 3]>, bool)> {
    let dims = match (start.broadcast, end.broadcast) {
        (true, true) => 1,
        (false, true) => start.values.len(),
        (true, false) => end.values.len(),
        (false, false) => {
            if start.values.len() != end.values.len() {
                return Err(CoreError::invalid(
                    "end",
                    format!("a position with as many axes as start ({})", start.values.len()),
                    format!("{} axes", end.values.len()),
                ));
            }
            start.values.len()
        }
    };
    let spread = |v: &Values| (0..dims).map(|d| v.on_axis(d)).collect();
    Ok((spread(start), spread(end), start.broadcast && end.broadcast))
}

/// An integer order >= 1 for models without fractional orders (an integral real is accepted).
pub fn integer_order(order: Order, model: &str) -> Result<usize> {
    match order {
        Order::Integer(n) if n >= 1 => Ok(n),
        Order::Real(x) if x.is_finite() && x >= 1.0 && x.fract() == 0.0 && x <= 1e9 => Ok(x as usize),
        Order::Real(x) if x.is_finite() && x >= 1.0 && x.fract() == 0.0 => {
            Err(CoreError::ill_conditioned("order", format!("an order within the accuracy contract of the {model} model"), crate::error::show(x)))
        }
        Order::Integer(n) => Err(CoreError::invalid("order", "an integer >= 1", n)),
        Order::Real(x) => Err(CoreError::invalid("order", format!("an integer >= 1 (the {model} model has no fractional order)"), x)),
    }
}

/// The values of a per-axis parameter (a bound, say): one number for every axis or one per
/// axis of a movement with `dims` axes.
pub fn per_axis(argument: &str, values: &Values, dims: usize) -> Result<SmallVec<[f64; 3]>> {
    if values.values.is_empty() || (!values.broadcast && values.values.len() != dims) {
        return Err(CoreError::invalid(argument, format!("a number or one value per axis ({dims})"), format!("{} values", values.values.len())));
    }
    Ok((0..dims).map(|d| values.on_axis(d)).collect())
}

/// A planned minimum-time movement: the trajectory, its order, and the bound and control
/// magnitude per axis (the switching fractions follow from the order).
#[derive(Clone, Debug)]
pub struct MinimumTimePlan {
    /// The planned movement (its cost is NaN: the model minimises the duration).
    pub trajectory: Trajectory,
    /// Whether both positions were given as numbers (a 1-D movement with scalar outputs).
    pub scalar: bool,
    /// The integer order n (the bound is on |x^(n)|).
    pub order: usize,
    /// The bound U of each axis, units/s^n: the given one, or the smallest achieving the
    /// given duration.
    pub max_control: SmallVec<[f64; 3]>,
    /// |x^(n)| of each axis on every interval (equal to `max_control` on the slowest axis).
    pub control_magnitude: SmallVec<[f64; 3]>,
}

/// `minimum_time(start, end, order, max_control, duration, start_time)`: exactly one of the
/// bound and the duration is given (the other is `None`). Positions in any unit, the bound in
/// that unit per s^n (one number for every axis or one per axis), times in s.
///
/// Errors: InvalidArgument for both or neither of `max_control` and `duration`, a
/// non-integer or zero order, positions that are not finite or do not move; IllConditioned
/// for orders above [`minimum_time::MAX_ORDER`](crate::minimum_time::MAX_ORDER).
pub fn plan_minimum_time(
    start: &Values,
    end: &Values,
    order: Order,
    max_control: Option<&Values>,
    duration: Option<f64>,
    start_time: f64,
) -> Result<MinimumTimePlan> {
    use crate::minimum_time::{self, Limit};
    let n = integer_order(order, "minimum-time")?;
    let (start, end, scalar) = positions(start, end)?;
    let exactly_one = "given, or else duration (exactly one of them)";
    match (max_control, duration) {
        (Some(bound), None) => {
            let bounds = per_axis("max_control", bound, start.len())?;
            if start.len() == 1 {
                let trajectory = minimum_time::plan_scalar(start[0], end[0], start_time, n, bounds[0])?;
                return Ok(MinimumTimePlan { trajectory, scalar, order: n, max_control: bounds.clone(), control_magnitude: bounds });
            }
            let planned = minimum_time::plan(&start, &end, start_time, n, Limit::MaxControl(&bounds))?;
            Ok(MinimumTimePlan {
                trajectory: planned.trajectory,
                scalar,
                order: n,
                max_control: SmallVec::from_vec(planned.max_control),
                control_magnitude: SmallVec::from_vec(planned.control_magnitude),
            })
        }
        (None, Some(duration)) => {
            let planned = minimum_time::plan(&start, &end, start_time, n, Limit::Duration(duration))?;
            Ok(MinimumTimePlan {
                trajectory: planned.trajectory,
                scalar,
                order: n,
                max_control: SmallVec::from_vec(planned.max_control),
                control_magnitude: SmallVec::from_vec(planned.control_magnitude),
            })
        }
        (Some(_), Some(_)) => Err(CoreError::invalid("max_control", exactly_one, "both")),
        (None, None) => Err(CoreError::invalid("max_control", exactly_one, "neither")),
    }
}

//! Boundary entries and their canonical form: the kind of each entry (fixed, natural,
//! weighted), matrix weights, normalised weights, and the checks of each.

use super::*;

/// How one boundary entry (one derivative order at one end) is treated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Condition {
    /// A hard ("essential") condition: the derivative equals its value.
    Fixed,
    /// Free, settled by the optimisation (eqs. 19-23, corrected).
    Natural,
    /// A soft condition: the penalty `1/2 weight (x^(i) - target)^2` joins the criterion (26).
    /// `weight` >= 0; 0 is natural, +inf is fixed.
    Weighted(f64),
}

/// The two ends of the movement.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Side {
    /// The start of the movement (s = 0): position `start`, derivatives `initial`.
    Start,
    /// The end of the movement (s = 1): position `end`, derivatives `final`.
    End,
}

impl Side {
    /// The public name of the entry of order `order` at this end (`start`, `initial[0]`, ...).
    pub fn entry_name(self, order: usize) -> String {
        match (self, order) {
            (Side::Start, 0) => "start".to_string(),
            (Side::End, 0) => "end".to_string(),
            (Side::Start, i) => format!("initial[{}]", i - 1),
            (Side::End, i) => format!("final[{}]", i - 1),
        }
    }

    /// The public name of the boundary state of this end (`initial` or `final`).
    pub fn state_name(self) -> &'static str {
        match self {
            Side::Start => "initial",
            Side::End => "final",
        }
    }

    pub(super) fn words(self) -> &'static str {
        match self {
            Side::Start => "at the start",
            Side::End => "at the end",
        }
    }
}

/// A word for the derivative of order i.
pub fn derivative_word(order: usize) -> String {
    const NAMES: [&str; 7] = ["position", "velocity", "acceleration", "jerk", "snap", "crackle", "pop"];
    NAMES.get(order).map(|s| s.to_string()).unwrap_or_else(|| format!("derivative {order}"))
}

/// A symmetric positive semi-definite weight matrix over a set of orders at one end:
/// penalty `1/2 (x_S - target_S)^T W (x_S - target_S)` with `x_S` the derivatives of the
/// listed orders.
#[derive(Clone, Debug, PartialEq)]
pub struct MatrixWeight {
    /// Distinct derivative orders (0 = position) below the order n of the problem.
    pub orders: Vec<usize>,
    /// Row-major k x k matrix, k = orders.len().
    pub weight: Vec<f64>,
}

/// The conditions of one end: one [`Condition`] per order 0..n-1 and an optional matrix
/// weight (its penalty adds to the per-order conditions).
#[derive(Clone, Debug, PartialEq)]
pub struct EndConditions {
    /// The condition of each derivative order 0..n-1 (n entries).
    pub conditions: Vec<Condition>,
    /// The matrix weight of this end, if any.
    pub matrix: Option<MatrixWeight>,
}

/// Which least-squares formulation solved a plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Formulation {
    /// Unknowns: Bernstein coefficients of the position; fixed entries are difference
    /// constraints eliminated by a QR null-space basis.
    Bernstein,
    /// Unknowns: start state and Legendre coefficients of the control.
    Control,
}

impl Formulation {
    /// The formulation's name as the public API reports it: `"bernstein"` or `"control"`.
    pub fn name(self) -> &'static str {
        match self {
            Formulation::Bernstein => "bernstein",
            Formulation::Control => "control",
        }
    }
}

// ------------------------------------------------------------------------------ normalisation

/// Exponent of the duration in the normalised weight of orders (i, j): 2n - 1 - i - j.
/// (Orders beyond any model's range saturate instead of overflowing.)
pub(super) fn weight_exponent(order: usize, i: usize, j: usize) -> i32 {
    let wide = |x: usize| i64::try_from(x).unwrap_or(i64::MAX / 4).min(i64::MAX / 4);
    (2 * wide(order) - 1 - wide(i) - wide(j)).clamp(-(i32::MAX as i64), i32::MAX as i64) as i32
}

/// `wbar = w T^(2n-1-2i)` for the entry of derivative order `derivative` (docs/corrections.md, point 3).
/// 0 and +inf are kept as they are.
pub fn normalized_weight(weight: f64, order: usize, derivative: usize, duration: f64) -> f64 {
    if weight == 0.0 || weight.is_infinite() {
        return weight;
    }
    weight * duration.powi(weight_exponent(order, derivative, derivative))
}

/// The physical weight of a normalised one (inverse of [`normalized_weight`]).
pub fn physical_weight(normalized: f64, order: usize, derivative: usize, duration: f64) -> f64 {
    if normalized == 0.0 || normalized.is_infinite() {
        return normalized;
    }
    normalized * duration.powi(-weight_exponent(order, derivative, derivative))
}

/// `Wbar_ij = W_ij T^(2n-1-i-j)` (a congruence: symmetry and semi-definiteness are kept) of
/// a matrix weight checked by [`check_matrix_weight`] (k orders, k x k values).
pub(crate) fn normalized_matrix_weight(matrix: &MatrixWeight, order: usize, duration: f64) -> MatrixWeight {
    let k = matrix.orders.len();
    let mut weight = matrix.weight.clone();
    for r in 0..k {
        for c in 0..k {
            weight[r * k + c] *= duration.powi(weight_exponent(order, matrix.orders[r], matrix.orders[c]));
        }
    }
    MatrixWeight { orders: matrix.orders.clone(), weight }
}

// ------------------------------------------------------------------------------ validation

/// Check a weight: >= 0 (inf allowed), not NaN.
pub fn require_weight(argument: &str, weight: f64) -> Result<f64> {
    if weight >= 0.0 {
        Ok(weight)
    } else {
        Err(CoreError::invalid(
            argument,
            ">= 0 (0 = natural, inf = fixed)",
            weight,
        ))
    }
}

/// Check a matrix weight for `side` of a problem of order `order`; returns it symmetrised
/// with tiny negative eigenvalues (rounding) clipped.
pub fn check_matrix_weight(side: Side, matrix: &MatrixWeight, order: usize) -> Result<MatrixWeight> {
    require_order(order)?;
    if matrix.orders.iter().any(|&o| o >= order) {
        return Err(CoreError::invalid(
            &format!("{}.orders", side.state_name()),
            format!("derivative orders from 0 to order - 1 = {}", order - 1),
            format!("{:?}", matrix.orders),
        ));
    }
    checked_matrix(&format!("{}.", side.state_name()), matrix)
}

/// The checks of a matrix weight that need no order (its arguments named `{prefix}orders` and
/// `{prefix}weight_matrix`): distinct orders, k x k, finite, symmetric, positive semi-definite.
fn checked_matrix(prefix: &str, matrix: &MatrixWeight) -> Result<MatrixWeight> {
    let name = format!("{prefix}weight_matrix");
    let orders_name = format!("{prefix}orders");
    let k = matrix.orders.len();
    if k == 0 {
        return Err(CoreError::invalid(&orders_name, "a non-empty list of derivative orders", "[]"));
    }
    for (r, &o) in matrix.orders.iter().enumerate() {
        if matrix.orders[..r].contains(&o) {
            return Err(CoreError::invalid(&orders_name, "distinct derivative orders", format!("{:?}", matrix.orders)));
        }
    }
    if matrix.weight.len() != k * k {
        return Err(CoreError::invalid(
            &name,
            &format!("a {k} x {k} matrix (one row and column per order of {:?})", matrix.orders),
            format!("{} entries", matrix.weight.len()),
        ));
    }
    if let Some(v) = matrix.weight.iter().find(|v| !v.is_finite()) {
        return Err(CoreError::invalid(&name, "a matrix of finite numbers", v));
    }
    let scale = matrix.weight.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    let w = DMatrix::from_row_slice(k, k, &matrix.weight);
    let asymmetry = (&w - w.transpose()).abs().max();
    if asymmetry > 1e-12 * scale {
        return Err(CoreError::invalid(
            &name,
            "symmetric",
            format!("a matrix with |W - W^T| = {asymmetry:e}"),
        ));
    }
    let symmetric = (&w + w.transpose()) * 0.5;
    let eigen = symmetric.clone().symmetric_eigen();
    let largest = eigen.eigenvalues.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    let smallest = eigen.eigenvalues.min();
    if smallest < -1e-12 * largest {
        return Err(CoreError::invalid(
            &name,
            "positive semi-definite",
            format!("a matrix with eigenvalue {smallest:e}"),
        ));
    }
    let clipped = eigen.eigenvalues.map(|v| v.max(0.0));
    let rebuilt = &eigen.eigenvectors * DMatrix::from_diagonal(&clipped) * eigen.eigenvectors.transpose();
    let weight = if smallest < 0.0 { rebuilt } else { symmetric };
    Ok(MatrixWeight { orders: matrix.orders.clone(), weight: weight.transpose().as_slice().to_vec() })
}

pub(super) fn check_end(side: Side, end: &EndConditions, order: usize) -> Result<EndConditions> {
    if end.conditions.len() != order {
        return Err(CoreError::invalid(
            side.state_name(),
            &format!("one condition per derivative order 0..{}", order - 1),
            format!("{} conditions", end.conditions.len()),
        ));
    }
    for (i, c) in end.conditions.iter().enumerate() {
        if let Condition::Weighted(w) = c {
            require_weight(&format!("{}.weight", side.entry_name(i)), *w)?;
        }
    }
    let matrix = match &end.matrix {
        Some(m) => Some(check_matrix_weight(side, m, order)?),
        None => None,
    };
    Ok(EndConditions { conditions: end.conditions.clone(), matrix })
}

/// Check a matrix-weighted end state on its own (before it meets an order): k distinct
/// orders, one target per order, a k x k finite symmetric positive semi-definite matrix.
pub fn check_weighted_state(state: &crate::request::WeightedState) -> Result<()> {
    let k = state.orders.len();
    if state.targets.len() != k || k == 0 {
        return Err(CoreError::invalid(
            "targets",
            "a non-empty array with one target per order (k,) or (k, dims)",
            format!("{} targets for orders {:?}", state.targets.len(), state.orders),
        ));
    }
    for t in &state.targets {
        if let Some(v) = t.values.iter().find(|v| !v.is_finite()) {
            return Err(CoreError::invalid("targets", "finite", v));
        }
    }
    let width = state.targets[0].values.len();
    if state.targets.iter().any(|t| t.values.len() != width || t.broadcast != state.targets[0].broadcast) {
        return Err(CoreError::invalid("targets", "rows of equal length (k,) or (k, dims)", "ragged rows"));
    }
    checked_matrix("", &MatrixWeight { orders: state.orders.clone(), weight: state.matrix.clone() }).map(|_| ())
}

/// Normalised weights `wbar = w T^(2n-1-2i)` of physical ones (or physical of normalised,
/// `to_normalized` false), elementwise over `weights` and `durations` (each one value or one per
/// element). 0 and inf are kept.
pub fn convert_weights(weights: &[f64], order: usize, derivative: usize, durations: &[f64], to_normalized: bool) -> Result<Vec<f64>> {
    crate::minimum_effort::require_order(order)?;
    if derivative >= order {
        return Err(CoreError::invalid("derivative", format!("an integer from 0 to order - 1 = {}", order - 1), derivative));
    }
    let count = weights.len().max(durations.len());
    if (weights.len() != 1 && weights.len() != count) || (durations.len() != 1 && durations.len() != count) || count == 0 {
        return Err(CoreError::invalid("duration", format!("one value or one per weight ({})", weights.len()), format!("{} values", durations.len())));
    }
    let name = if to_normalized { "weight" } else { "normalized_weight" };
    (0..count)
        .map(|k| {
            let w = weights[if weights.len() == 1 { 0 } else { k }];
            let t = durations[if durations.len() == 1 { 0 } else { k }];
            crate::error::require_positive("duration", t)?;
            let given = if to_normalized { crate::request::Weight::Physical(w) } else { crate::request::Weight::Normalized(w) };
            given.check(name)?;
            let (physical, normalized) = given.both(name, order, derivative, t)?;
            Ok(if to_normalized { normalized } else { physical })
        })
        .collect()
}

//! Errors of the core: every failure names the argument, the requirement and the value.

use std::fmt;

/// What kind of failure a [`CoreError`] is. The Python binding maps each kind to one
/// exception class of `reachplan.exceptions`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    /// An argument violates its documented requirement (`ValueError` in Python).
    InvalidArgument,
    /// The boundary conditions do not determine a unique optimum.
    IllPosed,
    /// The request is well posed but float64 cannot meet the accuracy contract.
    IllConditioned,
    /// No trajectory satisfies the constraints (e.g. a duration below the minimum time).
    Infeasible,
}

/// A failure of a core computation.
#[derive(Clone, Debug, PartialEq)]
pub struct CoreError {
    pub kind: ErrorKind,
    /// The name of the offending argument, as the public API spells it.
    pub argument: String,
    /// A full sentence: the requirement and the value received.
    pub message: String,
}

impl CoreError {
    pub fn new(kind: ErrorKind, argument: &str, message: String) -> Self {
        CoreError { kind, argument: argument.to_string(), message }
    }

    /// `argument` must satisfy `requirement`; `value` is what was received.
    pub fn invalid(argument: &str, requirement: &str, value: impl fmt::Display) -> Self {
        CoreError::new(
            ErrorKind::InvalidArgument,
            argument,
            format!("{argument} must be {requirement}, got {value}"),
        )
    }
}

impl fmt::Display for CoreError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for CoreError {}

pub type Result<T> = std::result::Result<T, CoreError>;

/// Check that `value` is finite.
pub fn require_finite(argument: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(CoreError::invalid(argument, "finite", value))
    }
}

/// Check that `value` is finite and strictly positive.
pub fn require_positive(argument: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(CoreError::invalid(argument, "positive and finite", value))
    }
}

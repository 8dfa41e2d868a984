//! The contract of every core function: a failure is a [`CoreError`] that names the argument,
//! the requirement it breaks and the value received; and the shared checks that produce them.
//!
//! Every front-end (the Python binding, and any other) maps [`ErrorKind`] to its own error
//! classes and shows [`CoreError::message`]; none re-validates what the core checks.

use std::fmt;

/// What kind of failure a [`CoreError`] is. The Python binding maps each kind to one
/// exception class of `reachplan.exceptions`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ErrorKind {
    /// An argument violates its documented requirement (`ValueError` in Python).
    InvalidArgument,
    /// The boundary conditions do not determine a unique optimum.
    IllPosed,
    /// The request is well posed but float64 cannot meet the accuracy contract.
    IllConditioned,
    /// No trajectory satisfies the constraints (e.g. a duration below the minimum time).
    Infeasible,
    /// The request would need more memory or time than the documented limits allow.
    TooLarge,
}

/// A failure of a core computation: `argument` must be `requirement`, got `value`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CoreError {
    /// What kind of failure this is.
    pub kind: ErrorKind,
    /// The name of the offending argument, as the public API spells it (`"duration"`,
    /// `"initial[1]"`, `"final.weight_matrix"`, ...).
    pub argument: String,
    /// What the argument must be, as the end of "`argument` must be ...".
    pub requirement: String,
    /// The value received, as text.
    pub value: String,
    /// An optional further sentence: why, or what to do instead.
    pub detail: Option<String>,
}

impl CoreError {
    /// A failure of `kind`: `argument` must be `requirement`, got `value`.
    pub fn new(kind: ErrorKind, argument: &str, requirement: impl Into<String>, value: impl fmt::Display) -> Self {
        CoreError {
            kind,
            argument: argument.to_string(),
            requirement: requirement.into(),
            value: value.to_string(),
            detail: None,
        }
    }

    /// `argument` must satisfy `requirement`; `value` is what was received.
    pub fn invalid(argument: &str, requirement: impl Into<String>, value: impl fmt::Display) -> Self {
        CoreError::new(ErrorKind::InvalidArgument, argument, requirement, value)
    }

    /// Well posed, but float64 cannot meet the accuracy contract for this value.
    pub fn ill_conditioned(argument: &str, requirement: impl Into<String>, value: impl fmt::Display) -> Self {
        CoreError::new(ErrorKind::IllConditioned, argument, requirement, value)
    }

    /// The same error with a further sentence (why, or what to do instead).
    pub fn with_detail(mut self, detail: impl Into<String>) -> Self {
        self.detail = Some(detail.into());
        self
    }

    /// The same error, its argument prefixed (`"plans[3].duration"` for an error of one plan of
    /// a batch, say).
    pub fn within(mut self, prefix: &str) -> Self {
        self.argument = format!("{prefix}{}", self.argument);
        self
    }

    /// The same error located in plan `index` of a batch (the value reads "... in plan 3").
    pub fn with_plan(mut self, index: usize) -> Self {
        self.value = format!("{} in plan {index}", self.value);
        self
    }

    /// The full sentence a user reads: "`argument` must be `requirement`, got `value`" and the
    /// detail, if any.
    pub fn message(&self) -> String {
        let mut text = format!("{} must be {}, got {}", self.argument, self.requirement, self.value);
        if let Some(detail) = &self.detail {
            text.push_str(": ");
            text.push_str(detail);
        }
        text
    }
}

impl fmt::Display for CoreError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message())
    }
}

impl std::error::Error for CoreError {}

/// The result of every fallible core function.
pub type Result<T> = std::result::Result<T, CoreError>;

/// Largest number of samples one call evaluates or generates (2^28, 2 GiB of float64): a
/// larger request fails with [`ErrorKind::TooLarge`] instead of exhausting memory.
pub const MAX_SAMPLES: usize = 1 << 28;

/// Check that `count` samples are within [`MAX_SAMPLES`].
pub fn require_sample_count(argument: &str, count: f64) -> Result<usize> {
    if count.is_finite() && count >= 0.0 && count <= MAX_SAMPLES as f64 {
        Ok(count as usize)
    } else {
        Err(CoreError::new(ErrorKind::TooLarge, argument, format!("a request of at most {MAX_SAMPLES} samples"), format!("{count:.0} samples")))
    }
}

/// A number as an error message shows it: the shortest text that reads back as the same
/// float (`0.0`, `-1.5`, `1e300`), and `nan`, `inf`, `-inf`.
pub fn show(value: f64) -> String {
    if value.is_nan() {
        "nan".to_string()
    } else {
        format!("{value:?}")
    }
}

/// Check that `value` is finite.
#[inline]
pub fn require_finite(argument: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(failed(argument, "finite", value))
    }
}

/// Check that `value` is finite and strictly positive.
#[inline]
pub fn require_positive(argument: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(failed(argument, "positive and finite", value))
    }
}

/// The error of a failed number check (kept out of line: checks pass on the hot paths).
#[cold]
#[inline(never)]
fn failed(argument: &str, requirement: &str, value: f64) -> CoreError {
    CoreError::invalid(argument, requirement, show(value))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn message_names_argument_requirement_and_value() {
        let error = CoreError::invalid("duration", "positive and finite", -1.0).with_detail("a movement takes time");
        assert_eq!(error.message(), "duration must be positive and finite, got -1: a movement takes time");
        assert_eq!(error.within("plans[2].").argument, "plans[2].duration");
    }
}

//! Core errors as JavaScript values: a [`CoreFailure`] carries the core's kind, argument,
//! requirement, value and message; the JavaScript wrapper maps it to `InvalidArgumentError`,
//! `IllPosedError`, ... (js/index.js).

use reachplan_core::{CoreError, ErrorKind};
use wasm_bindgen::prelude::*;

/// A failure of a core call (or of the binding's decoding of its own arguments, kind
/// `"Internal"`), as plain strings.
#[wasm_bindgen(getter_with_clone)]
#[derive(Clone, Debug)]
pub struct CoreFailure {
    /// `InvalidArgument`, `IllPosed`, `IllConditioned`, `Infeasible`, `TooLarge` or `Internal`.
    pub kind: String,
    /// The argument as the core names it (`duration`, `initial[1]`, `max_control`, ...).
    pub argument: String,
    /// What the argument must be.
    pub requirement: String,
    /// The value received, as text.
    pub value: String,
    /// The core's full sentence ([`CoreError::message`]).
    pub message: String,
}

fn kind_name(kind: ErrorKind) -> &'static str {
    match kind {
        ErrorKind::InvalidArgument => "InvalidArgument",
        ErrorKind::IllPosed => "IllPosed",
        ErrorKind::IllConditioned => "IllConditioned",
        ErrorKind::Infeasible => "Infeasible",
        ErrorKind::TooLarge => "TooLarge",
    }
}

impl From<CoreError> for CoreFailure {
    fn from(error: CoreError) -> CoreFailure {
        CoreFailure {
            kind: kind_name(error.kind).to_string(),
            message: error.message(),
            argument: error.argument,
            requirement: error.requirement,
            value: error.value,
        }
    }
}

impl CoreFailure {
    /// A malformed encoding from the JavaScript wrapper (a bug of the package, not of the input).
    pub fn internal(argument: &str, what: &str) -> CoreFailure {
        CoreFailure {
            kind: "Internal".to_string(),
            argument: argument.to_string(),
            requirement: "a well-formed encoding from the JavaScript wrapper".to_string(),
            value: what.to_string(),
            message: format!("internal error in reachplan-wasm (please report): malformed encoding of {argument}: {what}"),
        }
    }
}

/// The result of a binding call.
pub type Result<T> = std::result::Result<T, CoreFailure>;

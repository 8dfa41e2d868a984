//! WebAssembly bindings of reachplan-core (wasm-bindgen), wrapped by the npm package `reachplan`
//! in `js/`.
//!
//! This layer only converts types and maps errors, like the Python binding: the JavaScript
//! wrapper checks JavaScript types and encodes boundary entries as flat `Float64Array`s
//! (`convert`), every value check and every canonical form is the core's, and a core error
//! becomes a [`errors::CoreFailure`] (kind, argument, requirement, value, message) that the
//! wrapper turns into its error classes. Evaluation runs over whole arrays in one call, the
//! times and values in reused buffers of the wasm memory ([`Buffer`]: one copy each way).
//! A panic (a bug) cannot unwind on wasm32: the panic hook records its message, the trap
//! reaches JavaScript as a `WebAssembly.RuntimeError`, and the wrapper reports it with that
//! message ([`last_panic`]).

mod convert;
mod errors;
mod models;
mod trajectory;

use std::sync::Mutex;
use wasm_bindgen::prelude::*;

pub use errors::CoreFailure;
pub use trajectory::{Buffer, Plan};

/// The message of the last panic (empty when none happened).
static LAST_PANIC: Mutex<String> = Mutex::new(String::new());

/// Installs the panic hook when the module is instantiated.
#[wasm_bindgen(start)]
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        if let Ok(mut last) = LAST_PANIC.lock() {
            *last = info.to_string();
        }
    }));
}

/// The message of the last panic of the core (a bug; empty when none happened).
#[wasm_bindgen]
pub fn last_panic() -> String {
    LAST_PANIC.lock().map(|last| last.clone()).unwrap_or_default()
}

/// Check that an evaluation of `count` numbers is within the core's sample limit (a
/// TooLarge failure naming `times` otherwise), before the wrapper allocates its result.
#[wasm_bindgen]
pub fn require_samples(count: f64) -> Result<(), CoreFailure> {
    reachplan_core::error::require_sample_count("times", count)?;
    Ok(())
}

/// The largest number of samples one evaluation returns.
#[wasm_bindgen]
pub fn max_samples() -> f64 {
    reachplan_core::error::MAX_SAMPLES as f64
}

#[cfg(target_arch = "wasm32")]
mod randomness {
    /// getrandom 0.2 (pulled by argmin) needs a source on wasm32-unknown-unknown; nothing in
    /// the core draws random numbers, so the source refuses.
    fn unsupported(_buffer: &mut [u8]) -> Result<(), getrandom::Error> {
        Err(getrandom::Error::UNSUPPORTED)
    }
    getrandom::register_custom_getrandom!(unsupported);
}

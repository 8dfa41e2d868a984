//! reachplan-core: the model mathematics and evaluation kernels of reachplan.
//!
//! Implements the models of Svinin, Yamamoto and Goncharenko, "Simple Models in Trajectory
//! Planning of Human-Like Reaching Movements", with the corrections of docs/notation.md. Pure Rust;
//! it knows nothing about Python. Every public function returns [`error::Result`] instead of
//! panicking on bad input.
//!
//! Notation: s = (t - start_time) / duration is normalised time, n the order of the
//! integrator x^(n) = u, N = 2n - 1 the degree of the minimum-effort polynomial.

#![deny(missing_docs)]

pub mod bernstein;
pub mod boundary;
pub mod bounded_effort;
pub mod beta_profile;
pub mod error;
pub mod fitting;
pub mod minimum_effort;
pub mod minimum_time;
pub mod numerics;
pub mod peak;
pub mod profile;
pub mod request;
pub mod sampling;
pub mod superposition;
pub mod trajectory;
pub mod via_points;

pub use error::{CoreError, ErrorKind, Result};
pub use trajectory::Trajectory;

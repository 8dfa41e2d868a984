//! Natural and weighted boundary conditions of any order (paper Section III).
//!
//! Minimise the criterion (26), in normalised time s = t / T and per axis,
//!
//! `Jbar = 1/2 int_0^1 (X^(n))^2 ds + 1/2 sum_i wbar_i (X^(i)(e) - target_i)^2
//!        + 1/2 (X_S(e) - target_S)^T Wbar (X_S(e) - target_S)`
//!
//! over polynomials of degree 2n - 1 (the optimum always lies there), where each boundary
//! entry (end e in {0, 1}, order i < n) is fixed (a hard constraint), natural (free) or
//! weighted, plus an optional symmetric PSD matrix weight over a set S of orders at each end.
//! Physical weights scale as `wbar_i = w_i T^(2n-1-2i)` (docs/corrections.md, point 3), matrix weights as
//! `Wbar_ij = W_ij T^(2n-1-i-j)`, targets of order i as `T^i target_i`; the physical criterion
//! is `T^(1-2n) Jbar`.
//!
//! The natural conditions of the paper are never coded by hand (their printed signs are
//! wrong for odd n - 1 - i, docs/corrections.md, point 1): the convex quadratic is minimised directly as
//! an equality-constrained linear least-squares problem in one of two formulations,
//!
//! - [`Formulation::Bernstein`]: the unknowns are the 2n boundary derivatives z = (X^(i)(0),
//!   X^(i)(1)); the Bernstein coefficients are the exact triangular map of z, the energy is
//!   `|R D M z|^2` with `R^T R` the Gram matrix of the degree n - 1 Bernstein basis, D the
//!   n-th derivative and M the Hermite map. Fixed entries are eliminated exactly.
//! - [`Formulation::Control`]: the unknowns are the start state z0 and the coefficients a of
//!   the control u = X^(n) in the orthonormal shifted Legendre basis (energy `|a|^2`); the end
//!   state is `z1 = P z0 + Q a` with closed-form P, Q. Fixed end entries are equality
//!   constraints, eliminated with a QR null-space basis.
//!
//! Both reduced problems are solved by SVD of the column-equilibrated matrix (no normal
//! equations), whose singular values give the condition estimate. The Hermite form is tried
//! first; when its condition estimate exceeds [`GOOD_CONDITION`] the control form is built
//! too and the better of the two is used. Above [`CONDITION_LIMIT`] the request fails with
//! [`ErrorKind::IllConditioned`] instead of returning an inaccurate trajectory.
//!
//! Uniqueness (docs/corrections.md, point 2) is decided exactly, in rational arithmetic: the criterion is
//! strictly convex iff no nonzero polynomial of degree < n vanishes in every constrained order
//! (fixed, weighted with w > 0, or in the range of a matrix weight) at both ends.
//!
//! Modules: [`conditions`] (the entries and their canonical form), `uniqueness`,
//! `formulations`, [`solver`] (one structure, physical plans; its limits are public), `lean`
//! (the cached kernel of small orders) and [`batch`] (many plans of one structure).
//!
//! Plans with natural or weighted entries are made by
//! [`request::plan_minimum_effort`](crate::request::plan_minimum_effort) (one plan) and
//! [`plan_batch_request`] (many 1-D plans of one structure).


use crate::bernstein::{binomial, Bernstein};
use crate::error::{CoreError, ErrorKind, Result};
use crate::minimum_effort::require_order;
use crate::profile::NormalizedProfile;
use crate::trajectory::{Axis, Trajectory};
use nalgebra::{DMatrix, DVector};
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Zero};
use rayon::prelude::*;
use statrs::function::gamma::ln_gamma;
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

pub mod batch;
pub mod conditions;
mod formulations;
mod lanes;
mod lean;
pub mod solver;
mod uniqueness;
#[cfg(test)]
mod tests;

pub use batch::*;
pub use conditions::*;
pub(crate) use formulations::*;
use lanes::*;
use lean::*;
pub use solver::*;
pub(crate) use uniqueness::*;

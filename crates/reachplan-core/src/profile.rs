//! Normalised movement profiles: functions of normalised time s in [0, 1].
//!
//! A [`crate::trajectory::Trajectory`] maps physical time to s = (t - start_time) / duration
//! and scales a profile to physical units. Every model supplies its profile through this trait;
//! derivatives are with respect to s (the trajectory divides by duration^nu).

use crate::bernstein::{scaled_horner_slice, Bernstein};
use std::fmt::Debug;

/// A normalised profile on [0, 1]. Implementations must accept any s in [0, 1] and NaN
/// (returning NaN), and never panic.
pub trait NormalizedProfile: Send + Sync + Debug {
    /// The nu-th derivative with respect to s at one s in [0, 1].
    fn evaluate(&self, s: f64, nu: usize) -> f64;

    /// The nu-th derivative at every s (already inside [0, 1] or NaN) into `out`.
    fn evaluate_slice(&self, s: &[f64], nu: usize, out: &mut [f64]) {
        for (x, o) in s.iter().zip(out.iter_mut()) {
            *o = self.evaluate(*x, nu);
        }
    }
}

impl NormalizedProfile for Bernstein {
    fn evaluate(&self, s: f64, nu: usize) -> f64 {
        Bernstein::evaluate(self, s, nu)
    }

    fn evaluate_slice(&self, s: &[f64], nu: usize, out: &mut [f64]) {
        match self.scaled_derivative(nu) {
            Some(c) => scaled_horner_slice(c, s, out),
            None => {
                for (x, o) in s.iter().zip(out.iter_mut()) {
                    *o = 0.0 * x;
                }
            }
        }
    }
}

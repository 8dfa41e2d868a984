//! Normalised movement profiles: functions of normalised time s in [0, 1].
//!
//! A [`crate::trajectory::Trajectory`] maps physical time to s = (t - start_time) / duration
//! and scales a profile to physical units. Every model supplies its profile through this trait;
//! derivatives are with respect to s (the trajectory divides by duration^nu).

use crate::bernstein::{scaled_horner_affine_slice, scaled_horner_slice, Bernstein, TimeMap};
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

    /// The fused path from times: `out[i] = map(P^(nu)(s_i))` (see [`TimeMap`]). Returns
    /// false, writing nothing, when the profile has no fused kernel for this `nu`; the caller
    /// then normalises, evaluates and scales in separate steps.
    fn evaluate_mapped(&self, _t: &[f64], _nu: usize, _map: &TimeMap, _out: &mut [f64]) -> bool {
        false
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

    fn evaluate_mapped(&self, t: &[f64], nu: usize, map: &TimeMap, out: &mut [f64]) -> bool {
        match self.scaled_derivative(nu) {
            Some(c) => {
                scaled_horner_affine_slice(c, t, map, out);
                true
            }
            None => false,
        }
    }
}

//! Straight-line or per-axis trajectories built from normalised profiles.
//!
//! A trajectory has `dims` axes. Axis d is `offset_d + scale_d * P_k(s)` with
//! s = (t - start_time) / duration and P_k one of the trajectory's normalised profiles
//! (a straight-line movement shares one profile between all axes). The nu-th time
//! derivative is `scale_d * P_k^(nu)(s) / duration^nu`.
//!
//! Outside [start_time, end_time] the trajectory holds its boundary state: the position stays
//! at its value at the nearest end and every derivative (nu >= 1) is zero. A NaN time gives
//! NaN in every output.

use crate::bernstein::{end_exact_inverse, TimeMap};
use crate::error::{require_finite, require_positive, CoreError, Result};
use crate::profile::NormalizedProfile;
use rayon::prelude::*;
use smallvec::{smallvec, SmallVec};
use std::sync::Arc;

/// A trajectory's reference to a normalised profile: shared (reference counted), or one of
/// the models' cached profiles, which live as long as the program. Planning from a cached
/// profile then updates no reference count (two atomic operations, a planning call's
/// largest cost after the arithmetic).
#[derive(Clone, Debug)]
pub enum ProfileRef {
    Shared(Arc<dyn NormalizedProfile>),
    Static(&'static dyn NormalizedProfile),
}

impl std::ops::Deref for ProfileRef {
    type Target = dyn NormalizedProfile;

    fn deref(&self) -> &Self::Target {
        match self {
            ProfileRef::Shared(profile) => profile.as_ref(),
            ProfileRef::Static(profile) => *profile,
        }
    }
}

impl<P: NormalizedProfile + 'static> From<Arc<P>> for ProfileRef {
    fn from(profile: Arc<P>) -> Self {
        ProfileRef::Shared(profile)
    }
}

impl From<&'static dyn NormalizedProfile> for ProfileRef {
    fn from(profile: &'static dyn NormalizedProfile) -> Self {
        ProfileRef::Static(profile)
    }
}

impl From<Arc<dyn NormalizedProfile>> for ProfileRef {
    fn from(profile: Arc<dyn NormalizedProfile>) -> Self {
        ProfileRef::Shared(profile)
    }
}

/// Profiles of a trajectory: inline for the common case of one shared profile.
type Profiles = SmallVec<[ProfileRef; 1]>;
/// Axes of a trajectory: inline for a 1-D movement.
type Axes = SmallVec<[Axis; 1]>;

/// One axis: which profile, and the affine map to physical units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axis {
    pub profile: usize,
    pub offset: f64,
    pub scale: f64,
}

/// An immutable trajectory. Cloning is cheap (profiles are shared).
#[derive(Clone, Debug)]
pub struct Trajectory {
    start_time: f64,
    duration: f64,
    profiles: Profiles,
    axes: Axes,
    cost: f64,
}

/// Samples per block in the evaluation kernel (the block lives in L1 cache).
const BLOCK: usize = 512;
/// Arrays at least this long are split over the rayon thread pool.
const PARALLEL_THRESHOLD: usize = 1 << 16;
/// Newly allocated outputs at least this long (8 MiB of float64, beyond the caches) are
/// written with streaming stores.
const STREAM_THRESHOLD: usize = 1 << 20;

impl Trajectory {
    /// A trajectory from profiles and axes. `cost` is the value of the criterion the model
    /// minimised (in physical units), or NaN where the model minimises nothing.
    pub fn new(
        start_time: f64,
        duration: f64,
        profiles: Vec<Arc<dyn NormalizedProfile>>,
        axes: Vec<Axis>,
        cost: f64,
    ) -> Result<Self> {
        Trajectory::from_parts(start_time, duration,
                               profiles.into_iter().map(ProfileRef::Shared).collect(),
                               Axes::from_vec(axes), cost)
    }

    fn from_parts(
        start_time: f64,
        duration: f64,
        profiles: Profiles,
        axes: Axes,
        cost: f64,
    ) -> Result<Self> {
        require_finite("start_time", start_time)?;
        require_positive("duration", duration)?;
        if axes.is_empty() {
            return Err(CoreError::invalid("start", "a position with at least one axis", "none"));
        }
        for axis in &axes {
            if axis.profile >= profiles.len() {
                return Err(CoreError::invalid("axes", "indices of existing profiles", axis.profile));
            }
        }
        Ok(Trajectory { start_time, duration, profiles, axes, cost })
    }

    /// A straight-line movement from `start` to `end` with one shared profile (P(0) = 0,
    /// P(1) = 1 is the caller's responsibility).
    pub fn straight_line(
        start: &[f64],
        end: &[f64],
        start_time: f64,
        duration: f64,
        profile: impl Into<ProfileRef>,
        cost: f64,
    ) -> Result<Self> {
        let axes = start
            .iter()
            .zip(end)
            .map(|(a, b)| Axis { profile: 0, offset: *a, scale: b - a })
            .collect();
        Trajectory::from_parts(start_time, duration, smallvec![profile.into()], axes, cost)
    }

    /// A 1-D movement from `start` to `end` along a cached profile, for planners that have
    /// checked their arguments: `start_time`, `start` and `end` finite, `duration` positive
    /// and finite (the fast planning paths).
    pub fn one_axis(
        start: f64,
        end: f64,
        start_time: f64,
        duration: f64,
        profile: &'static dyn NormalizedProfile,
        cost: f64,
    ) -> Self {
        debug_assert!(start_time.is_finite() && duration.is_finite() && duration > 0.0);
        Trajectory {
            start_time,
            duration,
            profiles: smallvec![ProfileRef::Static(profile)],
            axes: smallvec![Axis { profile: 0, offset: start, scale: end - start }],
            cost,
        }
    }

    pub fn start_time(&self) -> f64 {
        self.start_time
    }

    pub fn duration(&self) -> f64 {
        self.duration
    }

    pub fn end_time(&self) -> f64 {
        self.start_time + self.duration
    }

    pub fn dims(&self) -> usize {
        self.axes.len()
    }

    pub fn axes(&self) -> &[Axis] {
        &self.axes
    }

    pub fn profiles(&self) -> &[ProfileRef] {
        &self.profiles
    }

    /// The criterion's value (physical units); NaN where the model minimises nothing.
    pub fn cost(&self) -> f64 {
        self.cost
    }

    /// The map of the fused kernel for a 1-D trajectory, or None when the scale factor
    /// overflows (then the stepwise path keeps identically zero derivatives at zero).
    fn fused_map(&self, nu: usize, stream: bool) -> Option<TimeMap> {
        if self.axes.len() != 1 {
            return None;
        }
        let axis = self.axes[0];
        let scale = if nu == 0 { axis.scale } else { axis.scale * self.duration.powf(-(nu as f64)) };
        scale.is_finite().then(|| TimeMap {
            start: self.start_time,
            end: self.end_time(),
            inverse_duration: end_exact_inverse(self.start_time, self.end_time(), self.duration),
            scale,
            offset: if nu == 0 { axis.offset } else { 0.0 },
            zero_outside: nu > 0,
            stream,
        })
    }

    /// The fused one-pass evaluation of a 1-D trajectory; false if it does not apply.
    fn evaluate_fused(&self, t: &[f64], nu: usize, out: &mut [f64], stream: bool) -> bool {
        match self.fused_map(nu, stream) {
            Some(map) => self.profiles[self.axes[0].profile].evaluate_mapped(t, nu, &map, out),
            None => false,
        }
    }

    /// The nu-th derivative of every axis at one time, into `out` (length dims).
    pub fn evaluate_at(&self, t: f64, nu: usize, out: &mut [f64]) {
        if self.evaluate_fused(&[t], nu, &mut out[..1], false) {
            return;
        }
        let mut s = [0.0];
        let mut values = [0.0];
        self.normalize(&[t], &mut s);
        for (d, axis) in self.axes.iter().enumerate() {
            self.profiles[axis.profile].evaluate_slice(&s, nu, &mut values);
            out[d] = self.finish(t, nu, values[0], axis);
        }
    }

    /// The nu-th derivative at every time of `t` into `out`, laid out row-major as
    /// `(t.len(), dims)`. Large arrays are evaluated in parallel.
    pub fn evaluate(&self, t: &[f64], nu: usize, out: &mut [f64]) {
        self.evaluate_with(t, nu, out, false)
    }

    /// Like [`Trajectory::evaluate`] for an `out` that was just allocated (not in any cache):
    /// large outputs are then written with streaming stores, which measured faster there
    /// (and slower into an array that is reused, so `evaluate` does not).
    pub fn evaluate_new(&self, t: &[f64], nu: usize, out: &mut [f64]) {
        self.evaluate_with(t, nu, out, true)
    }

    fn evaluate_with(&self, t: &[f64], nu: usize, out: &mut [f64], fresh: bool) {
        let dims = self.dims();
        assert_eq!(out.len(), t.len() * dims, "output length must be t.len() * dims");
        let stream = fresh && out.len() >= STREAM_THRESHOLD;
        if t.len() >= PARALLEL_THRESHOLD {
            let chunk = BLOCK * 16;
            t.par_chunks(chunk)
                .zip(out.par_chunks_mut(chunk * dims))
                .for_each(|(tc, oc)| self.evaluate_serial(tc, nu, oc, stream));
        } else {
            self.evaluate_serial(t, nu, out, stream);
        }
    }

    fn normalize(&self, t: &[f64], s: &mut [f64]) {
        let inverse = 1.0 / self.duration;
        let end_time = self.end_time();
        for (x, o) in t.iter().zip(s.iter_mut()) {
            // (t - t0) / T with a multiplication can round end_time to s = 1 - eps, which
            // would miss the final boundary state; t >= end_time maps to s = 1 exactly.
            // f64::clamp keeps NaN as NaN (NaN >= end_time is false).
            *o = if *x >= end_time { 1.0 } else { ((x - self.start_time) * inverse).clamp(0.0, 1.0) };
        }
    }

    #[inline(always)]
    fn finish(&self, t: f64, nu: usize, value: f64, axis: &Axis) -> f64 {
        if axis.scale == 0.0 && !value.is_nan() {
            // An axis that does not move (see evaluate_serial).
            if nu == 0 { axis.offset } else { 0.0 }
        } else if nu == 0 {
            axis.offset + axis.scale * value
        } else if t < self.start_time || t > self.end_time() {
            0.0
        } else {
            // 0 + ...: the same bits as the array path (offset + scale v, offset 0), which
            // turns a -0 into +0.
            0.0 + axis.scale * scale_derivative(value, self.duration.powf(-(nu as f64)))
        }
    }

    fn evaluate_serial(&self, t: &[f64], nu: usize, out: &mut [f64], stream: bool) {
        if self.evaluate_fused(t, nu, out, stream) {
            return;
        }
        let dims = self.dims();
        let mut s = [0.0; BLOCK];
        let mut values = [0.0; BLOCK];
        let time_scale = self.duration.powf(-(nu as f64));
        let (t0, t1) = (self.start_time, self.end_time());
        for (block_index, tb) in t.chunks(BLOCK).enumerate() {
            let n = tb.len();
            self.normalize(tb, &mut s[..n]);
            let ob = &mut out[block_index * BLOCK * dims..(block_index * BLOCK + n) * dims];
            for (k, profile) in self.profiles.iter().enumerate() {
                profile.evaluate_slice(&s[..n], nu, &mut values[..n]);
                if nu > 0 {
                    for (v, x) in values[..n].iter_mut().zip(tb) {
                        // Outside the movement the derivatives are zero (NaN stays NaN).
                        *v = if *x < t0 || *x > t1 { 0.0 } else { scale_derivative(*v, time_scale) };
                    }
                }
                for (d, axis) in self.axes.iter().enumerate() {
                    if axis.profile != k {
                        continue;
                    }
                    let offset = if nu == 0 { axis.offset } else { 0.0 };
                    if axis.scale == 0.0 {
                        // An axis that does not move: constant, even where the profile's
                        // derivative is infinite (fractional Beta profiles at the ends).
                        for (i, v) in values[..n].iter().enumerate() {
                            ob[i * dims + d] = if v.is_nan() { f64::NAN } else { offset };
                        }
                    } else if dims == 1 {
                        for (o, v) in ob.iter_mut().zip(&values[..n]) {
                            *o = offset + axis.scale * v;
                        }
                    } else {
                        for (i, v) in values[..n].iter().enumerate() {
                            ob[i * dims + d] = offset + axis.scale * v;
                        }
                    }
                }
            }
        }
    }
}

/// value / duration^nu, where an identically zero derivative stays zero even when
/// duration^-nu overflows.
#[inline(always)]
fn scale_derivative(value: f64, time_scale: f64) -> f64 {
    if value == 0.0 {
        0.0
    } else {
        value * time_scale
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::beta_profile::integer_beta_bernstein;
    use crate::bernstein::Bernstein;

    fn minimum_jerk() -> Trajectory {
        let profile = Arc::new(integer_beta_bernstein(3, 3));
        Trajectory::straight_line(&[1.0, 2.0], &[3.0, -2.0], 0.5, 2.0, profile, f64::NAN).unwrap()
    }

    #[test]
    fn holds_the_boundary_state_outside() {
        let traj = minimum_jerk();
        let mut out = vec![0.0; 8];
        traj.evaluate(&[0.0, 10.0, f64::NAN, 1.5], 0, &mut out);
        assert_eq!(&out[..4], &[1.0, 2.0, 3.0, -2.0]);
        assert!(out[4].is_nan() && out[5].is_nan());
        traj.evaluate(&[0.0, 10.0, f64::NAN, 1.5], 1, &mut out);
        assert_eq!(&out[..4], &[0.0; 4]);
        assert!(out[4].is_nan());
        // Peak velocity of minimum jerk: 15/8 L / T at the midpoint.
        assert!((out[6] - 15.0 / 8.0 * 2.0 / 2.0).abs() < 1e-14);
    }

    #[test]
    fn a_static_profile_reference_is_the_shared_one() {
        // one_axis (a cached profile, no reference count) and straight_line (shared) are the
        // same trajectory.
        let profile: &'static Bernstein = Box::leak(Box::new(integer_beta_bernstein(4, 4)));
        let fast = Trajectory::one_axis(0.5, -1.0, 0.25, 2.0, profile, 3.0);
        let shared = Trajectory::straight_line(&[0.5], &[-1.0], 0.25, 2.0, Arc::new(profile.clone()), 3.0)
            .unwrap();
        assert_eq!((fast.start_time(), fast.duration(), fast.cost(), fast.axes()),
                   (shared.start_time(), shared.duration(), shared.cost(), shared.axes()));
        let t: Vec<f64> = (0..101).map(|i| -0.1 + 2.5 * i as f64 / 100.0).collect();
        for nu in 0..6 {
            let (mut a, mut b) = (vec![0.0; t.len()], vec![0.0; t.len()]);
            fast.evaluate(&t, nu, &mut a);
            shared.evaluate(&t, nu, &mut b);
            assert_eq!(a, b, "nu={nu}");
        }
    }

    #[test]
    fn streaming_stores_write_the_same_values_at_any_alignment() {
        let profile = Arc::new(integer_beta_bernstein(3, 3));
        let traj = Trajectory::straight_line(&[0.5], &[-1.0], 0.25, 2.0, profile, f64::NAN).unwrap();
        let n = STREAM_THRESHOLD + 77;
        let t: Vec<f64> = (0..n + 3).map(|i| -0.1 + 2.5 * i as f64 / n as f64).collect();
        for nu in [0, 1, 3] {
            for offset in 0..3 {
                let times = &t[offset..offset + n];
                let mut normal = vec![0.0; n + 3];
                let mut streamed = vec![0.0; n + 3];
                traj.evaluate(times, nu, &mut normal[offset..offset + n]);
                traj.evaluate_new(times, nu, &mut streamed[offset..offset + n]);
                assert_eq!(normal, streamed, "nu={nu} offset={offset}");
                let mut one = [0.0];
                for i in (0..n).step_by(100_003) {
                    traj.evaluate_at(times[i], nu, &mut one);
                    assert_eq!(one[0], streamed[offset + i]);
                }
            }
        }
    }

    #[test]
    fn parallel_and_serial_paths_agree() {
        let traj = minimum_jerk();
        let t: Vec<f64> = (0..(PARALLEL_THRESHOLD + 1001)).map(|i| 0.3 + i as f64 * 3e-5).collect();
        let mut parallel = vec![0.0; t.len() * 2];
        traj.evaluate(&t, 2, &mut parallel);
        let mut one = [0.0; 2];
        for (i, x) in t.iter().enumerate().step_by(997) {
            traj.evaluate_at(*x, 2, &mut one);
            assert_eq!(&parallel[2 * i..2 * i + 2], &one);
        }
    }
}

//! Straight-line or per-axis trajectories built from normalised profiles: the time map, the
//! one rule for values outside the movement, at NaN times and for the sign of zero, and the
//! evaluation driver every path (point and array, fused and multi-axis) goes through.
//!
//! A trajectory has `dims` axes. Axis d is `offset_d + scale_d * P_k(s)` with
//! s = (t - start_time) / duration and P_k one of the trajectory's normalised profiles
//! (a straight-line movement shares one profile between all axes). The nu-th time
//! derivative is `scale_d * P_k^(nu)(s) / duration^nu`.
//!
//! **The evaluation rule** ([`TimeMap::normalize`] and [`TimeMap::output`], nothing else
//! decides it): outside [start_time, end_time] the trajectory holds its boundary state (the
//! position stays at its value at the nearest end, every derivative nu >= 1 is +0.0); a NaN
//! time gives NaN in every output; no output is -0.0. Every kernel computes
//! `output(t, P^(nu)(normalize(t)))`.
//!
//! **What a trajectory refuses** (docs/accuracy.md, "Numerical contract"): a time map that
//! float64 cannot resolve, and any derivative whose scale `|scale_d| / T^nu` times the
//! profile's largest nu-th derivative is not a normal float64 (checked for positions and
//! velocities when the trajectory is built, for other `nu` when they are evaluated).

mod time_map;

pub use time_map::{check_time_map, TimeMap, MIN_DURATION_ULPS};

use crate::error::{require_finite, CoreError, Result};
use crate::numerics::{describe_magnitude, WideFloat};
use crate::profile::{NormalizedProfile, Piecewise};
use crate::via_points::profile::{PiecewiseBernstein, MAX_SHARED_AXES};
use rayon::prelude::*;
use smallvec::{smallvec, SmallVec};
use std::sync::Arc;

/// The largest magnitude of a derivative the kernels produce: a margin of 4 below
/// `f64::MAX` absorbs the rounding of the Horner sums.
const MAX_DERIVATIVE_SCALE: f64 = f64::MAX / 4.0;

/// A trajectory's reference to a normalised profile: shared (reference counted), or one of
/// the models' cached profiles, which live as long as the program. Planning from a cached
/// profile then updates no reference count (two atomic operations, a planning call's
/// largest cost after the arithmetic).
#[derive(Clone, Debug)]
pub enum ProfileRef {
    /// A profile shared by reference count.
    Shared(Arc<dyn NormalizedProfile>),
    /// A cached profile that lives as long as the program.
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
    /// Index of the axis' profile in the trajectory's profiles.
    pub profile: usize,
    /// The offset added to the scaled profile (the start position for a straight line).
    pub offset: f64,
    /// The factor of the profile (the distance `end - start` for a straight line).
    pub scale: f64,
}

/// The map of one axis for one derivative order.
#[derive(Clone, Copy, Debug)]
struct AxisMap {
    map: TimeMap,
    /// The axis does not move or the derivative is identically zero: [`TimeMap::constant`].
    constant: bool,
}

/// The value of the criterion a model minimised: known when the trajectory is built, or
/// computed from the trajectory when it is asked for (`compute(trajectory, parameter)`; the
/// trajectory is immutable, so every call gives the same value). Planning then does not pay
/// for an extended-range product nobody may read.
#[derive(Clone, Copy, Debug)]
pub enum Cost {
    /// Rounded to float64 (+inf when it overflows; NaN where the model minimises nothing).
    Known(f64),
    /// Computed when asked, in extended range, and rounded to float64.
    Deferred {
        /// The function computing the cost of a trajectory in extended range.
        compute: fn(&Trajectory, u64) -> WideFloat,
        /// The model's parameter passed to `compute` (the order, or the bits of a float64).
        parameter: u64,
    },
}

impl From<f64> for Cost {
    fn from(value: f64) -> Cost {
        Cost::Known(value)
    }
}

impl From<WideFloat> for Cost {
    fn from(value: WideFloat) -> Cost {
        Cost::Known(value.to_f64())
    }
}

/// An immutable trajectory. Cloning is cheap (profiles are shared). (Kept small: a
/// trajectory of at most 128 bytes moves without a call to memcpy.)
#[derive(Clone, Debug)]
pub struct Trajectory {
    start_time: f64,
    duration: f64,
    profiles: Profiles,
    axes: Axes,
    cost: Cost,
}

/// The maps of a trajectory's axes for one derivative order: inline up to three axes.
type Maps = SmallVec<[AxisMap; 3]>;

/// Samples per block of the multi-axis path (the block lives in L1 cache).
const BLOCK: usize = 512;
/// Samples per block of the multi-axis path for short arrays.
const SMALL_BLOCK: usize = 8;
/// Arrays at least this long are split over the rayon thread pool.
const PARALLEL_THRESHOLD: usize = 1 << 16;
/// Newly allocated outputs at least this long (8 MiB of float64, beyond the caches) are
/// written with streaming stores.
const STREAM_THRESHOLD: usize = 1 << 20;

impl Trajectory {
    /// A trajectory from profiles and axes. `cost` is the value of the criterion the model
    /// minimised (in physical units, a float64 or a [`WideFloat`] out of its range), or NaN
    /// where the model minimises nothing. Checks the time map, the axes, and the scale of
    /// positions and velocities (see the module documentation).
    pub fn new(
        start_time: f64,
        duration: f64,
        profiles: Vec<Arc<dyn NormalizedProfile>>,
        axes: Vec<Axis>,
        cost: impl Into<Cost>,
    ) -> Result<Self> {
        Trajectory::from_iters(start_time, duration, profiles, axes, cost)
    }

    /// [`Trajectory::new`] from any sequences of profiles and axes (collected straight into
    /// the trajectory's inline storage, without vectors first).
    pub(crate) fn from_iters(
        start_time: f64,
        duration: f64,
        profiles: impl IntoIterator<Item = Arc<dyn NormalizedProfile>>,
        axes: impl IntoIterator<Item = Axis>,
        cost: impl Into<Cost>,
    ) -> Result<Self> {
        Trajectory::from_parts(start_time, duration, profiles.into_iter().map(ProfileRef::Shared).collect(), axes.into_iter().collect(), cost.into())
    }

    #[inline(always)]
    fn from_parts(
        start_time: f64,
        duration: f64,
        profiles: Profiles,
        axes: Axes,
        cost: Cost,
    ) -> Result<Self> {
        check_time_map(start_time, duration)?;
        if axes.is_empty() {
            return Err(CoreError::invalid("start", "a position with at least one axis", "none"));
        }
        let mut axes = axes;
        for axis in axes.iter_mut() {
            if !(axis.profile < profiles.len() && axis.offset.is_finite() && axis.scale.is_finite()) {
                return Err(axis_error(axis, profiles.len()));
            }
            // No output is -0.0: the offset is added last.
            axis.offset += 0.0;
        }
        let trajectory = Trajectory { start_time, duration, profiles, axes, cost };
        trajectory.check_positions_and_velocities()?;
        Ok(trajectory)
    }

    /// The scale check of positions and velocities (see the module documentation), which
    /// every trajectory passes when it is built.
    #[inline(always)]
    fn check_positions_and_velocities(&self) -> Result<()> {
        for axis in &self.axes {
            self.axis_scale(axis, 0, &mut None)
                .map_err(|e| relabel(e, "end", "such that the positions are normal float64 numbers"))?;
            self.axis_scale(axis, 1, &mut None)
                .map_err(|e| relabel(e, "duration", "long enough that the velocities' scale is a normal float64"))?;
        }
        Ok(())
    }

    /// A straight-line movement from `start` to `end` with one shared profile (P(0) = 0,
    /// P(1) = 1 is the caller's responsibility).
    #[inline(always)]
    pub fn straight_line(
        start: &[f64],
        end: &[f64],
        start_time: f64,
        duration: f64,
        profile: impl Into<ProfileRef>,
        cost: impl Into<Cost>,
    ) -> Result<Self> {
        if start.len() != end.len() {
            return Err(CoreError::invalid(
                "end",
                format!("a position with as many axes as start ({})", start.len()),
                format!("{} axes", end.len()),
            ));
        }
        let axis = |(a, b): (&f64, &f64)| Axis { profile: 0, offset: *a, scale: b - a };
        // One axis inline; more in a vector of the exact size that the SmallVec adopts (one
        // allocation, without SmallVec's growth path).
        let axes = match (start, end) {
            ([a], [b]) => SmallVec::from_buf([axis((a, b))]),
            _ => SmallVec::from_vec(start.iter().zip(end).map(axis).collect()),
        };
        Trajectory::from_parts(start_time, duration, smallvec![profile.into()], axes, cost.into())
    }

    /// A 1-D movement from `start` to `end` along a cached profile (no reference count);
    /// the same checks as [`Trajectory::straight_line`].
    #[inline(always)]
    pub fn one_axis(
        start: f64,
        end: f64,
        start_time: f64,
        duration: f64,
        profile: &'static dyn NormalizedProfile,
        cost: impl Into<Cost>,
    ) -> Result<Self> {
        let axes = SmallVec::from_buf([Axis { profile: 0, offset: start, scale: end - start }]);
        Trajectory::from_parts(start_time, duration, SmallVec::from_buf([ProfileRef::Static(profile)]), axes, cost.into())
    }

    /// Time of the start, s.
    pub fn start_time(&self) -> f64 {
        self.start_time
    }

    /// Movement time T, s (a positive normal float64).
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// start_time + duration, rounded.
    pub fn end_time(&self) -> f64 {
        self.start_time + self.duration
    }

    /// `1 / (end_time - start_time)`: the interval as float64 represents it.
    fn inverse_duration(&self) -> f64 {
        1.0 / (self.end_time() - self.start_time)
    }

    /// The number of axes (at least 1); each evaluated time gives `dims` outputs.
    pub fn dims(&self) -> usize {
        self.axes.len()
    }

    /// The affine map of each axis (`dims` entries).
    pub fn axes(&self) -> &[Axis] {
        &self.axes
    }

    /// The normalised profiles the axes refer to.
    pub fn profiles(&self) -> &[ProfileRef] {
        &self.profiles
    }

    /// The 1-D trajectory of axis `d` (`d < dims`): the same profile, time map and checked
    /// scales; its cost is NaN (a criterion belongs to the whole movement). An
    /// `InvalidArgument` error names `axis` when `d >= dims()`.
    pub fn axis_trajectory(&self, d: usize) -> Result<Trajectory> {
        let Some(&axis) = self.axes.get(d) else {
            return Err(CoreError::invalid("axis", format!("an axis index below dims ({})", self.dims()), d));
        };
        Ok(Trajectory {
            start_time: self.start_time,
            duration: self.duration,
            profiles: smallvec![self.profiles[axis.profile].clone()],
            axes: smallvec![Axis { profile: 0, ..axis }],
            cost: Cost::Known(f64::NAN),
        })
    }

    /// The criterion's value (physical units) rounded to float64: NaN where the model
    /// minimises nothing, +inf above `f64::MAX` ([`Trajectory::checked_cost`] refuses it),
    /// gradual underflow (subnormal or 0) below `f64::MIN_POSITIVE`.
    pub fn cost(&self) -> f64 {
        match self.cost {
            Cost::Known(value) => value,
            Cost::Deferred { compute, parameter } => compute(self, parameter).to_f64(),
        }
    }

    /// The criterion's value (physical units) as [`Trajectory::cost`], or an IllConditioned
    /// error (argument `duration`) when it overflows float64. NaN where the model minimises
    /// nothing.
    pub fn checked_cost(&self) -> Result<f64> {
        let cost = self.cost();
        if cost.is_infinite() {
            return Err(CoreError::ill_conditioned(
                "duration",
                "such that the criterion's value (cost) is at most 1.8e308 (float64)",
                format!("{:?} (the cost overflows)", self.duration),
            )
            .with_detail("plan in other units (a longer duration or a smaller distance) to compare such costs"));
        }
        Ok(cost)
    }

    /// Check that the nu-th derivative can be evaluated within the accuracy contract (what
    /// every evaluation checks first): an IllConditioned error naming `nu` when it is beyond
    /// a non-polynomial profile's [`NormalizedProfile::max_derivative`] or its scale is not
    /// a normal float64.
    pub fn check_derivative(&self, nu: usize) -> Result<()> {
        self.with_maps(nu, |_| ())
    }

    /// Run `f` with the checked maps of the nu-th derivative (positions checked when built;
    /// the scale of the others checked now, the velocities' again as when built).
    #[inline]
    fn with_maps<T>(&self, nu: usize, f: impl FnOnce(&[AxisMap]) -> T) -> Result<T> {
        let mut maps = Maps::new();
        let mut time_power = None;
        let inverse_duration = self.inverse_duration();
        for axis in self.axes.iter() {
            let scale = match nu {
                // Checked when built; constant when the axis does not move or the profile is 0.
                0 => Some(axis.scale).filter(|s| *s != 0.0 && self.profiles[axis.profile].derivative_bound(0) != Some(0.0)),
                _ => self.axis_scale(axis, nu, &mut time_power)?,
            };
            maps.push(self.axis_map(axis, nu, scale, inverse_duration));
        }
        Ok(f(&maps))
    }

    /// The map of one axis for the nu-th derivative with its checked scale (None: constant).
    #[inline]
    fn axis_map(&self, axis: &Axis, nu: usize, scale: Option<f64>, inverse_duration: f64) -> AxisMap {
        let map = TimeMap {
            start: self.start_time,
            end: self.end_time(),
            inverse_duration,
            scale: scale.unwrap_or(0.0),
            offset: if nu == 0 { axis.offset } else { 0.0 },
            zero_outside: nu > 0,
            stream: false,
        };
        AxisMap { map, constant: scale.is_none() }
    }

    /// The checked scale `axis.scale / T^nu` of one axis' nu-th derivative, or None when the
    /// output is constant (the axis does not move, or the derivative is identically zero).
    /// `time_power` caches `T^-nu` between the axes.
    #[inline(always)]
    fn axis_scale(&self, axis: &Axis, nu: usize, time_power: &mut Option<WideFloat>) -> Result<Option<f64>> {
        let profile = &self.profiles[axis.profile];
        let bound = profile.derivative_bound(nu);
        let identically_zero = bound == Some(0.0);
        if let Some(max) = profile.max_derivative() {
            if nu > max && !identically_zero {
                return Err(beyond_max_derivative(nu, max));
            }
        }
        if axis.scale == 0.0 || identically_zero {
            return Ok(None);
        }
        let bound = bound.unwrap_or(1.0);
        let in_range = |largest: f64| (f64::MIN_POSITIVE..=MAX_DERIVATIVE_SCALE).contains(&largest.abs());
        let checked = if nu == 0 {
            // No power of the duration: float64 itself (the same roundings as below).
            in_range(axis.scale * bound).then_some(axis.scale)
        } else if nu == 1 && time_power.is_none() && (1.0 / self.duration).is_normal() {
            // In float64 (the same two roundings as the extended-range product when every
            // intermediate is a normal float64, which is checked).
            let factor = axis.scale * (1.0 / self.duration);
            (factor.is_normal() && in_range(factor * bound)).then_some(factor)
        } else {
            return self.wide_axis_scale(axis, nu, bound, time_power);
        };
        match checked {
            Some(scale) => Ok(Some(scale)),
            None => Err(self.axis_scale_error(axis, nu, bound)),
        }
    }

    /// [`Trajectory::axis_scale`] in extended range (derivatives beyond the velocity, or
    /// durations whose reciprocal is not a normal float64).
    #[inline(never)]
    fn wide_axis_scale(&self, axis: &Axis, nu: usize, bound: f64, time_power: &mut Option<WideFloat>) -> Result<Option<f64>> {
        let power = *time_power.get_or_insert_with(|| WideFloat::from_f64(self.duration).powi(-(nu as i64)));
        let factor = WideFloat::from_f64(axis.scale).mul(power);
        let largest = factor.mul(WideFloat::from_f64(bound)).to_normal_f64();
        match (factor.to_normal_f64(), largest) {
            (Some(scale), Some(largest)) if largest.abs() <= MAX_DERIVATIVE_SCALE => Ok(Some(scale)),
            _ => Err(self.axis_scale_error(axis, nu, bound)),
        }
    }

    /// The error of a derivative scale outside the normal float64 range.
    #[cold]
    #[inline(never)]
    fn axis_scale_error(&self, axis: &Axis, nu: usize, bound: f64) -> CoreError {
        let power = WideFloat::from_f64(self.duration).powi(-(nu as i64));
        let magnitude = WideFloat::from_f64(axis.scale).mul(power).mul(WideFloat::from_f64(bound));
        scale_error(nu, magnitude)
    }

    /// The nu-th derivative (units per s^nu) of every axis at the time `t` (s), into `out`
    /// (length `dims`), by the rule of the module documentation (the boundary state outside
    /// the movement, NaN at a NaN time). The same bits as `t` inside an array given to
    /// [`Trajectory::evaluate`].
    ///
    /// Errors: InvalidArgument (argument `out`) for an `out` of another length;
    /// IllConditioned (argument `nu`) as [`Trajectory::check_derivative`].
    pub fn evaluate_at(&self, t: f64, nu: usize, out: &mut [f64]) -> Result<()> {
        self.check_output(1, out.len())?;
        self.with_maps(nu, |maps| self.evaluate_serial(&[t], nu, maps, out, false))
    }

    /// The nu-th derivative (units per s^nu) at every time of `t` (s) into `out`, laid out
    /// row-major as `(t.len(), dims)`: `out[i * dims + d]` is axis d at `t[i]`. Any `nu` of a
    /// polynomial profile (0.0 beyond its degree); large arrays are evaluated in parallel
    /// (rayon), with the same bits.
    ///
    /// Errors: InvalidArgument (argument `out`) when `out.len() != t.len() * dims`;
    /// IllConditioned (argument `nu`) as [`Trajectory::check_derivative`].
    pub fn evaluate(&self, t: &[f64], nu: usize, out: &mut [f64]) -> Result<()> {
        self.evaluate_with(t, nu, out, false)
    }

    /// Like [`Trajectory::evaluate`] for an `out` that was just allocated (not in any cache):
    /// large outputs are then written with streaming stores, which measured faster there
    /// (and slower into an array that is reused, so `evaluate` does not).
    pub fn evaluate_new(&self, t: &[f64], nu: usize, out: &mut [f64]) -> Result<()> {
        self.evaluate_with(t, nu, out, true)
    }

    fn check_output(&self, samples: usize, length: usize) -> Result<()> {
        if length != samples * self.dims() {
            return Err(CoreError::invalid(
                "out",
                format!("of length t.len() * dims = {}", samples * self.dims()),
                length,
            ));
        }
        Ok(())
    }

    fn evaluate_with(&self, t: &[f64], nu: usize, out: &mut [f64], fresh: bool) -> Result<()> {
        self.check_output(t.len(), out.len())?;
        let dims = self.dims();
        let stream = fresh && out.len() >= STREAM_THRESHOLD;
        self.with_maps(nu, |maps| {
            if t.len() >= PARALLEL_THRESHOLD {
                let chunk = BLOCK * 16;
                t.par_chunks(chunk)
                    .zip(out.par_chunks_mut(chunk * dims))
                    .for_each(|(tc, oc)| self.evaluate_serial(tc, nu, maps, oc, stream));
            } else {
                self.evaluate_serial(t, nu, maps, out, stream);
            }
        })
    }

    /// One pass over `t`: a 1-D trajectory straight through its profile's fused kernel; axes
    /// whose profiles share their pieces (a via-point movement) through one fused kernel for
    /// all of them ([`Trajectory::evaluate_shared_pieces`]); other axes block by block, each
    /// profile evaluated once per block (identity scale) and each axis mapped by the same
    /// [`TimeMap::output`].
    fn evaluate_serial(&self, t: &[f64], nu: usize, maps: &[AxisMap], out: &mut [f64], stream: bool) {
        let dims = self.dims();
        if dims == 1 {
            let AxisMap { mut map, constant } = maps[0];
            if constant {
                for (x, o) in t.iter().zip(out.iter_mut()) {
                    *o = map.constant(*x);
                }
            } else {
                map.stream = stream;
                self.profiles[self.axes[0].profile].evaluate_mapped(t, nu, &map, out);
            }
            return;
        }
        // Axes of one shared profile (a straight line) take the path below: the profile once
        // per block, mapped to every axis; look for shared pieces only with several profiles.
        if self.profiles.len() > 1 {
            if let Some(moving) = self.shared_pieces(maps) {
                self.evaluate_shared_pieces(t, nu, maps, &moving, out);
                return;
            }
        }
        // A few samples (one, in a control loop) use a small block: the block is not cleared
        // for nothing, and each sample's arithmetic does not depend on the block's length.
        if t.len() <= SMALL_BLOCK {
            self.evaluate_axes(t, nu, maps, out, &mut [0.0; SMALL_BLOCK]);
        } else {
            self.evaluate_axes(t, nu, maps, out, &mut [0.0; BLOCK]);
        }
    }

    /// The moving (not constant) axes, as (axis index, profile), when all their profiles are
    /// piecewise polynomials sharing their pieces ([`NormalizedProfile::as_piecewise`],
    /// [`PiecewiseBernstein::shares_pieces_with`]); `None` when one is not, or no axis moves.
    fn shared_pieces(&self, maps: &[AxisMap]) -> Option<SharedAxes<'_>> {
        let mut moving = SharedAxes::new();
        for (d, (axis, m)) in self.axes.iter().zip(maps).enumerate() {
            if m.constant {
                continue;
            }
            let Piecewise(profile) = self.profiles[axis.profile].as_piecewise()?;
            if moving.first().is_some_and(|(_, lead)| !profile.shares_pieces_with(lead)) {
                return None;
            }
            moving.push((d, profile));
        }
        (!moving.is_empty()).then_some(moving)
    }

    /// The multi-axis path of axes sharing their pieces (`moving`, from
    /// [`Trajectory::shared_pieces`]): when every axis moves and there are at most
    /// [`MAX_SHARED_AXES`], one fused pass straight into `out` (its row-major layout is the
    /// kernel's); otherwise block by block, groups of up to [`MAX_SHARED_AXES`] moving axes
    /// into a block buffer and from there into their columns, the constant axes by
    /// [`TimeMap::constant`]. Every value has the bits of its axis alone.
    fn evaluate_shared_pieces(&self, t: &[f64], nu: usize, maps: &[AxisMap], moving: &[(usize, &PiecewiseBernstein)], out: &mut [f64]) {
        let dims = self.dims();
        if moving.len() == dims && dims <= MAX_SHARED_AXES {
            evaluate_group(moving, maps, t, nu, out);
        } else if t.len() <= SMALL_BLOCK {
            self.evaluate_shared_blocks(t, nu, maps, moving, out, &mut [0.0; SMALL_BLOCK * MAX_SHARED_AXES]);
        } else {
            self.evaluate_shared_blocks(t, nu, maps, moving, out, &mut [0.0; BLOCK * MAX_SHARED_AXES]);
        }
    }

    /// [`Trajectory::evaluate_shared_pieces`] block by block of `values.len() /
    /// MAX_SHARED_AXES` samples, through the block buffer `values`.
    fn evaluate_shared_blocks(&self, t: &[f64], nu: usize, maps: &[AxisMap], moving: &[(usize, &PiecewiseBernstein)], out: &mut [f64], values: &mut [f64]) {
        let dims = self.dims();
        let block = values.len() / MAX_SHARED_AXES;
        for (tb, ob) in t.chunks(block).zip(out.chunks_mut(block * dims)) {
            for group in moving.chunks(MAX_SHARED_AXES) {
                let width = group.len();
                let values = &mut values[..tb.len() * width];
                evaluate_group(group, maps, tb, nu, values);
                for (k, (d, _)) in group.iter().enumerate() {
                    for (o, v) in ob.chunks_exact_mut(dims).zip(values.chunks_exact(width)) {
                        o[*d] = v[k];
                    }
                }
            }
            for (d, m) in maps.iter().enumerate().filter(|(_, m)| m.constant) {
                for (o, x) in ob.chunks_exact_mut(dims).zip(tb) {
                    o[d] = m.map.constant(*x);
                }
            }
        }
    }

    /// The multi-axis path of [`Trajectory::evaluate_serial`], block by block of
    /// `values.len()` samples.
    #[inline(always)]
    fn evaluate_axes(&self, t: &[f64], nu: usize, maps: &[AxisMap], out: &mut [f64], values: &mut [f64]) {
        let dims = self.dims();
        let block = values.len();
        let identity = TimeMap {
            start: self.start_time,
            end: self.end_time(),
            inverse_duration: maps[0].map.inverse_duration,
            ..TimeMap::NORMALIZED
        };
        for (block_index, tb) in t.chunks(block).enumerate() {
            let n = tb.len();
            let ob = &mut out[block_index * block * dims..(block_index * block + n) * dims];
            for (k, profile) in self.profiles.iter().enumerate() {
                let used = self.axes.iter().zip(maps).any(|(a, m)| a.profile == k && !m.constant);
                if used {
                    profile.evaluate_mapped(tb, nu, &identity, &mut values[..n]);
                }
                for (d, (axis, m)) in self.axes.iter().zip(maps).enumerate() {
                    if axis.profile != k {
                        continue;
                    }
                    for (i, x) in tb.iter().enumerate() {
                        ob[i * dims + d] = if m.constant { m.map.constant(*x) } else { m.map.output(*x, values[i]) };
                    }
                }
            }
        }
    }
}

/// The moving axes of a trajectory whose profiles share their pieces: (axis index, profile).
type SharedAxes<'a> = SmallVec<[(usize, &'a PiecewiseBernstein); 3]>;

/// One fused pass of a group of 1 to [`MAX_SHARED_AXES`] axes sharing their pieces, (axis
/// index, profile) each, with the maps of their axes: `out` row-major `(t.len(),
/// group.len())`.
fn evaluate_group(group: &[(usize, &PiecewiseBernstein)], maps: &[AxisMap], t: &[f64], nu: usize, out: &mut [f64]) {
    let map = |k: usize| maps[group[k].0].map;
    match *group {
        [(_, p)] => PiecewiseBernstein::evaluate_shared([p], t, nu, &[map(0)], out),
        [(_, p), (_, q)] => PiecewiseBernstein::evaluate_shared([p, q], t, nu, &[map(0), map(1)], out),
        [(_, p), (_, q), (_, r)] => PiecewiseBernstein::evaluate_shared([p, q, r], t, nu, &[map(0), map(1), map(2)], out),
        _ => unreachable!("a group holds 1 to MAX_SHARED_AXES axes"),
    }
}

/// The error of an axis that refers to no profile or whose offset or scale is not finite.
#[cold]
#[inline(never)]
fn axis_error(axis: &Axis, profiles: usize) -> CoreError {
    if axis.profile >= profiles {
        return CoreError::invalid("axes", "indices of existing profiles", axis.profile);
    }
    if let Err(error) = require_finite("start", axis.offset) {
        return error;
    }
    CoreError::invalid("end", "at a finite distance from start", "an overflowing distance").with_detail(format!("start {}", axis.offset))
}

/// The error of a derivative beyond a non-polynomial profile's largest one.
#[cold]
#[inline(never)]
fn beyond_max_derivative(nu: usize, max: usize) -> CoreError {
    CoreError::ill_conditioned("nu", format!("at most {max} for a profile that is not a polynomial (real order or Beta shapes)"), nu)
        .with_detail("float64 cannot meet the accuracy contract beyond (docs/accuracy.md); integer orders and shapes take any nu")
}

/// The error of a derivative whose scale is not a normal float64.
fn scale_error(nu: usize, magnitude: WideFloat) -> CoreError {
    CoreError::ill_conditioned(
        "nu",
        "such that the derivative's scale |end - start| / duration^nu times the profile's largest nu-th derivative is a normal float64 (at most 4.5e307)",
        format!("{nu} (scale {})", describe_magnitude(magnitude)),
    )
}

/// A construction-time failure of the position (nu = 0) or velocity (nu = 1) check, told in
/// terms of the planning arguments.
fn relabel(error: CoreError, argument: &str, requirement: &str) -> CoreError {
    let mut relabeled = CoreError::new(error.kind, argument, requirement, error.value.clone());
    relabeled.detail = Some(format!("{} ({})", error.requirement, error.value));
    relabeled
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bernstein::Bernstein;
    use crate::beta_profile::integer_beta_bernstein;
    use crate::ErrorKind;

    fn minimum_jerk() -> Trajectory {
        let profile = Arc::new(integer_beta_bernstein(3, 3));
        Trajectory::straight_line(&[1.0, 2.0], &[3.0, -2.0], 0.5, 2.0, profile, f64::NAN).unwrap()
    }

    #[test]
    fn an_axis_beyond_dims_is_an_error_naming_axis() {
        let traj = minimum_jerk();
        assert_eq!(traj.axis_trajectory(1).unwrap().dims(), 1);
        let error = traj.axis_trajectory(2).unwrap_err();
        assert_eq!((error.kind, error.argument.as_str()), (ErrorKind::InvalidArgument, "axis"));
    }

    #[test]
    fn holds_the_boundary_state_outside() {
        let traj = minimum_jerk();
        let mut out = vec![0.0; 8];
        traj.evaluate(&[0.0, 10.0, f64::NAN, 1.5], 0, &mut out).unwrap();
        assert_eq!(&out[..4], &[1.0, 2.0, 3.0, -2.0]);
        assert!(out[4].is_nan() && out[5].is_nan());
        traj.evaluate(&[0.0, 10.0, f64::NAN, 1.5], 1, &mut out).unwrap();
        assert_eq!(&out[..4], &[0.0; 4]);
        assert!(out[4].is_nan());
        // Peak velocity of minimum jerk: 15/8 L / T at the midpoint.
        assert!((out[6] - 15.0 / 8.0 * 2.0 / 2.0).abs() < 1e-14);
        // Beyond the degree: exact zeros inside and outside, NaN at NaN, for any nu.
        traj.evaluate(&[0.0, 1.0, f64::NAN, 1.5], 1 << 40, &mut out).unwrap();
        assert_eq!(out.iter().map(|v| v.to_bits()).collect::<Vec<_>>()[..4], [0u64; 4]);
        assert!(out[4].is_nan() && out[5].is_nan());
        assert_eq!(&out[6..], &[0.0, 0.0]);
    }

    #[test]
    fn no_output_is_negative_zero() {
        let profile = Arc::new(integer_beta_bernstein(3, 3));
        let traj = Trajectory::straight_line(&[-0.0], &[-1.0], 0.0, 1.0, profile, f64::NAN).unwrap();
        let t = [-1.0, 0.0, 0.5, 1.0, 2.0];
        for nu in 0..7 {
            let mut out = [1.0; 5];
            traj.evaluate(&t, nu, &mut out).unwrap();
            for v in out {
                assert!(v != 0.0 || v.is_sign_positive(), "nu={nu} {out:?}");
            }
        }
    }

    #[test]
    fn a_static_profile_reference_is_the_shared_one() {
        // one_axis (a cached profile, no reference count) and straight_line (shared) are the
        // same trajectory.
        let profile: &'static Bernstein = Box::leak(Box::new(integer_beta_bernstein(4, 4)));
        let fast = Trajectory::one_axis(0.5, -1.0, 0.25, 2.0, profile, 3.0).unwrap();
        let shared = Trajectory::straight_line(&[0.5], &[-1.0], 0.25, 2.0, Arc::new(profile.clone()), 3.0)
            .unwrap();
        assert_eq!((fast.start_time(), fast.duration(), fast.cost(), fast.axes()),
                   (shared.start_time(), shared.duration(), shared.cost(), shared.axes()));
        let t: Vec<f64> = (0..101).map(|i| -0.1 + 2.5 * i as f64 / 100.0).collect();
        for nu in 0..6 {
            let (mut a, mut b) = (vec![0.0; t.len()], vec![0.0; t.len()]);
            fast.evaluate(&t, nu, &mut a).unwrap();
            shared.evaluate(&t, nu, &mut b).unwrap();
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
                traj.evaluate(times, nu, &mut normal[offset..offset + n]).unwrap();
                traj.evaluate_new(times, nu, &mut streamed[offset..offset + n]).unwrap();
                assert_eq!(normal, streamed, "nu={nu} offset={offset}");
                let mut one = [0.0];
                for i in (0..n).step_by(100_003) {
                    traj.evaluate_at(times[i], nu, &mut one).unwrap();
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
        traj.evaluate(&t, 2, &mut parallel).unwrap();
        let mut one = [0.0; 2];
        for (i, x) in t.iter().enumerate().step_by(997) {
            traj.evaluate_at(*x, 2, &mut one).unwrap();
            assert_eq!(&parallel[2 * i..2 * i + 2], &one);
        }
    }

    /// Short arrays (the small block) and long ones (the full block) give every sample the
    /// bits of the point path, for a shared profile and for one profile per axis.
    #[test]
    fn every_array_length_gives_the_bits_of_the_point_path() {
        let shared = minimum_jerk();
        let per_axis = Trajectory::new(
            0.5,
            2.0,
            vec![Arc::new(integer_beta_bernstein(3, 3)), Arc::new(integer_beta_bernstein(2, 4)), Arc::new(integer_beta_bernstein(1, 1))],
            vec![Axis { profile: 0, offset: 1.0, scale: 2.0 }, Axis { profile: 1, offset: -1.0, scale: 0.5 }, Axis { profile: 2, offset: 0.0, scale: 0.0 }],
            f64::NAN,
        )
        .unwrap();
        for traj in [shared, per_axis] {
            let dims = traj.dims();
            for length in [1usize, 2, 7, 8, 9, 31, 511, 512, 513, 1100] {
                let t: Vec<f64> = (0..length).map(|i| 0.2 + 2.6 * i as f64 / length as f64).chain([f64::NAN]).collect();
                for nu in 0..4 {
                    let mut array = vec![0.0; t.len() * dims];
                    traj.evaluate(&t, nu, &mut array).unwrap();
                    let mut one = vec![0.0; dims];
                    for (i, x) in t.iter().enumerate() {
                        traj.evaluate_at(*x, nu, &mut one).unwrap();
                        let expected: Vec<u64> = one.iter().map(|v| v.to_bits()).collect();
                        let got: Vec<u64> = array[i * dims..(i + 1) * dims].iter().map(|v| v.to_bits()).collect();
                        assert_eq!(got, expected, "length {length}, nu {nu}, t {x}");
                    }
                }
            }
        }
    }

    /// A via-point plan (order 3, given passage times) of `dims` axes from 0 to 0.3 per axis
    /// in 0.8 s, starting at 0.25 s, and its segment boundaries (s).
    fn via_point_plan(dims: usize, count: usize) -> (Trajectory, Vec<f64>) {
        use crate::request::{EffortRequest, Entry, Order, State, Values};
        use crate::via_points::{plan_via_points, ViaRequest};
        let values = |v: Vec<f64>| if dims == 1 { Values::scalar(v[0]) } else { Values::vector(&v) };
        let via = (1..=count).map(|k| values((0..dims).map(|d| 0.3 * k as f64 / (count + 1) as f64 + 0.05 * ((3 * k + 7 * d) as f64).sin()).collect())).collect();
        let times = (1..=count).map(|k| 0.25 + 0.8 * (k as f64 + 0.1 * (k as f64).cos()) / (count + 1) as f64).collect();
        let effort = EffortRequest {
            start: Entry::Value(values(vec![0.0; dims])),
            end: Entry::Value(values(vec![0.3; dims])),
            duration: 0.8,
            order: Order::Integer(3),
            initial: State::AtRest,
            final_: State::AtRest,
            start_time: 0.25,
        };
        let plan = plan_via_points(&ViaRequest { effort, via: Some(via), via_times: Some(times) }).unwrap();
        (plan.trajectory, plan.segment_boundaries)
    }

    /// The times of the bits tests: the segment boundaries and the floats next to them, the
    /// ends, outside, NaN, then sorted and unsorted times inside, `length` in all.
    fn times_around(boundaries: &[f64], length: usize) -> Vec<f64> {
        let mut t: Vec<f64> = Vec::new();
        for b in boundaries {
            t.extend([*b, f64::from_bits(b.to_bits() - 1), f64::from_bits(b.to_bits() + 1)]);
        }
        t.extend([-1.0, 2.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY]);
        t.extend((0..length).map(|i| 0.2 + 0.9 * i as f64 / length as f64));
        t.extend((0..length).map(|i| 0.25 + 0.8 * ((i * 7919 % 1009) as f64 / 1009.0)));
        t.truncate(length);
        t
    }

    /// Each axis of a multi-axis trajectory (array and point path) gives the bits of its axis
    /// alone (`axis_trajectory`, array and point path) at every time of `t`, for every `nu`
    /// of `orders`.
    fn assert_axes_alone(traj: &Trajectory, t: &[f64], orders: std::ops::RangeInclusive<usize>, label: &str) {
        let dims = traj.dims();
        for nu in orders {
            let mut array = vec![0.0; t.len() * dims];
            traj.evaluate(t, nu, &mut array).unwrap();
            let mut row = vec![0.0; dims];
            for (i, x) in t.iter().enumerate() {
                traj.evaluate_at(*x, nu, &mut row).unwrap();
                let expected: Vec<u64> = row.iter().map(|v| v.to_bits()).collect();
                let got: Vec<u64> = array[i * dims..(i + 1) * dims].iter().map(|v| v.to_bits()).collect();
                assert_eq!(got, expected, "{label}: length {}, nu {nu}, t {x}", t.len());
            }
            for d in 0..dims {
                let alone = traj.axis_trajectory(d).unwrap();
                let mut values = vec![0.0; t.len()];
                alone.evaluate(t, nu, &mut values).unwrap();
                let mut one = [0.0];
                for (i, x) in t.iter().enumerate() {
                    alone.evaluate_at(*x, nu, &mut one).unwrap();
                    let bits = [array[i * dims + d], values[i]].map(f64::to_bits);
                    assert_eq!(bits, [one[0].to_bits(); 2], "{label}: length {}, nu {nu}, axis {d}, t {x}", t.len());
                }
            }
        }
    }

    /// The axes of a via-point movement (piecewise profiles over one set of breakpoints) are
    /// evaluated in one fused pass: every sample has the bits of each axis alone and of the
    /// point path, in 2-D and 3-D, with a constant axis, with five axes (four moving: a group
    /// of three and one), and for a movement mixing a piecewise and a polynomial profile (not fused), for
    /// array lengths around the lane and block sizes, unsorted times, NaN, times outside, at
    /// the segment boundaries, and every nu up to beyond the degree.
    #[test]
    fn shared_pieces_give_the_bits_of_each_axis_alone() {
        let (plane, plane_boundaries) = via_point_plan(2, 5);
        let (space, boundaries) = via_point_plan(3, 5);
        let shared: Vec<Arc<dyn NormalizedProfile>> = space
            .profiles()
            .iter()
            .map(|p| match p {
                ProfileRef::Shared(p) => p.clone(),
                ProfileRef::Static(_) => unreachable!("a via-point profile is shared"),
            })
            .collect();
        let axis = |profile: usize, offset: f64, scale: f64| Axis { profile, offset, scale };
        let (start, duration) = (space.start_time(), space.duration());
        // Axis 2 does not move; axes 0 and 3 share a profile; four moving axes (a group of
        // three and one).
        let five = Trajectory::new(start, duration, shared.clone(), vec![axis(0, 0.5, 2.0), axis(1, -1.0, 0.5), axis(2, 0.25, 0.0), axis(0, 0.0, -3.0), axis(2, 1.0, 0.5)], f64::NAN).unwrap();
        let with_constant = Trajectory::new(start, duration, shared.clone(), vec![axis(0, 0.5, 2.0), axis(1, 0.75, 0.0), axis(2, 0.0, 1.0)], f64::NAN).unwrap();
        let mixed = Trajectory::new(start, duration, vec![shared[0].clone(), Arc::new(integer_beta_bernstein(3, 3))], vec![axis(0, 0.0, 1.0), axis(1, 1.0, -2.0)], f64::NAN).unwrap();
        // The fused path is taken (and not for the mixed movement).
        let moving = |traj: &Trajectory| traj.with_maps(0, |maps| traj.shared_pieces(maps).map(|m| m.len())).unwrap();
        assert_eq!([&plane, &space, &five, &with_constant, &mixed].map(moving), [Some(2), Some(3), Some(4), Some(2), None]);
        let cases = [(&plane, &plane_boundaries, "2-D"), (&space, &boundaries, "3-D"), (&five, &boundaries, "5 axes"), (&with_constant, &boundaries, "constant axis"), (&mixed, &boundaries, "mixed")];
        for (traj, boundaries, label) in cases {
            for length in [0usize, 1, 7, 8, 9, 255, 256, 257, 1000] {
                assert_axes_alone(traj, &times_around(boundaries, length), 0..=7, label);
            }
        }
        // Long arrays are split over threads: the same bits.
        let t = times_around(&boundaries, PARALLEL_THRESHOLD + 777);
        for nu in [0, 2] {
            let mut array = vec![0.0; t.len() * 3];
            space.evaluate(&t, nu, &mut array).unwrap();
            for d in 0..3 {
                let mut alone = vec![0.0; t.len()];
                space.axis_trajectory(d).unwrap().evaluate(&t, nu, &mut alone).unwrap();
                assert!(alone.iter().enumerate().all(|(i, v)| v.to_bits() == array[i * 3 + d].to_bits()), "nu {nu}, axis {d}");
            }
        }
    }

    #[test]
    fn refuses_what_float64_cannot_represent() {
        let profile = || Arc::new(integer_beta_bernstein(3, 3));
        // The distance overflows.
        let e = Trajectory::straight_line(&[-1e308], &[1e308], 0.0, 1.0, profile(), 0.0).unwrap_err();
        assert_eq!(e.argument, "end");
        // Positions up to 4.5e307 in magnitude; the velocity bound 5 * 2e307 / 0.1 overflows.
        let e = Trajectory::straight_line(&[-1e307], &[1e307], 0.0, 0.1, profile(), 0.0).unwrap_err();
        assert_eq!(e.argument, "duration");
        assert!(Trajectory::straight_line(&[-1e307], &[1e307], 0.0, 10.0, profile(), 0.0).is_ok());
        let e = Trajectory::straight_line(&[-8e307], &[8e307], 0.0, 1e300, profile(), 0.0).unwrap_err();
        assert_eq!(e.argument, "end");
        // The time map cannot resolve 1 ms at 1e17 s (ulp(1e17) = 16 s).
        let e = Trajectory::straight_line(&[0.0], &[1.0], 1e17, 1e-3, profile(), 0.0).unwrap_err();
        assert_eq!((e.argument.as_str(), e.kind), ("duration", crate::ErrorKind::IllConditioned));
        // 2^20 ulp(1e3 + 1e-3) = 1.19e-7 s: 1e-6 s at start_time 1e3 is fine, 1e-7 s is not.
        assert!(Trajectory::straight_line(&[0.0], &[1.0], 1e3, 1e-6, profile(), 0.0).is_ok());
        assert!(Trajectory::straight_line(&[0.0], &[1.0], 1e3, 1e-7, profile(), 0.0).is_err());
        // Jerk of a 1 m move in 1e-103 s: 60 / 1e-309 overflows; velocity 1.9e103 does not.
        let traj = Trajectory::straight_line(&[0.0], &[1.0], 0.0, 1e-103, profile(), 0.0).unwrap();
        let mut out = [0.0];
        assert!(traj.evaluate_at(0.0, 2, &mut out).is_ok());
        let e = traj.evaluate_at(0.0, 3, &mut out).unwrap_err();
        assert_eq!(e.argument, "nu");
        assert!(traj.evaluate(&[0.0, 1.0], 0, &mut out).is_err());
    }
}

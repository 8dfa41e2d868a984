//! The time map of a trajectory and the one evaluation rule: how a time becomes a
//! normalised time s, how a profile value becomes an output (outside the movement, at NaN
//! times, the sign of zero), and which time maps float64 resolves.

use crate::error::{require_finite, require_positive, CoreError, Result};

/// The affine time map of an evaluation kernel: `s = clamp((t - start) * inverse_duration,
/// 0, 1)` and `out = scale * P(s) + offset`; with `zero_outside`, a time outside
/// `[start, end]` gives 0.0 (the derivatives of a trajectory holding its boundary state).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeMap {
    /// Time of the start, s.
    pub start: f64,
    /// Time of the end, s.
    pub end: f64,
    /// 1 / (end - start).
    pub inverse_duration: f64,
    /// The factor of the profile value.
    pub scale: f64,
    /// Never -0.0 (so that no output is -0.0).
    pub offset: f64,
    /// Whether a time outside `[start, end]` gives 0.0 (derivatives) instead of the value at
    /// the nearest end (positions).
    pub zero_outside: bool,
    /// Write the output with non-temporal (streaming) stores: for outputs much larger than
    /// the caches, which then are not read for ownership nor evicted into (a hint; kernels
    /// without streaming stores ignore it).
    pub stream: bool,
}

impl TimeMap {
    /// The identity map on normalised time s (no clamping effect inside [0, 1]).
    pub const NORMALIZED: TimeMap = TimeMap {
        start: 0.0,
        end: 1.0,
        inverse_duration: 1.0,
        scale: 1.0,
        offset: 0.0,
        zero_outside: false,
        stream: false,
    };

    /// The normalised time of `t`: `(t - start) * inverse_duration` clamped to [0, 1), and
    /// exactly 1 for `t >= end` (so the final boundary state is returned exactly, and a time
    /// before the end never lands on s = 1, where a Beta profile's derivatives can be
    /// singular). NaN fails every comparison and stays NaN; +-inf go to 1 and 0.
    #[inline(always)]
    pub fn normalize(&self, t: f64) -> f64 {
        const BELOW_ONE: f64 = 1.0 - f64::EPSILON / 2.0;
        let s = (t - self.start) * self.inverse_duration;
        let s = if s < 0.0 { 0.0 } else { s };
        let s = if s > BELOW_ONE { BELOW_ONE } else { s };
        if t >= self.end { 1.0 } else { s }
    }

    /// The output at time `t` for the profile value `p = P^(nu)(normalize(t))`:
    /// `scale * p + offset` (two roundings, no fused multiply-add, so every processor gives
    /// the same bits), or 0.0 outside `[start, end]` with `zero_outside`. NaN stays NaN; a
    /// zero is +0.0 (the offset is never -0.0).
    #[inline(always)]
    pub fn output(&self, t: f64, p: f64) -> f64 {
        if self.zero_outside {
            self.output_as::<true>(t, p)
        } else {
            self.output_as::<false>(t, p)
        }
    }

    /// [`TimeMap::output`] with `zero_outside` known at compile time (`ZERO_OUTSIDE` must
    /// equal it): the kernels hoist the test out of their loops.
    #[inline(always)]
    pub fn output_as<const ZERO_OUTSIDE: bool>(&self, t: f64, p: f64) -> f64 {
        let value = self.scale * p + self.offset;
        if ZERO_OUTSIDE {
            let outside = (t < self.start) | (t > self.end);
            if outside { 0.0 } else { value }
        } else {
            value
        }
    }

    /// The output of an axis that does not move (or a derivative that is identically
    /// zero): the offset, or 0.0 outside, or NaN for a NaN time, whatever the profile.
    #[inline(always)]
    pub fn constant(&self, t: f64) -> f64 {
        self.output(t, 0.0 * self.normalize(t))
    }
}

/// How many ulps of `|start_time| + duration` a duration must span at least: then float64
/// times resolve the movement in 2^20 (about 10^6) steps.
pub const MIN_DURATION_ULPS: f64 = 1048576.0;

/// The unit in the last place of a positive finite float.
#[inline(always)]
fn ulp(x: f64) -> f64 {
    f64::from_bits(x.to_bits() + 1) - x
}

/// Check the time map of a movement: `start_time` finite, `duration` a positive normal
/// float64 with a finite end time, and `duration >= 2^20 ulp(|start_time| + duration)`.
/// Returns end_time.
#[inline(always)]
pub fn check_time_map(start_time: f64, duration: f64) -> Result<f64> {
    let end_time = start_time + duration;
    let valid = start_time.is_finite()
        && duration.is_finite()
        && duration >= f64::MIN_POSITIVE
        && end_time.is_finite()
        && duration >= MIN_DURATION_ULPS * ulp(start_time.abs() + duration);
    if valid {
        Ok(end_time)
    } else {
        time_map_failure(start_time, duration)
    }
}

/// The first failed check of [`check_time_map`], in its order.
#[cold]
#[inline(never)]
fn time_map_failure(start_time: f64, duration: f64) -> Result<f64> {
    require_finite("start_time", start_time)?;
    require_positive("duration", duration)?;
    if duration < f64::MIN_POSITIVE {
        return Err(CoreError::ill_conditioned(
            "duration",
            format!("a normal float64 (at least {:e} s)", f64::MIN_POSITIVE),
            format!("{duration:?}"),
        )
        .with_detail("1 / duration would overflow"));
    }
    let end_time = start_time + duration;
    if !end_time.is_finite() {
        return Err(CoreError::invalid("duration", "such that start_time + duration is finite", format!("{duration:?}"))
            .with_detail(format!("start_time is {start_time:?}")));
    }
    let reach = start_time.abs() + duration;
    let resolution = MIN_DURATION_ULPS * ulp(reach);
    if !(duration >= resolution) {
        return Err(CoreError::ill_conditioned(
            "duration",
            format!("at least 2^20 ulp(|start_time| + duration) = {resolution:?} s"),
            format!("{duration:?}"),
        )
        .with_detail(format!(
            "float64 times near start_time = {start_time:?} cannot resolve a shorter movement (end_time would be {end_time:?})"
        )));
    }
    Ok(end_time)
}

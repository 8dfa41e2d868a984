//! Sampling a movement at a rate: the times from its start to its end.

use crate::error::{require_finite, require_positive, require_sample_count, Result};

/// Times from `start_time` to `start_time + duration` (s) at `rate` samples per second; the end
/// time is always the last sample (appended when the grid does not reach it within 1e-9 of a
/// sample period, substituted when it does). At most [`crate::error::MAX_SAMPLES`] samples.
pub fn sample_times(start_time: f64, duration: f64, rate: f64) -> Result<Vec<f64>> {
    require_finite("start_time", start_time)?;
    require_positive("duration", duration)?;
    require_positive("rate", rate)?;
    let intervals = (duration * rate + 1e-9).floor();
    let count = require_sample_count("rate", intervals + 2.0)? - 1;
    let end_time = start_time + duration;
    let mut times: Vec<f64> = (0..count).map(|k| start_time + k as f64 / rate).collect();
    let last = *times.last().unwrap_or(&start_time);
    if end_time - last > 1e-9 / rate {
        times.push(end_time);
    } else if let Some(last) = times.last_mut() {
        *last = end_time;
    }
    Ok(times)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_exactly_at_the_end_time() {
        let t = sample_times(0.25, 0.5, 200.0).unwrap();
        assert_eq!(t.len(), 101);
        assert_eq!(*t.last().unwrap(), 0.75);
        let t = sample_times(0.0, 0.3333, 10.0).unwrap();
        assert_eq!(t.len(), 5);
        assert_eq!(*t.last().unwrap(), 0.3333);
        assert!(sample_times(0.0, 1.0, 1e12).is_err());
        assert!(sample_times(0.0, 1.0, 0.0).is_err());
    }
}

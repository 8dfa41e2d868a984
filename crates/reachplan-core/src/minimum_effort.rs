//! The minimum-effort family of paper Section II.
//!
//! Minimise J = 1/2 int_0^T (x^(n))^2 dt for the n-th order integrator. The optimum is the
//! polynomial of degree 2n - 1 fixed by the 2n boundary values (eqs. 2-5); rest to rest it is
//! the regularized incomplete Beta function I_s(n, n) (eq. 16), whose Bernstein coefficients are
//! n zeros followed by n ones. Real (fractional) orders and asymmetric shapes use the Beta
//! profile of eq. 17 (see [`crate::beta_profile`]).

use crate::beta_profile::{integer_beta_bernstein, BetaProfile};
use crate::bernstein::Bernstein;
use crate::error::{require_finite, require_positive, CoreError, Result};
use crate::numerics::WideFloat;
use crate::profile::NormalizedProfile;
use crate::trajectory::{Axis, Cost, Trajectory};
use std::sync::{Arc, OnceLock};

/// The largest supported integer order. The accuracy contract is tested up to order 40.
pub const MAX_ORDER: usize = 100;

/// The largest order that takes non-rest boundary states. Beyond it the evaluation of the
/// Bernstein form in float64 loses more than the documented accuracy inside the interval
/// (measured 1e-9 of the derivative's scale at order 25; docs/accuracy.md), so such requests
/// fail with an IllConditioned error instead of returning inaccurate values.
pub const MAX_BOUNDARY_STATE_ORDER: usize = 20;

/// Where and when a movement happens: start and end positions (one entry per axis), start
/// time and duration (s).
#[derive(Clone, Copy, Debug)]
pub struct Movement<'a> {
    /// Position at the start, one value per axis (at least one axis).
    pub start: &'a [f64],
    /// Position at the end, as many axes as `start`.
    pub end: &'a [f64],
    /// Time of the start, s (finite).
    pub start_time: f64,
    /// Movement time T, s (positive and finite).
    pub duration: f64,
}

impl Movement<'_> {
    /// Validate positions and times (the trajectory checks the time map and the scale of
    /// positions and velocities when it is built).
    #[inline(always)]
    pub fn check(&self) -> Result<()> {
        let valid = !self.start.is_empty()
            && self.start.len() == self.end.len()
            && self.start.iter().zip(self.end).all(|(a, b)| a.is_finite() && b.is_finite() && (b - a).is_finite())
            && self.start_time.is_finite()
            && self.duration.is_finite()
            && self.duration > 0.0;
        if valid {
            Ok(())
        } else {
            self.failure()
        }
    }

    /// The first failed check of [`Movement::check`], in its order.
    #[cold]
    #[inline(never)]
    fn failure(&self) -> Result<()> {
        if self.start.is_empty() {
            return Err(CoreError::invalid("start", "a position with at least one axis", "an empty vector"));
        }
        if self.start.len() != self.end.len() {
            return Err(CoreError::invalid(
                "end",
                &format!("a position with as many axes as start ({})", self.start.len()),
                format!("{} axes", self.end.len()),
            ));
        }
        for (name, values) in [("start", self.start), ("end", self.end)] {
            for v in values {
                require_finite(name, *v)?;
            }
        }
        for (a, b) in self.start.iter().zip(self.end) {
            if !(b - a).is_finite() {
                return Err(CoreError::invalid("end", "at a finite distance from start", format!("{b:?} (start {a:?})"))
                    .with_detail("end - start overflows float64"));
            }
        }
        require_finite("start_time", self.start_time)?;
        require_positive("duration", self.duration)?;
        Ok(())
    }

    /// Sum over axes of the squared displacement (float64; +inf when it overflows).
    pub fn squared_distance(&self) -> f64 {
        self.wide_squared_distance().to_f64()
    }

    /// Sum over axes of the squared displacement, without overflow (see
    /// [`wide_sum_of_squares`]).
    pub fn wide_squared_distance(&self) -> WideFloat {
        wide_sum_of_squares(self.start.iter().zip(self.end).map(|(a, b)| b - a))
    }
}

/// `sum_d L_d^2` without overflow: `m^2 sum (L_d / m)^2` with `m` the largest |L_d| (one
/// axis: `L^2` in extended range).
pub fn wide_sum_of_squares(lengths: impl Iterator<Item = f64> + Clone) -> WideFloat {
    let mut single = lengths.clone();
    if let (Some(only), None) = (single.next(), single.next()) {
        let length = WideFloat::from_f64(only);
        return length.mul(length);
    }
    let largest = lengths.clone().fold(0.0f64, |m, l| m.max(l.abs()));
    if largest == 0.0 {
        return WideFloat::from_f64(0.0);
    }
    let ratios: f64 = lengths.map(|l| (l / largest) * (l / largest)).sum();
    let m = WideFloat::from_f64(largest);
    m.mul(m).mul(WideFloat::from_f64(ratios))
}

/// The effort cost in physical units, `1/2 L^2 c T^(1-2n)`, of a normalised cost `c` (for a
/// unit distance, `int_0^1 (xbar^(n))^2 ds`) times the squared distance: in extended range,
/// so that neither `T^(1-2n)` nor the factorials overflow on the way (the rounded result
/// may: see [`Trajectory::checked_cost`]).
pub fn physical_effort_cost(normalized: WideFloat, order: usize, duration: f64) -> WideFloat {
    WideFloat::from_f64(0.5)
        .mul(normalized)
        .mul(WideFloat::from_f64(duration).powi(1 - 2 * order as i64))
}

/// Check an integer order.
#[inline(always)]
pub fn require_order(order: usize) -> Result<usize> {
    if (1..=MAX_ORDER).contains(&order) {
        Ok(order)
    } else {
        Err(order_refused(order))
    }
}

#[cold]
#[inline(never)]
fn order_refused(order: usize) -> CoreError {
    CoreError::invalid("order", &format!("an integer from 1 to {MAX_ORDER}"), order)
}

/// The closed-form minimal cost of the normalised rest-to-rest problem:
/// int_0^1 (xbar^(n))^2 ds = (2n-1)! (2n-2)! / ((n-1)!)^2 (docs/notation.md), as the exact
/// products (2n-1)!/(n-1)! (2n-2)!/(n-1)! in extended range (~1e429 at n = 100).
pub fn normalized_rest_to_rest_cost(order: usize) -> WideFloat {
    WideFloat::product_of_integers(order, 2 * order).mul(WideFloat::product_of_integers(order, 2 * order - 1))
}

/// The effort criterion 1/2 int (x^(n))^2 dt of profile-based axes, exactly from the
/// Bernstein coefficients (+inf when the integral overflows float64).
fn effort_cost(profiles: &[Bernstein], axes: &[Axis], order: usize, duration: f64) -> WideFloat {
    let integrals: Vec<f64> = profiles
        .iter()
        .map(|p| p.integral_of_squared_derivative(order))
        .map(|v| if v.is_finite() { v } else { f64::INFINITY })
        .collect();
    let total: f64 = axes.iter().map(|a| a.scale * a.scale * integrals[a.profile]).sum();
    physical_effort_cost(WideFloat::from_f64(total), order, duration)
}

/// The normalised rest-to-rest profile I_s(n, n) of integer order n. It is built once per
/// order and shared by every rest-to-rest movement of that order (profiles are immutable), so
/// planning does not rebuild the Bernstein tables.
pub fn rest_to_rest_profile(order: usize) -> Result<Arc<Bernstein>> {
    Ok(cached_rest_to_rest(order)?.0.clone())
}

/// (profile, normalised cost) of order n, built once.
#[inline(always)]
fn cached_rest_to_rest(order: usize) -> Result<&'static (Arc<Bernstein>, WideFloat)> {
    static PROFILES: [OnceLock<(Arc<Bernstein>, WideFloat)>; MAX_ORDER + 1] =
        [const { OnceLock::new() }; MAX_ORDER + 1];
    require_order(order)?;
    Ok(PROFILES[order].get_or_init(|| {
        (Arc::new(integer_beta_bernstein(order, order)), normalized_rest_to_rest_cost(order))
    }))
}

/// Rest-to-rest minimum effort of integer order n (eq. 16). The cost, the closed form
/// `1/2 L^2 (2n-1)!(2n-2)!/((n-1)!)^2 T^(1-2n)`, is computed when it is asked for.
#[inline(always)]
pub fn rest_to_rest(movement: Movement, order: usize) -> Result<Trajectory> {
    movement.check()?;
    rest_to_rest_of_checked(movement, order)
}

/// [`rest_to_rest`] of a movement whose positions (non-empty, as many axes, finite), start
/// time and duration the caller has checked as [`Movement::check`] does: only the distances
/// are left (their overflow is `check`'s error).
#[inline(always)]
pub(crate) fn rest_to_rest_of_checked(movement: Movement, order: usize) -> Result<Trajectory> {
    if !movement.start.iter().zip(movement.end).all(|(a, b)| (b - a).is_finite()) {
        movement.check()?;
    }
    let (shared, _) = cached_rest_to_rest(order)?;
    // The cached profile lives as long as the program: referenced without a count.
    let profile: &'static dyn NormalizedProfile = shared.as_ref();
    let cost = Cost::Deferred { compute: rest_to_rest_cost, parameter: order as u64 };
    match (movement.start, movement.end) {
        ([start], [end]) => Trajectory::one_axis(*start, *end, movement.start_time, movement.duration, profile, cost),
        (start, end) => Trajectory::straight_line(start, end, movement.start_time, movement.duration, profile, cost),
    }
}

/// The cost of a rest-to-rest trajectory of `order` (its axes' scales are the distances).
fn rest_to_rest_cost(trajectory: &Trajectory, order: u64) -> WideFloat {
    let order = order as usize;
    match cached_rest_to_rest(order) {
        Ok((_, normalized)) => {
            let squared = wide_sum_of_squares(trajectory.axes().iter().map(|axis| axis.scale));
            physical_effort_cost(squared.mul(*normalized), order, trajectory.duration())
        }
        // The order was checked when the trajectory was planned.
        Err(_) => WideFloat::NAN,
    }
}

/// Minimum effort of integer order n between arbitrary boundary states (eq. 5).
///
/// `initial[i][d]` and `final_[i][d]` are the (i+1)-th time derivatives at the start and the
/// end on axis d, for i < n - 1; missing trailing derivatives are zero.
pub fn with_boundary_states(
    movement: Movement,
    order: usize,
    initial: &[Vec<f64>],
    final_: &[Vec<f64>],
) -> Result<Trajectory> {
    movement.check()?;
    require_order(order)?;
    let dims = movement.start.len();
    for (name, states) in [("initial", initial), ("final", final_)] {
        if states.len() > order - 1 {
            return Err(CoreError::invalid(
                name,
                &format!("at most order - 1 = {} derivatives (1..{})", order - 1, order - 1),
                format!("{} values", states.len()),
            ));
        }
        for (i, values) in states.iter().enumerate() {
            if values.len() != dims {
                return Err(CoreError::invalid(
                    &format!("{name}[{i}]"),
                    &format!("a value per axis ({dims})"),
                    format!("{} values", values.len()),
                ));
            }
            for v in values {
                require_finite(&format!("{name}[{i}]"), *v)?;
            }
        }
    }
    let at_rest = initial.iter().chain(final_).all(|v| v.iter().all(|x| *x == 0.0));
    if at_rest {
        return rest_to_rest(movement, order);
    }
    if order > MAX_BOUNDARY_STATE_ORDER {
        return Err(CoreError::ill_conditioned(
            "order",
            format!("at most {MAX_BOUNDARY_STATE_ORDER} for movements that do not start and end at rest"),
            order,
        )
        .with_detail("float64 cannot meet the accuracy contract beyond (docs/accuracy.md)"));
    }
    let duration = movement.duration;
    let mut profiles = Vec::with_capacity(dims);
    let mut axes = Vec::with_capacity(dims);
    for d in 0..dims {
        // Derivatives with respect to s = t / T: x^(i)_s = T^i x^(i)_t.
        let mut start_data = vec![0.0; order];
        let mut end_data = vec![0.0; order];
        start_data[0] = movement.start[d];
        end_data[0] = movement.end[d];
        for (name, states, data) in [("initial", initial, &mut start_data), ("final", final_, &mut end_data)] {
            for (i, values) in states.iter().enumerate() {
                data[i + 1] = values[d] * duration.powi(i as i32 + 1);
                if !data[i + 1].is_finite() {
                    return Err(CoreError::invalid(
                        &format!("{name}[{i}]"),
                        format!("such that {name}[{i}] * duration^{} is finite", i + 1),
                        values[d],
                    ));
                }
            }
        }
        profiles.push(Bernstein::from_endpoint_derivatives(&start_data, &end_data));
        axes.push(Axis { profile: d, offset: 0.0, scale: 1.0 });
    }
    let cost = effort_cost(&profiles, &axes, order, duration);
    let shared: Vec<Arc<dyn NormalizedProfile>> =
        profiles.into_iter().map(|p| Arc::new(p) as Arc<dyn NormalizedProfile>).collect();
    Trajectory::new(movement.start_time, duration, shared, axes, cost)
}

/// Whether a real order is an integer (then the exact integer model is used).
pub fn integer_order(order: f64) -> Option<usize> {
    if order.fract() == 0.0 && order >= 1.0 && order <= MAX_ORDER as f64 {
        Some(order as usize)
    } else {
        None
    }
}

/// Rest-to-rest profile I_s(order, order) for a real order >= 1 (Fig. 2). For an integer
/// order this is exactly [`rest_to_rest`], with the effort cost; for a fractional order the
/// cost is that of the criterion I_s(a, a) does minimise,
/// 1/2 int xdot^2 / (s (1 - s))^(a-1) dt = 1/2 L^2 / (T B(a, a)) (docs/notation.md).
pub fn fractional(movement: Movement, order: f64) -> Result<Trajectory> {
    if !(order.is_finite() && order >= 1.0 && order <= MAX_ORDER as f64) {
        return Err(CoreError::invalid(
            "order",
            &format!("a real number from 1 to {MAX_ORDER}"),
            order,
        ));
    }
    match integer_order(order) {
        Some(n) => rest_to_rest(movement, n),
        None => beta(movement, order, order),
    }
}

/// The asymmetric Beta profile I_s(a, b) of eq. 17, for real a, b >= 1. The cost is the
/// weighted-velocity criterion it minimises, 1/2 int xdot^2 / (s^(a-1) (1-s)^(b-1)) dt =
/// 1/2 L^2 / (T B(a, b)).
pub fn beta(movement: Movement, a: f64, b: f64) -> Result<Trajectory> {
    movement.check()?;
    let shape = BetaProfile::new(a, b)?;
    let cost = WideFloat::from_f64(0.5)
        .mul(movement.wide_squared_distance())
        .mul(WideFloat::from_f64(shape.inverse_beta()))
        .div(WideFloat::from_f64(movement.duration));
    let profile: Arc<dyn NormalizedProfile> = match (integer_order(a), integer_order(b)) {
        (Some(na), Some(nb)) => Arc::new(integer_beta_bernstein(na, nb)),
        _ => Arc::new(shape),
    };
    Trajectory::straight_line(
        movement.start,
        movement.end,
        movement.start_time,
        movement.duration,
        profile,
        cost,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn movement<'a>(start: &'a [f64], end: &'a [f64]) -> Movement<'a> {
        Movement { start, end, start_time: 0.0, duration: 1.0 }
    }

    #[test]
    fn closed_form_costs() {
        let expected = [1.0, 12.0, 720.0, 100800.0];
        for (n, e) in expected.iter().enumerate() {
            assert_eq!(normalized_rest_to_rest_cost(n + 1).to_f64(), *e);
        }
    }

    #[test]
    fn bernstein_cost_equals_closed_form() {
        // The Gram-matrix sum cancels for alternating coefficients; in double-double it
        // stays at rounding level up to order 30 (float64 alone: 1e-11 at order 12).
        for n in 1..=30 {
            let p = integer_beta_bernstein(n, n);
            let exact = normalized_rest_to_rest_cost(n).to_f64();
            let integral = p.integral_of_squared_derivative(n);
            assert!((integral - exact).abs() <= 1e-14 * exact, "n={n}: {integral} vs {exact}");
        }
    }

    #[test]
    fn rejects_bad_input() {
        assert!(rest_to_rest(movement(&[0.0], &[1.0]), 0).is_err());
        assert!(rest_to_rest(movement(&[0.0], &[f64::NAN]), 3).is_err());
        assert!(rest_to_rest(movement(&[0.0], &[1.0, 2.0]), 3).is_err());
        let too_many = vec![vec![0.0]; 3];
        assert!(with_boundary_states(movement(&[0.0], &[1.0]), 3, &too_many, &[]).is_err());
        assert!(fractional(movement(&[0.0], &[1.0]), 0.5).is_err());
        assert!(beta(movement(&[0.0], &[1.0]), 2.0, 0.99).is_err());
    }
}

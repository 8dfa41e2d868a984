//! The planned trajectory handed to JavaScript: the core's trajectory with the model's data
//! (switch times, via times, arcs), evaluated over whole `Float64Array`s in one call.

use crate::convert;
use crate::errors::{CoreFailure, Result};
use reachplan_core::bounded_effort::AxisArcs;
use reachplan_core::request::Order;
use reachplan_core::Trajectory;
use wasm_bindgen::prelude::*;

/// The model-specific data of a plan.
pub enum Details {
    /// Minimum effort (rest to rest, boundary states, conditions, fractional): its canonical order.
    Effort { order: Order },
    /// The Beta profile (no order).
    Beta,
    /// Minimum time of order n.
    MinimumTime { order: usize },
    /// Bounded-control minimum effort: order n and the arcs of every axis.
    BoundedEffort { order: usize, arcs: Vec<AxisArcs> },
    /// Minimum effort through via points: order n and the passage times (s).
    Via { order: usize, via_times: Vec<f64> },
    /// The double-step target jump of order n.
    TargetJump { order: usize },
    /// A superposition (no order, no criterion).
    Superposition,
}

/// A planned movement (made by the planning functions of this crate, not directly).
#[wasm_bindgen]
pub struct Plan {
    pub(crate) trajectory: Trajectory,
    details: Details,
}

impl Plan {
    pub fn new(trajectory: Trajectory, details: Details) -> Plan {
        Plan { trajectory, details }
    }
}

#[wasm_bindgen]
impl Plan {
    /// Time of the start, s.
    pub fn start_time(&self) -> f64 {
        self.trajectory.start_time()
    }

    /// Movement time, s.
    pub fn duration(&self) -> f64 {
        self.trajectory.duration()
    }

    /// Time of the end, s.
    pub fn end_time(&self) -> f64 {
        self.trajectory.end_time()
    }

    /// Number of axes.
    pub fn dims(&self) -> usize {
        self.trajectory.dims()
    }

    /// The order of the model (a real number for a fractional order); None for the Beta
    /// profile and a superposition.
    pub fn order(&self) -> Option<f64> {
        match &self.details {
            Details::Effort { order: Order::Integer(n) } => Some(*n as f64),
            Details::Effort { order: Order::Real(x) } => Some(*x),
            Details::MinimumTime { order } | Details::BoundedEffort { order, .. } | Details::Via { order, .. } | Details::TargetJump { order } => {
                Some(*order as f64)
            }
            Details::Beta | Details::Superposition => None,
        }
    }

    /// The criterion's value (NaN where the model minimises nothing); an IllConditioned
    /// failure when it overflows float64.
    pub fn cost(&self) -> Result<f64> {
        Ok(self.trajectory.checked_cost()?)
    }

    /// `[time, speed]` of the peak speed (s, m/s).
    pub fn peak(&self) -> Result<Vec<f64>> {
        let (time, speed) = match &self.details {
            // As the Python binding: the symmetric bang-bang movement's speed peaks at T/2.
            Details::MinimumTime { .. } => {
                let middle = self.trajectory.start_time() + 0.5 * self.trajectory.duration();
                let mut velocity = vec![0.0; self.trajectory.dims()];
                self.trajectory.evaluate_at(middle, 1, &mut velocity)?;
                (middle, velocity.iter().map(|v| v * v).sum::<f64>().sqrt())
            }
            _ => reachplan_core::peak::peak_speed(&self.trajectory)?,
        };
        Ok(vec![time, speed])
    }

    /// Number of axes with their own switch times: 1 for minimum time, dims for bounded
    /// effort, 0 for the other models.
    pub fn switch_axes(&self) -> usize {
        match &self.details {
            Details::MinimumTime { .. } => 1,
            Details::BoundedEffort { arcs, .. } => arcs.len(),
            _ => 0,
        }
    }

    /// The switch times (s) of axis `axis` (< `switch_axes()`): the n+1 instants of the
    /// bang-bang control of minimum time (eq. 43), or the arc boundaries of bounded effort.
    pub fn switch_times(&self, axis: usize) -> Result<Vec<f64>> {
        match &self.details {
            Details::MinimumTime { order } => {
                let (start, duration) = (self.trajectory.start_time(), self.trajectory.duration());
                Ok(reachplan_core::minimum_time::switch_times(*order, start, duration)?)
            }
            Details::BoundedEffort { arcs, .. } if axis < arcs.len() => Ok(arcs[axis].switch_times.clone()),
            _ => Err(CoreFailure::internal("axis", "no switch times on this axis")),
        }
    }

    /// The kind of each arc of axis `axis` of bounded effort (`upper`, `lower`, `singular`).
    pub fn arc_kinds(&self, axis: usize) -> Result<Vec<String>> {
        match &self.details {
            Details::BoundedEffort { arcs, .. } if axis < arcs.len() => Ok(arcs[axis].kinds.iter().map(|k| k.name().to_string()).collect()),
            _ => Err(CoreFailure::internal("axis", "no arcs on this axis")),
        }
    }

    /// The passage times of the via points (s), or None for the other models.
    pub fn via_times(&self) -> Option<Vec<f64>> {
        match &self.details {
            Details::Via { via_times, .. } => Some(via_times.clone()),
            _ => None,
        }
    }

    /// The nu-th derivative of a 1-axis movement at time `t` (s).
    pub fn value_at(&self, t: f64, nu: f64) -> Result<f64> {
        let nu = convert::count("nu", nu)?;
        let mut value = [0.0];
        self.trajectory.evaluate_at(t, nu, &mut value)?;
        Ok(value[0])
    }

    /// The nu-th derivative at the first `count` times of `times` (s) into the first `length`
    /// numbers of `out`, row-major (time, then axis); the core checks that `length` is
    /// `count * dims`.
    pub fn evaluate_buffer(&self, times: &Buffer, count: usize, nu: f64, out: &mut Buffer, length: usize) -> Result<()> {
        let nu = convert::count("nu", nu)?;
        if count > times.values.len() || length > out.values.len() {
            return Err(CoreFailure::internal("times", "more samples than the buffers hold"));
        }
        Ok(self.trajectory.evaluate(&times.values[..count], nu, &mut out.values[..length])?)
    }
}

/// Numbers in the wasm memory that JavaScript writes and reads in place (the times and the
/// values of an evaluation: one copy in, one copy out). Kept and reused between calls.
#[wasm_bindgen]
#[derive(Default)]
pub struct Buffer {
    values: Vec<f64>,
}

#[wasm_bindgen]
impl Buffer {
    /// An empty buffer.
    #[wasm_bindgen(constructor)]
    pub fn new() -> Buffer {
        Buffer::default()
    }

    /// Make room for `length` numbers (at most the core's sample limit, argument `times`) and
    /// return their address (a byte offset into the wasm memory; valid until the next call
    /// that allocates).
    pub fn reserve(&mut self, length: f64) -> Result<usize> {
        let length = reachplan_core::error::require_sample_count("times", length)?;
        if self.values.len() < length {
            self.values.resize(length, 0.0);
        }
        Ok(self.values.as_ptr() as usize)
    }
}

/// The parts of a superposition, collected one by one (a JavaScript list of plans cannot be
/// borrowed at once).
#[wasm_bindgen]
#[derive(Default)]
pub struct Parts {
    parts: Vec<Trajectory>,
}

#[wasm_bindgen]
impl Parts {
    /// No parts yet.
    #[wasm_bindgen(constructor)]
    pub fn new() -> Parts {
        Parts::default()
    }

    /// Add a part (a copy of its trajectory).
    pub fn add(&mut self, plan: &Plan) {
        self.parts.push(plan.trajectory.clone());
    }

    /// The superposition of the parts (`reachplan_core::superposition::superpose`).
    pub fn superpose(&self) -> Result<Plan> {
        let trajectory = reachplan_core::superposition::superpose(&self.parts)?;
        Ok(Plan::new(trajectory, Details::Superposition))
    }
}

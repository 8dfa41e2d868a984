// The immutable trajectory every planner returns: a JavaScript face of the wasm crate's Plan.
// Evaluation crosses into the wasm module once per block of samples (not per sample).

import * as wasm from "../pkg/reachplan_wasm.js";
import { call, ReachplanError, ReachplanTypeError, typeError } from "./errors.js";
import { integer, reals } from "./convert.js";
import { memory } from "./load.js";

const CREATE = Symbol("create");

function derivative(nu) {
  return integer("nu", nu);
}

/** The times of an evaluation: a Float64Array (as is), another typed array or number[]. */
function times(value) {
  if (value instanceof Float64Array) return value;
  return reals("times", value);
}

/**
 * Samples per crossing: the times and values of one block stay in the processor's cache
 * between the copy in, the core's kernel and the copy out.
 */
const BLOCK = 16384;
const scratch = { times: null, values: null, timesAddress: 0, valuesAddress: 0, dims: 0 };

/** The reused wasm buffers, with room for one block of `dims` axes. */
function buffers(dims) {
  if (scratch.times === null) {
    scratch.times = new wasm.Buffer();
    scratch.values = new wasm.Buffer();
    scratch.timesAddress = call(() => scratch.times.reserve(BLOCK));
  }
  if (scratch.dims < dims) {
    scratch.valuesAddress = call(() => scratch.values.reserve(BLOCK * dims));
    scratch.dims = dims;
  }
  return scratch;
}

/**
 * Evaluate `samples` (a Float64Array) into `out` (or a new Float64Array of length
 * samples.length * dims) block by block through the reused wasm buffers: one copy in, the
 * core's kernel, one copy out. The core checks the sample count and the length of `out`.
 */
function evaluateBuffered(plan, samples, nu, dims, out) {
  const count = samples.length;
  const length = out === undefined ? count * dims : out.length;
  if (length !== count * dims || count === 0) {
    // The core's error for a wrong length (or nothing to evaluate): one call over all of it.
    const times = new wasm.Buffer();
    const values = new wasm.Buffer();
    try {
      call(() => times.reserve(count));
      call(() => values.reserve(length));
      call(() => plan.evaluate_buffer(times, count, nu, values, length));
    } finally {
      times.free();
      values.free();
    }
    return out ?? new Float64Array(0);
  }
  const { times, values, timesAddress, valuesAddress } = buffers(dims);
  if (out === undefined) call(() => wasm.require_samples(length));
  const target = out ?? new Float64Array(length);
  try {
    for (let first = 0; first < count; first += BLOCK) {
      const block = Math.min(BLOCK, count - first);
      new Float64Array(memory.buffer, timesAddress, block).set(samples.subarray(first, first + block));
      call(() => plan.evaluate_buffer(times, block, nu, values, block * dims));
      // A fresh view: the call may have grown the memory (the buffer's address stays).
      target.set(new Float64Array(memory.buffer, valuesAddress, block * dims), first * dims);
    }
  } catch (error) {
    // After a trap (a panic of the core) the buffers stay borrowed: leave them, take new ones.
    if (error instanceof ReachplanError && error.kind === "Internal") Object.assign(scratch, { times: null, values: null, dims: 0 });
    throw error;
  }
  return target;
}

/** A planned movement (made by the planning functions, not directly). */
export class Trajectory {
  #plan;
  #cost;
  #peak;
  #switchTimes;
  #arcKinds;
  #viaTimes;

  constructor(token, plan, model) {
    if (token !== CREATE) throw new TypeError("a Trajectory is made by a planning function (minimumEffort, ...)");
    this.#plan = plan;
    this.model = model;
    this.startTime = plan.start_time();
    this.duration = plan.duration();
    this.endTime = plan.end_time();
    this.dims = plan.dims();
    this.order = plan.order() ?? null;
    Object.freeze(this);
  }

  /** @internal */
  static create(plan, model) {
    return new Trajectory(CREATE, plan, model);
  }

  #live() {
    if (this.#plan === null) {
      throw new ReachplanTypeError("this trajectory was released by free(); plan it again to use it", {
        argument: "trajectory",
        requirement: "not released",
        value: "released",
      });
    }
    return this.#plan;
  }

  /** @internal The wasm plan (for superpose). */
  static plan(trajectory) {
    return trajectory.#live();
  }

  /**
   * The nu-th time derivative (m/s^nu) at `t` (s): a number for a number of a 1-axis movement,
   * else a Float64Array of length t.length * dims (row-major: time, then axis).
   */
  evaluate(t, nu = 0) {
    const plan = this.#live();
    const order = derivative(nu);
    if (typeof t === "number") {
      if (this.dims === 1) return call(() => plan.value_at(t, order));
      return evaluateBuffered(plan, Float64Array.of(t), order, this.dims);
    }
    return evaluateBuffered(plan, times(t), order, this.dims);
  }

  /** evaluate(t, nu) written into `out` (a Float64Array of length t.length * dims); returns out. */
  evaluateInto(t, nu, out) {
    const plan = this.#live();
    const order = derivative(nu);
    if (!(out instanceof Float64Array)) throw typeError("out", "a Float64Array", out);
    const samples = typeof t === "number" ? Float64Array.of(t) : times(t);
    return evaluateBuffered(plan, samples, order, this.dims, out);
  }

  /** The criterion's value (NaN where the model has none, as for a superposition). */
  get cost() {
    this.#cost ??= call(() => this.#live().cost());
    return this.#cost;
  }

  #peakData() {
    this.#peak ??= call(() => this.#live().peak());
    return this.#peak;
  }

  /** The largest speed (norm of the velocity), m/s. */
  get peakSpeed() {
    return this.#peakData()[1];
  }

  /** When the speed peaks, s. */
  get peakSpeedTime() {
    return this.#peakData()[0];
  }

  /**
   * Switch times, s: the n+1 instants of minimum time's bang-bang control, or the arc
   * boundaries of bounded effort (a Float64Array; of a bounded effort of several axes, one per
   * axis); null for the other models.
   */
  get switchTimes() {
    if (this.#switchTimes === undefined) {
      const plan = this.#live();
      const axes = plan.switch_axes();
      const perAxis = [];
      for (let d = 0; d < axes; d++) perAxis.push(call(() => plan.switch_times(d)));
      this.#switchTimes = axes === 0 ? null : this.model === "minimumTime" || axes === 1 ? perAxis[0] : perAxis;
    }
    const value = this.#switchTimes;
    if (value === null) return null;
    return Array.isArray(value) ? value.map((a) => a.slice()) : value.slice();
  }

  /** The kind of each arc of bounded effort ("upper", "lower", "singular"); null otherwise. */
  get arcKinds() {
    if (this.#arcKinds === undefined) {
      const plan = this.#live();
      const axes = this.model === "boundedEffort" ? plan.switch_axes() : 0;
      const perAxis = [];
      for (let d = 0; d < axes; d++) perAxis.push(call(() => plan.arc_kinds(d)));
      this.#arcKinds = axes === 0 ? null : axes === 1 ? perAxis[0] : perAxis;
    }
    const value = this.#arcKinds;
    if (value === null) return null;
    return this.dims === 1 ? [...value] : value.map((a) => [...a]);
  }

  /** The passage times of the via points, s (a Float64Array), or null. */
  get viaTimes() {
    if (this.#viaTimes === undefined) this.#viaTimes = this.#live().via_times() ?? null;
    return this.#viaTimes === null ? null : this.#viaTimes.slice();
  }

  /** Release the wasm memory now (safe to call twice; a FinalizationRegistry also releases). */
  free() {
    if (this.#plan !== null) {
      this.#plan.free();
      this.#plan = null;
    }
  }
}

/** A trajectory of `model` from a wasm call (its failures mapped). */
export function planned(model, f) {
  return Trajectory.create(call(f), model);
}

/** The wasm Parts of a superposition of `trajectories` (checked to be trajectories). */
export function superposed(trajectories) {
  const parts = new wasm.Parts();
  try {
    trajectories.forEach((part, k) => {
      if (!(part instanceof Trajectory)) throw typeError(`trajectories[${k}]`, "a reachplan trajectory", part);
      parts.add(Trajectory.plan(part));
    });
    return planned("superpose", () => parts.superpose());
  } finally {
    parts.free();
  }
}

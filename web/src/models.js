// The models the explorer offers: their parameters (with slider ranges and defaults) and the
// call of the reachplan package each parameter set stands for.
//
// A *call* is a plain description `{ fn, options }`: `fn` names a planner of the js package
// (minimumEffort, minimumJerk, betaProfile, minimumTime, boundedEffort, targetJump) and
// `options` are its options, where a boundary entry is a number, `{ natural: true }` or
// `{ weighted: { target, normalizedWeight } }`. The page plans it (plan.js), exports it as
// code (export.js) and exposes it to the tests. Nothing here checks values: the core does.

/** Kinds of a boundary entry (initial or final velocity, acceleration). */
export const ENTRY_KINDS = ["value", "natural", "weighted"];

/** Names of the boundary derivatives the page offers, derivative order 1 and 2. */
export const BOUNDARY_DERIVATIVES = ["velocity", "acceleration"];

/** A boundary entry fixed at `value` (a hard condition). */
export function fixedEntry(value = 0) {
  return { kind: "value", value, weight: 12 };
}

function restState() {
  return [fixedEntry(0), fixedEntry(0)];
}

// Scalar parameter descriptions: key, label, unit, slider range, integer-only, and the
// argument name the core uses in its errors (for highlighting).
const START = { key: "start", label: "start", unit: "m", min: -1, max: 1, step: 0.01 };
const END = { key: "end", label: "end", unit: "m", min: -1, max: 1, step: 0.01 };
const DURATION = { key: "duration", label: "duration T", unit: "s", min: 0.05, max: 3, step: 0.01 };
const REAL_ORDER = { key: "order", label: "order n", unit: "", min: 1, max: 10, step: 0.05 };
const MAX_CONTROL = { key: "maxControl", label: "max control U", unit: "m/s^n", min: 0.1, max: 200, step: 0.1 };

/**
 * The models, in menu order. Each has a label, `dims` (1 or 2), `fields` (scalar parameters
 * with sliders), flags for the special editors (boundary states, time mode, points) and
 * `defaults()`.
 */
export const MODELS = {
  minimumEffort: {
    label: "Minimum effort (order n, real)",
    dims: 1,
    fields: [START, END, DURATION, REAL_ORDER],
    boundary: true,
    defaults: () => ({ start: 0, end: 0.3, duration: 0.5, order: 3,
                       initial: restState(), final: restState() }),
  },
  minimumJerk: {
    label: "Minimum jerk (n = 3)",
    dims: 1,
    fields: [START, END, DURATION],
    boundary: true,
    defaults: () => ({ start: 0, end: 0.3, duration: 0.5, initial: restState(), final: restState() }),
  },
  betaProfile: {
    label: "Beta profile I(a, b)",
    dims: 1,
    fields: [START, END, DURATION,
             { key: "a", label: "a (start conditions)", unit: "", min: 1, max: 10, step: 0.05 },
             { key: "b", label: "b (end conditions)", unit: "", min: 1, max: 10, step: 0.05 }],
    defaults: () => ({ start: 0, end: 0.3, duration: 0.5, a: 2.5, b: 4 }),
  },
  minimumTime: {
    label: "Minimum time (|x^(n)| <= U)",
    dims: 1,
    fields: [START, END, { ...REAL_ORDER, min: 1, max: 10, step: 1, integer: true },
             { ...MAX_CONTROL, when: (p) => p.timeMode === "maxControl" },
             { ...DURATION, when: (p) => p.timeMode === "duration" }],
    timeMode: true,
    defaults: () => ({ start: 0, end: 0.3, order: 3, timeMode: "maxControl", maxControl: 40,
                       duration: 0.6 }),
  },
  boundedEffort: {
    label: "Bounded effort (minimum x^(n-1) effort, |x^(n)| <= U)",
    dims: 1,
    fields: [START, END, DURATION, { ...REAL_ORDER, min: 2, max: 8, step: 1, integer: true },
             MAX_CONTROL],
    defaults: () => ({ start: 0, end: 0.3, duration: 0.75, order: 3, maxControl: 40 }),
  },
  targetJump: {
    label: "Target jump (double step, 2-D)",
    dims: 2,
    fields: [DURATION,
             { key: "jumpTime", label: "jump time", unit: "s", min: 0, max: 1, step: 0.005 },
             { key: "delay", label: "delay", unit: "s", min: 0, max: 0.5, step: 0.005 },
             { key: "secondDuration", label: "second duration", unit: "s", min: 0.05, max: 3,
               step: 0.01, optional: true },
             { ...REAL_ORDER, min: 1, max: 8, step: 1, integer: true }],
    points: ["start", "firstTarget", "secondTarget"],
    defaults: () => ({ start: [0, 0], firstTarget: [0.2, 0], secondTarget: [0.2, 0.15],
                       duration: 0.5, jumpTime: 0.1, delay: 0.1, secondDuration: null, order: 3 }),
  },
  viaPoints: {
    label: "Via points (minimum effort, 2-D)",
    dims: 2,
    fields: [DURATION, { ...REAL_ORDER, min: 1, max: 8, step: 1, integer: true }],
    points: ["start", "end"],
    via: true,
    defaults: () => ({ start: [0, 0], end: [0.3, 0], duration: 0.8, order: 3,
                       via: [[0.15, 0.1]], viaTimesMode: "optimal", viaTimes: [0.4] }),
  },
};

/** Labels of the draggable points. */
export const POINT_LABELS = { start: "start", end: "end", firstTarget: "first target",
                              secondTarget: "second target" };

/** The integer order a boundary state of `params` can hold entries for (derivatives 1..n-1). */
function boundaryEntryCount(fn, params) {
  const order = fn === "minimumJerk" ? 3 : params.order;
  if (!Number.isFinite(order)) return BOUNDARY_DERIVATIVES.length;
  return Math.max(0, Math.min(BOUNDARY_DERIVATIVES.length, Math.ceil(order) - 1));
}

function entryOption(entry) {
  if (entry.kind === "natural") return { natural: true };
  if (entry.kind === "weighted") {
    return { weighted: { target: entry.value, normalizedWeight: entry.weight } };
  }
  return entry.value;
}

/**
 * The boundary state option of one end: undefined (at rest) when every offered entry is a
 * fixed zero, else the entries of derivatives 1..min(2, n-1) (the core sets the rest to zero).
 */
function stateOption(fn, params, entries) {
  const count = boundaryEntryCount(fn, params);
  const used = entries.slice(0, count);
  if (used.every((entry) => entry.kind === "value" && entry.value === 0)) return undefined;
  return used.map(entryOption);
}

function copyPoint(point) {
  return [point[0], point[1]];
}

/** The call `{ fn, options }` of `params` of `model`. */
export function callOf(model, params) {
  switch (model) {
    case "minimumEffort":
    case "minimumJerk": {
      const options = { start: params.start, end: params.end, duration: params.duration };
      if (model === "minimumEffort") options.order = params.order;
      const initial = stateOption(model, params, params.initial);
      const final = stateOption(model, params, params.final);
      if (initial !== undefined) options.initial = initial;
      if (final !== undefined) options.final = final;
      return { fn: model, options };
    }
    case "betaProfile":
      return { fn: model, options: { start: params.start, end: params.end,
                                     duration: params.duration, a: params.a, b: params.b } };
    case "minimumTime": {
      const options = { start: params.start, end: params.end, order: params.order };
      if (params.timeMode === "duration") options.duration = params.duration;
      else options.maxControl = params.maxControl;
      return { fn: model, options };
    }
    case "boundedEffort":
      return { fn: model, options: { start: params.start, end: params.end,
                                     duration: params.duration, order: params.order,
                                     maxControl: params.maxControl } };
    case "targetJump": {
      const options = { start: copyPoint(params.start), firstTarget: copyPoint(params.firstTarget),
                        secondTarget: copyPoint(params.secondTarget), duration: params.duration,
                        jumpTime: params.jumpTime, delay: params.delay, order: params.order };
      if (params.secondDuration !== null) options.secondDuration = params.secondDuration;
      return { fn: model, options };
    }
    case "viaPoints": {
      const options = { start: copyPoint(params.start), end: copyPoint(params.end),
                        duration: params.duration, order: params.order,
                        via: params.via.map(copyPoint) };
      if (params.viaTimesMode === "given") options.viaTimes = params.viaTimes.slice(0, params.via.length);
      return { fn: "minimumEffort", options };
    }
    default:
      throw new Error(`unknown model ${model}`);
  }
}

/** Default parameters of every model. */
export function defaultParameters() {
  return Object.fromEntries(Object.entries(MODELS).map(([name, model]) => [name, model.defaults()]));
}

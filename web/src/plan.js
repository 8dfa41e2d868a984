// Plans a call (models.js) with the reachplan package and samples it. The package does every
// check and all the mathematics; this module only turns the call's plain entries into the
// package's `natural` / `weighted(...)` values and keeps the sample buffers.

/** Derivatives plotted, in order nu = 0..3. */
export const DERIVATIVES = ["position", "velocity", "acceleration", "jerk"];

/** Samples per curve. */
export const SAMPLE_COUNT = 1000;

function entryValue(reachplan, entry) {
  if (entry !== null && typeof entry === "object" && !Array.isArray(entry)) {
    if (entry.natural) return reachplan.natural;
    if (entry.weighted) {
      const { target, normalizedWeight } = entry.weighted;
      return reachplan.weighted(target, { normalizedWeight });
    }
  }
  return entry;
}

/** The options of `call` as the package takes them. */
export function packageOptions(reachplan, call) {
  const options = { ...call.options };
  for (const end of ["initial", "final"]) {
    if (Array.isArray(options[end])) options[end] = options[end].map((e) => entryValue(reachplan, e));
  }
  return options;
}

/** Plan `call`: the package's trajectory (throws the package's errors). */
export function planCall(reachplan, call) {
  const planner = reachplan[call.fn];
  if (typeof planner !== "function") throw new Error(`the reachplan package has no ${call.fn}`);
  return planner(packageOptions(reachplan, call));
}

/** `count` equally spaced times from `startTime` to `endTime` (both included). */
export function sampleTimes(startTime, endTime, count = SAMPLE_COUNT, out = new Float64Array(count)) {
  const span = endTime - startTime;
  for (let i = 0; i < count; i += 1) out[i] = startTime + (span * i) / (count - 1);
  return out;
}

/**
 * Samples of one trajectory: `times` (Float64Array of SAMPLE_COUNT) and `values[nu]`
 * (Float64Array of SAMPLE_COUNT * dims, row-major: time, then axis) for nu = 0..3.
 * Reuses `previous` buffers of the same size.
 */
export function sampleTrajectory(trajectory, previous = null) {
  const dims = trajectory.dims;
  const reuse = previous !== null && previous.dims === dims;
  const times = sampleTimes(trajectory.startTime, trajectory.endTime, SAMPLE_COUNT,
                            reuse ? previous.times : undefined);
  const values = DERIVATIVES.map((_, nu) => {
    const out = reuse ? previous.values[nu] : new Float64Array(SAMPLE_COUNT * dims);
    return trajectory.evaluateInto(times, nu, out);
  });
  return { dims, times, values };
}

/** The scalar results shown as text: cost, peak speed, switch and via times, arc kinds. */
export function summary(trajectory) {
  const list = (values) => (values === null || values === undefined ? null : Array.from(values));
  return {
    model: trajectory.model,
    dims: trajectory.dims,
    startTime: trajectory.startTime,
    endTime: trajectory.endTime,
    duration: trajectory.duration,
    cost: trajectory.cost,
    peakSpeed: trajectory.peakSpeed,
    peakSpeedTime: trajectory.peakSpeedTime,
    switchTimes: list(trajectory.switchTimes),
    viaTimes: list(trajectory.viaTimes),
    arcKinds: list(trajectory.arcKinds),
  };
}

// Exports: the samples as CSV, the call as Python and JavaScript code (C: c-export.js).
// Numbers are written in the shortest form that reads back to the same double.

import { DERIVATIVES, SAMPLE_COUNT } from "./plan.js";

const AXES = ["x", "y", "z"];

/** The shortest text reading back to `value` (keeps the sign of -0). */
function numberText(value) {
  return Object.is(value, -0) ? "-0" : String(value);
}

/** CSV of samples `{ dims, times, values }`: a header line, then one row per time. */
export function samplesCsv(samples) {
  const { dims, times, values } = samples;
  const header = ["t"];
  for (const name of DERIVATIVES) {
    for (let axis = 0; axis < dims; axis += 1) header.push(dims === 1 ? name : `${name}_${AXES[axis]}`);
  }
  const lines = [header.join(",")];
  for (let i = 0; i < times.length; i += 1) {
    const row = [numberText(times[i])];
    for (const column of values) {
      for (let axis = 0; axis < dims; axis += 1) row.push(numberText(column[i * dims + axis]));
    }
    lines.push(row.join(","));
  }
  return `${lines.join("\n")}\n`;
}

// ---- Python ----

const PYTHON_NAMES = { minimumEffort: "minimum_effort", minimumJerk: "minimum_jerk",
                       betaProfile: "beta_profile", minimumTime: "minimum_time",
                       boundedEffort: "bounded_effort", targetJump: "target_jump" };

/** Positional arguments of each Python planner (the rest are keywords). */
const PYTHON_POSITIONAL = {
  minimumEffort: ["start", "end", "duration"],
  minimumJerk: ["start", "end", "duration"],
  betaProfile: ["start", "end", "duration"],
  minimumTime: ["start", "end"],
  boundedEffort: ["start", "end", "duration"],
  targetJump: ["start", "firstTarget", "secondTarget", "duration", "jumpTime"],
};

/** camelCase option name -> the Python keyword. */
export function snakeCase(name) {
  return name.replace(/[A-Z]/g, (letter) => `_${letter.toLowerCase()}`);
}

function pythonNumber(value) {
  if (Number.isNaN(value)) return "math.nan";
  if (value === Infinity) return "math.inf";
  if (value === -Infinity) return "-math.inf";
  return Object.is(value, -0) ? "-0.0" : String(value);
}

function pythonValue(value) {
  if (Array.isArray(value)) return `[${value.map(pythonValue).join(", ")}]`;
  if (value !== null && typeof value === "object") {
    if (value.natural) return "rp.natural";
    if (value.weighted) {
      const { target, normalizedWeight } = value.weighted;
      return `rp.weighted(${pythonNumber(target)}, normalized_weight=${pythonNumber(normalizedWeight)})`;
    }
  }
  return pythonNumber(value);
}

/** Python code planning `call` and sampling it like the page. */
export function pythonCode(call) {
  const positional = PYTHON_POSITIONAL[call.fn];
  const argumentsText = positional.map((name) => pythonValue(call.options[name]));
  for (const [name, value] of Object.entries(call.options)) {
    if (!positional.includes(name)) argumentsText.push(`${snakeCase(name)}=${pythonValue(value)}`);
  }
  const usesMath = /math\./.test(argumentsText.join(","));
  return [
    ...(usesMath ? ["import math", ""] : []),
    "import numpy as np",
    "import reachplan as rp",
    "",
    `trajectory = rp.${PYTHON_NAMES[call.fn]}(${argumentsText.join(", ")})`,
    `t = np.linspace(trajectory.start_time, trajectory.end_time, ${SAMPLE_COUNT})`,
    "position, velocity, acceleration, jerk = (trajectory(t, nu) for nu in range(4))",
    "print(trajectory.peak_speed, trajectory.cost())",
    "",
  ].join("\n");
}

// ---- JavaScript ----

function jsValue(value) {
  if (Array.isArray(value)) return `[${value.map(jsValue).join(", ")}]`;
  if (value !== null && typeof value === "object") {
    if (value.natural) return "natural";
    if (value.weighted) {
      const { target, normalizedWeight } = value.weighted;
      return `weighted(${jsValue(target)}, { normalizedWeight: ${jsValue(normalizedWeight)} })`;
    }
  }
  return numberText(value);
}

function usesEntry(call, key) {
  return ["initial", "final"].some((end) => Array.isArray(call.options[end])
    && call.options[end].some((entry) => entry !== null && typeof entry === "object" && entry[key]));
}

/** JavaScript (ES module) code planning `call` with the reachplan package and sampling it. */
export function javascriptCode(call) {
  const names = [call.fn];
  if (usesEntry(call, "natural")) names.push("natural");
  if (usesEntry(call, "weighted")) names.push("weighted");
  const options = Object.entries(call.options).map(([name, value]) => `${name}: ${jsValue(value)}`);
  return [
    `import { ${names.join(", ")} } from "reachplan";`,
    "",
    `const trajectory = ${call.fn}({ ${options.join(", ")} });`,
    `const count = ${SAMPLE_COUNT};`,
    "const times = Float64Array.from({ length: count }, (_, i) =>",
    "  trajectory.startTime + ((trajectory.endTime - trajectory.startTime) * i) / (count - 1));",
    "const [position, velocity, acceleration, jerk] = [0, 1, 2, 3].map((nu) => trajectory.evaluate(times, nu));",
    "console.log(trajectory.peakSpeed, trajectory.cost);",
    "",
  ].join("\n");
}

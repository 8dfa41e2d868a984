// Every model against tests/reference/frontends.json (written by tests/reference/frontends.py
// with the Python package): duration, cost, switch and via times, samples nu = 0..3, compared
// to 1e-15 relative with an absolute floor of 1e-15 times the largest |value| of that
// derivative order in the case (the script's documented tolerance).
//
// Platform allowance: Rust's libm on wasm32 (a port of musl's) rounds exp, ln and pow
// differently from the native libm that wrote the golden file, so the cases whose numbers pass
// through them (the incomplete Beta function of fractional orders, the solver of natural and
// weighted boundary conditions) differ by a few ulps: up to 1.8e-15 relative, measured. They
// are compared to WASM_LIBM_RELATIVE (about 18 ulps) instead, in the relative part and in the
// floor (WASM_LIBM_RELATIVE times the largest magnitude, for the samples near zero); every
// other case matches to 1e-15 (most exactly).

import { test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import * as rp from "../index.js";

const golden = JSON.parse(readFileSync(new URL("../../tests/reference/frontends.json", import.meta.url), "utf8"));
const RELATIVE = 1e-15;
const WASM_LIBM_RELATIVE = 4e-15;
const LIBM_CASES = new Set(["fractional_3_5", "fractional_4_25", "natural_final", "weighted_both"]);
let relative = RELATIVE;

const camel = (key) => key.replace(/_([a-z])/g, (_, letter) => letter.toUpperCase());
const PLANNERS = {
  minimum_effort: rp.minimumEffort,
  beta_profile: rp.betaProfile,
  minimum_time: rp.minimumTime,
  bounded_effort: rp.boundedEffort,
  target_jump: rp.targetJump,
};

/** A boundary entry of the JSON ("natural", {target, normalized_weight}, numbers) in JS. */
function entry(value) {
  if (value === "natural") return rp.natural;
  if (value !== null && typeof value === "object" && !Array.isArray(value)) {
    return "normalized_weight" in value
      ? rp.weighted(value.target, { normalizedWeight: value.normalized_weight })
      : rp.weighted(value.target, { weight: value.weight });
  }
  return value;
}

function options(argumentsOfCase) {
  const result = {};
  for (const [key, value] of Object.entries(argumentsOfCase)) {
    result[camel(key)] = key === "initial" || key === "final" ? value.map(entry) : value;
  }
  return result;
}

function close(actual, expected, floor, what) {
  const tolerance = Math.max(relative * Math.abs(expected), floor);
  assert.ok(Math.abs(actual - expected) <= tolerance, `${what}: ${actual} != ${expected} (tolerance ${tolerance})`);
}

/** The absolute floor of a list: the relative tolerance times its largest magnitude. */
const floorOf = (list) => relative * Math.max(0, ...list.map(Math.abs));

function closeList(actual, expected, what, floor = floorOf(expected)) {
  assert.equal(actual.length, expected.length, `${what}: length`);
  expected.forEach((value, i) => close(actual[i], value, floor, `${what}[${i}]`));
}

for (const c of golden.cases) {
  test(`golden ${c.name} (${c.model})`, () => {
    relative = LIBM_CASES.has(c.name) ? WASM_LIBM_RELATIVE : RELATIVE;
    const trajectory = PLANNERS[c.model](options(c.arguments));
    assert.equal(trajectory.dims, c.dims);
    close(trajectory.duration, c.duration, 0, "duration");
    if (c.cost === null) assert.ok(Number.isNaN(trajectory.cost), "no cost: NaN");
    else close(trajectory.cost, c.cost, 0, "cost");
    for (const [key, list] of Object.entries(c.lists)) closeList(trajectory[camel(key)], list, key);
    if (!("switch_times" in c.lists)) assert.equal(trajectory.switchTimes, null);
    if (!("via_times" in c.lists)) assert.equal(trajectory.viaTimes, null);
    const times = Float64Array.from(c.times);
    for (const [nu, expected] of Object.entries(c.values)) {
      closeList(trajectory.evaluate(times, Number(nu)), expected, `${c.name} nu=${nu}`);
      // The same numbers one time at a time.
      c.times.forEach((t, i) => {
        const one = trajectory.evaluate(t, Number(nu));
        const row = expected.slice(i * c.dims, (i + 1) * c.dims);
        closeList(c.dims === 1 ? [one] : one, row, `${c.name} nu=${nu} t=${t}`, floorOf(expected));
      });
    }
    trajectory.free();
  });
}

// Error paths: every core failure arrives as the class of its kind with the core's message
// and the argument in this package's spelling (camelCase); wrong JavaScript types, missing and
// unknown options are ReachplanTypeErrors. The expected messages are the ones the Python
// package gives for the same calls (the one core writes both).

import { test } from "node:test";
import assert from "node:assert/strict";
import * as rp from "../index.js";

/** Assert that `f` throws an instance of `Class` with these fields. */
function fails(f, Class, fields) {
  assert.throws(f, (error) => {
    assert.ok(error instanceof Class, `${error.name} is not ${Class.name}: ${error.message}`);
    for (const [key, value] of Object.entries(fields)) assert.equal(error[key], value, key);
    return true;
  });
}

const CORE_FAILURES = [
  {
    what: "a negative duration",
    call: () => rp.minimumEffort({ start: 0, end: 0.3, duration: -1 }),
    Class: rp.InvalidArgumentError,
    kind: "InvalidArgument",
    argument: "duration",
    message: "duration must be positive and finite, got -1.0",
  },
  {
    what: "order 0",
    call: () => rp.minimumEffort({ start: 0, end: 0.3, duration: 0.5, order: 0 }),
    Class: rp.InvalidArgumentError,
    kind: "InvalidArgument",
    argument: "order",
    message: "order must be an integer from 1 to 100, got 0",
  },
  {
    what: "a real order below 1",
    call: () => rp.minimumEffort({ start: 0, end: 0.3, duration: 0.5, order: 0.5 }),
    Class: rp.InvalidArgumentError,
    kind: "InvalidArgument",
    argument: "order",
    message: "order must be a number from 1 to 100, got 0.5",
  },
  {
    what: "free positions at both ends",
    call: () => rp.minimumEffort({ start: rp.natural, end: rp.natural, duration: 0.5, order: 3 }),
    Class: rp.IllPosedError,
    kind: "IllPosed",
    argument: "start",
    message:
      "start must be constrained (fixed, or weighted with weight > 0) for a unique optimum of order 3, got a free entry: " +
      "the boundary conditions do not determine a unique optimum: with only velocity at the start, acceleration at the start, " +
      "velocity at the end, acceleration at the end constrained, a nonzero polynomial of degree < 3 meets every constrained " +
      "entry and costs nothing. Fix or weight (weight > 0) also the position at the start (start) (with orders 0..k0 " +
      "constrained at the start and 0..kT at the end, k0 + kT + 2 >= order is needed)",
  },
  {
    what: "a minimum-time order beyond the accuracy contract",
    call: () => rp.minimumTime({ start: 0, end: 0.3, order: 100, maxControl: 1 }),
    Class: rp.IllConditionedError,
    kind: "IllConditioned",
    argument: "order",
    message:
      "order must be at most 30 for the minimum-time model, got 100: the accuracy contract, 1e-13 of each derivative's " +
      "largest magnitude, is verified up to 30",
  },
  {
    what: "a duration below the minimum time",
    call: () => rp.boundedEffort({ start: 0, end: 0.3, duration: 0.3, order: 3, maxControl: 40 }),
    Class: rp.InfeasibleError,
    kind: "Infeasible",
    argument: "duration",
    message: "duration must be at least the minimum time T_min = 0.6214465011907717 s (eq. 42) for order 3 and max_control [40.0], got 0.3",
  },
  {
    what: "too many intervals",
    call: () => rp.boundedEffort({ start: 0, end: 0.3, duration: 0.75, order: 3, maxControl: 40, intervals: 1000000 }),
    Class: rp.TooLargeError,
    kind: "TooLarge",
    argument: "intervals",
    message: "intervals must be an integer from 12 (4 order) to 100000, got 1000000",
  },
  {
    what: "both a bound and a duration",
    call: () => rp.minimumTime({ start: 0, end: 0.3, maxControl: 40, duration: 1 }),
    Class: rp.InvalidArgumentError,
    kind: "InvalidArgument",
    argument: "maxControl",
    message: "max_control must be given, or else duration (exactly one of them), got both",
  },
  {
    what: "passage times out of order",
    call: () => rp.minimumEffort({ start: [0, 0], end: [0.3, 0], duration: 0.8, via: [[0.1, 0.1], [0.2, 0]], viaTimes: [0.5, 0.3] }),
    Class: rp.InvalidArgumentError,
    kind: "InvalidArgument",
    argument: "viaTimes[1]",
    message: "via_times[1] must be after via_times[0] = 0.5 (strictly increasing), got 0.3",
  },
  {
    what: "a negative weight (checked by the core when planning)",
    call: () => rp.minimumEffort({ start: 0, end: 0.3, duration: 0.5, initial: [0, rp.weighted(0, { weight: -1 })] }),
    Class: rp.InvalidArgumentError,
    kind: "InvalidArgument",
    argument: "initial[1].weight",
    message: "initial[1].weight must be >= 0 (0 = natural, inf = fixed), got -1.0",
  },
  {
    what: "a jump after the first movement",
    call: () => rp.targetJump({ start: 0, firstTarget: 0.2, secondTarget: 0.3, duration: 0.5, jumpTime: 0.7 }),
    Class: rp.InvalidArgumentError,
    kind: "InvalidArgument",
    argument: "jumpTime",
    message: "jump_time must be within the first movement [0, duration] = [0, 0.5] s, got 0.7",
  },
  {
    what: "a Beta shape below 1",
    call: () => rp.betaProfile({ start: 0, end: 0.3, duration: 0.5, a: -1, b: 2 }),
    Class: rp.InvalidArgumentError,
    kind: "InvalidArgument",
    argument: "a",
    message: "a must be a finite real number >= 1, got -1",
  },
  {
    what: "positions with different axes",
    call: () => rp.minimumEffort({ start: [0, 0], end: [1, 2, 3], duration: 1 }),
    Class: rp.InvalidArgumentError,
    kind: "InvalidArgument",
    argument: "end",
    message: "end must be a position with as many axes as start (2), got 3 axes",
  },
  {
    what: "an empty superposition",
    call: () => rp.superpose(),
    Class: rp.InvalidArgumentError,
    kind: "InvalidArgument",
    argument: "trajectories",
    message: "trajectories must be at least one trajectory, got none",
  },
];

for (const { what, call, Class, ...fields } of CORE_FAILURES) {
  test(`core failure: ${what}`, () => {
    fails(call, Class, fields);
    fails(call, rp.ReachplanError, {});
    assert.throws(call, Error);
  });
}

test("core failures carry the requirement and the value", () => {
  fails(() => rp.minimumEffort({ start: 0, end: 0.3, duration: -1 }), rp.InvalidArgumentError, {
    requirement: "positive and finite",
    value: "-1.0",
    name: "InvalidArgumentError",
  });
});

test("a negative derivative order is the binding's range error naming nu", () => {
  const reach = rp.minimumJerk({ start: 0, end: 1, duration: 1 });
  fails(() => reach.evaluate(0.5, -1), rp.InvalidArgumentError, { argument: "nu" });
  fails(() => reach.evaluate([0.5], -1), rp.InvalidArgumentError, { argument: "nu" });
});

const TYPE_ERRORS = [
  ["a string position", () => rp.minimumEffort({ start: "0", end: 1, duration: 1 }), "start"],
  ["a string duration", () => rp.minimumEffort({ start: 0, end: 1, duration: "1" }), "duration"],
  ["a BigInt order", () => rp.minimumEffort({ start: 0, end: 1, duration: 1, order: 3n }), "order"],
  ["a boolean start time", () => rp.minimumJerk({ start: 0, end: 1, duration: 1, startTime: true }), "startTime"],
  ["a string in a position", () => rp.minimumEffort({ start: [0, "a"], end: [1, 1], duration: 1 }), "start[1]"],
  ["a boundary state that is not an array", () => rp.minimumEffort({ start: 0, end: 1, duration: 1, initial: 5 }), "initial"],
  ["an object entry", () => rp.minimumEffort({ start: 0, end: 1, duration: 1, initial: [{}] }), "initial[0]"],
  ["via as a string", () => rp.minimumEffort({ start: 0, end: 1, duration: 1, via: "x" }), "via"],
  ["a string passage time", () => rp.minimumEffort({ start: 0, end: 1, duration: 1, via: [0.5], viaTimes: ["0.5"] }), "viaTimes[0]"],
  ["natural where only positions go", () => rp.betaProfile({ start: rp.natural, end: 1, duration: 1, a: 2, b: 2 }), "start"],
  ["a fractional count", () => rp.boundedEffort({ start: 0, end: 0.3, duration: 1, maxControl: 40, intervals: 10.5 }), "intervals"],
  ["an unknown option", () => rp.minimumEffort({ start: 0, end: 1, duration: 1, max_control: 3 }), "max_control"],
  ["an option of another model", () => rp.minimumJerk({ start: 0, end: 1, duration: 1, order: 3 }), "order"],
  ["a missing option", () => rp.minimumEffort({ start: 0, end: 1 }), "duration"],
  ["no options object", () => rp.minimumTime(), "options"],
  ["an array for options", () => rp.minimumTime([0, 1]), "options"],
  ["weighted with both weights", () => rp.weighted(0, { weight: 1, normalizedWeight: 1 }), "weight"],
  ["weighted with neither weight", () => rp.weighted(0, {}), "weight"],
  ["weighted with an unknown key", () => rp.weighted(0, { normalized_weight: 1 }), "normalized_weight"],
  ["a non-trajectory in superpose", () => rp.superpose(rp.minimumJerk({ start: 0, end: 1, duration: 1 }), {}), "trajectories[1]"],
];

for (const [what, call, argument] of TYPE_ERRORS) {
  test(`type error: ${what}`, () => {
    fails(call, rp.ReachplanTypeError, { argument, kind: "Type" });
    fails(call, TypeError, {});
    assert.throws(call, (error) => !(error instanceof rp.ReachplanError));
  });
}

test("type errors of evaluation: times, nu, out", () => {
  const reach = rp.minimumJerk({ start: 0, end: 1, duration: 1 });
  fails(() => reach.evaluate("0.5"), rp.ReachplanTypeError, { argument: "times" });
  fails(() => reach.evaluate([0.5, "x"]), rp.ReachplanTypeError, { argument: "times[1]" });
  fails(() => reach.evaluate(0.5, 1.5), rp.ReachplanTypeError, { argument: "nu" });
  fails(() => reach.evaluate(0.5, "1"), rp.ReachplanTypeError, { argument: "nu" });
  fails(() => reach.evaluateInto([0.5], 0, [0]), rp.ReachplanTypeError, { argument: "out" });
});

test("a type error's message names the argument, the requirement and the value", () => {
  fails(() => rp.minimumEffort({ start: 0, end: 1, duration: "1" }), rp.ReachplanTypeError, {
    message: 'duration must be a real number, got "1" of type string',
  });
  fails(() => rp.minimumEffort({ start: 0, end: 1, duration: 1, speed: 3 }), rp.ReachplanTypeError, {
    message: "speed is not an option of minimumEffort (options: start, end, duration, order, initial, final, startTime, via, viaTimes)",
  });
});

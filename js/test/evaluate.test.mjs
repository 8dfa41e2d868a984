// Shapes of evaluate and evaluateInto, release by free(), and seeded property tests
// (round trips of the boundary values, one-call vs one-time-at-a-time evaluation, superposition
// as a sum, derivatives consistent with finite differences) with a small PRNG of our own.

import { test } from "node:test";
import assert from "node:assert/strict";
import * as rp from "../index.js";

/** mulberry32: a small deterministic PRNG (fixed seeds below). */
function prng(seed) {
  let state = seed >>> 0;
  return () => {
    state = (state + 0x6d2b79f5) >>> 0;
    let t = state;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}
const uniform = (random, low, high) => low + (high - low) * random();

test("evaluate: a number gives a number (1 axis) or a Float64Array(dims)", () => {
  const line = rp.minimumJerk({ start: 0, end: 0.3, duration: 0.5 });
  assert.equal(typeof line.evaluate(0.25), "number");
  assert.equal(line.evaluate(0.25), 0.15);
  const plane = rp.minimumJerk({ start: [0, 0], end: [0.3, 0.1], duration: 0.5 });
  const point = plane.evaluate(0.25);
  assert.ok(point instanceof Float64Array);
  assert.deepEqual([...point], [0.15, 0.05]);
});

test("evaluate: arrays give Float64Array of length t.length * dims, row-major", () => {
  const times = [0, 0.1, 0.25, 0.5];
  const space = rp.minimumEffort({ start: [0, 1, 2], end: [0.3, 0.7, 2.6], duration: 0.5, order: 4 });
  for (const input of [times, Float64Array.from(times), Float32Array.from(times)]) {
    const out = space.evaluate(input, 1);
    assert.ok(out instanceof Float64Array);
    assert.equal(out.length, times.length * 3);
    // (Float32Array times are the float32 numbers nearest to those times.)
    Float64Array.from(input).forEach((t, i) => assert.deepEqual([...out.subarray(3 * i, 3 * i + 3)], [...space.evaluate(Float64Array.of(t), 1)]));
  }
  assert.equal(space.evaluate([]).length, 0);
  const line = rp.minimumJerk({ start: 0, end: 0.3, duration: 0.5 });
  assert.equal(line.evaluate(new Float64Array(7)).length, 7);
});

test("evaluate: the default derivative is the position; outside the movement the ends hold", () => {
  const reach = rp.minimumJerk({ start: 0.1, end: 0.3, duration: 0.5, startTime: 1 });
  assert.deepEqual([...reach.evaluate([0, 1, 1.5, 9])], [0.1, 0.1, 0.3, 0.3]);
  assert.deepEqual([...reach.evaluate([0, 9], 1)], [0, 0]);
  assert.ok(Number.isNaN(reach.evaluate(NaN)));
});

test("evaluateInto writes into out and returns it; a wrong length is the core's error", () => {
  const plane = rp.minimumJerk({ start: [0, 0], end: [0.3, 0.1], duration: 0.5 });
  const times = Float64Array.of(0.1, 0.2, 0.3);
  const out = new Float64Array(6);
  assert.equal(plane.evaluateInto(times, 2, out), out);
  assert.deepEqual([...out], [...plane.evaluate(times, 2)]);
  const single = new Float64Array(2);
  plane.evaluateInto(0.2, 0, single);
  assert.deepEqual([...single], [...plane.evaluate(0.2)]);
  assert.throws(() => plane.evaluateInto(times, 0, new Float64Array(5)), (error) => {
    assert.ok(error instanceof rp.InvalidArgumentError);
    assert.equal(error.argument, "out");
    assert.equal(error.message, "out must be of length t.len() * dims = 6, got 5");
    return true;
  });
  assert.throws(() => plane.evaluateInto(times, 0, [0, 0, 0, 0, 0, 0]), rp.ReachplanTypeError);
});

test("free() releases; twice is safe; a released trajectory refuses to evaluate", () => {
  const reach = rp.minimumJerk({ start: 0, end: 0.3, duration: 0.5 });
  const cost = reach.cost;
  reach.free();
  reach.free();
  assert.equal(reach.duration, 0.5);
  assert.equal(reach.cost, cost);
  assert.throws(() => reach.evaluate(0.1), (error) => error instanceof rp.ReachplanTypeError && error.argument === "trajectory");
  assert.throws(() => rp.superpose(reach), rp.ReachplanTypeError);
});

test("attributes: model, order, dims, times, cost, peak speed", () => {
  const reach = rp.minimumEffort({ start: 0, end: 0.3, duration: 0.5, order: 3.5, startTime: 0.2 });
  assert.equal(reach.model, "minimumEffort");
  assert.equal(reach.order, 3.5);
  assert.equal(reach.dims, 1);
  assert.equal(reach.startTime, 0.2);
  assert.equal(reach.endTime, 0.7);
  assert.ok(Math.abs(reach.peakSpeedTime - 0.45) <= 1e-15, "the symmetric profile peaks in the middle");
  assert.equal(reach.peakSpeed, reach.evaluate(reach.peakSpeedTime, 1));
  assert.equal(rp.minimumEffort({ start: 0, end: 1, duration: 1, order: 4.0 }).order, 4);
  assert.equal(rp.betaProfile({ start: 0, end: 1, duration: 1, a: 2, b: 3 }).order, null);
  assert.equal(rp.minimumJerk({ start: 0, end: 1, duration: 1 }).model, "minimumJerk");
  const both = rp.superpose(reach, rp.minimumJerk({ start: 0, end: 0.05, duration: 0.3, startTime: 0.4 }));
  assert.equal(both.model, "superpose");
  assert.ok(Number.isNaN(both.cost));
  assert.equal(both.order, null);
  assert.equal(both.switchTimes, null);
  assert.equal(both.arcKinds, null);
  const bounded = rp.boundedEffort({ start: 0, end: 0.3, duration: 0.75, order: 3, maxControl: 40 });
  assert.deepEqual(bounded.arcKinds, ["upper", "singular", "upper"]);
  const copy = bounded.switchTimes;
  copy[0] = 99;
  assert.equal(bounded.switchTimes[0], 0, "switchTimes is a copy");
});

test("property: rest-to-rest minimum effort meets its boundary values (seeded)", () => {
  const random = prng(20261216);
  for (let k = 0; k < 200; k++) {
    const order = 1 + Math.floor(random() * 8);
    const start = uniform(random, -1, 1);
    const end = uniform(random, -1, 1);
    const duration = uniform(random, 0.1, 3);
    const startTime = uniform(random, -2, 2);
    const reach = rp.minimumEffort({ start, end, duration, order, startTime });
    const scale = Math.max(Math.abs(start), Math.abs(end));
    assert.ok(Math.abs(reach.evaluate(startTime) - start) <= 4e-16 * scale, `start of ${order}`);
    assert.ok(Math.abs(reach.evaluate(startTime + duration) - end) <= 4e-16 * scale + 1e-300, `end of ${order}`);
    for (let nu = 1; nu < order; nu++) {
      const peak = Math.abs(reach.evaluate(startTime + duration / 2, nu)) + Math.abs(end - start) / duration ** nu;
      assert.ok(Math.abs(reach.evaluate(startTime, nu)) <= 1e-12 * peak, `nu ${nu} at the start`);
    }
    reach.free();
  }
});

test("property: one call over an array equals one time at a time, and evaluateInto (seeded)", () => {
  const random = prng(7);
  for (let k = 0; k < 20; k++) {
    const dims = 1 + Math.floor(random() * 3);
    const start = Array.from({ length: dims }, () => uniform(random, -1, 1));
    const end = Array.from({ length: dims }, () => uniform(random, -1, 1));
    const order = random() < 0.5 ? 2 + Math.floor(random() * 4) : uniform(random, 1.5, 6);
    const reach = rp.minimumEffort({ start, end, duration: uniform(random, 0.2, 2), order });
    const times = Float64Array.from({ length: 50 }, () => uniform(random, -0.5, 2.5));
    for (let nu = 0; nu <= 2; nu++) {
      const whole = reach.evaluate(times, nu);
      const into = reach.evaluateInto(times, nu, new Float64Array(times.length * dims));
      assert.deepEqual([...into], [...whole]);
      times.forEach((t, i) => assert.deepEqual([...reach.evaluate(Float64Array.of(t), nu)], [...whole.subarray(i * dims, (i + 1) * dims)]));
    }
    reach.free();
  }
});

test("property: a superposition evaluates to the sum of its parts (seeded)", () => {
  const random = prng(42);
  for (let k = 0; k < 30; k++) {
    const first = rp.minimumEffort({ start: uniform(random, -1, 1), end: uniform(random, -1, 1), duration: uniform(random, 0.2, 1), order: 3 });
    const second = rp.betaProfile({ start: 0, end: uniform(random, -1, 1), duration: uniform(random, 0.2, 1), a: uniform(random, 1.5, 4), b: uniform(random, 1.5, 4), startTime: uniform(random, 0, 1) });
    const sum = rp.superpose(first, second);
    const times = Float64Array.from({ length: 40 }, () => uniform(random, -0.2, 2.2));
    const [a, b, s] = [first.evaluate(times), second.evaluate(times), sum.evaluate(times)];
    s.forEach((value, i) => assert.ok(Math.abs(value - (a[i] + b[i])) <= 1e-15 * (Math.abs(a[i]) + Math.abs(b[i]) + 1), `sample ${i}`));
  }
});

test("property: velocity agrees with a central difference of the position (seeded)", () => {
  const random = prng(3);
  for (let k = 0; k < 40; k++) {
    const models = [
      () => rp.minimumEffort({ start: 0, end: uniform(random, 0.1, 1), duration: uniform(random, 0.3, 2), order: uniform(random, 2, 6) }),
      () => rp.minimumTime({ start: 0, end: uniform(random, 0.1, 1), order: 3, maxControl: uniform(random, 10, 100) }),
      () => rp.minimumEffort({ start: 0, end: 0.3, duration: 0.5, initial: [uniform(random, -1, 1), 0], final: [0, rp.natural] }),
    ];
    const reach = models[k % models.length]();
    const h = 1e-6 * reach.duration;
    const t = reach.startTime + uniform(random, 0.05, 0.95) * reach.duration;
    const difference = (reach.evaluate(t + h) - reach.evaluate(t - h)) / (2 * h);
    assert.ok(Math.abs(difference - reach.evaluate(t, 1)) <= 1e-6 * (Math.abs(reach.peakSpeed) + 1e-12), `model ${k % 3}`);
  }
});

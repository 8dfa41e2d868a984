// The planning functions: options checked and converted (./convert.js), then one call of the
// wasm crate, which calls the core's entry point of the model.

import * as wasm from "../pkg/reachplan_wasm.js";
import { entry, integer, optionalReal, options, real, reals, state, values, valuesList } from "./convert.js";
import { planned, superposed } from "./trajectory.js";

const EFFORT = ["start", "end", "duration", "order", "initial", "final", "startTime", "via", "viaTimes"];
const JERK = ["start", "end", "duration", "initial", "final", "startTime"];
const BETA = ["start", "end", "duration", "a", "b", "startTime"];
const MINIMUM_TIME = ["start", "end", "order", "maxControl", "duration", "startTime"];
const BOUNDED = ["start", "end", "duration", "order", "costOrder", "maxControl", "startTime", "intervals"];
const JUMP = ["start", "firstTarget", "secondTarget", "duration", "jumpTime", "order", "delay", "secondDuration"];

const given = (value) => value !== undefined && value !== null;

function effort(model, o, order) {
  const start = entry("start", o.start);
  const end = entry("end", o.end);
  const duration = real("duration", o.duration);
  const initial = state("initial", o.initial);
  const final = state("final", o.final);
  const startTime = optionalReal("startTime", o.startTime, 0);
  const via = given(o.via) ? valuesList("via", o.via) : undefined;
  const viaTimes = given(o.viaTimes) ? reals("viaTimes", o.viaTimes) : undefined;
  return planned(model, () => wasm.minimum_effort(start, end, duration, order, initial, final, startTime, via, viaTimes));
}

/**
 * The movement minimising 1/2 int (x^(n))^2 dt (order n, default 3; a real order >= 1 gives
 * the fractional profile), with boundary states, natural and weighted entries and via points.
 */
export function minimumEffort(o) {
  options("minimumEffort", o, EFFORT, ["start", "end", "duration"]);
  return effort("minimumEffort", o, optionalReal("order", o.order, 3));
}

/** The minimum-jerk movement (Flash and Hogan): minimumEffort with order 3. */
export function minimumJerk(o) {
  options("minimumJerk", o, JERK, ["start", "end", "duration"]);
  return effort("minimumJerk", o, 3);
}

/** The Beta(a, b) velocity profile. */
export function betaProfile(o) {
  options("betaProfile", o, BETA, ["start", "end", "duration", "a", "b"]);
  const start = values("start", o.start);
  const end = values("end", o.end);
  const [duration, a, b] = [real("duration", o.duration), real("a", o.a), real("b", o.b)];
  const startTime = optionalReal("startTime", o.startTime, 0);
  return planned("betaProfile", () => wasm.beta_profile(start, end, duration, a, b, startTime));
}

/** The rest-to-rest minimum-time movement with |x^(n)| <= maxControl (or of a given duration). */
export function minimumTime(o) {
  options("minimumTime", o, MINIMUM_TIME, ["start", "end"]);
  const start = values("start", o.start);
  const end = values("end", o.end);
  const order = optionalReal("order", o.order, 3);
  const maxControl = given(o.maxControl) ? values("maxControl", o.maxControl) : undefined;
  const duration = given(o.duration) ? real("duration", o.duration) : undefined;
  const startTime = optionalReal("startTime", o.startTime, 0);
  return planned("minimumTime", () => wasm.minimum_time(start, end, order, maxControl, duration, startTime));
}

/** Minimum effort of order costOrder = n - 1 subject to |x^(n)| <= maxControl. */
export function boundedEffort(o) {
  options("boundedEffort", o, BOUNDED, ["start", "end", "duration"]);
  const start = values("start", o.start);
  const end = values("end", o.end);
  const duration = real("duration", o.duration);
  const order = optionalReal("order", o.order, 3);
  const costOrder = given(o.costOrder) ? integer("costOrder", o.costOrder) : undefined;
  const maxControl = given(o.maxControl) ? values("maxControl", o.maxControl) : undefined;
  const startTime = optionalReal("startTime", o.startTime, 0);
  const intervals = given(o.intervals) ? integer("intervals", o.intervals) : 1000;
  return planned("boundedEffort", () =>
    wasm.bounded_effort(start, end, duration, order, costOrder, maxControl, startTime, intervals),
  );
}

/** The double-step target jump (Flash and Henis): two superposed minimum-effort movements. */
export function targetJump(o) {
  options("targetJump", o, JUMP, ["start", "firstTarget", "secondTarget", "duration", "jumpTime"]);
  const start = values("start", o.start);
  const first = values("firstTarget", o.firstTarget);
  const second = values("secondTarget", o.secondTarget);
  const [duration, jumpTime] = [real("duration", o.duration), real("jumpTime", o.jumpTime)];
  const order = optionalReal("order", o.order, 3);
  const delay = optionalReal("delay", o.delay, 0);
  const secondDuration = given(o.secondDuration) ? real("secondDuration", o.secondDuration) : undefined;
  return planned("targetJump", () =>
    wasm.target_jump(start, first, second, duration, jumpTime, order, delay, secondDuration),
  );
}

/** The sum of movements (their positions add; the cost is NaN). */
export function superpose(...trajectories) {
  return superposed(trajectories);
}

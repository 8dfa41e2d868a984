// Type-checked (not run) by test/types.test.mjs with tsc --noEmit: the API of JSAPI as a user
// writes it, and misuses the types must refuse (@ts-expect-error fails if nothing is wrong).

import {
  minimumEffort, minimumJerk, betaProfile, minimumTime, boundedEffort, targetJump, superpose,
  natural, weighted, Trajectory,
  ReachplanError, InvalidArgumentError, IllPosedError, IllConditionedError, InfeasibleError,
  TooLargeError, ReachplanTypeError,
} from "reachplan";

const reach: Trajectory = minimumEffort({ start: 0, end: 0.3, duration: 0.5, order: 3 });
const curved = minimumEffort({ start: [0, 0], end: [0.3, 0], duration: 0.8, via: [[0.15, 0.1]] });
const given = minimumEffort({ start: [0, 0], end: [0.3, 0], duration: 0.8, via: [[0.1, 0.1], [0.2, -0.05]], viaTimes: [0.3, 0.55] });
const soft = minimumEffort({
  start: 0, end: 0.3, duration: 0.5, order: 3,
  initial: [0, weighted(0, { normalizedWeight: 12 })],
  final: [0, natural],
});
const skewed = betaProfile({ start: 0, end: 0.3, duration: 0.5, a: 2.5, b: 4 });
const fastest = minimumTime({ start: 0, end: 0.3, order: 3, maxControl: 40 });
const timed = minimumTime({ start: 0, end: 0.3, duration: 0.6 });
const bounded = boundedEffort({ start: 0, end: 0.3, duration: 0.75, order: 3, maxControl: 40 });
const jump = targetJump({ start: 0, firstTarget: 0.2, secondTarget: 0.3, duration: 0.5, jumpTime: 0.1, delay: 0.1 });
const both = superpose(reach, minimumJerk({ start: 0, end: 0.05, duration: 0.3, startTime: 0.4 }));

const samples: Float64Array = reach.evaluate(new Float64Array([0, 0.1]), 1);
const fromList: Float64Array = reach.evaluate([0, 0.1]);
const one: number | Float64Array = reach.evaluate(0.2);
const into: Float64Array = reach.evaluateInto([0, 0.1], 0, new Float64Array(2));
const numbers: number[] = [reach.duration, reach.startTime, reach.endTime, reach.dims, reach.cost, reach.peakSpeed, reach.peakSpeedTime];
const model: string = reach.model;
const order: number | null = reach.order;
const switches: Float64Array | Float64Array[] | null = fastest.switchTimes;
const via: Float64Array | null = curved.viaTimes;
const arcs = bounded.arcKinds;
reach.free();

try {
  minimumEffort({ start: 0, end: 0.3, duration: -1 });
} catch (error) {
  if (error instanceof ReachplanError) {
    const fields: (string | null)[] = [error.kind, error.argument, error.requirement, error.value, error.message];
  }
  if (error instanceof ReachplanTypeError) {
    const argument: string | null = error.argument;
    const isType: TypeError = error;
  }
  const classes = [InvalidArgumentError, IllPosedError, IllConditionedError, InfeasibleError, TooLargeError];
}

// @ts-expect-error duration is required
minimumEffort({ start: 0, end: 0.3 });
// @ts-expect-error an unknown option
minimumEffort({ start: 0, end: 0.3, duration: 1, speed: 2 });
// @ts-expect-error minimumJerk has no order
minimumJerk({ start: 0, end: 0.3, duration: 1, order: 3 });
// @ts-expect-error a string duration
betaProfile({ start: 0, end: 0.3, duration: "1", a: 2, b: 2 });
// @ts-expect-error natural is not a position of betaProfile
betaProfile({ start: natural, end: 0.3, duration: 1, a: 2, b: 2 });
// @ts-expect-error weighted takes { weight } or { normalizedWeight }
weighted(0, { normalized_weight: 1 });
// @ts-expect-error superpose takes trajectories
superpose(reach, {});
// @ts-expect-error the result of an array evaluation is not a number
const wrong: number = reach.evaluate([0, 1]);
// @ts-expect-error a Trajectory is not constructed directly
new Trajectory();

export { curved, given, soft, skewed, timed, jump, both, samples, fromList, one, into, numbers, model, order, switches, via, arcs, wrong };

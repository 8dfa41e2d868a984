// Types of the npm package reachplan (hand-written; checked by test/types.test.mjs through
// the TypeScript compiler when it is installed, see README.md).

/** Times (s): one number, or an array of them. */
export type Times = number | Float64Array | ArrayLike<number>;
/** A position or per-axis value: one number for every axis, or one number per axis. */
export type Values = number | ArrayLike<number>;

/** The free boundary condition (settled by the optimisation). */
export declare const natural: Readonly<{ toString(): "natural" }>;

/** A soft boundary entry: the penalty 1/2 w (x^(i) - target)^2 (criterion 26). */
export interface Weighted {
  readonly target: Values;
  /** The physical weight, or null when given as normalizedWeight. */
  readonly weight: number | null;
  /** The normalised weight wbar_i = w_i T^(2n-1-2i), or null when given as weight. */
  readonly normalizedWeight: number | null;
}

/** `weighted(target, { weight })` or `weighted(target, { normalizedWeight })` (exactly one). */
export declare function weighted(target: Values, options: { weight: number } | { normalizedWeight: number }): Weighted;

/** A boundary entry: a value, natural, or weighted(...). */
export type Entry = Values | typeof natural | Weighted;

/** A planned movement (immutable; made by the planning functions). */
export declare class Trajectory {
  private constructor();
  /** The planning function that made it ("minimumEffort", "minimumJerk", ...). */
  readonly model: string;
  /** Time of the start, s. */
  readonly startTime: number;
  /** Movement time, s. */
  readonly duration: number;
  /** startTime + duration, s. */
  readonly endTime: number;
  /** Number of axes. */
  readonly dims: number;
  /** The model's order (real for a fractional minimum effort); null for Beta and superpose. */
  readonly order: number | null;
  /** The criterion's value; NaN where the model has none (a superposition, a target jump). */
  readonly cost: number;
  /** The largest speed, m/s. */
  readonly peakSpeed: number;
  /** When the speed peaks, s. */
  readonly peakSpeedTime: number;
  /**
   * Minimum time: the n+1 switching instants; bounded effort: the arc boundaries (one array per
   * axis for several axes); null for the other models.
   */
  readonly switchTimes: Float64Array | Float64Array[] | null;
  /** Bounded effort: the kind of each arc (one list per axis for several axes); else null. */
  readonly arcKinds: ("upper" | "lower" | "singular")[] | ("upper" | "lower" | "singular")[][] | null;
  /** The passage times of the via points, s; null without via points. */
  readonly viaTimes: Float64Array | null;
  /**
   * The nu-th time derivative (m/s^nu, default 0: position) at t (s). A number t gives a
   * number for a 1-axis movement and a Float64Array(dims) otherwise; an array gives a
   * Float64Array of length t.length * dims, row-major (time, then axis).
   */
  evaluate(t: number, nu?: number): number | Float64Array;
  evaluate(t: Float64Array | ArrayLike<number>, nu?: number): Float64Array;
  /** evaluate(t, nu) into out (length t.length * dims); returns out. */
  evaluateInto(t: Times, nu: number, out: Float64Array): Float64Array;
  /** Release the wasm memory now (safe to call twice; a FinalizationRegistry also releases). */
  free(): void;
}

export interface MinimumEffortOptions {
  start: Entry;
  end: Entry;
  /** Movement time T > 0, s. */
  duration: number;
  /** Order n of the criterion (default 3); a real order >= 1 gives the fractional profile. */
  order?: number;
  /** Derivatives 1..n-1 at the start: [velocity, acceleration, ...]; null: at rest. */
  initial?: Entry[] | null;
  /** Derivatives 1..n-1 at the end. */
  final?: Entry[] | null;
  /** Time of the start, s (default 0). */
  startTime?: number;
  /** Positions to pass through (numbers for 1 axis, else one array per point). */
  via?: Values[] | null;
  /** Absolute passage times, s; omitted: the optimal ones. */
  viaTimes?: ArrayLike<number> | null;
}
export type MinimumJerkOptions = Omit<MinimumEffortOptions, "order" | "via" | "viaTimes">;
export interface BetaProfileOptions {
  start: Values;
  end: Values;
  duration: number;
  a: number;
  b: number;
  startTime?: number;
}
export interface MinimumTimeOptions {
  start: Values;
  end: Values;
  /** Order n of the integrator (default 3). */
  order?: number;
  /** Bound on |x^(n)|, m/s^n (or give duration; exactly one). */
  maxControl?: Values | null;
  /** Movement time, s (instead of maxControl). */
  duration?: number | null;
  startTime?: number;
}
export interface BoundedEffortOptions {
  start: Values;
  end: Values;
  duration: number;
  /** Order n whose derivative is bounded (default 3). */
  order?: number;
  /** Order of the minimised derivative; must be n - 1 (omitted: n - 1). */
  costOrder?: number | null;
  maxControl: Values;
  startTime?: number;
  /** Intervals of the structure-identification QP (default 1000). */
  intervals?: number;
}
export interface TargetJumpOptions {
  start: Values;
  firstTarget: Values;
  secondTarget: Values;
  duration: number;
  /** When the target jumps, s, within [0, duration]. */
  jumpTime: number;
  order?: number;
  /** Reaction delay >= 0 s (default 0). */
  delay?: number;
  /** Duration of the second movement, s (default: duration). */
  secondDuration?: number | null;
}

export declare function minimumEffort(options: MinimumEffortOptions): Trajectory;
export declare function minimumJerk(options: MinimumJerkOptions): Trajectory;
export declare function betaProfile(options: BetaProfileOptions): Trajectory;
export declare function minimumTime(options: MinimumTimeOptions): Trajectory;
export declare function boundedEffort(options: BoundedEffortOptions): Trajectory;
export declare function targetJump(options: TargetJumpOptions): Trajectory;
export declare function superpose(...trajectories: Trajectory[]): Trajectory;

/** The kind of a core failure. */
export type ErrorKind = "InvalidArgument" | "IllPosed" | "IllConditioned" | "Infeasible" | "TooLarge" | "Internal";

/** A failure of the core: the core's message, and the argument, requirement and value. */
export declare class ReachplanError extends Error {
  readonly kind: ErrorKind;
  /** The offending argument in this package's spelling (camelCase: maxControl, viaTimes[1]). */
  readonly argument: string | null;
  readonly requirement: string | null;
  readonly value: string | null;
}
export declare class InvalidArgumentError extends ReachplanError {}
export declare class IllPosedError extends ReachplanError {}
export declare class IllConditionedError extends ReachplanError {}
export declare class InfeasibleError extends ReachplanError {}
export declare class TooLargeError extends ReachplanError {}
/** A wrong JavaScript type, a missing required option or an unknown option key. */
export declare class ReachplanTypeError extends TypeError {
  readonly kind: "Type";
  readonly argument: string | null;
  readonly requirement: string | null;
  readonly value: string | null;
}

// The error classes of reachplan and the mapping of the core's failures to them.
//
// Every failure of the core (a CoreFailure of the wasm crate) becomes the subclass of
// ReachplanError matching its kind, with the core's message as .message and its argument,
// requirement and value. A wrong JavaScript type or an unknown option key is a
// ReachplanTypeError (a TypeError), raised by this package before the core is called.

import * as wasm from "../pkg/reachplan_wasm.js";

/** Base class of every error of the core: .kind, .argument, .requirement, .value, .message. */
export class ReachplanError extends Error {
  constructor(message, { kind = "Internal", argument = null, requirement = null, value = null } = {}) {
    super(message);
    this.name = new.target.name;
    this.kind = kind;
    this.argument = argument;
    this.requirement = requirement;
    this.value = value;
  }
}

/** An argument violates its documented requirement. */
export class InvalidArgumentError extends ReachplanError {}

/** The boundary conditions do not determine a unique optimum. */
export class IllPosedError extends ReachplanError {}

/** Well posed, but float64 cannot meet the accuracy contract. */
export class IllConditionedError extends ReachplanError {}

/** No trajectory satisfies the constraints (a duration below the minimum time, say). */
export class InfeasibleError extends ReachplanError {}

/** The request needs more memory or time than the documented limits allow. */
export class TooLargeError extends ReachplanError {}

/** A wrong JavaScript type, a missing or an unknown option: .argument names it. */
export class ReachplanTypeError extends TypeError {
  constructor(message, { argument = null, requirement = null, value = null } = {}) {
    super(message);
    this.name = "ReachplanTypeError";
    this.kind = "Type";
    this.argument = argument;
    this.requirement = requirement;
    this.value = value;
  }
}

const CLASSES = {
  InvalidArgument: InvalidArgumentError,
  IllPosed: IllPosedError,
  IllConditioned: IllConditionedError,
  Infeasible: InfeasibleError,
  TooLarge: TooLargeError,
};

/** An argument name as the core spells it (snake_case) in this package's spelling. */
export function camelCase(argument) {
  return argument.replace(/_([a-z])/g, (_, letter) => letter.toUpperCase());
}

/** The ReachplanError of a CoreFailure (which is released). */
function fromFailure(failure) {
  const fields = {
    kind: failure.kind,
    argument: camelCase(failure.argument),
    requirement: failure.requirement,
    value: failure.value,
  };
  const message = failure.message;
  failure.free();
  const Class = CLASSES[fields.kind] ?? ReachplanError;
  return new Class(message, fields);
}

/** Run a call of the wasm module, turning its failures into this package's errors. */
export function call(f) {
  try {
    return f();
  } catch (error) {
    if (error instanceof wasm.CoreFailure) throw fromFailure(error);
    if (error instanceof WebAssembly.RuntimeError) {
      const panic = wasm.last_panic();
      throw new ReachplanError(`internal error in reachplan-core (please report): ${panic || error.message}`, {
        kind: "Internal",
      });
    }
    throw error;
  }
}

/** Text of a value in a type error: short, with its type. */
function describe(value) {
  let text;
  if (typeof value === "string") text = JSON.stringify(value);
  else if (typeof value === "bigint") text = `${value}n`;
  else if (Array.isArray(value)) text = `[${value.map((v) => (typeof v === "string" ? JSON.stringify(v) : String(v))).join(", ")}]`;
  else if (value !== null && typeof value === "object") text = Object.prototype.toString.call(value);
  else text = String(value);
  if (text.length > 80) text = `${text.slice(0, 77)}...`;
  const type = value === null ? "null" : typeof value === "object" ? value.constructor?.name ?? "object" : typeof value;
  return `${text} of type ${type}`;
}

/** A ReachplanTypeError: `argument` must be `requirement`, got `value` (described). */
export function typeError(argument, requirement, value) {
  const got = describe(value);
  return new ReachplanTypeError(`${argument} must be ${requirement}, got ${got}`, { argument, requirement, value: got });
}

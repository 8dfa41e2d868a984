// Conversion of JavaScript values to what the wasm module takes (types and shapes only; every
// value check is the core's): numbers, Float64Arrays, and the flat encodings of positions and
// boundary entries that crates/reachplan-wasm/src/convert.rs decodes:
//   values:  [count, v...]   count -1: one number for every axis; else a vector of count numbers
//   entries: records [0, values] a value | [1] natural | [2 or 3, values of the target, weight]
//            weighted with a physical (2) or normalised (3) weight.

import { ReachplanTypeError, typeError } from "./errors.js";

/** The free (natural) boundary condition: settled by the optimisation. */
class Natural {
  toString() {
    return "natural";
  }
}
export const natural = Object.freeze(new Natural());

/** A soft boundary entry: the penalty 1/2 w (x^(i) - target)^2 (criterion 26). */
export class Weighted {
  constructor(target, weight, normalized) {
    this.target = target;
    this.weight = normalized ? null : weight;
    this.normalizedWeight = normalized ? weight : null;
    Object.freeze(this);
  }
}

/** `weighted(target, { weight })` or `weighted(target, { normalizedWeight })`. */
export function weighted(target, options) {
  values("target", target);
  if (options === null || typeof options !== "object" || Array.isArray(options)) {
    throw typeError("options", "an object { weight } or { normalizedWeight }", options);
  }
  checkKeys("weighted", options, ["weight", "normalizedWeight"]);
  const { weight, normalizedWeight } = options;
  const given = [weight, normalizedWeight].filter((w) => w !== undefined && w !== null).length;
  if (given !== 1) {
    const got = given === 2 ? "both" : "neither";
    throw new ReachplanTypeError(`weight must be given, or else normalizedWeight (exactly one of them), got ${got}`, {
      argument: "weight",
      requirement: "given, or else normalizedWeight (exactly one of them)",
      value: got,
    });
  }
  const normalized = weight === undefined || weight === null;
  return new Weighted(target, real(normalized ? "normalizedWeight" : "weight", normalized ? normalizedWeight : weight), normalized);
}

/** Whether `value` is an array or a typed array of numbers (not BigInt64Array, not DataView). */
function isNumberList(value) {
  if (Array.isArray(value)) return true;
  return ArrayBuffer.isView(value) && !(value instanceof DataView) && !(value instanceof BigInt64Array) && !(value instanceof BigUint64Array);
}

/** A real number (NaN and infinities included: the core checks finiteness). */
export function real(name, value) {
  if (typeof value === "number") return value;
  throw typeError(name, "a real number", value);
}

/** An optional real number: `fallback` when undefined or null. */
export function optionalReal(name, value, fallback) {
  return value === undefined || value === null ? fallback : real(name, value);
}

/** An integer (a count or a derivative order). */
export function integer(name, value) {
  if (typeof value === "number" && Number.isInteger(value)) return value;
  throw typeError(name, "an integer", value);
}

/** A list of real numbers as a Float64Array (elements named `name[i]`). */
export function reals(name, value) {
  if (value instanceof Float64Array) return value;
  if (!isNumberList(value)) throw typeError(name, "an array of real numbers", value);
  if (!Array.isArray(value)) return Float64Array.from(value);
  const result = new Float64Array(value.length);
  for (let i = 0; i < value.length; i++) result[i] = real(`${name}[${i}]`, value[i]);
  return result;
}

/** Append the values encoding of a position (a number, or an array of one number per axis). */
function pushValues(stream, name, value) {
  if (typeof value === "number") {
    stream.push(-1, value);
    return;
  }
  if (!isNumberList(value)) throw typeError(name, "a real number or an array of real numbers", value);
  stream.push(value.length);
  for (let i = 0; i < value.length; i++) stream.push(Array.isArray(value) ? real(`${name}[${i}]`, value[i]) : Number(value[i]));
}

/** The values encoding of a position or per-axis parameter. */
export function values(name, value) {
  const stream = [];
  pushValues(stream, name, value);
  return Float64Array.from(stream);
}

/** The values encoding of a list of positions (via points). */
export function valuesList(name, value) {
  if (!isNumberList(value)) throw typeError(name, "an array of positions", value);
  const stream = [];
  for (let k = 0; k < value.length; k++) pushValues(stream, `${name}[${k}]`, value[k]);
  return Float64Array.from(stream);
}

function pushEntry(stream, name, value) {
  if (value === natural) {
    stream.push(1);
  } else if (value instanceof Weighted) {
    stream.push(value.normalizedWeight === null ? 2 : 3);
    pushValues(stream, `${name}.target`, value.target);
    stream.push(value.normalizedWeight === null ? value.weight : value.normalizedWeight);
  } else {
    if (typeof value !== "number" && !isNumberList(value)) {
      throw typeError(name, "a real number, an array of real numbers, natural or weighted(...)", value);
    }
    stream.push(0);
    pushValues(stream, name, value);
  }
}

/** The entries encoding of one boundary entry (a position of minimum effort). */
export function entry(name, value) {
  const stream = [];
  pushEntry(stream, name, value);
  return Float64Array.from(stream);
}

/** The entries encoding of a boundary state (derivatives 1, 2, ...); undefined: at rest. */
export function state(name, value) {
  if (value === undefined || value === null) return undefined;
  if (!isNumberList(value)) throw typeError(name, "an array of boundary entries (numbers, natural, weighted(...)) or null", value);
  const stream = [];
  for (let i = 0; i < value.length; i++) pushEntry(stream, `${name}[${i}]`, value[i]);
  return Float64Array.from(stream);
}

/** Check the keys of an options object: unknown keys are a ReachplanTypeError. */
export function checkKeys(model, options, known) {
  for (const key of Object.keys(options)) {
    if (!known.includes(key)) {
      throw new ReachplanTypeError(`${key} is not an option of ${model} (options: ${known.join(", ")})`, {
        argument: key,
        requirement: `one of ${known.join(", ")}`,
        value: key,
      });
    }
  }
}

/** The options object of a planner, checked: an object with known keys and every required one. */
export function options(model, given, known, required) {
  if (given === null || typeof given !== "object" || Array.isArray(given)) {
    throw typeError("options", `an object of the options of ${model}`, given);
  }
  checkKeys(model, given, known);
  for (const key of required) {
    if (given[key] === undefined || given[key] === null) {
      throw new ReachplanTypeError(`${key} is required by ${model}`, { argument: key, requirement: "given", value: "missing" });
    }
  }
  return given;
}

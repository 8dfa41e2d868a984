// C code of a call, for the C library's header (crates/reachplan-c/include/reachplan.h):
// a complete program that plans the call, samples it like the page and prints the cost and
// the velocity at the middle sample. C99 (compound literals for the small arrays).

import { SAMPLE_COUNT } from "./plan.js";

function cNumber(value) {
  if (Number.isNaN(value)) return "NAN";
  if (value === Infinity) return "INFINITY";
  if (value === -Infinity) return "-INFINITY";
  if (Object.is(value, -0)) return "-0.0";
  const text = String(value);
  return /[.eE]/.test(text) ? text : `${text}.0`;
}

/** `{a, b}` of numbers (a position or a row of them). */
function cArray(values) {
  return `{${values.map(cNumber).join(", ")}}`;
}

const perAxis = (value, dims) => (Array.isArray(value) ? value : Array(dims).fill(value));

function entryInitializer(entry, dims) {
  if (entry !== null && typeof entry === "object" && entry.natural) return "{REACHPLAN_NATURAL, NULL, 0.0}";
  if (entry !== null && typeof entry === "object" && entry.weighted) {
    const { target, normalizedWeight } = entry.weighted;
    return `{REACHPLAN_NORMALIZED_WEIGHTED, (const double[])${cArray(perAxis(target, dims))}, ${cNumber(normalizedWeight)}}`;
  }
  return `{REACHPLAN_FIXED, (const double[])${cArray(perAxis(entry, dims))}, 0.0}`;
}

/** Declarations and option assignments of each planner; `call` options as in models.js. */
function plannerLines(call, dims) {
  const o = call.options;
  const lines = [];
  const position = (name, value) => lines.push(`    const double ${name}[${dims}] = ${cArray(perAxis(value, dims))};`);
  const options = (kind) => lines.push(`    reachplan_${kind}_options options = reachplan_${kind}_options_default();`);
  switch (call.fn) {
    case "minimumEffort":
    case "minimumJerk": {
      position("start", o.start);
      position("end", o.end);
      options("minimum_effort");
      if (o.order !== undefined) lines.push(`    options.order = ${cNumber(o.order)};`);
      for (const end of ["initial", "final"]) {
        if (!Array.isArray(o[end])) continue;
        lines.push(`    const reachplan_boundary_entry ${end}_entries[${o[end].length}] = {`,
                   ...o[end].map((entry) => `        ${entryInitializer(entry, dims)},`), "    };",
                   `    options.${end}_entries = ${end}_entries;`,
                   `    options.${end}_count = ${o[end].length};`);
      }
      if (o.via) {
        lines.push(`    const double via[${o.via.length * dims}] = ${cArray(o.via.flat())};`,
                   "    options.via = via;", `    options.via_count = ${o.via.length};`);
      }
      if (o.viaTimes) {
        lines.push(`    const double via_times[${o.viaTimes.length}] = ${cArray(o.viaTimes)};`,
                   "    options.via_times = via_times;");
      }
      return { lines, planner: "reachplan_minimum_effort",
               args: [String(dims), "start", "end", cNumber(o.duration), "&options", "&trajectory"] };
    }
    case "betaProfile":
      position("start", o.start);
      position("end", o.end);
      return { lines, planner: "reachplan_beta_profile",
               args: [String(dims), "start", "end", cNumber(o.duration), cNumber(o.a), cNumber(o.b), "NULL", "&trajectory"] };
    case "minimumTime":
      position("start", o.start);
      position("end", o.end);
      options("minimum_time");
      lines.push(`    options.order = ${cNumber(o.order)};`);
      if (o.maxControl !== undefined) {
        lines.push(`    const double max_control[${dims}] = ${cArray(perAxis(o.maxControl, dims))};`,
                   "    options.max_control = max_control;");
      } else {
        lines.push(`    const double duration = ${cNumber(o.duration)};`, "    options.duration = &duration;");
      }
      return { lines, planner: "reachplan_minimum_time",
               args: [String(dims), "start", "end", "&options", "&trajectory"] };
    case "boundedEffort":
      position("start", o.start);
      position("end", o.end);
      lines.push(`    const double max_control[${dims}] = ${cArray(perAxis(o.maxControl, dims))};`);
      options("bounded_effort");
      lines.push(`    options.order = ${cNumber(o.order)};`);
      return { lines, planner: "reachplan_bounded_effort",
               args: [String(dims), "start", "end", cNumber(o.duration), "max_control", "&options", "&trajectory"] };
    case "targetJump":
      position("start", o.start);
      position("first_target", o.firstTarget);
      position("second_target", o.secondTarget);
      options("target_jump");
      lines.push(`    options.order = ${cNumber(o.order)};`, `    options.delay = ${cNumber(o.delay)};`);
      if (o.secondDuration !== undefined) {
        lines.push(`    const double second_duration = ${cNumber(o.secondDuration)};`,
                   "    options.second_duration = &second_duration;");
      }
      return { lines, planner: "reachplan_target_jump",
               args: [String(dims), "start", "first_target", "second_target", cNumber(o.duration),
                      cNumber(o.jumpTime), "&options", "&trajectory"] };
    default:
      throw new Error(`no C export for ${call.fn}`);
  }
}

/** A C program planning `call` with the C library and sampling it like the page. */
export function cCode(call) {
  const position = call.options.start;
  const dims = Array.isArray(position) ? position.length : 1;
  const { lines, planner, args } = plannerLines(call, dims);
  const body = lines.join("\n");
  const usesMath = /\b(INFINITY|NAN)\b/.test(body);
  return [
    "#include <stdio.h>",
    ...(usesMath ? ["#include <math.h>"] : []),
    "#include <reachplan.h>",
    "",
    `#define DIMS ${dims}`,
    `#define SAMPLES ${SAMPLE_COUNT}`,
    "",
    "static int fail(const char *call) {",
    "    fprintf(stderr, \"%s: %s: %s\\n\", call, reachplan_status_name(reachplan_last_error_status()),",
    "            reachplan_last_error_message());",
    "    return 1;",
    "}",
    "",
    "int main(void) {",
    body,
    "    reachplan_trajectory *trajectory = NULL;",
    `    if (${planner}(${args.join(", ")}) != REACHPLAN_OK) return fail("${planner}");`,
    "",
    "    double start_time, end_time, cost;",
    "    reachplan_trajectory_start_time(trajectory, &start_time);",
    "    reachplan_trajectory_end_time(trajectory, &end_time);",
    "    reachplan_trajectory_cost(trajectory, &cost);",
    "    static double times[SAMPLES], velocity[SAMPLES * DIMS];",
    "    for (size_t i = 0; i < SAMPLES; i++) times[i] = start_time + (end_time - start_time) * (double)i / (SAMPLES - 1);",
    "    if (reachplan_trajectory_evaluate(trajectory, times, SAMPLES, 1, velocity, SAMPLES * DIMS) != REACHPLAN_OK) {",
    "        reachplan_trajectory_free(trajectory);",
    "        return fail(\"reachplan_trajectory_evaluate\");",
    "    }",
    "    printf(\"cost %.17g, velocity at t = %.17g: %.17g\\n\", cost, times[SAMPLES / 2], velocity[SAMPLES / 2 * DIMS]);",
    "    reachplan_trajectory_free(trajectory);",
    "    return 0;",
    "}",
    "",
  ].join("\n");
}

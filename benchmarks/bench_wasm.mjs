// WebAssembly in Node against the native core, in one run: the per-sample time of evaluating
// 10^6 samples (positions at evenly spaced times over [-0.1, 1.1] s of 1-s movements) through
// the npm package (js/, built by `npm run build` there) and natively through the core
// (crates/reachplan-wasm/examples/native_evaluate.rs, run twice: RAYON_NUM_THREADS=1 and the
// default pool of every core). Best of repeats everywhere; prints the ratios.
//
// wasm `evaluate` returns a new Float64Array (compared with native `evaluate_new` into a fresh
// allocation, "fresh"); wasm `evaluateInto` writes into a reused one (compared with native
// `evaluate` into a reused buffer, "reused"). The wasm side runs on one thread; the target
// (issue: within 3x of the native per-sample time) is read against native single-threaded.
//
// Run (from the repository root):
//   (cd js && npm run build) && node benchmarks/bench_wasm.mjs [samples] [repeats]

import { execFileSync } from "node:child_process";
import { fileURLToPath } from "node:url";
import path from "node:path";
import * as rp from "../js/index.js";

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..");
const samples = Number(process.argv[2] ?? 1e6);
const repeats = Number(process.argv[3] ?? 40);

const CASES = {
  "minimum jerk 1-D": () => rp.minimumEffort({ start: [0], end: [0.3], duration: 1, order: 3 }),
  "minimum snap 3-D": () => rp.minimumEffort({ start: [0, 0, 0], end: [0.1, 0.2, 0.3], duration: 1, order: 4 }),
  "fractional order 3.5 1-D": () => rp.minimumEffort({ start: [0], end: [0.3], duration: 1, order: 3.5 }),
};

function native(threads) {
  const environment = { ...process.env };
  if (threads === 1) environment.RAYON_NUM_THREADS = "1";
  else delete environment.RAYON_NUM_THREADS;
  const output = execFileSync(
    "cargo",
    ["run", "--quiet", "--release", "-p", "reachplan-wasm", "--example", "native_evaluate", "--", String(samples), String(repeats)],
    { cwd: root, encoding: "utf8", env: environment },
  );
  return Object.fromEntries(output.trim().split("\n").map((line) => JSON.parse(line)).map((row) => [row.case, row]));
}

function wasm(make) {
  const trajectory = make();
  const times = Float64Array.from({ length: samples }, (_, i) => -0.1 + (1.2 * i) / (samples - 1));
  const out = new Float64Array(samples * trajectory.dims);
  let [fresh, reused] = [Infinity, Infinity];
  for (let r = 0; r < repeats; r++) {
    let started = performance.now();
    trajectory.evaluate(times, 0);
    fresh = Math.min(fresh, performance.now() - started);
    started = performance.now();
    trajectory.evaluateInto(times, 0, out);
    reused = Math.min(reused, performance.now() - started);
  }
  trajectory.free();
  return { fresh_ns: (fresh * 1e6) / samples, reused_ns: (reused * 1e6) / samples };
}

const single = native(1);
const measured = Object.fromEntries(Object.entries(CASES).map(([name, make]) => [name, wasm(make)]));
const parallel = native(0);
const threads = Object.values(parallel)[0].threads;

console.log(`evaluate ${samples} samples, best of ${repeats}; ns per sample; Node ${process.version}, native threads 1 and ${threads}`);
const header = ["case", "mode", "wasm", "native 1 thread", "ratio", `native ${threads} threads`, "ratio"];
const rows = [];
for (const name of Object.keys(CASES)) {
  for (const [mode, key, call] of [["fresh", "fresh_ns", "evaluate"], ["reused", "reused_ns", "evaluateInto"]]) {
    const [w, one, many] = [measured[name][key], single[name][key], parallel[name][key]];
    rows.push([name, `${mode} (${call})`, w.toFixed(2), one.toFixed(2), (w / one).toFixed(2), many.toFixed(2), (w / many).toFixed(2)]);
  }
}
const widths = header.map((h, i) => Math.max(h.length, ...rows.map((r) => r[i].length)));
for (const row of [header, ...rows]) console.log(row.map((cell, i) => cell.padEnd(widths[i])).join("  "));

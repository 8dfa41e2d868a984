// Loading of the wasm module (top-level await): in Node the bytes of the .wasm file next to
// the glue module, in a browser (or a bundler) a fetch of its URL. Exports the module's
// memory (evaluations read and write numbers in place there).

import init, { initSync } from "../pkg/reachplan_wasm.js";

const url = new URL("../pkg/reachplan_wasm_bg.wasm", import.meta.url);

let exports;
if (typeof process !== "undefined" && process.versions?.node !== undefined && url.protocol === "file:") {
  const fs = "node:fs/promises";
  const { readFile } = await import(/* @vite-ignore */ fs);
  exports = initSync({ module: await readFile(url) });
} else {
  exports = await init({ module_or_path: url });
}

/** The wasm module's memory (its buffer changes when the memory grows: read it each time). */
export const memory = exports.memory;

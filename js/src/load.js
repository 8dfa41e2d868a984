// Loading of the wasm module (top-level await): in Node the bytes of the .wasm file next to
// the glue module, in a browser (or a bundler) a fetch of its URL.

import init, { initSync } from "../pkg/reachplan_wasm.js";

const url = new URL("../pkg/reachplan_wasm_bg.wasm", import.meta.url);

if (typeof process !== "undefined" && process.versions?.node !== undefined && url.protocol === "file:") {
  const fs = "node:fs/promises";
  const { readFile } = await import(/* @vite-ignore */ fs);
  initSync({ module: await readFile(url) });
} else {
  await init({ module_or_path: url });
}

// npm run build: compile crates/reachplan-wasm for wasm32-unknown-unknown (cargo, release) and
// generate the JavaScript glue with wasm-bindgen --target web into js/pkg/ (git-ignored).
// The wasm is compiled with the simd128 target feature (128-bit SIMD, in every current browser
// and in Node >= 16): the core's evaluation kernels vectorise to two lanes.
// The wasm-bindgen CLI must match the wasm-bindgen crate of Cargo.lock: the one on PATH is used
// when `wasm-bindgen --version` says so; otherwise that version is installed once with
// `cargo install --root <cargo target dir>/tools` and used from there.

import { execFileSync, spawnSync } from "node:child_process";
import { fileURLToPath } from "node:url";
import path from "node:path";

const WASM_BINDGEN_VERSION = "0.2.130";
const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, "..", "..");
const out = path.resolve(here, "..", "pkg");

const SIMD = "-C target-feature=+simd128";
const FLAGS = "CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS";
const environment = { ...process.env, [FLAGS]: [process.env[FLAGS], SIMD].filter(Boolean).join(" ") };

function run(command, args) {
  console.log(`> ${command} ${args.join(" ")}`);
  const result = spawnSync(command, args, { cwd: root, stdio: "inherit", env: environment });
  if (result.error) throw result.error;
  if (result.status !== 0) process.exit(result.status ?? 1);
}

function bindgenVersion(program) {
  const result = spawnSync(program, ["--version"], { encoding: "utf8" });
  return result.status === 0 ? result.stdout.trim().split(/\s+/)[1] : null;
}

const installed = spawnSync("rustup", ["target", "list", "--installed"], { encoding: "utf8" });
if (installed.status === 0 && !installed.stdout.split("\n").includes("wasm32-unknown-unknown")) {
  console.error("the Rust target wasm32-unknown-unknown is not installed: rustup target add wasm32-unknown-unknown");
  process.exit(1);
}

const metadata = JSON.parse(execFileSync("cargo", ["metadata", "--format-version", "1", "--no-deps"], { cwd: root, encoding: "utf8" }));
const tools = path.join(metadata.target_directory, "tools");
const local = path.join(tools, "bin", "wasm-bindgen");
let bindgen = "wasm-bindgen";
if (bindgenVersion(bindgen) !== WASM_BINDGEN_VERSION) {
  bindgen = local;
  const found = bindgenVersion(local);
  if (found !== WASM_BINDGEN_VERSION) {
    console.log(`wasm-bindgen ${found ?? "(not found)"} is not ${WASM_BINDGEN_VERSION}: installing it into ${tools}`);
    run("cargo", ["install", "--force", "--root", tools, "wasm-bindgen-cli", "--version", WASM_BINDGEN_VERSION]);
  }
}

run("cargo", ["build", "--release", "--target", "wasm32-unknown-unknown", "-p", "reachplan-wasm"]);
const wasm = path.join(metadata.target_directory, "wasm32-unknown-unknown", "release", "reachplan_wasm.wasm");
run(bindgen, ["--target", "web", "--out-dir", out, wasm]);

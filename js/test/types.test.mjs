// The hand-written types (index.d.ts) against the module: tsc --noEmit type-checks
// test/usage.ts (the documented API, and misuses that must not type-check), and the names
// index.d.ts declares are exactly the module's exports.

import { test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { spawnSync } from "node:child_process";
import { createRequire } from "node:module";
import { fileURLToPath } from "node:url";
import * as rp from "../index.js";

const here = (relative) => fileURLToPath(new URL(relative, import.meta.url));

test("index.d.ts type-checks the documented usage (tsc --noEmit)", () => {
  const tsc = createRequire(import.meta.url).resolve("typescript/bin/tsc");
  const result = spawnSync(process.execPath, [tsc, "-p", here("./tsconfig.json")], { encoding: "utf8" });
  assert.equal(result.status, 0, result.stdout + result.stderr);
});

test("index.d.ts declares exactly the module's exports", () => {
  const declarations = readFileSync(here("../index.d.ts"), "utf8");
  const declared = [...declarations.matchAll(/^export declare (?:const|function|class) (\w+)/gm)].map((m) => m[1]);
  assert.deepEqual([...new Set(declared)].sort(), Object.keys(rp).sort());
});

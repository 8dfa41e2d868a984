// `npm test` runs this first: build the js package's WebAssembly output if it is missing (the
// package cannot be imported), then build web/dist.

import { execFileSync, spawnSync } from "node:child_process";
import { fileURLToPath } from "node:url";

const web = fileURLToPath(new URL("..", import.meta.url));

function packageLoads() {
  const probe = spawnSync(process.execPath, ["--input-type=module", "-e", 'await import("reachplan")'],
                          { cwd: web, encoding: "utf8" });
  if (probe.status === 0) return null;
  const lines = probe.stderr.trim().split("\n");
  return lines.find((line) => /Error/.test(line)) ?? lines[lines.length - 1];
}

let problem = packageLoads();
if (problem !== null) {
  console.log(`reachplan does not load (${problem}); building it: npm --prefix ../js run build`);
  execFileSync("npm", ["--prefix", "../js", "run", "build"], { cwd: web, stdio: "inherit" });
  problem = packageLoads();
  if (problem !== null) {
    console.error(`reachplan still does not load after its build:\n${problem}`);
    process.exit(1);
  }
}
execFileSync(process.execPath, ["scripts/build.mjs"], { cwd: web, stdio: "inherit" });

// `npm run build`: web/dist = the page (web/src) + the files the reachplan package publishes
// (as `npm pack` lists them) under dist/reachplan/, with the page's import map pointing at the
// package's entry module. The result is static files to host anywhere.

import { execFileSync } from "node:child_process";
import { cpSync, mkdirSync, readFileSync, realpathSync, rmSync, writeFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

const web = fileURLToPath(new URL("..", import.meta.url));
const source = join(web, "src");
const dist = join(web, "dist");
const packageDir = realpathSync(join(web, "node_modules", "reachplan"));
const manifest = JSON.parse(readFileSync(join(packageDir, "package.json"), "utf8"));

/** The package's entry module for `import` (exports, then module, then main). */
function entryModule() {
  let entry = manifest.exports;
  if (entry && typeof entry === "object" && "." in entry) entry = entry["."];
  while (entry && typeof entry === "object") entry = entry.browser ?? entry.import ?? entry.default;
  return (entry ?? manifest.module ?? manifest.main ?? "index.js").replace(/^\.\//, "");
}

/** The files `npm pack` would publish, relative to the package folder. */
function packageFiles() {
  const output = execFileSync("npm", ["pack", "--dry-run", "--json", "--ignore-scripts"],
                              { cwd: packageDir, encoding: "utf8", stdio: ["ignore", "pipe", "inherit"] });
  return JSON.parse(output)[0].files.map((file) => file.path);
}

rmSync(dist, { recursive: true, force: true });
cpSync(source, dist, { recursive: true });
for (const file of packageFiles()) {
  const target = join(dist, "reachplan", file);
  mkdirSync(dirname(target), { recursive: true });
  cpSync(join(packageDir, file), target);
}
const page = join(dist, "index.html");
const entry = `./reachplan/${entryModule()}`;
const html = readFileSync(page, "utf8").replace(
  /<script type="importmap">[^<]*<\/script>/,
  `<script type="importmap">{ "imports": { "reachplan": "${entry}" } }</script>`);
writeFileSync(page, html);
console.log(`built ${dist} (reachplan entry ${entry})`);

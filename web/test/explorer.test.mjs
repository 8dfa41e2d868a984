// Browser tests of the explorer page (web/dist, built by `npm test`'s pretest) in the system
// Chromium. Plotted samples are read through `window.explorer.state()` and compared with the
// reachplan package called here in Node for the same parameters, and with the figures'
// defining numbers (closed forms of the paper, docs/corrections.md).

import { after, before, test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync, spawnSync } from "node:child_process";
import { existsSync, mkdirSync, readFileSync, writeFileSync } from "node:fs";
import { cpus, loadavg } from "node:os";
import { fileURLToPath } from "node:url";
import * as rp from "reachplan";
import { openBrowser, openPage } from "./browser.mjs";

const web = fileURLToPath(new URL("..", import.meta.url));
const results = fileURLToPath(new URL("../test-results/", import.meta.url));
mkdirSync(results, { recursive: true });

const SAMPLES = 1000;
let browser;

before(async () => { browser = await openBrowser(); });
after(async () => { await browser?.close(); });

/** A fresh page; the test fails on any console error, page error or failed request. */
async function freshPage(t) {
  const problems = [];
  const page = await openPage(browser, problems);
  t.after(async () => {
    await page.close();
    assert.deepEqual(problems, [], "console errors or failed requests");
  });
  return page;
}

const state = (page) => page.evaluate(() => window.explorer.state());

/** The page's sample times, written out independently: SAMPLES points from start to end. */
function times(startTime, endTime) {
  return Float64Array.from({ length: SAMPLES }, (_, i) => startTime + ((endTime - startTime) * i) / (SAMPLES - 1));
}

/** |a - b| <= 1e-15 |b| + 1e-15 max|b| per derivative (the golden-value rule of the project). */
function assertClose(actual, expected, message) {
  assert.equal(actual.length, expected.length, `${message}: length`);
  let largest = 0;
  for (const v of expected) if (Number.isFinite(v)) largest = Math.max(largest, Math.abs(v));
  for (let i = 0; i < expected.length; i += 1) {
    const a = actual[i];
    const b = expected[i];
    if (!Number.isFinite(b)) {
      assert.ok(Object.is(a, b) || (Number.isNaN(a) && Number.isNaN(b)), `${message}[${i}]: ${a} vs ${b}`);
      continue;
    }
    assert.ok(Math.abs(a - b) <= 1e-15 * Math.abs(b) + 1e-15 * largest, `${message}[${i}]: ${a} vs ${b}`);
  }
}

/** The curve of the page equals the package's `trajectory` sampled in Node (every derivative). */
function assertCurveIs(curve, trajectory, message) {
  const t = times(trajectory.startTime, trajectory.endTime);
  assertClose(curve.times, t, `${message} times`);
  assert.equal(curve.dims, trajectory.dims, `${message} dims`);
  for (let nu = 0; nu < 4; nu += 1) assertClose(curve.values[nu], trajectory.evaluate(t, nu), `${message} nu=${nu}`);
  assert.equal(curve.summary.cost, trajectory.cost, `${message} cost`);
  assert.equal(curve.summary.peakSpeed, trajectory.peakSpeed, `${message} peak speed`);
}

const factorial = (n) => (n <= 1 ? 1 : n * factorial(n - 1));
const near = (actual, expected, tolerance, message) => assert.ok(
  Math.abs(actual - expected) <= tolerance * Math.max(1, Math.abs(expected)), `${message}: ${actual} vs ${expected}`);

test("the page loads without console errors and plots minimum jerk", async (t) => {
  const page = await freshPage(t);
  const s = await state(page);
  assert.equal(s.error, null);
  assert.equal(s.curves.length, 1);
  assertCurveIs(s.curves[0], rp.minimumEffort({ start: 0, end: 0.3, duration: 0.5, order: 3 }), "default");
  near(s.curves[0].summary.peakSpeed, (1.875 * 0.3) / 0.5, 1e-12, "peak speed 15/8 L/T");
  assert.equal(await page.locator("#error").isHidden(), true);
  await page.screenshot({ path: `${results}explorer.png` });
});

test("moving the duration and order sliders re-plans with the core's values", async (t) => {
  const page = await freshPage(t);
  await page.focus("#duration-slider");
  for (let k = 0; k < 5; k += 1) await page.keyboard.press("ArrowRight");
  assert.equal(await page.inputValue("#duration-number"), "0.55");
  let s = await state(page);
  assert.equal(s.call.options.duration, 0.55);
  assertCurveIs(s.curves[0], rp.minimumEffort({ start: 0, end: 0.3, duration: 0.55, order: 3 }), "duration 0.55");
  near(s.curves[0].summary.peakSpeed, (1.875 * 0.3) / 0.55, 1e-12, "peak speed");

  await page.focus("#order-slider");
  await page.keyboard.press("ArrowRight");
  assert.equal(await page.inputValue("#order-number"), "3.05");
  s = await state(page);
  assertCurveIs(s.curves[0], rp.minimumEffort({ start: 0, end: 0.3, duration: 0.55, order: 3.05 }), "order 3.05");

  await page.fill("#order-number", "5");
  s = await state(page);
  assertCurveIs(s.curves[0], rp.minimumEffort({ start: 0, end: 0.3, duration: 0.55, order: 5 }), "order 5");
});

test("Figure 1 preset: minimum effort n = 1..10, peak speeds and costs of the closed form", async (t) => {
  const page = await freshPage(t);
  await page.selectOption("#preset", "figure1");
  const s = await state(page);
  assert.equal(s.curves.length, 10);
  s.curves.forEach((curve, k) => {
    const n = k + 1;
    assertCurveIs(curve, rp.minimumEffort({ start: 0, end: 1, duration: 1, order: n }), `n = ${n}`);
    // xdot(1/2) = (2n-1)! / ((n-1)!)^2 / 2^(2n-2) (Table I); J = 1/2 (2n-1)! (2n-2)! / ((n-1)!)^2.
    const peak = factorial(2 * n - 1) / factorial(n - 1) ** 2 / 2 ** (2 * n - 2);
    near(curve.summary.peakSpeed, peak, 1e-12, `peak n = ${n}`);
    near(curve.summary.cost, (0.5 * factorial(2 * n - 1) * factorial(2 * n - 2)) / factorial(n - 1) ** 2, 1e-12, `cost n = ${n}`);
  });
  assert.equal(s.curves[2].summary.peakSpeed.toFixed(12), "1.875000000000");
  await page.screenshot({ path: `${results}figure1.png` });
});

test("Figure 2 preset: integer and fractional orders", async (t) => {
  const page = await freshPage(t);
  await page.selectOption("#preset", "figure2");
  const s = await state(page);
  const orders = [3, 3.25, 3.5, 3.75, 4];
  assert.equal(s.curves.length, orders.length);
  s.curves.forEach((curve, k) => assertCurveIs(curve, rp.minimumEffort({ start: 0, end: 1, duration: 1, order: orders[k] }), `n = ${orders[k]}`));
  // I_s(a, a)' at 1/2 = 2 Gamma(a + 1/2) / (sqrt(pi) Gamma(a)); a = 3.5: 6.4 / pi.
  near(s.curves[2].summary.peakSpeed, 6.4 / Math.PI, 1e-12, "peak n = 3.5");
  const peaks = s.curves.map((curve) => curve.summary.peakSpeed);
  for (let k = 1; k < peaks.length; k += 1) assert.ok(peaks[k] > peaks[k - 1], "peaks grow with the order");
});

test("Figure 3 preset: Beta profiles peak at (a-1)/(a+b-2)", async (t) => {
  const page = await freshPage(t);
  await page.selectOption("#preset", "figure3");
  const s = await state(page);
  const shapes = [[3, 3], [2, 4], [3, 5], [4, 2], [5, 3]];
  assert.equal(s.curves.length, shapes.length);
  s.curves.forEach((curve, k) => {
    const [a, b] = shapes[k];
    assertCurveIs(curve, rp.betaProfile({ start: 0, end: 1, duration: 1, a, b }), `a=${a} b=${b}`);
    const mode = (a - 1) / (a + b - 2);
    // Beta density at its mode, B(a, b) = (a-1)! (b-1)! / (a+b-1)!.
    const density = (mode ** (a - 1) * (1 - mode) ** (b - 1) * factorial(a + b - 1)) / (factorial(a - 1) * factorial(b - 1));
    near(curve.summary.peakSpeedTime, mode, 1e-9, `peak time a=${a} b=${b}`);
    near(curve.summary.peakSpeed, density, 1e-12, `peak a=${a} b=${b}`);
  });
});

test("Figure 4 preset: weighted accelerations follow eq. 30", async (t) => {
  const page = await freshPage(t);
  await page.selectOption("#preset", "figure4");
  const s = await state(page);
  const weights = [0, 1, 6, 12, 60, 1000, Infinity];
  assert.equal(s.curves.length, weights.length);
  s.curves.forEach((curve, k) => {
    const w = weights[k];
    const entry = rp.weighted(0, { normalizedWeight: w });
    assertCurveIs(curve, rp.minimumEffort({ start: 0, end: 1, duration: 1, order: 3, initial: [0, entry], final: [0, entry] }), `w = ${w}`);
    const finite = Number.isFinite(w);
    near(curve.summary.peakSpeed, finite ? (15 * (w + 10)) / (8 * (w + 12)) : 15 / 8, 1e-12, `v(1/2) w = ${w}`);
    near(curve.values[2][0], finite ? 60 / (w + 12) : 0, 1e-11, `a(0) w = ${w}`);
    near(curve.summary.cost, finite ? (360 * (w + 2)) / (w + 12) : 360, 1e-11, `cost w = ${w}`);
  });
  await page.screenshot({ path: `${results}figure4.png` });
});

test("Figure 5 preset: minimum time n = 1..10, switch times sin^2(pi i / 2n) and Table I", async (t) => {
  const page = await freshPage(t);
  await page.selectOption("#preset", "figure5");
  const s = await state(page);
  assert.equal(s.curves.length, 10);
  s.curves.forEach((curve, k) => {
    const n = k + 1;
    assertCurveIs(curve, rp.minimumTime({ start: 0, end: 1, order: n, duration: 1 }), `n = ${n}`);
    const interior = Array.from({ length: n - 1 }, (_, i) => Math.sin((Math.PI * (i + 1)) / (2 * n)) ** 2);
    const switches = curve.summary.switchTimes;
    const shown = switches.length === n + 1 ? switches.slice(1, -1) : switches;
    assert.equal(shown.length, n - 1, `switch count n = ${n}`);
    shown.forEach((time, i) => near(time, interior[i], 1e-13, `switch ${i + 1} n = ${n}`));
    // vbar(1/2) = 2^(n-1) [1 + 2 sum_{1 <= s < n/2} (-1)^s cos^(n-1)(pi s / n)] (Table I).
    let sum = 1;
    for (let j = 1; j < n / 2; j += 1) sum += 2 * (-1) ** j * Math.cos((Math.PI * j) / n) ** (n - 1);
    near(curve.summary.peakSpeed, 2 ** (n - 1) * sum, 1e-9, `peak n = ${n}`);
  });
});

test("minimum time with a given max control, and bounded effort, show their switch times", async (t) => {
  const page = await freshPage(t);
  await page.selectOption("#model", "minimumTime");
  let s = await state(page);
  const fastest = rp.minimumTime({ start: 0, end: 0.3, order: 3, maxControl: 40 });
  assertCurveIs(s.curves[0], fastest, "minimum time");
  // T = (2^(2(n-1)) (n-1)! L / U)^(1/n).
  near(s.curves[0].summary.duration, (2 ** 4 * 2 * 0.3 / 40) ** (1 / 3), 1e-13, "minimum time T");
  const text = await page.textContent("#summary");
  assert.ok(text.includes(Number(fastest.switchTimes[1].toPrecision(6)).toString()), text);

  await page.selectOption("#model", "boundedEffort");
  s = await state(page);
  const bounded = rp.boundedEffort({ start: 0, end: 0.3, duration: 0.75, order: 3, maxControl: 40 });
  assertCurveIs(s.curves[0], bounded, "bounded effort");
  assert.deepEqual(s.curves[0].summary.arcKinds, Array.from(bounded.arcKinds));
});

test("boundary states: a weighted final acceleration, and the exported code carries it", async (t) => {
  const page = await freshPage(t);
  await page.selectOption("#final-acceleration-kind", "weighted");
  await page.fill("#final-acceleration-weight-number", "12");
  await page.selectOption("#initial-velocity-kind", "natural");
  const s = await state(page);
  const expected = rp.minimumEffort({ start: 0, end: 0.3, duration: 0.5, order: 3,
                                      initial: [rp.natural, 0], final: [0, rp.weighted(0, { normalizedWeight: 12 })] });
  assertCurveIs(s.curves[0], expected, "weighted");
  const python = await page.evaluate(() => window.explorer.code("python"));
  assert.match(python, /rp\.minimum_effort\(0, 0\.3, 0\.5, order=3, initial=\[rp\.natural, 0\], final=\[0, rp\.weighted\(0, normalized_weight=12\)\]\)/);
  const javascript = await page.evaluate(() => window.explorer.code("javascript"));
  assert.match(javascript, /minimumEffort\(\{ start: 0, end: 0\.3, duration: 0\.5, order: 3, initial: \[natural, 0\], final: \[0, weighted\(0, \{ normalizedWeight: 12 \}\)\] \}\)/);
  assert.equal(await page.inputValue("#code"), python, "the code box shows the Python code");
});

test("the exported JavaScript runs in Node and gives the plotted samples", async (t) => {
  const page = await freshPage(t);
  await page.selectOption("#preset", "viaPoint");
  const s = await state(page);
  const code = await page.evaluate(() => window.explorer.code("javascript"));
  const script = `${results}exported.mjs`;
  writeFileSync(script, `${code}\nconsole.log(JSON.stringify([Array.from(position), Array.from(jerk)]));\n`);
  // The script lies inside web/, so "reachplan" resolves from web/node_modules.
  const output = execFileSync(process.execPath, [script], { cwd: web, encoding: "utf8" });
  const [position, jerk] = JSON.parse(output.trim().split("\n").pop());
  assertClose(s.curves[0].values[0], position, "exported position");
  assertClose(s.curves[0].values[3], jerk, "exported jerk");
});

test("the exported Python code plans the same movement (if reachplan is importable)", async (t) => {
  const python = process.env.PYTHON ?? "python3";
  const probe = spawnSync(python, ["-c", "import reachplan"], { encoding: "utf8" });
  if (probe.status !== 0) {
    t.skip(`${python} cannot import reachplan`);
    return;
  }
  const page = await freshPage(t);
  await page.selectOption("#preset", "figure4");
  const s = await state(page);
  const code = await page.evaluate(() => window.explorer.code("python"));
  const run = spawnSync(python, ["-c", `${code}\nimport json; print(json.dumps([float(trajectory.peak_speed), float(trajectory.cost())]))`],
                        { encoding: "utf8" });
  assert.equal(run.status, 0, run.stderr);
  const [peak, cost] = JSON.parse(run.stdout.trim().split("\n").pop());
  near(peak, s.curves[3].summary.peakSpeed, 1e-14, "python peak speed");
  near(cost, s.curves[3].summary.cost, 1e-14, "python cost");
});

/** The C header: REACHPLAN_C_INCLUDE (a folder), else the repository's crates/reachplan-c/include. */
function cHeaderFolder() {
  const folder = process.env.REACHPLAN_C_INCLUDE ?? fileURLToPath(new URL("../../crates/reachplan-c/include", import.meta.url));
  return existsSync(`${folder}/reachplan.h`) ? folder : null;
}

/** The folder of libreachplan.so: REACHPLAN_C_LIB_DIR, else cargo's target/release. */
function cLibraryFolder() {
  const target = process.env.CARGO_TARGET_DIR ?? fileURLToPath(new URL("../../target", import.meta.url));
  const folder = process.env.REACHPLAN_C_LIB_DIR ?? `${target}/release`;
  return existsSync(`${folder}/libreachplan.so`) ? folder : null;
}

/** The C programs the page exports for every model, a weighted state and Figs. 4 and 5. */
async function exportedPrograms(page) {
  await page.selectOption("#final-acceleration-kind", "weighted");
  await page.fill("#final-acceleration-weight-number", "12");
  const programs = { weighted: await page.evaluate(() => window.explorer.code("c")) };
  for (const model of ["minimumJerk", "betaProfile", "minimumTime", "boundedEffort", "targetJump", "viaPoints"]) {
    programs[model] = await page.evaluate((name) => { window.explorer.setModel(name); return window.explorer.code("c"); }, model);
  }
  await page.selectOption("#preset", "figure4");
  programs.figure4 = await page.evaluate(() => window.explorer.code("c"));
  const figure4 = (await state(page)).curves[3];
  await page.selectOption("#preset", "figure5");
  programs.figure5 = await page.evaluate(() => window.explorer.code("c"));
  return { programs, figure4 };
}

test("the exported C code carries the parameters", async (t) => {
  const page = await freshPage(t);
  const { programs } = await exportedPrograms(page);
  assert.match(programs.weighted, /reachplan_minimum_effort\(1, start, end, 0\.5, &options, &trajectory\)/);
  assert.match(programs.weighted, /\{REACHPLAN_NORMALIZED_WEIGHTED, \(const double\[\]\)\{0\.0\}, 12\.0\}/);
  assert.match(programs.weighted, /options\.order = 3\.0;/);
  assert.match(programs.targetJump, /reachplan_target_jump\(2, start, first_target, second_target, 0\.5, 0\.1, &options, &trajectory\)/);
  assert.match(programs.viaPoints, /const double via\[2\] = \{0\.15, 0\.1\};/);
  assert.match(programs.minimumTime, /const double max_control\[1\] = \{40\.0\};/);
  assert.match(programs.figure5, /const double duration = 1\.0;\n    options\.duration = &duration;/);
  assert.match(programs.figure5, /options\.order = 3\.0;/);
});

test("the exported C programs compile against the C header (and run where libreachplan is built)", async (t) => {
  const include = cHeaderFolder();
  const compiler = process.env.CC ?? "cc";
  if (include === null || spawnSync(compiler, ["--version"]).status !== 0) {
    t.skip("no C header (crates/reachplan-c/include/reachplan.h or REACHPLAN_C_INCLUDE) or no C compiler");
    return;
  }
  const page = await freshPage(t);
  const { programs, figure4 } = await exportedPrograms(page);
  const library = cLibraryFolder();
  for (const [name, code] of Object.entries(programs)) {
    const source = `${results}exported-${name}.c`;
    writeFileSync(source, code);
    const flags = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", `-I${include}`, source];
    const build = library === null
      ? spawnSync(compiler, [...flags, "-fsyntax-only"], { encoding: "utf8" })
      : spawnSync(compiler, [...flags, `-L${library}`, `-Wl,-rpath,${library}`, "-lreachplan", "-lm",
                             "-o", `${results}exported-${name}`], { encoding: "utf8" });
    assert.equal(build.status, 0, `${name}: ${build.stderr}`);
  }
  if (library === null) {
    t.diagnostic("libreachplan.so not built (cargo build --release -p reachplan-c): compiled with -fsyntax-only, not run");
    return;
  }
  // Run the Fig. 4 program (w = 12): the C library gives the page's cost and middle velocity.
  const run = spawnSync(`${results}exported-figure4`, { encoding: "utf8" });
  assert.equal(run.status, 0, run.stderr);
  const [, cost, time, velocity] = /cost (\S+), velocity at t = (\S+): (\S+)/.exec(run.stdout).map(Number);
  near(cost, figure4.summary.cost, 1e-13, "C cost");
  assert.equal(time, figure4.times[SAMPLES / 2]);
  near(velocity, figure4.values[1][SAMPLES / 2], 1e-13, "C velocity");
});

test("CSV export downloads the plotted samples", async (t) => {
  const page = await freshPage(t);
  await page.selectOption("#model", "targetJump");
  const s = await state(page);
  const download = page.waitForEvent("download");
  await page.click("#download-csv");
  const file = await (await download).path();
  const lines = readFileSync(file, "utf8").trimEnd().split("\n");
  assert.equal(lines[0], "t,position_x,position_y,velocity_x,velocity_y,acceleration_x,acceleration_y,jerk_x,jerk_y");
  assert.equal(lines.length, SAMPLES + 1);
  const curve = s.curves[0];
  lines.slice(1).forEach((line, i) => {
    const row = line.split(",").map(Number);
    assert.equal(row[0], curve.times[i]);
    for (let nu = 0; nu < 4; nu += 1) {
      for (let axis = 0; axis < 2; axis += 1) assert.equal(row[1 + 2 * nu + axis], curve.values[nu][2 * i + axis]);
    }
  });
  assertCurveIs(curve, rp.targetJump({ start: [0, 0], firstTarget: [0.2, 0], secondTarget: [0.2, 0.15],
                                       duration: 0.5, jumpTime: 0.1, delay: 0.1, order: 3 }), "target jump");
});

test("dragging a via point re-plans through the new point", async (t) => {
  const page = await freshPage(t);
  await page.selectOption("#model", "viaPoints");
  const from = await page.evaluate(() => window.explorer.handlePosition("via0"));
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  await page.mouse.move(from.x + 30, from.y - 40, { steps: 5 });
  await page.mouse.up();
  const s = await state(page);
  const [x, y] = s.params.via[0];
  assert.ok(x > 0.15 && y > 0.1, `via point moved: ${x}, ${y}`);
  assert.equal(await page.inputValue("#via0-x"), String(x));
  const expected = rp.minimumEffort({ start: [0, 0], end: [0.3, 0], duration: 0.8, order: 3, via: [[x, y]] });
  assertCurveIs(s.curves[0], expected, "dragged via");
  assert.deepEqual(s.curves[0].summary.viaTimes, Array.from(expected.viaTimes));
  // Given passage times.
  await page.check("#viaTimesMode-given");
  await page.fill("#viaTime0-number", "0.3");
  const given = await state(page);
  assertCurveIs(given.curves[0], rp.minimumEffort({ start: [0, 0], end: [0.3, 0], duration: 0.8, order: 3,
                                                    via: [[x, y]], viaTimes: [0.3] }), "given time");
  await page.screenshot({ path: `${results}via-points.png` });
});

test("a second via point (button and double click), and a target jump with its own second duration", async (t) => {
  const page = await freshPage(t);
  await page.selectOption("#model", "viaPoints");
  await page.click("#add-via");
  let s = await state(page);
  assert.equal(s.params.via.length, 2);
  assertCurveIs(s.curves[0], rp.minimumEffort({ start: [0, 0], end: [0.3, 0], duration: 0.8, order: 3, via: s.params.via }), "two via points");
  assert.equal(s.curves[0].summary.viaTimes.length, 2);
  const box = await page.locator("#path").boundingBox();
  await page.mouse.dblclick(box.x + 20, box.y + box.height - 20);
  s = await state(page);
  assert.equal(s.params.via.length, 3);
  assert.equal(s.call.options.via.length, 3);
  await page.click("#via0-remove");
  s = await state(page);
  assert.equal(s.params.via.length, 2);

  await page.selectOption("#model", "targetJump");
  await page.check("#secondDuration-given");
  await page.fill("#secondDuration-number", "0.3");
  await page.fill("#jumpTime-number", "0.15");
  s = await state(page);
  const jump = rp.targetJump({ start: [0, 0], firstTarget: [0.2, 0], secondTarget: [0.2, 0.15], duration: 0.5,
                               jumpTime: 0.15, delay: 0.1, order: 3, secondDuration: 0.3 });
  assertCurveIs(s.curves[0], jump, "second duration");
  assert.equal(s.curves[0].summary.endTime, 0.55);
  assert.ok(Number.isNaN(s.curves[0].summary.cost), "a target jump has no cost");
});

test("errors of the core are shown with their argument highlighted, never thrown", async (t) => {
  const page = await freshPage(t);
  await page.fill("#duration-number", "-1");
  let s = await state(page);
  assert.notEqual(s.error, null);
  assert.equal(s.error.fromCore, true);
  let expected;
  try { rp.minimumEffort({ start: 0, end: 0.3, duration: -1, order: 3 }); } catch (error) { expected = error; }
  assert.equal(s.error.message, expected.message);
  assert.equal(s.error.argument, expected.argument);
  assert.equal(await page.locator("#error").isVisible(), true);
  assert.equal(await page.textContent("#error .message"), expected.message);
  assert.equal(await page.locator(".field.invalid #duration-number").count(), 1);

  await page.fill("#duration-number", "0.5");
  s = await state(page);
  assert.equal(s.error, null);
  assert.equal(await page.locator(".invalid").count(), 0);

  // A boundary state with a fractional order: refused by the core, the initial state marked.
  await page.fill("#order-number", "3.5");
  await page.fill("#initial-velocity-value-number", "0.1");
  s = await state(page);
  assert.equal(s.error.argument, "initial");
  assert.equal(await page.locator("fieldset.invalid[data-argument=initial]").count(), 1);
});

test("redraw timing: re-plan, sample and draw four plots of 1,000 samples (printed, not asserted)", async (t) => {
  const page = await freshPage(t);
  const cases = [["#model", "minimumEffort"], ["#model", "viaPoints"], ["#model", "boundedEffort"],
                 ["#preset", "figure1"]];
  console.log(`# load average ${loadavg().map((v) => v.toFixed(2)).join(" ")}, ${cpus().length} cores, ${await browser.context.browser()?.version() ?? "chromium"}`);
  for (const [menu, name] of cases) {
    await page.selectOption(menu, name);
    const timing = await page.evaluate(() => window.explorer.benchmark(120));
    assert.equal(timing.error, null);
    assert.equal(timing.samplesPerCurve, SAMPLES);
    const f = (v) => v.toFixed(2);
    console.log(`# explorer redraw (${name}, ${timing.curves} curve(s), ${timing.frames} frames): mean ${f(timing.meanMs)} ms `
      + `(plan+sample ${f(timing.computeMeanMs)} ms, draw ${f(timing.drawMeanMs)} ms), p50 ${f(timing.p50Ms)} ms, `
      + `p95 ${f(timing.p95Ms)} ms, max ${f(timing.maxMs)} ms, ${timing.framesPerSecond.toFixed(1)} frames/s`);
  }
});

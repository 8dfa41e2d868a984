// The explorer page: state, planning through the reachplan package, plots, summary, exports.
// `window.explorer` exposes the state and the plotted samples (for the browser tests).

import * as reachplan from "reachplan";
import { MODELS, POINT_LABELS, callOf, defaultParameters } from "./models.js";
import { DERIVATIVES, planCall, sampleTrajectory, summary } from "./plan.js";
import { PALETTE, LinePlot } from "./plot.js";
import { PathView } from "./path-view.js";
import { PRESETS } from "./presets.js";
import { buildPanel } from "./panel.js";
import { argumentKey, element } from "./controls.js";
import { javascriptCode, pythonCode, samplesCsv } from "./export.js";
import { cCode } from "./c-export.js";
import { benchmark } from "./benchmark.js";

const UNITS = ["m", "m/s", "m/s²", "m/s³"];
const byId = (id) => document.getElementById(id);

class Explorer {
  constructor() {
    this.model = "minimumEffort";
    this.params = defaultParameters();
    this.preset = null;
    this.language = "python";
    this.error = null;
    this.note = "";
    this.curves = [];          // [{ label, call, summary, samples, style, main }]
    this.spare = [];           // sample buffers free for the next recompute
    this.plots = DERIVATIVES.map((name, nu) => new LinePlot(byId(`plot-${name}`),
      { title: name, yLabel: UNITS[nu] }));
    this.pathView = new PathView(byId("path"), {
      onMove: (id, x, y) => this.dragPoint(id, x, y),
      onAdd: (x, y) => { if (this.model === "viaPoints") this.addVia([x, y]); },
    });
    this.buildMenus();
    this.buildPanel();
    this.update();
  }

  buildMenus() {
    const model = byId("model");
    for (const [name, description] of Object.entries(MODELS)) {
      model.append(element("option", { value: name, text: description.label }));
    }
    model.value = this.model;
    model.addEventListener("change", () => this.setModel(model.value));
    const preset = byId("preset");
    for (const [name, description] of Object.entries(PRESETS)) {
      preset.append(element("option", { value: name, text: description.label }));
    }
    preset.addEventListener("change", () => (preset.value ? this.applyPreset(preset.value) : this.leavePreset()));
    byId("download-csv").addEventListener("click", () => this.downloadCsv());
    for (const tab of document.querySelectorAll(".code-tab")) {
      tab.addEventListener("click", () => { this.language = tab.dataset.language; this.showCode(); });
    }
    byId("copy-code").addEventListener("click", () => this.copyCode());
    window.addEventListener("resize", () => this.draw());
  }

  buildPanel() {
    buildPanel(this, byId("controls"));
  }

  /** The point `key` (start, end, firstTarget, secondTarget, via0, via1, ...) of `params`. */
  pointOf(params, key) {
    const via = /^via(\d+)$/.exec(key);
    return via ? params.via[Number(via[1])] : params[key];
  }

  /** Apply `mutate(params)` to the current model's parameters and re-plan. */
  edit(mutate, { structural = false } = {}) {
    mutate(this.params[this.model]);
    this.leavePreset({ silent: true });
    if (structural) this.buildPanel();
    this.update();
  }

  setModel(model) {
    this.model = model;
    byId("model").value = model;
    this.leavePreset({ silent: true });
    this.buildPanel();
    this.update();
  }

  applyPreset(name) {
    const preset = PRESETS[name];
    this.model = preset.model;
    this.params[preset.model] = structuredClone(preset.family[preset.main].params);
    this.preset = name;
    byId("model").value = this.model;
    byId("preset").value = name;
    this.buildPanel();
    this.update();
  }

  leavePreset({ silent = false } = {}) {
    this.preset = null;
    byId("preset").value = "";
    if (!silent) this.update();
  }

  dragPoint(id, x, y) {
    if (id === null) { this.draw(); return; }
    const params = this.params[this.model];
    const point = this.pointOf(params, id);
    point[0] = x;
    point[1] = y;
    byId(`${id}-x`).value = String(x);
    byId(`${id}-y`).value = String(y);
    this.leavePreset({ silent: true });
    this.update();
  }

  addVia(point = null) {
    this.edit((p) => {
      const last = p.via.length ? p.via[p.via.length - 1] : p.start;
      p.via.push(point ?? [(last[0] + p.end[0]) / 2, (last[1] + p.end[1]) / 2 + 0.05]);
      const previous = p.viaTimes.length ? p.viaTimes[p.viaTimes.length - 1] : 0;
      p.viaTimes.length = p.via.length - 1;
      p.viaTimes.push((previous + p.duration) / 2);
    }, { structural: true });
  }

  removeVia(index) {
    this.edit((p) => { p.via.splice(index, 1); p.viaTimes.splice(index, 1); }, { structural: true });
  }

  /** The parameter sets drawn: the preset's family, or the current parameters alone. */
  members() {
    if (this.preset !== null) {
      const preset = PRESETS[this.preset];
      return preset.family.map((member, k) => ({
        label: member.label, params: k === preset.main ? this.params[this.model] : member.params,
        style: { width: member.width ?? 1.6, dash: member.dash ?? [] }, main: k === preset.main,
      }));
    }
    return [{ label: "", params: this.params[this.model], style: { width: 2, dash: [] }, main: true }];
  }

  /**
   * Plan and sample every drawn curve; on an error keep the message and the last curves.
   * Samples go into the buffers of the curves before the last ones (`spare`), never into
   * the ones shown.
   */
  recompute() {
    const previous = this.curves;
    const spare = this.spare;
    const curves = [];
    this.error = null;
    try {
      for (const [k, member] of this.members().entries()) {
        const call = callOf(this.model, member.params);
        const trajectory = planCall(reachplan, call);
        try {
          curves.push({ label: member.label, call, main: member.main, style: member.style,
                        summary: summary(trajectory),
                        samples: sampleTrajectory(trajectory, spare[k] ?? null) });
        } finally {
          trajectory.free();
        }
      }
    } catch (error) {
      this.error = describeError(error);
      return false;
    }
    this.spare = previous.map((curve) => curve.samples);
    this.curves = curves;
    this.note = this.model === "boundedEffort" ? this.minimumTimeNote() : "";
    return true;
  }

  /** Bounded effort needs T >= T_min: the minimum time of the same order and bound. */
  minimumTimeNote() {
    const { start, end, order, maxControl } = this.params.boundedEffort;
    try {
      const fastest = reachplan.minimumTime({ start, end, order, maxControl });
      const text = `T_min = ${Number(fastest.duration.toPrecision(6))} s (minimum time with this order and U)`;
      fastest.free();
      return text;
    } catch {
      return "";
    }
  }

  update() {
    const ok = this.recompute();
    this.showError();
    byId("plots").classList.toggle("stale", !ok);
    byId("summary").classList.toggle("stale", !ok);
    if (ok) {
      this.draw();
      this.showSummary();
    }
    this.showCode();
  }

  mainCurve() {
    return this.curves.find((curve) => curve.main) ?? null;
  }

  draw() {
    const dims = MODELS[this.model].dims;
    const family = this.curves.length > 1;
    const markPeaks = this.preset !== null && PRESETS[this.preset].markPeaks;
    const main = this.mainCurve();
    const vlines = main ? [...(main.summary.switchTimes ?? []), ...(main.summary.viaTimes ?? [])] : [];
    if (this.model === "targetJump") {
      const { jumpTime, delay } = this.params.targetJump;
      vlines.push(jumpTime, jumpTime + delay);
    }
    this.plots.forEach((plot, nu) => {
      const series = [];
      this.curves.forEach((curve, k) => {
        for (let axis = 0; axis < dims; axis += 1) {
          series.push({
            x: curve.samples.times, y: curve.samples.values[nu], stride: dims, offset: axis,
            color: PALETTE[(family ? k : axis) % PALETTE.length],
            width: curve.style.width, dash: curve.style.dash,
            label: family ? curve.label : (dims > 1 ? "xy"[axis] : ""),
          });
        }
      });
      const points = nu === 1 && markPeaks
        ? this.curves.map((curve, k) => ({ x: curve.summary.peakSpeedTime, y: curve.summary.peakSpeed,
                                           color: PALETTE[k % PALETTE.length] }))
        : [];
      // A family's legend is the summary table (colour swatches); x and y are labelled here.
      plot.draw({ series, vlines: family ? [] : vlines, points, legend: !family && dims > 1 });
    });
    this.drawPath();
  }

  drawPath() {
    const model = MODELS[this.model];
    const canvas = byId("path");
    canvas.hidden = model.dims !== 2;
    if (model.dims !== 2) return;
    const params = this.params[this.model];
    const handles = model.points.map((key, k) => ({
      id: key, x: params[key][0], y: params[key][1], label: POINT_LABELS[key],
      color: ["#2ca02c", "#d62728", "#ff7f0e"][k],
    }));
    if (model.via) {
      params.via.forEach((point, index) => handles.push({
        id: `via${index}`, x: point[0], y: point[1], label: `via ${index + 1}`, color: "#1f77b4" }));
    }
    const main = this.mainCurve();
    const paths = main && this.error === null
      ? [{ xy: main.samples.values[0], color: "#333", width: 2 }] : [];
    this.pathView.draw({ paths, handles });
  }

  showSummary() {
    const format = (v) => {
      if (v === null || v === undefined) return "–";
      if (!Number.isFinite(v)) return String(v);
      const size = Math.abs(v);
      return size !== 0 && (size >= 1e6 || size < 1e-4) ? v.toExponential(5) : String(Number(v.toPrecision(6)));
    };
    const family = this.curves.length > 1;
    const list = (values) => (values && values.length ? values.map(format).join(", ") : "–");
    const rows = this.curves.map((curve, k) => {
      const s = curve.summary;
      const swatch = element("td", {}, family ? element("span", {
        class: "swatch", style: `border-top: ${Math.max(2, curve.style.width)}px ${curve.style.dash.length ? "dashed" : "solid"} ${PALETTE[k % PALETTE.length]}` }) : null);
      const cells = [curve.label || s.model, format(s.duration), format(s.cost),
                     `${format(s.peakSpeed)} at ${format(s.peakSpeedTime)} s`,
                     list(s.switchTimes), list(s.viaTimes), list(s.arcKinds)];
      return element("tr", { class: curve.main ? "main" : "" }, swatch,
        ...cells.map((text) => element("td", { text })));
    });
    const head = ["", "", "duration (s)", "cost", "peak speed (m/s)", "switch times (s)", "via times (s)", "arcs"]
      .map((text) => element("th", { text }));
    byId("summary").replaceChildren(element("table", {}, element("tr", {}, ...head), ...rows),
                                    ...(this.note ? [element("div", { class: "note", text: this.note })] : []));
  }

  showError() {
    const box = byId("error");
    for (const node of document.querySelectorAll(".invalid")) node.classList.remove("invalid");
    if (this.error === null) { box.hidden = true; box.replaceChildren(); return; }
    const { name, argument, message } = this.error;
    box.hidden = false;
    box.replaceChildren(element("strong", { text: `${name}: ` }),
      ...(argument ? [element("span", { class: "argument", text: argument }), " "] : []),
      element("span", { class: "message", text: message }));
    const key = argumentKey(argument);
    if (key) {
      for (const node of document.querySelectorAll(`[data-argument="${key}"]`)) node.classList.add("invalid");
    }
  }

  code(language = this.language) {
    const call = callOf(this.model, this.params[this.model]);
    if (language === "python") return pythonCode(call);
    if (language === "javascript") return javascriptCode(call);
    if (language === "c") return cCode(call);
    throw new Error(`no code export for ${language}`);
  }

  showCode() {
    for (const tab of document.querySelectorAll(".code-tab")) {
      tab.setAttribute("aria-pressed", String(tab.dataset.language === this.language));
    }
    byId("code").value = this.code();
  }

  async copyCode() {
    const area = byId("code");
    area.select();
    try {
      await navigator.clipboard.writeText(area.value);
    } catch {
      // No clipboard permission (file://, an old browser): the text stays selected to copy by hand.
    }
  }

  csv() {
    const main = this.mainCurve();
    return main && this.error === null ? samplesCsv(main.samples) : "";
  }

  downloadCsv() {
    const text = this.csv();
    if (!text) return;
    const url = URL.createObjectURL(new Blob([text], { type: "text/csv" }));
    const link = element("a", { href: url, download: `reachplan-${this.model}.csv` });
    document.body.append(link);
    link.click();
    link.remove();
    setTimeout(() => URL.revokeObjectURL(url), 0);
  }

  /** A JSON-friendly copy of the state and of every plotted sample. */
  state() {
    return {
      model: this.model,
      preset: this.preset,
      params: structuredClone(this.params[this.model]),
      call: callOf(this.model, this.params[this.model]),
      error: this.error,
      curves: this.curves.map((curve) => ({
        label: curve.label, main: curve.main, call: curve.call, summary: curve.summary,
        dims: curve.samples.dims, times: Array.from(curve.samples.times),
        values: curve.samples.values.map((column) => Array.from(column)),
      })),
    };
  }
}

/** The error as shown: the class name, the argument and the core's message. */
function describeError(error) {
  const known = error instanceof reachplan.ReachplanError || error instanceof reachplan.ReachplanTypeError;
  return {
    name: error?.name ?? "Error",
    kind: known ? error.kind ?? null : null,
    argument: error?.argument ?? null,
    message: String(error?.message ?? error),
    fromCore: known,
  };
}

function showUnexpected(error) {
  const box = byId("error");
  box.hidden = false;
  box.textContent = `Unexpected error: ${error?.message ?? error}`;
}

window.addEventListener("error", (event) => showUnexpected(event.error ?? event.message));
window.addEventListener("unhandledrejection", (event) => showUnexpected(event.reason));

const explorer = new Explorer();
window.explorer = {
  state: () => explorer.state(),
  applyPreset: (name) => explorer.applyPreset(name),
  setModel: (name) => explorer.setModel(name),
  csv: () => explorer.csv(),
  code: (language) => explorer.code(language),
  benchmark: (frames) => benchmark(explorer, frames),
  presets: () => Object.keys(PRESETS),
  /** Viewport position (CSS pixels) of a path handle, for dragging it in tests. */
  handlePosition: (id) => {
    const handle = explorer.pathView.handles.find((h) => h.id === id);
    if (!handle) return null;
    const rect = byId("path").getBoundingClientRect();
    const [x, y] = explorer.pathView.toScreen(handle.x, handle.y);
    return { x: rect.left + x, y: rect.top + y };
  },
};
document.body.dataset.ready = "true";

// Small canvas line plots: axes with "nice" ticks, several series, vertical marker lines and
// point markers. Non-finite samples (the singular ends of fractional orders) break the line.

/** Colours of series, in order. */
export const PALETTE = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b",
                        "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"];

/** About `count` round tick values covering [low, high]. */
export function niceTicks(low, high, count = 5) {
  if (!(high > low)) return [low];
  const raw = (high - low) / count;
  const magnitude = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 2.5, 5, 10].map((f) => f * magnitude).find((s) => s >= raw) ?? 10 * magnitude;
  const ticks = [];
  for (let v = Math.ceil(low / step) * step; v <= high + step * 1e-9; v += step) {
    ticks.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  }
  return ticks;
}

/** A short label of a tick value. */
export function formatTick(value) {
  if (value === 0) return "0";
  const size = Math.abs(value);
  if (size >= 1e4 || size < 1e-3) return value.toExponential(1);
  return String(Number(value.toPrecision(4)));
}

/** A straight segment. */
export function segment(g, x0, y0, x1, y1) {
  g.beginPath(); g.moveTo(x0, y0); g.lineTo(x1, y1); g.stroke();
}

/**
 * Stroke the polyline through the screen points (`screenX(i)`, `screenY(i)`), i < count, in
 * `style` ({ color, width, dash }); a non-finite coordinate breaks the line.
 */
export function strokePolyline(g, count, screenX, screenY, style) {
  g.strokeStyle = style.color;
  g.lineWidth = style.width ?? 1.6;
  g.setLineDash(style.dash ?? []);
  g.beginPath();
  let open = false;
  for (let i = 0; i < count; i += 1) {
    const X = screenX(i);
    const Y = screenY(i);
    if (!Number.isFinite(X) || !Number.isFinite(Y)) { open = false; continue; }
    if (open) g.lineTo(X, Y); else { g.moveTo(X, Y); open = true; }
  }
  g.stroke();
  g.setLineDash([]);
}

/** The finite range [low, high] of the `stride`-spaced values of a series (null if none). */
function seriesRange(series, range) {
  const { y, stride = 1, offset = 0 } = series;
  for (let i = offset; i < y.length; i += stride) {
    const v = y[i];
    if (Number.isFinite(v)) {
      if (v < range[0]) range[0] = v;
      if (v > range[1]) range[1] = v;
    }
  }
}

/**
 * A plot on one canvas. `draw({ series, vlines, points, xLabel, legend })` (legend: whether to label the
 * series above the plot) with series
 * `{ x, y, stride, offset, color, width, dash, label }` (y read at offset + i * stride).
 */
export class LinePlot {
  constructor(canvas, { title = "", yLabel = "" } = {}) {
    this.canvas = canvas;
    this.title = title;
    this.yLabel = yLabel;
    this.context = canvas.getContext("2d");
  }

  /** Match the canvas's backing store to its displayed size and the pixel ratio. */
  resize() {
    const ratio = window.devicePixelRatio || 1;
    const width = Math.max(1, Math.round(this.canvas.clientWidth * ratio));
    const height = Math.max(1, Math.round(this.canvas.clientHeight * ratio));
    if (this.canvas.width !== width || this.canvas.height !== height) {
      this.canvas.width = width;
      this.canvas.height = height;
    }
    return ratio;
  }

  draw({ series = [], vlines = [], points = [], xLabel = "time (s)", legend = false } = {}) {
    const ratio = this.resize();
    const g = this.context;
    const width = this.canvas.width / ratio;
    const height = this.canvas.height / ratio;
    g.setTransform(ratio, 0, 0, ratio, 0, 0);
    g.clearRect(0, 0, width, height);
    const box = { left: 58, right: width - 10, top: 22, bottom: height - 34 };

    const xRange = [Infinity, -Infinity];
    const yRange = [Infinity, -Infinity];
    for (const s of series) {
      const count = s.x.length;
      if (count > 0) {
        xRange[0] = Math.min(xRange[0], s.x[0]);
        xRange[1] = Math.max(xRange[1], s.x[count - 1]);
      }
      seriesRange(s, yRange);
    }
    for (const p of points) seriesRange({ y: [p.y] }, yRange);
    if (!(xRange[1] > xRange[0])) { xRange[0] = 0; xRange[1] = 1; }
    if (!(yRange[1] >= yRange[0])) { yRange[0] = -1; yRange[1] = 1; }
    const spread = yRange[1] - yRange[0];
    const pad = spread > 0 ? 0.06 * spread : Math.max(1e-12, Math.abs(yRange[0]) * 0.1 || 1);
    const yLow = yRange[0] - pad;
    const yHigh = yRange[1] + pad;
    const sx = (box.right - box.left) / (xRange[1] - xRange[0]);
    const sy = (box.bottom - box.top) / (yHigh - yLow);
    const px = (x) => box.left + (x - xRange[0]) * sx;
    const py = (y) => box.bottom - (y - yLow) * sy;

    // Axes, grid, ticks.
    g.font = "11px system-ui, sans-serif";
    g.lineWidth = 1;
    g.strokeStyle = "#e3e3e3";
    g.fillStyle = "#444";
    g.textAlign = "center";
    g.textBaseline = "top";
    for (const t of niceTicks(xRange[0], xRange[1], 6)) {
      const x = px(t);
      segment(g, x, box.top, x, box.bottom);
      g.fillText(formatTick(t), x, box.bottom + 4);
    }
    g.textAlign = "right";
    g.textBaseline = "middle";
    for (const t of niceTicks(yLow, yHigh, 5)) {
      const y = py(t);
      segment(g, box.left, y, box.right, y);
      g.fillText(formatTick(t), box.left - 4, y);
    }
    g.strokeStyle = "#888";
    g.strokeRect(box.left, box.top, box.right - box.left, box.bottom - box.top);
    if (yLow < 0 && yHigh > 0) {
      segment(g, box.left, py(0), box.right, py(0));
    }
    g.textAlign = "left";
    g.textBaseline = "alphabetic";
    g.font = "bold 12px system-ui, sans-serif";
    g.fillText(this.title, box.left, 15);
    g.font = "11px system-ui, sans-serif";
    g.fillStyle = "#666";
    g.textAlign = "right";
    g.fillText(this.yLabel, box.right, 15);
    g.textAlign = "center";
    g.fillText(xLabel, (box.left + box.right) / 2, height - 6);

    g.save();
    g.beginPath();
    g.rect(box.left, box.top, box.right - box.left, box.bottom - box.top);
    g.clip();
    g.strokeStyle = "#999";
    g.setLineDash([4, 3]);
    for (const t of vlines) {
      if (!Number.isFinite(t)) continue;
      segment(g, px(t), box.top, px(t), box.bottom);
    }
    g.setLineDash([]);
    for (const s of series) {
      const { x, y, stride = 1, offset = 0 } = s;
      strokePolyline(g, x.length, (i) => px(x[i]), (i) => py(y[offset + i * stride]), s);
    }
    for (const p of points) {
      g.fillStyle = p.color;
      g.beginPath(); g.arc(px(p.x), py(p.y), 3.5, 0, 2 * Math.PI); g.fill();
    }
    g.restore();

    if (legend) {
      // One row in the strip above the plot, after the title: no curve is hidden.
      g.font = "11px system-ui, sans-serif";
      g.textAlign = "left";
      g.textBaseline = "middle";
      let x = box.left + g.measureText(this.title).width + 40;
      for (const s of series.filter((item) => item.label)) {
        g.strokeStyle = s.color;
        g.lineWidth = s.width ?? 1.6;
        g.setLineDash(s.dash ?? []);
        segment(g, x, 11, x + 16, 11);
        g.setLineDash([]);
        g.fillStyle = "#333";
        g.fillText(s.label, x + 20, 11);
        x += 28 + g.measureText(s.label).width;
      }
    }
  }
}

// The 2-D path on a canvas with draggable handles (start, end, targets, via points), equal
// scales on both axes. The view's bounds are frozen while a handle is dragged.

import { formatTick, niceTicks, segment, strokePolyline } from "./plot.js";

const HANDLE_RADIUS = 7;
const GRAB_DISTANCE = 12;

export class PathView {
  /**
   * `onMove(handleId, x, y)` is called while a handle is dragged; `onAdd(x, y)` on a double
   * click on empty canvas (may be null).
   */
  constructor(canvas, { onMove, onAdd = null }) {
    this.canvas = canvas;
    this.context = canvas.getContext("2d");
    this.onMove = onMove;
    this.onAdd = onAdd;
    this.handles = [];
    this.paths = [];
    this.dragging = null;
    this.frozenView = null;
    this.view = null;
    canvas.addEventListener("pointerdown", (event) => this.pointerDown(event));
    canvas.addEventListener("pointermove", (event) => this.pointerMove(event));
    canvas.addEventListener("pointerup", (event) => this.pointerUp(event));
    canvas.addEventListener("pointercancel", (event) => this.pointerUp(event));
    canvas.addEventListener("dblclick", (event) => this.doubleClick(event));
  }

  /** Screen position (CSS pixels) of world point (x, y) in the current view. */
  toScreen(x, y) {
    const v = this.view;
    return [v.originX + (x - v.x0) * v.scale, v.originY - (y - v.y0) * v.scale];
  }

  toWorld(sx, sy) {
    const v = this.view;
    return [v.x0 + (sx - v.originX) / v.scale, v.y0 - (sy - v.originY) / v.scale];
  }

  eventPoint(event) {
    const rect = this.canvas.getBoundingClientRect();
    return [event.clientX - rect.left, event.clientY - rect.top];
  }

  nearestHandle(sx, sy) {
    let best = null;
    let bestDistance = GRAB_DISTANCE;
    for (const handle of this.handles) {
      const [hx, hy] = this.toScreen(handle.x, handle.y);
      const distance = Math.hypot(hx - sx, hy - sy);
      if (distance <= bestDistance) { best = handle; bestDistance = distance; }
    }
    return best;
  }

  pointerDown(event) {
    if (this.view === null) return;
    const [sx, sy] = this.eventPoint(event);
    const handle = this.nearestHandle(sx, sy);
    if (handle === null) return;
    this.dragging = handle.id;
    this.frozenView = { ...this.view };
    this.canvas.setPointerCapture(event.pointerId);
    event.preventDefault();
  }

  pointerMove(event) {
    if (this.dragging === null) {
      if (this.view !== null) {
        const [sx, sy] = this.eventPoint(event);
        this.canvas.style.cursor = this.nearestHandle(sx, sy) ? "grab" : "crosshair";
      }
      return;
    }
    const [sx, sy] = this.eventPoint(event);
    const [x, y] = this.toWorld(sx, sy);
    this.onMove(this.dragging, roundTo(x), roundTo(y));
  }

  pointerUp() {
    if (this.dragging === null) return;
    this.dragging = null;
    this.frozenView = null;
    this.onMove(null);
  }

  doubleClick(event) {
    if (this.onAdd === null || this.view === null) return;
    const [sx, sy] = this.eventPoint(event);
    if (this.nearestHandle(sx, sy) !== null) return;
    const [x, y] = this.toWorld(sx, sy);
    this.onAdd(roundTo(x), roundTo(y));
  }

  /** Fit the view to the handles and paths (unless a drag froze it). */
  fitView(width, height) {
    if (this.frozenView !== null) { this.view = this.frozenView; return; }
    let x0 = Infinity; let x1 = -Infinity; let y0 = Infinity; let y1 = -Infinity;
    const include = (x, y) => {
      if (!Number.isFinite(x) || !Number.isFinite(y)) return;
      x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
    };
    for (const h of this.handles) include(h.x, h.y);
    for (const p of this.paths) {
      for (let i = 0; i + 1 < p.xy.length; i += 2) include(p.xy[i], p.xy[i + 1]);
    }
    if (!(x1 >= x0)) { x0 = -0.1; x1 = 0.4; y0 = -0.2; y1 = 0.2; }
    const span = Math.max(x1 - x0, y1 - y0, 0.05);
    const margin = 0.25 * span;
    const cx = (x0 + x1) / 2;
    const cy = (y0 + y1) / 2;
    const scale = Math.min((width - 40) / (span + 2 * margin), (height - 40) / (span + 2 * margin));
    this.view = { x0: cx, y0: cy, scale, originX: width / 2, originY: height / 2 };
  }

  /**
   * Draw `paths` ({ xy: Float64Array of (x, y) pairs, color, width, dash, label }) and
   * `handles` ({ id, x, y, color, label }).
   */
  draw({ paths, handles }) {
    this.paths = paths;
    this.handles = handles;
    const ratio = window.devicePixelRatio || 1;
    const width = this.canvas.clientWidth;
    const height = this.canvas.clientHeight;
    if (this.canvas.width !== Math.round(width * ratio)) this.canvas.width = Math.round(width * ratio);
    if (this.canvas.height !== Math.round(height * ratio)) this.canvas.height = Math.round(height * ratio);
    const g = this.context;
    g.setTransform(ratio, 0, 0, ratio, 0, 0);
    g.clearRect(0, 0, width, height);
    this.fitView(width, height);

    // Grid with round ticks in metres.
    const [wx0, wy1] = this.toWorld(0, 0);
    const [wx1, wy0] = this.toWorld(width, height);
    g.font = "11px system-ui, sans-serif";
    g.lineWidth = 1;
    g.strokeStyle = "#ececec";
    g.fillStyle = "#777";
    g.textAlign = "left";
    g.textBaseline = "top";
    for (const t of niceTicks(wx0, wx1, 8)) {
      const [x] = this.toScreen(t, 0);
      segment(g, x, 0, x, height);
      g.fillText(formatTick(t), x + 2, height - 14);
    }
    for (const t of niceTicks(wy0, wy1, 6)) {
      const [, y] = this.toScreen(0, t);
      segment(g, 0, y, width, y);
      if (y > 24) g.fillText(formatTick(t), 2, y + 2);
    }
    g.fillStyle = "#333";
    g.font = "bold 12px system-ui, sans-serif";
    g.fillText("path (m) — drag the handles", 8, 6);

    for (const p of paths) {
      const v = this.view;
      strokePolyline(g, p.xy.length / 2, (i) => v.originX + (p.xy[2 * i] - v.x0) * v.scale,
                     (i) => v.originY - (p.xy[2 * i + 1] - v.y0) * v.scale, p);
    }
    g.font = "11px system-ui, sans-serif";
    for (const h of handles) {
      const [X, Y] = this.toScreen(h.x, h.y);
      g.fillStyle = h.color;
      g.strokeStyle = "#fff";
      g.lineWidth = 2;
      g.beginPath(); g.arc(X, Y, HANDLE_RADIUS, 0, 2 * Math.PI); g.fill(); g.stroke();
      g.fillStyle = "#222";
      g.textAlign = "left";
      g.textBaseline = "bottom";
      g.fillText(h.label, X + 9, Y - 4);
    }
  }
}

/** Dragged coordinates rounded to 0.1 mm, so fields and exported code stay readable. */
function roundTo(value) {
  return Math.round(value * 1e4) / 1e4;
}

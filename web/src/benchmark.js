// Redraw timing, run by the browser test: for `frames` animation frames, change the duration
// a little, re-plan and re-sample (1,000 samples of position, velocity, acceleration and jerk)
// and redraw the four plots (and the path of 2-D models). Reports the work per frame and the
// frame rate the page kept.

function percentile(sorted, q) {
  const index = Math.min(sorted.length - 1, Math.max(0, Math.ceil(q * sorted.length) - 1));
  return sorted[index];
}

const mean = (values) => values.reduce((sum, v) => sum + v, 0) / values.length;

/** Run the redraw loop on `explorer`; resolves to the timing summary (milliseconds). */
export function benchmark(explorer, frames = 120) {
  const params = explorer.params[explorer.model];
  const base = params.duration;
  const compute = [];
  const drawing = [];
  const stamps = [];
  return new Promise((resolve, reject) => {
    const step = (stamp) => {
      try {
        stamps.push(stamp);
        const k = stamps.length;
        if (base !== undefined) params.duration = base * (1 + 0.05 * Math.sin(k / 10));
        const begin = performance.now();
        explorer.recompute();
        const middle = performance.now();
        explorer.draw();
        const end = performance.now();
        compute.push(middle - begin);
        drawing.push(end - middle);
        if (k < frames) {
          requestAnimationFrame(step);
          return;
        }
        if (base !== undefined) params.duration = base;
        explorer.update();
        const total = compute.map((c, i) => c + drawing[i]);
        const sorted = [...total].sort((x, y) => x - y);
        const elapsed = stamps[stamps.length - 1] - stamps[0];
        resolve({
          frames, model: explorer.model, curves: explorer.curves.length,
          samplesPerCurve: explorer.curves[0]?.samples.times.length ?? 0,
          meanMs: mean(total), p50Ms: percentile(sorted, 0.5), p95Ms: percentile(sorted, 0.95),
          maxMs: sorted[sorted.length - 1], computeMeanMs: mean(compute), drawMeanMs: mean(drawing),
          framesPerSecond: ((stamps.length - 1) * 1000) / elapsed,
          error: explorer.error,
        });
      } catch (error) {
        reject(error);
      }
    };
    requestAnimationFrame(step);
  });
}

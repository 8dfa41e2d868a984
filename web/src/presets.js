// Presets: the paper's Figures 1-5 (with the parameters of python/reachplan/figures/) and the
// via-point and target-jump examples. A figure is a family of parameter sets of one model,
// drawn together; the controls show the member `main`. Editing a control leaves the figure.

import { MODELS, fixedEntry } from "./models.js";

function unitMovement(model, extra) {
  return { ...MODELS[model].defaults(), start: 0, end: 1, duration: 1, ...extra };
}

function weightedAcceleration(wbar) {
  return [fixedEntry(0), { kind: "weighted", value: 0, weight: wbar }];
}

const range = (low, high) => Array.from({ length: high - low + 1 }, (_, k) => low + k);

/** Normalised acceleration weights of Fig. 4 (eq. 30). */
export const FIGURE4_WEIGHTS = [0, 1, 6, 12, 60, 1000, Infinity];

/** The presets by id, in menu order. */
export const PRESETS = {
  figure1: {
    label: "Fig. 1: minimum effort, n = 1..10",
    model: "minimumEffort",
    main: 2,
    family: range(1, 10).map((n) => ({ label: `n = ${n}`, params: unitMovement("minimumEffort", { order: n }) })),
  },
  figure2: {
    label: "Fig. 2: integer and fractional orders 3..4",
    model: "minimumEffort",
    main: 2,
    family: [3, 3.25, 3.5, 3.75, 4].map((n) => ({
      label: `n = ${n}`, width: Number.isInteger(n) ? 3 : 1.2,
      params: unitMovement("minimumEffort", { order: n }),
    })),
  },
  figure3: {
    label: "Fig. 3: symmetric and asymmetric Beta profiles",
    model: "betaProfile",
    main: 1,
    markPeaks: true,
    family: [[3, 3], [2, 4], [3, 5], [4, 2], [5, 3]].map(([a, b]) => ({
      label: `a = ${a}, b = ${b}`, width: a === b ? 2.6 : 1.5, dash: a > b ? [6, 3] : [],
      params: unitMovement("betaProfile", { a, b }),
    })),
  },
  figure4: {
    label: "Fig. 4: weighted accelerations (eq. 30)",
    model: "minimumEffort",
    main: 3,
    family: FIGURE4_WEIGHTS.map((wbar) => ({
      label: Number.isFinite(wbar) ? `w̄ = ${wbar}` : "w̄ = ∞",
      params: unitMovement("minimumEffort", { order: 3, initial: weightedAcceleration(wbar),
                                              final: weightedAcceleration(wbar) }),
    })),
  },
  figure5: {
    label: "Fig. 5: minimum time, n = 1..10",
    model: "minimumTime",
    main: 2,
    family: range(1, 10).map((n) => ({
      label: `n = ${n}`,
      params: unitMovement("minimumTime", { order: n, timeMode: "duration", duration: 1 }),
    })),
  },
  viaPoint: {
    label: "Via point (Flash and Hogan): 2-D minimum jerk",
    model: "viaPoints",
    main: 0,
    family: [{ label: "via (0.15, 0.1) m", params: MODELS.viaPoints.defaults() }],
  },
  targetJump: {
    label: "Target jump (Flash and Henis): double step",
    model: "targetJump",
    main: 0,
    family: [{ label: "double step", params: MODELS.targetJump.defaults() }],
  },
};

// reachplan: human-like reaching movements (the models of "Simple Models in Trajectory
// Planning of Human-Like Reaching Movements") in JavaScript, computed by the Rust core compiled
// to WebAssembly. The module loads the wasm itself (top-level await): no init call.

import "./src/load.js";

export { minimumEffort, minimumJerk, betaProfile, minimumTime, boundedEffort, targetJump, superpose } from "./src/models.js";
export { natural, weighted } from "./src/convert.js";
export { Trajectory } from "./src/trajectory.js";
export {
  ReachplanError,
  InvalidArgumentError,
  IllPosedError,
  IllConditionedError,
  InfeasibleError,
  TooLargeError,
  ReachplanTypeError,
} from "./src/errors.js";

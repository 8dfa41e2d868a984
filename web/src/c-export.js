// C code of a call, for the C library's header (crates/reachplan-c/include/reachplan.h).
// Not available yet: the page offers Python and JavaScript code only.

/** Whether the C export is offered. */
export const C_API_AVAILABLE = false;

/** C code planning `call` (only when C_API_AVAILABLE). */
export function cCode() {
  return "";
}

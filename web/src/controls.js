// DOM builders of the control panel: a slider with a number field, a select, radio buttons.
// Every row carries `data-argument`, the option name it sets, so an error of the core naming
// that argument highlights it.

/** An element with attributes and children. */
export function element(tag, attributes = {}, ...children) {
  const node = document.createElement(tag);
  for (const [name, value] of Object.entries(attributes)) {
    if (value === undefined || value === null || value === false) continue;
    if (name === "class") node.className = value;
    else if (name === "text") node.textContent = value;
    else if (name.startsWith("on")) node.addEventListener(name.slice(2), value);
    else node.setAttribute(name, value === true ? "" : String(value));
  }
  for (const child of children) if (child !== null && child !== undefined) node.append(child);
  return node;
}

/** Lower-case letters only: `max_control`, `maxControl` and `initial[1]` -> `maxcontrol`, `initial`. */
export function argumentKey(name) {
  const head = /^[A-Za-z_]+/.exec(String(name ?? ""));
  return head === null ? "" : head[0].replace(/_/g, "").toLowerCase();
}

/**
 * A row "label [slider] [number]" for a real parameter. `onChange(value)` gets the number
 * (NaN for an empty or unreadable field: the core reports it). `scale` maps a value to the
 * slider position and back (default linear).
 */
export function sliderRow({ id, label, unit = "", min, max, step, value, argument, onChange,
                            scale = null, numberStep = null }) {
  const toSlider = scale ? scale.to : (v) => v;
  const fromSlider = scale ? scale.from : (v) => v;
  const slider = element("input", { type: "range", id: `${id}-slider`, min: scale ? scale.min : min,
                                    max: scale ? scale.max : max, step: scale ? scale.step : step,
                                    "aria-label": `${label} slider` });
  const number = element("input", { type: "number", id: `${id}-number`, step: numberStep ?? "any",
                                    "aria-label": label });
  const show = (v) => {
    number.value = Number.isFinite(v) ? String(v) : "";
    if (Number.isFinite(v)) slider.value = String(toSlider(v));
  };
  show(value);
  slider.addEventListener("input", () => {
    const v = fromSlider(Number(slider.value));
    number.value = String(v);
    onChange(v);
  });
  number.addEventListener("input", () => {
    const v = number.value.trim() === "" ? NaN : Number(number.value);
    if (Number.isFinite(v)) slider.value = String(toSlider(v));
    onChange(v);
  });
  const row = element("div", { class: "field", "data-argument": argumentKey(argument) },
    element("label", { for: `${id}-number`, text: unit ? `${label} (${unit})` : label }),
    slider, number);
  row.show = show;
  return row;
}

/** A number field without a slider (coordinates, passage times). */
export function numberInput({ id, label, value, onChange }) {
  const input = element("input", { type: "number", id, step: "any", "aria-label": label,
                                    value: Number.isFinite(value) ? String(value) : "" });
  input.addEventListener("input", () => onChange(input.value.trim() === "" ? NaN : Number(input.value)));
  return input;
}

/** A select of `options` ([value, label] pairs). */
export function selectInput({ id, label, options, value, onChange }) {
  const select = element("select", { id, "aria-label": label },
    ...options.map(([v, text]) => element("option", { value: v, text, selected: v === value })));
  select.addEventListener("change", () => onChange(select.value));
  return select;
}

/** Radio buttons of `options` ([value, label] pairs) under the group `name`. */
export function radioGroup({ name, options, value, onChange, argument }) {
  return element("div", { class: "radios", "data-argument": argumentKey(argument) },
    ...options.map(([v, text]) => element("label", {},
      element("input", { type: "radio", name, value: v, id: `${name}-${v}`, checked: v === value,
                         onchange: () => onChange(v) }),
      ` ${text}`)));
}

/** The slider scale log10(1 + w) for weights in [0, 10^4), with an exact 0. */
export const WEIGHT_SCALE = {
  min: 0, max: 4, step: 0.01,
  to: (w) => Math.log10(1 + Math.max(0, w)),
  from: (p) => Number((10 ** p - 1).toPrecision(3)),
};

// The control panel of the current model: scalar sliders, boundary states, time mode, the
// points of 2-D models and the via-point list. `build(app)` fills #controls; edits go through
// `app.edit(mutator, { structural })`, which re-plans (and rebuilds the panel when the set of
// controls changes).

import { BOUNDARY_DERIVATIVES, ENTRY_KINDS, MODELS, POINT_LABELS } from "./models.js";
import { WEIGHT_SCALE, argumentKey, element, numberInput, radioGroup, selectInput,
         sliderRow } from "./controls.js";

function scalarFields(app, model, params) {
  return model.fields.filter((field) => !field.when || field.when(params)).map((field) => {
    if (field.optional) return optionalField(app, field, params);
    return sliderRow({
      id: field.key, label: field.label, unit: field.unit, min: field.min, max: field.max,
      step: field.step, value: params[field.key], argument: field.key,
      numberStep: field.integer ? 1 : null,
      onChange: (value) => app.edit((p) => { p[field.key] = value; }),
    });
  });
}

function optionalField(app, field, params) {
  const given = params[field.key] !== null;
  const toggle = element("label", { class: "optional" },
    element("input", { type: "checkbox", id: `${field.key}-given`, checked: given,
                       onchange: (event) => app.edit((p) => {
                         p[field.key] = event.target.checked ? p.duration : null;
                       }, { structural: true }) }),
    ` give ${field.label} (else the same as duration)`);
  const rows = [toggle];
  if (given) {
    rows.push(sliderRow({ id: field.key, label: field.label, unit: field.unit, min: field.min,
                          max: field.max, step: field.step, value: params[field.key],
                          argument: field.key,
                          onChange: (value) => app.edit((p) => { p[field.key] = value; }) }));
  }
  return element("div", { "data-argument": argumentKey(field.key) }, ...rows);
}

function entryEditor(app, end, index, entry) {
  const name = BOUNDARY_DERIVATIVES[index];
  const id = `${end}-${name}`;
  const editor = element("div", { class: "entry" },
    element("label", { for: `${id}-kind`, text: name }),
    selectInput({ id: `${id}-kind`, label: `${end} ${name} kind`, value: entry.kind,
                  options: ENTRY_KINDS.map((kind) => [kind, kind === "value" ? "fixed" : kind]),
                  onChange: (kind) => app.edit((p) => { p[end][index].kind = kind; },
                                                { structural: true }) }));
  if (entry.kind !== "natural") {
    const scale = index === 0 ? 2 : 20;
    editor.append(sliderRow({ id: `${id}-value`, label: entry.kind === "weighted" ? "target" : "value",
                              unit: index === 0 ? "m/s" : "m/s²", min: -scale, max: scale,
                              step: scale / 200, value: entry.value, argument: end,
                              onChange: (v) => app.edit((p) => { p[end][index].value = v; }) }));
  }
  if (entry.kind === "weighted") {
    editor.append(sliderRow({ id: `${id}-weight`, label: "normalised weight w̄", value: entry.weight,
                              argument: end, scale: WEIGHT_SCALE,
                              onChange: (v) => app.edit((p) => { p[end][index].weight = v; }) }));
  }
  return editor;
}

function boundaryEditor(app, params) {
  return ["initial", "final"].map((end) => element("fieldset", { "data-argument": end },
    element("legend", { text: end === "initial" ? "initial state (t = 0)" : "final state (t = T)" }),
    ...params[end].map((entry, index) => entryEditor(app, end, index, entry))));
}

function pointRow(app, key, label, point, extra = []) {
  const coordinate = (axis) => numberInput({
    id: `${key}-${"xy"[axis]}`, label: `${label} ${"xy"[axis]}`, value: point[axis],
    onChange: (v) => app.edit((p) => { app.pointOf(p, key)[axis] = v; }),
  });
  const row = element("div", { class: "point", "data-argument": argumentKey(key.replace(/\d+$/, "")) },
    element("span", { text: `${label} (m)` }), coordinate(0), coordinate(1), ...extra);
  return row;
}

function viaEditor(app, params) {
  const rows = params.via.flatMap((point, index) => {
    const extra = [element("button", { type: "button", class: "small", id: `via${index}-remove`,
                                       "aria-label": `remove via point ${index + 1}`, text: "×",
                                       onclick: () => app.removeVia(index) })];
    const row = pointRow(app, `via${index}`, `via ${index + 1}`, point, extra);
    if (params.viaTimesMode !== "given") return [row];
    return [row, sliderRow({ id: `viaTime${index}`, label: `passage time ${index + 1}`, unit: "s",
                              min: 0, max: params.duration, step: 0.005,
                              value: params.viaTimes[index], argument: "viaTimes",
                              onChange: (v) => app.edit((p) => { p.viaTimes[index] = v; }) })];
  });
  return element("fieldset", { "data-argument": "via" },
    element("legend", { text: "via points (double-click the path to add)" }),
    radioGroup({ name: "viaTimesMode", argument: "viaTimes", value: params.viaTimesMode,
                 options: [["optimal", "optimal passage times"], ["given", "given times"]],
                 onChange: (mode) => app.edit((p) => { p.viaTimesMode = mode; }, { structural: true }) }),
    ...rows,
    element("button", { type: "button", id: "add-via", text: "add via point",
                        onclick: () => app.addVia() }));
}

/** Fill `container` with the controls of the app's current model. */
export function buildPanel(app, container) {
  const model = MODELS[app.model];
  const params = app.params[app.model];
  const parts = [];
  if (model.points) {
    parts.push(element("fieldset", {}, element("legend", { text: "points (drag them on the path)" }),
      ...model.points.map((key) => pointRow(app, key, POINT_LABELS[key], params[key]))));
  }
  if (model.via) parts.push(viaEditor(app, params));
  if (model.timeMode) {
    parts.push(radioGroup({ name: "timeMode", argument: "maxControl", value: params.timeMode,
                            options: [["maxControl", "given max control"], ["duration", "given duration"]],
                            onChange: (mode) => app.edit((p) => { p.timeMode = mode; }, { structural: true }) }));
  }
  parts.push(...scalarFields(app, model, params));
  if (model.boundary) parts.push(...boundaryEditor(app, params));
  container.replaceChildren(...parts);
}

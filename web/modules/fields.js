// Form fields bound to a path of the mission draft. Each field carries its path in
// data-path, which is where field_errors.js puts the server's issues.

import { el } from "./ui.js";

/**
 * One labelled input. spec: {path, label, unit, kind: "number"|"text"|"select"|"checkbox",
 * options, step, placeholder, help, onchange}. An empty number field removes the key, so the
 * schema's default applies (shown as the placeholder).
 */
export function field(draft, spec) {
  const { path, label, unit, kind = "number", options, step = "any", placeholder, help } = spec;
  const value = draft.get(path);
  let input;
  if (kind === "select") {
    input = el("select", { id: fieldId(path) },
      options.map(([v, text]) => el("option", { value: v, selected: String(value ?? spec.default) === String(v) }, text)));
  } else if (kind === "checkbox") {
    input = el("input", { type: "checkbox", id: fieldId(path), checked: value ?? spec.default ?? false });
  } else {
    input = el("input", {
      id: fieldId(path), type: kind === "number" ? "number" : "text", step: kind === "number" ? step : undefined,
      value: value ?? "", placeholder: placeholder ?? "", autocomplete: "off", spellcheck: "false",
    });
  }
  input.addEventListener("change", () => {
    let v;
    if (kind === "checkbox") v = input.checked;
    else if (kind === "number") v = input.value.trim() === "" ? undefined : Number(input.value);
    else v = input.value;
    draft.set(path, v);
    spec.onchange?.(v);
  });
  return el("div", { class: `field ${kind}`, dataset: { path } },
    el("label", { for: input.id, title: help || path }, label),
    el("div", { class: "control" }, input, unit ? el("span", { class: "unit" }, unit) : null),
    el("div", { class: "field-error", role: "alert" }));
}

export function fieldId(path) {
  return `f-${path.replace(/[^A-Za-z0-9]+/g, "-")}`;
}

/** A titled group of fields. */
export function section(title, path, ...children) {
  return el("section", { class: "group", dataset: path ? { path } : {} },
    el("h3", {}, title), el("div", { class: "field-error", role: "alert" }), ...children);
}

// The vehicle of the mission: presets and custom vehicles (GET /vehicles), and the limits of
// the one picked (GET /vehicles/{name}), each with its source on hover.

import { get } from "./api.js";
import { el, energy, fill } from "./ui.js";

const LIMIT_LABELS = {
  max_depth_m: ["Depth rating", "m"],
  glide_speed_mps: ["Glide speed", "m/s"],
  propelled_speed_mps: ["Propelled speed", "m/s"],
  min_turn_radius_m: ["Min turn radius", "m"],
};

export class VehiclePicker {
  constructor(container, draft, onVehicle) {
    this.container = container;
    this.draft = draft;
    this.onVehicle = onVehicle;
    this.details = new Map();
    this.list = [];
    this.current = null;
  }

  async load() {
    this.list = (await get("/vehicles")).vehicles;
    this.render();
    await this.pick(this.draft.doc.vehicle, false);
  }

  /** The detail of a vehicle (kept: presets do not change while the page is open). */
  async detail(name) {
    if (!this.details.has(name)) this.details.set(name, get(`/vehicles/${encodeURIComponent(name)}`));
    try {
      return await this.details.get(name);
    } catch (e) {
      this.details.delete(name);
      throw e;
    }
  }

  async pick(name, edit = true) {
    if (edit) this.draft.set("vehicle", name);
    try {
      this.current = await this.detail(name);
    } catch {
      this.current = null; // the prediction names the unknown vehicle
    }
    this.render();
    this.onVehicle(this.current);
  }

  render() {
    const name = this.draft.doc.vehicle;
    const group = (kind, label) => {
      const items = this.list.filter((v) => v.kind === kind);
      return items.length ? el("optgroup", { label }, items.map((v) =>
        el("option", { value: v.name, selected: v.name === name }, `${v.name} — ${v.title}`))) : null;
    };
    const known = this.list.some((v) => v.name === name);
    const select = el("select", { id: "vehicle", "aria-label": "vehicle" },
      known ? null : el("option", { value: name, selected: true }, `${name} (not on this server)`),
      group("preset", "Presets"), group("custom", "Custom vehicles"));
    select.addEventListener("change", () => this.pick(select.value));
    const v = this.current;
    const rows = [];
    if (v && v.name === name) {
      rows.push(["Length", `${v.length_m} m`], ["Mass", `${v.mass_kg} kg`]);
      for (const [key, limit] of Object.entries(v.spec?.limits || {})) {
        if (!limit || limit.value === null || limit.value === undefined) continue;
        const [label, unit] = LIMIT_LABELS[key] || [key.replace(/_/g, " "), ""];
        const value = Array.isArray(limit.value) ? `${limit.value[0]}–${limit.value[1]}` : limit.value;
        rows.push([label, `${value} ${unit}`.trim(), limit.source]);
      }
      const capacity = v.spec?.battery?.capacity_j;
      if (capacity) rows.push(["Battery", energy(capacity.value), capacity.source]);
      const actuators = v.actuators.filter((a) => !a.includes(".mount"));
      const shown = actuators.slice(0, 4).join(", ");
      rows.push(["Actuators", actuators.length > 4 ? `${shown} +${actuators.length - 4} more` : shown,
        actuators.join(", ")]);
    }
    fill(
      this.container,
      el("div", { class: "field select", dataset: { path: "vehicle" } },
        el("label", { for: "vehicle" }, "Vehicle"),
        el("div", { class: "control" }, select),
        el("div", { class: "field-error", role: "alert" })),
      rows.length ? el("dl", { class: "limits" }, rows.map(([k, val, src]) => [
        el("dt", {}, k), el("dd", { title: src || "" }, val)])) : null,
      v?.kind === "custom" ? el("p", { class: "hint" }, "Custom vehicle (stored on this server)") : null);
  }
}

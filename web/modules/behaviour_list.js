// The mission's behaviours in order, as chips to pick the one being edited, with the
// editors of each kind (goto has its own module: leg_editor.js).

import { field, section } from "./fields.js";
import { legEditor } from "./leg_editor.js";
import { newGoto } from "./mission_store.js";
import { profileEditor } from "./profile_editor.js";
import { el } from "./ui.js";

const TEMPLATES = {
  goto: newGoto,
  yo: () => ({ type: "yo", count: 3, profile: { top_depth_m: 5, bottom_depth_m: 50 } }),
  spiral: () => ({ type: "spiral", target_depth_m: 50 }),
  hover: () => ({ type: "hover", depth_m: 10, duration_s: 300 }),
  surface: () => ({ type: "surface" }),
  dock: () => ({ type: "dock", station: { position: { north_m: 200, east_m: 0 }, depth_m: 20, heading_deg: 0 } }),
};

// the fields of the kinds without a module of their own
const FIELDS = {
  yo: [["count", "Count", ""], ["heading_deg", "Heading", "°", "current"]],
  spiral: [["target_depth_m", "Target depth", "m"], ["pitch_deg", "Pitch", "°", "20"],
    ["net_buoyancy_kg", "Net buoyancy", "kg", "auto"], ["roll_mass_deg", "Roll mass", "°", "half travel"],
    ["differential_thrust_n", "Differential thrust", "N", "0"]],
  hover: [["depth_m", "Depth", "m"], ["duration_s", "Duration", "s"], ["depth_tolerance_m", "Tolerance", "m", "0.5"]],
  surface: [["gps_fix_s", "GPS fix", "s", "60"], ["comms_s", "Comms", "s", "120"]],
  dock: [["station.depth_m", "Station depth", "m"], ["station.heading_deg", "Dock axis", "°"],
    ["approach_speed_mps", "Approach speed", "m/s", "0.5"], ["final_speed_mps", "Final speed", "m/s", "0.3"],
    ["capture_cone_half_angle_deg", "Capture cone", "°", "20"], ["retries", "Retries", "", "3"],
    ["recharge_s", "Recharge", "s", "3600"], ["upload_s", "Upload", "s", "600"]],
};

export function behaviourChips(draft, { onStructure }) {
  const chips = draft.doc.behaviours.map((beh, b) =>
    el("button", {
      class: `chip ${b === draft.active ? "active" : ""}`, dataset: { chip: `behaviours[${b}]` },
      onclick: () => {
        draft.active = b;
        onStructure();
      },
    }, `${b + 1} · ${beh.type}${beh.type === "goto" ? ` ${beh.leg_mode || "glide"}` : ""}`));
  const add = el("select", { class: "add-behaviour", "aria-label": "add a behaviour" },
    el("option", { value: "" }, "+ add…"),
    Object.keys(TEMPLATES).map((k) => el("option", { value: k }, k)));
  add.addEventListener("change", () => {
    if (!add.value) return;
    const kind = add.value;
    draft.change((d) => {
      d.behaviours.splice(draft.active + 1, 0, TEMPLATES[kind]());
      draft.active += d.behaviours.length > 1 ? 1 : 0;
    }, "structure");
    onStructure();
  });
  const remove = el("button", {
    class: "icon danger", title: "remove the selected behaviour", disabled: draft.doc.behaviours.length <= 1,
    onclick: () => {
      draft.change((d) => {
        d.behaviours.splice(draft.active, 1);
        draft.active = Math.max(0, Math.min(draft.active, d.behaviours.length - 1));
      }, "structure");
      onStructure();
    },
  }, "✕");
  return el("div", { class: "chips", dataset: { path: "behaviours" } }, chips, add, remove,
    el("div", { class: "field-error", role: "alert" }));
}

/** The editors of the selected behaviour. */
export function behaviourEditor(draft, vehicle, ctx) {
  const b = draft.active;
  const beh = draft.doc.behaviours[b];
  if (!beh) return [];
  if (beh.type === "goto") return legEditor(draft, b, vehicle, ctx);
  const base = `behaviours[${b}]`;
  const rows = (FIELDS[beh.type] || []).map(([key, label, unit, placeholder]) =>
    field(draft, { path: `${base}.${key}`, label, unit, placeholder }));
  if (beh.type === "spiral") {
    rows.push(field(draft, { path: `${base}.direction`, label: "Direction", kind: "select", default: "starboard",
      options: [["starboard", "starboard"], ["port", "port"]] }));
  }
  const out = [section(beh.type[0].toUpperCase() + beh.type.slice(1), base, el("div", { class: "grid2" }, rows))];
  if (beh.type === "yo") out.push(profileEditor(draft, b, vehicle?.spec?.limits?.max_depth_m?.value));
  if (beh.type === "dock") out[0].append(el("p", { class: "hint" }, "Drag the station's square on the plan to move it."));
  return out;
}

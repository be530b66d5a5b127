// A goto behaviour: its leg mode (glide, propelled, hybrid), the parameters its legs fly with,
// and its waypoints as a table (edit a coordinate, delete a row).

import { field, section } from "./fields.js";
import { profileEditor } from "./profile_editor.js";
import { duration, el } from "./ui.js";

const MODES = [
  ["glide", "Glide — yo-yo on buoyancy"],
  ["propelled", "Propelled — hold depth and speed"],
  ["hybrid", "Hybrid — yo-yo with the propeller on"],
];

function range(limit) {
  const v = limit?.value;
  return Array.isArray(v) ? `${v[0]}–${v[1]}` : v;
}

/** Editors of goto behaviour `b`; `vehicle` is GET /vehicles/{name} (or null). */
export function legEditor(draft, b, vehicle, { onStructure, etas }) {
  const base = `behaviours[${b}]`;
  const beh = draft.doc.behaviours[b];
  const mode = beh.leg_mode || "glide";
  const limits = vehicle?.spec?.limits || {};
  const propelled = mode !== "glide";
  const legs = section("Legs", base,
    field(draft, {
      path: `${base}.leg_mode`, label: "Leg mode", kind: "select", options: MODES, default: "glide",
      onchange: (v) => {
        // a mode's required parameters get values the vehicle can fly
        const d = draft.doc.behaviours[b];
        if (v !== "glide") {
          const speeds = limits.propelled_speed_mps?.value;
          d.speed_mps ??= Array.isArray(speeds) ? Math.round(((speeds[0] + speeds[1]) / 2) * 10) / 10 : 1.0;
          d.depth_m ??= Math.min(10, d.profile?.bottom_depth_m ?? 10);
        }
        if (v !== "propelled") d.profile ??= { top_depth_m: 5, bottom_depth_m: 50 };
        onStructure();
      },
    }),
    el("div", { class: "grid2" },
      field(draft, { path: `${base}.capture_radius_m`, label: "Capture radius", unit: "m", placeholder: "30" }),
      propelled ? field(draft, {
        path: `${base}.speed_mps`, label: "Speed", unit: "m/s", placeholder: range(limits.propelled_speed_mps),
        help: limits.propelled_speed_mps ? `vehicle: ${range(limits.propelled_speed_mps)} m/s` : undefined,
      }) : null,
      propelled ? field(draft, { path: `${base}.depth_m`, label: mode === "hybrid" ? "Propelled depth" : "Depth", unit: "m" }) : null,
      field(draft, { path: `${base}.current_correction`, label: "Crab into current", kind: "checkbox", default: true })));
  const parts = [legs];
  if (mode !== "propelled") parts.push(profileEditor(draft, b, limits.max_depth_m?.value));
  parts.push(waypointTable(draft, b, etas));
  return parts;
}

function coordInput(draft, b, j, key, wp) {
  const input = el("input", { type: "number", step: "any", value: wp[key], "aria-label": key });
  input.addEventListener("change", () => {
    if (input.value.trim() === "") return;
    draft.change((d) => {
      d.behaviours[b].waypoints[j][key] = Number(input.value);
    }, "waypoints");
  });
  return input;
}

export function waypointTable(draft, b, etas = new Map()) {
  const wps = draft.doc.behaviours[b].waypoints || [];
  const geo = wps.some((w) => w.lat_deg !== undefined);
  const rows = wps.map((wp, j) => {
    const isGeo = wp.lat_deg !== undefined;
    const keys = isGeo ? ["lat_deg", "lon_deg"] : ["north_m", "east_m"];
    const sel = draft.selected?.b === b && draft.selected?.j === j;
    return el("div", { class: `wp-row ${sel ? "selected" : ""}`, role: "row", dataset: { path: `behaviours[${b}].waypoints[${j}]` } },
      el("span", { class: "num" }, j + 1),
      ...keys.map((k) => coordInput(draft, b, j, k, wp)),
      el("span", { class: "eta" }, duration(etas.get(`${b}:${j}`), true)),
      el("button", {
        class: "icon danger", title: "delete waypoint", "aria-label": `delete waypoint ${j + 1}`,
        onclick: () => draft.removeWaypoint(b, j),
      }, "✕"),
      el("div", { class: "field-error", role: "alert" }));
  });
  const head = el("div", { class: "wp-row head", role: "row" }, el("span", {}, "#"),
    el("span", {}, geo ? "North m / lat °" : "North m"), el("span", {}, geo ? "East m / lon °" : "East m"),
    el("span", {}, "ETA"), el("span", {}));
  const table = wps.length
    ? el("div", { class: "waypoints", role: "table" }, head, rows)
    : el("p", { class: "hint" }, "No waypoints yet: pick the + Add tool and click on the plan.");
  return section(`Waypoints (${wps.length})`, `behaviours[${b}].waypoints`, table);
}

// The planner page: wires the draft, the plan view, the editors, the prediction, the mission
// list, import/export, ensembles, sweeps, MAVLink endpoints and the monitor together. Views follow
// the URL fragment: #mission=<id> opens a stored mission, #ensemble=<mission id>[&id=<ensemble id>]
// its ensembles, #sweeps[=<sweep id>] the sweeps, #run=<id> the monitor of a run.

import { ApiError, adoptFragmentToken, get, getToken, post, put, setToken, setUnauthorizedHandler } from "./api.js";
import { behaviourChips, behaviourEditor } from "./behaviour_list.js";
import { field, section } from "./fields.js";
import { EnsemblePanel } from "./ensemble_panel.js";
import { showIssues } from "./field_errors.js";
import { MissionMavlink } from "./mavlink_endpoint.js";
import { MissionDraft, newMissionDocument } from "./mission_store.js";
import { MissionList } from "./mission_list.js";
import { Monitor } from "./monitor.js";
import { PlanView } from "./plan_view.js";
import { Prediction } from "./prediction.js";
import { SweepPanel } from "./sweep_panel.js";
import { FORMATS, exportMission, guessFormat, importFile } from "./transfer.js";
import { duration, el, fill, toast } from "./ui.js";
import { VehiclePicker } from "./vehicle_picker.js";

const $ = (sel) => document.querySelector(sel);
const NEW_MISSION_SPAN_M = 4000; // a few kilometres: a glider's day

adoptFragmentToken();

const draft = new MissionDraft();
const planView = new PlanView($("#plan"), draft);
const prediction = new Prediction($("#prediction"), draft);
const monitor = new Monitor($("#monitor"));
const ensembles = new EnsemblePanel($("#ensemble"), draft, { save });
const sweeps = new SweepPanel($("#sweeps"));
new MissionMavlink($("#mavlink-menu"), draft);
const sidebar = $("#sidebar");
const vehicleBox = el("div", { class: "vehicle-box" });
let vehicle = null;
let issues = [];
const picker = new VehiclePicker(vehicleBox, draft, (v) => {
  vehicle = v;
  renderEditors();
});
const missionList = new MissionList($("#missions-drawer"), {
  onOpen: (id) => {
    location.hash = `mission=${id}`;
    closeMissions();
  },
  isOpen: (id) => id === draft.id,
});

// token ------------------------------------------------------------------------------------
let asking = null; // calls refused together share one question
function askToken(message = "") {
  if (asking) return asking;
  const dialog = $("#token-dialog");
  $("#token-input").value = getToken();
  $("#token-error").textContent = message;
  dialog.showModal();
  asking = new Promise((resolve) => {
    dialog.addEventListener("close", () => {
      if (dialog.returnValue === "save" && $("#token-input").value.trim()) {
        setToken($("#token-input").value);
        resolve(true);
      } else {
        if (dialog.returnValue === "forget") setToken("");
        resolve(false);
      }
      updateTokenButton();
      asking = null;
    }, { once: true });
  });
  return asking;
}
setUnauthorizedHandler(() => askToken(getToken() ? "The server refused this token." : "This needs the API token."));

function updateTokenButton() {
  const b = $("#token-button");
  b.classList.toggle("warn", !getToken());
  b.title = getToken() ? "API token set (click to change)" : "no API token yet: saving and flying need it";
}

// the editor -----------------------------------------------------------------------------------
function missionFields() {
  return section("Mission", null,
    field(draft, { path: "name", label: "Name", kind: "text", onchange: updateTitle }),
    vehicleBox,
    el("div", { class: "grid2" },
      field(draft, { path: "origin.lat_deg", label: "Origin lat", unit: "°" }),
      field(draft, { path: "origin.lon_deg", label: "Origin lon", unit: "°" }),
      field(draft, { path: "start.depth_m", label: "Start depth", unit: "m", placeholder: "0" }),
      field(draft, { path: "start.heading_deg", label: "Start heading", unit: "°", placeholder: "0" })));
}

function safetyFields() {
  const open = issues.some((i) => /^(safety|surfacing|battery)/.test(i.path));
  return el("details", { class: "group", open, dataset: { path: "safety" } },
    el("summary", {}, "Surfacing & safety"),
    el("div", { class: "grid2" },
      field(draft, { path: "surfacing.every_yos", label: "Surface every", unit: "yos", placeholder: "never" }),
      field(draft, { path: "surfacing.every_s", label: "or every", unit: "s", placeholder: "never" }),
      field(draft, { path: "surfacing.at_waypoints", label: "At waypoints", kind: "checkbox" }),
      field(draft, { path: "safety.max_depth_m", label: "Max depth", unit: "m", placeholder: "rating" }),
      field(draft, { path: "safety.min_altitude_m", label: "Min altitude", unit: "m", placeholder: "3" }),
      field(draft, { path: "safety.battery_reserve", label: "Battery reserve", unit: "0–1", placeholder: "0.1" }),
      field(draft, { path: "safety.timeout_s", label: "Timeout", unit: "s", placeholder: "none" })),
    el("div", { class: "field-error", role: "alert" }));
}

/** "behaviour:waypoint" → predicted ETA, s */
function etas(plan) {
  const out = new Map();
  for (const w of plan?.waypoints || []) out.set(`${w.behaviour}:${w.waypoint}`, w.eta_s);
  return out;
}

function renderEditors() {
  const focused = document.activeElement?.id;
  picker.render();
  fill(
    sidebar,
    missionFields(),
    section("Behaviours", null, behaviourChips(draft, { onStructure: structureChanged })),
    ...behaviourEditor(draft, vehicle, { onStructure: structureChanged, etas: etas(prediction.plan) }),
    safetyFields());
  placeIssues();
  if (focused) document.getElementById(focused)?.focus();
  $("#delete-selected").disabled = !draft.selected;
}

function structureChanged() {
  draft.emit("structure");
}

function placeIssues() {
  const unplaced = showIssues(document.body, issues);
  prediction.listIssues(issues, unplaced);
  planView.issuePaths = new Set(issues.map((i) => i.path));
}

function updateTitle() {
  $("#undo").disabled = !draft.undoStack.length;
  $("#redo").disabled = !draft.redoStack.length;
  const state = draft.id ? `#${draft.id} r${draft.revision}` : "not saved";
  $("#mission-title").textContent = `${draft.doc.name || "untitled"} · ${state}${draft.dirty ? " · edited" : ""}`;
  $("#save").classList.toggle("attention", draft.dirty);
}

draft.addEventListener("change", (ev) => {
  const what = ev.detail.what;
  planView.draw();
  updateTitle();
  if (what === "drag") return;
  if (what === "selection") {
    renderEditors();
    return;
  }
  // edits that change which fields there are, or the waypoint rows, rebuild the editors
  if (["load", "structure", "waypoints"].includes(what) || what.endsWith(".leg_mode")) renderEditors();
  if (what !== "stored") prediction.schedule();
});

prediction.addEventListener("result", (ev) => {
  issues = ev.detail.issues;
  planView.etas = etas(ev.detail.plan);
  for (const cell of document.querySelectorAll(".waypoints .wp-row[data-path] .eta")) {
    const path = cell.parentElement.dataset.path.match(/\[(\d+)\]\.waypoints\[(\d+)\]/);
    cell.textContent = duration(planView.etas.get(`${path[1]}:${path[2]}`), true);
  }
  placeIssues();
  planView.draw();
});

planView.addEventListener("tool", (ev) => {
  $("#tool-add").classList.toggle("active", ev.detail.tool === "add");
  $("#tool-select").classList.toggle("active", ev.detail.tool === "select");
});
planView.addEventListener("cursor", (ev) => {
  const ne = ev.detail.ne;
  if (!ne) return;
  const [lat, lon] = draft.frame.toGeodetic(...ne);
  $("#readout").textContent = `N ${ne[0].toFixed(0)} m  E ${ne[1].toFixed(0)} m   ${lat.toFixed(5)}°, ${lon.toFixed(5)}°`;
});

// saving, opening, flying ----------------------------------------------------------------
async function save() {
  try {
    const record = draft.id
      ? await put(`/missions/${draft.id}`, { revision: draft.revision, mission: draft.doc })
      : await post("/missions", draft.doc);
    draft.stored(record);
    history.replaceState(null, "", `#mission=${record.id}`);
    toast(`Saved mission ${record.id}, revision ${record.revision}`);
    missionList.refresh();
    return true;
  } catch (e) {
    failed(e, "Not saved");
    return false;
  }
}

function failed(e, what) {
  if (e instanceof ApiError && e.issues.length) {
    issues = e.issues;
    placeIssues();
    planView.draw();
  }
  let detail = e instanceof ApiError ? e.problem.detail : String(e);
  if (e instanceof ApiError && e.status === 409 && draft.id) {
    detail += " — open the mission again from Missions to see the stored revision";
  }
  toast(`${what}: ${detail}`, "error");
}

async function openMission(id) {
  try {
    const record = await get(`/missions/${id}`);
    draft.load(record.mission, { id: record.id, revision: record.revision });
    await picker.pick(record.mission.vehicle, false);
    planView.setTool("select");
    planView.fit();
  } catch (e) {
    failed(e, `Mission ${id}`);
  }
}

async function fly() {
  const button = $("#fly");
  button.disabled = true;
  button.textContent = "Starting…";
  try {
    if ((draft.dirty || !draft.id) && !(await save())) return;
    const speed = $("#fly-speed").value;
    const run = await post(`/missions/${draft.id}/runs`, { speed: speed === "max" ? "max" : Number(speed) });
    toast(`Run ${run.id} started`);
    location.hash = `run=${run.id}`;
  } catch (e) {
    failed(e, "Not started");
  } finally {
    button.disabled = false;
    button.textContent = "Fly in simulation";
  }
}

async function importChosen(file) {
  const text = await file.text();
  const format = guessFormat(file.name, text);
  try {
    const record = await importFile(text, format, draft.doc.vehicle);
    toast(`Imported ${FORMATS[format].label} as mission ${record.id}`);
    location.hash = `mission=${record.id}`;
    missionList.refresh();
  } catch (e) {
    failed(e, `Import of ${file.name}`);
  }
}

async function exportAs(format) {
  $("#export-menu").open = false;
  if ((draft.dirty || !draft.id) && !(await save())) return;
  try {
    toast(`Exported ${await exportMission(draft.id, format)}`);
  } catch (e) {
    failed(e, "Not exported");
  }
}

// views ---------------------------------------------------------------------------------------
function showView(name) {
  $("#planner").hidden = name !== "planner";
  $("#monitor").hidden = name !== "monitor";
  $("#ensemble").hidden = name !== "ensemble";
  $("#sweeps").hidden = name !== "sweeps";
  $("#show-sweeps").classList.toggle("active", name === "sweeps");
  $("#show-planner").classList.toggle("active", name === "planner");
  $("#show-ensemble").classList.toggle("active", name === "ensemble");
  $("#show-monitor").classList.toggle("active", name === "monitor");
  if (name === "planner") planView.resize();
}

let lastRun = null;
async function route() {
  const params = new URLSearchParams(location.hash.slice(1));
  for (const menu of document.querySelectorAll("details.menu")) menu.open = false;
  if (params.has("run")) {
    lastRun = Number(params.get("run"));
    $("#show-monitor").disabled = false;
    showView("monitor");
    planView.track = [];
    ensembles.close();
    sweeps.close();
    await monitor.open(lastRun);
    return;
  }
  monitor.close();
  if (params.has("sweeps")) {
    ensembles.close();
    showView("sweeps");
    await sweeps.open(Number(params.get("sweeps")) || null);
    return;
  }
  sweeps.close();
  if (params.has("ensemble")) {
    const missionId = Number(params.get("ensemble"));
    if (missionId && missionId !== draft.id) await openMission(missionId);
    // the form is drawn for this mission before the view shows: nothing typed into it is lost
    const opened = ensembles.open(params.has("id") ? Number(params.get("id")) : null);
    showView("ensemble");
    await opened;
    return;
  }
  ensembles.close();
  showView("planner");
  if (params.has("mission") && Number(params.get("mission")) !== draft.id) await openMission(Number(params.get("mission")));
}

monitor.addEventListener("position", (ev) => {
  planView.track.push(ev.detail.ne);
  planView.vehicle = ev.detail;
});

function openMissions() {
  $("#missions-drawer").hidden = false;
  missionList.refresh();
}
function closeMissions() {
  $("#missions-drawer").hidden = true;
}

// wiring ------------------------------------------------------------------------------------
$("#tool-add").addEventListener("click", () => planView.setTool("add"));
$("#tool-select").addEventListener("click", () => planView.setTool("select"));
$("#fit").addEventListener("click", () => planView.fit());
$("#undo").addEventListener("click", () => draft.undo());
$("#redo").addEventListener("click", () => draft.redo());
$("#delete-selected").addEventListener("click", () => {
  if (draft.selected) draft.removeWaypoint(draft.selected.b, draft.selected.j);
});
$("#save").addEventListener("click", save);
$("#fly").addEventListener("click", fly);
$("#new-mission").addEventListener("click", () => {
  if (draft.dirty && !confirm("Discard the edits of this mission?")) return;
  draft.load(newMissionDocument(draft.doc.vehicle));
  history.replaceState(null, "", location.pathname);
  planView.setTool("add");
  planView.fit(NEW_MISSION_SPAN_M);
});
$("#open-missions").addEventListener("click", openMissions);
$("#close-missions").addEventListener("click", closeMissions);
$("#import").addEventListener("click", () => $("#import-file").click());
$("#import-file").addEventListener("change", (ev) => {
  const file = ev.target.files[0];
  ev.target.value = "";
  if (file) importChosen(file);
});
$("#import-file").accept = Object.values(FORMATS).map((f) => f.accept).join(",");
fill($("#export-items"), ...Object.entries(FORMATS).map(([fmt, f]) =>
  el("button", { dataset: { format: fmt }, onclick: () => exportAs(fmt) }, f.label)));
$("#token-button").addEventListener("click", () => askToken());
$("#show-planner").addEventListener("click", () => {
  location.hash = draft.id ? `mission=${draft.id}` : "";
  showView("planner"); // the fragment may not change: the ensemble view of an unsaved mission
});
$("#show-ensemble").addEventListener("click", () => {
  if (draft.id) {
    location.hash = `ensemble=${draft.id}`;
    return;
  }
  showView("ensemble"); // a new mission: starting the ensemble saves it
  ensembles.open();
});
$("#show-sweeps").addEventListener("click", () => {
  location.hash = sweeps.sweep ? `sweeps=${sweeps.sweep.id}` : "sweeps";
});
$("#show-monitor").addEventListener("click", () => {
  if (lastRun) location.hash = `run=${lastRun}`;
});
window.addEventListener("hashchange", route);
window.addEventListener("keydown", (ev) => {
  if ((ev.ctrlKey || ev.metaKey) && ev.key === "s") {
    ev.preventDefault();
    save();
    return;
  }
  const typing = ev.target.closest?.("input, select, textarea");
  const key = ev.key.toLowerCase();
  if ((ev.ctrlKey || ev.metaKey) && !typing && (key === "z" || key === "y")) {
    ev.preventDefault();
    if (key === "y" || ev.shiftKey) draft.redo();
    else draft.undo();
    return;
  }
  if (ev.key === "Escape" && !$("#missions-drawer").hidden) closeMissions();
  if (ev.target.closest?.("input, select, textarea") || ev.ctrlKey || ev.metaKey) return;
  if (ev.key === "a") planView.setTool("add");
  if (ev.key === "v") planView.setTool("select");
});
window.addEventListener("beforeunload", (ev) => {
  if (draft.dirty) ev.preventDefault();
});

updateTokenButton();
planView.setTool("add");
renderEditors();
updateTitle();
planView.fit(NEW_MISSION_SPAN_M);
picker.load().catch((e) => toast(`Vehicles: ${e.message}`, "error"));
route();
prediction.refresh();

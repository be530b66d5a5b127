// The mission being edited: a mission document (glidestation.mission/1) plus where it is
// stored (id, revision). Every edit goes through change(), which tells the page what changed.

import { LocalFrame } from "./geodesy.js";

export const SCHEMA_ID = "glidestation.mission/1";
const MAX_UNDO = 200;

export function newMissionDocument(vehicle = "slocum") {
  return {
    schema: SCHEMA_ID,
    name: "New mission",
    vehicle,
    origin: { lat_deg: 40.5, lon_deg: -70.0 },
    behaviours: [newGoto()],
    safety: {},
  };
}

export function newGoto() {
  return {
    type: "goto",
    leg_mode: "glide",
    capture_radius_m: 30,
    profile: { top_depth_m: 5, bottom_depth_m: 100, dive_pitch_deg: 26, climb_pitch_deg: 26 },
    waypoints: [],
  };
}

/** "behaviours[0].profile.bottom_depth_m" → ["behaviours", 0, "profile", "bottom_depth_m"] */
export function parsePath(path) {
  const keys = [];
  for (const part of path.split(".")) {
    const m = part.match(/^([^[\]]*)((?:\[\d+\])*)$/);
    if (!m) return [path];
    if (m[1]) keys.push(m[1]);
    for (const idx of m[2].matchAll(/\[(\d+)\]/g)) keys.push(Number(idx[1]));
  }
  return keys;
}

export function getPath(obj, path) {
  let v = obj;
  for (const k of parsePath(path)) {
    if (v === null || v === undefined) return undefined;
    v = v[k];
  }
  return v;
}

/** Sets a value; undefined deletes the key (the schema's default applies). */
export function setPath(obj, path, value) {
  const keys = parsePath(path);
  let v = obj;
  for (let i = 0; i < keys.length - 1; i++) {
    if (v[keys[i]] === undefined || v[keys[i]] === null) {
      v[keys[i]] = typeof keys[i + 1] === "number" ? [] : {};
    }
    v = v[keys[i]];
  }
  const last = keys[keys.length - 1];
  if (value === undefined) delete v[last];
  else v[last] = value;
}

const round1 = (x) => Math.round(x * 10) / 10;
const round7 = (x) => Math.round(x * 1e7) / 1e7;

export class MissionDraft extends EventTarget {
  constructor() {
    super();
    this.load(newMissionDocument());
  }

  /** Replace the whole draft: a stored mission (id, revision) or a new one. */
  load(doc, { id = null, revision = null } = {}) {
    this.doc = structuredClone(doc);
    this.id = id;
    this.revision = revision;
    this.dirty = false;
    this.active = Math.max(0, this.doc.behaviours.findIndex((b) => b.type === "goto"));
    this.selected = null; // {b, j} of the selected waypoint
    this.undoStack = [];
    this.redoStack = [];
    this.emit("load");
  }

  emit(what) {
    this.dispatchEvent(new CustomEvent("change", { detail: { what } }));
  }

  /** Apply an edit: `mutate(doc)` changes the document in place. Each edit can be undone,
   * except the steps of a drag: the drag as a whole is one edit (see `endDrag`). */
  change(mutate, what = "edit") {
    if (what !== "drag") this.remember(structuredClone(this.doc));
    mutate(this.doc);
    this.dirty = true;
    this.emit(what);
  }

  remember(snapshot) {
    this.undoStack.push(snapshot);
    if (this.undoStack.length > MAX_UNDO) this.undoStack.shift();
    this.redoStack = [];
  }

  /** A drag has ended: the document before it is what undo goes back to. */
  endDrag(before) {
    this.remember(before);
    this.emit("waypoints");
  }

  /** Put back a document without making it an edit (a cancelled drag). */
  restore(doc) {
    this.doc = doc;
    this.emit("waypoints");
  }

  undo() {
    this.step(this.undoStack, this.redoStack);
  }

  redo() {
    this.step(this.redoStack, this.undoStack);
  }

  step(from, to) {
    if (!from.length) return;
    to.push(this.doc);
    this.doc = from.pop();
    this.selected = null;
    this.active = Math.min(this.active, this.doc.behaviours.length - 1);
    this.dirty = true;
    this.emit("structure");
  }

  set(path, value) {
    this.change((d) => setPath(d, path, value), path);
  }

  get(path) {
    return getPath(this.doc, path);
  }

  stored(record) {
    this.id = record.id;
    this.revision = record.revision;
    this.dirty = false;
    this.emit("stored");
  }

  get frame() {
    const o = this.doc.origin || {};
    return new LocalFrame(Number(o.lat_deg) || 0, Number(o.lon_deg) || 0);
  }

  /** (north, east) of a mission point, whichever form it is written in. */
  pointNE(p) {
    if (!p) return [0, 0];
    if (p.north_m !== undefined && p.north_m !== null) return [Number(p.north_m), Number(p.east_m)];
    return this.frame.toLocal(Number(p.lat_deg), Number(p.lon_deg));
  }

  /** A point moved to (north, east), written in the form it had (lat/lon stays lat/lon). */
  movedPoint(p, north, east) {
    const out = { ...p };
    if (p.lat_deg !== undefined && p.lat_deg !== null) {
      const [lat, lon] = this.frame.toGeodetic(north, east);
      out.lat_deg = round7(lat);
      out.lon_deg = round7(lon);
    } else {
      out.north_m = round1(north);
      out.east_m = round1(east);
    }
    return out;
  }

  /** The goto behaviour new waypoints go to (one is added at the end when there is none). */
  ensureGoto(doc) {
    if (doc.behaviours[this.active]?.type === "goto") return this.active;
    const found = doc.behaviours.findIndex((b) => b.type === "goto");
    if (found >= 0) return (this.active = found);
    doc.behaviours.push(newGoto());
    return (this.active = doc.behaviours.length - 1);
  }

  addWaypoint(north, east) {
    this.change((d) => {
      const b = this.ensureGoto(d);
      d.behaviours[b].waypoints.push({ north_m: round1(north), east_m: round1(east) });
      this.selected = { b, j: d.behaviours[b].waypoints.length - 1 };
    }, "waypoints");
  }

  moveWaypoint(b, j, north, east, what = "waypoints") {
    this.change((d) => {
      const wps = d.behaviours[b].waypoints;
      wps[j] = this.movedPoint(wps[j], north, east);
    }, what);
  }

  removeWaypoint(b, j) {
    this.change((d) => {
      d.behaviours[b].waypoints.splice(j, 1);
      this.selected = null;
    }, "waypoints");
  }

  moveStation(b, north, east, what = "waypoints") {
    this.change((d) => {
      const st = d.behaviours[b].station;
      st.position = this.movedPoint(st.position, north, east);
    }, what);
  }

  /** Every waypoint and station in (north, east), for drawing and hit tests. */
  marks() {
    const out = [];
    this.doc.behaviours.forEach((beh, b) => {
      if (beh.type === "goto") {
        (beh.waypoints || []).forEach((p, j) => {
          out.push({ kind: "waypoint", b, j, ne: this.pointNE(p), name: p.name });
        });
      } else if (beh.type === "dock" && beh.station?.position) {
        out.push({ kind: "station", b, ne: this.pointNE(beh.station.position), station: beh.station });
      }
    });
    return out;
  }

  /** Has the active goto any waypoint (a goto needs one)? */
  hasWaypoints() {
    return this.doc.behaviours.every((b) => b.type !== "goto" || (b.waypoints || []).length > 0);
  }
}

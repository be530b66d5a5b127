// The plan view: the local tangent plane around the mission origin (x east, y north) on a
// canvas, with a metric grid, lat/lon graticule, bathymetry, the route, stations and the run
// track. Tools: "add" (click adds a waypoint) and "select" (click selects); dragging a mark
// moves it, dragging elsewhere pans, the wheel zooms about the cursor, right-click deletes,
// Esc cancels a drag in progress or leaves the add tool.

import { contourLevels, contourSegments, seabedDepth } from "./contours.js";
import { duration } from "./ui.js";

const HIT_PX = 10;
const DRAG_PX = 4;
const COLORS = {
  paper: "#f4f6f8",
  grid: "#dde3ea",
  gridMajor: "#c3ccd6",
  graticule: "rgba(40, 90, 150, 0.35)",
  label: "#55616e",
  route: "#0b3d91",
  mark: "#0b3d91",
  selected: "#e08a00",
  error: "#c62828",
  station: "#6a1b9a",
  track: "#00897b",
};

function niceStep(raw) {
  const mag = 10 ** Math.floor(Math.log10(raw));
  return [1, 2, 5, 10].map((k) => k * mag).find((s) => s >= raw);
}

function metres(m) {
  return Math.abs(m) >= 1000 ? `${(m / 1000).toFixed(m % 1000 ? 1 : 0)} km` : `${m} m`;
}

function dms(deg, pos, neg, stepDeg) {
  const hemi = deg >= 0 ? pos : neg;
  const a = Math.abs(deg);
  const d = Math.floor(a + 1e-9);
  const minutes = (a - d) * 60;
  const places = stepDeg * 60 >= 1 ? 0 : stepDeg * 60 >= 0.1 ? 1 : 2;
  return `${d}°${minutes.toFixed(places).padStart(places ? 3 + places : 2, "0")}′${hemi}`;
}


export class PlanView extends EventTarget {
  constructor(canvas, draft) {
    super();
    this.canvas = canvas;
    this.ctx = canvas.getContext("2d");
    this.draft = draft;
    this.tool = "add";
    this.centre = [0, 0]; // north, east at the canvas centre
    this.scale = 0.1; // px per metre
    this.issuePaths = new Set();
    this.etas = new Map(); // "b:j" → predicted ETA, s
    this.track = []; // flown [north, east]
    this.vehicle = null;
    this.hover = null;
    this.cursor = null;
    this.action = null; // {kind: "pan"|"move", ...} while the mouse is down
    this.listen();
    new ResizeObserver(() => this.resize()).observe(canvas.parentElement);
    this.resize();
  }

  // coordinates -------------------------------------------------------------------------------
  toScreen([n, e]) {
    return [this.w / 2 + (e - this.centre[1]) * this.scale, this.h / 2 - (n - this.centre[0]) * this.scale];
  }

  toWorld(x, y) {
    return [this.centre[0] - (y - this.h / 2) / this.scale, this.centre[1] + (x - this.w / 2) / this.scale];
  }

  eventXY(ev) {
    const r = this.canvas.getBoundingClientRect();
    return [ev.clientX - r.left, ev.clientY - r.top];
  }

  resize() {
    const box = this.canvas.parentElement.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    this.w = Math.max(200, box.width);
    this.h = Math.max(200, box.height);
    this.canvas.width = Math.round(this.w * dpr);
    this.canvas.height = Math.round(this.h * dpr);
    this.canvas.style.width = `${this.w}px`;
    this.canvas.style.height = `${this.h}px`;
    this.ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    this.draw();
  }

  /** Frame the route, the stations, the start and the seabed grid, at least `minSpan` m. */
  fit(minSpan = 200) {
    const pts = this.draft.marks().map((m) => m.ne);
    pts.push(this.draft.pointNE(this.draft.doc.start?.position) || [0, 0]);
    const bathy = this.draft.doc.environment?.bathymetry;
    if (bathy?.north_m?.length > 1 && bathy?.east_m?.length > 1) {
      pts.push([bathy.north_m[0], bathy.east_m[0]], [bathy.north_m.at(-1), bathy.east_m.at(-1)]);
    }
    const ns = pts.map((p) => p[0]);
    const es = pts.map((p) => p[1]);
    const [n0, n1, e0, e1] = [Math.min(...ns), Math.max(...ns), Math.min(...es), Math.max(...es)];
    this.centre = [(n0 + n1) / 2, (e0 + e1) / 2];
    const span = Math.max(n1 - n0, e1 - e0, minSpan);
    this.scale = Math.min(this.w, this.h) / (span * 1.45);
    this.centre[0] += 20 / this.scale; // room for the toolbar above
    this.draw();
  }

  setTool(tool) {
    this.tool = tool;
    this.canvas.dataset.tool = tool;
    this.dispatchEvent(new CustomEvent("tool", { detail: { tool } }));
    this.draw();
  }

  // input -------------------------------------------------------------------------------------
  hit(x, y) {
    let best = null;
    let bestD = HIT_PX;
    for (const m of this.draft.marks()) {
      const [sx, sy] = this.toScreen(m.ne);
      const d = Math.hypot(sx - x, sy - y);
      if (d <= bestD) [best, bestD] = [m, d];
    }
    return best;
  }

  listen() {
    const c = this.canvas;
    c.addEventListener("mousedown", (ev) => {
      if (ev.button !== 0) return;
      const [x, y] = this.eventXY(ev);
      const mark = this.hit(x, y);
      this.action = mark
        ? { kind: "move", mark, x0: x, y0: y, moved: false, origin: structuredClone(this.draft.doc) }
        : { kind: "pan", x0: x, y0: y, centre0: [...this.centre], moved: false };
      if (mark) this.select(mark);
    });
    window.addEventListener("mousemove", (ev) => {
      const [x, y] = this.eventXY(ev);
      this.cursor = this.toWorld(x, y);
      const a = this.action;
      if (!a) {
        const inside = x >= 0 && y >= 0 && x <= this.w && y <= this.h;
        const h = inside ? this.hit(x, y) : null;
        if (h !== this.hover || this.tool === "add") {
          this.hover = h;
          c.style.cursor = h ? "grab" : "";
          this.draw();
        }
        this.dispatchEvent(new CustomEvent("cursor", { detail: { ne: inside ? this.cursor : null } }));
        return;
      }
      if (!a.moved && Math.hypot(x - a.x0, y - a.y0) < DRAG_PX) return;
      a.moved = true;
      if (a.kind === "pan") {
        this.centre = [a.centre0[0] + (y - a.y0) / this.scale, a.centre0[1] - (x - a.x0) / this.scale];
        this.draw();
      } else {
        const [n, e] = this.cursor;
        // while dragging only the drawing follows; the prediction refreshes on release
        if (a.mark.kind === "station") this.draft.moveStation(a.mark.b, n, e, "drag");
        else this.draft.moveWaypoint(a.mark.b, a.mark.j, n, e, "drag");
      }
    });
    window.addEventListener("mouseup", (ev) => {
      const a = this.action;
      if (!a || ev.button !== 0) return;
      this.action = null;
      if (a.kind === "move" && a.moved) {
        this.draft.endDrag(a.origin); // the drag is done: one edit
      } else if (a.kind === "pan" && !a.moved && this.tool === "add") {
        const [x, y] = this.eventXY(ev);
        const [n, e] = this.toWorld(x, y);
        this.draft.addWaypoint(n, e);
      } else if (a.kind === "pan" && !a.moved) {
        this.select(null);
      }
    });
    c.addEventListener("contextmenu", (ev) => {
      ev.preventDefault();
      const mark = this.hit(...this.eventXY(ev));
      if (mark?.kind === "waypoint") this.draft.removeWaypoint(mark.b, mark.j);
    });
    c.addEventListener("wheel", (ev) => {
      ev.preventDefault();
      const [x, y] = this.eventXY(ev);
      const before = this.toWorld(x, y);
      const factor = Math.exp(-ev.deltaY * (ev.deltaMode === 1 ? 0.05 : 0.0015));
      this.scale = Math.min(50, Math.max(1e-4, this.scale * factor));
      const after = this.toWorld(x, y);
      this.centre = [this.centre[0] + before[0] - after[0], this.centre[1] + before[1] - after[1]];
      this.draw();
    }, { passive: false });
    window.addEventListener("keydown", (ev) => {
      if (ev.target.closest?.("input, select, textarea")) return;
      if (ev.key === "Escape") this.cancel();
      else if ((ev.key === "Delete" || ev.key === "Backspace") && this.draft.selected) {
        const { b, j } = this.draft.selected;
        this.draft.removeWaypoint(b, j);
      }
    });
  }

  /** Esc: undo a drag in progress, else leave the add tool (and drop the selection). */
  cancel() {
    const a = this.action;
    if (a) {
      this.action = null;
      if (a.kind === "move" && a.moved) this.draft.restore(a.origin);
      if (a.kind === "pan") this.centre = a.centre0;
      this.draw();
      return;
    }
    if (this.tool === "add") this.setTool("select");
    this.select(null);
  }

  select(mark) {
    this.draft.selected = mark?.kind === "waypoint" ? { b: mark.b, j: mark.j } : null;
    this.draft.emit("selection");
  }

  // drawing -----------------------------------------------------------------------------------
  draw() {
    if (!this.w) return;
    const g = this.ctx;
    g.fillStyle = COLORS.paper;
    g.fillRect(0, 0, this.w, this.h);
    this.drawBathymetry(g);
    this.drawGrid(g);
    this.drawGraticule(g);
    this.drawRoute(g);
    this.drawTrack(g);
    this.drawScaleBar(g);
  }

  drawBathymetry(g) {
    const grid = this.draft.doc.environment?.bathymetry;
    if (!grid?.depth_m?.length) return;
    const { north_m: N, east_m: E, depth_m: D } = grid;
    const flat = D.flat();
    const [min, max] = [Math.min(...flat), Math.max(...flat)];
    // shade the bilinear surface on a coarse raster, smoothed when drawn at full size
    const cell = 4;
    const cols = Math.ceil(this.w / cell);
    const rows = Math.ceil(this.h / cell);
    if (!this.raster || this.raster.width !== cols || this.raster.height !== rows) {
      this.raster = new OffscreenCanvas(cols, rows);
    }
    const r = this.raster.getContext("2d");
    const img = r.createImageData(cols, rows);
    for (let y = 0; y < rows; y++) {
      for (let x = 0; x < cols; x++) {
        const [n, e] = this.toWorld((x + 0.5) * cell, (y + 0.5) * cell);
        if (n < N[0] || n > N.at(-1) || e < E[0] || e > E.at(-1)) continue;
        const t = max > min ? (seabedDepth(grid, n, e) - min) / (max - min) : 0.5;
        const k = 4 * (y * cols + x);
        // light shallows to deep blue
        img.data[k] = 222 - 120 * t;
        img.data[k + 1] = 236 - 80 * t;
        img.data[k + 2] = 247 - 40 * t;
        img.data[k + 3] = 255;
      }
    }
    r.putImageData(img, 0, 0);
    g.imageSmoothingEnabled = true;
    g.drawImage(this.raster, 0, 0, cols * cell, rows * cell);
    g.strokeStyle = "rgba(20, 60, 110, 0.55)";
    g.fillStyle = "rgba(20, 60, 110, 0.8)";
    g.lineWidth = 1;
    g.font = "10px system-ui, sans-serif";
    for (const level of contourLevels(min, max)) {
      const segs = contourSegments(grid, level);
      g.beginPath();
      for (const [a, b] of segs) {
        g.moveTo(...this.toScreen(a));
        g.lineTo(...this.toScreen(b));
      }
      g.stroke();
      if (segs.length) {
        const mid = segs[Math.floor(segs.length / 2)][0];
        const [x, y] = this.toScreen(mid);
        g.fillText(`${level} m`, x + 3, y - 3);
      }
    }
    // the grid's edge: waypoints outside it do not validate
    const [x0, y0] = this.toScreen([N.at(-1), E[0]]);
    const [x1, y1] = this.toScreen([N[0], E.at(-1)]);
    g.setLineDash([6, 4]);
    g.strokeStyle = "rgba(20, 60, 110, 0.7)";
    g.strokeRect(x0, y0, x1 - x0, y1 - y0);
    g.setLineDash([]);
  }

  drawGrid(g) {
    const step = niceStep(90 / this.scale);
    const [nTop, eLeft] = this.toWorld(0, 0);
    const [nBot, eRight] = this.toWorld(this.w, this.h);
    g.lineWidth = 1;
    g.font = "11px system-ui, sans-serif";
    g.fillStyle = COLORS.label;
    for (let e = Math.ceil(eLeft / step) * step; e <= eRight; e += step) {
      const [x] = this.toScreen([0, e]);
      g.strokeStyle = Math.abs(e) < step / 2 ? COLORS.gridMajor : COLORS.grid;
      g.beginPath();
      g.moveTo(Math.round(x) + 0.5, 0);
      g.lineTo(Math.round(x) + 0.5, this.h);
      g.stroke();
      g.fillText(`E ${metres(Math.round(e))}`, x + 3, this.h - 6);
    }
    for (let n = Math.ceil(nBot / step) * step; n <= nTop; n += step) {
      const [, y] = this.toScreen([n, 0]);
      g.strokeStyle = Math.abs(n) < step / 2 ? COLORS.gridMajor : COLORS.grid;
      g.beginPath();
      g.moveTo(0, Math.round(y) + 0.5);
      g.lineTo(this.w, Math.round(y) + 0.5);
      g.stroke();
      if (y > 70 && y < this.h - 40) g.fillText(`N ${metres(Math.round(n))}`, 4, y - 3); // clear of the toolbar and the lon labels
    }
  }

  drawGraticule(g) {
    const frame = this.draft.frame;
    const corners = [[0, 0], [this.w, 0], [0, this.h], [this.w, this.h]].map(([x, y]) =>
      frame.toGeodetic(...this.toWorld(x, y)));
    const lats = corners.map((c) => c[0]);
    const lons = corners.map((c) => c[1]);
    const [lat0, lat1, lon0, lon1] = [Math.min(...lats), Math.max(...lats), Math.min(...lons), Math.max(...lons)];
    // steps in minutes of arc: about four lines across the view
    const minutes = [0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 15, 30, 60, 120, 300];
    const pick = (span) => (minutes.find((m) => m / 60 >= span / 4) || 300) / 60;
    g.strokeStyle = COLORS.graticule;
    g.fillStyle = "rgba(30, 70, 130, 0.9)";
    g.setLineDash([2, 4]);
    g.font = "11px system-ui, sans-serif";
    const polyline = (pts) => {
      g.beginPath();
      pts.forEach((p, i) => (i ? g.lineTo(...p) : g.moveTo(...p)));
      g.stroke();
    };
    const samples = 12;
    const latStep = pick(lat1 - lat0);
    for (let lat = Math.ceil(lat0 / latStep) * latStep; lat <= lat1; lat += latStep) {
      const pts = [];
      for (let k = 0; k <= samples; k++) pts.push(this.toScreen(frame.toLocal(lat, lon0 + ((lon1 - lon0) * k) / samples)));
      polyline(pts);
      const [x, y] = pts.at(-1);
      const text = dms(lat, "N", "S", latStep);
      g.fillText(text, Math.min(x, this.w) - g.measureText(text).width - 4, y - 3);
    }
    const lonStep = pick(lon1 - lon0);
    for (let lon = Math.ceil(lon0 / lonStep) * lonStep; lon <= lon1; lon += lonStep) {
      const pts = [];
      for (let k = 0; k <= samples; k++) pts.push(this.toScreen(frame.toLocal(lat0 + ((lat1 - lat0) * k) / samples, lon)));
      polyline(pts);
      const [x] = pts.at(-1);
      g.fillText(dms(lon, "E", "W", lonStep), x + 3, this.h - 22);
    }
    g.setLineDash([]);
  }

  drawRoute(g) {
    const draft = this.draft;
    const doc = draft.doc;
    const start = draft.pointNE(doc.start?.position) || [0, 0];
    const route = [start];
    const marks = draft.marks();
    for (const m of marks) route.push(m.ne);
    // the route
    g.strokeStyle = COLORS.route;
    g.lineWidth = 2;
    g.beginPath();
    route.forEach((p, i) => (i ? g.lineTo(...this.toScreen(p)) : g.moveTo(...this.toScreen(p))));
    g.stroke();
    // rubber band of the add tool
    if (this.tool === "add" && this.cursor && !this.action && !this.hover) {
      g.setLineDash([5, 5]);
      g.strokeStyle = "rgba(11, 61, 145, 0.5)";
      g.beginPath();
      g.moveTo(...this.toScreen(route.at(-1)));
      g.lineTo(...this.toScreen(this.cursor));
      g.stroke();
      g.setLineDash([]);
    }
    // the start (launch) point
    const [sx, sy] = this.toScreen(start);
    g.fillStyle = "#fff";
    g.strokeStyle = COLORS.route;
    g.lineWidth = 2;
    g.beginPath();
    g.moveTo(sx, sy - 8);
    g.lineTo(sx + 7, sy + 5);
    g.lineTo(sx - 7, sy + 5);
    g.closePath();
    g.fill();
    g.stroke();
    g.font = "600 11px system-ui, sans-serif";
    g.fillStyle = COLORS.route;
    g.fillText("start", sx + 9, sy + 4);
    let number = 0;
    for (const m of marks) {
      const [x, y] = this.toScreen(m.ne);
      if (m.kind === "station") {
        this.drawStation(g, m, x, y);
        continue;
      }
      number += 1;
      const beh = doc.behaviours[m.b];
      const r = (beh.capture_radius_m ?? 30) * this.scale;
      const path = `behaviours[${m.b}].waypoints[${m.j}]`;
      const bad = [...this.issuePaths].some((p) => p === path || p.startsWith(`${path}.`));
      const sel = draft.selected && draft.selected.b === m.b && draft.selected.j === m.j;
      const colour = bad ? COLORS.error : sel ? COLORS.selected : COLORS.mark;
      if (r > 6) {
        g.strokeStyle = colour;
        g.globalAlpha = 0.35;
        g.lineWidth = 1;
        g.beginPath();
        g.arc(x, y, r, 0, 2 * Math.PI);
        g.stroke();
        g.globalAlpha = 1;
      }
      g.fillStyle = colour;
      g.strokeStyle = "#fff";
      g.lineWidth = 2;
      g.beginPath();
      g.arc(x, y, m === this.hover || sel ? 9 : 8, 0, 2 * Math.PI);
      g.fill();
      g.stroke();
      g.fillStyle = "#fff";
      g.font = "600 10px system-ui, sans-serif";
      const label = String(number);
      g.fillText(label, x - g.measureText(label).width / 2, y + 3.5);
      const etaS = this.etas.get(`${m.b}:${m.j}`);
      const eta = etaS === undefined ? "" : duration(etaS);
      const name = m.name ? `${m.name} ` : "";
      if (eta || name) {
        g.font = "11px system-ui, sans-serif";
        const text = `${name}${eta || ""}`;
        const tw = g.measureText(text).width;
        const lx = x + 14 + tw > this.w - 4 ? x - 17 - tw : x + 11; // left of the mark at the edge
        g.fillStyle = "rgba(255, 255, 255, 0.85)";
        g.fillRect(lx, y - 17, tw + 6, 15);
        g.fillStyle = bad ? COLORS.error : "#24303c";
        g.fillText(text, lx + 3, y - 6);
      }
    }
  }

  drawStation(g, m, x, y) {
    const st = m.station;
    const beh = this.draft.doc.behaviours[m.b];
    const heading = ((st.heading_deg ?? 0) * Math.PI) / 180;
    const half = (((beh.capture_cone_half_angle_deg ?? 20) * Math.PI) / 180);
    const reach = Math.max(40, (beh.gates?.final_approach_m ?? 40) * this.scale);
    // the approach corridor comes in along the dock axis: draw the cone behind the station
    const back = heading + Math.PI;
    g.fillStyle = "rgba(106, 27, 154, 0.12)";
    g.strokeStyle = "rgba(106, 27, 154, 0.6)";
    g.lineWidth = 1;
    g.beginPath();
    g.moveTo(x, y);
    for (const a of [back - half, back + half]) g.lineTo(x + reach * Math.sin(a), y - reach * Math.cos(a));
    g.closePath();
    g.fill();
    g.stroke();
    g.fillStyle = COLORS.station;
    g.strokeStyle = "#fff";
    g.lineWidth = 2;
    g.beginPath();
    g.rect(x - 7, y - 7, 14, 14);
    g.fill();
    g.stroke();
    g.font = "600 11px system-ui, sans-serif";
    g.fillStyle = COLORS.station;
    g.fillText(`dock ${st.depth_m ?? ""} m`, x + 10, y + 4);
  }

  drawTrack(g) {
    if (this.track.length > 1) {
      g.strokeStyle = COLORS.track;
      g.lineWidth = 2;
      g.beginPath();
      this.track.forEach((p, i) => (i ? g.lineTo(...this.toScreen(p)) : g.moveTo(...this.toScreen(p))));
      g.stroke();
    }
    if (this.vehicle) {
      const [x, y] = this.toScreen(this.vehicle.ne);
      const yaw = (this.vehicle.yawDeg * Math.PI) / 180;
      g.save();
      g.translate(x, y);
      g.rotate(yaw);
      g.fillStyle = COLORS.track;
      g.strokeStyle = "#fff";
      g.lineWidth = 1.5;
      g.beginPath();
      g.moveTo(0, -10);
      g.lineTo(6, 7);
      g.lineTo(0, 3);
      g.lineTo(-6, 7);
      g.closePath();
      g.fill();
      g.stroke();
      g.restore();
    }
  }

  drawScaleBar(g) {
    const target = 120 / this.scale;
    const len = niceStep(target) / (niceStep(target) > target * 1.5 ? 2 : 1);
    const px = len * this.scale;
    const x = this.w - px - 16;
    const y = this.h - 40;
    g.fillStyle = "rgba(255,255,255,0.85)";
    g.fillRect(x - 6, y - 16, px + 12, 26);
    g.strokeStyle = "#24303c";
    g.lineWidth = 2;
    g.beginPath();
    g.moveTo(x, y - 4);
    g.lineTo(x, y);
    g.lineTo(x + px, y);
    g.lineTo(x + px, y - 4);
    g.stroke();
    g.fillStyle = "#24303c";
    g.font = "11px system-ui, sans-serif";
    const text = metres(len);
    g.fillText(text, x + px / 2 - g.measureText(text).width / 2, y - 5);
  }
}

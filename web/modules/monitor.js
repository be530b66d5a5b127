// The monitor of one run: the 3D viewer (served at /viewer/), live plots from the run's
// WebSocket frames, the event log, progress, speed, pause/resume/stop, the downloads and the
// MAVLink vehicle that follows the run.

import { ApiError, downloadFile, fileUrl, get, getToken, post, streamUrl } from "./api.js";
import { RunMavlink } from "./mavlink_endpoint.js";
import { RUN_CHARTS } from "./plots.js";
import { distance, duration, el, energy, fill, percent, toast } from "./ui.js";

// events a pilot watching live is told about as they happen (a jump or a replaced plan comes
// from a ground station, not from this page)
const TOASTED = new Set(["abort", "docked", "surfaced", "jump", "mission_replaced"]);

const FINISHED = new Set(["completed", "aborted", "failed", "stopped", "interrupted"]);
const SPEEDS = [["1", "1×"], ["10", "10×"], ["100", "100×"], ["max", "as fast as possible"]];

export class Monitor extends EventTarget {
  constructor(root) {
    super();
    this.root = root;
    this.charts = RUN_CHARTS();
    this.socket = null;
    this.run = null;
    this.drawQueued = false;
    this.mavlink = new RunMavlink(root.querySelector("#run-mavlink"));
    // the 3D view is behind the token: it appears once one is set
    window.addEventListener("tokenchange", () => this.id != null && this.showViewer(this.id));
    fill(root.querySelector("#plots"), ...this.charts.map((c) => c.node));
    this.speed = root.querySelector("#run-speed");
    fill(this.speed, ...SPEEDS.map(([v, t]) => el("option", { value: v }, t)));
    this.speed.addEventListener("change", () => this.control("speed", { speed: this.speed.value === "max" ? "max" : Number(this.speed.value) }));
    root.querySelector("#run-pause").addEventListener("click", () =>
      this.control(this.run?.status === "paused" ? "resume" : "pause"));
    root.querySelector("#run-stop").addEventListener("click", () => this.control("stop"));
  }

  /** The run's 3D view, or what it takes to see it. */
  showViewer(id) {
    const viewer = this.root.querySelector("#viewer");
    if (getToken()) {
      viewer.removeAttribute("srcdoc");
      viewer.src = `/viewer/?run=${id}&token=${encodeURIComponent(getToken())}`;
      return;
    }
    viewer.removeAttribute("src");
    viewer.srcdoc = `<body style="margin:0;display:grid;place-items:center;height:100vh;
      background:#0b1b2b;color:#dbe4ee;font:15px system-ui,sans-serif;text-align:center">
      <p>The 3D view needs the API token.<br>Set it with the <b>Token</b> button above.</p></body>`;
  }

  /** Show run `id`: its stored state and samples, then its live frames while it flies. */
  async open(id) {
    this.close();
    this.id = id;
    this.events = [];
    this.positions = 0;
    this.charts.forEach((c) => c.clear());
    fill(this.root.querySelector("#events"));
    fill(this.root.querySelector("#run-summary"));
    this.showViewer(id);
    this.setDownloads(id);
    this.mavlink.follow(id);
    let run;
    try {
      run = await get(`/runs/${id}`);
    } catch (e) {
      toast(e.message, "error");
      return;
    }
    this.setRun(run);
    this.addEvents(run.events);
    this.dispatchEvent(new CustomEvent("mission", { detail: { mission: run.mission } }));
    if (FINISHED.has(run.status)) {
      this.finish();
    } else {
      await this.backfill(id);
      this.connect(id);
    }
  }

  close() {
    this.mavlink.stop();
    if (this.socket) {
      this.socket.onclose = null;
      this.socket.close();
      this.socket = null;
    }
  }

  /** The samples stored so far, merged with those streamed: a run opened late shows its
   * whole history, and a run flown faster than the stream's rate has no gaps once done. */
  async backfill(id) {
    let cols;
    try {
      cols = (await get(`/runs/${id}/telemetry`)).columns;
    } catch {
      return; // a run that has not written a sample yet has none to show
    }
    const t = (cols.t_s || []).map(Number);
    for (const c of this.charts) c.merge(t, cols[c.column] || []);
    if (this.positions === 0) {
      for (let i = 0; i < t.length; i++) this.position(cols.north_m?.[i], cols.east_m?.[i], cols.yaw_deg?.[i]);
    }
    this.queueDraw();
  }

  connect(id) {
    const ws = new WebSocket(streamUrl(id, 10));
    this.socket = ws;
    this.setLink("live");
    // a connection sends the run's events from the first on: skip those already shown
    let streamed = 0;
    ws.onmessage = (msg) => {
      const frame = JSON.parse(msg.data);
      this.addRow(frame);
      const events = frame.events || [];
      this.addEvents(events.slice(Math.max(0, this.events.length - streamed)));
      streamed += events.length;
      this.setRun({ ...this.run, status: frame.status, progress: frame.progress, sim_time_s: frame.t_s });
      this.queueDraw();
    };
    ws.onclose = (ev) => {
      this.socket = null;
      if (ev.code === 4401) toast("The stream needs the API token: set it with the key button", "error");
      this.finish();
    };
  }

  /** The final state, with its summary (the last frame carries no summary). */
  async finish() {
    this.setLink("ended");
    try {
      const run = await get(`/runs/${this.id}`);
      this.setRun(run);
      this.addEvents(run.events.slice(this.events.length));
      if (FINISHED.has(run.status)) await this.backfill(run.id);
      if (!FINISHED.has(run.status)) {
        setTimeout(() => this.id === run.id && !this.socket && this.connect(run.id), 1000);
      }
    } catch (e) {
      toast(e.message, "error");
    }
  }

  addRow(row) {
    if (row.t_s === undefined) return;
    for (const c of this.charts) c.push(Number(row.t_s), row[c.column]);
    this.position(row.north_m, row.east_m, row.yaw_deg);
  }

  position(north, east, yawDeg) {
    if (north === undefined || north === null) return;
    this.positions += 1;
    this.dispatchEvent(new CustomEvent("position", {
      detail: { ne: [Number(north), Number(east)], yawDeg: Number(yawDeg) || 0 },
    }));
  }

  queueDraw() {
    if (this.drawQueued) return;
    this.drawQueued = true;
    requestAnimationFrame(() => {
      this.drawQueued = false;
      this.charts.forEach((c) => c.draw());
    });
  }

  addEvents(events) {
    const log = this.root.querySelector("#events");
    for (const e of events) {
      this.events.push(e);
      const kind = String(e.kind || "event");
      log.prepend(el("li", { class: `event ${kind}` },
        el("span", { class: "t" }, duration(e.t_s)), el("span", { class: "kind" }, kind),
        el("span", { class: "msg" }, e.message || "")));
      if (TOASTED.has(kind) && this.socket) toast(`${kind}: ${e.message}`);
    }
    this.root.querySelector("#event-count").textContent = `${this.events.length}`;
  }

  setRun(run) {
    this.run = run;
    const pct = Math.max(0, Math.min(1, run.progress || 0));
    const bar = this.root.querySelector("#run-progress");
    bar.value = pct;
    bar.textContent = percent(pct);
    this.root.querySelector("#run-progress-text").textContent =
      `${percent(pct)} · sim ${duration(run.sim_time_s)}`;
    const status = this.root.querySelector("#run-status");
    status.textContent = run.status;
    status.className = `badge status-${run.status}`;
    this.root.querySelector("#run-title").textContent = `Run ${run.id} · ${run.mission?.name ?? ""}`;
    if (run.reason) status.title = run.reason;
    const done = FINISHED.has(run.status);
    this.root.querySelector("#run-pause").textContent = run.status === "paused" ? "Resume" : "Pause";
    for (const id of ["#run-pause", "#run-stop", "#run-speed"]) this.root.querySelector(id).disabled = done;
    if (run.speed !== undefined) this.speed.value = String(run.speed);
    if (run.summary) this.showSummary(run);
  }

  showSummary(run) {
    const s = run.summary;
    const items = [
      ["Status", run.status + (run.reason ? ` — ${run.reason}` : "")],
      ["Sim time", duration(run.sim_time_s)],
      ["Distance", distance(s.distance_m)],
      ["Energy", energy(s.energy_j)],
      ["Battery at end", percent(s.battery_soc)],
      ["Max depth", s.max_depth_m !== undefined ? `${Number(s.max_depth_m).toFixed(1)} m` : "–"],
      ["Dives", s.dives ?? "–"],
      ["Waypoints", s.waypoints_reached ?? "–"],
    ];
    fill(this.root.querySelector("#run-summary"), el("dl", { class: "limits" },
      items.map(([k, v]) => [el("dt", {}, k), el("dd", {}, v)])));
  }

  setLink(state) {
    const node = this.root.querySelector("#run-link");
    node.textContent = state === "live" ? "● live" : "○ not streaming";
    node.className = state === "live" ? "live" : "muted";
  }

  setDownloads(id) {
    const links = [
      ["Telemetry CSV", "telemetry.csv"],
      ["Full-rate CSV", "trajectory.csv"],
      ["NetCDF", "telemetry.nc"],
      ["Telemetry JSON", "telemetry.json"],
    ].map(([t, file]) => [t, fileUrl(`/runs/${id}/${file}`), `/runs/${id}/${file}`]);
    fill(
      this.root.querySelector("#run-downloads"),
      ...links.map(([t, href, path]) => el("a", {
        class: "button", href, download: "",
        // through fetch, so that the token goes too when reads need it
        onclick: (ev) => {
          ev.preventDefault();
          downloadFile(path).catch((e) => toast(`${t}: ${e.message}`, "error"));
        },
      }, t)));
  }

  async control(action, body = {}) {
    try {
      this.setRun({ ...this.run, ...(await post(`/runs/${this.id}/${action}`, body)) });
    } catch (e) {
      toast(e instanceof ApiError ? e.problem.detail : String(e), "error");
    }
  }
}

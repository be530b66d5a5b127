// MAVLink endpoints (GET/POST /mavlink/vehicles): where a ground station such as QGroundControl
// finds the simulated glider of a mission or of a live run — UDP host:port, system id, identity.

import { ApiError, get, post } from "./api.js";
import { el, fill, toast } from "./ui.js";

const FOLLOW_EVERY_MS = 3000;

/** The gateway's vehicles, or null when the server runs without the gateway (404). */
export async function mavlinkVehicles() {
  try {
    return await get("/mavlink/vehicles");
  } catch (e) {
    if (e instanceof ApiError && e.status === 404) return null;
    throw e;
  }
}

/** The address a ground station sends to: a gateway bound to every interface is reached at the
 * host the page came from. */
function endpoint(host, port) {
  const shown = host === "0.0.0.0" || host === "::" ? location.hostname : host;
  return `udp ${shown}:${port}`;
}

const IDENTITY = { ardupilot: "ArduPilot (ArduSub)", px4: "PX4" };

/** The facts of one vehicle as a definition list. */
export function vehicleFacts(host, v) {
  const items = [
    ["Endpoint", el("code", { class: "mavlink-port", dataset: { port: v.port } }, endpoint(host, v.port))],
    ["System id", String(v.system_id)],
    ["Autopilot", IDENTITY[v.autopilot] || v.autopilot],
    ["State", `${v.armed ? "armed" : "disarmed"} · ${v.mode}${v.signed ? " · signed" : ""}`],
    ["Ground stations", v.peers.length ? v.peers.join(", ") : "none connected"],
    ["Packets", `${v.received} in · ${v.sent} out`],
  ];
  return el("dl", { class: "limits mavlink", dataset: { systemId: v.system_id } },
    items.map(([k, value]) => [el("dt", {}, k), el("dd", {}, value)]));
}

/** The MAVLink vehicle that follows one run in the monitor; refreshed while the run flies. */
export class RunMavlink {
  constructor(node) {
    this.node = node;
    this.timer = null;
  }

  follow(runId) {
    this.stop();
    this.runId = runId;
    fill(this.node, el("p", { class: "hint" }, "looking for the run's MAVLink vehicle…"));
    this.refresh();
    this.timer = setInterval(() => this.refresh(), FOLLOW_EVERY_MS);
  }

  stop() {
    clearInterval(this.timer);
    this.timer = null;
  }

  async refresh() {
    const runId = this.runId;
    let list;
    try {
      list = await mavlinkVehicles();
    } catch {
      return; // the next refresh tries again
    }
    if (runId !== this.runId) return;
    if (list === null) {
      this.stop();
      fill(this.node, el("p", { class: "hint" }, "the server runs without the MAVLink gateway"));
      return;
    }
    const v = list.items.find((item) => item.run_id === runId)
      || list.items.find((item) => item.last_run_id === runId);
    fill(this.node, v
      ? vehicleFacts(list.host, v)
      : el("p", { class: "hint" }, "no MAVLink vehicle follows this run"));
  }
}

/** The planner's MAVLink menu: the endpoints of the saved mission, and a button opening one. */
export class MissionMavlink {
  constructor(menu, draft) {
    this.menu = menu;
    this.body = menu.querySelector(".menu-items");
    this.draft = draft;
    menu.addEventListener("toggle", () => menu.open && this.refresh());
  }

  async refresh() {
    const id = this.draft.id;
    if (!id) {
      fill(this.body, el("p", { class: "hint" }, "Save the mission first: a MAVLink vehicle flies a stored mission."));
      return;
    }
    let list;
    try {
      list = await mavlinkVehicles();
    } catch (e) {
      fill(this.body, el("p", { class: "problem-detail" }, e.message));
      return;
    }
    if (list === null) {
      fill(this.body, el("p", { class: "hint" }, "The server runs without the MAVLink gateway."));
      return;
    }
    const mine = list.items.filter((v) => v.mission_id === id);
    fill(this.body,
      el("h3", {}, `MAVLink · mission ${id}`),
      mine.length
        ? mine.map((v) => vehicleFacts(list.host, v))
        : el("p", { class: "hint" }, "No endpoint for this mission yet."),
      el("p", { class: "hint" }, "Point QGroundControl at the endpoint: Comm Links → UDP, server host:port."),
      el("button", { class: "primary", id: "mavlink-open", onclick: () => this.open() }, "Open an endpoint"));
  }

  async open() {
    try {
      const v = await post("/mavlink/vehicles", { mission_id: this.draft.id });
      toast(`MAVLink vehicle ${v.system_id} on UDP port ${v.port}`);
    } catch (e) {
      toast(`No MAVLink endpoint: ${e instanceof ApiError ? e.problem.detail : e}`, "error");
    }
    await this.refresh();
  }
}

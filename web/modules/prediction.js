// The predictions of the draft (POST /missions/plan: nothing is stored) refreshed after every
// edit — debounced, the request in flight aborted by a newer one, progress shown meanwhile.

import { ApiError, post } from "./api.js";
import { distance, duration, el, energy, fill, percent } from "./ui.js";

const DEBOUNCE_MS = 300;

/** A planner reason "behaviours[1].waypoints[0]: …" as an issue of that path. */
function reasonIssue(reason) {
  const m = reason.match(/^(behaviours\[\d+\][^\s:]*)\s*:\s*(.*)$/);
  return m ? { path: m[1], value: null, reason: m[2] } : null;
}

export class Prediction extends EventTarget {
  constructor(panel, draft) {
    super();
    this.panel = panel;
    this.draft = draft;
    this.timer = null;
    this.controller = null;
    this.seq = 0;
    this.plan = null;
    this.issues = [];
  }

  /** Ask again soon (every edit calls this; only the last of a burst is sent). */
  schedule() {
    clearTimeout(this.timer);
    this.panel.classList.add("busy");
    this.timer = setTimeout(() => this.refresh(), DEBOUNCE_MS);
  }

  async refresh() {
    clearTimeout(this.timer);
    this.controller?.abort();
    const seq = ++this.seq;
    if (!this.draft.hasWaypoints()) {
      this.show(null, [], "Click on the plan to add waypoints: the prediction follows every change.");
      return;
    }
    this.controller = new AbortController();
    this.panel.classList.add("busy");
    try {
      const plan = await post("/missions/plan", this.draft.doc, { signal: this.controller.signal });
      if (seq !== this.seq) return;
      this.show(plan, plan.fits ? [] : plan.reasons.map(reasonIssue).filter(Boolean));
    } catch (e) {
      if (e.name === "AbortError" || seq !== this.seq) return;
      if (e instanceof ApiError && e.issues.length) this.show(null, e.issues, e.problem.title);
      else this.show(null, [], e.message || String(e), true);
    }
  }

  show(plan, issues, message = "", failed = false) {
    this.panel.classList.remove("busy");
    this.plan = plan;
    this.issues = issues;
    const body = this.panel.querySelector(".body");
    if (!plan) {
      fill(
        body,
        el("div", { class: `badge ${issues.length || failed ? "bad" : "idle"}` }, issues.length ? "Invalid" : failed ? "Error" : "Waiting"),
        message ? el("p", { class: issues.length || failed ? "problem-detail" : "hint" }, message) : null,
        el("ul", { class: "issues", id: "unplaced-issues" }));
    } else {
      this.showPlan(body, plan);
    }
    // after the panel is built: listeners place the issues, some of them in it
    this.dispatchEvent(new CustomEvent("result", { detail: { plan, issues } }));
  }

  showPlan(body, plan) {
    const d = this.draft.doc;
    const cards = [
      ["Duration", duration(plan.duration_s)],
      ["Distance", distance(plan.distance_m)],
      ["Energy", energy(plan.energy_used_j)],
      ["Battery at end", percent(plan.battery_end_fraction)],
      ["Yos", plan.yos],
      ["Surfacings", plan.surfacings],
    ];
    const etaRows = plan.waypoints.map((w) => {
      const beh = d.behaviours[w.behaviour];
      const name = beh?.waypoints?.[w.waypoint]?.name;
      return el("tr", {}, el("td", {}, `${w.waypoint + 1}${name ? ` ${name}` : ""}`),
        el("td", { class: "muted" }, `b${w.behaviour + 1}`),
        el("td", {}, duration(w.eta_s)));
    });
    const legRows = plan.legs.map((leg) => el("tr", { title: (leg.notes || []).join("; ") },
      el("td", {}, leg.kind), el("td", {}, distance(leg.distance_m)), el("td", {}, duration(leg.duration_s, true)),
      el("td", {}, energy(leg.energy_j)),
      el("td", {}, leg.ground_speed_mps ? `${leg.ground_speed_mps.toFixed(2)}` : "–")));
    const consumers = Object.entries(plan.energy_by_consumer_j || {}).filter(([, j]) => j > 0)
      .map(([k, j]) => el("li", {}, el("span", {}, k.replace(/_/g, " ")), el("span", {}, energy(j))));
    fill(
      body,
      el("div", { class: `badge ${plan.fits ? "ok" : "bad"}` }, plan.fits ? "Fits" : "Does not fit"),
      el("div", { class: "cards" }, cards.map(([k, v]) => el("div", { class: "card" },
        el("div", { class: "k" }, k), el("div", { class: "v", dataset: { metric: k } }, v)))),
      plan.reasons.length ? el("ul", { class: "reasons" }, plan.reasons.map((r) => el("li", {}, r))) : null,
      el("ul", { class: "issues", id: "unplaced-issues" }),
      etaRows.length ? el("h3", {}, "ETA per waypoint") : null,
      etaRows.length ? el("table", { class: "eta-table" }, el("tbody", {}, etaRows)) : null,
      legRows.length ? el("h3", {}, "Legs") : null,
      legRows.length ? el("table", { class: "legs-table" },
        el("thead", {}, el("tr", {}, ["kind", "dist", "time", "energy", "m/s"].map((h) => el("th", {}, h)))),
        el("tbody", {}, legRows)) : null,
      consumers.length ? el("h3", {}, "Energy by consumer") : null,
      consumers.length ? el("ul", { class: "consumers" }, consumers) : null,
      plan.warnings.length ? el("h3", {}, "Warnings") : null,
      plan.warnings.length ? el("ul", { class: "warnings" }, plan.warnings.map((w) => el("li", {}, w))) : null);
  }

  /** Every issue listed in the panel; those no field took are marked so. */
  listIssues(issues, unplaced) {
    const list = this.panel.querySelector("#unplaced-issues");
    if (!list) return;
    fill(list, ...issues.map((i) => el("li", {
      class: unplaced.includes(i) ? "unplaced" : "placed",
      title: unplaced.includes(i) ? "" : "show the field",
      onclick: () => document.querySelector(".sidebar .has-error")?.scrollIntoView({ block: "center", behavior: "smooth" }),
    }, el("code", {}, i.path || "(mission)"), " ", i.reason)));
  }
}

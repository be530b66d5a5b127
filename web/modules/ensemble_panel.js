// The ensemble view of a saved mission: the perturbations a pilot sets, an ensemble started on
// the server (POST /ensembles), its progress polled until it ends, cancel, and its results —
// arrival per waypoint, duration, energy and dives, aborts, docking, failed members, downloads —
// and the mission's past ensembles to reopen.

import { ApiError, get, post } from "./api.js";
import { JobFollower, downloadLink, jobBar, showProgress, when } from "./batch_view.js";
import { field, section } from "./fields.js";
import { showIssues } from "./field_errors.js";
import { getPath, setPath } from "./mission_store.js";
import { Histogram, PercentileChart } from "./plots.js";
import { duration, el, energy, fill, percent, toast } from "./ui.js";

const PAGE = 500; // the API's largest page

// A spread is a normal distribution about the nominal value; the pilot gives its std.
const SPREADS = [
  ["perturbations.current.scale", "Current scale", "σ ×", 1],
  ["perturbations.current.direction_deg", "Current direction", "σ °", 0],
  ["perturbations.vehicle.drag_scale", "Drag", "σ ×", 1],
  ["perturbations.vehicle.lift_scale", "Lift", "σ ×", 1],
  ["perturbations.vehicle.mass_kg", "Mass (trim)", "σ kg", 0],
  ["perturbations.vehicle.buoyancy_rate_scale", "Engine rate", "σ ×", 1],
  ["perturbations.start.north_m", "Start north", "σ m", 0],
  ["perturbations.start.east_m", "Start east", "σ m", 0],
  ["perturbations.start.heading_deg", "Start heading", "σ °", 0],
];
const FAULT = "perturbations.faults[0]";
const FAULT_KINDS = [["leak", "leak"], ["stuck_pump", "stuck pump"], ["actuator_fault", "actuator fault"]];

/** The request body being edited, with the get/set that fields.js binds inputs to. */
class EnsembleRequest {
  constructor() {
    this.body = { members: 20, seed: 0, perturbations: {} };
  }

  get(path) {
    return getPath(this.body, path);
  }

  set(path, value) {
    const spread = SPREADS.find(([p]) => path === `${p}.std`);
    if (!spread) {
      setPath(this.body, path, value);
      return;
    }
    const [p, , , nominal] = spread;
    const mean = this.get(p)?.mean ?? nominal;
    setPath(this.body, p, value === undefined ? undefined : { dist: "normal", mean, std: value });
  }

  /** The POST body: a fault counts once it has a probability (its window defaults to the
   * first hour). */
  toJSON() {
    const body = structuredClone(this.body);
    const fault = getPath(body, FAULT);
    if (fault?.probability === undefined) {
      setPath(body, "perturbations.faults", undefined);
    } else {
      fault.kind ??= "leak";
      if (fault.t_s?.dist !== "normal") { // the form edits a window; keep a normal one adopted
        fault.t_s = { dist: "uniform", low: fault.t_s?.low ?? 0, high: fault.t_s?.high ?? 3600 };
      }
    }
    return body;
  }

  /** A copy of the perturbations of a stored ensemble, to start another like it. */
  adopt(ensemble) {
    this.body = structuredClone({ members: ensemble.members, seed: ensemble.seed, perturbations: ensemble.perturbations });
  }
}

/** The server names a distribution's branch in its paths (scale.normal.std): the page's
 * fields are named without it. */
function fieldPath(issue) {
  return { ...issue, path: (issue.path || "").replace(/\.(normal|uniform)(?=\.|$)/g, "") };
}

const seconds = (s) => duration(s, true);
const round = (v, digits = 1) => (Number.isFinite(v) ? v.toFixed(digits) : "–");

export class EnsemblePanel {
  /** `save()` stores the draft first when it has edits, and says whether that worked. */
  constructor(root, draft, { save }) {
    this.draft = draft;
    this.save = save;
    this.form = root.querySelector("#ensemble-form");
    this.issues = []; // the last refusal's, shown until the next start
    this.results = root.querySelector("#ensemble-results");
    this.history = root.querySelector("#ensemble-history");
    this.request = new EnsembleRequest();
    this.ensemble = null;
    this.follower = null;
    this.members = { id: null, cursor: 0, items: [] }; // those fetched so far, and from where on
  }

  /** Show the panel for the draft's mission, and ensemble `ensembleId` if given. */
  async open(ensembleId = null) {
    this.renderForm();
    this.refreshHistory();
    if (ensembleId) await this.show(ensembleId);
    else if (!this.ensemble || this.ensemble.mission_id !== this.draft.id) this.clearResults();
  }

  close() {
    this.follower?.stop();
    this.follower = null;
  }

  renderForm() {
    const r = this.request;
    const spread = ([path, label, unit]) =>
      field(r, { path: `${path}.std`, label, unit, placeholder: "none", help: `${path}: normal, this std` });
    const saved = this.draft.id
      ? `${this.draft.doc.name || "untitled"} · #${this.draft.id} r${this.draft.revision}${this.draft.dirty ? " · edited (saved on start)" : ""}`
      : "not saved yet (saved on start)";
    fill(this.form,
      el("h2", {}, "Ensemble"),
      el("p", { class: "hint" }, `Mission: ${saved}`),
      el("div", { class: "grid2" },
        field(r, { path: "members", label: "Members", step: "1" }),
        field(r, { path: "seed", label: "Seed", step: "1" })),
      section("Current", "perturbations.current",
        el("div", { class: "grid2" }, SPREADS.slice(0, 2).map(spread),
          field(r, { path: "perturbations.current.layer_noise_mps", label: "Layer noise", unit: "σ m/s", placeholder: "0" }))),
      section("Vehicle", "perturbations.vehicle", el("div", { class: "grid2" }, SPREADS.slice(2, 6).map(spread))),
      section("Start", "perturbations.start", el("div", { class: "grid2" }, SPREADS.slice(6).map(spread))),
      section("Fault", FAULT,
        el("div", { class: "grid2" },
          field(r, { path: `${FAULT}.kind`, label: "Kind", kind: "select", options: FAULT_KINDS, default: "leak" }),
          field(r, { path: `${FAULT}.probability`, label: "Probability", unit: "0–1", placeholder: "none" })),
        el("div", { class: "grid2", dataset: { path: `${FAULT}.t_s` } },
          field(r, { path: `${FAULT}.t_s.low`, label: "Between", unit: "s", placeholder: "0" }),
          field(r, { path: `${FAULT}.t_s.high`, label: "and", unit: "s", placeholder: "3600" }),
          el("div", { class: "field-error", role: "alert" }))),
      el("p", { class: "hint" }, "A spread is a normal distribution about the nominal value; empty: not varied."),
      el("div", { class: "field-error", role: "alert", dataset: { path: "" } }),
      el("button", { class: "primary", id: "ensemble-start", onclick: () => this.start() }, "Start ensemble"));
    this.placeIssues(); // a redraw (the mission saved or reloaded meanwhile) keeps them
  }

  /** The last refusal's issues next to their fields, the rest in the general slot. */
  placeIssues() {
    const unplaced = showIssues(this.form, this.issues);
    const general = this.form.querySelector('.field-error[data-path=""]');
    general.textContent = unplaced.map((i) => `${i.path}: ${i.reason}`).join("; ");
  }

  async start() {
    const button = this.form.querySelector("#ensemble-start");
    button.disabled = true;
    try {
      if ((this.draft.dirty || !this.draft.id) && !(await this.save())) return;
      this.issues = [];
      this.placeIssues();
      const ensemble = await post("/ensembles", { mission_id: this.draft.id, ...this.request.toJSON() });
      toast(`Ensemble ${ensemble.id} started: ${ensemble.members} members`);
      history.replaceState(null, "", `#ensemble=${this.draft.id}&id=${ensemble.id}`);
      this.refreshHistory();
      await this.show(ensemble.id);
    } catch (e) {
      if (e instanceof ApiError && e.issues.length) {
        this.issues = e.issues.map(fieldPath);
        this.placeIssues();
        toast(`Not started: ${e.issues.length} value(s) to fix, marked in the form`, "error");
      } else {
        toast(`Not started: ${e instanceof ApiError ? e.problem.detail : e}`, "error");
      }
    } finally {
      button.disabled = false;
    }
  }

  /** Follow ensemble `id`: progress until it ends, then its results. */
  async show(id) {
    this.close();
    let ensemble;
    try {
      ensemble = await get(`/ensembles/${id}`);
    } catch (e) {
      toast(`Ensemble ${id}: ${e.message}`, "error");
      return;
    }
    this.ensemble = ensemble;
    this.renderShell(ensemble);
    this.follower = new JobFollower(`/ensembles/${id}`, `Ensemble ${id}`, {
      status: (e) => {
        this.ensemble = e;
        this.setProgress(e);
      },
      results: () => this.loadResults(id),
      ended: () => this.refreshHistory(),
    });
    await this.follower.start();
  }

  clearResults() {
    this.close();
    this.ensemble = null;
    fill(this.results, el("p", { class: "hint empty" }, "Start an ensemble, or open one of the mission's past ensembles."));
  }

  renderShell(e) {
    const downloads = ["members.csv", "ensemble.nc"].map((file) => downloadLink(`/ensembles/${e.id}/${file}`, file, file));
    fill(this.results,
      jobBar("ensemble", `Ensemble ${e.id} · ${e.mission_name}`, () => this.cancel(), downloads),
      el("div", { class: "ensemble-body", id: "ensemble-summary" }));
    this.setProgress(e);
  }

  setProgress(e) {
    showProgress(this.results, "ensemble", e);
  }

  async cancel() {
    try {
      this.setProgress(await post(`/ensembles/${this.ensemble.id}/cancel`, {}));
      toast(`Ensemble ${this.ensemble.id} cancelled`);
    } catch (e) {
      toast(e instanceof ApiError ? e.problem.detail : String(e), "error");
    }
  }

  /** All the finished members (their values feed the histograms): only those finished since
   * the last call are fetched. */
  async finishedMembers(id) {
    if (this.members.id !== id) this.members = { id, cursor: 0, items: [] };
    const known = this.members;
    for (;;) {
      const page = await get(`/ensembles/${id}/members`, { query: { since: known.cursor, limit: PAGE, track: false } });
      known.items.push(...page.items);
      known.cursor = page.cursor;
      if (page.items.length < PAGE) return known.items;
    }
  }

  async loadResults(id) {
    const [{ summary }, members] = await Promise.all([
      get(`/ensembles/${id}/results`, { query: { corridors: false } }), this.finishedMembers(id)]);
    if (this.ensemble?.id !== id) return;
    this.renderResults(summary, members);
  }

  renderResults(s, members) {
    const flown = members.filter((m) => m.status !== "error");
    const cards = [
      ["Flown", `${s.flown} of ${s.members}`],
      ["Abort rate", percent(s.abort_rate)],
      ["Duration p50", duration(s.duration_s?.p50)],
      ["Energy p50", energy(s.energy_j?.p50)],
      ["Dives p50", round(s.dives?.p50, 0)],
      ["Dock success", s.dock?.members ? `${percent(s.dock.success_rate)} of ${s.dock.members}` : "no docking"],
    ];
    const arrivals = (s.arrival_s || []).map((a) => ({ ...a, label: `WP ${a.waypoint + 1}` }));
    const spreadRow = (label, st, fmt) => el("tr", {},
      el("td", {}, label), ["p5", "p50", "p95"].map((k) => el("td", {}, fmt(st?.[k]))),
      el("td", {}, fmt(st?.mean)), el("td", {}, fmt(st?.std)));
    const histograms = [
      new Histogram({ title: "Duration", values: flown.map((m) => m.duration_s), stats: s.duration_s, format: seconds }),
      new Histogram({ title: "Energy", unit: "kJ", values: flown.map((m) => m.energy_j / 1e3),
        stats: scaled(s.energy_j, 1e-3), format: (v) => v.toFixed(v < 10 ? 1 : 0), colour: "#00897b" }),
      new Histogram({ title: "Dives", unit: "", values: flown.map((m) => m.dives), stats: s.dives,
        format: (v) => v.toFixed(0), colour: "#6a1b9a", integer: true }),
    ];
    fill(this.results.querySelector("#ensemble-summary"),
      el("div", { class: "cards ensemble-cards" }, cards.map(([k, v]) => el("div", { class: "card" },
        el("div", { class: "k" }, k), el("div", { class: "v", dataset: { metric: k } }, v)))),
      el("div", { class: "ensemble-grid" },
        el("section", {},
          el("h3", {}, "Arrival per waypoint"),
          arrivals.length ? [
            el("table", { class: "arrival-table" },
              el("tr", {}, ["", "reached", "p5", "p50", "p95"].map((h) => el("th", {}, h))),
              arrivals.map((a) => el("tr", { dataset: { waypoint: a.waypoint } },
                el("td", {}, a.label), el("td", {}, `${a.reached} / ${s.flown}`),
                ["p5", "p50", "p95"].map((k) => el("td", {}, seconds(a[k])))))),
            new PercentileChart({ title: "Arrival time", unit: "p5–p95, box p25–p75, tick p50", rows: arrivals, format: seconds }).node,
          ] : el("p", { class: "hint" }, s.flown ? "the mission has no waypoints" : "no members finished yet"),
          el("h3", {}, "Spread"),
          el("table", { class: "spread-table" },
            el("tr", {}, ["", "p5", "p50", "p95", "mean", "std"].map((h) => el("th", {}, h))),
            spreadRow("Duration", s.duration_s, seconds),
            spreadRow("Energy", s.energy_j, energy),
            spreadRow("Dives", s.dives, (v) => round(v, 1)),
            spreadRow("Distance", scaled(s.distance_m, 1e-3), (v) => (Number.isFinite(v) ? `${v.toFixed(2)} km` : "–")),
            s.dock?.members ? spreadRow("Dock attempts", s.dock.attempts, (v) => round(v, 1)) : null),
          el("h3", {}, "Aborts"),
          Object.keys(s.abort_reasons || {}).length
            ? el("ul", { class: "reasons abort-reasons" }, Object.entries(s.abort_reasons)
              .sort((a, b) => b[1] - a[1]).map(([reason, n]) => el("li", {}, `${n} × ${reason}`)))
            : el("p", { class: "hint" }, "none"),
          el("h3", {}, `Failed members ${s.errors?.length ?? 0}`),
          s.errors?.length
            ? el("ul", { class: "reasons failed-members" }, s.errors.map((f) => el("li", {}, `member ${f.index} (seed ${f.seed}): ${f.error}`)))
            : el("p", { class: "hint" }, "none")),
        el("section", { class: "ensemble-plots" }, histograms.map((h) => h.node))));
  }

  async refreshHistory() {
    const id = this.draft.id;
    if (!id) {
      fill(this.history, el("h2", {}, "Past ensembles"), el("p", { class: "hint" }, "the mission is not saved yet"));
      return;
    }
    const mine = [];
    try {
      for (let offset = 0, total = 1; offset < total; offset += PAGE) {
        const page = await get("/ensembles", { query: { limit: PAGE, offset, mission_id: id } });
        mine.push(...page.items);
        total = page.total;
      }
      mine.reverse(); // newest first
    } catch (e) {
      fill(this.history, el("h2", {}, "Past ensembles"), el("p", { class: "problem-detail" }, e.message));
      return;
    }
    fill(this.history, el("h2", {}, "Past ensembles"),
      mine.length
        ? el("table", { class: "ensembles" },
          el("tr", {}, ["#", "status", "members", "started"].map((h) => el("th", {}, h))),
          mine.map((e) => el("tr", { class: e.id === this.ensemble?.id ? "selected" : "", dataset: { ensemble: e.id } },
            el("td", {}, el("button", { class: "link", onclick: () => this.reopen(e) }, `${e.id}`)),
            el("td", {}, el("span", { class: `badge status-${e.status}` }, e.status)),
            el("td", {}, `${e.done}/${e.members}`),
            el("td", { title: e.created_at }, when(e.created_at)))))
        : el("p", { class: "hint" }, "none yet for this mission"));
  }

  /** Open a past ensemble, and take its settings into the form. */
  async reopen(e) {
    this.request.adopt(e);
    this.renderForm();
    history.replaceState(null, "", `#ensemble=${this.draft.id}&id=${e.id}`);
    await this.show(e.id);
    this.refreshHistory();
  }
}

/** Statistics in another unit (J → kJ, m → km). */
function scaled(st, k) {
  if (!st) return st;
  return Object.fromEntries(Object.entries(st).map(([key, v]) => [key, key === "n" || !Number.isFinite(v) ? v : v * k]));
}


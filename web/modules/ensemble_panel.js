// The ensemble view of a saved mission: the perturbations a pilot sets, an ensemble started on
// the server (POST /ensembles), its progress polled until it ends, cancel, and its results —
// arrival per waypoint, duration, energy and dives, aborts, docking, failed members, downloads —
// and the mission's past ensembles to reopen.

import { ApiError, downloadFile, fileUrl, get, post } from "./api.js";
import { field, section } from "./fields.js";
import { showIssues } from "./field_errors.js";
import { getPath, setPath } from "./mission_store.js";
import { Histogram, PercentileChart } from "./plots.js";
import { duration, el, energy, fill, percent, toast } from "./ui.js";

const POLL_MS = 700;
const RESULTS_EVERY_MS = 2500; // the members' results while it runs: all of them, each time
const FINISHED = new Set(["completed", "cancelled", "failed", "interrupted"]);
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
    this.timer = null;
  }

  /** Show the panel for the draft's mission, and ensemble `ensembleId` if given. */
  async open(ensembleId = null) {
    this.renderForm();
    this.refreshHistory();
    if (ensembleId) await this.show(ensembleId);
    else if (!this.ensemble || this.ensemble.mission_id !== this.draft.id) this.clearResults();
  }

  close() {
    clearTimeout(this.timer);
    this.timer = null;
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
    await this.poll();
  }

  async poll() {
    const id = this.ensemble.id;
    try {
      const ensemble = await get(`/ensembles/${id}`);
      if (this.ensemble?.id !== id) return;
      const ended = FINISHED.has(ensemble.status);
      this.ensemble = ensemble;
      this.setProgress(ensemble);
      const stale = ensemble.done !== this.resultsDone && Date.now() - this.loadedAt > RESULTS_EVERY_MS;
      // while it runs now and then, and once more with every member in when it has ended
      if (ended ? !this.finalShown : this.resultsDone === undefined || stale) {
        this.finalShown = ended;
        this.resultsDone = ensemble.done;
        this.loadedAt = Date.now();
        await this.loadResults(id);
      }
      if (ended) {
        this.refreshHistory();
        return;
      }
    } catch (e) {
      toast(`Ensemble ${id}: ${e.message}`, "error");
    }
    if (this.ensemble?.id === id) this.timer = setTimeout(() => this.poll(), POLL_MS);
  }

  clearResults() {
    this.close();
    this.ensemble = null;
    fill(this.results, el("p", { class: "hint empty" }, "Start an ensemble, or open one of the mission's past ensembles."));
  }

  renderShell(e) {
    this.finalShown = false;
    this.resultsDone = undefined;
    const downloads = [["members.csv", "members.csv"], ["ensemble.nc", "ensemble.nc"]].map(([label, file]) => {
      const path = `/ensembles/${e.id}/${file}`;
      return el("a", {
        class: "button", href: fileUrl(path), download: "", dataset: { file },
        // through fetch, so that the token goes too when reads need it
        onclick: (ev) => {
          ev.preventDefault();
          downloadFile(path).catch((err) => toast(`${label}: ${err.message}`, "error"));
        },
      }, label);
    });
    fill(this.results,
      el("div", { class: "run-bar ensemble-bar" },
        el("div", { class: "run-title" }, `Ensemble ${e.id} · ${e.mission_name}`),
        el("span", { class: "badge", id: "ensemble-status" }, e.status),
        el("div", { class: "run-progress" },
          el("progress", { id: "ensemble-progress", max: "1", value: "0" }),
          el("span", { class: "muted", id: "ensemble-progress-text" })),
        el("button", { class: "danger", id: "ensemble-cancel", onclick: () => this.cancel() }, "Cancel"),
        el("div", { class: "downloads" }, downloads)),
      el("div", { class: "ensemble-body", id: "ensemble-summary" }));
  }

  setProgress(e) {
    const bar = this.results.querySelector("#ensemble-progress");
    bar.value = e.progress;
    bar.dataset.done = e.done;
    this.results.querySelector("#ensemble-progress-text").textContent =
      `${e.done} / ${e.total} done${e.failed ? ` · ${e.failed} failed` : ""} · ${percent(e.progress)}`;
    const badge = this.results.querySelector("#ensemble-status");
    badge.textContent = e.status;
    badge.className = `badge status-${e.status}`;
    badge.title = e.reason || "";
    this.results.querySelector("#ensemble-cancel").disabled = FINISHED.has(e.status);
  }

  async cancel() {
    try {
      this.setProgress(await post(`/ensembles/${this.ensemble.id}/cancel`, {}));
      toast(`Ensemble ${this.ensemble.id} cancelled`);
    } catch (e) {
      toast(e instanceof ApiError ? e.problem.detail : String(e), "error");
    }
  }

  /** All the finished members (their values feed the histograms). */
  async members(id) {
    const out = [];
    for (let offset = 0; ; offset += PAGE) {
      const page = await get(`/ensembles/${id}/members`, { query: { limit: PAGE, offset } });
      out.push(...page.items);
      if (out.length >= page.total || !page.items.length) return out;
    }
  }

  async loadResults(id) {
    const [{ summary }, members] = await Promise.all([get(`/ensembles/${id}/results`), this.members(id)]);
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

/** A timestamp as "12-13 14:05" in the browser's time zone. */
function when(iso) {
  const d = new Date(iso);
  const two = (n) => String(n).padStart(2, "0");
  return `${two(d.getMonth() + 1)}-${two(d.getDate())} ${two(d.getHours())}:${two(d.getMinutes())}`;
}

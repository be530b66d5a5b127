// The sweeps view: a sweep spec (one of the server's bundled seed studies, or pasted YAML or
// JSON) checked and started on the server (POST /sweeps/check, POST /sweeps), its progress
// followed until it ends (only the points finished since the last look are fetched), cancel, and
// its points — a table, one output drawn against one swept parameter, the spec's PNG figures,
// the CSV — and the stored sweeps to reopen, their spec back in the text box.

import { ApiError, get, objectUrl, post, request } from "./api.js";
import { JobFollower, downloadLink, jobBar, showProgress, when } from "./batch_view.js";
import { XYChart } from "./plots.js";
import { el, fill, toast } from "./ui.js";

const PAGE = 500; // the API's largest page
const TABLE_ROWS = 1000; // more is for the CSV

/** A number short enough for a table cell; anything else as it is. */
function cell(v) {
  if (v === null || v === undefined) return "";
  if (typeof v !== "number") return String(v);
  return Number.isInteger(v) ? String(v) : String(Number(v.toPrecision(5)));
}

/** An issue's value when it says something (not the whole spec echoed back). */
function shownValue(v) {
  if (v === null || v === undefined) return "";
  const text = typeof v === "object" ? JSON.stringify(v) : String(v);
  return text.length <= 80 ? text : "";
}

export class SweepPanel {
  constructor(root) {
    this.form = root.querySelector("#sweep-form");
    this.results = root.querySelector("#sweep-results");
    this.history = root.querySelector("#sweep-history");
    this.examples = [];
    this.sweep = null;
    this.follower = null;
    this.points = [];
    this.cursor = null; // where the next results call takes up (null: fetch them all)
    this.choice = null; // the plot's x, y and series for the open sweep
    this.figureUrls = [];
    this.renderForm();
  }

  /** Show the view, and sweep `sweepId` if given. */
  async open(sweepId = null) {
    if (!this.examples.length) this.loadExamples();
    this.refreshHistory();
    if (sweepId) await this.reopen(sweepId);
    else if (!this.sweep) this.clearResults();
  }

  close() {
    this.follower?.stop();
    this.follower = null;
  }

  renderForm() {
    this.picker = el("select", { id: "sweep-example", "aria-label": "bundled sweep" },
      el("option", { value: "" }, "loading…"));
    this.text = el("textarea", {
      id: "sweep-spec", spellcheck: "false", "aria-label": "sweep spec (YAML or JSON)",
      placeholder: "schema: glidestation.sweep/1\nname: …\nevaluate: steady_glide\nvehicle: hsug\ngrid:\n  pitch_deg: [-20, -30]\noutputs: [speed_mps]",
    });
    this.checked = el("p", { class: "hint", id: "sweep-checked" });
    this.issueList = el("ul", { class: "issues", id: "sweep-issues", role: "alert" });
    fill(this.form,
      el("h2", {}, "Sweep"),
      el("p", { class: "hint" }, "A grid or a list over vehicle, mission and operating parameters (glidestation.sweep/1)."),
      el("div", { class: "field" },
        el("label", { for: "sweep-example" }, "Seed studies"),
        el("div", { class: "control" }, this.picker,
          el("button", { id: "sweep-load", onclick: () => this.loadExample() }, "Load"))),
      el("div", { class: "field", dataset: { path: "spec" } },
        el("label", { for: "sweep-spec" }, "Spec (YAML or JSON)"), this.text),
      this.issueList,
      this.checked,
      el("div", { class: "form-buttons" },
        el("button", { id: "sweep-check", onclick: () => this.check() }, "Check"),
        el("button", { class: "primary", id: "sweep-start", onclick: () => this.start() }, "Start sweep")));
  }

  async loadExamples() {
    try {
      this.examples = (await get("/sweeps/examples")).items;
    } catch (e) {
      fill(this.picker, el("option", { value: "" }, "none"));
      toast(`Seed studies: ${e.message}`, "error");
      return;
    }
    fill(this.picker, this.examples.map((x) =>
      el("option", { value: x.file }, `${x.name} · ${x.points} points`)));
  }

  loadExample() {
    const example = this.examples.find((x) => x.file === this.picker.value);
    if (!example) return;
    this.text.value = example.text;
    this.showIssues([]);
    this.checked.textContent = `${example.title || example.name}: ${example.points} points of ${example.evaluate}`;
  }

  showIssues(issues) {
    this.form.querySelector('[data-path="spec"]').classList.toggle("has-error", issues.length > 0);
    fill(this.issueList, issues.map((i) => {
      const value = shownValue(i.value);
      return el("li", { dataset: { path: i.path } },
        el("code", {}, i.path || "(spec)"), `: ${i.reason}`, value ? ` (got ${value})` : "");
    }));
  }

  /** The spec as the server reads it, or null after showing why not. */
  async checkedSpec() {
    this.checked.textContent = "";
    if (!this.text.value.trim()) {
      this.showIssues([{ path: "spec", reason: "paste a sweep spec or load a seed study" }]);
      return null;
    }
    try {
      const check = await request("POST", "/sweeps/check", { text: this.text.value });
      this.showIssues([]);
      this.checked.textContent = `${check.name}: ${check.points} points of ${check.evaluate} → ${check.outputs.join(", ")}`;
      return check;
    } catch (e) {
      this.refused(e);
      return null;
    }
  }

  refused(e) {
    if (e instanceof ApiError && e.issues.length) {
      this.showIssues(e.issues);
      toast(`Not started: the spec has ${e.issues.length} issue(s), listed under it`, "error");
    } else {
      this.showIssues([{ path: "", reason: e instanceof ApiError ? e.problem.detail : String(e) }]);
    }
  }

  async check() {
    await this.checkedSpec();
  }

  async start() {
    const button = this.form.querySelector("#sweep-start");
    button.disabled = true;
    try {
      const check = await this.checkedSpec();
      if (!check) return;
      const sweep = await post("/sweeps", { spec: check.spec });
      toast(`Sweep ${sweep.id} started: ${sweep.total} points`);
      history.replaceState(null, "", `#sweeps=${sweep.id}`);
      this.refreshHistory();
      await this.show(sweep.id);
    } catch (e) {
      this.refused(e);
    } finally {
      button.disabled = false;
    }
  }

  /** Follow sweep `id`: progress until it ends, then its points. */
  async show(id) {
    this.close();
    let sweep;
    try {
      sweep = await get(`/sweeps/${id}`);
    } catch (e) {
      toast(`Sweep ${id}: ${e.message}`, "error");
      return;
    }
    this.sweep = sweep;
    this.points = [];
    this.cursor = null;
    this.choice = defaultChoice(sweep);
    this.renderShell(sweep);
    this.follower = new JobFollower(`/sweeps/${id}`, `Sweep ${id}`, {
      status: (s) => {
        this.sweep = s;
        showProgress(this.results, "sweep", s);
      },
      results: (s) => this.loadResults(id, s),
      ended: () => this.refreshHistory(),
    });
    await this.follower.start();
  }

  clearResults() {
    this.close();
    this.sweep = null;
    fill(this.results, el("p", { class: "hint empty" }, "Start a sweep, or open a stored one."));
  }

  renderShell(s) {
    const csv = downloadLink(`/sweeps/${s.id}/results.csv`, "results.csv", "results.csv");
    this.chartBox = el("div", { class: "sweep-chart" });
    this.figures = el("div", { class: "sweep-figures" });
    this.table = el("div", { class: "sweep-table-box" });
    fill(this.results,
      jobBar("sweep", `Sweep ${s.id} · ${s.name}`, () => this.cancel(), csv),
      el("div", { class: "sweep-body" },
        el("div", { class: "plot-controls" }, this.controls(s)),
        this.chartBox,
        el("h3", {}, "Figures"), this.figures,
        el("h3", {}, "Points"), this.table));
    showProgress(this.results, "sweep", s);
    fill(this.figures, el("p", { class: "hint" }, s.plots.length ? "drawn once the sweep has ended" : "the spec declares none"));
  }

  /** Which output against which parameter, a line per value of which other one. */
  controls(s) {
    const pick = (id, label, key, options) => {
      const select = el("select", { id, onchange: () => {
        this.choice[key] = select.value;
        this.drawChart();
      } }, options.map(([v, text]) => el("option", { value: v, selected: this.choice[key] === v }, text)));
      return el("label", { class: "inline" }, label, select);
    };
    const params = s.parameters.map((p) => [p, p]);
    return [
      pick("sweep-y", "Plot", "y", s.outputs.map((o) => [o, o])),
      pick("sweep-x", "against", "x", params),
      pick("sweep-series", "a line per", "series", [["", "—"], ...params]),
    ];
  }

  async cancel() {
    try {
      showProgress(this.results, "sweep", await post(`/sweeps/${this.sweep.id}/cancel`, {}));
      toast(`Sweep ${this.sweep.id} cancelled`);
    } catch (e) {
      toast(e instanceof ApiError ? e.problem.detail : String(e), "error");
    }
  }

  /** The points finished since the last call (all of them the first time), kept by index. */
  async loadResults(id, status) {
    const added = [];
    for (;;) {
      const query = this.cursor === null ? {} : { since: this.cursor, limit: PAGE };
      const page = await get(`/sweeps/${id}/results`, { query });
      if (this.sweep?.id !== id) return;
      added.push(...page.results);
      this.cursor = page.cursor;
      if (page.cursor >= page.total) break;
    }
    if (added.length) this.points = [...this.points, ...added].sort((a, b) => a.index - b.index);
    this.drawChart();
    this.renderTable(status);
    if (status.status !== "running" && status.status !== "queued") await this.showFigures(status);
  }

  drawChart() {
    const { x, y, series } = this.choice;
    const groups = new Map();
    for (const r of this.points || []) {
      if (r.error || !(x in r.point)) continue;
      const key = series && series !== x ? cell(r.point[series]) : "";
      if (!groups.has(key)) groups.set(key, []);
      groups.get(key).push([r.point[x], r.outputs[y]]);
    }
    const lines = [...groups].map(([key, points]) => ({ label: key ? `${series} = ${key}` : y, points }));
    fill(this.chartBox, new XYChart({ title: `${y} against ${x}`, xLabel: x, series: lines }).node);
  }

  renderTable(status) {
    const s = this.sweep;
    const rows = (this.points || []).slice(0, TABLE_ROWS);
    fill(this.table,
      el("table", { class: "sweep-table", id: "sweep-table" },
        el("tr", {}, ["#", ...s.parameters, ...s.outputs, "error"].map((h) => el("th", {}, h))),
        rows.map((r) => el("tr", { dataset: { index: r.index }, class: r.error ? "failed" : "" },
          el("td", {}, r.index),
          s.parameters.map((p) => el("td", {}, cell(r.point[p]))),
          s.outputs.map((o) => el("td", { class: "value" }, cell(r.outputs[o]))),
          el("td", { class: "error" }, r.error || "")))),
      (this.points || []).length > TABLE_ROWS
        ? el("p", { class: "hint" }, `the first ${TABLE_ROWS} of ${this.points.length} points; results.csv has them all`)
        : null,
      !rows.length ? el("p", { class: "hint" }, status.done ? "" : "no points evaluated yet") : null);
  }

  async showFigures(s) {
    for (const url of this.figureUrls) URL.revokeObjectURL(url);
    this.figureUrls = [];
    if (!s.plots.length) {
      fill(this.figures, el("p", { class: "hint" }, "the spec declares none"));
      return;
    }
    const shown = [];
    for (const plot of s.plots) {
      try {
        const url = await objectUrl(`/sweeps/${s.id}/figures/${plot.file}`);
        this.figureUrls.push(url);
        shown.push(el("figure", { class: "sweep-figure" },
          el("img", { src: url, alt: plot.title || plot.file, dataset: { file: plot.file } }),
          el("figcaption", {}, plot.file)));
      } catch (e) {
        shown.push(el("p", { class: "problem-detail" }, `${plot.file}: ${e.message}`));
      }
    }
    if (this.sweep?.id === s.id) fill(this.figures, shown);
  }

  async refreshHistory() {
    const all = [];
    try {
      for (let offset = 0, total = 1; offset < total; offset += PAGE) {
        const page = await get("/sweeps", { query: { limit: PAGE, offset } });
        all.push(...page.items);
        total = page.total;
      }
      all.reverse(); // newest first
    } catch (e) {
      fill(this.history, el("h2", {}, "Sweeps"), el("p", { class: "problem-detail" }, e.message));
      return;
    }
    fill(this.history, el("h2", {}, "Sweeps"),
      all.length
        ? el("table", { class: "sweeps" },
          el("tr", {}, ["#", "name", "status", "points"].map((h) => el("th", {}, h))),
          all.map((s) => el("tr", { class: s.id === this.sweep?.id ? "selected" : "", dataset: { sweep: s.id } },
            el("td", {}, el("button", { class: "link", onclick: () => this.reopen(s.id) }, `${s.id}`)),
            el("td", { class: "name", title: `${s.name} · ${s.evaluate} · started ${when(s.created_at)}` }, s.name),
            el("td", {}, el("span", { class: `badge status-${s.status}` }, s.status)),
            el("td", {}, `${s.done}/${s.total}`))))
        : el("p", { class: "hint" }, "none yet"));
  }

  /** Sweep `id` followed, and the spec it was started with back in the text box. */
  async reopen(id) {
    history.replaceState(null, "", `#sweeps=${id}`);
    await Promise.all([this.show(id), this.loadSpec(id)]);
    this.refreshHistory();
  }

  async loadSpec(id) {
    try {
      const spec = await get(`/sweeps/${id}/spec`);
      this.text.value = JSON.stringify(spec, null, 2);
      this.showIssues([]);
      this.checked.textContent = `the spec sweep ${id} was started with`;
    } catch (e) {
      toast(`Sweep ${id} spec: ${e.message}`, "error");
    }
  }
}

/** The spec's first figure's axes, else the first output against the first parameter. */
function defaultChoice(s) {
  const plot = s.plots[0];
  if (plot) return { x: plot.x, y: plot.y[0], series: plot.series || "" };
  return { x: s.parameters[0] || "", y: s.outputs[0], series: s.parameters[1] || "" };
}

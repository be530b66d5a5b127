// Time plots of a run on canvas: one strip chart per quantity against simulated time.

import { el } from "./ui.js";

const MAX_POINTS = 20000;

function niceStep(raw) {
  const mag = 10 ** Math.floor(Math.log10(raw || 1));
  return [1, 2, 5, 10].map((k) => k * mag).find((s) => s >= raw);
}

/** The canvas sized to its box at the device's pixel ratio and cleared; null while hidden. */
function blankCanvas(c) {
  const dpr = window.devicePixelRatio || 1;
  const w = c.clientWidth;
  const h = c.clientHeight;
  if (!w || !h) return null;
  if (c.width !== Math.round(w * dpr)) c.width = Math.round(w * dpr);
  if (c.height !== Math.round(h * dpr)) c.height = Math.round(h * dpr);
  const g = c.getContext("2d");
  g.setTransform(dpr, 0, 0, dpr, 0, 0);
  g.fillStyle = "#fff";
  g.fillRect(0, 0, w, h);
  g.font = "10px system-ui, sans-serif";
  return { g, w, h };
}

export class StripChart {
  /** `invert`: larger values lower (depth); `scale` turns the column's value into the shown one. */
  constructor({ title, unit, column, invert = false, scale = 1, colour = "#0b3d91", digits = 2 }) {
    Object.assign(this, { title, unit, column, invert, scale, colour, digits });
    this.t = [];
    this.v = [];
    this.canvas = el("canvas", { class: "plot", dataset: { column } });
    this.readout = el("span", { class: "readout" }, "–");
    this.node = el("figure", { class: "chart" },
      el("figcaption", {}, el("span", {}, `${title}`), el("span", { class: "muted" }, unit), this.readout),
      this.canvas);
    new ResizeObserver(() => this.draw()).observe(this.canvas);
  }

  clear() {
    this.t = [];
    this.v = [];
    this.draw();
  }

  push(t, value) {
    if (value === null || value === undefined || !Number.isFinite(t) || !Number.isFinite(Number(value))) return;
    if (this.t.length && t < this.t.at(-1)) return; // frames arrive in time order
    this.t.push(t);
    this.v.push(Number(value) * this.scale);
    if (this.t.length > MAX_POINTS) {
      // keep every other old sample: the whole run stays, at half the density
      this.t = this.t.filter((_, i) => i % 2 === 0 || i > MAX_POINTS / 2);
      this.v = this.v.filter((_, i) => i % 2 === 0 || i > MAX_POINTS / 2);
    }
  }

  /** Add samples that may fall between those already shown (the stored series of a run). */
  merge(ts, values) {
    const pairs = this.t.map((t, i) => [t, this.v[i]]);
    ts.forEach((t, i) => {
      const v = values[i];
      if (v !== null && v !== undefined && Number.isFinite(t)) pairs.push([t, Number(v) * this.scale]);
    });
    pairs.sort((a, b) => a[0] - b[0]);
    const kept = pairs.filter((p, i) => i === 0 || p[0] > pairs[i - 1][0]);
    this.t = kept.map((p) => p[0]);
    this.v = kept.map((p) => p[1]);
  }

  draw() {
    const paper = blankCanvas(this.canvas);
    if (!paper) return;
    const { g, w, h } = paper;
    const left = 44;
    const bottom = 16;
    const pw = w - left - 8;
    const ph = h - bottom - 6;
    g.fillStyle = "#6b7785";
    if (this.v.length === 0) {
      g.fillText("waiting for frames…", left + 6, 6 + ph / 2);
      return;
    }
    let [lo, hi] = [Math.min(...this.v), Math.max(...this.v)];
    if (hi - lo < 1e-9) [lo, hi] = [lo - 1, hi + 1];
    const pad = (hi - lo) * 0.08;
    [lo, hi] = [lo - pad, hi + pad];
    const t0 = this.t[0];
    const t1 = Math.max(this.t.at(-1), t0 + 1);
    const x = (t) => left + ((t - t0) / (t1 - t0)) * pw;
    const y = (v) => (this.invert ? 6 + ((v - lo) / (hi - lo)) * ph : 6 + ((hi - v) / (hi - lo)) * ph);
    g.strokeStyle = "#e6eaef";
    g.lineWidth = 1;
    const vs = niceStep((hi - lo) / 4);
    for (let v = Math.ceil(lo / vs) * vs; v <= hi; v += vs) {
      g.beginPath();
      g.moveTo(left, Math.round(y(v)) + 0.5);
      g.lineTo(left + pw, Math.round(y(v)) + 0.5);
      g.stroke();
      const text = Math.abs(vs) < 1 ? v.toFixed(Math.min(3, Math.ceil(-Math.log10(vs)))) : v.toFixed(0);
      g.fillText(text, left - 4 - g.measureText(text).width, y(v) + 3);
    }
    const ts = niceStep((t1 - t0) / 5);
    for (let t = Math.ceil(t0 / ts) * ts; t <= t1; t += ts) {
      const text = t >= 3600 ? `${(t / 3600).toFixed(1)} h` : t >= 120 ? `${(t / 60).toFixed(0)} min` : `${t.toFixed(0)} s`;
      const tw = g.measureText(text).width;
      g.fillText(text, Math.min(w - tw - 2, Math.max(left, x(t) - tw / 2)), h - 4);
    }
    g.strokeStyle = this.colour;
    g.lineWidth = 1.5;
    g.beginPath();
    // one vertex per pixel column is all the eye sees
    const stride = Math.max(1, Math.floor(this.t.length / (pw * 2)));
    for (let i = 0; i < this.t.length; i += stride) {
      i ? g.lineTo(x(this.t[i]), y(this.v[i])) : g.moveTo(x(this.t[i]), y(this.v[i]));
    }
    g.lineTo(x(this.t.at(-1)), y(this.v.at(-1)));
    g.stroke();
    this.readout.textContent = this.v.at(-1).toFixed(this.digits);
  }
}

export const RUN_CHARTS = () => [
  new StripChart({ title: "Depth", unit: "m", column: "depth_m", invert: true, digits: 1 }),
  new StripChart({ title: "Pitch", unit: "°", column: "pitch_deg", colour: "#6a1b9a", digits: 1 }),
  new StripChart({ title: "Speed", unit: "m/s", column: "speed_mps", colour: "#00897b", digits: 2 }),
  new StripChart({ title: "Battery", unit: "%", column: "battery_soc", scale: 100, colour: "#e08a00", digits: 2 }),
];

/** A figure with a caption and a canvas that redraws when its box changes size. */
function figure(title, unit, className, draw) {
  const canvas = el("canvas", { class: "plot" });
  const node = el("figure", { class: `chart ${className}` },
    el("figcaption", {}, el("span", {}, title), el("span", { class: "muted" }, unit)), canvas);
  new ResizeObserver(() => draw(canvas)).observe(canvas);
  return { node, canvas };
}

/** Round-valued ticks covering [lo, hi], about `n` of them. */
function ticks(lo, hi, n) {
  const step = niceStep((hi - lo) / n);
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(v);
  return out;
}

/** Labels along the bottom edge, each once: ticks closer than the format's resolution would
 * repeat a label. */
function bottomAxis(g, marks, x, format, { left, w, h }) {
  g.fillStyle = "#6b7785";
  let previous = null;
  for (const v of marks) {
    const text = format(v);
    if (text === previous) continue;
    previous = text;
    const tw = g.measureText(text).width;
    g.fillText(text, Math.min(w - tw - 2, Math.max(left, x(v) - tw / 2)), h - 4);
  }
}

/** The distribution of one quantity over the members, with its 5th, 50th and 95th percentiles
 * marked. `format` writes an axis value (in the unit of `values`). */
export class Histogram {
  constructor({ title, unit = "", values, stats, format = (v) => String(v), colour = "#0b3d91", integer = false }) {
    Object.assign(this, { values: values.filter(Number.isFinite), stats, format, colour, integer });
    const { node, canvas } = figure(title, unit, "histogram", () => this.draw());
    Object.assign(this, { node, canvas });
    node.dataset.plot = title;
  }

  bins() {
    let lo = Math.min(...this.values);
    let hi = Math.max(...this.values);
    if (this.integer) [lo, hi] = [lo - 0.5, hi + 0.5];
    // every member alike: a narrow band about the value, in its own scale
    const half = Math.max(Math.abs(lo) * 0.02, 1e-6);
    if (hi - lo < 1e-9) [lo, hi] = [lo - half, hi + half];
    const n = this.integer ? Math.min(30, Math.round(hi - lo)) : Math.max(5, Math.min(24, Math.ceil(Math.sqrt(this.values.length) * 1.5)));
    const width = (hi - lo) / n;
    const counts = new Array(n).fill(0);
    for (const v of this.values) counts[Math.min(n - 1, Math.floor((v - lo) / width))] += 1;
    return { lo, hi, counts };
  }

  draw() {
    const paper = blankCanvas(this.canvas);
    if (!paper) return;
    const { g, w, h } = paper;
    const [left, bottom, top] = [34, 16, 8];
    const pw = w - left - 10;
    const ph = h - bottom - top;
    g.fillStyle = "#6b7785";
    if (!this.values.length) {
      g.fillText("no members finished yet", left + 6, top + ph / 2);
      return;
    }
    const { lo, hi, counts } = this.bins();
    const most = Math.max(...counts);
    const x = (v) => left + ((v - lo) / (hi - lo)) * pw;
    const y = (c) => top + ph - (c / most) * ph;
    g.strokeStyle = "#e6eaef";
    for (const c of ticks(0, most, 3)) {
      g.beginPath();
      g.moveTo(left, Math.round(y(c)) + 0.5);
      g.lineTo(left + pw, Math.round(y(c)) + 0.5);
      g.stroke();
      const text = c.toFixed(0);
      g.fillText(text, left - 4 - g.measureText(text).width, y(c) + 3);
    }
    bottomAxis(g, ticks(lo, hi, 5), x, this.format, { left, w, h });
    const bw = pw / counts.length;
    g.fillStyle = this.colour;
    g.globalAlpha = 0.75;
    counts.forEach((c, i) => c && g.fillRect(left + i * bw + 1, y(c), Math.max(1, bw - 2), top + ph - y(c)));
    g.globalAlpha = 1;
    // the percentiles the numbers quote, so plot and numbers read together
    for (const [key, dash] of [["p5", [3, 3]], ["p50", []], ["p95", [3, 3]]]) {
      const v = this.stats?.[key];
      if (!Number.isFinite(v)) continue;
      g.strokeStyle = "#e08a00";
      g.lineWidth = key === "p50" ? 2 : 1;
      g.setLineDash(dash);
      g.beginPath();
      g.moveTo(Math.round(x(v)) + 0.5, top);
      g.lineTo(Math.round(x(v)) + 0.5, top + ph);
      g.stroke();
    }
    g.setLineDash([]);
    g.lineWidth = 1;
  }
}

/** One row per waypoint: the 5–95 % range of its arrival time as a line, 25–75 % as a box,
 * the median as a tick. `rows`: [{label, p5, p25, p50, p75, p95}]. */
export class PercentileChart {
  constructor({ title, unit = "", rows, format = (v) => String(v) }) {
    Object.assign(this, { rows, format });
    const { node, canvas } = figure(title, unit, "percentiles", () => this.draw());
    Object.assign(this, { node, canvas });
    node.dataset.plot = title;
    canvas.style.height = `${Math.max(60, 26 + rows.length * 22)}px`;
  }

  draw() {
    const paper = blankCanvas(this.canvas);
    if (!paper) return;
    const { g, w, h } = paper;
    const [left, bottom, top] = [44, 16, 6];
    const pw = w - left - 12;
    const rows = this.rows.filter((r) => Number.isFinite(r.p50));
    g.fillStyle = "#6b7785";
    if (!rows.length) {
      g.fillText("no member reached a waypoint yet", left + 6, h / 2);
      return;
    }
    let lo = Math.min(...rows.map((r) => r.p5));
    let hi = Math.max(...rows.map((r) => r.p95));
    if (hi - lo < 1e-9) [lo, hi] = [lo - 1, hi + 1];
    const pad = (hi - lo) * 0.05;
    [lo, hi] = [Math.max(0, lo - pad), hi + pad];
    const x = (v) => left + ((v - lo) / (hi - lo)) * pw;
    const rh = (h - bottom - top) / this.rows.length;
    g.strokeStyle = "#e6eaef";
    const marks = ticks(lo, hi, 5);
    for (const v of marks) {
      g.beginPath();
      g.moveTo(Math.round(x(v)) + 0.5, top);
      g.lineTo(Math.round(x(v)) + 0.5, h - bottom);
      g.stroke();
    }
    bottomAxis(g, marks, x, this.format, { left, w, h });
    this.rows.forEach((r, i) => {
      const cy = top + (i + 0.5) * rh;
      g.fillStyle = "#6b7785";
      g.fillText(r.label, 4, cy + 3);
      if (!Number.isFinite(r.p50)) return;
      g.strokeStyle = "#0b3d91";
      g.lineWidth = 1.5;
      g.beginPath();
      g.moveTo(x(r.p5), cy);
      g.lineTo(x(r.p95), cy);
      g.stroke();
      g.fillStyle = "#e7eef9";
      const bh = Math.min(12, rh * 0.6);
      g.fillRect(x(r.p25), cy - bh / 2, Math.max(2, x(r.p75) - x(r.p25)), bh);
      g.strokeRect(x(r.p25), cy - bh / 2, Math.max(2, x(r.p75) - x(r.p25)), bh);
      g.strokeStyle = "#e08a00";
      g.lineWidth = 2;
      g.beginPath();
      g.moveTo(x(r.p50), cy - bh / 2 - 2);
      g.lineTo(x(r.p50), cy + bh / 2 + 2);
      g.stroke();
    });
    g.lineWidth = 1;
  }
}

const SERIES_COLOURS = ["#0b3d91", "#e08a00", "#00897b", "#6a1b9a", "#c62828", "#5d7b1f", "#8d6e63", "#1e88e5"];

/** One quantity against another: `series` is [{label, points: [[x, y], …]}], a line through
 * each series' points in x order, a dot on each point. An x that is not a number (a vehicle
 * name) is a category, placed in the order it first appears. */
export class XYChart {
  constructor({ title, unit = "", xLabel = "", series }) {
    Object.assign(this, { xLabel, series });
    const { node, canvas } = figure(title, unit, "xy", () => this.draw());
    Object.assign(this, { node, canvas });
    node.dataset.plot = title;
    node.dataset.points = series.reduce((n, s) => n + s.points.length, 0);
    if (series.length > 1) {
      node.append(el("div", { class: "legend" }, series.map((s, i) =>
        el("span", {}, el("i", { style: `background:${SERIES_COLOURS[i % SERIES_COLOURS.length]}` }), s.label))));
    }
  }

  draw() {
    const paper = blankCanvas(this.canvas);
    if (!paper) return;
    const { g, w, h } = paper;
    const [left, bottom, top, right] = [52, 30, 8, 12];
    const pw = w - left - right;
    const ph = h - bottom - top;
    const points = this.series.flatMap((s) => s.points).filter(([, y]) => Number.isFinite(y));
    g.fillStyle = "#6b7785";
    if (!points.length) {
      g.fillText("no points evaluated yet", left + 6, top + ph / 2);
      return;
    }
    const categorical = points.some(([x]) => typeof x !== "number");
    const categories = categorical ? [...new Set(points.map(([x]) => String(x)))] : [];
    const xv = (x) => (categorical ? categories.indexOf(String(x)) : x);
    let [x0, x1] = categorical ? [-0.5, categories.length - 0.5] : [Math.min(...points.map(([x]) => x)), Math.max(...points.map(([x]) => x))];
    if (x1 - x0 < 1e-12) [x0, x1] = [x0 - 1, x1 + 1];
    let [y0, y1] = [Math.min(...points.map(([, y]) => y)), Math.max(...points.map(([, y]) => y))];
    if (y1 - y0 < 1e-12) [y0, y1] = [y0 - Math.max(1e-6, Math.abs(y0) * 0.05), y1 + Math.max(1e-6, Math.abs(y1) * 0.05)];
    const pad = (y1 - y0) * 0.06;
    [y0, y1] = [y0 - pad, y1 + pad];
    const x = (v) => left + ((xv(v) - x0) / (x1 - x0)) * pw;
    const y = (v) => top + ((y1 - v) / (y1 - y0)) * ph;
    g.strokeStyle = "#e6eaef";
    const yStep = niceStep((y1 - y0) / 5);
    const digits = (step) => Math.max(0, Math.min(4, Math.ceil(-Math.log10(step))));
    for (const v of ticks(y0, y1, 5)) {
      g.beginPath();
      g.moveTo(left, Math.round(y(v)) + 0.5);
      g.lineTo(left + pw, Math.round(y(v)) + 0.5);
      g.stroke();
      const text = v.toFixed(digits(yStep));
      g.fillText(text, left - 4 - g.measureText(text).width, y(v) + 3);
    }
    const xMarks = categorical ? categories : ticks(x0, x1, 6);
    const xStep = categorical ? 1 : niceStep((x1 - x0) / 6);
    for (const v of xMarks) {
      g.beginPath();
      g.moveTo(Math.round(x(v)) + 0.5, top);
      g.lineTo(Math.round(x(v)) + 0.5, top + ph);
      g.stroke();
    }
    bottomAxis(g, xMarks, x, (v) => (categorical ? v : v.toFixed(digits(xStep))), { left, w, h: h - 12 });
    const lw = g.measureText(this.xLabel).width;
    g.fillText(this.xLabel, left + (pw - lw) / 2, h - 3);
    this.series.forEach((s, i) => {
      const colour = SERIES_COLOURS[i % SERIES_COLOURS.length];
      const pts = s.points.filter(([, v]) => Number.isFinite(v)).sort((a, b) => xv(a[0]) - xv(b[0]));
      g.strokeStyle = colour;
      g.fillStyle = colour;
      g.lineWidth = 1.5;
      g.beginPath();
      pts.forEach(([px, py], j) => (j ? g.lineTo(x(px), y(py)) : g.moveTo(x(px), y(py))));
      g.stroke();
      for (const [px, py] of pts) {
        g.beginPath();
        g.arc(x(px), y(py), 2.5, 0, 2 * Math.PI);
        g.fill();
      }
    });
    g.lineWidth = 1;
  }
}

// Time plots of a run on canvas: one strip chart per quantity against simulated time.

import { el } from "./ui.js";

const MAX_POINTS = 20000;

function niceStep(raw) {
  const mag = 10 ** Math.floor(Math.log10(raw || 1));
  return [1, 2, 5, 10].map((k) => k * mag).find((s) => s >= raw);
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
    const c = this.canvas;
    const dpr = window.devicePixelRatio || 1;
    const w = c.clientWidth;
    const h = c.clientHeight;
    if (!w || !h) return;
    if (c.width !== Math.round(w * dpr)) c.width = Math.round(w * dpr);
    if (c.height !== Math.round(h * dpr)) c.height = Math.round(h * dpr);
    const g = c.getContext("2d");
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.fillStyle = "#fff";
    g.fillRect(0, 0, w, h);
    const left = 44;
    const bottom = 16;
    const pw = w - left - 8;
    const ph = h - bottom - 6;
    g.font = "10px system-ui, sans-serif";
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

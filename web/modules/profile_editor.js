// The yo-yo profile: depth band and pitch, with a drawing of the sawtooth the numbers make.
// Dragging the top or bottom line of the drawing sets that depth.

import { field, section } from "./fields.js";
import { el } from "./ui.js";

const W = 300;
const H = 120;

/** The profile section of behaviour `b` (a goto or a yo). */
export function profileEditor(draft, b, maxDepthM) {
  const base = `behaviours[${b}].profile`;
  if (!draft.get(base)) {
    // a glide leg needs a profile: start from one the vehicle can fly (the next plan checks it)
    draft.doc.behaviours[b].profile = { top_depth_m: 5, bottom_depth_m: Math.min(100, maxDepthM || 100) };
    draft.dirty = true;
  }
  const canvas = el("canvas", { class: "profile-canvas", width: W, height: H, "aria-label": "depth profile" });
  const redraw = () => drawProfile(canvas, draft.get(base), maxDepthM);
  const on = { onchange: redraw };
  const fields = el("div", { class: "grid2" },
    field(draft, { path: `${base}.top_depth_m`, label: "Top", unit: "m", placeholder: "5", ...on }),
    field(draft, { path: `${base}.bottom_depth_m`, label: "Bottom", unit: "m", ...on }),
    field(draft, { path: `${base}.dive_pitch_deg`, label: "Dive pitch", unit: "°", placeholder: "26", ...on }),
    field(draft, { path: `${base}.climb_pitch_deg`, label: "Climb pitch", unit: "°", placeholder: "26", ...on }),
    field(draft, { path: `${base}.min_altitude_m`, label: "Min altitude", unit: "m", placeholder: "none", ...on }),
    field(draft, { path: `${base}.net_buoyancy_kg`, label: "Net buoyancy", unit: "kg", placeholder: "auto", ...on }));
  dragBand(canvas, draft, base, maxDepthM, redraw);
  requestAnimationFrame(redraw);
  return section("Yo-yo profile", base, canvas, fields);
}

function scaleOf(profile, maxDepthM) {
  const bottom = Number(profile?.bottom_depth_m) || 0;
  return Math.max(bottom * 1.15, Math.min(maxDepthM || bottom * 1.3, bottom * 1.6), 10);
}

function drawProfile(canvas, profile, maxDepthM) {
  const g = canvas.getContext("2d");
  const top = Number(profile?.top_depth_m ?? 5);
  const bottom = Number(profile?.bottom_depth_m);
  const dive = (Number(profile?.dive_pitch_deg ?? 26) * Math.PI) / 180;
  const climb = (Number(profile?.climb_pitch_deg ?? 26) * Math.PI) / 180;
  const zMax = scaleOf(profile, maxDepthM);
  const y = (z) => 14 + (z / zMax) * (H - 24);
  g.clearRect(0, 0, W, H);
  g.fillStyle = "#eef3f8";
  g.fillRect(0, 0, W, H);
  g.fillStyle = "#d7e6f3";
  g.fillRect(0, y(0), W, H);
  if (maxDepthM && maxDepthM < zMax) {
    g.fillStyle = "rgba(198, 40, 40, 0.12)";
    g.fillRect(0, y(maxDepthM), W, H);
    g.fillStyle = "#c62828";
    g.font = "10px system-ui, sans-serif";
    g.fillText(`rating ${maxDepthM} m`, W - 70, y(maxDepthM) + 11);
  }
  g.strokeStyle = "#1d2a36";
  g.lineWidth = 1;
  g.beginPath();
  g.moveTo(0, y(0));
  g.lineTo(W, y(0));
  g.stroke();
  if (!(bottom > top) || !Number.isFinite(top)) return;
  // the sawtooth at true slope: horizontal run = depth change / tan(pitch), to one scale
  const band = bottom - top;
  const run = band / Math.tan(dive) + band / Math.tan(climb);
  const px = (W - 20) / Math.max(run * 2.2, 1e-9);
  g.strokeStyle = "#0b3d91";
  g.lineWidth = 2;
  g.beginPath();
  let x = 10;
  g.moveTo(x, y(0));
  x += (top / Math.tan(dive)) * px;
  g.lineTo(x, y(top));
  while (x < W) {
    x += (band / Math.tan(dive)) * px;
    g.lineTo(x, y(bottom));
    x += (band / Math.tan(climb)) * px;
    g.lineTo(x, y(top));
  }
  g.stroke();
  g.setLineDash([4, 3]);
  g.strokeStyle = "#e08a00";
  for (const z of [top, bottom]) {
    g.beginPath();
    g.moveTo(0, y(z));
    g.lineTo(W, y(z));
    g.stroke();
  }
  g.setLineDash([]);
  g.fillStyle = "#24303c";
  g.font = "10px system-ui, sans-serif";
  g.fillText(`${top} m`, 4, y(top) - 3);
  g.fillText(`${bottom} m`, 4, y(bottom) - 3);
}

function dragBand(canvas, draft, base, maxDepthM, redraw) {
  let which = null;
  let zMax = 1;
  canvas.tabIndex = 0;
  const depthAt = (ev) => {
    const r = canvas.getBoundingClientRect();
    const yPx = ((ev.clientY - r.top) / r.height) * H;
    return Math.max(0, Math.round(((yPx - 14) / (H - 24)) * zMax));
  };
  const input = (key) => canvas.parentElement?.querySelector(`[data-path="${base}.${key}"] input`);
  canvas.addEventListener("pointerdown", (ev) => {
    const p = draft.get(base) || {};
    zMax = scaleOf(p, maxDepthM);
    const z = depthAt(ev);
    const top = Number(p.top_depth_m ?? 5);
    which = Math.abs(z - top) < Math.abs(z - Number(p.bottom_depth_m)) ? "top_depth_m" : "bottom_depth_m";
    canvas.setPointerCapture(ev.pointerId);
    canvas.focus();
  });
  canvas.addEventListener("pointermove", (ev) => {
    if (!which) return;
    const z = depthAt(ev);
    if (input(which)) input(which).value = z;
    drawProfile(canvas, { ...draft.get(base), [which]: z }, maxDepthM);
  });
  canvas.addEventListener("pointerup", (ev) => {
    if (!which) return;
    const path = `${base}.${which}`;
    which = null;
    draft.set(path, depthAt(ev));
    redraw();
  });
  canvas.addEventListener("keydown", (ev) => {
    if (ev.key !== "Escape" || !which) return;
    ev.stopPropagation();
    which = null; // the drag ends without an edit
    const p = draft.get(base) || {};
    for (const k of ["top_depth_m", "bottom_depth_m"]) if (input(k)) input(k).value = p[k] ?? "";
    redraw();
  });
}

"""Monte-Carlo ensembles of a mission: one member as a pure function, and the aggregation.

``run_member(vehicle_document, mission_document, perturbations, seed, index)`` flies one
perturbed copy of the mission and returns a JSON-friendly dict (documents in, numbers out, so
it runs the same in this process or on a remote worker). ``aggregate`` turns the members into
distributions: arrival time per waypoint, energy, dives, abort rate with reasons, docking
success and attempts, and percentile corridors of the track over time and along each leg.
"""

from __future__ import annotations

import csv
import io
import math
import time
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import replace
from typing import Any

import numpy as np

from sim_core import Vehicle, parse_vehicle

from .perturbation import (
    Perturbations,
    draw,
    perturbed_mission,
    perturbed_vehicle_document,
    start_offset,
)
from .runner import MissionRunner
from .validation import ResolvedMission, parse_mission, resolve

PERCENTILES = (5.0, 25.0, 50.0, 75.0, 95.0)
TRACK_DT_S = 60.0  # members report their track at this interval
LEG_BINS = 20  # along-track bins of a leg corridor
ERROR = "error"  # status of a member that raised instead of flying


def route(resolved: ResolvedMission) -> list[tuple[float, float]]:
    """Every waypoint of the mission's goto behaviours in flying order (local N, E)."""
    return [p for i in sorted(resolved.waypoints) for p in resolved.waypoints[i]]


def run_member(
    vehicle_document: Mapping[str, Any],
    mission_document: Mapping[str, Any],
    perturbations: Perturbations | Mapping[str, Any],
    seed: int,
    index: int = 0,
    track_dt_s: float = TRACK_DT_S,
) -> dict[str, Any]:
    """Fly one member: the mission and vehicle with the draw of ``seed`` applied."""
    started = time.perf_counter()
    p = Perturbations.model_validate(perturbations)
    base = parse_mission(dict(mission_document))
    d = draw(p, seed, base.environment.current)
    mission = perturbed_mission(base, d, seed)
    vdoc = perturbed_vehicle_document(dict(vehicle_document), d)
    vehicle = Vehicle(parse_vehicle(vdoc, str(vdoc.get("name", "vehicle"))))
    resolved = resolve(mission, vehicle=vehicle)
    dn, de = start_offset(d)
    resolved = replace(resolved, start_ne=(resolved.start_ne[0] + dn, resolved.start_ne[1] + de))
    result = MissionRunner(resolved, record_dt=min(10.0, track_dt_s)).run()
    s = result.summary
    traj = result.trajectory
    t = traj.t
    if len(t):
        grid = np.arange(0.0, float(t[-1]) + 1e-9, track_dt_s)
        if grid[-1] < t[-1]:
            grid = np.append(grid, t[-1])
        pos = traj.position_ned
        track = {
            "t_s": grid.tolist(),
            "north_m": np.interp(grid, t, pos[:, 0]).tolist(),
            "east_m": np.interp(grid, t, pos[:, 1]).tolist(),
            "depth_m": np.interp(grid, t, pos[:, 2]).tolist(),
        }
    else:
        track = {"t_s": [], "north_m": [], "east_m": [], "depth_m": []}
    dock = s["dock"]
    return {
        "index": index,
        "seed": seed,
        "status": s["status"],
        "reason": s["reason"],
        "error": None,
        "duration_s": s["duration_s"],
        "energy_j": s["energy_j"],
        "distance_m": s["distance_m"],
        "dives": s["dives"],
        "max_depth_m": s["max_depth_m"],
        "battery_soc": s["battery_soc"],
        "arrivals_s": [e.t_s for e in result.events if e.kind == "waypoint"],
        "dock_success": None if dock is None else bool(dock.get("success")),
        "dock_attempts": None if dock is None else int(dock.get("attempts", 0)),
        "faults": [f.model_dump() for f in d.faults],
        "draw": d.values,
        "start_ne_m": list(resolved.start_ne),
        "route_ne_m": [list(p) for p in route(resolved)],
        "track": track,
        "wall_s": time.perf_counter() - started,
    }


def failed_member(index: int, seed: int, error: BaseException | str) -> dict[str, Any]:
    """The record of a member that raised: reported with its error, not fatal."""
    text = error if isinstance(error, str) else f"{type(error).__name__}: {error}"
    return {"index": index, "seed": seed, "status": ERROR, "reason": "", "error": text}


# aggregation -----------------------------------------------------------------------------------
def stats(values: Sequence[float], percentiles: Sequence[float] = PERCENTILES) -> dict[str, Any]:
    """Count, mean, standard deviation, range and percentiles (linear interpolation)."""
    a = np.asarray([v for v in values if v is not None and math.isfinite(v)], dtype=float)
    out: dict[str, Any] = {"n": int(a.size)}
    if a.size == 0:
        return out
    out.update(mean=float(a.mean()), std=float(a.std()), min=float(a.min()), max=float(a.max()))
    for q, v in zip(percentiles, np.percentile(a, percentiles), strict=True):
        out[f"p{q:g}"] = float(v)
    return out


def _pct(a: np.ndarray, percentiles: Sequence[float]) -> dict[str, list[float | None]]:
    """Percentiles across members (axis 0) where at least one member has a value."""
    out: dict[str, list[float | None]] = {}
    alive = np.isfinite(a).any(axis=0)
    safe = np.where(alive[None, :], a, 0.0)
    with np.errstate(all="ignore"):
        q = np.nanpercentile(safe if a.size else np.zeros((1, 0)), percentiles, axis=0)
    for p, row in zip(percentiles, q, strict=True):
        out[f"p{p:g}"] = [float(v) if ok else None for v, ok in zip(row, alive, strict=True)]
    return out


def time_corridor(
    members: Sequence[Mapping[str, Any]],
    percentiles: Sequence[float] = PERCENTILES,
    dt_s: float = TRACK_DT_S,
) -> dict[str, Any]:
    """Percentiles of north, east and depth over time across the members still flying."""
    flown = [m for m in members if m.get("track") and m["track"]["t_s"]]
    if not flown:
        return {"t_s": [], "members": []}
    end = max(m["track"]["t_s"][-1] for m in flown)
    grid = np.arange(0.0, end + 1e-9, dt_s)
    out: dict[str, Any] = {"t_s": grid.tolist()}
    alive = np.zeros(len(grid), dtype=int)
    for key in ("north_m", "east_m", "depth_m"):
        a = np.full((len(flown), len(grid)), np.nan)
        for i, m in enumerate(flown):
            t = np.asarray(m["track"]["t_s"])
            inside = grid <= t[-1] + 1e-9
            a[i, inside] = np.interp(grid[inside], t, m["track"][key])
        out[key] = _pct(a, percentiles)
        alive = np.isfinite(a).sum(axis=0)
    out["members"] = alive.tolist()
    return out


def leg_corridors(
    members: Sequence[Mapping[str, Any]],
    percentiles: Sequence[float] = PERCENTILES,
    bins: int = LEG_BINS,
) -> list[dict[str, Any]]:
    """Per leg of the route: percentiles of the cross-track offset (m, positive to the right
    of the leg) at the centres of bins of along-track fraction, over the part of each member's
    track between its arrivals at the leg's ends. Each member's offset is interpolated along
    its track to the centres it spans, so a short leg with a few track samples still has a value
    in every bin (not the mean of whichever samples fall in it)."""
    flown = [m for m in members if m.get("track") and m.get("route_ne_m")]
    if not flown:
        return []
    n_legs = len(flown[0]["route_ne_m"])
    edges = np.linspace(0.0, 1.0, bins + 1)
    centres = 0.5 * (edges[1:] + edges[:-1])
    out = []
    for k in range(n_legs):
        a = np.full((len(flown), bins), np.nan)
        start = None
        for i, m in enumerate(flown):
            p0 = np.asarray(m["start_ne_m"] if k == 0 else m["route_ne_m"][k - 1], dtype=float)
            p1 = np.asarray(m["route_ne_m"][k], dtype=float)
            start = p0 if start is None else start
            t = np.asarray(m["track"]["t_s"])
            t0 = 0.0 if k == 0 else _arrival(m, k - 1)
            t1 = _arrival(m, k)
            if t0 is None:
                continue
            sel = (t >= t0) & (t <= (t1 if t1 is not None else t[-1]))
            if not sel.any():
                continue
            ne = np.column_stack([np.asarray(m["track"]["north_m"])[sel],
                                  np.asarray(m["track"]["east_m"])[sel]])  # fmt: skip
            leg = p1 - p0
            length = float(np.hypot(*leg)) or 1.0
            unit = leg / length
            rel = ne - p0
            along = (rel @ unit) / length
            cross = rel[:, 1] * unit[0] - rel[:, 0] * unit[1]  # right of the leg positive
            # progress along the leg, never back (a drift against the leg does not undo it)
            along = np.maximum.accumulate(along)
            spanned = (centres >= along[0]) & (centres <= along[-1])
            if along.size > 1 and spanned.any():
                a[i, spanned] = np.interp(centres[spanned], along, cross)
        out.append(
            {
                "leg": k,
                "from_ne_m": [float(x) for x in (start if start is not None else (0.0, 0.0))],
                "to_ne_m": [float(x) for x in flown[0]["route_ne_m"][k]],
                "along_fraction": centres.tolist(),
                "cross_track_m": _pct(a, percentiles),
                "members": np.isfinite(a).sum(axis=0).tolist(),
            }
        )
    return out


def _arrival(m: Mapping[str, Any], k: int) -> float | None:
    arrivals = m.get("arrivals_s") or []
    return arrivals[k] if k < len(arrivals) else None


CORRIDORS = ("corridor_time", "corridor_legs")


def aggregate(
    members: Iterable[Mapping[str, Any]],
    percentiles: Sequence[float] = PERCENTILES,
    corridors: bool = True,
) -> dict[str, Any]:
    """The ensemble's distributions from its members (failed members are counted apart);
    ``corridors=False`` leaves out the track corridors (the bulk of it, and of its cost)."""
    members = sorted(members, key=lambda m: m["index"])
    flown = [m for m in members if m["status"] != ERROR]
    errors = [m for m in members if m["status"] == ERROR]
    statuses = Counter(m["status"] for m in members)
    aborted = [m for m in flown if m["status"] == "aborted"]
    n_wp = max((len(m.get("route_ne_m") or []) for m in flown), default=0)
    arrivals = []
    for k in range(n_wp):
        times = [a for m in flown if (a := _arrival(m, k)) is not None]
        arrivals.append({"waypoint": k, "reached": len(times), **stats(times, percentiles)})
    docking = [m for m in flown if m.get("dock_success") is not None]
    return {
        "members": len(members),
        "flown": len(flown),
        "errors": [{"index": m["index"], "seed": m["seed"], "error": m["error"]} for m in errors],
        "status": dict(statuses),
        "abort_rate": len(aborted) / len(flown) if flown else None,
        "abort_reasons": dict(Counter(m["reason"] for m in aborted)),
        "arrival_s": arrivals,
        "duration_s": stats([m["duration_s"] for m in flown], percentiles),
        "energy_j": stats([m["energy_j"] for m in flown], percentiles),
        "dives": stats([m["dives"] for m in flown], percentiles),
        "distance_m": stats([m["distance_m"] for m in flown], percentiles),
        "dock": {
            "members": len(docking),
            "success_rate": (
                sum(1 for m in docking if m["dock_success"]) / len(docking) if docking else None
            ),
            "attempts": stats([m["dock_attempts"] for m in docking], percentiles),
        },
    } | (
        {"corridor_time": time_corridor(flown, percentiles),
         "corridor_legs": leg_corridors(flown, percentiles)}
        if corridors else {}
    )  # fmt: skip


MEMBER_COLUMNS = (
    "index", "seed", "status", "reason", "error", "duration_s", "energy_j", "distance_m",
    "dives", "max_depth_m", "battery_soc", "dock_success", "dock_attempts",
)  # fmt: skip


def members_csv(members: Iterable[Mapping[str, Any]]) -> str:
    """One row per member: the scalars, the drawn values and the arrival at each waypoint."""
    members = sorted(members, key=lambda m: m["index"])
    drawn = sorted({k for m in members for k in (m.get("draw") or {})})
    n_wp = max((len(m.get("route_ne_m") or []) for m in members), default=0)
    header = [*MEMBER_COLUMNS, *(f"draw.{k}" for k in drawn),
              *(f"arrival_wp{k}_s" for k in range(n_wp))]  # fmt: skip
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for m in members:
        row = [m.get(c) for c in MEMBER_COLUMNS]
        row += [(m.get("draw") or {}).get(k) for k in drawn]
        row += [_arrival(m, k) for k in range(n_wp)]
        w.writerow(["" if v is None else v for v in row])
    return buf.getvalue()

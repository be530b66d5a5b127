"""An ensemble's results as NetCDF (netCDF4): the members' scalars and arrivals, the corridor.

Dimensions: ``member``, ``waypoint``, ``time`` (the corridor's grid) and ``percentile``.
Missing values (a waypoint a member never reached, a time after it ended) are the fill value.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from missions.ensemble import PERCENTILES

_MEMBER_VARS = (
    ("duration_s", "s", "mission duration"),
    ("energy_j", "J", "energy drawn from the battery"),
    ("distance_m", "m", "distance over ground"),
    ("dives", "1", "dives flown"),
    ("max_depth_m", "m", "deepest point"),
)
FILL = -9999.0


def _floats(values: Sequence[Any]) -> np.ndarray:
    return np.array([FILL if v is None else float(v) for v in values], dtype="f8")


def write_ensemble_netcdf(
    path: Path, members: Sequence[Mapping[str, Any]], summary: Mapping[str, Any]
) -> Path:
    import netCDF4

    members = sorted(members, key=lambda m: m["index"])
    corridor = summary["corridor_time"]
    n_wp = len(summary["arrival_s"])
    with netCDF4.Dataset(path, "w", format="NETCDF4") as nc:
        nc.title = f"Glide Station ensemble of {summary.get('mission', 'a mission')}"
        nc.ensemble_seed = int(summary.get("seed", 0))
        nc.abort_rate = FILL if summary["abort_rate"] is None else float(summary["abort_rate"])
        nc.createDimension("member", len(members))
        nc.createDimension("waypoint", n_wp)
        nc.createDimension("time", len(corridor["t_s"]))
        nc.createDimension("percentile", len(PERCENTILES))
        v = nc.createVariable("member", "i4", ("member",))
        v[:] = [m["index"] for m in members]
        v = nc.createVariable("seed", "u4", ("member",))
        v[:] = [m["seed"] for m in members]
        v = nc.createVariable("status", str, ("member",))
        for i, m in enumerate(members):
            v[i] = m["status"]
        for name, units, long_name in _MEMBER_VARS:
            v = nc.createVariable(name, "f8", ("member",), fill_value=FILL)
            v.units, v.long_name = units, long_name
            v[:] = _floats([m.get(name) for m in members])
        v = nc.createVariable("arrival_s", "f8", ("member", "waypoint"), fill_value=FILL)
        v.units, v.long_name = "s", "arrival time at each waypoint of the route"
        for i, m in enumerate(members):
            arr = list(m.get("arrivals_s") or [])[:n_wp]
            v[i, :] = _floats(arr + [None] * (n_wp - len(arr)))
        v = nc.createVariable("percentile", "f8", ("percentile",))
        v[:] = PERCENTILES
        v = nc.createVariable("time", "f8", ("time",))
        v.units, v.long_name = "s", "time since the start of the mission"
        v[:] = corridor["t_s"]
        for key, long_name in (("north_m", "north"), ("east_m", "east"), ("depth_m", "depth")):
            v = nc.createVariable(f"corridor_{key}", "f8", ("percentile", "time"),
                                  fill_value=FILL)  # fmt: skip
            v.units, v.long_name = "m", f"percentiles of {long_name} across the members"
            for j, q in enumerate(PERCENTILES):
                if key in corridor:
                    v[j, :] = _floats(corridor[key][f"p{q:g}"])
        v = nc.createVariable("members_flying", "i4", ("time",))
        v[:] = corridor["members"]
    return path

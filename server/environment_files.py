"""Current fields and seabed grids from uploaded CSV and NetCDF files.

Currents (CSV): a header naming ``depth_m``, ``north_mps``, ``east_mps`` and optionally
``down_mps`` and ``time_s``; one row per (time, depth) of a full grid. Currents (NetCDF): a
``depth`` coordinate (m, positive down), optionally ``time`` (s), and velocities found by CF
standard name (``eastward_sea_water_velocity``, ``northward_sea_water_velocity``,
``upward_sea_water_velocity``) or named ``u``/``v``/``w``; dimensions (time, depth) or (depth).

Seabed (CSV): ``north_m, east_m, depth_m`` on a full rectilinear grid, or ``lat_deg, lon_deg,
depth_m`` placed around an origin. Seabed (NetCDF): ``north_m``/``east_m`` coordinates in metres,
or ``lat``/``lon`` (by standard name ``latitude``/``longitude``) placed around an origin, and
``depth`` (positive down) or ``elevation`` (GEBCO style, positive up). A cell at or above sea
level is refused: crop the grid to the water.

Every refusal is a ``GlideStationError`` naming the column or variable and the value.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from missions.geodesy import LocalFrame
from sim_core import Bathymetry, CurrentField
from sim_core.errors import GlideStationError

CSV_TYPES = ("text/csv", "text/plain")
NETCDF_TYPES = ("application/x-netcdf", "application/netcdf", "application/octet-stream")


def file_kind(content_type: str) -> str:
    """``csv`` or ``netcdf`` from a request's Content-Type."""
    media = content_type.split(";")[0].strip().lower()
    if media in CSV_TYPES:
        return "csv"
    if media in NETCDF_TYPES:
        return "netcdf"
    accepted = ", ".join((*CSV_TYPES, *NETCDF_TYPES))
    raise GlideStationError("Content-Type", media or "(none)", f"upload one of {accepted}")


# CSV -----------------------------------------------------------------------------------------
def _csv_columns(data: bytes, required: Sequence[str], optional: Sequence[str] = ()) -> dict:
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise GlideStationError("file", f"byte {e.start}", "not UTF-8 text") from None
    rows = list(csv.reader(io.StringIO(text)))
    rows = [r for r in rows if any(c.strip() for c in r)]
    if len(rows) < 2:
        raise GlideStationError("file", f"{len(rows)} lines", "a header and at least one row")
    header = [h.strip() for h in rows[0]]
    missing = [c for c in required if c not in header]
    if missing:
        raise GlideStationError(missing[0], "(missing)", f"the header has {', '.join(header)}")
    out: dict[str, np.ndarray] = {}
    for name in (*required, *(c for c in optional if c in header)):
        j = header.index(name)
        values = []
        for line, row in enumerate(rows[1:], start=2):
            cell = row[j].strip() if j < len(row) else ""
            try:
                v = float(cell)
            except ValueError:
                v = math.nan
            if not math.isfinite(v):
                raise GlideStationError(f"{name} (line {line})", cell, "not a finite number")
            values.append(v)
        out[name] = np.array(values)
    return out


def _grid(
    a: np.ndarray, b: np.ndarray, names: tuple[str, str]
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The axes of a full grid given as rows, and each row's (i, j) on it."""
    ua, ia = np.unique(a, return_inverse=True)
    ub, ib = np.unique(b, return_inverse=True)
    seen = np.zeros((len(ua), len(ub)), dtype=int)
    np.add.at(seen, (ia, ib), 1)
    if seen.max() > 1:
        i, j = np.argwhere(seen > 1)[0]
        pair = f"{names[0]}={ua[i]:g}, {names[1]}={ub[j]:g}"
        raise GlideStationError(f"{names[0]}, {names[1]}", pair, "given twice")
    if seen.min() == 0:
        i, j = np.argwhere(seen == 0)[0]
        pair = f"{names[0]}={ua[i]:g}, {names[1]}={ub[j]:g}"
        raise GlideStationError(f"{names[0]}, {names[1]}", pair, "missing: rows form a full grid")
    return ua, ub, np.stack([ia, ib])


def current_from_csv(data: bytes) -> CurrentField:
    cols = _csv_columns(data, ("depth_m", "north_mps", "east_mps"), ("down_mps", "time_s"))
    times = cols.get("time_s", np.zeros_like(cols["depth_m"]))
    t, d, (it, idepth) = _grid(times, cols["depth_m"], ("time_s", "depth_m"))
    vel = np.zeros((len(t), len(d), 3))
    down = cols.get("down_mps", np.zeros_like(times))
    vel[it, idepth] = np.stack([cols["north_mps"], cols["east_mps"], down], axis=1)
    return _current(t, d, vel)


def _place(
    lat: np.ndarray, lon: np.ndarray, origin: tuple[float, float] | None
) -> tuple[np.ndarray, np.ndarray]:
    """North and east axes (m) of a latitude/longitude grid around the mission origin."""
    if origin is None:
        raise GlideStationError(
            "origin_lat_deg", None, "a latitude/longitude grid needs the origin to place it"
        )
    frame = LocalFrame(*origin)
    north, _ = frame.to_local_arrays(lat, np.full_like(lat, origin[1]))
    _, east = frame.to_local_arrays(np.full_like(lon, origin[0]), lon)
    return north, east


def bathymetry_from_csv(data: bytes, origin: tuple[float, float] | None) -> Bathymetry:
    head = data.split(b"\n", 1)[0].decode("utf-8-sig", "replace")
    if "lat_deg" in head:
        cols = _csv_columns(data, ("lat_deg", "lon_deg", "depth_m"))
        a, b, (i, j) = _grid(cols["lat_deg"], cols["lon_deg"], ("lat_deg", "lon_deg"))
        north, east = _place(a, b, origin)
    else:
        cols = _csv_columns(data, ("north_m", "east_m", "depth_m"))
        north, east, (i, j) = _grid(cols["north_m"], cols["east_m"], ("north_m", "east_m"))
    depth = np.zeros((len(north), len(east)))
    depth[i, j] = cols["depth_m"]
    return _bathymetry(north, east, depth, "depth_m")


# NetCDF --------------------------------------------------------------------------------------
def _dataset(data: bytes) -> Any:
    import netCDF4

    try:
        return netCDF4.Dataset("upload.nc", mode="r", memory=data)
    except OSError as e:
        raise GlideStationError("file", f"{len(data)} bytes", f"not a NetCDF file ({e})") from None


def _find(ds: Any, names: Sequence[str], standard_names: Sequence[str] = ()) -> Any | None:
    for var in ds.variables.values():
        if getattr(var, "standard_name", None) in standard_names:
            return var
    for name in names:
        if name in ds.variables:
            return ds.variables[name]
    return None


def _values(var: Any) -> np.ndarray:
    values = np.ma.filled(np.ma.asarray(var[:], dtype=float), np.nan)
    bad = ~np.isfinite(values)
    if bad.any():
        raise GlideStationError(var.name, "missing/NaN", f"{int(bad.sum())} values are not finite")
    return values


def current_from_netcdf(data: bytes) -> CurrentField:
    with _dataset(data) as ds:
        depth = _find(ds, ("depth", "depth_m"), ("depth",))
        u = _find(ds, ("u", "east_mps"), ("eastward_sea_water_velocity",))
        v = _find(ds, ("v", "north_mps"), ("northward_sea_water_velocity",))
        w = _find(ds, ("w",), ("upward_sea_water_velocity",))
        for name, var in (("depth", depth), ("u (eastward velocity)", u), ("v", v)):
            if var is None:
                raise GlideStationError(name, "(missing)", f"variables: {', '.join(ds.variables)}")
        time = _find(ds, ("time", "time_s"), ("time",))
        d = _values(depth)
        t = _values(time) - _values(time)[0] if time is not None else np.zeros(1)
        shape = (len(t), len(d))
        parts = []
        for var, sign in ((v, 1.0), (u, 1.0), (w, -1.0)):  # NED: down is minus upward
            if var is None:
                parts.append(np.zeros(shape))
                continue
            values = _values(var)
            if values.size != shape[0] * shape[1]:
                raise GlideStationError(
                    var.name, list(values.shape), f"needs (time, depth) = {list(shape)} values"
                )
            parts.append(sign * values.reshape(shape))
        return _current(t, d, np.stack(parts, axis=-1))


def bathymetry_from_netcdf(data: bytes, origin: tuple[float, float] | None) -> Bathymetry:
    with _dataset(data) as ds:
        north = _find(ds, ("north_m", "y"))
        east = _find(ds, ("east_m", "x"))
        if north is not None and east is not None:
            n, e = _values(north), _values(east)
        else:
            lat = _find(ds, ("lat", "latitude"), ("latitude",))
            lon = _find(ds, ("lon", "longitude"), ("longitude",))
            if lat is None or lon is None:
                raise GlideStationError(
                    "north_m/east_m or lat/lon", "(missing)",
                    f"variables: {', '.join(ds.variables)}",
                )  # fmt: skip
            n, e = _place(_values(lat), _values(lon), origin)
        depth = _find(ds, ("depth", "depth_m"), ("sea_floor_depth_below_sea_surface",))
        sign, name = 1.0, "depth"
        if depth is None:
            depth = _find(ds, ("elevation", "z"), ("height_above_reference_ellipsoid",))
            sign, name = -1.0, "elevation"
        if depth is None:
            raise GlideStationError("depth", "(missing)", f"variables: {', '.join(ds.variables)}")
        grid = sign * _values(depth)
        if grid.shape != (len(n), len(e)):
            raise GlideStationError(
                name, list(grid.shape), f"needs {[len(n), len(e)]} (north, east)"
            )
        return _bathymetry(n, e, grid, name)


# checks shared by both formats ---------------------------------------------------------------
def _current(t: np.ndarray, d: np.ndarray, vel: np.ndarray) -> CurrentField:
    try:
        return CurrentField(times_s=t.tolist(), depths_m=d.tolist(), velocity_ned_mps=vel.tolist())  # type: ignore[arg-type]
    except ValueError as e:
        raise GlideStationError("current", None, str(e).splitlines()[-1].strip()) from None


def _bathymetry(n: np.ndarray, e: np.ndarray, depth: np.ndarray, name: str) -> Bathymetry:
    dry = depth <= 0
    if dry.any():
        i, j = np.argwhere(dry)[0]
        raise GlideStationError(
            name, float(depth[i, j]), f"{int(dry.sum())} cells at or above sea level (first at "
            f"north {n[i]:.0f} m, east {e[j]:.0f} m): crop the grid to the water",
        )  # fmt: skip
    order_n, order_e = np.argsort(n), np.argsort(e)  # files may run north to south
    try:
        return Bathymetry.from_arrays(n[order_n], e[order_e], depth[order_n][:, order_e])
    except ValueError as err:
        raise GlideStationError(name, None, str(err).splitlines()[-1].strip()) from None

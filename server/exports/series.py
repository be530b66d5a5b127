"""A run as the arrays its exports write: time, positions, depth, attitude and simulated CTD.

The run's full-rate trajectory file (as far as it is written) gives the true state at every
control update. The instruments are then simulated over it the way the vehicle would carry
them, from one generator seeded with the mission's seed, so an export is reproducible:

- a CTD (``sim_core.sensors.Ctd``) in the mission environment's water;
- GPS (``sim_core.sensors.Gps``) only while the hull is at the surface, as the mission layer
  counts it (``missions.behaviours.surface.AT_SURFACE_M``), after its time to first fix;
- dead reckoning (``sim_core.sensors.DeadReckoning``) under water from the recorded heading,
  pitch and speed through the water, reset by every fix. Each surfacing after a dive gives the
  dive's depth-averaged current (fix minus dead-reckoned position over the dive time). The
  positions are the vehicle's own real-time estimate, not smoothed afterwards, so they jump at
  the first fix after a dive as a real glider's log does.

Local north/east become latitude/longitude on the mission origin's tangent plane.
"""

from __future__ import annotations

import csv
import math
from array import array
from collections.abc import Iterator
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path

import numpy as np

from missions.behaviours.surface import AT_SURFACE_M
from missions.geodesy import LocalFrame
from missions.navigation import read_nav
from missions.schema import Mission
from missions.validation import parse_mission
from sim_core import Environment
from sim_core.sensors import Attitude, Ctd, DeadReckoning, Gps, Surfacing
from sim_core.trajectory import Trajectory

from ..db.models import RunRecord
from ..problems import NOT_FOUND, ApiProblem
from ..telemetry import trajectory_path, whole_lines
from .profiles import Profiles, split_profiles

# the trajectory columns an export reads
_READ = ("t_s", "north_m", "east_m", "depth_m", "roll_deg", "pitch_deg", "yaw_deg",
         "speed_mps", "vertical_speed_mps")  # fmt: skip


@dataclass(frozen=True)
class Dive:
    """One dive between two GPS fixes and the depth-averaged current it gave."""

    start_s: float  # the last fix before it (run time)
    end_s: float  # the first fix after it
    mid_lat_deg: float  # position estimate at the middle of the dive
    mid_lon_deg: float
    u_mps: float  # eastward
    v_mps: float  # northward


@dataclass(frozen=True)
class RunSeries:
    """Every sample of a run, one array entry per control update, oldest first."""

    run_id: int
    status: str
    mission: Mission
    started_at: datetime  # wall-clock UTC of the run's start: sample time 0
    t_s: np.ndarray  # run time
    time_s: np.ndarray  # seconds since 1970-01-01 UTC
    depth_m: np.ndarray  # true depth of the body origin
    lat_deg: np.ndarray  # the vehicle's position: GPS fix or dead reckoning
    lon_deg: np.ndarray
    gps: np.ndarray  # bool: the position is a GPS fix taken at this instant
    roll_deg: np.ndarray
    pitch_deg: np.ndarray
    heading_deg: np.ndarray  # [0, 360)
    vertical_speed_mps: np.ndarray  # positive rising
    pressure_dbar: np.ndarray  # simulated CTD
    temperature_c: np.ndarray  # NaN where the water has no temperature profile
    conductivity_spm: np.ndarray
    salinity: np.ndarray
    density_kgm3: np.ndarray  # in-situ, of the environment's water at the true depth
    profiles: Profiles
    dives: list[Dive]

    @property
    def deployment(self) -> tuple[float, float, float]:
        """(time since 1970 s, latitude, longitude) of the launch."""
        return float(self.time_s[0]), float(self.lat_deg[0]), float(self.lon_deg[0])

    def dive_at(self, t_s: float) -> Dive | None:
        """The dive that run time ``t_s`` lies in (None before the dive has surfaced)."""
        return next((d for d in self.dives if d.start_s <= t_s <= d.end_s), None)


def _lines(path: Path) -> Iterator[str]:
    """The file's complete lines, one at a time (a long run's file is large)."""
    tail = b""
    for chunk in whole_lines(path):
        *lines, tail = (tail + chunk).split(b"\n")
        yield from (line.decode("utf-8") for line in lines)


def _read_trajectory(path: Path) -> dict[str, np.ndarray]:
    rows = csv.reader(_lines(path))
    header = next(rows, None)
    if header is None:
        return {}
    where = [header.index(k) for k in _READ]
    cols = [array("d") for _ in _READ]  # 8 bytes a value, not a Python float each
    for row in rows:
        for col, i in zip(cols, where, strict=True):
            cell = row[i]
            col.append(float(cell) if cell not in ("", "None") else math.nan)
    return _increasing({k: np.frombuffer(c, dtype=float) for k, c in zip(_READ, cols, strict=True)})


def trajectory_columns(trajectory: Trajectory, env: Environment) -> dict[str, np.ndarray]:
    """The trajectory-file columns an export reads, from a run flown outside the server (as
    its telemetry recorder would have written them, with the simulated state as navigation)."""
    rows = [read_nav(float(t), x, env, 0.0) for t, x in zip(trajectory.t, trajectory.states,
                                                              strict=True)]  # fmt: skip
    cols = {
        "t_s": np.asarray(trajectory.t, dtype=float),
        "north_m": np.array([n.north_m for n in rows]),
        "east_m": np.array([n.east_m for n in rows]),
        "depth_m": np.array([n.depth_m for n in rows]),
        "roll_deg": np.degrees([n.roll_rad for n in rows]),
        "pitch_deg": np.degrees([n.pitch_rad for n in rows]),
        "yaw_deg": np.degrees([n.yaw_rad for n in rows]),
        "speed_mps": np.array([n.speed_mps for n in rows]),
        "vertical_speed_mps": np.array([n.vertical_speed_mps for n in rows]),
    }
    return _increasing(cols)


def _increasing(cols: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Strictly increasing time: a sample repeated at the same instant adds nothing."""
    t = cols["t_s"]
    keep = np.concatenate([[True], t[1:] > np.maximum.accumulate(t)[:-1]])
    return {k: v[keep] for k, v in cols.items()}


def load(record: RunRecord, data_dir: Path) -> RunSeries:
    """The series of a stored run; 404 while it has no trajectory samples."""
    path = trajectory_path(data_dir, record.id)
    cols = _read_trajectory(path) if path.is_file() else {}
    if len(cols.get("t_s", ())) < 2:
        raise ApiProblem(
            404, f"run {record.id} has no trajectory yet (it is {record.status})", type_=NOT_FOUND
        )
    mission = parse_mission(record.mission)
    started = record.started_at or record.created_at
    return build(record.id, record.status, mission, started, cols)


def build(
    run_id: int, status: str, mission: Mission, started_at: datetime, cols: dict[str, np.ndarray]
) -> RunSeries:
    """Simulate the instruments over a recorded trajectory (``cols`` as in the CSV file)."""
    env = mission.environment
    frame = LocalFrame(mission.origin.lat_deg, mission.origin.lon_deg)
    t, depth = cols["t_s"], cols["depth_m"]
    n = len(t)
    rng = np.random.default_rng(mission.seed)
    ctd, gps, dr = Ctd(), Gps(surface_depth_m=AT_SURFACE_M), DeadReckoning()
    dr.set_position(float(t[0]), float(cols["north_m"][0]), float(cols["east_m"][0]))
    north, east = np.empty(n), np.empty(n)
    is_fix = np.zeros(n, dtype=bool)
    scan = np.full((n, 4), np.nan)  # pressure, temperature, conductivity, salinity
    for i in range(n):
        ti = float(t[i])
        x = np.array([cols["north_m"][i], cols["east_m"][i], depth[i]])
        s = ctd.update_at(ti, float(depth[i]), env, rng)
        if s is not None:
            scan[i] = (s.pressure_dbar, s.temperature_c, s.conductivity_spm, s.practical_salinity)
        fix = gps.update(ti, x, rng)
        attitude = Attitude(
            ti, *(math.radians(float(cols[k][i])) for k in ("roll_deg", "pitch_deg", "yaw_deg"))
        )
        estimate = dr.advance(ti, attitude, float(cols["speed_mps"][i]), fix)
        if fix is not None and fix.t_s == ti:
            north[i], east[i], is_fix[i] = fix.north_m, fix.east_m, True
        elif estimate is not None:
            north[i], east[i] = estimate.north_m, estimate.east_m
    lat, lon = frame.to_geodetic_arrays(north, east)
    return RunSeries(
        run_id=run_id,
        status=status,
        mission=mission,
        started_at=started_at,
        t_s=t,
        time_s=started_at.timestamp() + t,
        depth_m=depth,
        lat_deg=lat,
        lon_deg=lon,
        gps=is_fix,
        roll_deg=cols["roll_deg"],
        pitch_deg=cols["pitch_deg"],
        heading_deg=np.mod(cols["yaw_deg"], 360.0),
        vertical_speed_mps=cols["vertical_speed_mps"],
        pressure_dbar=scan[:, 0],
        temperature_c=scan[:, 1],
        conductivity_spm=scan[:, 2],
        salinity=scan[:, 3],
        density_kgm3=np.interp(np.maximum(depth, 0.0), *env.density_table[:2]),
        profiles=split_profiles(t, depth, cols["vertical_speed_mps"]),
        dives=[_dive(s, t, lat, lon) for s in dr.surfacings],
    )


def _dive(s: Surfacing, t: np.ndarray, lat: np.ndarray, lon: np.ndarray) -> Dive:
    mid = 0.5 * (s.dive_start_s + s.fix_s)
    return Dive(
        start_s=s.dive_start_s, end_s=s.fix_s,
        mid_lat_deg=float(np.interp(mid, t, lat)), mid_lon_deg=float(np.interp(mid, t, lon)),
        u_mps=s.current_east_mps, v_mps=s.current_north_mps,
    )  # fmt: skip

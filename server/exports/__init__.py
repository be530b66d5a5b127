"""Exports of a run in the glider community's NetCDF formats: the IOOS Glider DAC 2.0
trajectory file and the OceanGliders OG1 format. Every value in them is simulated, and the
files say so."""

from __future__ import annotations

from collections.abc import Callable
from datetime import datetime
from pathlib import Path
from typing import Literal

from missions.runner import MissionResult
from missions.schema import Mission

from ..db.models import RunRecord
from . import glider_dac, og1
from .series import RunSeries, build, load, trajectory_columns

Convention = Literal["glider-dac", "og1"]
WRITERS: dict[str, Callable[[RunSeries], bytes]] = {
    "glider-dac": glider_dac.export,
    "og1": og1.export,
}


def netcdf(record: RunRecord, data_dir: Path, convention: Convention) -> bytes:
    """A stored run (finished or still flying, as far as written) as a NetCDF file."""
    return WRITERS[convention](load(record, data_dir))


def write_flown(
    result: MissionResult, mission: Mission, started_at: datetime, out: Path
) -> dict[str, Path]:
    """Both files of a mission flown outside the server (``glidestation run --out``), as run 0:
    ``run.nc`` (Glider DAC) and ``run-og1.nc``."""
    columns = trajectory_columns(result.trajectory, mission.environment)
    series = build(0, result.status, mission, started_at, columns)
    paths = {"glider-dac": out / "run.nc", "og1": out / "run-og1.nc"}
    out.mkdir(parents=True, exist_ok=True)
    for convention, path in paths.items():
        path.write_bytes(WRITERS[convention](series))
    return paths

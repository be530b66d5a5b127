"""``glidestation ensemble`` and ``glidestation sweep`` as a user runs them: subprocesses on the
default local Dask cluster, writing their results and figures."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import netCDF4
import yaml

ROOT = Path(__file__).resolve().parent.parent
MISSION = {
    "name": "short route",
    "vehicle": "slocum",
    "origin": {"lat_deg": 40.5, "lon_deg": -70.0},
    "behaviours": [
        {
            "type": "goto",
            "capture_radius_m": 40,
            "profile": {"top_depth_m": 5, "bottom_depth_m": 40},
            "waypoints": [{"north_m": 250, "east_m": 0}],
        }
    ],
}


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "server.cli", *args],
        cwd=ROOT, capture_output=True, text=True, timeout=180,
    )  # fmt: skip


def test_ensemble_writes_members_summary_and_netcdf(tmp_path: Path) -> None:
    mission = tmp_path / "short.yaml"
    mission.write_text(yaml.safe_dump(MISSION))
    perturb = tmp_path / "p.yaml"
    perturb.write_text(yaml.safe_dump({"start": {"north_m": {"dist": "normal", "std": 5}}}))
    out = tmp_path / "out"
    r = _cli("ensemble", str(mission), "--members", "3", "--workers", "1", "--seed", "2",
             "--perturbations", str(perturb), "--out", str(out), "--json")  # fmt: skip
    assert r.returncode == 0, r.stderr
    brief = json.loads(r.stdout)
    assert brief["members"] == 3 and brief["status"] == {"completed": 3}
    rows = list(csv.DictReader((out / "members.csv").open()))
    assert [row["index"] for row in rows] == ["0", "1", "2"]
    assert len({row["draw.start.north_m"] for row in rows}) == 3
    summary = json.loads((out / "summary.json").read_text())
    assert summary["arrival_s"][0]["reached"] == 3 and summary["seed"] == 2
    with netCDF4.Dataset(out / "ensemble.nc") as nc:
        assert nc.dimensions["member"].size == 3


def test_sweep_writes_points_and_figures(tmp_path: Path) -> None:
    spec = {
        "name": "small", "evaluate": "steady_glide", "vehicle": "slocum",
        "grid": {"net_buoyancy_kg": [-0.1, -0.2], "pitch_deg": [-20, -30, -40]},
        "outputs": ["speed_mps", "horizontal_speed_mps"],
        "plots": [{"file": "speed.png", "x": "pitch_deg", "y": ["speed_mps"],
                   "series": "net_buoyancy_kg"}],
    }  # fmt: skip
    path = tmp_path / "spec.yaml"
    path.write_text(yaml.safe_dump(spec))
    out = tmp_path / "out"
    r = _cli("sweep", str(path), "--workers", "1", "--out", str(out), "--json")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["points"] == 6
    assert (out / "speed.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    rows = list(csv.DictReader((out / "points.csv").open()))
    assert len(rows) == 6 and all(float(row["speed_mps"]) > 0 for row in rows)


def test_bad_input_exits_2_naming_the_field(tmp_path: Path) -> None:
    path = tmp_path / "spec.yaml"
    path.write_text(yaml.safe_dump({"name": "x", "evaluate": "steady_glide", "vehicle": "slocum",
                                    "grid": {"pitch": [1]}, "outputs": ["speed_mps"]}))  # fmt: skip
    r = _cli("sweep", str(path))
    assert r.returncode == 2 and "parameter 'pitch'" in r.stderr
    mission = tmp_path / "m.yaml"
    mission.write_text(yaml.safe_dump(MISSION))
    bad = tmp_path / "p.yaml"
    bad.write_text(yaml.safe_dump({"vehicle": {"drag_scale": {"dist": "cauchy"}}}))
    r = _cli("ensemble", str(mission), "--members", "2", "--perturbations", str(bad))
    assert r.returncode == 2 and "perturbations.vehicle.drag_scale" in r.stderr
    r = _cli("ensemble", str(mission), "--members", "0")
    assert r.returncode == 2 and "positive whole number" in r.stderr

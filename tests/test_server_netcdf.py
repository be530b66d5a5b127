"""NetCDF exports end to end over real HTTP and a real WebSocket: a ``glidestation serve``
subprocess flies a two-yo Slocum mission in layered TEOS-10 water, the stream follows it, then
the Glider DAC and OG1 files are checked against the run and with the IOOS compliance-checker.

What the compliance tests assert, and why:

- Glider DAC (``gliderdac`` plugin, strict): every high- and medium-priority check scores
  full marks. Of the low-priority ones exactly one may fail, "File has NCEI approved project,
  institution, platform_type, and instrument": a simulated run's project, institution,
  platform id and CTD make cannot be in NCEI's lists of real ones, and the file must not
  pretend they are. The plugin fetches NCEI's vocabulary tables over the network when it
  starts; the tests run offline, so they hand it the copies the plugin itself ships
  (``cc_plugin_glider/tests/data``) for exactly those two addresses.
- OG1 (``og`` plugin): every check scores full marks except that the one that downloads the
  NERC OG1 parameter collection (``check_variables_og1_url``) is skipped, as it cannot reach
  the vocabulary server offline; the test checks what it can of it offline instead: every
  measurement variable has a ``long_name`` and an ``http://`` OG1 vocabulary URI ending in
  ``/``.
- Both also pass the CF checker of the version they declare (CF-1.6, CF-1.10), except CF's
  low-priority preference for calendar "standard" over the "gregorian" the DAC requires.
"""

from __future__ import annotations

import csv
import io
import json
import subprocess
import sys
import time
from datetime import datetime
from itertools import pairwise
from pathlib import Path

import cc_plugin_glider
import gsw
import httpx
import netCDF4
import numpy as np
import pytest
import requests
import yaml
from compliance_checker.runner import CheckSuite, ComplianceChecker
from server_harness import TOKEN, Server, assert_problem, example
from websockets.exceptions import ConnectionClosed
from websockets.sync.client import connect

from missions.behaviours.surface import AT_SURFACE_M
from missions.geodesy import LocalFrame
from missions.validation import parse_mission
from server.client import GlideStation
from sim_core.sensors import water_at

CURRENT_EN = (0.1, 0.05)  # east, north m/s
MISSION = {
    "schema": "glidestation.mission/1",
    "name": "Slocum CTD yo-yo",
    "vehicle": "slocum",
    "origin": {"lat_deg": 40.5, "lon_deg": -70.0},
    "environment": {
        "density": {
            "model": "teos10",
            "depth_m": [0, 20, 60],
            "practical_salinity": [35.0, 35.2, 35.4],
            "temperature_c": [19.0, 15.0, 12.0],
            "latitude_deg": 40.5,
            "longitude_deg": -70.0,
        },
        "current": {"velocity_ned_mps": [[[CURRENT_EN[1], CURRENT_EN[0], 0.0]]]},
    },
    "behaviours": [
        {
            "type": "yo",
            "count": 2,
            "heading_deg": 90,
            "profile": {"top_depth_m": 3, "bottom_depth_m": 40},
        }
    ],
    "surfacing": {"every_yos": 1, "gps_fix_s": 60, "comms_s": 60},
}
ENV = parse_mission(MISSION).environment
PLUGIN_DATA = Path(cc_plugin_glider.__file__).parent / "tests" / "data"
NCEI_TABLES = {  # the addresses the Glider DAC plugin reads its vocabularies from
    "https://www.ncei.noaa.gov/access/metadata/landing-page/bin/iso?id=gov.noaa.nodc:IOOS-NGDAC;"
    "view=xml;responseType=text/xml": PLUGIN_DATA / "ncei_metadata.xml",
    "https://www.ncei.noaa.gov/data/oceans/ncei/vocabulary/seanames.xml": PLUGIN_DATA
    / "seanames.xml",
}
NCEI_TABLES_CHECK = "File has NCEI approved project, institution, platform_type, and instrument"


def _f(values: object) -> np.ndarray:
    """Plain floats (masked entries NaN), which ``pytest.approx`` compares."""
    return np.ma.filled(np.ma.asarray(values, dtype=float), np.nan)


def _ws_url(server: Server, run_id: int) -> str:
    return (
        f"ws{server.url.removeprefix('http')}/api/v1/runs/{run_id}/stream?rate_hz=10&token={TOKEN}"
    )


@pytest.fixture(scope="module")
def flown(server: Server, gs: GlideStation, tmp_path_factory: pytest.TempPathFactory) -> dict:
    """Create, validate, plan and fly the mission (streamed, then at max speed); its files."""
    assert gs.validate(MISSION)["valid"] is True
    mission_id = gs.create_mission(MISSION)["id"]
    checked = gs.validate_mission(mission_id)
    plan = gs.plan_mission(mission_id)
    assert checked["duration_s"] > 600 and plan["duration_s"] > 600
    run_id = gs.start_run(mission_id, speed=10)["id"]
    frames = []
    with connect(_ws_url(server, run_id)) as ws, pytest.raises(ConnectionClosed) as closed:
        while True:
            frames.append(json.loads(ws.recv(timeout=60)))
            if len(frames) == 5:  # followed live for a while: now as fast as possible
                assert gs.set_run_speed(run_id, "max")["speed"] == "max"
    assert closed.value.rcvd is not None and closed.value.rcvd.code == 1000
    run = gs.wait_for_run(run_id, timeout=60)
    out = tmp_path_factory.mktemp("nc")
    files = {}
    for convention in ("glider-dac", "og1"):
        files[convention] = out / f"{convention}.nc"
        files[convention].write_bytes(gs.download_netcdf(run_id, convention))
    rows = list(csv.DictReader(io.StringIO(gs.download(run_id, "trajectory.csv"))))
    return {
        "run": run, "frames": frames, "files": files, "telemetry": gs.telemetry(run_id),
        "trajectory": {k: np.array([float(r[k]) for r in rows])
                       for k in ("t_s", "north_m", "east_m", "depth_m")},
    }  # fmt: skip


def test_the_run_streamed_and_completed(flown: dict) -> None:
    run, frames = flown["run"], flown["frames"]
    assert run["status"] == "completed" and run["summary"]["dives"] == 2
    live = [f for f in frames if f["status"] == "running"]
    assert len(live) >= 5 and frames[-1]["status"] == "completed"
    assert all(b["t_s"] >= a["t_s"] for a, b in pairwise(live))
    assert flown["telemetry"]["count"] > 10


def test_glider_dac_file_holds_the_run(flown: dict) -> None:
    run, traj = flown["run"], flown["trajectory"]
    with netCDF4.Dataset(flown["files"]["glider-dac"]) as ds:
        time, depth = ds["time"][:], ds["depth"][:]
        assert len(time) == len(traj["t_s"]) > 100
        assert np.all(np.diff(time) > 0)
        started = datetime.fromisoformat(run["started_at"]).timestamp()
        assert _f(time) == pytest.approx(started + traj["t_s"], abs=1e-3)
        assert _f(depth) == pytest.approx(traj["depth_m"], abs=1e-9)
        # the decimated telemetry the API serves says the same
        tel = flown["telemetry"]["columns"]
        assert _f(np.interp(tel["t_s"], traj["t_s"], depth)) == pytest.approx(
            tel["depth_m"], abs=1e-6
        )

        lat, lon, lat_qc = ds["lat"][:], ds["lon"][:], ds["lat_qc"][:]
        assert not np.ma.is_masked(lat) and np.array_equal(lat_qc, ds["lon_qc"][:])
        frame = LocalFrame(40.5, -70.0)
        local = np.array([frame.to_local(a, b) for a, b in zip(lat, lon, strict=True)])
        true = np.column_stack([traj["north_m"], traj["east_m"]])
        assert np.abs(local).max() < 1000  # the mission area: a few hundred metres of yo-yo
        fixes = lat_qc == 0
        assert fixes.sum() > 10 and set(np.unique(lat_qc)) == {0, 8}
        assert depth[fixes].max() < AT_SURFACE_M  # GPS only with the antenna out of the water
        assert np.abs(local[fixes] - true[fixes]).max() < 10  # 2 m noise per axis
        under = depth > 5  # dead reckoned: off the truth by its error, but not far
        assert np.all(lat_qc[under] == 8) and np.abs(local[under] - true[under]).max() < 100

        # the simulated CTD reads the environment's water
        p_true, t_true, s_true = water_at(ENV, depth)
        temperature, salinity = ds["temperature"][:], ds["salinity"][:]
        conductivity, pressure = ds["conductivity"][:], ds["pressure"][:]
        assert _f(temperature) == pytest.approx(t_true, abs=0.01)  # 5 sigma of the noise
        # 5 sigma: the conductivity and temperature noise give salinity about 0.003
        assert _f(salinity) == pytest.approx(s_true, abs=0.016)
        assert _f(pressure) == pytest.approx(p_true, abs=0.25)
        assert gsw.SP_from_C(_f(conductivity) * 10, _f(temperature), _f(pressure)) == pytest.approx(
            salinity, abs=1e-9
        )
        z, rho, _ = ENV.density_table
        assert _f(ds["density"][:]) == pytest.approx(np.interp(depth, z, rho))
        assert set(np.unique(ds["temperature_qc"][:])) == {0}

        # two yos: four profiles down and up the 3-40 m band (the run ends in the last climb)
        profile = ds["profile_id"][:]
        assert sorted(set(profile.compressed())) == [0, 1, 2, 3]
        for k in range(4):
            rows = profile.filled(-1) == k
            assert np.ptp(depth[rows]) > (30 if k < 3 else 20)
            assert np.sign(depth[rows][-1] - depth[rows][0]) == (1 if k % 2 == 0 else -1)
            assert _f(ds["profile_time"][:][rows]) == pytest.approx(time[rows].mean())
        # the first dive's depth-averaged current is the water's
        u, v = ds["u"][:], ds["v"][:]
        assert u.count() > 0 and np.array_equal(u.mask, v.mask)
        assert _f(u.compressed()) == pytest.approx(CURRENT_EN[0], abs=0.02)
        assert _f(v.compressed()) == pytest.approx(CURRENT_EN[1], abs=0.02)

        # simulated, and said so
        for text in (ds.source, ds.comment, ds.title, ds.summary, ds["instrument_ctd"].comment,
                     ds["platform"].comment):  # fmt: skip
            assert "SIMULATED" in text
        assert ds.platform_type == "Slocum Glider" and ds.featureType == "trajectory"
        assert ds["trajectory"][:].tobytes().decode().startswith("slocum-")


def test_og1_file_holds_the_same_run(flown: dict) -> None:
    with (
        netCDF4.Dataset(flown["files"]["og1"]) as og,
        netCDF4.Dataset(flown["files"]["glider-dac"]) as dac,
    ):
        assert og.dimensions["N_MEASUREMENTS"].size == dac.dimensions["time"].size
        for og_name, dac_name, scale in (
            ("TIME", "time", 1), ("LATITUDE", "lat", 1), ("LONGITUDE", "lon", 1),
            ("DEPTH", "depth", 1), ("PRES", "pressure", 1), ("TEMP", "temperature", 1),
            ("PSAL", "salinity", 1), ("CNDC", "conductivity", 10), ("DENSITY", "density", 1),
        ):  # fmt: skip
            assert _f(og[og_name][:]) == pytest.approx(_f(dac[dac_name][:]) * scale), og_name
        fixes = dac["lat_qc"][:] == 0
        gps_lat = og["LATITUDE_GPS"][:]
        assert np.array_equal(~gps_lat.mask, fixes)
        assert _f(gps_lat.compressed()) == pytest.approx(og["LATITUDE"][:][fixes])
        assert _f(og["TIME_GPS"][:].compressed()) == pytest.approx(og["TIME"][:][fixes])
        phase, depth = og["PHASE"][:], og["DEPTH"][:]
        w = np.gradient(depth)
        assert np.all(w[phase == 2] > -0.5) and np.all(w[phase == 1] < 0.5)
        assert set(np.unique(phase)) == {1, 2, 3, 5}  # 5: turning at the bottom
        assert depth[phase == 5].min() > 30
        assert _f(og["DEPLOYMENT_LATITUDE"][...]) == pytest.approx(40.5)
        assert og["TRAJECTORY"][...] == dac["trajectory"][:].tobytes().decode()
        assert "SIMULATED" in og.source and "SIMULATED" in og["PLATFORM_MODEL"].comment
        for name, var in og.variables.items():
            if var.dimensions == ("N_MEASUREMENTS",) and not name.endswith("_QC"):
                assert var.vocabulary == f"http://vocab.nerc.ac.uk/collection/OG1/current/{name}/"
                assert var.long_name


def _check(path: Path, checker: str, out: Path, skip: list[str] | None = None) -> dict:
    CheckSuite.load_all_available_checkers()
    _, errors = ComplianceChecker.run_checker(
        str(path), [checker], 0, "strict", skip_checks=skip or [],
        output_filename=str(out), output_format="json",
    )  # fmt: skip
    assert not errors
    return next(iter(json.loads(out.read_text()).values()))


def _failed(report: dict, level: str) -> dict[str, list[str]]:
    return {c["name"]: c["msgs"] for c in report[level] if c["value"][0] != c["value"][1]}


@pytest.fixture()
def ncei_tables(monkeypatch: pytest.MonkeyPatch) -> None:
    """The plugin's own copies of NCEI's tables at their addresses; nothing else is reachable."""

    class Answer:
        def __init__(self, path: Path) -> None:
            self.text = path.read_text(encoding="utf-8")
            self.content = self.text.encode("utf-8")

        def raise_for_status(self) -> None:
            pass

    def get(url: str, *args: object, **kw: object) -> Answer:
        if url not in NCEI_TABLES:
            raise requests.ConnectionError(f"no network for {url}")
        return Answer(NCEI_TABLES[url])

    monkeypatch.setattr(requests, "get", get)


@pytest.mark.usefixtures("ncei_tables")
def test_glider_dac_file_passes_the_compliance_checker(flown: dict, tmp_path: Path) -> None:
    report = _check(flown["files"]["glider-dac"], "gliderdac", tmp_path / "dac.json")
    assert len(report["high_priorities"]) >= 10
    assert _failed(report, "high_priorities") == {}
    assert _failed(report, "medium_priorities") == {}
    low = _failed(report, "low_priorities")
    assert set(low) <= {NCEI_TABLES_CHECK}, low
    assert all("authority table" in m for m in low.get(NCEI_TABLES_CHECK, [])), low
    # and the CF version it declares (the standard name table is the checker's packaged one);
    # CF's one low-priority remark is that it prefers calendar "standard" to the "gregorian"
    # the DAC requires of time
    cf = _check(flown["files"]["glider-dac"], "cf:1.6", tmp_path / "cf.json")
    assert _failed(cf, "high_priorities") == {} and _failed(cf, "medium_priorities") == {}
    assert set(_failed(cf, "low_priorities")) <= {"§4.4.1 Calendar"}


def test_og1_file_passes_the_compliance_checker(flown: dict, tmp_path: Path) -> None:
    report = _check(flown["files"]["og1"], "og", tmp_path / "og.json",
                    skip=["check_variables_og1_url"])  # fmt: skip
    names = {c["name"] for c in report["all_priorities"]}
    assert {"Check for mandatory variables.", "Check for mandatory global attributes.",
            "dates should be formatted as YYYYmmddTHHMMss"} <= names  # fmt: skip
    for level in ("high_priorities", "medium_priorities", "low_priorities"):
        assert _failed(report, level) == {}, level
    cf = _check(flown["files"]["og1"], "cf:1.10", tmp_path / "cf.json")
    for level in ("high_priorities", "medium_priorities", "low_priorities"):
        assert _failed(cf, level) == {}, level


def test_a_run_still_flying_exports_what_it_has_flown(gs: GlideStation) -> None:
    run_id = gs.start_run(gs.create_mission(example("slocum_route"))["id"], speed=100)["id"]
    try:
        deadline = time.monotonic() + 30
        while (status := gs.run_status(run_id))["sim_time_s"] < 300:
            assert status["status"] in ("queued", "running") and time.monotonic() < deadline
            time.sleep(0.1)
        data = gs.download_netcdf(run_id)
    finally:
        gs.stop_run(run_id)
    with netCDF4.Dataset("partial.nc", memory=data) as ds:
        assert len(ds["time"]) > 50 and np.all(np.diff(ds["time"][:]) > 0)
        assert "(running)" in ds.source
        # the route's default water: 19 °C and 35 at every depth
        assert _f(ds["temperature"][:]) == pytest.approx(19.0, abs=0.01)
        assert _f(ds["salinity"][:]) == pytest.approx(35.0, abs=0.01)


def _pool_run(gs: GlideStation) -> int:
    run_id = gs.start_run(gs.create_mission(example("hsug_pool"))["id"], speed="max")["id"]
    assert gs.wait_for_run(run_id, timeout=60)["status"] == "completed"
    return run_id


def test_constant_density_water_exports_missing_ctd_values(gs: GlideStation) -> None:
    """The HSUG pool is given as a constant density: no temperature or salinity to read."""
    run_id = _pool_run(gs)
    with netCDF4.Dataset("pool.nc", memory=gs.download_netcdf(run_id)) as ds:
        for name in ("temperature", "conductivity", "salinity"):
            assert ds[name][:].count() == 0 and set(np.unique(ds[f"{name}_qc"][:])) == {9}
        assert ds["pressure"][:].count() == len(ds["time"])
        assert _f(ds["density"][:]) == pytest.approx(1000.0)
        assert ds.platform_type == "Simulated glider (hsug)"
    with netCDF4.Dataset("pool-og1.nc", memory=gs.download_netcdf(run_id, "og1")) as og:
        assert og["TEMP"][:].count() == 0 and set(np.unique(og["TEMP_QC"][:])) == {9}


def test_bad_requests_are_problems(server: Server, gs: GlideStation, http: httpx.Client) -> None:
    body = assert_problem(http.get("/runs/1/telemetry.nc", params={"convention": "argo"}), 422)
    assert "convention" in json.dumps(body)
    assert_problem(http.get("/runs/99999/telemetry.nc"), 404)
    # a run whose trajectory file is gone (or was never written) has nothing to export
    run_id = _pool_run(gs)
    assert http.get(f"/runs/{run_id}/telemetry.nc").status_code == 200
    (server.data_dir / "runs" / str(run_id) / "trajectory.csv").unlink()
    body = assert_problem(http.get(f"/runs/{run_id}/telemetry.nc"), 404)
    assert "no trajectory" in body["detail"]


def test_the_export_is_documented_in_openapi(http: httpx.Client) -> None:
    spec = http.get("/openapi.json").json()
    op = spec["paths"]["/api/v1/runs/{run_id}/telemetry.nc"]["get"]
    assert "application/x-netcdf" in op["responses"]["200"]["content"]
    (param,) = [p for p in op["parameters"] if p["name"] == "convention"]
    assert param["schema"]["enum"] == ["glider-dac", "og1"]
    assert param["schema"]["default"] == "glider-dac"


def test_cli_run_writes_both_files(tmp_path: Path) -> None:
    """``glidestation run --out`` exports the mission it flew without a server (as run 0)."""
    mission = tmp_path / "yo.yaml"
    mission.write_text(yaml.safe_dump(MISSION))
    r = subprocess.run(
        [sys.executable, "-m", "server.cli", "run", str(mission), "--out", str(tmp_path / "out"),
         "--json"], capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    with netCDF4.Dataset(tmp_path / "out" / "run.nc") as ds:
        rows = list(csv.DictReader((tmp_path / "out" / "trajectory.csv").open()))
        assert len(ds["time"]) == len(rows) and np.all(np.diff(ds["time"][:]) > 0)
        assert sorted(set(ds["profile_id"][:].compressed())) == [0, 1, 2, 3]
        _, t_true, _ = water_at(ENV, _f(ds["depth"][:]))
        assert _f(ds["temperature"][:]) == pytest.approx(t_true, abs=0.01)
        assert ds["trajectory"][:].tobytes().decode().endswith("-run0")
    with netCDF4.Dataset(tmp_path / "out" / "run-og1.nc") as og:
        assert og.dimensions["N_MEASUREMENTS"].size == len(rows)

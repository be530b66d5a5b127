"""Run telemetry over real HTTP: a ``glidestation serve`` subprocess storing one sample per
``EVERY_S`` of simulated time.

A short pool mission flown at max speed has a series that covers the run and agrees with its
summary; time ranges and decimation filter it; the CSV and JSON downloads agree with the query;
the full-rate file has every control update. A 1x run shows its telemetry growing while it
flies. Unknown runs answer 404, bad ranges 422 naming the parameter.
"""

from __future__ import annotations

import csv
import io
import json
import time
from collections.abc import Iterator
from itertools import pairwise

import httpx
import pytest
from server_harness import Databases, Server, assert_problem, example

from server.client import GlideStation
from server.telemetry import COLUMNS

SHORT = "hsug_pool"  # 86 s of simulated time, one control update a second
EVERY_S = 2.0  # the server's decimation: small enough to see a 1x run grow within seconds
CONTROL_DT = 1.0


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory, databases: Databases) -> Iterator[Server]:
    s = Server(tmp_path_factory.mktemp("gs") / "data", database_url=databases.url())
    s.extra_env["GLIDESTATION_TELEMETRY_EVERY_S"] = str(EVERY_S)
    s.start()
    yield s
    s.kill()


@pytest.fixture(scope="module")
def flown(gs: GlideStation) -> dict:
    """A completed run of the short mission."""
    mission_id = gs.create_mission(example(SHORT))["id"]
    run = gs.wait_for_run(gs.start_run(mission_id, speed="max")["id"], timeout=60)
    assert run["status"] == "completed", run
    return run


def _rows(text: str) -> list[dict[str, str]]:
    return list(csv.DictReader(io.StringIO(text)))


def _gaps(t: list[float]) -> list[float]:
    return [b - a for a, b in pairwise(t)]


def test_series_covers_the_run(gs: GlideStation, flown: dict) -> None:
    series = gs.telemetry(flown["id"])
    cols, summary = series["columns"], flown["summary"]
    t = cols["t_s"]
    assert series["count"] == len(t) > 20
    assert t[0] == 0.0
    assert summary["duration_s"] - CONTROL_DT <= t[-1] <= summary["duration_s"]
    gaps = _gaps(t)
    assert all(EVERY_S - 1e-6 <= g <= EVERY_S + CONTROL_DT for g in gaps[:-1])
    assert 0 < gaps[-1] <= EVERY_S + CONTROL_DT  # the last sample is kept whatever its gap
    assert list(cols)[: len(COLUMNS)] == list(COLUMNS) and len(cols) > len(COLUMNS)
    assert all(len(v) == len(t) for v in cols.values())
    assert max(cols["depth_m"]) == pytest.approx(summary["max_depth_m"], abs=0.05)
    assert cols["energy_used_j"][-1] == pytest.approx(summary["energy_j"], rel=0.05)
    soc = cols["battery_soc"]
    assert soc[0] <= 1.0 and all(b <= a for a, b in pairwise(soc))
    assert {"glide"} <= set(cols["mode"]) <= {"glide", "surface", "hover", "propelled"}
    assert all(abs(p) < 60 for p in cols["pitch_deg"]) and max(cols["speed_mps"]) > 0.05


def test_time_range_and_decimation(gs: GlideStation, flown: dict) -> None:
    run_id = flown["id"]
    full = gs.telemetry(run_id)["columns"]["t_s"]
    window = gs.telemetry(run_id, start_s=20, end_s=60)
    t = window["columns"]["t_s"]
    assert t == [x for x in full if 20 <= x <= 60] and window["count"] == len(t)
    assert abs(len(t) - (60 - 20) / EVERY_S) <= 2
    coarse = gs.telemetry(run_id, every_s=10)
    tc = coarse["columns"]["t_s"]
    assert tc[0] == 0.0 and set(tc) <= set(full)
    assert all(g >= 10 - 1e-6 for g in _gaps(tc)) and all(g <= 10 + EVERY_S for g in _gaps(tc))
    assert abs(len(tc) - full[-1] / 10) <= 2
    assert gs.telemetry(run_id, every_s=EVERY_S / 4)["columns"]["t_s"] == full
    assert gs.telemetry(run_id, start_s=1e6)["count"] == 0
    both = gs.telemetry(run_id, start_s=30, end_s=70, every_s=15)["columns"]["t_s"]
    assert both[0] >= 30 and both[-1] <= 70 and 2 <= len(both) <= 3


def test_downloads_agree(gs: GlideStation, http: httpx.Client, flown: dict) -> None:
    run_id = flown["id"]
    series = gs.telemetry(run_id, start_s=10, every_s=5)
    as_json = json.loads(gs.download(run_id, "telemetry.json", start_s=10, every_s=5))
    assert as_json == series
    rows = _rows(gs.download(run_id, "telemetry.csv", start_s=10, every_s=5))
    assert len(rows) == series["count"] and list(rows[0]) == list(series["columns"])
    for name, values in series["columns"].items():
        got = [r[name] for r in rows]
        if name == "mode":
            assert got == values
        else:
            assert [float(g) for g in got] == pytest.approx(values)
    r = http.get(f"/runs/{run_id}/telemetry.csv")
    assert r.headers["content-type"].startswith("text/csv")
    assert "attachment" in r.headers["content-disposition"]


def test_full_rate_file(gs: GlideStation, flown: dict) -> None:
    run_id = flown["id"]
    stored = gs.telemetry(run_id)["columns"]
    rows = _rows(gs.download(run_id, "trajectory.csv"))
    assert len(rows) > len(stored["t_s"]) * 1.5
    assert list(rows[0]) == list(stored)
    t = [float(r["t_s"]) for r in rows]
    assert t[0] == 0.0 and t[-1] == pytest.approx(stored["t_s"][-1])
    assert all(g == pytest.approx(CONTROL_DT) for g in _gaps(t))
    by_t = {float(r["t_s"]): r for r in rows}  # the stored samples are rows of the file
    for i in (0, len(stored["t_s"]) // 2, -1):
        row = by_t[stored["t_s"][i]]
        assert float(row["depth_m"]) == pytest.approx(stored["depth_m"][i])
        assert row["mode"] == stored["mode"][i]
    with pytest.raises(ValueError):
        gs.download(run_id, "trajectory.nc")


def test_live_run_telemetry_grows(gs: GlideStation) -> None:
    run_id = gs.start_run(gs.create_mission(example(SHORT))["id"], speed=1)["id"]
    counts, lines = [], []
    deadline = time.monotonic() + 15
    while len(counts) < 3 or counts[-1] <= counts[0]:
        assert time.monotonic() < deadline, counts
        time.sleep(1.5)
        counts.append(gs.telemetry(run_id)["count"])
        lines.append(len(_rows(gs.download(run_id, "trajectory.csv"))))
    assert gs.run_status(run_id)["status"] == "running"
    assert counts == sorted(counts) and lines == sorted(lines) and lines[-1] > lines[0]
    t = gs.telemetry(run_id)["columns"]["t_s"]
    assert t[0] == 0.0 and t[-1] <= gs.run_status(run_id)["sim_time_s"] + CONTROL_DT
    gs.stop_run(run_id)


def test_unknown_runs_and_bad_ranges(http: httpx.Client, flown: dict) -> None:
    for kind in ("telemetry", "telemetry.csv", "telemetry.json", "trajectory.csv"):
        assert_problem(http.get(f"/runs/99999/{kind}"), 404)
    base = f"/runs/{flown['id']}/telemetry"
    for params, name in (
        ({"start_s": 50, "end_s": 10}, "end_s"),
        ({"start_s": -1}, "start_s"),
        ({"end_s": "soon"}, "end_s"),
        ({"every_s": 0}, "every_s"),
        ({"every_s": "nan"}, "every_s"),
    ):
        for suffix in ("", ".csv", ".json"):
            body = assert_problem(http.get(base + suffix, params=params), 422)
            assert any(i["path"].endswith(name) for i in body["issues"]), body
            assert name in body["detail"]

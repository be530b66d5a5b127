"""Mission runs over real HTTP: ``python -m server.cli serve`` as a subprocess, as in
``test_server_http``.

A short pool mission at max speed completes with its summary and events; a long route flown
at 1× pauses (sim time stands still), resumes, changes speed and stops; the concurrency cap
answers 429; a diverging custom vehicle fails the run and the server carries on; a SIGKILL
mid-run leaves that run ``interrupted`` and completed runs intact; mutating run endpoints
refuse a missing or wrong token.
"""

from __future__ import annotations

import copy
import time
from pathlib import Path

import httpx
import pytest
from server_harness import TOKEN, Databases, Server, assert_problem, auth, example

import sim_core
from server.client import ApiError, GlideStation

SHORT = "hsug_pool"  # 86 s of simulated time
LONG = "slocum_route"  # 8 hours: at real time it never finishes within a test
CAP = 4  # the default GLIDESTATION_MAX_CONCURRENT_RUNS


def _mission(gs: GlideStation, name: str) -> int:
    return gs.create_mission(example(name))["id"]


def _wait_status(gs: GlideStation, run_id: int, status: str, timeout: float = 20) -> dict:
    deadline = time.monotonic() + timeout
    while (run := gs.run_status(run_id))["status"] != status:
        assert time.monotonic() < deadline, run
        time.sleep(0.05)
    return run


def test_short_run_at_max_speed_completes(gs: GlideStation) -> None:
    mission_id = _mission(gs, SHORT)
    started = gs.start_run(mission_id, speed="max")
    assert started["status"] in ("queued", "running", "completed")
    assert started["speed"] == "max" and started["mission_id"] == mission_id
    run = gs.wait_for_run(started["id"], timeout=60)
    assert run["status"] == "completed", run
    assert run["progress"] == 1.0 and run["sim_time_s"] > 60
    assert run["summary"]["duration_s"] == pytest.approx(run["sim_time_s"])
    assert run["summary"]["dives"] == 3 and run["summary"]["energy_j"] > 0
    kinds = [e["kind"] for e in run["events"]]
    assert "dive" in kinds and all(e["t_s"] <= run["sim_time_s"] for e in run["events"])
    assert run["mission"]["name"] == example(SHORT)["name"]
    assert run["started_at"] <= run["finished_at"]
    page = gs.runs(mission_id=mission_id)
    assert [r["id"] for r in page["items"]] == [run["id"]] and page["total"] == 1
    assert gs.runs(limit=1, offset=0)["total"] >= 1


def test_pause_resume_speed_and_stop(gs: GlideStation, http: httpx.Client) -> None:
    run_id = gs.start_run(_mission(gs, LONG), speed=1)["id"]
    _wait_status(gs, run_id, "running")
    paused = gs.pause_run(run_id)
    assert paused["status"] == "paused"
    t0 = paused["sim_time_s"]
    time.sleep(1.0)
    assert gs.run_status(run_id)["sim_time_s"] == t0  # held between control updates

    assert gs.resume_run(run_id)["status"] == "running"
    time.sleep(1.0)
    t1 = gs.run_status(run_id)["sim_time_s"]
    assert 0.5 < t1 - t0 < 2.5  # about real time

    assert gs.set_run_speed(run_id, 100)["speed"] == 100
    time.sleep(1.0)
    t2 = gs.run_status(run_id)["sim_time_s"]
    assert t2 - t1 > 30  # about 100 s of simulation a second

    stopped = gs.stop_run(run_id)
    assert stopped["status"] == "stopped" and stopped["reason"] == "stopped by request"
    assert stopped["summary"]["status"] == "stopped" and stopped["finished_at"]
    assert stopped["sim_time_s"] >= t2
    for action in ("pause", "resume", "stop"):
        body = assert_problem(http.post(f"/runs/{run_id}/{action}", headers=auth()), 409)
        assert body["status_now"] == "stopped"
    speed = http.post(f"/runs/{run_id}/speed", json={"speed": 10}, headers=auth())
    assert_problem(speed, 409)


def _requested_surfacings(gs: GlideStation, run_id: int) -> list[dict]:
    return [e for e in gs.run_status(run_id)["events"]
            if e["kind"] == "surfaced" and e["data"].get("reason") == "requested"]  # fmt: skip


def test_surface_on_request_then_carry_on(gs: GlideStation, http: httpx.Client) -> None:
    # as fast as possible the route flies in a second or two: round it ten times, so that the
    # request cannot meet the route's end
    doc = example(LONG)
    doc["behaviours"][0]["waypoints"] *= 10
    run_id = gs.start_run(gs.create_mission(doc)["id"], speed="max")["id"]
    _wait_status(gs, run_id, "running")
    asked = gs.surface_run(run_id)["sim_time_s"]
    deadline = time.monotonic() + 60
    while not (requested := _requested_surfacings(gs, run_id)):
        assert time.monotonic() < deadline, gs.run_status(run_id)["events"][-5:]
        time.sleep(0.2)
    assert requested[0]["t_s"] >= asked
    deadline = time.monotonic() + 60
    while (run := gs.run_status(run_id))["events"][-1]["kind"] in ("surfaced", "gps_fix"):
        assert time.monotonic() < deadline, (run["status"], run["events"][-4:])
        time.sleep(0.2)  # the mission carries on after the fix and comms
    assert len(_requested_surfacings(gs, run_id)) == 1  # once per request
    assert gs.stop_run(run_id)["status"] == "stopped"
    assert_problem(http.post(f"/runs/{run_id}/surface", headers=auth()), 409)


def test_bad_requests_are_problems(gs: GlideStation, http: httpx.Client) -> None:
    assert assert_problem(http.get("/runs/999999"), 404)["detail"] == "no run 999999"
    assert_problem(http.post("/runs/999999/pause", headers=auth()), 404)
    assert_problem(http.post("/missions/999999/runs", json={}, headers=auth()), 404)
    mission_id = _mission(gs, SHORT)
    for bad in ({"speed": 5}, {"speed": "fast"}, {"speed": -1}, {"pace": 1}):
        body = assert_problem(
            http.post(f"/missions/{mission_id}/runs", json=bad, headers=auth()), 422
        )
        assert body["issues"], bad
    too_deep = gs.create_mission({**example(LONG), "safety": {"max_depth_m": 500}})
    body = assert_problem(
        http.post(f"/missions/{too_deep['id']}/runs", json={}, headers=auth()), 422
    )
    assert body["issues"][0]["path"] == "safety.max_depth_m"
    assert gs.runs(mission_id=too_deep["id"])["total"] == 0


def test_a_diverging_run_fails_and_the_server_carries_on(gs: GlideStation) -> None:
    vehicle = copy.deepcopy(sim_core.vehicle.read_vehicle_document("hsug"))
    vehicle["name"] = "hsug_stiff"
    # heave damping far too stiff for the physics step: the integration blows up
    vehicle["hydrodynamics"]["coefficients"]["Z_w"] = {"value": 1e7, "source": "test"}
    gs.create_vehicle(vehicle)
    mission = gs.create_mission({**example(SHORT), "vehicle": "hsug_stiff"})
    run = gs.wait_for_run(gs.start_run(mission["id"])["id"], timeout=60)
    assert run["status"] == "failed" and "diverged" in run["reason"], run
    assert any(e["kind"] == "failed" for e in run["events"])
    assert gs.health()["status"] == "ok"
    again = gs.wait_for_run(gs.start_run(_mission(gs, SHORT))["id"], timeout=60)
    assert again["status"] == "completed"


def test_concurrent_runs_are_capped(gs: GlideStation, http: httpx.Client) -> None:
    mission_id = _mission(gs, LONG)
    ids = [gs.start_run(mission_id, speed=1)["id"] for _ in range(CAP)]
    body = assert_problem(http.post(f"/missions/{mission_id}/runs", json={}, headers=auth()), 429)
    assert body["type"] == "urn:glidestation:problem:too-many-runs"
    assert all(gs.run_status(i)["status"] in ("queued", "running") for i in ids)
    for i in ids:
        assert gs.stop_run(i)["status"] == "stopped"
    freed = gs.start_run(mission_id, speed=1)["id"]  # a stopped run frees its place
    gs.stop_run(freed)


def test_run_endpoints_refuse_a_missing_or_wrong_token(
    server: Server, gs: GlideStation, http: httpx.Client
) -> None:
    mission_id = _mission(gs, SHORT)
    run_id = gs.wait_for_run(gs.start_run(mission_id)["id"], timeout=60)["id"]
    before = gs.runs()["total"]
    paths = [f"/missions/{mission_id}/runs"] + [
        f"/runs/{run_id}/{a}" for a in ("pause", "resume", "speed", "stop")
    ]
    for path in paths:
        for headers in ({}, auth("wrong-token-0123456789")):
            r = http.post(path, json={"speed": 1}, headers=headers)
            assert assert_problem(r, 401)["type"] == "urn:glidestation:problem:unauthorized"
    assert gs.runs()["total"] == before
    with GlideStation(server.url) as anon:
        assert anon.run_status(run_id)["status"] == "completed"  # reads are open
        with pytest.raises(ApiError) as refused:
            anon.start_run(mission_id)
        assert refused.value.status == 401


def test_a_killed_server_leaves_its_run_interrupted(tmp_path: Path, databases: Databases) -> None:
    s = Server(tmp_path / "data", token=TOKEN, database_url=databases.url())
    s.start()
    try:
        with s.client() as gs:
            done = gs.wait_for_run(gs.start_run(_mission(gs, SHORT))["id"], timeout=60)
            live = gs.start_run(_mission(gs, LONG), speed=1)["id"]
            _wait_status(gs, live, "running")
            time.sleep(1.5)  # past a periodic write
        s.kill()
        s.start()
        with s.client() as gs:
            run = gs.run_status(live)
            assert run["status"] == "interrupted" and "server stopped" in run["reason"]
            assert run["sim_time_s"] > 0 and run["finished_at"]
            kept = gs.run_status(done["id"])
            assert kept["status"] == "completed"
            assert kept["summary"] == done["summary"] and kept["events"] == done["events"]
            assert {r["id"]: r["status"] for r in gs.runs()["items"]} == {
                done["id"]: "completed",
                live: "interrupted",
            }
    finally:
        s.kill()


def test_a_run_that_raises_is_failed(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """In process, so the runner can be made to raise inside the worker thread."""
    from fastapi.testclient import TestClient

    from server import run_manager
    from server.app import create_app
    from server.settings import Settings

    def explode(self: object) -> None:
        raise RuntimeError("the controller exploded")

    monkeypatch.setattr(run_manager._ControlledRunner, "run", explode)
    app = create_app(Settings(data_dir=tmp_path / "data", token=TOKEN))
    with TestClient(app, base_url="http://test/api/v1") as c:
        mission_id = c.post("/missions", json=example(SHORT), headers=auth()).json()["id"]
        run_id = c.post(f"/missions/{mission_id}/runs", json={}, headers=auth()).json()["id"]
        deadline = time.monotonic() + 10
        while (run := c.get(f"/runs/{run_id}").json())["status"] in ("queued", "running"):
            assert time.monotonic() < deadline, run
            time.sleep(0.05)
        assert run["status"] == "failed"
        assert run["reason"] == "RuntimeError: the controller exploded"
        assert c.get("/health").status_code == 200


def test_run_longer_than_the_cap_is_refused(tmp_path: Path) -> None:
    """A mission whose timeout is beyond the server's run-length cap gets 422 naming it."""
    s = Server(tmp_path / "data", token=TOKEN)
    s.extra_env = {"GLIDESTATION_MAX_RUN_SIM_S": str(86400.0)}
    s.start()
    try:
        with s.client() as gs:
            doc = example(LONG)
            doc["safety"]["timeout_s"] = 5 * 86400.0
            mission = gs.create_mission(doc)
            with httpx.Client(base_url=f"{s.url}/api/v1", timeout=30) as http:
                r = http.post(f"/missions/{mission['id']}/runs", json={"speed": "max"},
                              headers=auth())  # fmt: skip
            body = assert_problem(r, 422)
            assert body["issues"][0]["path"] == "safety.timeout_s"
            assert "cap" in body["issues"][0]["reason"]
    finally:
        s.kill()

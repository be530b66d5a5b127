"""Ensembles and sweeps through the service on a real Dask cluster, as docker-compose runs it.

The test starts the processes the compose file starts — its ``dask scheduler`` command and
two of its ``dask worker`` commands, here on loopback — and a real ``glidestation serve`` with
``GLIDESTATION_DASK_SCHEDULER`` pointing at that scheduler, then runs ensembles and a sweep
through the HTTP API: progress, results, downloads, a member that fails, cancellation, and
every member having run on one of the two workers (none in the server's own process).
"""

from __future__ import annotations

import copy
import os
import signal
import socket
import subprocess
import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import netCDF4
import pytest
import yaml
from compose_harness import on_loopback, service_command
from server_harness import Databases, Server, assert_problem, auth
from test_ensemble import SHORT

from server.client import ApiError

ROOT = Path(__file__).resolve().parent.parent
BIN = ROOT / ".venv" / "bin"
PERTURB = {
    "current": {"scale": {"dist": "normal", "mean": 1.0, "std": 0.3}},
    "start": {"heading_deg": {"dist": "uniform", "low": -90, "high": 90}},
}


def _port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def cluster(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """The compose file's scheduler and two of its workers, their commands run on loopback."""
    logs = tmp_path_factory.mktemp("dask")
    port = _port()
    address = f"tcp://127.0.0.1:{port}"
    env = {k: v for k, v in os.environ.items() if not k.startswith("GLIDESTATION_")}
    env["PATH"] = f"{BIN}:{env.get('PATH', '')}"  # the compose commands name "dask"
    procs = []

    def start(name: str, argv: list[str]) -> None:
        with (logs / f"{name}.log").open("w") as out:
            procs.append(subprocess.Popen(argv, env=env, stdout=out, stderr=subprocess.STDOUT,
                                          cwd=logs))  # fmt: skip

    scheduler = service_command("scheduler")
    start("scheduler", on_loopback(scheduler, {8786: port, 8787: _port()}))
    for i in (1, 2):
        start(f"worker{i}", on_loopback(service_command("worker"), {8786: port, 8789: _port()}))
    from distributed import Client

    deadline = time.monotonic() + 60
    with Client(address, timeout="30s") as client:
        while len(client.scheduler_info()["workers"]) < 2:
            assert time.monotonic() < deadline, (logs / "scheduler.log").read_text()
            time.sleep(0.2)
    yield address
    for p in reversed(procs):
        p.send_signal(signal.SIGTERM)
    for p in procs:
        try:
            p.wait(timeout=15)
        except subprocess.TimeoutExpired:
            p.kill()


@pytest.fixture(scope="module")
def server(
    tmp_path_factory: pytest.TempPathFactory, databases: Databases, cluster: str
) -> Iterator[Server]:
    s = Server(tmp_path_factory.mktemp("gs") / "data", database_url=databases.url())
    s.extra_env["GLIDESTATION_DASK_SCHEDULER"] = cluster
    s.start()
    yield s
    s.kill()


@pytest.fixture(scope="module")
def http(server: Server) -> Iterator[httpx.Client]:
    with httpx.Client(base_url=f"{server.url}/api/v1", timeout=60) as c:
        yield c


def _wait(http: httpx.Client, path: str, timeout: float = 90) -> dict:
    deadline = time.monotonic() + timeout
    while (job := http.get(path).json())["status"] in ("queued", "running"):
        assert time.monotonic() < deadline, job
        time.sleep(0.2)
    return job


def test_ensemble_runs_on_the_cluster_workers(http: httpx.Client, cluster: str) -> None:
    body = {"mission": SHORT, "members": 6, "perturbations": PERTURB, "seed": 4}
    r = http.post("/ensembles", json=body, headers=auth())
    assert r.status_code == 201, r.text
    job = r.json()
    assert job["total"] == 6 and r.headers["Location"] == f"/api/v1/ensembles/{job['id']}"
    done = _wait(http, f"/ensembles/{job['id']}")
    assert done["status"] == "completed" and done["done"] == 6 and done["progress"] == 1.0
    res = http.get(f"/ensembles/{job['id']}/results").json()["summary"]
    assert res["members"] == 6 and res["status"] == {"completed": 6}
    assert [a["reached"] for a in res["arrival_s"]] == [6, 6]
    assert res["arrival_s"][0]["p5"] <= res["arrival_s"][0]["p50"] <= res["arrival_s"][0]["p95"]
    assert len(res["corridor_time"]["t_s"]) > 5 and len(res["corridor_legs"]) == 2
    # every member ran on one of the two dask workers: their task logs hold the member keys
    from distributed import Client

    prefix = f"ensemble-{job['id']}-"

    def executed(dask_worker) -> list[str]:
        return sorted({str(e[0]) for e in dask_worker.state.log if str(e[0]).startswith(prefix)})

    with Client(cluster, timeout="30s") as client:
        ran = client.run(executed)
    assert len(ran) == 2
    assert set().union(*ran.values()) == {f"{prefix}{i}" for i in range(6)}
    # the member rows read back the same as a local run of the same seed would
    members = http.get(f"/ensembles/{job['id']}/members", params={"limit": 2}).json()
    assert members["total"] == 6 and [m["index"] for m in members["items"]] == [0, 1]
    from missions.ensemble import run_member
    from sim_core.vehicle import read_vehicle_document

    local = run_member(
        read_vehicle_document("slocum"), SHORT, PERTURB, members["items"][1]["seed"], 1
    )
    assert local["arrivals_s"] == members["items"][1]["arrivals_s"]
    assert local["draw"] == pytest.approx(members["items"][1]["draw"])


def test_downloads_csv_and_netcdf(http: httpx.Client) -> None:
    job = http.post("/ensembles", json={"mission": SHORT, "members": 3}, headers=auth()).json()
    _wait(http, f"/ensembles/{job['id']}")
    csv = http.get(f"/ensembles/{job['id']}/members.csv")
    assert csv.headers["content-type"].startswith("text/csv")
    lines = csv.text.strip().splitlines()
    assert len(lines) == 4 and lines[0].startswith("index,seed,status")
    nc = http.get(f"/ensembles/{job['id']}/ensemble.nc")
    assert nc.status_code == 200 and nc.content[:4] == b"\x89HDF"
    with netCDF4.Dataset("in-memory.nc", memory=nc.content) as ds:
        assert ds.dimensions["member"].size == 3
        assert ds["arrival_s"].shape == (3, 2)
        assert ds["corridor_north_m"].dimensions == ("percentile", "time")


def test_a_failing_member_is_reported_and_the_rest_fly(http: httpx.Client) -> None:
    # a trim error drawn from a range that makes some hull masses negative: those members fail
    bad = {"vehicle": {"mass_kg": {"dist": "uniform", "low": -80.0, "high": 0.0}}}
    job = http.post("/ensembles", json={"mission": SHORT, "members": 4, "perturbations": bad,
                                        "seed": 1}, headers=auth()).json()  # fmt: skip
    done = _wait(http, f"/ensembles/{job['id']}")
    assert done["status"] == "completed" and done["done"] == 4
    res = http.get(f"/ensembles/{job['id']}/results").json()["summary"]
    assert done["failed"] == len(res["errors"]) >= 1
    assert all("mass_kg" in e["error"] for e in res["errors"])
    assert res["members"] == 4


def test_cancel_stops_an_ensemble(http: httpx.Client) -> None:
    job = http.post("/ensembles", json={"mission": SHORT, "members": 60}, headers=auth()).json()
    r = http.post(f"/ensembles/{job['id']}/cancel", headers=auth())
    assert r.status_code == 200, r.text
    done = _wait(http, f"/ensembles/{job['id']}")
    assert done["status"] == "cancelled" and done["done"] < 60
    r = http.post(f"/ensembles/{job['id']}/cancel", headers=auth())
    assert_problem(r, 409)


def test_sweep_through_the_api(http: httpx.Client) -> None:
    spec = yaml.safe_load((ROOT / "missions/examples/sweeps/hsug_spiral_radius.yaml").read_text())
    spec["grid"]["moving_mass_roll_deg"] = [10, 30]
    r = http.post("/sweeps", json={"spec": spec}, headers=auth())
    assert r.status_code == 201, r.text
    done = _wait(http, f"/sweeps/{r.json()['id']}")
    assert done["status"] == "completed" and done["done"] == 6 and done["failed"] == 0
    results = http.get(f"/sweeps/{done['id']}/results").json()["results"]
    assert [x["index"] for x in results] == list(range(6))
    radius = {(x["point"]["net_buoyancy_kg"], x["point"]["moving_mass_roll_deg"]):
              x["outputs"]["turn_radius_m"] for x in results}  # fmt: skip
    assert radius[(-1.025, 30)] < radius[(-1.025, 10)]  # more rotation, tighter turn
    text = http.get(f"/sweeps/{done['id']}/results.csv").text
    assert text.splitlines()[0].startswith("index,moving_mass_roll_deg,net_buoyancy_kg")
    png = http.get(f"/sweeps/{done['id']}/figures/hsug_spiral_radius.png")
    assert png.status_code == 200 and png.content[:8] == b"\x89PNG\r\n\x1a\n"
    assert_problem(http.get(f"/sweeps/{done['id']}/figures/nope.png"), 404)


@pytest.mark.parametrize(
    ("path", "body", "where"),
    [
        ("/ensembles", {"members": 3}, "(body)"),
        ("/ensembles", {"mission": SHORT, "members": 0}, "members"),
        ("/ensembles", {"mission": SHORT, "members": 2,
                        "perturbations": {"current": {"scale": {"dist": "normal", "std": -1}}}},
         "perturbations.current.scale.normal.std"),
        ("/ensembles", {"mission": {**SHORT, "vehicle": "nope"}, "members": 2}, "vehicle"),
        ("/sweeps", {"spec": {"name": "x", "evaluate": "plan", "mission": "/etc/passwd",
                              "outputs": ["duration_s"]}}, "spec.mission"),
        ("/sweeps", {"spec": {"name": "x", "evaluate": "steady_glide", "vehicle": "slocum",
                              "points": [{"vehicle": {"a": 1}}], "outputs": ["speed_mps"]}},
         "points[0].vehicle"),
        ("/sweeps", {"spec": {"name": "x", "evaluate": "steady_glide", "vehicle": "/etc/passwd",
                              "outputs": ["speed_mps"]}}, "vehicle"),
    ],
)  # fmt: skip
def test_bad_requests_name_the_field(http: httpx.Client, path: str, body: dict, where: str) -> None:
    r = http.post(path, json=body, headers=auth())
    problem = assert_problem(r, 422)
    assert where in [i["path"] for i in problem["issues"]], problem


def test_starting_needs_the_token_and_unknown_ids_are_404(http: httpx.Client) -> None:
    assert_problem(http.post("/ensembles", json={"mission": SHORT, "members": 1}), 401)
    assert_problem(http.post("/sweeps", json={"spec": {}}), 401)
    assert_problem(http.get("/ensembles/999999"), 404)
    assert_problem(http.get("/sweeps/999999/results"), 404)
    page = http.get("/ensembles", params={"limit": 2}).json()
    assert page["total"] >= 1 and len(page["items"]) <= 2


def test_stored_mission_ensemble_with_the_python_client(server: Server) -> None:
    with server.client() as gs:
        mission_id = gs.create_mission(copy.deepcopy(SHORT))["id"]
        job = gs.start_ensemble(2, mission_id=mission_id, perturbations=PERTURB, seed=9)
        assert job["mission_id"] == mission_id and job["mission_name"] == "short route"
        assert gs.wait_for_batch("ensembles", job["id"], timeout=90)["status"] == "completed"
        summary = gs.batch_results("ensembles", job["id"])["summary"]
        assert summary["status"] == {"completed": 2} and summary["arrival_s"][1]["reached"] == 2
        with pytest.raises(ApiError) as e:
            gs.cancel_batch("ensembles", job["id"])
        assert e.value.status == 409
        other = gs.start_ensemble(1, mission=copy.deepcopy(SHORT))  # a document: no mission id
    with httpx.Client(base_url=f"{server.url}/api/v1", timeout=30) as http:
        mine = http.get("/ensembles", params={"mission_id": mission_id}).json()
        assert [j["id"] for j in mine["items"]] == [job["id"]] and mine["total"] == 1
        every = [j["id"] for j in http.get("/ensembles", params={"limit": 500}).json()["items"]]
        assert {job["id"], other["id"]} <= set(every)


def test_default_local_cluster_and_a_restart(
    tmp_path: Path, databases: Databases, server: Server
) -> None:
    """Without a scheduler address the server starts its own local cluster; a server killed
    mid-ensemble leaves it interrupted, with the members it had kept."""
    if databases.backend != "sqlite":
        pytest.skip("the local cluster does not depend on the database")
    local = Server(tmp_path / "data")
    local.extra_env["GLIDESTATION_DASK_WORKERS"] = "1"
    local.start()
    try:
        with httpx.Client(base_url=f"{local.url}/api/v1", timeout=60) as h:
            job = h.post("/ensembles", json={"mission": SHORT, "members": 2},
                         headers=auth()).json()  # fmt: skip
            assert _wait(h, f"/ensembles/{job['id']}")["status"] == "completed"
            long = h.post("/ensembles", json={"mission": SHORT, "members": 200},
                          headers=auth()).json()  # fmt: skip
            deadline = time.monotonic() + 60
            while h.get(f"/ensembles/{long['id']}").json()["done"] < 1:
                assert time.monotonic() < deadline
                time.sleep(0.1)
        local.kill()
        local.start()
        with httpx.Client(base_url=f"{local.url}/api/v1", timeout=60) as h:
            after = h.get(f"/ensembles/{long['id']}").json()
            assert after["status"] == "interrupted" and 1 <= after["done"] < 200
            assert h.get(f"/ensembles/{job['id']}").json()["status"] == "completed"
            kept = h.get(f"/ensembles/{long['id']}/results").json()["summary"]
            assert kept["members"] == after["done"]
    finally:
        local.kill()

"""Schemathesis against the service's own OpenAPI document: no 5xx and no hang.

Two passes over every operation, with the token, on SQLite and on PostgreSQL: one with
whatever ids the generator makes up, one with the ids of a mission, a finished run and a custom
vehicle that exist, so that the generated bodies and queries reach the code behind the 404s.
The number of examples per operation is bounded so the test stays within a couple of minutes.
"""

from __future__ import annotations

import re
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest
from server_harness import TOKEN, Databases, Server, example

from server.client import GlideStation

EXAMPLES_PER_OPERATION = 20
REQUEST_TIMEOUT_S = 15  # a request slower than this counts as a hang
SHORT = "hsug_pool"  # 86 simulated seconds: runs the fuzzer starts end quickly


@pytest.fixture(scope="module")
def fuzzed(
    tmp_path_factory: pytest.TempPathFactory, databases: Databases
) -> Iterator[tuple[Server, dict[str, int]]]:
    s = Server(tmp_path_factory.mktemp("fuzz") / "data", database_url=databases.url())
    s.extra_env["GLIDESTATION_MAX_CONCURRENT_RUNS"] = "2"
    s.start()
    with s.client() as gs:
        yield s, _resources(gs)
    s.kill()


def _resources(gs: GlideStation) -> dict[str, int]:
    doc = gs.vehicle("slocum")["document"]
    gs.create_vehicle({**doc, "name": "fuzz_slocum"})
    mission = gs.create_mission(example(SHORT))["id"]
    run = gs.wait_for_run(gs.start_run(mission)["id"], timeout=60)["id"]
    return {"mission_id": mission, "run_id": run}


def _schemathesis(
    s: Server, config: Path | None, seed: int, workdir: Path
) -> subprocess.CompletedProcess:
    cli = [str(Path(sys.executable).parent / "schemathesis")]
    if config is not None:
        cli += ["--config-file", str(config)]
    cmd = [
        *cli, "--no-color", "run", f"{s.url}/api/v1/openapi.json",
        "--checks", "not_a_server_error", "--max-examples", str(EXAMPLES_PER_OPERATION),
        "--seed", str(seed), "--request-timeout", str(REQUEST_TIMEOUT_S),
        "--phases", "examples,coverage,fuzzing", "--workers", "2",
        "--header", f"Authorization: Bearer {TOKEN}",
    ]  # fmt: skip
    # in a scratch directory: schemathesis keeps its cache in the working directory
    return subprocess.run(cmd, capture_output=True, text=True, timeout=600, cwd=workdir)


def _assert_clean(done: subprocess.CompletedProcess, s: Server) -> None:
    report = done.stdout[-6000:]
    assert done.returncode == 0, f"{report}\n--- server log ---\n{s.log.read_text()[-4000:]}"
    assert "passed" in done.stdout and "failures" not in done.stdout.lower().split("summary")[-1]
    assert "Traceback" not in s.log.read_text()


def test_made_up_ids_never_give_a_server_error(
    fuzzed: tuple[Server, dict[str, int]], tmp_path: Path
) -> None:
    s, _ = fuzzed
    _assert_clean(_schemathesis(s, None, seed=1, workdir=tmp_path), s)


def test_real_resources_never_give_a_server_error(
    fuzzed: tuple[Server, dict[str, int]], tmp_path: Path
) -> None:
    s, ids = fuzzed
    config = tmp_path / "schemathesis.toml"
    config.write_text(
        "[parameters]\n"
        f'"path.mission_id" = {ids["mission_id"]}\n'
        f'"path.run_id" = {ids["run_id"]}\n'
        '"path.name" = "fuzz_slocum"\n'
    )
    _assert_clean(_schemathesis(s, config, seed=2, workdir=tmp_path), s)
    log = s.log.read_text()  # the generated requests reached the resources (the fuzzer may
    # delete the mission early on: any answer but 404 shows a request got past the lookup)
    for path in (f"/missions/{ids['mission_id']}", f"/runs/{ids['run_id']}"):
        reached = rf'"[A-Z]+ /api/v1{path}(/\S*)? HTTP/1.1" (?!404)\d{{3}}'
        assert re.search(reached, log), path
    with s.client() as gs:  # the server is still serving after all of it
        assert gs.health()["status"] == "ok"

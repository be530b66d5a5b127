"""The docker-compose deployment, checked without Docker: what it names must exist in the code.

(``test_ensemble_service`` runs the compose file's scheduler and worker commands for real.)
"""

from __future__ import annotations

import shlex

import pytest
from compose_harness import ROOT, compose, interpolate, service_command

from server.cli import build_parser
from server.settings import Settings

SERVICES = {"glidestation", "scheduler", "worker", "postgres"}


@pytest.fixture(scope="module")
def services() -> dict:
    return compose()["services"]


def test_the_services_are_there(services: dict) -> None:
    assert set(services) == SERVICES
    for name, svc in services.items():
        assert "healthcheck" in svc and svc["healthcheck"]["test"][0] == "CMD", name


def test_every_glidestation_variable_is_a_setting_and_parses(services: dict) -> None:
    fields = {f"GLIDESTATION_{name.upper()}" for name in Settings.model_fields}
    seen = {}
    for svc in services.values():
        for key, value in (svc.get("environment") or {}).items():
            if key.startswith("GLIDESTATION_"):
                assert key in fields, f"{key} is not a setting of server/settings.py"
                seen[key.removeprefix("GLIDESTATION_").lower()] = interpolate(str(value))
    settings = Settings(**seen)
    assert settings.dask_scheduler == "tcp://scheduler:8786"
    assert settings.resolved_database_url.startswith("postgresql://glidestation:")
    assert str(settings.data_dir) == "/data"


def test_the_server_connects_to_the_services_it_names(services: dict) -> None:
    env = services["glidestation"]["environment"]
    pg = services["postgres"]["environment"]
    url = interpolate(env["GLIDESTATION_DATABASE_URL"])
    user, password = pg["POSTGRES_USER"], interpolate(pg["POSTGRES_PASSWORD"])
    assert url == f"postgresql://{user}:{password}@postgres:5432/{pg['POSTGRES_DB']}"
    scheduler = service_command("scheduler")
    assert env["GLIDESTATION_DASK_SCHEDULER"].endswith(
        ":" + scheduler[scheduler.index("--port") + 1]
    )
    assert service_command("worker")[2] == env["GLIDESTATION_DASK_SCHEDULER"]
    assert set(services["glidestation"]["depends_on"]) == {"postgres", "scheduler"}


def test_commands_are_real_commands(services: dict) -> None:
    args = build_parser().parse_args(services["glidestation"]["command"])
    assert args.command == "serve" and args.host == "0.0.0.0" and args.port == 8000
    assert service_command("scheduler")[:2] == ["dask", "scheduler"]
    assert service_command("worker")[:2] == ["dask", "worker"]
    # one single-threaded process per container: scaling is by container
    worker = service_command("worker")
    assert worker[worker.index("--nthreads") + 1] == "1"


def test_workers_scale_and_data_persists(services: dict) -> None:
    worker = services["worker"]
    assert "container_name" not in worker and "ports" not in worker  # --scale needs neither
    volumes = compose()["volumes"]
    assert "glidestation-data:/data" in services["glidestation"]["volumes"]
    assert "postgres-data:/var/lib/postgresql/data" in services["postgres"]["volumes"]
    assert {"glidestation-data", "postgres-data"} <= set(volumes)
    for name in ("scheduler", "worker"):
        assert services[name]["image"] == services["glidestation"]["image"]


def test_the_dockerfile_builds_the_server_and_worker_image() -> None:
    lines = [ln.strip() for ln in (ROOT / "Dockerfile").read_text().splitlines()]
    copied = {shlex.split(ln)[1] for ln in lines if ln.startswith("COPY ")}
    assert {"sim_core", "missions", "server"} <= copied
    assert any(ln.startswith("ENV NUMBA_CACHE_DIR=") for ln in lines)
    assert 'ENTRYPOINT ["glidestation"]' in lines
    run = next(ln for ln in lines if ln.startswith("RUN pip install"))
    assert "glidestation demo" in run  # the numeric core is compiled into the image

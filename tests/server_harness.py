"""A real ``glidestation serve`` process for the service tests, and what they share."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
import yaml

from server.client import GlideStation

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "missions" / "examples"
TOKEN = "test-token-0123456789abcdef"
BODY_LIMIT = 200_000
PROBLEM_KEYS = {"type", "title", "status", "detail", "instance"}


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Server:
    """One ``glidestation serve`` process on a data directory."""

    def __init__(
        self, data_dir: Path, token: str | None = TOKEN, database_url: str | None = None
    ) -> None:
        self.data_dir = data_dir
        self.token = token
        self.database_url = database_url  # None: SQLite in the data directory
        self.proc: subprocess.Popen | None = None
        self.url = ""
        self.starts = 0
        self.extra_env: dict[str, str] = {}  # more settings for this server

    def start(self) -> None:
        port = _free_port()
        env = {k: v for k, v in os.environ.items() if not k.startswith("GLIDESTATION_")}
        env.update(
            GLIDESTATION_DATA_DIR=str(self.data_dir), GLIDESTATION_MAX_BODY_BYTES=str(BODY_LIMIT)
        )
        if self.token:
            env["GLIDESTATION_TOKEN"] = self.token
        if self.database_url:
            env["GLIDESTATION_DATABASE_URL"] = self.database_url
        env.update(self.extra_env)
        self.starts += 1
        self.log = self.data_dir.parent / f"{self.data_dir.name}-{self.starts}.log"
        with self.log.open("w") as out:
            self.proc = subprocess.Popen(
                [sys.executable, "-m", "server.cli", "serve", "--port", str(port)],
                cwd=ROOT,
                env=env,
                stdout=out,
                stderr=subprocess.STDOUT,
            )
        self.url = f"http://127.0.0.1:{port}"
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError(f"server exited:\n{self.log.read_text()}")
            try:
                if httpx.get(f"{self.url}/api/v1/health", timeout=1).status_code == 200:
                    return
            except httpx.TransportError:
                pass
            time.sleep(0.1)
        raise RuntimeError(f"no /health within 60 s:\n{self.log.read_text()}")

    def kill(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGKILL)
            self.proc.wait(timeout=10)

    def client(self, token: str | None = None) -> GlideStation:
        return GlideStation(self.url, token=token or self.token)


class Databases:
    """Fresh databases of one backend for the servers a test module starts."""

    def __init__(self, backend: str, request: pytest.FixtureRequest) -> None:
        self.backend = backend
        self._postgres = request.getfixturevalue("postgres") if backend == "postgresql" else None

    def url(self) -> str | None:
        """A new empty database's URL; None for SQLite (a file in the server's data dir)."""
        return self._postgres.new_database() if self._postgres else None


@pytest.fixture(scope="module", params=["sqlite", "postgresql"])
def databases(request: pytest.FixtureRequest) -> Databases:
    """Every service test module runs once on SQLite and once on a real PostgreSQL server."""
    return Databases(request.param, request)


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory, databases: Databases) -> Iterator[Server]:
    """A server on a fresh data directory and database, one per test module."""
    s = Server(tmp_path_factory.mktemp("gs") / "data", database_url=databases.url())
    s.start()
    yield s
    s.kill()


@pytest.fixture(scope="module")
def gs(server: Server) -> Iterator[GlideStation]:
    with server.client() as c:
        yield c


@pytest.fixture()
def http(server: Server) -> Iterator[httpx.Client]:
    with httpx.Client(base_url=f"{server.url}/api/v1", timeout=30) as c:
        yield c


def auth(token: str = TOKEN) -> dict[str, str]:
    return {"Authorization": f"Bearer {token}"}


def example(name: str) -> dict:
    return yaml.safe_load((EXAMPLES / f"{name}.yaml").read_text())


def assert_problem(r: httpx.Response, status: int) -> dict:
    assert r.status_code == status, r.text
    assert r.headers["content-type"].startswith("application/problem+json")
    body = r.json()
    assert body.keys() >= PROBLEM_KEYS, body
    assert body["status"] == status and body["instance"] == r.request.url.path
    assert "Traceback" not in r.text
    return body

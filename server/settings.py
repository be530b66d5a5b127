"""The service's settings: one object, read from ``GLIDESTATION_*`` environment variables.

| variable | default |
|---|---|
| ``GLIDESTATION_DATA_DIR`` | ``$XDG_DATA_HOME/glidestation`` (``~/.local/share/glidestation``) |
| ``GLIDESTATION_DATABASE_URL`` | SQLite file ``glidestation.db`` in the data directory (WAL) |
| ``GLIDESTATION_TOKEN`` | generated on first start, kept in ``<data dir>/token`` (0600) |
| ``GLIDESTATION_HOST`` / ``GLIDESTATION_PORT`` | ``127.0.0.1`` / ``8000`` |
| ``GLIDESTATION_OPEN_READS`` | ``true``: reads need no token; ``false``: every call does |
| ``GLIDESTATION_CORS_ORIGINS`` | empty: CORS off; a JSON list of origins to allow |
| ``GLIDESTATION_MAX_BODY_BYTES`` | 4 MiB |
| ``GLIDESTATION_MAX_CONCURRENT_RUNS`` | 4 (queued, running or paused at once) |
| ``GLIDESTATION_TELEMETRY_EVERY_S`` | 10: simulated seconds between stored telemetry samples |
| ``GLIDESTATION_DASK_SCHEDULER`` | empty: a local Dask cluster; ``tcp://host:port``: use that one |
| ``GLIDESTATION_DASK_WORKERS`` | the CPU count: worker processes of that local cluster |
| ``GLIDESTATION_VIEWER`` | ``true``: the 3D viewer at ``/viewer/``; ``false``: off |
| ``GLIDESTATION_VIEWER_PORT`` | 0 (any free one): the viewer's internal port on 127.0.0.1 |
| ``GLIDESTATION_MAVLINK`` | ``true``: the MAVLink gateway (docs/mavlink.md); ``false``: off |
| ``GLIDESTATION_MAVLINK_HOST`` | ``127.0.0.1``: the address the vehicles' UDP ports bind to |
| ``GLIDESTATION_MAVLINK_BASE_PORT`` | 14560: the first vehicle's UDP port; then the next free |
| ``GLIDESTATION_MAVLINK_SYSTEM_ID_START`` | 1: the first vehicle's MAVLink system id |
| ``GLIDESTATION_MAVLINK_AUTOPILOT`` | ``ardupilot`` (ArduSub identity) or ``px4`` |
| ``GLIDESTATION_MAVLINK_SIGNING`` | ``{}``: a JSON map of system id to signing passphrase |
| ``GLIDESTATION_MAVLINK_SPEED`` | 1: speed of runs started over MAVLink: 1, 10, 100 or max |
"""

from __future__ import annotations

import os
import secrets
import stat
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field, SecretStr
from pydantic_settings import BaseSettings, SettingsConfigDict

from sim_core.errors import GlideStationError

TOKEN_FILE = "token"
DATABASE_FILE = "glidestation.db"


def default_data_dir() -> Path:
    """The per-user data directory of the XDG base-directory convention."""
    base = os.environ.get("XDG_DATA_HOME") or str(Path.home() / ".local" / "share")
    return Path(base) / "glidestation"


class Settings(BaseSettings):
    """Everything the service reads from its environment."""

    model_config = SettingsConfigDict(env_prefix="GLIDESTATION_", extra="ignore")

    data_dir: Path = Field(default_factory=default_data_dir)
    database_url: str | None = Field(
        default=None, description="SQLAlchemy URL; default: SQLite in the data directory"
    )
    token: SecretStr | None = Field(
        default=None, min_length=16, description="API token; default: generated and stored"
    )
    host: str = "127.0.0.1"
    port: int = Field(default=8000, ge=0, le=65535)
    open_reads: bool = True
    cors_origins: list[str] = Field(default_factory=list)
    # a 10 000-waypoint mission is about 1 MiB of JSON
    max_body_bytes: int = Field(default=4 * 1024 * 1024, gt=0)
    max_concurrent_runs: int = Field(default=4, ge=1, le=256)
    # the longest mission one run may simulate (planned or by its timeout): 90 days
    max_run_sim_s: float = Field(default=90 * 86400.0, gt=0)
    # the database keeps one sample per this much simulated time; the run's file keeps all
    telemetry_every_s: float = Field(default=10.0, gt=0)
    # ensembles and sweeps: a Dask scheduler, or a local cluster of this many processes
    dask_scheduler: str | None = Field(default=None, pattern=r"^(tcp|tls|inproc|ws|wss)://\S+$")
    dask_workers: int | None = Field(default=None, ge=1, le=256)
    # the 3D viewer (viser) listens on 127.0.0.1 only; the browser reaches it through /viewer/
    viewer: bool = True
    viewer_port: int = Field(default=0, ge=0, le=65535)
    # the MAVLink gateway: one UDP endpoint per vehicle (docs/mavlink.md)
    mavlink: bool = True
    mavlink_host: str = "127.0.0.1"
    mavlink_base_port: int = Field(default=14560, ge=1, le=65535)
    mavlink_system_id_start: int = Field(default=1, ge=1, le=254)
    mavlink_autopilot: Literal["ardupilot", "px4"] = "ardupilot"
    mavlink_signing: dict[Annotated[int, Field(ge=1, le=254)], SecretStr] = Field(
        default_factory=dict
    )
    mavlink_speed: str = Field(default="1", pattern=r"^(1|10|100|max)$")

    @property
    def resolved_database_url(self) -> str:
        if self.database_url:
            return self.database_url
        return f"sqlite:///{self.data_dir / DATABASE_FILE}"


@dataclass(frozen=True)
class Token:
    value: str
    source: str  # "environment", "file" or "generated"
    path: Path | None = None


def prepare_data_dir(settings: Settings) -> Path:
    """Create the data directory, readable by its owner only (it holds the token)."""
    path = settings.data_dir.expanduser()
    path.mkdir(mode=0o700, parents=True, exist_ok=True)
    return path


def _stored_token(path: Path) -> Token:
    if stat.S_IMODE(path.stat().st_mode) & 0o077:
        path.chmod(0o600)
    value = path.read_text(encoding="utf-8").strip()
    if len(value) < 16:
        raise GlideStationError("token", str(path), "the stored token is too short; delete it")
    return Token(value, "file", path)


def load_token(settings: Settings) -> Token:
    """The API token: from the environment, from the data directory, or newly generated.

    A generated token is written with 0600 permissions; creating it with O_EXCL means two
    servers starting together on one directory agree on one token.
    """
    if settings.token is not None:
        return Token(settings.token.get_secret_value(), "environment")
    path = prepare_data_dir(settings) / TOKEN_FILE
    try:
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    except FileExistsError:
        return _stored_token(path)
    value = secrets.token_urlsafe(32)
    with os.fdopen(fd, "w", encoding="utf-8") as f:
        f.write(value + "\n")
    return Token(value, "generated", path)

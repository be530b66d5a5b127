"""The Glide Station service: ``create_app(settings)`` and ``serve``.

``create_app`` prepares the data directory, loads (or generates) the API token and migrates
the database before it returns, so a server built from it answers ``/api/v1/health`` as soon
as it listens.
"""

from __future__ import annotations

import logging
import re
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as package_version
from typing import Any

from fastapi import FastAPI
from fastapi.middleware.cors import CORSMiddleware
from fastapi.openapi.utils import get_openapi
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from missions.schema import Mission
from sim_core.vehicle_spec import VehicleSpec

from . import batch_routes, environment_routes, problems
from .db import Database, migrate
from .mavlink import Gateway
from .mavlink import routes as mavlink_routes
from .mavlink.backend import Backend
from .nesting import NestingLimit
from .routes import API_PREFIX, router
from .run_manager import RunManager
from .schemas import Problem
from .services import VehicleCatalogue
from .settings import Settings, load_token, prepare_data_dir
from .viewer import relay as viewer_relay
from .viewer.viewer import Viewer
from .web import mount_web

log = logging.getLogger("glidestation.server")

_PROBLEM_CONTENT = {problems.MEDIA_TYPE: {"schema": {"$ref": "#/components/schemas/Problem"}}}
ERROR_RESPONSES: dict[int | str, dict[str, Any]] = {
    code: {"description": text, "content": _PROBLEM_CONTENT}
    for code, text in (
        (401, "missing or wrong API token"),
        (404, "no such resource"),
        (409, "revision conflict, a name already taken, or a run that has finished"),
        (413, "request body too large"),
        (422, "invalid input; `issues` lists each field path, value and reason"),
        (429, "too many runs at once"),
        (500, "unexpected error (logged)"),
    )
}


class BodyLimit:
    """Refuses request bodies over ``limit`` bytes with 413, declared or streamed."""

    def __init__(self, app: ASGIApp, limit: int) -> None:
        self.app = app
        self.limit = limit

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        headers = dict(scope.get("headers") or [])
        declared = headers.get(b"content-length")
        if declared is not None and declared.isdigit() and int(declared) > self.limit:
            await self._refuse(scope, receive, send)
            return
        seen = 0

        async def counted() -> Message:
            nonlocal seen
            message = await receive()
            if message["type"] == "http.request":
                seen += len(message.get("body", b""))
                if seen > self.limit:
                    raise StarletteHTTPException(413, self._detail())
            return message

        await self.app(scope, counted, send)

    def _detail(self) -> str:
        return f"the request body is over the limit of {self.limit} bytes"

    async def _refuse(self, scope: Scope, receive: Receive, send: Send) -> None:
        response = problems.problem_response(
            scope.get("path", ""), 413, self._detail(), type_=problems.TOO_LARGE,
            headers={"Connection": "close"},
        )  # fmt: skip
        await response(scope, receive, send)


def _openapi(app: FastAPI) -> dict[str, Any]:
    """The generated document plus the mission and vehicle file schemas it refers to."""
    if app.openapi_schema:
        return app.openapi_schema
    schema = get_openapi(
        title=app.title, version=app.version, description=app.description, routes=app.routes
    )
    components = schema.setdefault("components", {}).setdefault("schemas", {})
    for model, name in ((Problem, "Problem"), (Mission, "Mission"), (VehicleSpec, "Vehicle")):
        js = model.model_json_schema(by_alias=True, ref_template="#/components/schemas/{model}")
        for key, sub in js.pop("$defs", {}).items():
            components.setdefault(key, sub)
        components[name] = js
    app.openapi_schema = schema
    return schema


def create_app(settings: Settings | None = None) -> FastAPI:
    """The app for these settings (read from the environment when not given)."""
    settings = settings or Settings()
    data_dir = prepare_data_dir(settings)
    token = load_token(settings)
    db = Database(settings.resolved_database_url)
    revision = migrate(db.engine)
    runs = RunManager(
        db, settings.max_concurrent_runs, settings.max_run_sim_s, data_dir,
        settings.telemetry_every_s,
    )  # fmt: skip
    catalogue = VehicleCatalogue(data_dir / "scratch")
    mavlink = (
        Gateway(
            Backend(db, runs, catalogue),
            settings.mavlink_host,
            settings.mavlink_base_port,
            settings.mavlink_system_id_start,
            settings.mavlink_autopilot,
            {k: v.get_secret_value() for k, v in settings.mavlink_signing.items()},
            None if settings.mavlink_speed == "max" else float(settings.mavlink_speed),
            data_dir,
        )
        if settings.mavlink
        else None
    )
    interrupted = runs.recover()
    if interrupted:
        log.warning("%d run(s) left unfinished by the last server marked interrupted", interrupted)

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        viewer = None
        if settings.viewer:  # viser's own thread and loopback port, up while the app is
            viewer = Viewer(
                runs, db, app.state.catalogue, settings.viewer_port, jobs=app.state.batch
            )
        app.state.viewer = viewer
        if mavlink is not None:
            mavlink.start()
        yield
        if mavlink is not None:
            mavlink.stop()
        if viewer is not None:
            viewer.stop()
        app.state.batch.shutdown()
        runs.shutdown()
        db.dispose()

    try:
        app_version = package_version("glidestation")
    except PackageNotFoundError:  # an uninstalled checkout
        app_version = "0"
    app = FastAPI(
        title="Glide Station",
        version=app_version,
        description="Mission planning and simulation for underwater gliders: vehicles, "
        "steady states, missions, validation, predictions and runs. Errors are RFC 9457 problem "
        "details.",
        lifespan=lifespan,
        responses=ERROR_RESPONSES,
        docs_url=f"{API_PREFIX}/docs",
        redoc_url=None,
        openapi_url=f"{API_PREFIX}/openapi.json",
    )
    app.state.settings = settings
    app.state.token = token
    app.state.db = db
    app.state.database_revision = revision
    app.state.runs = runs
    app.state.data_dir = data_dir
    app.state.catalogue = catalogue
    app.state.mavlink = mavlink
    app.openapi = lambda: _openapi(app)  # type: ignore[method-assign]
    problems.install(app)
    app.include_router(router)
    app.include_router(environment_routes.router)
    app.include_router(mavlink_routes.router)
    app.include_router(viewer_relay.router)
    batch_routes.install(app, settings)  # ensembles and sweeps on Dask
    # added innermost first: nesting → errors → body limit → CORS (outermost, answers preflights)
    app.add_middleware(NestingLimit)
    app.add_middleware(problems.InternalErrors)
    app.add_middleware(BodyLimit, limit=settings.max_body_bytes)
    if settings.cors_origins:
        app.add_middleware(
            CORSMiddleware,
            allow_origins=settings.cors_origins,
            allow_methods=["GET", "POST", "PUT", "DELETE"],
            allow_headers=["Authorization", "Content-Type"],
        )
    mount_web(app)  # last: the page answers only what no route above does
    return app


class RedactTokens(logging.Filter):
    """Blanks ``token=`` query values (browsers' WebSocket URLs carry the API token) in the
    server's log lines: no secret in the logs."""

    PATTERN = re.compile(r"(token=)[^&\s\"']+")

    def filter(self, record: logging.LogRecord) -> bool:
        if "token=" not in record.getMessage():
            return True
        if isinstance(record.args, tuple) and record.args:
            # redact inside the arguments: uvicorn's access formatter reads them one by one
            # (client, method, path, version, status), so they must stay as many
            record.args = tuple(
                self.PATTERN.sub(r"\1***", a) if isinstance(a, str) else a for a in record.args
            )
        if isinstance(record.msg, str):
            record.msg = self.PATTERN.sub(r"\1***", record.msg)
        return True


def serve(host: str | None = None, port: int | None = None) -> None:
    """Run the service with uvicorn until interrupted (``glidestation serve``)."""
    import uvicorn

    settings = Settings()
    update = {k: v for k, v in (("host", host), ("port", port)) if v is not None}
    settings = settings.model_copy(update=update)
    logging.basicConfig(level=logging.INFO, format="%(levelname)s:     %(name)s: %(message)s")
    logging.getLogger("alembic").setLevel(logging.WARNING)
    app = create_app(settings)
    token = app.state.token
    if token.source == "generated":  # shown this once; later starts read it from the file
        print(f"API token (generated, kept in {token.path}): {token.value}", flush=True)
    elif token.source == "file":
        print(f"API token: in {token.path}", flush=True)
    else:
        print("API token: from GLIDESTATION_TOKEN", flush=True)
    print(f"Data in {settings.data_dir}; API at http://{settings.host}:{settings.port}{API_PREFIX}",
          flush=True)  # fmt: skip
    # the token is printed only once, above: the page asks for it, or takes it from a
    # #token=… fragment of its URL (never sent to the server)
    print(f"Planner at http://{settings.host}:{settings.port}/", flush=True)
    config = uvicorn.Config(app, host=settings.host, port=settings.port, log_level="info")
    for name in ("uvicorn.access", "uvicorn.error"):  # after uvicorn has set its logging up
        logging.getLogger(name).addFilter(RedactTokens())
    uvicorn.Server(config).run()

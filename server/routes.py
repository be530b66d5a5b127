"""The ``/api/v1`` routes: each reads its input, calls ``services`` or ``store``, and answers.

Mutating endpoints need the API token. Reads, and the calculators that change nothing
(validate, plan, steady states), are open unless ``GLIDESTATION_OPEN_READS=false``.
"""

from __future__ import annotations

import hmac
import logging
import re
from collections.abc import Iterator
from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as package_version
from typing import Annotated, Any

from fastapi import APIRouter, Body, Depends, Path, Query, Request, Response, WebSocket
from fastapi.responses import StreamingResponse
from fastapi.security import HTTPAuthorizationCredentials, HTTPBearer
from sqlalchemy import text
from sqlalchemy.orm import Session

from missions.schema import SCHEMA_ID as MISSION_SCHEMA
from sim_core import Vehicle
from sim_core.vehicle_spec import SCHEMA_ID as VEHICLE_SCHEMA

from . import exports, services, store, stream, telemetry
from .db.models import EnvironmentRecord, MissionRecord, RunRecord
from .problems import CONFLICT, INVALID_VEHICLE, NOT_FOUND, UNAUTHORIZED, ApiProblem, issue
from .run_manager import RunManager, run_fields
from .schemas import (
    ROW_ID_MAX,
    ExportFormat,
    Health,
    MissionDocument,
    MissionOut,
    MissionPage,
    MissionSummary,
    MissionUpdate,
    RunOut,
    RunPage,
    RunSpeed,
    RunSpeedChange,
    RunStart,
    RunSummary,
    SteadyGlideRequest,
    SteadySpiralRequest,
    TelemetrySeries,
    ValidationResult,
    VehicleDetail,
    VehicleDocument,
    VehicleList,
    VehicleSummary,
    VehicleUpdate,
    Version,
)

API_PREFIX = "/api/v1"
log = logging.getLogger("glidestation.server")
_bearer = HTTPBearer(auto_error=False, description="the API token")


# dependencies --------------------------------------------------------------------------------
def require_token(
    request: Request,
    credentials: Annotated[HTTPAuthorizationCredentials | None, Depends(_bearer)],
) -> None:
    expected: str = request.app.state.token.value
    if credentials is None:
        raise ApiProblem(
            401, "this endpoint needs the API token: Authorization: Bearer <token>",
            type_=UNAUTHORIZED, headers={"WWW-Authenticate": "Bearer"},
        )  # fmt: skip
    if not hmac.compare_digest(credentials.credentials.encode(), expected.encode()):
        raise ApiProblem(
            401, "the API token is wrong", type_=UNAUTHORIZED,
            headers={"WWW-Authenticate": 'Bearer error="invalid_token"'},
        )  # fmt: skip


def read_access(
    request: Request,
    credentials: Annotated[HTTPAuthorizationCredentials | None, Depends(_bearer)],
) -> None:
    if not request.app.state.settings.open_reads:
        require_token(request, credentials)


def db_session(request: Request) -> Iterator[Session]:
    yield from request.app.state.db.session()


async def raw_body(request: Request) -> bytes:
    return await request.body()


Db = Annotated[Session, Depends(db_session)]
RowId = Annotated[int, Path(ge=1, le=ROW_ID_MAX)]
MissionId = RunId = RowId
Offset = Annotated[int, Query(ge=0, le=ROW_ID_MAX)]
WRITE = [Depends(require_token)]
READ = [Depends(read_access)]


def _catalogue(request: Request) -> services.VehicleCatalogue:
    return request.app.state.catalogue


def _custom(session: Session) -> services.CustomLookup:
    def lookup(name: str) -> dict[str, Any] | None:
        record = store.find_vehicle(session, name)
        return None if record is None else record.document

    return lookup


def _environments(session: Session) -> services.EnvironmentLookup:
    def lookup(name: str) -> dict[str, Any] | None:
        record = store.find_named(EnvironmentRecord, session, name)
        return None if record is None else record.document["environment"]

    return lookup


router = APIRouter(prefix=API_PREFIX)


# service -------------------------------------------------------------------------------------
@router.get("/health", tags=["service"])
def health(session: Db) -> Health:
    """Ready: the database answers (the server listens only once migrations are done)."""
    session.execute(text("SELECT 1"))
    return Health(status="ok", database="ok")


@router.get("/version", tags=["service"])
def version(request: Request) -> Version:
    try:
        v = package_version("glidestation")
    except PackageNotFoundError:
        v = "unknown"
    return Version(
        version=v,
        api="v1",
        mission_schema=MISSION_SCHEMA,
        vehicle_schema=VEHICLE_SCHEMA,
        database_revision=request.app.state.database_revision,
    )


# vehicles ------------------------------------------------------------------------------------
def _vehicle(request: Request, session: Session, name: str) -> tuple[Vehicle, str, Any]:
    """A vehicle by name, its kind, and its stored record (None for presets)."""
    if name in services.presets():
        return services.preset(name), "preset", None
    record = store.get_vehicle(session, name)
    return _catalogue(request).build(record.document), "custom", record


def _custom_detail(request: Request, record: Any) -> VehicleDetail:
    vehicle = _catalogue(request).build(record.document)
    return VehicleDetail(
        **services.detail(vehicle, "custom", record.document),
        revision=record.revision,
        created_at=record.created_at,
        updated_at=record.updated_at,
    )


@router.get("/vehicles", dependencies=READ, tags=["vehicles"])
def list_vehicles(request: Request, session: Db) -> VehicleList:
    """The presets, then the custom vehicles, by name."""
    out = [VehicleSummary(**services.describe(services.preset(n), "preset"))
           for n in services.presets()]  # fmt: skip
    for record in store.list_vehicle_records(session):
        vehicle = _catalogue(request).build(record.document)
        out.append(VehicleSummary(**services.describe(vehicle, "custom")))
    return VehicleList(vehicles=out)


@router.post("/vehicles", status_code=201, dependencies=WRITE, tags=["vehicles"])
def create_vehicle(
    request: Request,
    response: Response,
    session: Db,
    document: Annotated[VehicleDocument, Body(description="a vehicle document")],
) -> VehicleDetail:
    """A custom vehicle in the schema of the preset files (it may extend a preset)."""
    vehicle = _catalogue(request).build(document)
    _catalogue(request).check_new_name(vehicle)
    if store.find_vehicle(session, vehicle.name) is not None:
        raise ApiProblem(409, f"a custom vehicle {vehicle.name!r} exists", type_=CONFLICT)
    record = store.create_vehicle(session, vehicle.name, document)
    response.headers["Location"] = f"{API_PREFIX}/vehicles/{vehicle.name}"
    return _custom_detail(request, record)


@router.get("/vehicles/{name}", dependencies=READ, tags=["vehicles"])
def get_vehicle(request: Request, session: Db, name: str) -> VehicleDetail:
    """Every parameter of the vehicle with its source."""
    if name in services.presets():
        vehicle = services.preset(name)
        return VehicleDetail(**services.detail(vehicle, "preset", services.preset_document(name)))
    return _custom_detail(request, store.get_vehicle(session, name))


def _refuse_preset(name: str) -> None:
    if name in services.presets():
        raise ApiProblem(409, f"{name!r} is a preset: presets are read-only", type_=CONFLICT)


@router.put("/vehicles/{name}", dependencies=WRITE, tags=["vehicles"])
def update_vehicle(request: Request, session: Db, name: str, body: VehicleUpdate) -> VehicleDetail:
    """Replace a custom vehicle; ``revision`` must be the one stored (else 409)."""
    _refuse_preset(name)
    store.get_vehicle(session, name)
    vehicle = _catalogue(request).build(body.vehicle)
    if vehicle.name != name:
        raise ApiProblem(
            422, f"name: the document names {vehicle.name!r}, the URL {name!r}",
            type_=INVALID_VEHICLE, title="Invalid vehicle",
            issues=[issue("name", vehicle.name, f"must be {name!r}: a vehicle keeps its name")],
        )  # fmt: skip
    record = store.update_vehicle(session, name, body.revision, body.vehicle)
    return _custom_detail(request, record)


@router.delete("/vehicles/{name}", status_code=204, dependencies=WRITE, tags=["vehicles"])
def delete_vehicle(session: Db, name: str) -> Response:
    _refuse_preset(name)
    store.delete_vehicle(session, name)
    return Response(status_code=204)


@router.post("/vehicles/{name}/steady-glide", dependencies=READ, tags=["vehicles"])
def steady_glide(request: Request, session: Db, name: str, body: SteadyGlideRequest) -> dict:
    """Steady wings-level glide from one pair of givens (the ``steady-glide`` command's keys)."""
    vehicle, _, _ = _vehicle(request, session, name)
    return services.steady_glide(vehicle, body)


@router.post("/vehicles/{name}/steady-spiral", dependencies=READ, tags=["vehicles"])
def steady_spiral(request: Request, session: Db, name: str, body: SteadySpiralRequest) -> dict:
    """Steady spiral for net buoyancy, pitch-mass position and roll-mass setting."""
    vehicle, _, _ = _vehicle(request, session, name)
    return services.steady_spiral(vehicle, body)


# missions ------------------------------------------------------------------------------------
MISSION_BODY = {
    "requestBody": {
        "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Mission"}}}
    }
}


def _mission_out(record: MissionRecord) -> MissionOut:
    return MissionOut.model_validate(record)


@router.get("/missions", dependencies=READ, tags=["missions"])
def list_missions(
    session: Db,
    limit: Annotated[int, Query(ge=1, le=500)] = 50,
    offset: Offset = 0,
) -> MissionPage:
    """Missions by id, a page at a time."""
    rows, total = store.list_missions(session, limit, offset)
    return MissionPage(
        items=[MissionSummary.model_validate(r) for r in rows],
        total=total,
        limit=limit,
        offset=offset,
    )


@router.post(
    "/missions", status_code=201, dependencies=WRITE, tags=["missions"], openapi_extra=MISSION_BODY
)
def create_mission(
    response: Response,
    session: Db,
    document: Annotated[MissionDocument, Body(description="a mission document")],
) -> MissionOut:
    """Store a mission that passes the schema (``validate`` checks it against its vehicle)."""
    mission = services.parse(document, _custom(session), _environments(session))
    record = store.create_mission(session, services.mission_document(mission))
    response.headers["Location"] = f"{API_PREFIX}/missions/{record.id}"
    return _mission_out(record)


@router.post("/missions/validate", dependencies=READ, tags=["missions"], openapi_extra=MISSION_BODY)
def validate_document(
    request: Request,
    session: Db,
    document: Annotated[MissionDocument, Body(description="a mission document")],
) -> ValidationResult:
    """Schema, vehicle, environment and predictions; 422 with every issue found."""
    result = services.validate(
        document, _custom(session), _catalogue(request), _environments(session)
    )
    return ValidationResult(**result)


@router.post("/missions/plan", dependencies=READ, tags=["missions"], openapi_extra=MISSION_BODY)
def plan_document(
    request: Request,
    session: Db,
    document: Annotated[MissionDocument, Body(description="a mission document")],
) -> dict:
    """The predictions of an unsaved document (as ``/missions/{id}/plan``), so that editing a
    draft creates no revisions; 422 with every schema, vehicle or environment issue."""
    return services.plan(document, _custom(session), _catalogue(request), _environments(session))


IMPORT_BODY = {
    "requestBody": {
        "required": True,
        "content": {
            "application/json": {"schema": {"type": "object"}},
            "text/plain": {"schema": {"type": "string"}},
        },
    }
}


@router.post(
    "/missions/import", status_code=201, dependencies=WRITE, tags=["missions"],
    openapi_extra=IMPORT_BODY,
)  # fmt: skip
def import_mission(
    response: Response,
    session: Db,
    body: Annotated[bytes, Depends(raw_body)],
    format: Annotated[ExportFormat, Query()],
    vehicle: Annotated[str | None, Query(max_length=100)] = None,
    name: Annotated[str | None, Query(min_length=1, max_length=200)] = None,
) -> MissionOut:
    """A QGC ``.plan``, a ``QGC WPL 110`` file or a mission JSON, stored as a new mission."""
    mission = services.import_document(body, format, vehicle, name, _custom(session))
    record = store.create_mission(session, services.mission_document(mission))
    response.headers["Location"] = f"{API_PREFIX}/missions/{record.id}"
    return _mission_out(record)


@router.get("/missions/{mission_id}", dependencies=READ, tags=["missions"])
def get_mission(session: Db, mission_id: MissionId) -> MissionOut:
    return _mission_out(store.get_mission(session, mission_id))


@router.put("/missions/{mission_id}", dependencies=WRITE, tags=["missions"])
def update_mission(session: Db, mission_id: MissionId, body: MissionUpdate) -> MissionOut:
    """Replace a mission; ``revision`` must be the one stored (else 409)."""
    store.get_mission(session, mission_id)
    mission = services.parse(body.mission, _custom(session), _environments(session))
    document = services.mission_document(mission)
    return _mission_out(store.update_mission(session, mission_id, body.revision, document))


@router.delete("/missions/{mission_id}", status_code=204, dependencies=WRITE, tags=["missions"])
def delete_mission(session: Db, mission_id: MissionId) -> Response:
    store.delete_mission(session, mission_id)
    return Response(status_code=204)


@router.post("/missions/{mission_id}/validate", dependencies=READ, tags=["missions"])
def validate_mission(request: Request, session: Db, mission_id: MissionId) -> ValidationResult:
    record = store.get_mission(session, mission_id)
    return ValidationResult(
        **services.validate(record.document, _custom(session), _catalogue(request))
    )


@router.post("/missions/{mission_id}/plan", dependencies=READ, tags=["missions"])
def plan_mission(request: Request, session: Db, mission_id: MissionId) -> dict:
    """The predictions before flight: legs, ETAs, energy, battery, and whether it fits."""
    record = store.get_mission(session, mission_id)
    return services.plan(record.document, _custom(session), _catalogue(request))


def _slug(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_-]+", "_", name).strip("_")[:80] or "mission"


@router.get("/missions/{mission_id}/export", dependencies=READ, tags=["missions"])
def export_mission(
    session: Db,
    mission_id: MissionId,
    format: Annotated[ExportFormat, Query()] = "json",
) -> Response:
    """The mission as a QGC ``.plan``, ``QGC WPL 110`` text or its JSON document."""
    record = store.get_mission(session, mission_id)
    text_, media, suffix = services.export(record.document, format)
    filename = f"{_slug(record.name)}{suffix}"
    return Response(
        text_, media_type=media,
        headers={"Content-Disposition": f'attachment; filename="{filename}"'},
    )  # fmt: skip


# runs ----------------------------------------------------------------------------------------
def _runs(request: Request) -> RunManager:
    return request.app.state.runs


def _speed(speed: RunSpeed) -> float | None:
    return None if speed == "max" else float(speed)


def _run_out(request: Request, session: Session, record: RunRecord) -> RunOut:
    # the live fields first: a run that has finished by then has its final row committed
    # (the worker writes it under the lock ``live`` takes), which the refresh then reads
    live = _runs(request).live(record.id)
    session.refresh(record)
    return RunOut(**run_fields(record, live))


def _follow_over_mavlink(
    request: Request, mission: MissionRecord, resolved: Any, run_id: int
) -> None:
    """A MAVLink vehicle of the mission follows the new run (the run never waits on it)."""
    gateway = request.app.state.mavlink
    control = _runs(request).control(run_id)
    if gateway is None or control is None:
        return
    try:
        gateway.run_started(mission, resolved, run_id, control)
    except Exception:
        log.exception("no MAVLink vehicle for run %d", run_id)


@router.post("/missions/{mission_id}/runs", status_code=201, dependencies=WRITE, tags=["runs"])
def start_run(
    request: Request, response: Response, session: Db, mission_id: MissionId, body: RunStart
) -> RunOut:
    """Fly the stored mission in the background (validated first: 422 with the issues)."""
    mission = store.get_mission(session, mission_id)
    resolved, plan = services.checked(mission.document, _custom(session), _catalogue(request))
    run_id = _runs(request).start(mission, resolved, plan.duration_s, _speed(body.speed))
    _follow_over_mavlink(request, mission, resolved, run_id)
    response.headers["Location"] = f"{API_PREFIX}/runs/{run_id}"
    return _run_out(request, session, store.get_run(session, run_id))


@router.get("/runs", dependencies=READ, tags=["runs"])
def list_runs(
    request: Request,
    session: Db,
    limit: Annotated[int, Query(ge=1, le=500)] = 50,
    offset: Offset = 0,
    mission_id: Annotated[int | None, Query(ge=1, le=ROW_ID_MAX)] = None,
) -> RunPage:
    """Runs by id, a page at a time (optionally of one mission)."""
    rows, total = store.list_runs(session, limit, offset, mission_id)
    items = [RunSummary(**run_fields(r, _runs(request).live(r.id))) for r in rows]
    return RunPage(items=items, total=total, limit=limit, offset=offset)


@router.get("/runs/{run_id}", dependencies=READ, tags=["runs"])
def get_run(request: Request, session: Db, run_id: RunId) -> RunOut:
    """Status, progress, sim time and the events so far; the summary once finished."""
    return _run_out(request, session, store.get_run(session, run_id))


@router.post("/runs/{run_id}/pause", dependencies=WRITE, tags=["runs"])
def pause_run(request: Request, session: Db, run_id: RunId) -> RunOut:
    """Hold the run at its next control update (409 once finished)."""
    record = store.get_run(session, run_id)
    _runs(request).pause(record)
    return _run_out(request, session, record)


@router.post("/runs/{run_id}/resume", dependencies=WRITE, tags=["runs"])
def resume_run(request: Request, session: Db, run_id: RunId) -> RunOut:
    record = store.get_run(session, run_id)
    _runs(request).resume(record)
    return _run_out(request, session, record)


@router.post("/runs/{run_id}/speed", dependencies=WRITE, tags=["runs"])
def set_run_speed(request: Request, session: Db, run_id: RunId, body: RunSpeedChange) -> RunOut:
    record = store.get_run(session, run_id)
    _runs(request).set_speed(record, _speed(body.speed))
    return _run_out(request, session, record)


@router.post("/runs/{run_id}/surface", dependencies=WRITE, tags=["runs"])
def surface_run(request: Request, session: Db, run_id: RunId) -> RunOut:
    """Surface at the next chance (top of a climb; at once on a propelled leg) for a GPS fix
    and comms, then carry on with the mission; a ``surfaced`` event with reason ``requested``."""
    record = store.get_run(session, run_id)
    _runs(request).request_surface(record)
    return _run_out(request, session, record)


@router.post("/runs/{run_id}/stop", dependencies=WRITE, tags=["runs"])
def stop_run(request: Request, session: Db, run_id: RunId) -> RunOut:
    """End the run at its next control update; its status becomes ``stopped``."""
    record = store.get_run(session, run_id)
    _runs(request).stop(record)
    return _run_out(request, session, record)


# telemetry -----------------------------------------------------------------------------------
StartS = Annotated[
    float | None, Query(ge=0, allow_inf_nan=False, description="from this sim time, s")
]
EndS = Annotated[
    float | None, Query(ge=0, allow_inf_nan=False, description="up to this sim time, s")
]
EveryS = Annotated[
    float | None,
    Query(gt=0, allow_inf_nan=False, description="at most one sample per this many seconds"),
]


def _attachment(run_id: int, name: str) -> dict[str, str]:
    return {"Content-Disposition": f'attachment; filename="run-{run_id}-{name}"'}


@router.get("/runs/{run_id}/telemetry", dependencies=READ, tags=["telemetry"])
def get_telemetry(
    session: Db, run_id: RunId, start_s: StartS = None, end_s: EndS = None, every_s: EveryS = None
) -> TelemetrySeries:
    """The run's stored (decimated) samples in a time range, as columns of arrays."""
    return TelemetrySeries(**telemetry.series(session, run_id, start_s, end_s, every_s))


@router.get(
    "/runs/{run_id}/telemetry.json", dependencies=READ, tags=["telemetry"],
    response_model=TelemetrySeries,
)  # fmt: skip
def download_telemetry_json(
    session: Db, run_id: RunId, start_s: StartS = None, end_s: EndS = None, every_s: EveryS = None
) -> Response:
    """The telemetry query as a file."""
    body = TelemetrySeries(**telemetry.series(session, run_id, start_s, end_s, every_s))
    return Response(
        body.model_dump_json(), media_type="application/json",
        headers=_attachment(run_id, "telemetry.json"),
    )  # fmt: skip


CSV_RESPONSE: dict[int | str, dict[str, Any]] = {
    200: {"content": {"text/csv": {"schema": {"type": "string"}}}}
}


@router.get(
    "/runs/{run_id}/telemetry.csv", dependencies=READ, tags=["telemetry"],
    response_class=Response, responses=CSV_RESPONSE,
)  # fmt: skip
def download_telemetry_csv(
    session: Db, run_id: RunId, start_s: StartS = None, end_s: EndS = None, every_s: EveryS = None
) -> Response:
    """The telemetry query as CSV: a header of the column names, one row per sample."""
    cols = telemetry.series(session, run_id, start_s, end_s, every_s)["columns"]
    return Response(
        telemetry.csv_text(cols), media_type="text/csv",
        headers=_attachment(run_id, "telemetry.csv"),
    )  # fmt: skip


@router.get(
    "/runs/{run_id}/trajectory.csv", dependencies=READ, tags=["telemetry"],
    response_class=StreamingResponse, responses=CSV_RESPONSE,
)  # fmt: skip
def download_trajectory(request: Request, session: Db, run_id: RunId) -> StreamingResponse:
    """Every control update of the run (its full-rate file, as far as written)."""
    store.get_run(session, run_id)
    path = telemetry.trajectory_path(request.app.state.data_dir, run_id)
    if not path.is_file():
        raise ApiProblem(404, f"run {run_id} has no trajectory file (it never flew)",
                         type_=NOT_FOUND)  # fmt: skip
    return StreamingResponse(
        telemetry.whole_lines(path), media_type="text/csv",
        headers=_attachment(run_id, "trajectory.csv"),
    )  # fmt: skip


NETCDF_RESPONSE: dict[int | str, dict[str, Any]] = {
    200: {
        "content": {"application/x-netcdf": {"schema": {"type": "string", "format": "binary"}}},
        "description": "NetCDF-4 file of simulated values in the chosen convention",
    },
    404: {"description": "no such run, or it has no trajectory yet"},
}


@router.get(
    "/runs/{run_id}/telemetry.nc", dependencies=READ, tags=["telemetry"],
    response_class=Response, responses=NETCDF_RESPONSE,
)  # fmt: skip
def download_netcdf(
    request: Request,
    session: Db,
    run_id: RunId,
    convention: Annotated[
        exports.Convention,
        Query(description="IOOS Glider DAC 2.0 trajectory file, or OceanGliders OG1"),
    ] = "glider-dac",
) -> Response:
    """The run (finished, or as far as it has flown) as NetCDF in a glider community format,
    with its simulated CTD, GPS and dead-reckoned positions; every value is marked simulated.
    See docs/exports.md."""
    record = store.get_run(session, run_id)
    body = exports.netcdf(record, request.app.state.data_dir, convention)
    return Response(
        body, media_type="application/x-netcdf",
        headers=_attachment(run_id, f"{convention}.nc"),
    )  # fmt: skip


@router.websocket("/runs/{run_id}/stream")
async def stream_run(ws: WebSocket, run_id: RunId) -> None:
    """Live frames of a run at ``?rate_hz=`` (default 10, at most 50); needs the token as
    ``?token=`` or ``Authorization: Bearer``. Refusals close with 4401 (token), 4404 (no such
    run) or 4422 (bad rate) and a reason; the end of the run closes with 1000."""
    state = ws.app.state
    await stream.stream(ws, state.runs, state.db, state.token.value, run_id)

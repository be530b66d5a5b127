"""Environments: the bundled synthetic sites and stored environments (water, currents, seabed).

A mission names one in its ``environment`` field (or holds one inline); the server copies the
named environment into the mission when it is saved, so a run flies the water it was planned
in even if the stored environment changes later. Currents and seabed grids can be uploaded as
CSV or NetCDF (``server/environment_files.py`` lists the layouts).
"""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Depends, Query, Request, Response
from pydantic import ValidationError

import sim_core
from sim_core import Environment
from sim_core.errors import GlideStationError, field_path
from sim_core.sites import site_summary

from . import environment_files, store
from .db.models import EnvironmentRecord
from .problems import CONFLICT, INVALID, ApiProblem, input_problem, issue
from .routes import API_PREFIX, READ, WRITE, Db, raw_body
from .schemas import (
    ROW_ID_MAX,
    EnvironmentCreate,
    EnvironmentDetail,
    EnvironmentList,
    EnvironmentSummary,
    EnvironmentUpdate,
)

router = APIRouter(prefix=API_PREFIX, tags=["environments"])
_TAGS = frozenset({"constant", "teos10"})
UPLOAD_BODY = {
    "requestBody": {
        "required": True,
        "content": {
            "text/csv": {"schema": {"type": "string"}},
            "application/x-netcdf": {"schema": {"type": "string", "format": "binary"}},
        },
    }
}


def _parsed(doc: dict[str, Any]) -> Environment:
    try:
        return Environment.model_validate(doc)
    except ValidationError as e:
        issues = [
            issue(field_path(("environment", *err["loc"]), _TAGS, "environment"),
                  err.get("input") if not isinstance(err.get("input"), dict) else None,
                  err["msg"].removeprefix("Value error, "))
            for err in e.errors()
        ]  # fmt: skip
        raise ApiProblem(
            422, f"{len(issues)} problem(s): {issues[0]['path']}: {issues[0]['reason']}",
            type_=INVALID, title="Invalid environment", issues=issues,
        ) from None  # fmt: skip


def _current_kind(env: Environment) -> str:
    c = env.current
    if len(c.times_s) > 1:
        return "time-varying"
    if len(c.depths_m) > 1:
        return "layered"
    return "uniform" if any(any(v) for v in c.velocity_ned_mps[0]) else "none"


def _summary(name: str, kind: str, env: Environment, description: str, source: str) -> dict:
    return {
        "name": name, "kind": kind, "description": description, "source": source,
        "current": _current_kind(env), "has_bathymetry": env.bathymetry is not None,
        "density_model": env.density.model,
    }  # fmt: skip


def _stored(record: EnvironmentRecord) -> EnvironmentDetail:
    doc = record.document
    env = Environment.model_validate(doc["environment"])
    return EnvironmentDetail(
        **_summary(record.name, "stored", env, doc.get("description", ""), ""),
        environment=doc["environment"], revision=record.revision,
        created_at=record.created_at, updated_at=record.updated_at,
    )  # fmt: skip


def _refuse_site(name: str) -> None:
    if name in sim_core.sites():
        raise ApiProblem(409, f"{name!r} is a bundled site: sites are read-only", type_=CONFLICT)


def _document(description: str, env: Environment) -> dict[str, Any]:
    return {"description": description, "environment": env.model_dump(mode="json")}


@router.get("/environments", dependencies=READ)
def list_environments(session: Db) -> EnvironmentList:
    """The bundled sites, then the stored environments, by name."""
    out = []
    for name in sim_core.sites():
        s = site_summary(name)
        out.append(EnvironmentSummary(**_summary(name, "site", sim_core.load_site(name),
                                                 s["description"], s["source"])))  # fmt: skip
    for record in store.list_named(EnvironmentRecord, session):
        detail = _stored(record)
        out.append(
            EnvironmentSummary(**detail.model_dump(include=set(EnvironmentSummary.model_fields)))
        )
    return EnvironmentList(environments=out)


@router.get("/environments/{name}", dependencies=READ)
def get_environment(session: Db, name: str) -> EnvironmentDetail:
    """A site or stored environment with its whole document (currents, seabed grid, water)."""
    if name in sim_core.sites():
        s = site_summary(name)
        env = sim_core.load_site(name)
        return EnvironmentDetail(
            **_summary(name, "site", env, s["description"], s["source"]),
            environment=env.model_dump(mode="json"),
        )  # fmt: skip
    return _stored(store.get_named(EnvironmentRecord, session, name))


@router.post("/environments", status_code=201, dependencies=WRITE)
def create_environment(
    response: Response, session: Db, body: EnvironmentCreate
) -> EnvironmentDetail:
    """Store an environment under a new name (sites' names are taken)."""
    _refuse_site(body.name)
    env = _parsed(body.environment)
    record = store.create_named(
        EnvironmentRecord, session, body.name, _document(body.description, env)
    )
    response.headers["Location"] = f"{API_PREFIX}/environments/{body.name}"
    return _stored(record)


@router.put("/environments/{name}", dependencies=WRITE)
def update_environment(session: Db, name: str, body: EnvironmentUpdate) -> EnvironmentDetail:
    """Replace a stored environment; ``revision`` must be the one stored (else 409)."""
    _refuse_site(name)
    store.get_named(EnvironmentRecord, session, name)
    env = _parsed(body.environment)
    document = _document(body.description, env)
    return _stored(store.update_named(EnvironmentRecord, session, name, body.revision, document))


@router.delete("/environments/{name}", status_code=204, dependencies=WRITE)
def delete_environment(session: Db, name: str) -> Response:
    """Missions that named it keep their copy."""
    _refuse_site(name)
    store.delete_named(EnvironmentRecord, session, name)
    return Response(status_code=204)


Revision = Annotated[
    int, Query(ge=1, le=ROW_ID_MAX, description="the revision this upload replaces")
]
OriginLat = Annotated[
    float | None, Query(ge=-90, le=90, description="places a lat/lon grid: origin latitude")
]
OriginLon = Annotated[float | None, Query(ge=-180, le=360, description="origin longitude")]


def _upload(session: Db, name: str, revision: int, part: str, value: Any) -> EnvironmentDetail:
    _refuse_site(name)
    record = store.get_named(EnvironmentRecord, session, name)
    env = Environment.model_validate(record.document["environment"]).model_copy(
        update={part: value}
    )
    document = _document(record.document.get("description", ""), _parsed(env.model_dump()))
    return _stored(store.update_named(EnvironmentRecord, session, name, revision, document))


def _read(request: Request, body: bytes, what: str, origin: tuple | None) -> Any:
    try:
        kind = environment_files.file_kind(request.headers.get("content-type", ""))
        parse = getattr(environment_files, f"{what}_from_{kind}")
        return parse(body) if what == "current" else parse(body, origin)
    except GlideStationError as e:
        raise input_problem(e, f"Invalid {what} file") from None


@router.put("/environments/{name}/current", dependencies=WRITE, openapi_extra=UPLOAD_BODY)
def upload_current(
    request: Request,
    session: Db,
    name: str,
    revision: Revision,
    body: Annotated[bytes, Depends(raw_body)],
) -> EnvironmentDetail:
    """Replace the environment's current field with an uploaded CSV or NetCDF file."""
    current = _read(request, body, "current", None)
    return _upload(session, name, revision, "current", current)


@router.put("/environments/{name}/bathymetry", dependencies=WRITE, openapi_extra=UPLOAD_BODY)
def upload_bathymetry(
    request: Request,
    session: Db,
    name: str,
    revision: Revision,
    body: Annotated[bytes, Depends(raw_body)],
    origin_lat_deg: OriginLat = None,
    origin_lon_deg: OriginLon = None,
) -> EnvironmentDetail:
    """Replace the seabed grid with an uploaded CSV or NetCDF file (metres around the mission
    origin, or latitude/longitude placed around ``origin_lat_deg``/``origin_lon_deg``)."""
    origin = None
    if origin_lat_deg is not None and origin_lon_deg is not None:
        origin = (origin_lat_deg, origin_lon_deg)
    seabed = _read(request, body, "bathymetry", origin)
    return _upload(session, name, revision, "bathymetry", seabed)

"""The ``/api/v1/ensembles`` and ``/api/v1/sweeps`` routes: start, follow, cancel, download.

Starting needs the API token; reading is open unless ``GLIDESTATION_OPEN_READS=false``. An
ensemble is of a stored mission (``mission_id``) or of a mission document; a sweep is a sweep
spec whose mission is a document and whose vehicles are presets or stored custom vehicles (a
request never makes the server read a file).
"""

from __future__ import annotations

import tempfile
from datetime import datetime
from pathlib import Path
from typing import Annotated, Any

from fastapi import APIRouter, Depends, FastAPI, Query, Request, Response
from pydantic import BaseModel, ConfigDict, Field, model_validator
from sqlalchemy.orm import Session

from missions.ensemble import members_csv
from missions.perturbation import Perturbations
from missions.sweep import (
    SweepError,
    SweepPlan,
    SweepSpec,
    bundled_specs,
    load_text,
    parse_sweep,
    prepare,
    rows_csv,
    sweep_points,
)
from missions.sweep_plot import plot_sweep
from sim_core.errors import GlideStationError

from . import services, store
from .batch_jobs import (
    BatchJobs,
    ensemble_members,
    ensemble_summary,
    get_ensemble,
    get_sweep,
    list_page,
    members_since,
    sweep_results,
    sweep_results_since,
)
from .batch_tasks import ensemble_work, sweep_work
from .dask_cluster import ClusterHandle
from .db.models import EnsembleRecord, SweepRecord
from .problems import INVALID, NOT_FOUND, ApiProblem, input_problem
from .routes import (
    API_PREFIX,
    READ,
    WRITE,
    Db,
    Offset,
    RowId,
    _catalogue,
    _custom,
    raw_body,
)
from .schemas import ROW_ID_MAX
from .settings import Settings

MAX_MEMBERS = 10_000

router = APIRouter(prefix=API_PREFIX)


class EnsembleStart(BaseModel):
    model_config = ConfigDict(extra="forbid")
    mission_id: int | None = Field(
        default=None, ge=1, le=ROW_ID_MAX, description="a stored mission"
    )
    mission: dict[str, Any] | None = Field(default=None, description="or a mission document")
    members: int = Field(ge=1, le=MAX_MEMBERS)
    perturbations: Perturbations = Perturbations()
    seed: int = Field(default=0, ge=0, le=2**31 - 1)

    @model_validator(mode="after")
    def _one_mission(self) -> EnsembleStart:
        if (self.mission_id is None) == (self.mission is None):
            raise ValueError("give mission_id or mission, not both")
        return self


class Progress(BaseModel):
    id: int
    status: str
    reason: str
    total: int
    done: int
    failed: int
    progress: float = Field(description="fraction of the tasks finished")
    created_at: datetime
    started_at: datetime | None
    finished_at: datetime | None


class EnsembleOut(Progress):
    mission_id: int | None
    mission_name: str
    members: int
    seed: int
    perturbations: dict[str, Any]


class EnsemblePage(BaseModel):
    items: list[EnsembleOut]
    total: int
    limit: int
    offset: int


class SweepStart(BaseModel):
    model_config = ConfigDict(extra="forbid")
    spec: dict[str, Any] = Field(description="a glidestation.sweep/1 document")


class SweepOut(Progress):
    name: str
    evaluate: str
    parameters: list[str] = Field(description="the swept parameters (grid and listed points)")
    outputs: list[str]
    plots: list[dict[str, Any]] = Field(description="the figures the spec declares")


class SweepPage(BaseModel):
    items: list[SweepOut]
    total: int
    limit: int
    offset: int


class SweepCheck(BaseModel):
    """A spec as the server reads it, and what starting it would evaluate."""

    spec: dict[str, Any] = Field(description="the spec as a document, ready for POST /sweeps")
    name: str
    title: str
    evaluate: str
    points: int = Field(description="how many points it evaluates")
    parameters: list[str] = Field(description="the swept parameters (grid and listed points)")
    outputs: list[str]
    figures: list[str] = Field(description="the PNG figures it declares")


class SweepExample(SweepCheck):
    file: str
    text: str = Field(description="the spec file as shipped (YAML, with its comments)")


class SweepExamples(BaseModel):
    items: list[SweepExample]


def _jobs(request: Request) -> BatchJobs:
    return request.app.state.batch


def _progress(r: EnsembleRecord | SweepRecord, total: int) -> dict[str, Any]:
    return {
        "id": r.id, "status": r.status, "reason": r.reason, "total": total, "done": r.done,
        "failed": r.failed, "progress": r.done / total if total else 1.0,
        "created_at": r.created_at, "started_at": r.started_at, "finished_at": r.finished_at,
    }  # fmt: skip


def _ensemble_out(r: EnsembleRecord) -> EnsembleOut:
    return EnsembleOut(
        **_progress(r, r.members), mission_id=r.mission_id, mission_name=r.mission.get("name", ""),
        members=r.members, seed=r.seed, perturbations=r.perturbations,
    )  # fmt: skip


def _swept(grid: dict[str, Any], points: list[dict[str, Any]]) -> list[str]:
    return list(dict.fromkeys([*grid, *(k for p in points for k in p)]))


def _sweep_out(r: SweepRecord) -> SweepOut:
    spec = r.spec
    return SweepOut(
        **_progress(r, r.points), name=r.name, evaluate=spec["evaluate"],
        parameters=_swept(spec.get("grid", {}), spec.get("points", [])),
        outputs=spec["outputs"], plots=spec.get("plots", []),
    )  # fmt: skip


Limit = Annotated[int, Query(ge=1, le=500)]


def _attachment(name: str) -> dict[str, str]:
    return {"Content-Disposition": f'attachment; filename="{name}"'}


# ensembles -------------------------------------------------------------------------------------
@router.post("/ensembles", status_code=201, dependencies=WRITE, tags=["ensembles"])
def start_ensemble(
    request: Request, response: Response, session: Db, body: EnsembleStart
) -> EnsembleOut:
    """Fly ``members`` perturbed copies of a mission on the Dask cluster (validated first)."""
    doc = body.mission
    if body.mission_id is not None:
        doc = store.get_mission(session, body.mission_id).document
    resolved, _ = services.checked(doc, _custom(session), _catalogue(request))
    mission_doc = services.mission_document(resolved.mission)
    # the vehicle as a complete document: presets and custom vehicles alike reach the workers
    vehicle_doc = resolved.vehicle.spec.model_dump(mode="json", by_alias=True, exclude_none=True)
    record = EnsembleRecord(
        mission_id=body.mission_id, mission=mission_doc, vehicle=vehicle_doc,
        perturbations=body.perturbations.model_dump(mode="json", exclude_none=True),
        members=body.members, seed=body.seed, status="queued",
    )  # fmt: skip
    session.add(record)
    session.commit()
    work = ensemble_work(vehicle_doc, mission_doc, body.perturbations, body.seed, body.members)
    _jobs(request).start("ensemble", record.id, work)
    response.headers["Location"] = f"{API_PREFIX}/ensembles/{record.id}"
    return _ensemble_out(get_ensemble(session, record.id))


@router.get("/ensembles", dependencies=READ, tags=["ensembles"])
def list_ensembles(
    session: Db,
    limit: Limit = 50,
    offset: Offset = 0,
    mission_id: Annotated[int | None, Query(ge=1, le=ROW_ID_MAX)] = None,
) -> EnsemblePage:
    """A page of the ensembles, oldest first; ``mission_id``: of that stored mission only."""
    where = () if mission_id is None else (EnsembleRecord.mission_id == mission_id,)
    rows, total = list_page(session, EnsembleRecord, limit, offset, *where)
    return EnsemblePage(items=[_ensemble_out(r) for r in rows], total=total, limit=limit,
                        offset=offset)  # fmt: skip


@router.get("/ensembles/{ensemble_id}", dependencies=READ, tags=["ensembles"])
def get_ensemble_status(session: Db, ensemble_id: RowId) -> EnsembleOut:
    """Status and progress (members done and failed of the total)."""
    return _ensemble_out(get_ensemble(session, ensemble_id))


@router.get("/ensembles/{ensemble_id}/results", dependencies=READ, tags=["ensembles"])
def get_ensemble_results(
    request: Request, session: Db, ensemble_id: RowId, corridors: bool = True
) -> dict:
    """Distributions over the members finished so far: arrival per waypoint, duration, energy,
    dives, abort rate and reasons, docking, and the track corridors (over time, per leg;
    ``corridors=false`` leaves them out, which keeps the answer small and quick)."""
    record = get_ensemble(session, ensemble_id)
    summary = ensemble_summary(session, record, corridors, _jobs(request))
    return {"ensemble": _ensemble_out(record).model_dump(mode="json"),
            "summary": services.finite(summary)}  # fmt: skip


@router.get("/ensembles/{ensemble_id}/members", dependencies=READ, tags=["ensembles"])
def get_ensemble_members(
    session: Db,
    ensemble_id: RowId,
    limit: Limit = 50,
    offset: Offset = 0,
    since: Annotated[int | None, Query(ge=0, le=ROW_ID_MAX)] = None,
    track: bool = True,
) -> dict:
    """The finished members by index: scalars, draws, arrivals, track, or the error.

    ``since``: only the members recorded after that ``cursor`` of an earlier answer, in the
    order they finished (``offset`` is then ignored), so that following a running ensemble
    costs only its new members; ``cursor`` is where the next call takes up. ``track=false``
    leaves out each member's track (most of its size)."""
    get_ensemble(session, ensemble_id)
    if since is None:
        items, total = ensemble_members(session, ensemble_id, limit, offset)
        cursor = None
    else:
        items, total, cursor = members_since(session, ensemble_id, since, limit)
    if not track:
        items = [{k: v for k, v in m.items() if k != "track"} for m in items]
    return {"items": services.finite(items), "total": total, "limit": limit, "offset": offset,
            "cursor": cursor}  # fmt: skip


CSV = {200: {"content": {"text/csv": {"schema": {"type": "string"}}}}}
BINARY = {"schema": {"type": "string", "format": "binary"}}
NETCDF = {200: {"content": {"application/x-netcdf": BINARY}}}


@router.get(
    "/ensembles/{ensemble_id}/members.csv", dependencies=READ, tags=["ensembles"],
    response_class=Response, responses=CSV,
)  # fmt: skip
def download_members_csv(session: Db, ensemble_id: RowId) -> Response:
    get_ensemble(session, ensemble_id)
    members, _ = ensemble_members(session, ensemble_id)
    return Response(members_csv(members), media_type="text/csv",
                    headers=_attachment(f"ensemble-{ensemble_id}-members.csv"))  # fmt: skip


@router.get(
    "/ensembles/{ensemble_id}/ensemble.nc", dependencies=READ, tags=["ensembles"],
    response_class=Response, responses=NETCDF,
)  # fmt: skip
def download_ensemble_netcdf(request: Request, session: Db, ensemble_id: RowId) -> Response:
    """Members' scalars and arrivals and the corridor over time, as NetCDF-4."""
    from .ensemble_netcdf import write_ensemble_netcdf

    record = get_ensemble(session, ensemble_id)
    members, _ = ensemble_members(session, ensemble_id)
    summary = {**ensemble_summary(session, record), "mission": record.mission.get("name"),
               "seed": record.seed}  # fmt: skip
    scratch = request.app.state.data_dir / "scratch"
    scratch.mkdir(mode=0o700, parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=scratch) as tmp:
        path = write_ensemble_netcdf(Path(tmp) / "ensemble.nc", members, summary)
        data = path.read_bytes()
    return Response(data, media_type="application/x-netcdf",
                    headers=_attachment(f"ensemble-{ensemble_id}.nc"))  # fmt: skip


@router.post("/ensembles/{ensemble_id}/cancel", dependencies=WRITE, tags=["ensembles"])
def cancel_ensemble(request: Request, session: Db, ensemble_id: RowId) -> EnsembleOut:
    """Drop the members not yet finished (409 once the ensemble has finished)."""
    record = get_ensemble(session, ensemble_id)
    _jobs(request).cancel("ensemble", ensemble_id, record.status)
    return _ensemble_out(get_ensemble(session, ensemble_id))


# sweeps ----------------------------------------------------------------------------------------
def _sweep_vehicle(request: Request, session: Session, name: str) -> dict[str, Any]:
    """A preset or stored custom vehicle as a complete document (never a file)."""
    if name in services.presets():
        vehicle = services.preset(name)
    else:
        record = store.find_vehicle(session, name)
        if record is None:
            raise GlideStationError(
                "vehicle", name, f"no such vehicle; presets are {', '.join(services.presets())}"
            )
        vehicle = _catalogue(request).build(record.document)
    return vehicle.spec.model_dump(mode="json", by_alias=True, exclude_none=True)


def _prepared(request: Request, session: Session, doc: Any) -> tuple[SweepSpec, SweepPlan]:
    """A spec document checked and its vehicles loaded, or a 422 naming the bad field."""
    try:
        spec = parse_sweep(doc)
        if isinstance(spec.mission, str):
            raise SweepError("spec.mission", spec.mission, "give the mission as a document")
        plan = prepare(spec, vehicle_document=lambda n: _sweep_vehicle(request, session, n))
    except GlideStationError as e:
        raise input_problem(e, "Invalid sweep") from None
    return spec, plan


def _check(spec: SweepSpec, doc: dict[str, Any]) -> dict[str, Any]:
    return {
        "spec": doc, "name": spec.name, "title": spec.title, "evaluate": spec.evaluate,
        "points": len(sweep_points(spec)), "parameters": _swept(spec.grid, spec.points),
        "outputs": spec.outputs, "figures": [p.file for p in spec.plots],
    }  # fmt: skip


SPEC_TEXT_BODY = {
    "requestBody": {
        "required": True,
        "content": {
            "application/yaml": {"schema": {"type": "string"}},
            "application/json": {"schema": {"type": "object"}},
            "text/plain": {"schema": {"type": "string"}},
        },
    }
}


@router.get("/sweeps/examples", dependencies=READ, tags=["sweeps"])
def list_sweep_examples() -> SweepExamples:
    """The seed-study specs shipped with the server, as YAML text and as documents."""
    items = []
    for file, text in bundled_specs():
        doc = load_text(text, file)
        items.append(SweepExample(file=file, text=text, **_check(parse_sweep(doc, file), doc)))
    return SweepExamples(items=items)


@router.post("/sweeps/check", dependencies=READ, tags=["sweeps"], openapi_extra=SPEC_TEXT_BODY)
def check_sweep(
    request: Request, session: Db, body: Annotated[bytes, Depends(raw_body)]
) -> SweepCheck:
    """A sweep spec as YAML or JSON text, checked as ``POST /sweeps`` would check it (it
    stores and starts nothing): the spec as a document and how many points it has, or 422."""
    try:
        doc = load_text(body.decode("utf-8-sig"), "spec", aliases=False)
    except UnicodeDecodeError as e:
        raise ApiProblem(422, f"the spec is not UTF-8 text (byte {e.start})", type_=INVALID,
                         title="Invalid sweep") from None  # fmt: skip
    except GlideStationError as e:
        raise input_problem(e, "Invalid sweep") from None
    spec, _ = _prepared(request, session, doc)
    return SweepCheck(**_check(spec, doc))


@router.post("/sweeps", status_code=201, dependencies=WRITE, tags=["sweeps"])
def start_sweep(request: Request, response: Response, session: Db, body: SweepStart) -> SweepOut:
    """Evaluate every point of a sweep spec on the Dask cluster."""
    spec, plan = _prepared(request, session, body.spec)
    work = sweep_work(plan)
    stored = {**body.spec, "vehicles": plan.vehicles}
    record = SweepRecord(name=spec.name, spec=stored, points=len(work), status="queued",
                         results=[])  # fmt: skip
    session.add(record)
    session.commit()
    _jobs(request).start("sweep", record.id, work)
    response.headers["Location"] = f"{API_PREFIX}/sweeps/{record.id}"
    return _sweep_out(get_sweep(session, record.id))


@router.get("/sweeps", dependencies=READ, tags=["sweeps"])
def list_sweeps(session: Db, limit: Limit = 50, offset: Offset = 0) -> SweepPage:
    rows, total = list_page(session, SweepRecord, limit, offset)
    return SweepPage(items=[_sweep_out(r) for r in rows], total=total, limit=limit,
                     offset=offset)  # fmt: skip


@router.get("/sweeps/{sweep_id}", dependencies=READ, tags=["sweeps"])
def get_sweep_status(session: Db, sweep_id: RowId) -> SweepOut:
    return _sweep_out(get_sweep(session, sweep_id))


@router.get("/sweeps/{sweep_id}/spec", dependencies=READ, tags=["sweeps"])
def get_sweep_spec(session: Db, sweep_id: RowId) -> dict[str, Any]:
    """The spec document the sweep was started with, ready for ``POST /sweeps`` again."""
    return _spec_document(get_sweep(session, sweep_id))


@router.get("/sweeps/{sweep_id}/results", dependencies=READ, tags=["sweeps"])
def get_sweep_results(
    session: Db,
    sweep_id: RowId,
    since: Annotated[int | None, Query(ge=0, le=ROW_ID_MAX)] = None,
    limit: Limit = 500,
) -> dict:
    """The points evaluated so far, by index: parameters, outputs, or the error.

    ``since``: only the points that finished after that ``cursor`` of an earlier answer, at
    most ``limit`` of them, in the order they finished, so that following a running sweep
    costs only its new points; ``cursor`` is where the next call takes up."""
    record = get_sweep(session, sweep_id)
    if since is None:
        results, cursor = sweep_results(record), len(record.results)
    else:
        results, cursor = sweep_results_since(record, since, limit)
    return {"sweep": _sweep_out(record).model_dump(mode="json"),
            "results": services.finite(results), "total": len(record.results),
            "cursor": cursor}  # fmt: skip


def _spec_document(record: SweepRecord) -> dict[str, Any]:
    """The spec as sent: the stored one less the vehicle documents it was started with."""
    return {k: v for k, v in record.spec.items() if k != "vehicles"}


def _spec(record: SweepRecord) -> Any:
    return parse_sweep(_spec_document(record))


@router.get(
    "/sweeps/{sweep_id}/results.csv", dependencies=READ, tags=["sweeps"],
    response_class=Response, responses=CSV,
)  # fmt: skip
def download_sweep_csv(session: Db, sweep_id: RowId) -> Response:
    record = get_sweep(session, sweep_id)
    return Response(rows_csv(_spec(record), sweep_results(record)), media_type="text/csv",
                    headers=_attachment(f"sweep-{sweep_id}.csv"))  # fmt: skip


@router.get(
    "/sweeps/{sweep_id}/figures/{file}", dependencies=READ, tags=["sweeps"],
    response_class=Response, responses={200: {"content": {"image/png": {}}}},
)  # fmt: skip
def get_sweep_figure(request: Request, session: Db, sweep_id: RowId, file: str) -> Response:
    """A figure the spec declares, drawn from the points evaluated so far."""
    record = get_sweep(session, sweep_id)
    spec = _spec(record)
    plots = [p for p in spec.plots if p.file == file]
    if not plots:
        names = ", ".join(p.file for p in spec.plots) or "none"
        raise ApiProblem(404, f"sweep {sweep_id} has no figure {file!r}; it has {names}",
                         type_=NOT_FOUND)  # fmt: skip
    only = spec.model_copy(update={"plots": plots})
    scratch = request.app.state.data_dir / "scratch"
    scratch.mkdir(mode=0o700, parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=scratch) as tmp:
        (path,) = plot_sweep(only, sweep_results(record), Path(tmp))
        data = path.read_bytes()
    return Response(data, media_type="image/png")


@router.post("/sweeps/{sweep_id}/cancel", dependencies=WRITE, tags=["sweeps"])
def cancel_sweep(request: Request, session: Db, sweep_id: RowId) -> SweepOut:
    record = get_sweep(session, sweep_id)
    _jobs(request).cancel("sweep", sweep_id, record.status)
    return _sweep_out(get_sweep(session, sweep_id))


def install(app: FastAPI, settings: Settings) -> BatchJobs:
    """The jobs of this app (``app.state.batch``) and their routes; leftovers interrupted."""
    jobs = BatchJobs(app.state.db, ClusterHandle(settings.dask_scheduler, settings.dask_workers))
    jobs.recover()
    app.state.batch = jobs
    app.include_router(router)
    return jobs

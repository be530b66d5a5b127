"""Reading and writing the stored missions, custom vehicles, environments, runs and telemetry.

Updates are optimistic: an ``UPDATE ... WHERE revision = :given`` that changes no row means
someone else wrote first, and the caller gets a 409 with the revision now stored.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import partial
from typing import Any

from sqlalchemy import func, insert, select, update
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from .db.models import (
    EnvironmentRecord,
    MissionRecord,
    RunRecord,
    TelemetryRecord,
    VehicleRecord,
    utcnow,
)
from .problems import CONFLICT, NOT_FOUND, REVISION_CONFLICT, ApiProblem


def _not_found(what: str) -> ApiProblem:
    return ApiProblem(404, f"no {what}", type_=NOT_FOUND)


def _revision_conflict(what: str, given: int, current: int) -> ApiProblem:
    return ApiProblem(
        409,
        f"{what} is at revision {current}, the update was made against revision {given}; "
        "read it again and reapply the change",
        type_=REVISION_CONFLICT,
        title="Revision conflict",
        current_revision=current,
    )


def _update_revisioned(
    session: Session,
    model: type[MissionRecord] | type[VehicleRecord] | type[EnvironmentRecord],
    where: Any,
    revision: int,
    values: dict[str, Any],
    fetch: Callable[[], Any],
    what: str,
) -> Any:
    """One optimistic update: the row changes only if it is still at ``revision``."""
    result = session.execute(
        update(model)
        .where(where, model.revision == revision)
        .values(**values, revision=model.revision + 1, updated_at=utcnow())
        .execution_options(synchronize_session=False)
    )
    if result.rowcount == 0:  # type: ignore[attr-defined]
        session.rollback()
        raise _revision_conflict(what, revision, fetch().revision)
    session.commit()
    record = fetch()
    session.refresh(record)
    return record


# missions ------------------------------------------------------------------------------------
def create_mission(session: Session, document: dict[str, Any]) -> MissionRecord:
    record = MissionRecord(
        name=document["name"], vehicle=document["vehicle"], document=document, revision=1
    )
    session.add(record)
    session.commit()
    return record


def get_mission(session: Session, mission_id: int) -> MissionRecord:
    record = session.get(MissionRecord, mission_id)
    if record is None:
        raise _not_found(f"mission {mission_id}")
    return record


def list_missions(session: Session, limit: int, offset: int) -> tuple[list[MissionRecord], int]:
    total = session.scalar(select(func.count()).select_from(MissionRecord)) or 0
    rows = session.scalars(
        select(MissionRecord).order_by(MissionRecord.id).limit(limit).offset(offset)
    ).all()
    return list(rows), total


def update_mission(
    session: Session, mission_id: int, revision: int, document: dict[str, Any]
) -> MissionRecord:
    return _update_revisioned(
        session,
        MissionRecord,
        MissionRecord.id == mission_id,
        revision,
        {"name": document["name"], "vehicle": document["vehicle"], "document": document},
        lambda: get_mission(session, mission_id),
        f"mission {mission_id}",
    )


def delete_mission(session: Session, mission_id: int) -> None:
    session.delete(get_mission(session, mission_id))
    session.commit()


# named documents: custom vehicles and stored environments ------------------------------------
NamedRecord = VehicleRecord | EnvironmentRecord
_WHAT = {VehicleRecord: "custom vehicle", EnvironmentRecord: "environment"}


def find_named(model: type[NamedRecord], session: Session, name: str) -> Any:
    return session.scalar(select(model).where(model.name == name))


def get_named(model: type[NamedRecord], session: Session, name: str) -> Any:
    record = find_named(model, session, name)
    if record is None:
        raise _not_found(f"{_WHAT[model]} {name!r}")
    return record


def list_named(model: type[NamedRecord], session: Session) -> list[Any]:
    return list(session.scalars(select(model).order_by(model.name)).all())


def create_named(
    model: type[NamedRecord], session: Session, name: str, document: dict[str, Any]
) -> Any:
    record = model(name=name, document=document, revision=1)
    session.add(record)
    try:
        session.commit()
    except IntegrityError:  # the unique name, taken by a concurrent create
        session.rollback()
        raise ApiProblem(409, f"a {_WHAT[model]} {name!r} exists", type_=CONFLICT) from None
    return record


def update_named(
    model: type[NamedRecord], session: Session, name: str, revision: int, document: dict[str, Any]
) -> Any:
    return _update_revisioned(
        session,
        model,
        model.name == name,
        revision,
        {"document": document},
        lambda: get_named(model, session, name),
        f"{_WHAT[model]} {name!r}",
    )


def delete_named(model: type[NamedRecord], session: Session, name: str) -> None:
    session.delete(get_named(model, session, name))
    session.commit()


find_vehicle = partial(find_named, VehicleRecord)
get_vehicle = partial(get_named, VehicleRecord)
list_vehicle_records = partial(list_named, VehicleRecord)
create_vehicle = partial(create_named, VehicleRecord)
update_vehicle = partial(update_named, VehicleRecord)
delete_vehicle = partial(delete_named, VehicleRecord)


# runs ----------------------------------------------------------------------------------------
def create_run(session: Session, mission: MissionRecord, speed: float | None) -> int:
    """A queued run with a copy of the mission as it is now; its id."""
    record = RunRecord(
        mission_id=mission.id, mission_revision=mission.revision, mission=mission.document,
        status="queued", reason="", speed=speed, sim_time_s=0.0, progress=0.0, events=[],
    )  # fmt: skip
    session.add(record)
    session.commit()
    return record.id


def update_run(session: Session, run_id: int, values: dict[str, Any]) -> None:
    columns = RunRecord.__table__.columns.keys()
    session.execute(
        update(RunRecord)
        .where(RunRecord.id == run_id)
        .values(**{k: v for k, v in values.items() if k in columns})
    )
    session.commit()


def get_run(session: Session, run_id: int) -> RunRecord:
    record = session.get(RunRecord, run_id)
    if record is None:
        raise _not_found(f"run {run_id}")
    return record


def list_runs(
    session: Session, limit: int, offset: int, mission_id: int | None = None
) -> tuple[list[RunRecord], int]:
    where = [] if mission_id is None else [RunRecord.mission_id == mission_id]
    total = session.scalar(select(func.count()).select_from(RunRecord).where(*where)) or 0
    rows = session.scalars(
        select(RunRecord).where(*where).order_by(RunRecord.id).limit(limit).offset(offset)
    ).all()
    return list(rows), total


def interrupt_runs(session: Session, statuses: tuple[str, ...], reason: str) -> int:
    """Mark every run in one of ``statuses`` interrupted; how many."""
    result = session.execute(
        update(RunRecord)
        .where(RunRecord.status.in_(statuses))
        .values(status="interrupted", reason=reason, finished_at=utcnow())
    )
    session.commit()
    return result.rowcount  # type: ignore[attr-defined]


# telemetry -----------------------------------------------------------------------------------
def add_telemetry(session: Session, run_id: int, samples: list[dict[str, Any]]) -> None:
    """Queue samples for the session's next commit (the run's status update commits them)."""
    if samples:
        session.execute(
            insert(TelemetryRecord),
            [{"run_id": run_id, "t_s": s["t_s"],
              "data": {k: v for k, v in s.items() if k != "t_s"}} for s in samples],
        )  # fmt: skip


def telemetry(
    session: Session, run_id: int, start_s: float | None, end_s: float | None
) -> list[tuple[float, dict[str, Any]]]:
    """A run's stored samples in ``[start_s, end_s]``, oldest first, as ``(t_s, sample)``."""
    where = [TelemetryRecord.run_id == run_id]
    if start_s is not None:
        where.append(TelemetryRecord.t_s >= start_s)
    if end_s is not None:
        where.append(TelemetryRecord.t_s <= end_s)
    rows = session.execute(
        select(TelemetryRecord.t_s, TelemetryRecord.data)
        .where(*where)
        .order_by(TelemetryRecord.t_s, TelemetryRecord.id)
    ).all()
    return [(t, {"t_s": t, **data}) for t, data in rows]


def last_telemetry(session: Session, run_id: int) -> dict[str, Any] | None:
    """A run's newest stored sample (None when it has none)."""
    row = session.execute(
        select(TelemetryRecord.t_s, TelemetryRecord.data)
        .where(TelemetryRecord.run_id == run_id)
        .order_by(TelemetryRecord.t_s.desc(), TelemetryRecord.id.desc())
        .limit(1)
    ).first()
    return None if row is None else {"t_s": row[0], **row[1]}

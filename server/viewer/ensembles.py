"""The ensembles behind the viewer's corridors: listed from the store, and each one's corridor
loaded (its stored summary, or while it runs the aggregate of the members so far) with its
mission planned for the track beside it."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from sqlalchemy import select

from missions.geodesy import LocalFrame

from .. import services
from ..batch_jobs import BatchJobs, ensemble_summary, get_ensemble
from ..db import Database
from ..db.models import EnsembleRecord
from ..problems import ApiProblem
from .corridor import CorridorGeometry, corridor_geometry
from .missions import custom_vehicles
from .scene import area_of, planned_points

LISTED = 50  # the picker offers this many ensembles, newest first


@dataclass(frozen=True)
class EnsembleEntry:
    """An ensemble as the picker and the refresh see it (a cheap row, no documents)."""

    id: int
    status: str
    done: int
    members: int

    @property
    def version(self) -> tuple[str, int]:
        """What changes when the corridor may have: members arriving, the job ending."""
        return self.status, self.done


@dataclass(frozen=True)
class EnsembleCorridor:
    """An ensemble's corridor as drawn: geometry, placement, the mission's planned track."""

    entry: EnsembleEntry
    name: str
    flown: int  # members in the corridor
    frame: LocalFrame  # the mission's origin
    geometry: CorridorGeometry
    track_ned: np.ndarray | None  # the planned track (None when the plan no longer passes)
    area: tuple[float, float, float, float]  # north min/max, east min/max (local), for a camera
    max_depth_m: float


def entries(db: Database, limit: int = LISTED) -> list[EnsembleEntry]:
    """Ensembles with at least one member finished, newest first."""
    with db.sessions() as session:
        rows = session.execute(
            select(EnsembleRecord.id, EnsembleRecord.status, EnsembleRecord.done,
                   EnsembleRecord.members)
            .where(EnsembleRecord.done > 0).order_by(EnsembleRecord.id.desc()).limit(limit)
        )  # fmt: skip
        return [EnsembleEntry(*row) for row in rows]


def entry(db: Database, ensemble_id: int) -> EnsembleEntry | None:
    with db.sessions() as session:
        row = session.execute(
            select(EnsembleRecord.id, EnsembleRecord.status, EnsembleRecord.done,
                   EnsembleRecord.members).where(EnsembleRecord.id == ensemble_id)
        ).first()  # fmt: skip
        return None if row is None else EnsembleEntry(*row)


def load(
    db: Database,
    catalogue: services.VehicleCatalogue,
    ensemble_id: int,
    jobs: BatchJobs | None = None,
) -> EnsembleCorridor:
    """The corridor of the members finished so far (404 as an ``ApiProblem``); while the
    ensemble runs in ``jobs``, from the aggregate they keep in memory."""
    with db.sessions() as session:
        record = get_ensemble(session, ensemble_id)
        summary = ensemble_summary(session, record, jobs=jobs)
        doc = record.mission
        origin = doc["origin"]
        frame = LocalFrame(float(origin["lat_deg"]), float(origin["lon_deg"]))
        try:
            resolved, plan = services.checked(doc, custom_vehicles(session), catalogue)
        except ApiProblem:  # e.g. a custom vehicle deleted since: the corridor still shows
            resolved = plan = None
        found = EnsembleEntry(record.id, record.status, record.done, record.members)
    geometry = corridor_geometry(summary)
    if resolved is not None:
        track = planned_points(plan, resolved.mission.behaviours)
        area, depth = area_of(resolved, plan), resolved.max_depth_m
    else:
        track, depth = None, 0.0
        pts = np.concatenate([m.vertices for m in geometry.meshes] or [np.zeros((1, 3))])
        east, north = pts[:, 0], pts[:, 1]
        area = (float(north.min()), float(north.max()), float(east.min()), float(east.max()))
    return EnsembleCorridor(found, str(doc.get("name", "")), int(summary.get("flown", 0)),
                            frame, geometry, track, area, depth)  # fmt: skip


def names(db: Database, ids: list[int]) -> dict[int, str]:
    """The mission name of each ensemble (for the picker's labels; read once per ensemble)."""
    with db.sessions() as session:
        rows = session.execute(
            select(EnsembleRecord.id, EnsembleRecord.mission).where(EnsembleRecord.id.in_(ids))
        )
        return {i: str(doc.get("name", "")) for i, doc in rows}

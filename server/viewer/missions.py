"""The missions behind the viewer's runs: loaded from the store, planned, and edited by a
waypoint drag (a new revision, the same path as ``PUT /api/v1/missions/{id}``)."""

from __future__ import annotations

import copy
from dataclasses import dataclass, replace
from typing import Any

from sqlalchemy.orm import Session

from missions.planner import Plan
from missions.validation import ResolvedMission

from .. import services, store
from ..db import Database
from ..problems import ApiProblem


@dataclass(frozen=True)
class RunMission:
    run_id: int
    mission_id: int
    revision: int  # of the stored mission the scene shows
    resolved: ResolvedMission
    plan: Plan


def custom_vehicles(session: Session) -> services.CustomLookup:
    def lookup(name: str) -> dict[str, Any] | None:
        record = store.find_vehicle(session, name)
        return None if record is None else record.document

    return lookup


def load(db: Database, catalogue: services.VehicleCatalogue, run_id: int) -> RunMission:
    """The mission a run flies (its own copy), resolved and planned."""
    with db.sessions() as session:
        record = store.get_run(session, run_id)
        resolved, plan = services.checked(record.mission, custom_vehicles(session), catalogue)
        return RunMission(run_id, record.mission_id, record.mission_revision, resolved, plan)


def move_waypoint(
    db: Database,
    catalogue: services.VehicleCatalogue,
    current: RunMission,
    behaviour: int,
    index: int,
    north_m: float,
    east_m: float,
) -> tuple[RunMission, str | None]:
    """Store the mission with one waypoint moved (a new revision) and plan it again.

    The edit applies to the stored mission at the revision the scene shows: a mission edited
    elsewhere meanwhile answers 409 (an ``ApiProblem``), as the API does. A point given in
    lat/lon stays in lat/lon. Returns the new state and, when the moved mission no longer
    passes the predictions, why.
    """
    with db.sessions() as session:
        record = store.get_mission(session, current.mission_id)
        doc = copy.deepcopy(record.document)
        point = doc["behaviours"][behaviour]["waypoints"][index]
        if point.get("lat_deg") is not None and point.get("lon_deg") is not None:
            point["lat_deg"], point["lon_deg"] = current.resolved.frame.to_geodetic(north_m, east_m)
        else:
            point["north_m"], point["east_m"] = north_m, east_m
        lookup = custom_vehicles(session)
        document = services.mission_document(services.parse(doc, lookup))
        updated = store.update_mission(session, current.mission_id, current.revision, document)
        revision = updated.revision
        try:
            resolved, plan = services.checked(document, lookup, catalogue)
        except ApiProblem as e:  # stored like any PUT; the old prediction stays on show
            return replace(current, revision=revision), e.detail
    return RunMission(current.run_id, current.mission_id, revision, resolved, plan), None

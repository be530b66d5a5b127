"""What the gateway asks of the rest of the server, on its worker threads: missions from the
store (validated as the API validates them), new revisions, and runs through the RunManager."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from missions.formats.items import Place
from missions.schema import Mission
from missions.validation import MissionError, ResolvedMission

from .. import services, store
from ..db import Database
from ..db.models import MissionRecord
from ..problems import ApiProblem, mission_problem
from ..routes import _custom
from ..run_manager import RunControl, RunManager, Speed
from ..services import VehicleCatalogue

# mission fields the MAVLink items do not carry: an upload keeps the stored ones
NOT_CARRIED = ("environment", "seed")


@dataclass(frozen=True)
class StoredMission:
    """A stored mission revision as a vehicle holds it."""

    id: int
    revision: int
    document: dict[str, Any]
    mission: Mission
    start_ne: tuple[float, float]
    resolved: ResolvedMission  # what a run of it flies

    @classmethod
    def of(cls, record: MissionRecord, resolved: ResolvedMission) -> StoredMission:
        return cls(record.id, record.revision, dict(record.document), resolved.mission,
                   resolved.start_ne, resolved)  # fmt: skip


Change = Callable[[dict[str, Any]], dict[str, Any]]


def keep_not_carried(mission: Mission) -> Change:
    """The change an upload makes: the rebuilt mission, with what items cannot carry kept."""

    def change(current: dict[str, Any]) -> dict[str, Any]:
        document = services.mission_document(mission)
        for key in NOT_CARRIED:
            if key in current:
                document[key] = current[key]
        faults = current.get("safety", {}).get("faults")
        if faults:
            document.setdefault("safety", {})["faults"] = faults
        return document

    return change


def reason_of(e: Exception) -> tuple[str, str]:
    """(path, reason) of the first problem an error names."""
    if isinstance(e, MissionError):
        e = mission_problem(e)
    if isinstance(e, ApiProblem):
        if e.issues:
            first = e.issues[0]
            return str(first.get("path", "")), str(first.get("reason", e.detail))
        return "", e.detail
    return "", f"{type(e).__name__}: {e}"


class Backend:
    def __init__(self, db: Database, runs: RunManager, catalogue: VehicleCatalogue) -> None:
        self.db = db
        self.runs = runs
        self.catalogue = catalogue

    def load(self, mission_id: int) -> StoredMission:
        """The stored mission as it is now, validated (raises ApiProblem otherwise)."""
        with self.db.sessions() as session:
            record = store.get_mission(session, mission_id)
            resolved, _ = services.checked(record.document, _custom(session), self.catalogue)
            return StoredMission.of(record, resolved)

    def revise(self, mission_id: int, change: Change) -> StoredMission:
        """Apply a change to the stored mission as it is now, validate it and store it as the
        next revision (a MAVLink change goes over whatever the API stored meanwhile)."""
        with self.db.sessions() as session:
            record = store.get_mission(session, mission_id)
            document = change(dict(record.document))
            resolved, _ = services.checked(document, _custom(session), self.catalogue)
            stored = services.mission_document(resolved.mission)
            record = store.update_mission(session, mission_id, record.revision, stored)
            return StoredMission.of(record, resolved)

    def start(
        self, mission_id: int, speed: Speed, start_at: tuple[int, Place] | None = None
    ) -> tuple[int, RunControl, StoredMission]:
        """A run of the mission as stored now: its id, control and the revision it flies.
        ``start_at`` (item, place): the run flies from there, having jumped before its first
        control update."""
        with self.db.sessions() as session:
            record = store.get_mission(session, mission_id)
            resolved, plan = services.checked(record.document, _custom(session), self.catalogue)
            run_id = self.runs.start(record, resolved, plan.duration_s, speed)
            stored = StoredMission.of(record, resolved)
        control = self.runs.control(run_id)
        assert control is not None
        if start_at is not None:
            item, place = start_at
            self.jump(run_id, place, item)
        return run_id, control, stored

    def jump(self, run_id: int, place: Place, item: int) -> bool:
        return self.runs.jump(self._record(run_id), place.behaviour, place.waypoint, item)

    def replace_mission(
        self, run_id: int, stored: StoredMission, place: Place, item: int
    ) -> bool:  # fmt: skip
        """The live run flies the stored revision from now on, from ``place``."""
        return self.runs.replace_mission(self._record(run_id), stored.resolved, stored.revision,
                                         place.behaviour, place.waypoint, item)  # fmt: skip

    def _record(self, run_id: int) -> Any:
        with self.db.sessions() as session:
            return store.get_run(session, run_id)

    def pause(self, run_id: int) -> None:
        self.runs.pause(self._record(run_id))

    def resume(self, run_id: int) -> None:
        self.runs.resume(self._record(run_id))

    def stop(self, run_id: int, reason: str) -> None:
        self.runs.stop(self._record(run_id), "stopped", reason)

    def surface(self, run_id: int) -> None:
        self.runs.request_surface(self._record(run_id))

    def set_speed(self, run_id: int, speed: Speed) -> None:
        self.runs.set_speed(self._record(run_id), speed)

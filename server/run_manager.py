"""Mission runs in background threads: start, pause, resume, change speed, stop.

Each run flies in its own thread with a ``MissionRunner`` whose controller call first looks at
the run's ``RunControl``: a pause holds the thread there, a new speed re-paces the wall clock,
a stop ends the flight with ``StopRun``. So every request takes effect between two control
updates, never in the middle of an integration step. The worker is the only writer of its
run's row, at least every ``FLUSH_S`` of wall time, so a crash loses at most that much; the
run's telemetry samples go with each of those writes.
"""

from __future__ import annotations

import json
import logging
import queue
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from missions.runner import MissionRunner
from missions.validation import ResolvedMission
from sim_core import StopRun

from . import store
from .db import Database
from .db.models import MissionRecord, RunRecord, utcnow
from .problems import CONFLICT, RUN_TOO_LONG, TOO_MANY_RUNS, ApiProblem
from .services import finite
from .telemetry import TelemetryRecorder, trajectory_path

log = logging.getLogger("glidestation.server")

ACTIVE = ("queued", "running", "paused")
FLUSH_S = 1.0  # wall seconds between writes of a live run
ACK_S = 3.0  # how long a pause or stop request waits for the worker to take it up

Speed = float | None  # a factor of real time; None: as fast as possible


def _plain(obj: Any) -> Any:
    """A value as the JSON columns and responses take it (numpy scalars, no NaN)."""
    text = json.dumps(obj, default=lambda o: o.item() if isinstance(o, np.generic) else str(o))
    return finite(json.loads(text))


class FrameSlot:
    """The newest telemetry sample of a run: overwritten by its worker, read by any number of
    stream connections at their own rate, so a slow reader never holds the run up."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._row: dict[str, Any] | None = None
        self._seq = 0
        self._events = 0

    def put(self, row: dict[str, Any], events: int) -> None:
        with self._lock:
            self._row, self._events = row, events
            self._seq += 1

    def get(self) -> tuple[int, dict[str, Any] | None, int]:
        """(sequence number, newest sample, number of events by then)."""
        with self._lock:
            return self._seq, self._row, self._events


class RunControl:
    """What the API asks of one live run, and what the run has got to; shared by the request
    threads and the run's worker, guarded by ``lock``."""

    def __init__(self, run_id: int, speed: Speed, planned_s: float) -> None:
        self.run_id = run_id
        self.speed = speed
        self.planned_s = planned_s
        self.lock = threading.Lock()
        self.go = threading.Event()  # cleared while paused
        self.go.set()
        self.held = threading.Event()  # set while the worker waits in a pause
        self.stop_status: str | None = None
        self.stop_reason = ""
        self.status = "queued"
        self.t = 0.0
        self.events: list[Any] = []
        self.finished = False
        self.end_progress: float | None = None  # set once it has finished
        self.frame = FrameSlot()
        self.thread: threading.Thread | None = None
        self.telemetry: TelemetryRecorder | None = None  # the worker's only
        # changes to the flying mission, applied by the worker between control updates
        self.edits: queue.SimpleQueue[Callable[[MissionRunner], None]] = queue.SimpleQueue()

    @property
    def progress(self) -> float:
        if self.end_progress is not None:
            return self.end_progress
        if self.planned_s <= 0:
            return 0.0
        return min(self.t / self.planned_s, 0.99)  # 1 only once it has completed

    def live(self) -> dict[str, Any]:
        """The fields of a run's status that change while it flies."""
        events = list(self.events)  # appended to by the worker: copy before reading
        return {
            "status": self.status,
            "speed": self.speed,
            "sim_time_s": self.t,
            "progress": self.progress,
            "events": _plain([e.as_dict() for e in events]),
        }


class _ControlledRunner(MissionRunner):
    """A mission runner that obeys its ``RunControl`` between control updates.

    It paces against wall time itself (the runner's own pacing is off) so that the wait for
    wall time to catch up can be cut short by a pause, a stop or a new speed.
    """

    def __init__(self, resolved: ResolvedMission, control: RunControl, manager: RunManager) -> None:
        super().__init__(resolved, speed_factor=None)
        # a mission without a timeout still ends at the server's cap on simulated time
        self._horizon = min(self._horizon, manager.max_sim_s)
        self.control = control
        self.manager = manager
        self._flushed = time.monotonic()
        self._speed = control.speed
        self._anchor: tuple[float, float] | None = None  # (wall, sim) time pacing counts from
        if manager.data_dir is not None:
            control.telemetry = TelemetryRecorder(
                self.vehicle, trajectory_path(manager.data_dir, control.run_id),
                manager.telemetry_every_s,
            )  # fmt: skip

    def _virtual(self, now: float, t: float) -> float:
        """The sim time wall time has reached at the current speed (at most ``t``)."""
        if self._anchor is None or self._speed is None:
            return t
        wall, sim = self._anchor
        return min(t, sim + (now - wall) * self._speed)

    def _pace(self, t: float) -> None:
        """Wait until wall time catches up with ``t``, or a request needs an answer."""
        c = self.control
        while c.stop_status is None and c.go.is_set():
            now = time.monotonic()
            if self._anchor is None:
                self._anchor = (now, t)
            if c.speed != self._speed:  # go on from where the old speed had got to
                self._anchor = (now, self._virtual(now, t))
                self._speed = c.speed
            if self._speed is None:
                return
            c.t = max(c.t, self._virtual(now, t))  # what a watcher in real time would see
            wall, sim = self._anchor
            lag = wall + (t - sim) / self._speed - now
            if lag <= 0:
                return
            self._flush_due()  # a slow run is written while it waits, too
            time.sleep(min(lag, 0.05))

    def _flush_due(self) -> None:
        if time.monotonic() - self._flushed >= FLUSH_S:
            self._flushed = time.monotonic()
            self.manager.flush(self.control)

    def __call__(self, t: float, x: np.ndarray) -> np.ndarray:
        c = self.control
        while True:
            self._pace(t)
            if c.stop_status is not None:
                self.status, self.reason = c.stop_status, c.stop_reason
                raise StopRun
            if c.go.is_set():
                break
            self.manager.flush(c)
            c.held.set()
            while not c.go.wait(0.2):
                pass
            c.held.clear()
            # go on from the time shown at the pause, with no rush to make up for it
            self._anchor = (time.monotonic(), min(c.t, t))
        c.t = float(t)
        self._flush_due()
        while not c.edits.empty():
            c.edits.get()(self)
        cmd = super().__call__(t, x)
        if c.telemetry is not None and self.ctx.nav is not None:
            mode = self.setpoints[-1][1].mode if self.setpoints else None
            row = c.telemetry.sample(t, x, self.ctx.nav, mode, self.ctx.recharged_j)
            c.frame.put(row, len(c.events))
        return cmd


def _request_surface(runner: MissionRunner) -> None:
    runner.ctx.surface_requested = True


class RunManager:
    """The live runs of one server and their worker threads."""

    def __init__(
        self,
        db: Database,
        max_concurrent: int,
        max_sim_s: float,
        data_dir: Path | None = None,
        telemetry_every_s: float = 10.0,
    ) -> None:
        """``data_dir``: where the runs' full-rate telemetry files go (None: no telemetry)."""
        self.db = db
        self.max_concurrent = max_concurrent
        self.max_sim_s = max_sim_s
        self.data_dir = data_dir
        self.telemetry_every_s = telemetry_every_s
        self._lock = threading.Lock()
        self._live: dict[int, RunControl] = {}

    # start and recovery ----------------------------------------------------------------------
    def recover(self) -> int:
        """Mark runs a previous process left unfinished as interrupted; how many there were."""
        with self.db.sessions() as session:
            return store.interrupt_runs(
                session, ACTIVE, "the server stopped while the run was unfinished"
            )

    def start(
        self, mission: MissionRecord, resolved: ResolvedMission, planned_s: float, speed: Speed
    ) -> int:
        """Store a queued run of a validated mission and start its worker; its id."""
        timeout = resolved.mission.safety.timeout_s
        if planned_s > self.max_sim_s or (timeout is not None and timeout > self.max_sim_s):
            field, value = ("safety.timeout_s", timeout) if timeout else ("(mission)", planned_s)
            raise ApiProblem(
                422, f"the mission would simulate {max(planned_s, timeout or 0) / 86400:.1f} "
                f"days; one run may simulate at most {self.max_sim_s / 86400:.1f} "
                "(GLIDESTATION_MAX_RUN_SIM_S)", type_=RUN_TOO_LONG, title="Run too long",
                issues=[{"path": field, "value": value, "reason": "beyond the run length cap"}],
            )  # fmt: skip
        with self._lock:
            if len(self._live) >= self.max_concurrent:
                raise ApiProblem(
                    429, f"{self.max_concurrent} runs are already queued, running or paused; "
                    "stop one or wait for one to finish", type_=TOO_MANY_RUNS,
                    title="Too many runs", headers={"Retry-After": "10"},
                )  # fmt: skip
            with self.db.sessions() as session:
                run_id = store.create_run(session, mission, speed)
            control = RunControl(run_id, speed, planned_s)
            self._live[run_id] = control
        control.thread = threading.Thread(
            target=self._work, args=(control, resolved), name=f"run-{run_id}", daemon=True
        )
        control.thread.start()
        return run_id

    # the worker ------------------------------------------------------------------------------
    def flush(self, c: RunControl, **final: Any) -> None:
        """Write a run's state as it stands; ``final`` values end it."""
        with c.lock:
            if c.finished:
                return
            values: dict[str, Any] = {**c.live(), **final}
            if "summary" in final:
                c.finished = True
                c.status = values["status"]
                c.end_progress = values["progress"]
            values["speed"] = c.speed
            samples = c.telemetry.take(final="summary" in final) if c.telemetry else []
            # written under the lock: a reader never sees a finished run the row calls live
            with self.db.sessions() as session:
                store.add_telemetry(session, c.run_id, samples)  # one commit with the status
                store.update_run(session, c.run_id, values)

    def _work(self, c: RunControl, resolved: ResolvedMission) -> None:
        try:
            with c.lock:
                c.status = "paused" if not c.go.is_set() else "running"
            with self.db.sessions() as session:
                store.update_run(session, c.run_id, {"status": c.status, "started_at": utcnow()})
            runner = _ControlledRunner(resolved, c, self)
            c.events = runner.events.events
            try:
                result = runner.run()
            except StopRun:  # a stop on the first control call of a chunk leaves simulate
                status, reason, summary = runner.status or "stopped", runner.reason, {}
            else:
                status, reason = result.status, result.reason
                summary = {k: v for k, v in result.summary.items() if k != "events"}
            self.flush(
                c, status=status, reason=reason, summary=_plain(summary), finished_at=utcnow(),
                progress=1.0 if status == "completed" else c.progress,
            )  # fmt: skip
        except Exception as e:  # the run fails; the server and the other runs carry on
            log.exception("run %d failed", c.run_id)
            self.flush(
                c, status="failed", reason=f"{type(e).__name__}: {e}", summary=None,
                finished_at=utcnow(),
            )  # fmt: skip
        finally:
            with self._lock:
                self._live.pop(c.run_id, None)

    # requests --------------------------------------------------------------------------------
    def live(self, run_id: int) -> dict[str, Any] | None:
        """The changing fields of a live run (None once it has finished)."""
        c = self._live.get(run_id)
        if c is None:
            return None
        with c.lock:
            return None if c.finished else c.live()

    def control(self, run_id: int) -> RunControl | None:
        """A live run's control, for a stream to follow (None when it is not live)."""
        return self._live.get(run_id)

    def controls(self) -> list[RunControl]:
        """Every live run's control, oldest first (the 3D viewer poses them all)."""
        with self._lock:
            return sorted(self._live.values(), key=lambda c: c.run_id)

    def _control(self, record: RunRecord, action: str) -> RunControl:
        c = self._live.get(record.id)
        if c is None or c.finished:
            status = record.status if c is None else c.status
            raise ApiProblem(
                409, f"run {record.id} is {status}: it cannot {action}", type_=CONFLICT,
                status_now=status,
            )  # fmt: skip
        return c

    def request_surface(self, record: RunRecord) -> None:
        """Surface at the next chance the mission gives (the top of a climb, or at once on a
        propelled leg), hold for the surfacing triggers' GPS fix and comms, then go on."""
        c = self._control(record, "surface")
        c.edits.put(_request_surface)

    def jump(
        self, record: RunRecord, behaviour: int, waypoint: int = 0, item: int | None = None
    ) -> bool:
        """Continue the run from a behaviour (a goto from one of its waypoints) at its next
        control update (``MissionRunner.jump``)."""
        return self._change(record, "jump", lambda r: r.jump(behaviour, waypoint, item))

    def replace_mission(
        self, record: RunRecord, resolved: ResolvedMission, revision: int, behaviour: int = 0,
        waypoint: int = 0, item: int | None = None,
    ) -> bool:  # fmt: skip
        """Fly another revision of the run's mission from its next control update on, from a
        behaviour (``MissionRunner.replace``)."""
        return self._change(
            record, "take the new mission",
            lambda r: r.replace(resolved, behaviour, waypoint, item, revision),
        )  # fmt: skip

    def _change(
        self, record: RunRecord, action: str, change: Callable[[MissionRunner], None]
    ) -> bool:
        """Have the worker apply ``change`` at its next control update. True once it has;
        False when it has not yet (a paused run applies it as it resumes). What the runner
        refuses (a ValueError, the run unchanged) is a 409 naming why."""
        c = self._control(record, action)
        refused: queue.SimpleQueue[str | None] = queue.SimpleQueue()

        def apply(runner: MissionRunner) -> None:
            try:
                change(runner)
            except ValueError as e:  # refused in the worker: the run flies on as it was
                refused.put(str(e))
            else:
                refused.put(None)

        c.edits.put(apply)
        if not c.go.is_set():
            return False
        try:
            reason = refused.get(timeout=ACK_S)
        except queue.Empty:
            return False
        if reason is not None:
            raise ApiProblem(409, f"run {record.id} cannot {action}: {reason}", type_=CONFLICT)
        return True

    def pause(self, record: RunRecord) -> None:
        c = self._control(record, "be paused")
        with c.lock:
            if c.stop_status is None:
                c.go.clear()
                c.status = "paused"
        c.held.wait(ACK_S)  # answer once sim time has stopped (or the run ended)

    def resume(self, record: RunRecord) -> None:
        c = self._control(record, "be resumed")
        with c.lock:
            if c.stop_status is None:
                c.status = "running"
            c.go.set()

    def set_speed(self, record: RunRecord, speed: Speed) -> None:
        c = self._control(record, "change speed")
        with c.lock:
            c.speed = speed

    def stop(self, record: RunRecord, status: str = "stopped", reason: str = "") -> None:
        c = self._control(record, "be stopped")
        self._end(c, status, reason or "stopped by request")
        if c.thread is not None:
            c.thread.join(ACK_S)

    def _end(self, c: RunControl, status: str, reason: str) -> None:
        with c.lock:
            if c.stop_status is None:
                c.stop_status, c.stop_reason = status, reason
            c.go.set()  # a paused run must wake to stop

    def shutdown(self, timeout_s: float = 5.0) -> None:
        """End every live run as interrupted (a clean server stop) and wait for the workers."""
        with self._lock:
            controls = list(self._live.values())
        for c in controls:
            self._end(c, "interrupted", "the server shut down during the run")
        deadline = time.monotonic() + timeout_s
        for c in controls:
            if c.thread is not None:
                c.thread.join(max(0.0, deadline - time.monotonic()))


def speed_out(speed: float | None) -> int | str:
    """A stored speed as the API writes it."""
    return "max" if speed is None else int(speed)


def run_fields(record: RunRecord, live: dict[str, Any] | None) -> dict[str, Any]:
    """A run's status: the stored row with a live run's current values over it."""
    out: dict[str, Any] = {
        "id": record.id,
        "mission_id": record.mission_id,
        "mission_revision": record.mission_revision,
        "status": record.status,
        "reason": record.reason,
        "speed": record.speed,
        "sim_time_s": record.sim_time_s,
        "progress": record.progress,
        "summary": record.summary,
        "events": record.events,
        "created_at": record.created_at,
        "started_at": record.started_at,
        "finished_at": record.finished_at,
        "mission": record.mission,
    }
    out.update(live or {})
    out["speed"] = speed_out(out["speed"])
    return out

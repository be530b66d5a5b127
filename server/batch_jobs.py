"""Ensembles and sweeps of the service: persisted jobs whose tasks run on the Dask cluster.

A job is a row (``ensembles`` or ``sweeps``) and a thread that submits its tasks and records
each result as it finishes: a member row per ensemble member, the point list of a sweep (in
the order the points finished, so a reader can take up where it left off). The
row's ``done``/``failed`` counters are the progress; a task that raised is recorded as failed
with its error and the job goes on. ``cancel`` drops the tasks not yet finished and keeps what
has; an ensemble that ends (completed or cancelled) stores the aggregate of its members. Jobs a
previous server left running are marked interrupted on start.
"""

from __future__ import annotations

import logging
import threading
import time
from dataclasses import dataclass, field
from typing import Any

from sqlalchemy import func, select, update
from sqlalchemy.orm import Session

from missions.ensemble import CORRIDORS, ERROR, aggregate

from .batch_tasks import Work
from .dask_cluster import ClusterHandle, TaskBatch
from .db import Database
from .db.models import EnsembleMemberRecord, EnsembleRecord, SweepRecord, utcnow
from .problems import CONFLICT, NOT_FOUND, ApiProblem

log = logging.getLogger("glidestation.batch")

FINISHED = ("completed", "cancelled", "failed", "interrupted")
SWEEP_FLUSH_S = 1.0  # a sweep's result list is written at most this often while it runs

Model = type[EnsembleRecord] | type[SweepRecord]


def _less_corridors(summary: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in summary.items() if k not in CORRIDORS}


class RunningResults:
    """A running job's results in memory as they finish, and for an ensemble the aggregate of
    them per count: polls between two arrivals aggregate nothing again and none reads the
    members back from the database."""

    def __init__(self) -> None:
        self.results: list[dict[str, Any]] = []  # only ever appended to, by the job's thread
        self._kept: dict[bool, tuple[int, dict[str, Any]]] = {}  # by corridors: (count, summary)

    def add(self, result: dict[str, Any]) -> None:
        self.results.append(result)

    def summary(self, corridors: bool = True) -> dict[str, Any]:
        n = len(self.results)
        for flag in (corridors, True):  # the aggregate with corridors serves without too
            kept = self._kept.get(flag)
            if kept is not None and kept[0] == n:
                return kept[1] if flag == corridors else _less_corridors(kept[1])
        summary = aggregate(self.results[:n], corridors=corridors)
        self._kept[corridors] = (n, summary)
        return summary


@dataclass
class Job:
    kind: str  # "ensemble" or "sweep"
    id: int
    stop_requested: threading.Event = field(default_factory=threading.Event)
    end: tuple[str, str] = ("cancelled", "")  # status and reason once stopped
    batch: TaskBatch | None = None
    thread: threading.Thread | None = None
    running: RunningResults = field(default_factory=RunningResults)


class BatchJobs:
    def __init__(self, db: Database, cluster: ClusterHandle) -> None:
        self.db = db
        self.cluster = cluster
        self._jobs: dict[tuple[str, int], Job] = {}
        self._lock = threading.Lock()

    # lifecycle ---------------------------------------------------------------------------------
    def recover(self) -> int:
        """Mark the jobs a previous process left unfinished as interrupted."""
        n = 0
        with self.db.sessions.begin() as s:
            for model in (EnsembleRecord, SweepRecord):
                result = s.execute(
                    update(model)
                    .where(model.status.in_(("queued", "running")))
                    .values(
                        status="interrupted",
                        reason="the server stopped during the job",
                        finished_at=utcnow(),
                    )
                )
                n += result.rowcount  # type: ignore[attr-defined]
        return n

    def shutdown(self, timeout_s: float = 10.0) -> None:
        with self._lock:
            jobs = list(self._jobs.values())
        for job in jobs:
            self._request_stop(job, "interrupted", "the server shut down during the job")
        for job in jobs:
            if job.thread is not None:
                job.thread.join(timeout_s)
        self.cluster.close()

    # starting ----------------------------------------------------------------------------------
    def start(self, kind: str, job_id: int, work: Work) -> None:
        """Run ``work`` for the ``ensemble`` or ``sweep`` row ``job_id`` in its own thread."""
        job = Job(kind, job_id)
        job.thread = threading.Thread(
            target=self._work, args=(job, work), name=f"{kind}-{job_id}", daemon=True
        )
        with self._lock:
            self._jobs[(kind, job_id)] = job
        job.thread.start()

    def live(self, kind: str, job_id: int) -> bool:
        with self._lock:
            return (kind, job_id) in self._jobs

    def running_summary(self, ensemble_id: int, corridors: bool) -> dict[str, Any] | None:
        """The aggregate of the members so far of an ensemble running here, else None."""
        with self._lock:
            job = self._jobs.get(("ensemble", ensemble_id))
        return None if job is None else job.running.summary(corridors)

    def cancel(self, kind: str, job_id: int, status: str) -> None:
        """Stop a queued or running job (409 once it has finished)."""
        with self._lock:
            job = self._jobs.get((kind, job_id))
        if job is None or status in FINISHED:
            raise ApiProblem(409, f"{kind} {job_id} has finished ({status})", type_=CONFLICT)
        self._request_stop(job, "cancelled", "cancelled on request")

    @staticmethod
    def _request_stop(job: Job, status: str, reason: str) -> None:
        job.end = (status, reason)
        job.stop_requested.set()
        if job.batch is not None:
            job.batch.cancel()

    # the job's thread --------------------------------------------------------------------------
    def _set(self, model: Model, job_id: int, **values: Any) -> None:
        with self.db.sessions.begin() as s:
            s.execute(update(model).where(model.id == job_id).values(**values))

    def _work(self, job: Job, work: Work) -> None:
        model: Model = EnsembleRecord if job.kind == "ensemble" else SweepRecord
        results = job.running.results
        status, reason = "completed", ""
        try:
            self._set(model, job.id, status="running", started_at=utcnow())
            client = self.cluster.client()
            if not job.stop_requested.is_set():
                job.batch = TaskBatch(client, work, f"{job.kind}-{job.id}")
                if job.stop_requested.is_set():  # stopped while submitting
                    job.batch.cancel()
                flushed = time.monotonic()
                for _, record in job.batch.results():
                    if job.kind == "ensemble":  # stored before it counts in the summary
                        self._record_member(job.id, record)
                    job.running.add(record)
                    if job.kind == "sweep" and time.monotonic() - flushed > SWEEP_FLUSH_S:
                        self._flush_sweep(job.id, results)
                        flushed = time.monotonic()
            if job.stop_requested.is_set():
                status, reason = job.end
        except Exception as e:  # the cluster went away, or the database did
            if job.stop_requested.is_set():  # the cancelled tasks' own error: a stop, not a fault
                status, reason = job.end
            else:
                log.exception("%s %d failed", job.kind, job.id)
                status, reason = "failed", f"{type(e).__name__}: {e}"
        finally:
            try:
                if job.kind == "ensemble":
                    summary = job.running.summary() if results else None
                    self._set(model, job.id, status=status, reason=reason, summary=summary,
                              finished_at=utcnow())  # fmt: skip
                else:
                    self._flush_sweep(job.id, results)
                    self._set(model, job.id, status=status, reason=reason, finished_at=utcnow())
            finally:
                with self._lock:
                    self._jobs.pop((job.kind, job.id), None)

    def _record_member(self, ensemble_id: int, member: dict[str, Any]) -> None:
        failed = member["status"] == ERROR
        with self.db.sessions.begin() as s:
            s.add(EnsembleMemberRecord(ensemble_id=ensemble_id, index=member["index"],
                                       seed=member["seed"], status=member["status"],
                                       result=member))  # fmt: skip
            s.execute(
                update(EnsembleRecord).where(EnsembleRecord.id == ensemble_id)
                .values(done=EnsembleRecord.done + 1,
                        failed=EnsembleRecord.failed + (1 if failed else 0))
            )  # fmt: skip

    def _flush_sweep(self, sweep_id: int, results: list[dict[str, Any]]) -> None:
        failed = sum(1 for r in results if r["error"] is not None)
        self._set(SweepRecord, sweep_id, results=list(results), done=len(results), failed=failed)


# reading -----------------------------------------------------------------------------------------
def get_ensemble(session: Session, ensemble_id: int) -> EnsembleRecord:
    record = session.get(EnsembleRecord, ensemble_id)
    if record is None:
        raise ApiProblem(404, f"no ensemble {ensemble_id}", type_=NOT_FOUND)
    session.refresh(record)  # the job's thread writes the row meanwhile
    return record


def get_sweep(session: Session, sweep_id: int) -> SweepRecord:
    record = session.get(SweepRecord, sweep_id)
    if record is None:
        raise ApiProblem(404, f"no sweep {sweep_id}", type_=NOT_FOUND)
    session.refresh(record)
    return record


def ensemble_members(
    session: Session, ensemble_id: int, limit: int | None = None, offset: int = 0
) -> tuple[list[dict[str, Any]], int]:
    total = session.scalar(
        select(func.count()).select_from(EnsembleMemberRecord)
        .where(EnsembleMemberRecord.ensemble_id == ensemble_id)
    )  # fmt: skip
    q = (
        select(EnsembleMemberRecord.result)
        .where(EnsembleMemberRecord.ensemble_id == ensemble_id)
        .order_by(EnsembleMemberRecord.index)
        .offset(offset)
    )
    if limit is not None:
        q = q.limit(limit)
    return list(session.scalars(q)), int(total or 0)


def members_since(
    session: Session, ensemble_id: int, since: int, limit: int
) -> tuple[list[dict[str, Any]], int, int]:
    """Up to ``limit`` members recorded after row ``since``, in the order they were recorded;
    the total, and the cursor (row id) to ask from next. A job's one thread records its members
    one committed row at a time, so row ids grow in the order members become visible."""
    mine = EnsembleMemberRecord.ensemble_id == ensemble_id
    total = session.scalar(select(func.count()).select_from(EnsembleMemberRecord).where(mine))
    rows = session.execute(
        select(EnsembleMemberRecord.id, EnsembleMemberRecord.result)
        .where(mine, EnsembleMemberRecord.id > since)
        .order_by(EnsembleMemberRecord.id)
        .limit(limit)
    ).all()
    cursor = rows[-1].id if rows else since
    return [r.result for r in rows], int(total or 0), cursor


def sweep_results(record: SweepRecord) -> list[dict[str, Any]]:
    """The points evaluated so far, by index."""
    return sorted(record.results, key=lambda r: r["index"])


def sweep_results_since(
    record: SweepRecord, since: int, limit: int
) -> tuple[list[dict[str, Any]], int]:
    """Up to ``limit`` points after the first ``since`` to finish, in the order they finished,
    and the cursor to ask from next: the stored list only grows at its end."""
    items = record.results[since : since + limit]
    return items, since + len(items)


def ensemble_summary(
    session: Session,
    record: EnsembleRecord,
    corridors: bool = True,
    jobs: BatchJobs | None = None,
) -> dict[str, Any]:
    """The stored aggregate, or while the ensemble runs the aggregate of the members so far
    (kept in memory by ``jobs`` when it runs there); without the track corridors if
    ``corridors`` is false."""
    if record.summary is not None:
        return dict(record.summary) if corridors else _less_corridors(record.summary)
    if jobs is not None and (running := jobs.running_summary(record.id, corridors)) is not None:
        return running
    members, _ = ensemble_members(session, record.id)
    return aggregate(members, corridors=corridors)


def list_page(
    session: Session, model: Model, limit: int, offset: int, *where: Any
) -> tuple[list[Any], int]:
    total = session.scalar(select(func.count()).select_from(model).where(*where))
    rows = session.scalars(
        select(model).where(*where).order_by(model.id).limit(limit).offset(offset)
    )
    return list(rows), int(total or 0)

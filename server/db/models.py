"""Tables: custom vehicles and missions, each a JSON document with a revision and timestamps;
runs of missions with their status, summary and events; their decimated telemetry.

The documents are stored as the client sent them (after validation), so what is read back is
what was written; the columns beside them are what listings and lookups need.
"""

from __future__ import annotations

from datetime import UTC, datetime
from typing import Any

from sqlalchemy import (
    JSON,
    BigInteger,
    DateTime,
    Float,
    ForeignKey,
    Index,
    Integer,
    String,
    Text,
    TypeDecorator,
)
from sqlalchemy.engine import Dialect
from sqlalchemy.orm import DeclarativeBase, Mapped, mapped_column

# PostgreSQL json, not jsonb: a document (and a telemetry row) keeps its key order as saved
Document = JSON()


class UTCDateTime(TypeDecorator[datetime]):
    """Timezone-aware UTC in and out, also on SQLite, which keeps no zone."""

    impl = DateTime(timezone=True)
    cache_ok = True

    def process_bind_param(self, value: datetime | None, dialect: Dialect) -> datetime | None:
        if value is None:
            return None
        if value.tzinfo is None:
            raise ValueError("naive datetime: timestamps are UTC and carry their zone")
        return value.astimezone(UTC)

    def process_result_value(self, value: datetime | None, dialect: Dialect) -> datetime | None:
        if value is None:
            return None
        return value.replace(tzinfo=UTC) if value.tzinfo is None else value.astimezone(UTC)


def utcnow() -> datetime:
    return datetime.now(UTC)


class Base(DeclarativeBase):
    pass


class _NamedDocument:
    """A document stored under a unique name, revisioned like missions."""

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    name: Mapped[str] = mapped_column(String(100), unique=True)
    document: Mapped[dict[str, Any]] = mapped_column(Document)
    revision: Mapped[int] = mapped_column(Integer, default=1)
    created_at: Mapped[datetime] = mapped_column(UTCDateTime(), default=utcnow)
    updated_at: Mapped[datetime] = mapped_column(UTCDateTime(), default=utcnow)


class VehicleRecord(_NamedDocument, Base):
    """A custom vehicle: a vehicle document in the schema of the preset files."""

    __tablename__ = "vehicles"


class EnvironmentRecord(_NamedDocument, Base):
    """A stored environment: a name, a description and a ``sim_core`` environment document."""

    __tablename__ = "environments"


class MissionRecord(Base):
    """A mission document; ``name`` and ``vehicle`` are copied out of it for listings."""

    __tablename__ = "missions"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    name: Mapped[str] = mapped_column(String(200))
    vehicle: Mapped[str] = mapped_column(String(100), index=True)
    document: Mapped[dict[str, Any]] = mapped_column(Document)
    revision: Mapped[int] = mapped_column(Integer, default=1)
    created_at: Mapped[datetime] = mapped_column(UTCDateTime(), default=utcnow)
    updated_at: Mapped[datetime] = mapped_column(UTCDateTime(), default=utcnow)


class RunRecord(Base):
    """One flight of a stored mission; the mission document is copied so later edits of the
    mission do not change what the run flew."""

    __tablename__ = "runs"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    mission_id: Mapped[int] = mapped_column(Integer, index=True)
    mission_revision: Mapped[int] = mapped_column(Integer)
    mission: Mapped[dict[str, Any]] = mapped_column(Document)
    status: Mapped[str] = mapped_column(String(20), index=True, default="queued")
    reason: Mapped[str] = mapped_column(Text, default="")
    speed: Mapped[float | None] = mapped_column(Float, nullable=True)  # None: as fast as possible
    sim_time_s: Mapped[float] = mapped_column(Float, default=0.0)
    progress: Mapped[float] = mapped_column(Float, default=0.0)
    summary: Mapped[dict[str, Any] | None] = mapped_column(Document, nullable=True)
    events: Mapped[list[Any]] = mapped_column(Document, default=list)
    created_at: Mapped[datetime] = mapped_column(UTCDateTime(), default=utcnow)
    started_at: Mapped[datetime | None] = mapped_column(UTCDateTime(), nullable=True)
    finished_at: Mapped[datetime | None] = mapped_column(UTCDateTime(), nullable=True)


class TelemetryRecord(Base):
    """One decimated telemetry sample of a run; ``data`` holds the sample's other columns."""

    __tablename__ = "telemetry"
    __table_args__ = (Index("ix_telemetry_run_t", "run_id", "t_s"),)

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    run_id: Mapped[int] = mapped_column(Integer, ForeignKey("runs.id", ondelete="CASCADE"))
    t_s: Mapped[float] = mapped_column(Float)
    data: Mapped[dict[str, Any]] = mapped_column(Document)


class EnsembleRecord(Base):
    """A Monte-Carlo ensemble of a mission: the documents it flew, its progress, its result.

    ``mission`` and ``vehicle`` are copies (the vehicle with ``extends`` resolved), so the
    ensemble can be flown again as it was; ``summary`` is the aggregate once members finish.
    """

    __tablename__ = "ensembles"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    mission_id: Mapped[int | None] = mapped_column(Integer, index=True, nullable=True)
    mission: Mapped[dict[str, Any]] = mapped_column(Document)
    vehicle: Mapped[dict[str, Any]] = mapped_column(Document)
    perturbations: Mapped[dict[str, Any]] = mapped_column(Document)
    members: Mapped[int] = mapped_column(Integer)
    seed: Mapped[int] = mapped_column(Integer)
    status: Mapped[str] = mapped_column(String(20), index=True, default="queued")
    done: Mapped[int] = mapped_column(Integer, default=0)
    failed: Mapped[int] = mapped_column(Integer, default=0)
    reason: Mapped[str] = mapped_column(Text, default="")
    summary: Mapped[dict[str, Any] | None] = mapped_column(Document, nullable=True)
    created_at: Mapped[datetime] = mapped_column(UTCDateTime(), default=utcnow)
    started_at: Mapped[datetime | None] = mapped_column(UTCDateTime(), nullable=True)
    finished_at: Mapped[datetime | None] = mapped_column(UTCDateTime(), nullable=True)


class EnsembleMemberRecord(Base):
    """One finished member of an ensemble (flown, or failed with its error)."""

    __tablename__ = "ensemble_members"
    __table_args__ = (Index("ix_ensemble_members_ensemble_index", "ensemble_id", "index",
                            unique=True),)  # fmt: skip

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    ensemble_id: Mapped[int] = mapped_column(
        Integer, ForeignKey("ensembles.id", ondelete="CASCADE")
    )
    index: Mapped[int] = mapped_column(Integer)
    seed: Mapped[int] = mapped_column(BigInteger)
    status: Mapped[str] = mapped_column(String(20))
    result: Mapped[dict[str, Any]] = mapped_column(Document)


class SweepRecord(Base):
    """A parameter sweep: its spec (with the documents it names), progress and results."""

    __tablename__ = "sweeps"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    name: Mapped[str] = mapped_column(String(200))
    spec: Mapped[dict[str, Any]] = mapped_column(Document)
    points: Mapped[int] = mapped_column(Integer)
    status: Mapped[str] = mapped_column(String(20), index=True, default="queued")
    done: Mapped[int] = mapped_column(Integer, default=0)
    failed: Mapped[int] = mapped_column(Integer, default=0)
    reason: Mapped[str] = mapped_column(Text, default="")
    results: Mapped[list[Any]] = mapped_column(Document, default=list)
    created_at: Mapped[datetime] = mapped_column(UTCDateTime(), default=utcnow)
    started_at: Mapped[datetime | None] = mapped_column(UTCDateTime(), nullable=True)
    finished_at: Mapped[datetime | None] = mapped_column(UTCDateTime(), nullable=True)

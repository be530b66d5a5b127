"""Ensembles, their members, and sweeps.

Revision ID: 0004
Revises: 0003
Create Date: 2026-12-13
"""

from __future__ import annotations

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = "0004"
down_revision: str | None = "0003"
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None

DOCUMENT = sa.JSON()  # PostgreSQL json, not jsonb: documents come back as they were saved


def _progress_columns() -> list[sa.Column]:
    return [
        sa.Column("status", sa.String(20), nullable=False),
        sa.Column("done", sa.Integer(), nullable=False),
        sa.Column("failed", sa.Integer(), nullable=False),
        sa.Column("reason", sa.Text(), nullable=False),
        sa.Column("created_at", sa.DateTime(timezone=True), nullable=False),
        sa.Column("started_at", sa.DateTime(timezone=True), nullable=True),
        sa.Column("finished_at", sa.DateTime(timezone=True), nullable=True),
    ]


def upgrade() -> None:
    op.create_table(
        "ensembles",
        sa.Column("id", sa.Integer(), primary_key=True),
        sa.Column("mission_id", sa.Integer(), nullable=True),
        sa.Column("mission", DOCUMENT, nullable=False),
        sa.Column("vehicle", DOCUMENT, nullable=False),
        sa.Column("perturbations", DOCUMENT, nullable=False),
        sa.Column("members", sa.Integer(), nullable=False),
        sa.Column("seed", sa.Integer(), nullable=False),
        sa.Column("summary", DOCUMENT, nullable=True),
        *_progress_columns(),
    )
    op.create_index("ix_ensembles_mission_id", "ensembles", ["mission_id"])
    op.create_index("ix_ensembles_status", "ensembles", ["status"])
    op.create_table(
        "ensemble_members",
        sa.Column("id", sa.Integer(), primary_key=True),
        sa.Column(
            "ensemble_id",
            sa.Integer(),
            sa.ForeignKey("ensembles.id", ondelete="CASCADE"),
            nullable=False,
        ),
        sa.Column("index", sa.Integer(), nullable=False),
        sa.Column("seed", sa.BigInteger(), nullable=False),
        sa.Column("status", sa.String(20), nullable=False),
        sa.Column("result", DOCUMENT, nullable=False),
    )
    op.create_index(
        "ix_ensemble_members_ensemble_index",
        "ensemble_members",
        ["ensemble_id", "index"],
        unique=True,
    )
    op.create_table(
        "sweeps",
        sa.Column("id", sa.Integer(), primary_key=True),
        sa.Column("name", sa.String(200), nullable=False),
        sa.Column("spec", DOCUMENT, nullable=False),
        sa.Column("points", sa.Integer(), nullable=False),
        sa.Column("results", DOCUMENT, nullable=False),
        *_progress_columns(),
    )
    op.create_index("ix_sweeps_status", "sweeps", ["status"])


def downgrade() -> None:
    op.drop_index("ix_sweeps_status", table_name="sweeps")
    op.drop_table("sweeps")
    op.drop_index("ix_ensemble_members_ensemble_index", table_name="ensemble_members")
    op.drop_table("ensemble_members")
    op.drop_index("ix_ensembles_status", table_name="ensembles")
    op.drop_index("ix_ensembles_mission_id", table_name="ensembles")
    op.drop_table("ensembles")

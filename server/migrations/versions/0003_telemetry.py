"""Decimated run telemetry.

Revision ID: 0003
Revises: 0002
Create Date: 2026-12-13
"""

from __future__ import annotations

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = "0003"
down_revision: str | None = "0002"
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None

DOCUMENT = sa.JSON()  # PostgreSQL json, not jsonb: documents come back as they were saved


def upgrade() -> None:
    op.create_table(
        "telemetry",
        sa.Column("id", sa.Integer(), primary_key=True),
        sa.Column(
            "run_id", sa.Integer(), sa.ForeignKey("runs.id", ondelete="CASCADE"), nullable=False
        ),
        sa.Column("t_s", sa.Float(), nullable=False),
        sa.Column("data", DOCUMENT, nullable=False),
    )
    # every query is one run's samples over a time range
    op.create_index("ix_telemetry_run_t", "telemetry", ["run_id", "t_s"])


def downgrade() -> None:
    op.drop_index("ix_telemetry_run_t", table_name="telemetry")
    op.drop_table("telemetry")

"""The work of an ensemble or a sweep for the cluster: one task per member or point.

Tasks carry documents, not files or database rows, so a worker on another machine needs only
the installed packages. What every task shares (the vehicle and mission documents, the sweep
plan) is sent to the cluster once; each task adds its own few arguments.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from missions.ensemble import failed_member, run_member
from missions.perturbation import Perturbations, member_seed
from missions.sweep import SweepPlan, evaluate_point, failed_point, sweep_points

Record = dict[str, Any]


@dataclass(frozen=True)
class Work:
    """Tasks ``fn(*shared, *args)`` by key; ``failed`` is the record of one that raised."""

    fn: Callable[..., Record]
    shared: tuple[Any, ...]
    tasks: list[tuple[int, tuple[Any, ...]]]
    failed: Callable[[int, tuple[Any, ...], BaseException], Record]
    _by_key: dict[int, tuple[Any, ...]] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_by_key", dict(self.tasks))

    def __len__(self) -> int:
        return len(self.tasks)

    def args(self, key: int) -> tuple[Any, ...]:
        return self._by_key[key]

    def run(self, key: int) -> Record:
        """One task in this process (what a worker does with it)."""
        return self.fn(*self.shared, *self._by_key[key])


def ensemble_work(
    vehicle_document: Mapping[str, Any],
    mission_document: Mapping[str, Any],
    perturbations: Perturbations,
    seed: int,
    members: int,
) -> Work:
    """Every member of an ensemble: ``missions.ensemble.run_member`` with its own seed."""
    shared = (dict(vehicle_document), dict(mission_document),
              perturbations.model_dump(mode="json"))  # fmt: skip
    tasks = [(i, (member_seed(seed, i), i)) for i in range(members)]
    return Work(run_member, shared, tasks, lambda i, args, e: failed_member(i, args[0], e))


def sweep_work(plan: SweepPlan) -> Work:
    """Every point of a sweep: ``missions.sweep.evaluate_point``."""
    tasks = [(i, (i, point)) for i, point in enumerate(sweep_points(plan.spec))]
    return Work(evaluate_point, (plan,), tasks, lambda i, args, e: failed_point(i, args[1], e))

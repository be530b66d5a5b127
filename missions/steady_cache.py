"""Steady solutions (glides, level flight, spirals) kept by vehicle, water and givens.

The planner and the validator ask the same questions over and over — the same vehicle at the
same pitch and buoyancy for every leg, and again on every edit of a route. A cache shared by
successive plans (the server keeps one) answers them without root-finding. Keys hold the
vehicle's content fingerprint, not its identity, so a vehicle loaded again hits the same
entries.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from sim_core import Environment, Vehicle
from sim_core.errors import GlideStationError, SimulationError

MAX_ENTRIES = 20_000  # a server's worth of vehicles and pitches; then it starts afresh


class Unsolved(Exception):  # noqa: N818 - a reason, reported where it was asked
    """No steady state for the givens; ``reason`` says why (failures are cached too)."""

    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


class SteadyCache:
    """Steady solutions by vehicle, water and givens."""

    def __init__(self) -> None:
        self._entries: dict[tuple, Any] = {}
        self._still: dict[str, Environment] = {}
        self.solves = 0
        self.hits = 0

    def clear(self) -> None:
        self._entries.clear()
        self._still.clear()
        self.solves = self.hits = 0

    def still_water(self, env: Environment) -> tuple[str, Environment]:
        """The environment's water without its current and seabed: steady states are flown
        through the water, and the solver would read a current as over-ground velocity."""
        key = env.density.model_dump_json() + f"|{env.gravity_mps2}"
        if key not in self._still:
            self._still[key] = Environment(density=env.density, gravity_mps2=env.gravity_mps2)
        return key, self._still[key]

    def get(self, vehicle: Vehicle, water: str, key: tuple, solve: Callable[[], Any]) -> Any:
        """The cached answer for these givens, else ``solve()``'s; ``Unsolved`` when there is
        none."""
        k = (vehicle.fingerprint, water, *key)
        found = self._entries.get(k)
        if found is not None:
            self.hits += 1
        else:
            self.solves += 1
            try:
                found = solve()
            except GlideStationError as e:
                found = Unsolved(e.message)
            except SimulationError as e:
                found = Unsolved(e.reason)
            if len(self._entries) >= MAX_ENTRIES:
                self._entries.clear()
            self._entries[k] = found
        if isinstance(found, Unsolved):
            raise Unsolved(found.reason)
        return found

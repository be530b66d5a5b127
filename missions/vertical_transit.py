"""Vertical transits on buoyancy (eFolaga-class hover depth changes): one law for the hover
controller and the planner.

The buoyancy engine carries the vehicle at the vertical speed its setting sustains — drag
grows with the square of the speed, so w = w_full·√(b / b_full) with ``w_full`` from the steady
vertical solver at the engine's full setting — and the wanted speed falls off over the last
metres, where the engine's swing from full back to neutral takes what is left of the depth.
"""

from __future__ import annotations

import math

import sim_core
from sim_core.errors import GlideStationError, SimulationError

STEP_S = 1.0  # the planner's step through a transit
SOLVE_DEPTH_M = 10.0  # fully wet, and shallow enough that the hull is hardly compressed


def full_speed(
    vehicle: sim_core.Vehicle, env: sim_core.Environment, rising: bool
) -> tuple[float, float]:
    """(net buoyancy at the surface, vertical speed) of the engine at its full setting one way;
    speed 0 where no such transit exists (the engine cannot push that way, no steady state)."""
    lo, hi = vehicle.net_buoyancy_range_kg(env.surface_density)
    b_full = hi if rising else lo
    if (b_full > 0) != rising or abs(b_full) < 1e-6:
        return b_full, 0.0
    rho = env.density_at(SOLVE_DEPTH_M)
    ends = vehicle.net_buoyancy_range_kg(rho, SOLVE_DEPTH_M)
    try:
        g = sim_core.steady_vertical(
            vehicle, net_buoyancy_kg=ends[1] if rising else ends[0], environment=env,
            depth_m=SOLVE_DEPTH_M,
        )  # fmt: skip
    except (GlideStationError, SimulationError):
        return b_full, 0.0
    return b_full, g.speed_mps


def wanted_speed(distance_m: float, w_full: float, swing_s: float, slow_down: bool) -> float:
    """Vertical speed (magnitude) wanted with ``distance_m`` still to go."""
    if not slow_down:
        return w_full
    return min(abs(distance_m) * 2.0 / max(swing_s, 1.0), w_full)


def buoyancy_for(w: float, b_full: float, w_full: float) -> float:
    """Net buoyancy (signed as ``b_full``) whose steady vertical speed is ``w``."""
    return b_full * (w / w_full) ** 2 if w_full > 0 else 0.0


def speed_of(b: float, b_full: float, w_full: float) -> float:
    """Steady vertical speed (magnitude, toward ``b_full``'s side) a net buoyancy sustains."""
    return w_full * math.sqrt(max(b / b_full, 0.0)) if b_full else 0.0


def transit_time_s(
    distance_m: float,
    b_full: float,
    w_full: float,
    swing_s: float,
    *,
    slow_down: bool = True,
    tolerance_m: float = 0.5,
    b_start: float = 0.0,
) -> float:
    """Seconds to cover ``distance_m`` vertically, the engine moving at its rate from
    ``b_start`` (net buoyancy, signed) toward what the law asks, the vehicle at the speed the
    engine's present setting sustains."""
    if w_full <= 0.0:
        return math.inf
    rate = abs(b_full) / max(swing_s, 1e-9)  # kg/s
    left, b, t = abs(distance_m), b_start, 0.0
    while left > tolerance_m and t < 1e6:
        want = wanted_speed(left, w_full, swing_s, slow_down)
        b += max(min(buoyancy_for(want, b_full, w_full) - b, rate * STEP_S), -rate * STEP_S)
        left -= min(speed_of(b, b_full, w_full), want) * STEP_S
        t += STEP_S
    return t

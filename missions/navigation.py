"""The vehicle's picture of itself that guidance and control work from.

Built from the simulated state each control cycle: attitude, depth, velocity through the water,
altitude over the seabed, and position (true for now; the sensor models replace it with
dead reckoning between GPS fixes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

import sim_core
from sim_core.core.state_readout import readout


@dataclass(frozen=True)
class Nav:
    t_s: float
    north_m: float
    east_m: float
    depth_m: float
    roll_rad: float
    pitch_rad: float
    yaw_rad: float
    velocity_water_body: tuple[float, float, float]  # through the water, body axes
    velocity_ground_ned: tuple[float, float, float]
    rates_body: tuple[float, float, float]
    altitude_m: float  # over the seabed; inf without bathymetry
    current_ned: tuple[float, float, float]

    @property
    def speed_mps(self) -> float:
        return math.sqrt(sum(c * c for c in self.velocity_water_body))

    @property
    def vertical_speed_mps(self) -> float:
        """Positive rising."""
        return -self.velocity_ground_ned[2]


def read_nav(t: float, x: np.ndarray, env: sim_core.Environment, hull_height: float) -> Nav:
    r = readout(t, x, *env.arrays[4:7])
    n, e, z = float(x[0]), float(x[1]), float(x[2])
    seabed = env.seabed_depth_at(n, e) if env.bathymetry is not None else math.inf
    return Nav(
        t_s=t,
        north_m=n,
        east_m=e,
        depth_m=z,
        roll_rad=r[0],
        pitch_rad=r[1],
        yaw_rad=r[2],
        velocity_water_body=r[3:6],
        velocity_ground_ned=r[6:9],
        rates_body=r[9:12],
        altitude_m=seabed - z - 0.5 * hull_height,
        current_ned=r[12:15],
    )

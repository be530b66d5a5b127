"""Where a vehicle is and what it is doing, from its run's newest telemetry frame.

Before a run (and after one) the vehicle sits where the run would start, or where the last
run ended. Rates (velocities, turn rates) come from the difference of the last two frames;
position is lat/lon through the mission origin's tangent plane.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

from missions.behaviours.surface import AT_SURFACE_M  # the GPS antenna out of the water
from missions.geodesy import LocalFrame

SEAWATER_HPA_PER_M = 1025.0 * 9.80665 / 100.0  # about 100.5 hPa per metre
SURFACE_HPA = 1013.25


@dataclass(frozen=True)
class VehicleState:
    t_s: float = 0.0
    north_m: float = 0.0
    east_m: float = 0.0
    depth_m: float = 0.0
    roll_rad: float = 0.0
    pitch_rad: float = 0.0
    yaw_rad: float = 0.0
    speed_mps: float = 0.0  # through the water
    v_north_mps: float = 0.0  # over ground
    v_east_mps: float = 0.0
    v_down_mps: float = 0.0
    rates_rad_s: tuple[float, float, float] = (0.0, 0.0, 0.0)
    battery_soc: float = 1.0
    energy_used_j: float = 0.0
    mode: str | None = None  # the guidance mode: glide, propelled, hover, spiral, surface, docked
    lat_deg: float = 0.0
    lon_deg: float = 0.0
    actuators: dict[str, float] = field(default_factory=dict)

    @property
    def at_surface(self) -> bool:
        return self.depth_m < AT_SURFACE_M

    @property
    def pressure_hpa(self) -> float:
        return SURFACE_HPA + max(self.depth_m, 0.0) * SEAWATER_HPA_PER_M

    @property
    def ground_speed_mps(self) -> float:
        return math.hypot(self.v_north_mps, self.v_east_mps)


FIXED = frozenset(
    ("t_s", "north_m", "east_m", "depth_m", "roll_deg", "pitch_deg", "yaw_deg", "speed_mps",
     "vertical_speed_mps", "battery_soc", "energy_used_j", "mode")
)  # fmt: skip


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def at_rest(frame: LocalFrame, north_m: float, east_m: float, depth_m: float, yaw_rad: float,
            previous: VehicleState | None = None) -> VehicleState:  # fmt: skip
    """A vehicle standing still (no run flying it)."""
    lat, lon = frame.to_geodetic(north_m, east_m)
    base = previous or VehicleState()
    return replace(
        base, north_m=north_m, east_m=east_m, depth_m=depth_m, yaw_rad=yaw_rad, speed_mps=0.0,
        v_north_mps=0.0, v_east_mps=0.0, v_down_mps=0.0, rates_rad_s=(0.0, 0.0, 0.0),
        lat_deg=lat, lon_deg=lon,
    )  # fmt: skip


def from_row(frame: LocalFrame, row: dict[str, Any], previous: VehicleState) -> VehicleState:
    """The state a telemetry row shows, with rates against the previous state."""
    t = float(row["t_s"])
    north, east, depth = float(row["north_m"]), float(row["east_m"]), float(row["depth_m"])
    roll, pitch = math.radians(row["roll_deg"] or 0.0), math.radians(row["pitch_deg"] or 0.0)
    yaw = math.radians(row["yaw_deg"] or 0.0)
    dt = t - previous.t_s
    if dt > 0:
        vn, ve = (north - previous.north_m) / dt, (east - previous.east_m) / dt
        rates = (
            _wrap(roll - previous.roll_rad) / dt, _wrap(pitch - previous.pitch_rad) / dt,
            _wrap(yaw - previous.yaw_rad) / dt,
        )  # fmt: skip
    else:
        vn, ve, rates = previous.v_north_mps, previous.v_east_mps, previous.rates_rad_s
    lat, lon = frame.to_geodetic(north, east)
    return VehicleState(
        t_s=t, north_m=north, east_m=east, depth_m=depth, roll_rad=roll, pitch_rad=pitch,
        yaw_rad=yaw, speed_mps=float(row["speed_mps"] or 0.0), v_north_mps=vn, v_east_mps=ve,
        v_down_mps=-float(row["vertical_speed_mps"] or 0.0), rates_rad_s=rates,
        battery_soc=float(row["battery_soc"] if row["battery_soc"] is not None else 1.0),
        energy_used_j=float(row["energy_used_j"] or 0.0), mode=row.get("mode"),
        lat_deg=lat, lon_deg=lon,
        actuators={k: float(v) for k, v in row.items() if k not in FIXED and v is not None},
    )  # fmt: skip

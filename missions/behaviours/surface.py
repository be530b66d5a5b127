"""Come up, hold at the surface for a GPS fix and communications."""

from __future__ import annotations

import math

from ..setpoint import Setpoint
from .base import Behaviour, Context

AT_SURFACE_M = 0.5  # the antenna is out once the hull's centre is this shallow


class SurfaceBehaviour(Behaviour):
    name = "surface"

    def __init__(
        self,
        gps_fix_s: float,
        comms_s: float,
        reason: str = "scheduled",
        glide_up: bool = True,
        climb_speed_mps: float = 0.5,
    ) -> None:
        """``glide_up``: climb on buoyancy and pitch even if the vehicle has a propeller
        (what a glider does between dives); propelled vehicles climb under power otherwise."""
        self.glide_up = glide_up
        self.climb_speed_mps = climb_speed_mps
        self.gps_fix_s = gps_fix_s
        self.comms_s = comms_s
        self.reason = reason
        self.surfaced_at: float | None = None
        self.fixed = False

    def step(self, ctx: Context) -> Setpoint | None:
        nav = ctx.nav
        assert nav is not None
        hi = ctx.vehicle.net_buoyancy_range_kg(ctx.env.surface_density)[1]
        if self.surfaced_at is None and nav.depth_m < AT_SURFACE_M:
            self.surfaced_at = nav.t_s
            ctx.event("surfaced", f"surfaced ({self.reason})", reason=self.reason,
                      north_m=nav.north_m, east_m=nav.east_m)  # fmt: skip
        if self.surfaced_at is not None:
            held = nav.t_s - self.surfaced_at
            if not self.fixed and held >= self.gps_fix_s:
                self.fixed = True
                ctx.event("gps_fix", "GPS fix", north_m=nav.north_m, east_m=nav.east_m)
            if held >= self.gps_fix_s + self.comms_s:
                ctx.yos_since_surface = 0
                ctx.last_surface_s = nav.t_s
                ctx.surface_requested = False
                return None
            # at the surface: all the buoyancy there is, level
            return Setpoint("surface", pitch_rad=0.0, net_buoyancy_kg=hi)
        v = ctx.vehicle
        if v.changes_depth_vertically:
            # vertical jets: straight up, as the eFolaga resurfaces
            return Setpoint("hover", depth_m=0.0, net_buoyancy_kg=hi, heading_rad=nav.yaw_rad)
        if v.propulsion_thrusters() and not self.glide_up:
            return Setpoint("propelled", depth_m=0.0, speed_mps=self.climb_speed_mps,
                            net_buoyancy_kg=hi, heading_rad=nav.yaw_rad)  # fmt: skip
        return Setpoint("surface", pitch_rad=math.radians(25.0), net_buoyancy_kg=hi)

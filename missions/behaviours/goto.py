"""Fly a waypoint list: glide legs yo-yo, propelled legs hold depth and speed.

Heading is the bearing to the waypoint corrected for the current: the vehicle crabs so that its
velocity through the water plus the current points along the track to the waypoint.
"""

from __future__ import annotations

import math

from sim_core.core.environment import current

from ..schema import Goto
from ..setpoint import Setpoint
from .base import Behaviour, Context
from .yo_cycle import YoCycle

# below this horizontal speed through the water the crab angle is not worth computing
MIN_SPEED_FOR_CRAB = 0.05


def crab_heading(track: float, speed: float, current_ne: tuple[float, float]) -> float:
    """Heading through the water that makes good ``track`` at ``speed`` in a current."""
    cross = -current_ne[0] * math.sin(track) + current_ne[1] * math.cos(track)
    if speed < MIN_SPEED_FOR_CRAB:
        return track
    return track + math.asin(max(-1.0, min(1.0, -cross / speed)))


class GotoBehaviour(Behaviour):
    name = "goto"

    def __init__(self, spec: Goto, waypoints: list[tuple[float, float]]) -> None:
        self.spec = spec
        self.waypoints = waypoints
        self.index = 0
        self.cycle: YoCycle | None = None
        self.at_top = False
        self.reached_waypoint = False
        self._band_current: tuple[float, float] | None = None

    def start(self, ctx: Context) -> None:
        if self.spec.leg_mode in ("glide", "hybrid") and self.spec.profile is not None:
            self.cycle = YoCycle(ctx, self.spec.profile, powered=self.spec.leg_mode == "hybrid")

    def retune(self, ctx: Context, spec: Goto) -> None:
        """A changed spec for the leg in flight (its waypoints stay): the new yo profile, leg
        settings and capture radius from now on."""
        self.spec = spec
        self._band_current = None
        if self.cycle is not None and spec.profile is not None:
            self.cycle.retune(ctx, spec.profile)

    def _current_estimate(self, ctx: Context) -> tuple[float, float]:
        """Depth-averaged current over the band the legs are flown in: the dead reckoning's
        estimate from its surfacings when the vehicle navigates on its sensors, else the
        environment's current field averaged over the band."""
        nav = ctx.nav
        assert nav is not None
        if ctx.current_estimate is not None:
            return ctx.current_estimate
        steady = len(ctx.env.current.times_s) == 1
        if steady and self._band_current is not None:
            return self._band_current  # a field that does not change in time: once is enough
        p = self.spec.profile
        if p is not None:
            depths = [
                p.top_depth_m + f * (p.bottom_depth_m - p.top_depth_m) for f in (0.1, 0.5, 0.9)
            ]
        else:
            depths = [self.spec.depth_m or nav.depth_m]
        arrays = ctx.env.arrays[4:7]
        samples = [current(*arrays, nav.t_s, z)[0] for z in depths]
        mean = (
            sum(s[0] for s in samples) / len(samples),
            sum(s[1] for s in samples) / len(samples),
        )
        if steady:
            self._band_current = mean
        return mean

    def step(self, ctx: Context) -> Setpoint | None:
        nav = ctx.nav
        assert nav is not None
        self.at_top = False
        self.reached_waypoint = False
        wn, we = self.waypoints[self.index]
        dn, de = wn - nav.north_m, we - nav.east_m
        if math.hypot(dn, de) < self.spec.capture_radius_m:
            ctx.event("waypoint", f"waypoint {self.index} reached", index=self.index,
                      north_m=wn, east_m=we)  # fmt: skip
            self.reached_waypoint = True
            self.index += 1
            if self.index >= len(self.waypoints):
                return None
            wn, we = self.waypoints[self.index]
            dn, de = wn - nav.north_m, we - nav.east_m
        track = math.atan2(de, dn)
        heading = track
        if self.spec.current_correction:
            v = nav.velocity_water_body
            speed = math.hypot(v[0] * math.cos(nav.pitch_rad), v[1])
            if self.spec.leg_mode == "propelled" and self.spec.speed_mps:
                speed = self.spec.speed_mps
            heading = crab_heading(track, speed, self._current_estimate(ctx))
        if self.cycle is not None:
            sp, self.at_top = self.cycle.step(ctx, heading)
            if self.spec.leg_mode == "hybrid":
                return Setpoint("glide", pitch_rad=sp.pitch_rad, net_buoyancy_kg=sp.net_buoyancy_kg,
                                heading_rad=heading, speed_mps=self.spec.speed_mps)  # fmt: skip
            return sp
        return Setpoint("propelled", heading_rad=heading, depth_m=self.spec.depth_m,
                        speed_mps=self.spec.speed_mps, net_buoyancy_kg=0.0)  # fmt: skip

"""The sawtooth between a top and a bottom, shared by the yo and goto behaviours.

Inflections cope with actuator lag: the turn is triggered early by the depth the vehicle still
covers while its buoyancy engine swings through neutral (on a hybrid leg, where the propeller
drives the path, while the pitch mass swings back to level), and the old buoyancy is kept until
the pitch has come round past ``hold_buoyancy_until_pitch_deg`` when the profile asks for it
(the RHUG sea-trial rule), so the vehicle never flies the new buoyancy pointing the old way.
"""

from __future__ import annotations

import math

from ..navigation import Nav
from ..schema import YoProfile
from ..setpoint import Setpoint
from .base import Context


class YoCycle:
    def __init__(self, ctx: Context, profile: YoProfile, powered: bool = False) -> None:
        self.powered = powered
        v = ctx.vehicle
        pitch = v.find_dofs("translation", 0)
        self.pitch_dof = v.dofs.index(pitch[0]) if pitch else None
        self.retune(ctx, profile)
        self.diving = True
        self.turned_at = -math.inf
        self.dive_pending = True  # logged on the first step of the dive, after any surfacing

    def retune(self, ctx: Context, profile: YoProfile) -> None:
        """Fly a changed profile from now on, in the same phase (diving or climbing)."""
        self.profile = profile
        v = ctx.vehicle
        rho = ctx.env.surface_density
        lo, hi = v.net_buoyancy_range_kg(rho)
        self.b = (
            profile.net_buoyancy_kg if profile.net_buoyancy_kg is not None else 0.5 * min(-lo, hi)
        )
        self.dive_pitch = -math.radians(profile.dive_pitch_deg)
        self.climb_pitch = math.radians(profile.climb_pitch_deg)
        hold = profile.hold_buoyancy_until_pitch_deg
        self.hold = math.radians(hold) if hold is not None else None
        self.swing_s = v.engine_swing_time_s(self.b, rho)

    def step(self, ctx: Context, heading: float | None) -> tuple[Setpoint, bool]:
        """Setpoint, and whether a climb just reached the top (a yo completed)."""
        nav = ctx.nav
        assert nav is not None
        p = self.profile
        at_top = False
        # the vehicle keeps moving while the buoyancy swings through neutral: turn early, but
        # never by more than half the band
        band = p.bottom_depth_m - p.top_depth_m
        swing = self._pitch_swing_s(ctx) if self.powered else self.swing_s
        lead = min(abs(nav.vertical_speed_mps) * swing, 0.5 * band)
        if not p.anticipate_lag:
            lead = 0.0
        rising = nav.vertical_speed_mps > 0.0
        if self.diving:
            low_altitude = p.min_altitude_m is not None and nav.altitude_m < p.min_altitude_m
            if (
                (not rising and nav.depth_m + lead >= p.bottom_depth_m)
                or low_altitude
                or nav.depth_m >= p.bottom_depth_m
            ):
                self.diving = False
                self.turned_at = nav.t_s
                ctx.event(
                    "climb", f"climb {ctx.yos + 1} started at {nav.depth_m:.1f} m",
                    yo=ctx.yos + 1, depth_m=nav.depth_m, altitude_m=nav.altitude_m,
                )  # fmt: skip
        elif nav.depth_m <= p.top_depth_m or (rising and nav.depth_m - lead <= p.top_depth_m):
            ctx.yos += 1
            ctx.yos_since_surface += 1
            at_top = True
            self.diving = True
            self.turned_at = nav.t_s
            self.dive_pending = True
            return self._setpoint(nav, heading), at_top
        if self.dive_pending:
            self.dive_pending = False
            ctx.event("dive", f"dive {ctx.yos + 1} started", yo=ctx.yos + 1)
        return self._setpoint(nav, heading), at_top

    def _pitch_swing_s(self, ctx: Context) -> float:
        """Seconds for the pitch mass to come from where it is back to its trim."""
        if self.pitch_dof is None or ctx.x is None:
            return self.swing_s
        v = ctx.vehicle
        k = self.pitch_dof
        position = ctx.x[v.state_offsets["dof"].start + k]
        return abs(position - v.dofs[k].trim) / v.dofs[k].rate

    def _setpoint(self, nav: Nav, heading: float | None) -> Setpoint:
        if self.diving:
            pitch, b = self.dive_pitch, -self.b
            # keep climbing buoyancy until the nose is down past the hold angle
            if self.hold is not None and nav.pitch_rad > self.hold:
                b = self.b
        else:
            pitch, b = self.climb_pitch, self.b
            if self.hold is not None and nav.pitch_rad < -self.hold:
                b = -self.b
        return Setpoint("glide", pitch_rad=pitch, net_buoyancy_kg=b, heading_rad=heading)

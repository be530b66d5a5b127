"""Yo-yo in place along a heading, a number of times."""

from __future__ import annotations

import math

from ..schema import Yo
from ..setpoint import Setpoint
from .base import Behaviour, Context
from .yo_cycle import YoCycle


class YoBehaviour(Behaviour):
    name = "yo"

    def __init__(self, spec: Yo) -> None:
        self.spec = spec
        self.cycle: YoCycle | None = None
        self.heading: float | None = None
        self.done_yos = 0
        self.at_top = False  # a climb has just reached the top: a moment to surface

    def start(self, ctx: Context) -> None:
        self.cycle = YoCycle(ctx, self.spec.profile)
        assert ctx.nav is not None
        h = self.spec.heading_deg
        self.heading = math.radians(h) if h is not None else ctx.nav.yaw_rad

    def retune(self, ctx: Context, spec: Yo) -> None:
        """A changed spec for the behaviour in flight: the new profile from now on."""
        self.spec = spec
        if self.cycle is not None:
            self.cycle.retune(ctx, spec.profile)

    def step(self, ctx: Context) -> Setpoint | None:
        assert self.cycle is not None
        sp, self.at_top = self.cycle.step(ctx, self.heading)
        if self.at_top:
            self.done_yos += 1
            if self.done_yos >= self.spec.count:
                return None
        return sp

"""Mission progress on the wire: which item a run is flying to and which it has reached.

The run's events drive it. Each navigation item completes on an event kind (a waypoint on
``waypoint``, a hover on ``hover_done``, a surface on ``surfaced``, a dock on ``docked``, a
spiral on ``spiral_done``); a yo has no end event of its own and counts as reached when a
later item is, or when the run completes. Setting items (profiles, speeds, options) are never
"reached": MISSION_CURRENT skips them. A jump (set current) moves on to the item jumped to; the
items skipped are not reached.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from missions.formats.items import Cmd
from missions.geodesy import LocalFrame

from .dialect import mavlink as m
from .mission_transfer import OnboardList

ENDS_ON = {
    Cmd.NAV_WAYPOINT: "waypoint",
    Cmd.NAV_LOITER_TIME: "hover_done",
    Cmd.NAV_LAND: "surfaced",
    Cmd.GS_DOCK: "docked",
    Cmd.GS_SPIRAL: "spiral_done",
    Cmd.GS_YO: None,
}


@dataclass(frozen=True)
class Target:
    seq: int
    ends_on: str | None
    north_east: tuple[float, float] | None


@dataclass
class Progress:
    """The navigation items of one onboard list and how far a run has got through them."""

    targets: list[Target]
    last_seq: int
    reached: list[int] = field(default_factory=list)
    next_index: int = 0
    state: int = m.MISSION_STATE_NOT_STARTED

    @classmethod
    def of(cls, onboard: OnboardList, frame: LocalFrame) -> Progress:
        targets = []
        for seq in range(onboard.offset, onboard.count):
            item = onboard.wire(seq)
            if item.command not in ENDS_ON:
                continue
            lat, lon = item.params[4], item.params[5]
            ne = None
            if not (math.isnan(lat) or math.isnan(lon)) and (lat, lon) != (0.0, 0.0):
                ne = frame.to_local(lat, lon)
            targets.append(Target(seq, ENDS_ON[Cmd(item.command)], ne))
        state = m.MISSION_STATE_NOT_STARTED if targets else m.MISSION_STATE_NO_MISSION
        return cls(targets, onboard.count - 1, state=state)

    @property
    def current_seq(self) -> int:
        if self.next_index < len(self.targets):
            return self.targets[self.next_index].seq
        return self.targets[-1].seq if self.targets else max(self.last_seq, 0)

    @property
    def current_target(self) -> Target | None:
        return self.targets[self.next_index] if self.next_index < len(self.targets) else None

    def event(self, kind: str) -> list[int]:
        """The items an event completes, in order (yos before it included)."""
        for j in range(self.next_index, len(self.targets)):
            t = self.targets[j]
            if t.ends_on == kind:
                return self._reach(j)
            if t.ends_on is not None:
                return []  # the next item with an end event is another kind
        return []

    def _reach(self, j: int) -> list[int]:
        done = [t.seq for t in self.targets[self.next_index : j + 1]]
        self.next_index = j + 1
        self.reached.extend(done)
        return done

    def jump(self, seq: int) -> None:
        """The run continues from navigation item ``seq``: the next to be reached."""
        self.next_index = next(
            (j for j, t in enumerate(self.targets) if t.seq == seq), self.next_index
        )

    def carried_to(self, new: Progress) -> Progress:
        """This progress on ``new``'s list of the same navigation items, renumbered (a
        revision that changed only settings); ``new`` as it is for another list."""
        if len(new.targets) != len(self.targets):
            return new
        renumber = {old.seq: t.seq for old, t in zip(self.targets, new.targets, strict=True)}
        new.reached = [renumber[seq] for seq in self.reached]
        new.next_index, new.state = self.next_index, self.state
        return new

    def complete(self) -> list[int]:
        """The run completed: everything left counts as reached."""
        done = self._reach(len(self.targets) - 1) if self.next_index < len(self.targets) else []
        self.state = m.MISSION_STATE_COMPLETE
        return done

"""The MAVLink mission protocol on the vehicle side: items on the wire, upload, download.

A stored mission goes out as the items of docs/mission-formats.md (ArduPilot: home first, as
item 0). An upload is driven by the vehicle: it asks for each item in turn, asks again on
timeouts and out-of-order answers, and replaces the old list only once the new one is complete
and has passed validation; one upload at a time per vehicle. Downloads are answered item by
item from the current list, so they need no state.
"""

from __future__ import annotations

import math
import re
import time
from dataclasses import dataclass, field
from typing import Any

from missions.formats.items import (
    POSITION_FRAMES,
    Cmd,
    Item,
    Locator,
    Place,
    items_and_places,
    mission_from_items,
    next_place,
)
from missions.schema import Mission

from .dialect import mavlink as m
from .identity import Identity

INT32_MAX = 2**31 - 1
ITEM_TIMEOUT_S = 1.5  # the protocol's default wait for an item before asking again
RETRIES = 5
MISSION = m.MAV_MISSION_TYPE_MISSION


@dataclass(frozen=True)
class OnboardList:
    """The items a vehicle holds, as the ground stations see them."""

    home: tuple[float, float]
    items: tuple[Item, ...]  # the mission items (home not among them)
    home_first: bool  # ArduPilot: home is item 0 on the wire
    places: tuple[Place | None, ...]  # what each item flies (None: a setting)

    @property
    def offset(self) -> int:
        return 1 if self.home_first else 0

    @property
    def count(self) -> int:
        return len(self.items) + self.offset

    def wire(self, seq: int) -> Item:
        if self.home_first and seq == 0:
            return Item(int(Cmd.NAV_WAYPOINT), (0.0, 0.0, 0.0, 0.0, *self.home, 0.0), 0)
        return self.items[seq - self.offset]

    def jump_target(self, seq: int) -> tuple[int, Place] | None:
        """The item a run continues from when ``seq`` is made current, and its place: a
        setting moves on to the navigation item after it, home (ArduPilot's item 0) to the
        first, as ArduPilot does; None when no navigation item follows."""
        found = next_place(list(self.places), seq - self.offset)
        return None if found is None else (found[0] + self.offset, found[1])

    def seq_of(self, place: Place) -> int | None:
        """The wire sequence number of the item that flies ``place``."""
        for i, p in enumerate(self.places):
            if p == place:
                return i + self.offset
        return None


def onboard(mission: Mission, identity: Identity) -> OnboardList:
    home, items, places = items_and_places(mission)
    return OnboardList(home, tuple(items), identity.home_is_item_zero, tuple(places))


def _int_xy(v: float, positional: bool) -> int:
    if math.isnan(v):
        return INT32_MAX if not positional else 0
    return int(round(v * 1e7)) if positional else int(round(v))


def item_message(item: Item, seq: int, target: tuple[int, int], as_int: bool) -> Any:
    """MISSION_ITEM_INT (x, y as degrees e7 in positional frames) or the legacy float item."""
    p1, p2, p3, p4, x, y, z = item.params
    if as_int:
        positional = item.frame in POSITION_FRAMES
        return m.MAVLink_mission_item_int_message(
            *target, seq, item.frame, item.command, 0, 1, p1, p2, p3, p4,
            _int_xy(x, positional), _int_xy(y, positional), z, MISSION,
        )  # fmt: skip
    return m.MAVLink_mission_item_message(
        *target, seq, item.frame, item.command, 0, 1, p1, p2, p3, p4, x, y, z, MISSION
    )


def item_from_message(msg: Any) -> Item:
    x, y = float(msg.x), float(msg.y)
    if msg.get_type() == "MISSION_ITEM_INT":
        if msg.frame in POSITION_FRAMES:
            x, y = x / 1e7, y / 1e7
        else:
            x = math.nan if msg.x == INT32_MAX else x
            y = math.nan if msg.y == INT32_MAX else y
    params = (msg.param1, msg.param2, msg.param3, msg.param4, x, y, msg.z)
    return Item(int(msg.command), tuple(float(p) for p in params), int(msg.frame))


def locator(offset: int) -> Locator:
    """Issues named by the item's sequence number on the wire and the slot."""
    return Locator(
        item=lambda i, slot: f"item {i + offset}.{slot}",
        home=lambda slot: f"item 0.{slot}" if offset else f"home.{slot}",
        items="items",
    )


_SLOT_RESULTS = {
    "p1": m.MAV_MISSION_INVALID_PARAM1, "p2": m.MAV_MISSION_INVALID_PARAM2,
    "p3": m.MAV_MISSION_INVALID_PARAM3, "p4": m.MAV_MISSION_INVALID_PARAM4,
    "x": m.MAV_MISSION_INVALID_PARAM5_X, "y": m.MAV_MISSION_INVALID_PARAM6_Y,
    "z": m.MAV_MISSION_INVALID_PARAM7, "frame": m.MAV_MISSION_UNSUPPORTED_FRAME,
    "command": m.MAV_MISSION_UNSUPPORTED,
}  # fmt: skip
_PATH = re.compile(r"^item (\d+)\.(\w+)$")


def result_for(path: str) -> int:
    """The MAV_MISSION_RESULT that best names a validation issue's place."""
    found = _PATH.match(path)
    if found is None:
        return m.MAV_MISSION_INVALID
    return _SLOT_RESULTS.get(found.group(2), m.MAV_MISSION_INVALID)


def mission_of(
    home: tuple[float, float], items: list[Item], offset: int, vehicle: str, name: str
) -> Mission:
    """The mission an uploaded list describes (raises MissionError naming item and slot)."""
    return mission_from_items(home, items, vehicle, name, locator(offset))


@dataclass
class Upload:
    """An upload in progress from one ground station."""

    peer: Any
    count: int
    items: list[Item | None] = field(default_factory=list)
    home: tuple[float, float] | None = None
    expected: int = 0
    asked: float = field(default_factory=time.monotonic)
    tries: int = 0
    validating: bool = False

    def __post_init__(self) -> None:
        self.items = [None] * self.count

    def take(self, seq: int, item: Item, home_first: bool) -> bool:
        """Keep the expected item; False for any other (it is asked for again)."""
        if seq != self.expected:
            return False
        if home_first and seq == 0:
            lat, lon = item.params[4], item.params[5]
            # a ground station that does not know home sends 0/0: the origin stays
            if not (math.isnan(lat) or math.isnan(lon) or (lat, lon) == (0.0, 0.0)):
                self.home = (lat, lon)
        self.items[seq] = item
        self.expected += 1
        self.tries = 0
        return True

    @property
    def complete(self) -> bool:
        return self.expected >= self.count

    def timed_out(self, now: float) -> bool:
        return now - self.asked > ITEM_TIMEOUT_S

"""Missions as MAVLink mission items: the mapping the QGC ``.plan`` and WPL formats share.

A mission becomes a home position (the mission origin) and a list of ``Item`` (MAV_CMD, frame,
seven params); ``qgc_plan`` and ``wpl`` only wrap that list in their containers. The command
table is in docs/mission-formats.md. Depth travels as negative altitude, positions as lat/lon.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from enum import IntEnum
from typing import Any

from pydantic import ValidationError

from ..geodesy import LocalFrame
from ..schema import (
    Dock,
    Goto,
    Hover,
    Mission,
    Point,
    Safety,
    Spiral,
    Start,
    Surface,
    SurfacingTriggers,
    Yo,
    YoProfile,
)
from ..validation import Issue, MissionError


class Cmd(IntEnum):
    """The MAV_CMD numbers a Glide Station mission uses (31000-31014 is the user range)."""

    NAV_WAYPOINT = 16
    NAV_LOITER_TIME = 19
    NAV_LAND = 21
    DO_CHANGE_SPEED = 178
    GS_YO_PROFILE = 31000
    GS_LEG_MODE = 31001
    GS_SPIRAL = 31002
    GS_DOCK = 31003
    GS_DOCK_PARAMS = 31004
    GS_SURFACING = 31005
    GS_YO = 31006
    GS_DOCK_APPROACH = 31007
    GS_HOVER_OPTIONS = 31008
    GS_SURFACE_OPTIONS = 31009
    GS_SAFETY = 31010
    GS_START = 31011
    GS_PROFILE_OPTIONS = 31012


# commands QGC users are likely to try, named in the error
_OTHER_NAMES = {
    17: "NAV_LOITER_UNLIM",
    18: "NAV_LOITER_TURNS",
    20: "NAV_RETURN_TO_LAUNCH",
    22: "NAV_TAKEOFF",
    177: "DO_JUMP",
}

FRAME_GLOBAL = 0  # altitude above mean sea level: the sea surface is 0
FRAME_MISSION = 2  # not a position
FRAME_GLOBAL_RELATIVE_ALT = 3  # altitude above home, which is at the surface
POSITION_FRAMES = (FRAME_GLOBAL, FRAME_GLOBAL_RELATIVE_ALT)
# the items a vehicle flies (the others are settings for them)
NAV_COMMANDS = frozenset(
    (Cmd.NAV_WAYPOINT, Cmd.NAV_LOITER_TIME, Cmd.NAV_LAND, Cmd.GS_SPIRAL, Cmd.GS_DOCK, Cmd.GS_YO)
)
POSITION_COMMANDS = frozenset(
    (Cmd.NAV_WAYPOINT, Cmd.NAV_LOITER_TIME, Cmd.NAV_LAND, Cmd.GS_DOCK, Cmd.GS_START)
)

SPEED_THROUGH_WATER = 0.0  # DO_CHANGE_SPEED speed type 0 ("airspeed"): speed through the fluid
SLOTS = ("p1", "p2", "p3", "p4", "x", "y", "z")
NAN = math.nan
DEFAULT_CAPTURE_RADIUS_M: float = Goto.model_fields["capture_radius_m"].default


@dataclass(frozen=True)
class Item:
    """One mission item; params are p1..p4, x (lat), y (lon), z (altitude); NaN: not set."""

    command: int
    params: tuple[float, ...]
    frame: int = FRAME_MISSION


# (slot, field path, codec). Codecs: num (NaN: the default), int, bool (0/1), mode, side,
# zero_none (0 or NaN: none), int_none (a whole number; 0 or NaN: none), depth (z = -depth).
Spec = tuple[tuple[str, str, str], ...]

PROFILE: Spec = (
    ("p1", "top_depth_m", "num"),
    ("p2", "bottom_depth_m", "num"),
    ("p3", "dive_pitch_deg", "num"),
    ("p4", "climb_pitch_deg", "num"),
    ("x", "net_buoyancy_kg", "num"),
    ("y", "min_altitude_m", "num"),
    ("z", "hold_buoyancy_until_pitch_deg", "num"),
)
LEG: Spec = (
    ("p1", "leg_mode", "mode"),
    ("p2", "depth_m", "num"),
    ("p3", "current_correction", "bool"),
)
YO: Spec = (("p1", "count", "int"), ("p2", "heading_deg", "num"))
SPIRAL: Spec = (
    ("p1", "target_depth_m", "num"),
    ("p2", "direction", "side"),
    ("p3", "pitch_deg", "num"),
    ("p4", "roll_mass_deg", "zero_none"),
    ("x", "net_buoyancy_kg", "num"),
    ("y", "differential_thrust_n", "num"),
)
HOVER: Spec = (("p1", "duration_s", "num"), ("z", "depth_m", "depth"))
HOVER_OPTIONS: Spec = (("p1", "depth_tolerance_m", "num"),)
PROFILE_OPTIONS: Spec = (("p1", "anticipate_lag", "bool"),)
SURFACE_OPTIONS: Spec = (("p1", "gps_fix_s", "num"), ("p2", "comms_s", "num"))
DOCK: Spec = (
    ("p1", "station.heading_deg", "num"),
    ("p2", "approach_speed_mps", "num"),
    ("p3", "final_speed_mps", "num"),
    ("p4", "retries", "int"),
    ("x", "station.position.lat_deg", "num"),
    ("y", "station.position.lon_deg", "num"),
    ("z", "station.depth_m", "depth"),
)
DOCK_PARAMS: Spec = (
    ("p1", "gates.terminal_homing_m", "num"),
    ("p2", "gates.final_approach_m", "num"),
    ("p3", "gates.heading_freeze_m", "num"),
    ("p4", "backoff_m", "num"),
    ("x", "recharge_s", "num"),
    ("y", "upload_s", "num"),
    ("z", "recharge_power_w", "num"),
)
DOCK_APPROACH: Spec = (
    ("p1", "capture_cone_half_angle_deg", "num"),
    ("p2", "cross_track_limit_m", "num"),
    ("p3", "usbl.range_noise_m", "num"),
    ("p4", "usbl.bearing_noise_deg", "num"),
    ("x", "usbl.rate_hz", "num"),
    ("y", "usbl.median_window", "int"),
    ("z", "usbl.max_range_m", "num"),
)
SURFACING: Spec = (
    ("p1", "every_yos", "int_none"),
    ("p2", "every_s", "zero_none"),
    ("p3", "gps_fix_s", "num"),
    ("p4", "comms_s", "num"),
    ("x", "at_waypoints", "bool"),
)
SAFETY: Spec = (
    ("p1", "max_depth_m", "num"),
    ("p2", "min_altitude_m", "num"),
    ("p3", "timeout_s", "num"),
    ("p4", "battery_reserve", "num"),
    ("x", "no_progress_s", "num"),
)
START: Spec = (
    ("p1", "heading_deg", "num"),
    ("x", "position.lat_deg", "num"),
    ("y", "position.lon_deg", "num"),
    ("z", "depth_m", "depth"),
)

# options that modify the next item of the command they name
OPTIONS: dict[int, tuple[Spec, Cmd]] = {
    Cmd.GS_DOCK_PARAMS: (DOCK_PARAMS, Cmd.GS_DOCK),
    Cmd.GS_DOCK_APPROACH: (DOCK_APPROACH, Cmd.GS_DOCK),
    Cmd.GS_HOVER_OPTIONS: (HOVER_OPTIONS, Cmd.NAV_LOITER_TIME),
    Cmd.GS_PROFILE_OPTIONS: (PROFILE_OPTIONS, Cmd.GS_YO_PROFILE),
    Cmd.GS_SURFACE_OPTIONS: (SURFACE_OPTIONS, Cmd.NAV_LAND),
}
# mission-wide settings, once each, anywhere in the list
SECTIONS: dict[int, tuple[Spec, str]] = {
    Cmd.GS_SAFETY: (SAFETY, "safety"),
    Cmd.GS_START: (START, "start"),
    Cmd.GS_SURFACING: (SURFACING, "surfacing"),
}

_MODES = ("glide", "propelled", "hybrid")
_OMIT = object()


class _ParamError(ValueError):
    pass


def _encode(codec: str, v: Any) -> float:
    if codec == "bool":
        return 1.0 if v else 0.0
    if codec == "mode":
        return float(_MODES.index(v))
    if codec == "side":
        return 1.0 if v == "starboard" else -1.0
    if v is None:
        return 0.0 if codec in ("zero_none", "int_none") else NAN
    if codec == "depth":
        return 0.0 - v  # +0.0 at the surface, never -0.0
    return float(v)


def _decode(codec: str, x: float) -> Any:
    if math.isnan(x) or (x == 0 and codec in ("zero_none", "int_none")):
        return _OMIT
    if codec in ("int", "int_none"):
        if not x.is_integer():
            raise _ParamError("must be a whole number")
        return int(x)
    if codec == "bool":
        if x not in (0, 1):
            raise _ParamError("must be 0 or 1")
        return x == 1
    if codec == "mode":
        if x not in (0, 1, 2):
            raise _ParamError("must be 0 (glide), 1 (propelled) or 2 (hybrid)")
        return _MODES[int(x)]
    if codec == "side":
        if x not in (1, -1):
            raise _ParamError("must be 1 (starboard) or -1 (port)")
        return "starboard" if x > 0 else "port"
    if codec == "depth":
        if x > 0:
            raise _ParamError("above the surface: a depth is written as a negative altitude")
        return 0.0 - x
    return x


def _get(d: Any, path: str) -> Any:
    for key in path.split("."):
        if d is None:
            return None
        d = d[key]
    return d


def _pack(
    spec: Spec, data: Mapping[str, Any], base: tuple[float, ...] | None = None
) -> list[float]:
    params = list(base) if base is not None else [NAN] * 7
    for slot, path, codec in spec:
        params[SLOTS.index(slot)] = _encode(codec, _get(data, path))
    return params


def _same(a: list[float], b: list[float]) -> bool:
    return all(x == y or (math.isnan(x) and math.isnan(y)) for x, y in zip(a, b, strict=True))


@dataclass(frozen=True)
class Place:
    """What a navigation item flies: behaviour ``behaviour`` of the mission and, in a goto,
    its waypoint ``waypoint`` (0 for every other behaviour)."""

    behaviour: int
    waypoint: int = 0


def mission_to_items(mission: Mission) -> tuple[tuple[float, float], list[Item]]:
    """Home (the mission origin) and the mission items, in flying order."""
    origin, items, _ = items_and_places(mission)
    return origin, items


def next_place(places: list[Place | None], index: int) -> tuple[int, Place] | None:
    """The first navigation item at or after ``index`` and its place (as ArduPilot moves a
    jump to a setting on to the next navigation command); None when none follows."""
    for i in range(max(index, 0), len(places)):
        place = places[i]
        if place is not None:
            return i, place
    return None


def items_and_places(
    mission: Mission,
) -> tuple[tuple[float, float], list[Item], list[Place | None]]:
    """``mission_to_items`` and, for each item, the place it flies; None for a setting (a
    profile, a leg mode, a speed, options, the mission-wide sections)."""
    frame = LocalFrame(mission.origin.lat_deg, mission.origin.lon_deg)
    origin = (mission.origin.lat_deg, mission.origin.lon_deg)
    items: list[Item] = []

    def geo(p: Point | None) -> dict[str, float] | None:
        if p is None:
            return None
        if p.lat_deg is not None and p.lon_deg is not None:
            return {"lat_deg": p.lat_deg, "lon_deg": p.lon_deg}
        lat, lon = frame.to_geodetic(p.north_m, p.east_m)  # type: ignore[arg-type]
        return {"lat_deg": lat, "lon_deg": lon}

    def add(command: Cmd, spec: Spec, data: Mapping[str, Any], **kw: Any) -> None:
        frame_ = kw.pop("frame", FRAME_MISSION)
        items.append(Item(int(command), tuple(_pack(spec, data, **kw)), frame_))

    def add_if_set(
        command: Cmd, spec: Spec, data: Mapping[str, Any], default: Any, **kw: Any
    ) -> None:
        # left out at their defaults, so a file stays readable in QGC
        if not _same(_pack(spec, data), _pack(spec, default.model_dump())):
            add(command, spec, data, **kw)

    add_if_set(Cmd.GS_SAFETY, SAFETY, mission.safety.model_dump(), Safety())
    start = mission.start.model_dump()
    start["position"] = geo(mission.start.position)
    add_if_set(Cmd.GS_START, START, start, Start(), frame=FRAME_GLOBAL_RELATIVE_ALT)
    add_if_set(Cmd.GS_SURFACING, SURFACING, mission.surfacing.model_dump(), SurfacingTriggers())

    plain_profile = YoProfile(bottom_depth_m=10.0)  # only its option defaults are compared
    # hover and surface hold where the vehicle is: written there so QGC draws them in place
    p0 = start["position"]
    here = (p0["lat_deg"], p0["lon_deg"]) if p0 else origin
    places: list[Place | None] = [None] * len(items)  # the sections
    for k, b in enumerate(mission.behaviours):
        first = len(items)
        d = b.model_dump()
        if isinstance(b, Yo):
            add_if_set(Cmd.GS_PROFILE_OPTIONS, PROFILE_OPTIONS, d["profile"], plain_profile)
            add(Cmd.GS_YO_PROFILE, PROFILE, d["profile"])
            add(Cmd.GS_YO, YO, d)
        elif isinstance(b, Goto):
            add(Cmd.GS_LEG_MODE, LEG, d)
            if b.profile is not None:
                add_if_set(Cmd.GS_PROFILE_OPTIONS, PROFILE_OPTIONS, d["profile"], plain_profile)
                add(Cmd.GS_YO_PROFILE, PROFILE, d["profile"])
            if b.speed_mps is not None:
                speed = (SPEED_THROUGH_WATER, b.speed_mps, -1.0, 0.0, 0.0, 0.0, 0.0)
                items.append(Item(int(Cmd.DO_CHANGE_SPEED), speed))
            z = _encode("depth", b.depth_m) if b.depth_m is not None else 0.0
            for wp in b.waypoints:
                g = geo(wp)
                assert g is not None
                here = (g["lat_deg"], g["lon_deg"])
                params = (0.0, b.capture_radius_m, 0.0, NAN, *here, z)
                items.append(Item(int(Cmd.NAV_WAYPOINT), params, FRAME_GLOBAL_RELATIVE_ALT))
        elif isinstance(b, Spiral):
            add(Cmd.GS_SPIRAL, SPIRAL, d)
        elif isinstance(b, Hover):
            default = Hover(type="hover", depth_m=b.depth_m, duration_s=b.duration_s)
            add_if_set(Cmd.GS_HOVER_OPTIONS, HOVER_OPTIONS, d, default)
            base = (NAN, 0.0, 0.0, 0.0, *here, NAN)
            add(Cmd.NAV_LOITER_TIME, HOVER, d, base=base, frame=FRAME_GLOBAL_RELATIVE_ALT)
        elif isinstance(b, Surface):
            add_if_set(Cmd.GS_SURFACE_OPTIONS, SURFACE_OPTIONS, d, Surface(type="surface"))
            params = (0.0, 0.0, 0.0, NAN, *here, 0.0)
            items.append(Item(int(Cmd.NAV_LAND), params, FRAME_GLOBAL_RELATIVE_ALT))
        elif isinstance(b, Dock):
            g = geo(b.station.position)
            assert g is not None
            d["station"]["position"] = g
            dock = Dock(type="dock", station=b.station)
            add_if_set(Cmd.GS_DOCK_PARAMS, DOCK_PARAMS, d, dock)
            add_if_set(Cmd.GS_DOCK_APPROACH, DOCK_APPROACH, d, dock)
            add(Cmd.GS_DOCK, DOCK, d, frame=FRAME_GLOBAL_RELATIVE_ALT)
            here = (g["lat_deg"], g["lon_deg"])
        j = 0  # only a goto has more than one navigation item: its waypoints
        for it in items[first:]:
            flown = it.command in NAV_COMMANDS
            places.append(Place(k, j) if flown else None)
            j += flown
    return origin, items, places


# ---------------------------------------------------------------- items -> mission


@dataclass(frozen=True)
class Locator:
    """Names a place in the source file: an item's slot ("command", "frame", p1..z), home."""

    item: Callable[[int, str], str]
    home: Callable[[str], str]
    items: str


Key = tuple[str | int, ...]


@dataclass
class _Built:
    """A behaviour or mission section being rebuilt, with the item slot each field came from."""

    doc: dict[str, Any]
    anchor: int
    where: dict[Key, tuple[int, str]] = field(default_factory=dict)

    def merge(self, other: _Built, prefix: Key = ()) -> None:
        target = self.doc
        for k in prefix:
            target = target.setdefault(k, {})  # type: ignore[arg-type]
        _deep_update(target, other.doc)
        for k, v in other.where.items():
            self.where.setdefault(prefix + k, v)
        if prefix:
            self.where.setdefault(prefix, (other.anchor, "command"))


def _deep_update(dst: dict[str, Any], src: Mapping[str, Any]) -> None:
    for k, v in src.items():
        if isinstance(v, Mapping) and isinstance(dst.get(k), dict):
            _deep_update(dst[k], v)
        else:
            dst[k] = dict(v) if isinstance(v, Mapping) else v


def _dotted(loc: Key) -> str:
    out = ""
    for p in loc:
        out += f"[{p}]" if isinstance(p, int) else ("." if out else "") + str(p)
    return out


def _name(command: int) -> str:
    try:
        return f"{command} ({Cmd(command).name})"
    except ValueError:
        return f"{command} ({_OTHER_NAMES[command]})" if command in _OTHER_NAMES else str(command)


class _Reader:
    """Walks the items once, keeping the leg settings in effect, and rebuilds the behaviours."""

    def __init__(self, home: tuple[float, float], items: list[Item], locate: Locator) -> None:
        self.items = items
        self.locate = locate
        self.issues: list[Issue] = []
        self.behaviours: list[_Built] = []
        self.sections: dict[str, _Built] = {}
        self.leg: _Built | None = None  # GS_LEG_MODE in effect
        self.profile: _Built | None = None  # GS_YO_PROFILE in effect
        self.speed: tuple[float, int] | None = None  # DO_CHANGE_SPEED in effect, its item
        self.pending: list[tuple[int, Cmd, _Built]] = []  # options waiting for their item
        self.goto: _Built | None = None  # the goto still taking waypoints
        self.goto_key: tuple[float | None, float | None] = (None, None)
        self.here = home
        self.radius = DEFAULT_CAPTURE_RADIUS_M
        self.handlers: dict[int, Callable[[int, Item], None]] = {
            Cmd.NAV_WAYPOINT: self._waypoint,
            Cmd.NAV_LOITER_TIME: self._hover,
            Cmd.NAV_LAND: self._surface,
            Cmd.DO_CHANGE_SPEED: self._speed,
            Cmd.GS_YO_PROFILE: self._profile,
            Cmd.GS_LEG_MODE: self._leg,
            Cmd.GS_SPIRAL: self._spiral,
            Cmd.GS_DOCK: self._dock,
            Cmd.GS_YO: self._yo,
        }

    def issue(self, i: int, slot: str, value: Any, reason: str) -> None:
        found = Issue(self.locate.item(i, slot), value, reason)
        if found not in self.issues:  # an item read ahead is read again in its turn
            self.issues.append(found)

    def unpack(self, i: int, item: Item, spec: Spec, into: _Built | None = None) -> _Built:
        b = into if into is not None else _Built({}, i)
        for slot, path, codec in spec:
            key = tuple(path.split("."))
            for n in range(1, len(key) + 1):  # a check on a whole sub-object lands on its slot
                b.where.setdefault(key[:n], (i, slot))
            x = item.params[SLOTS.index(slot)]
            try:
                v = _decode(codec, x)
            except _ParamError as e:
                self.issue(i, slot, x, str(e))
                continue
            if v is not _OMIT:
                target = b.doc
                for k in key[:-1]:
                    target = target.setdefault(k, {})
                target[key[-1]] = v
        return b

    def run(self) -> list[_Built]:
        for i, item in enumerate(self.items):
            if item.command != Cmd.NAV_WAYPOINT:
                self.goto = None
            if item.command in POSITION_COMMANDS and item.frame not in POSITION_FRAMES:
                self.issue(
                    i,
                    "frame",
                    item.frame,
                    "positions are global: frame 3 (altitude above home at the surface) or 0 "
                    "(above mean sea level)",
                )
                continue
            if item.command in self.handlers:
                self.handlers[item.command](i, item)
            elif item.command in OPTIONS:
                spec, target = OPTIONS[item.command]
                self.pending.append((i, target, self.unpack(i, item, spec)))
            elif item.command in SECTIONS:
                self._section(i, item)
            else:
                self.issue(
                    i,
                    "command",
                    item.command,
                    f"MAV_CMD {_name(item.command)} is not a glider mission item: known are "
                    "16, 19, 21, 178 and 31000-31011",
                )
        for j, target, _ in self.pending:
            self.issue(
                j,
                "command",
                self.items[j].command,
                f"{_name(self.items[j].command)} is not followed by the {_name(target)} it sets",
            )
        if not self.behaviours and not self.issues:
            self.issues.append(
                Issue(self.locate.items, len(self.items), "no behaviour among the mission items")
            )
        return self.behaviours

    def attach(self, i: int, b: _Built, command: Cmd) -> None:
        """Adds a behaviour with the options written just before it."""
        for j, target, options in self.pending:
            if target == command:
                b.merge(options)
            else:
                self.issue(
                    j,
                    "command",
                    self.items[j].command,
                    f"{_name(self.items[j].command)} must come right before a {_name(target)}, "
                    f"not before {self.locate.item(i, 'command')} {_name(command)}",
                )
        self.pending = []
        self.behaviours.append(b)

    def _section(self, i: int, item: Item) -> None:
        spec, name = SECTIONS[item.command]
        if name in self.sections:
            first = self.locate.item(self.sections[name].anchor, "command")
            self.issue(i, "command", item.command, f"a second {_name(item.command)}: see {first}")
            return
        self.sections[name] = s = self.unpack(i, item, spec)
        position = s.doc.get("position")
        if isinstance(position, dict) and len(position) == 2:
            self.here = (position["lat_deg"], position["lon_deg"])

    def _profile(self, i: int, item: Item) -> None:
        profile = self.unpack(i, item, PROFILE)
        waiting = []
        for j, target, options in self.pending:  # profile options go on the profile itself
            if target == Cmd.GS_YO_PROFILE:
                profile.merge(options)
            else:
                waiting.append((j, target, options))
        self.pending = waiting
        self.profile = profile

    def _leg(self, i: int, item: Item) -> None:
        # a leg mode starts a fresh set of leg settings, so nothing leaks from the previous goto
        self.leg = self.unpack(i, item, LEG)
        self.profile = None
        self.speed = None

    def _speed(self, i: int, item: Item) -> None:
        kind, v = item.params[0], item.params[1]
        if not (math.isnan(kind) or kind in (0, 1)):
            self.issue(i, "p1", kind, "speed type must be 0 (through the water) or 1 (over ground)")
        if v == -1:  # MAVLink: no change
            return
        if v == -2:  # MAVLink: back to the default speed
            self.speed = None
            return
        if math.isnan(v) or v <= 0:
            self.issue(i, "p2", v, "speed must be positive m/s, -1 (no change) or -2 (default)")
            return
        self.speed = (v, i)

    def _speed_after(self, i: int) -> bool:
        """Take the DO_CHANGE_SPEED right after a waypoint that has no leg settings before it:
        MAVSDK's Mission plugin writes each leg's speed after its waypoint."""
        ahead = self.items[i + 1] if i + 1 < len(self.items) else None
        if ahead is None or ahead.command != Cmd.DO_CHANGE_SPEED:
            return False
        self._speed(i + 1, ahead)  # its own problems are reported once, as the item's
        return self.speed is not None

    def _waypoint(self, i: int, item: Item) -> None:
        hold, radius, _, _, lat, lon, z = item.params
        if not (math.isnan(hold) or hold == 0):
            self.issue(i, "p1", hold, "hold time is not flown: add a LOITER_TIME (hover) after it")
        try:
            d = _decode("depth", z)
            depth = None if d is _OMIT else d
        except _ParamError as e:
            self.issue(i, "z", z, str(e))
            return
        if self.leg is not None:
            mode = self.leg.doc.get("leg_mode", "glide")
            leg_depth = self.leg.doc.get("depth_m")
        elif self.speed is None and self.profile is None and not self._speed_after(i):
            self.issue(
                i,
                "command",
                item.command,
                "no leg settings before this waypoint: add a DO_CHANGE_SPEED (propelled leg), "
                "a 31000 yo profile (glide leg) or a 31001 leg mode",
            )
            return
        else:  # plain QGC plan: the settings in effect say what kind of leg this is
            if self.speed is not None:
                mode = "hybrid" if self.profile is not None else "propelled"
            else:
                mode = "glide"
            leg_depth = None
        if leg_depth is not None:
            if depth is not None and abs(depth - leg_depth) > 1e-6:
                where = self.locate.item(self.leg.anchor, "p2")  # type: ignore[union-attr]
                reason = f"depth {depth:g} m is not the leg depth {leg_depth:g} m set at {where}"
                self.issue(i, "z", z, reason)
                return
            depth = leg_depth
        elif mode == "glide":
            depth = None  # glide legs follow the yo profile; the altitude is only for display
        r = None if math.isnan(radius) or radius == 0 else radius  # QGC writes 0: the default
        if self.goto is None or self.goto_key != (r, depth):
            self.goto = self._new_goto(i, mode, depth, r, from_leg=leg_depth is not None)
            self.goto_key = (r, depth)
        wps = self.goto.doc["waypoints"]
        j = len(wps)
        wps.append({"lat_deg": lat, "lon_deg": lon})
        self.goto.where[("waypoints", j)] = (i, "x")
        self.goto.where[("waypoints", j, "lat_deg")] = (i, "x")
        self.goto.where[("waypoints", j, "lon_deg")] = (i, "y")
        self.here = (lat, lon)
        self.radius = r if r is not None else DEFAULT_CAPTURE_RADIUS_M

    def _new_goto(
        self, i: int, mode: str, depth: float | None, radius: float | None, from_leg: bool
    ) -> _Built:
        b = _Built({"type": "goto", "waypoints": []}, i)
        b.where[("waypoints",)] = (i, "x")
        if self.leg is not None:
            b.anchor = self.leg.anchor
            b.merge(self.leg)
        else:
            b.doc["leg_mode"] = mode
            b.where[("leg_mode",)] = (i, "command")
        if depth is not None:
            b.doc["depth_m"] = depth
            if not from_leg:
                b.where[("depth_m",)] = (i, "z")
        if radius is not None:
            b.doc["capture_radius_m"] = radius
        b.where[("capture_radius_m",)] = (i, "p2")
        if self.profile is not None:
            b.merge(self.profile, ("profile",))
        if self.speed is not None:
            b.doc["speed_mps"] = self.speed[0]
            b.where[("speed_mps",)] = (self.speed[1], "p2")
        self.attach(i, b, Cmd.NAV_WAYPOINT)
        return b

    def _at_here(self, i: int, item: Item) -> bool:
        """Hover and surface hold where the vehicle is; a position elsewhere is refused."""
        lat, lon = item.params[4], item.params[5]
        if (math.isnan(lat) and math.isnan(lon)) or (lat == 0 and lon == 0):
            return True  # MAVLink: the current position
        if math.isnan(lat) or math.isnan(lon):
            self.issue(i, "x", [lat, lon], "give both latitude and longitude, or neither")
            return False
        n, e = LocalFrame(*self.here).to_local(lat, lon)
        off = math.hypot(n, e)
        if off > self.radius:
            self.issue(
                i,
                "x",
                [lat, lon],
                f"{off:.0f} m from where the vehicle is by then ({self.here[0]:.7f}, "
                f"{self.here[1]:.7f}): it holds in place, so put a NAV_WAYPOINT there first",
            )
            return False
        return True

    def _hover(self, i: int, item: Item) -> None:
        if self._at_here(i, item):
            b = _Built({"type": "hover"}, i)
            self.attach(i, self.unpack(i, item, HOVER, into=b), Cmd.NAV_LOITER_TIME)

    def _surface(self, i: int, item: Item) -> None:
        if self._at_here(i, item):
            self.attach(i, _Built({"type": "surface"}, i), Cmd.NAV_LAND)

    def _spiral(self, i: int, item: Item) -> None:
        b = _Built({"type": "spiral"}, i)
        self.attach(i, self.unpack(i, item, SPIRAL, into=b), Cmd.GS_SPIRAL)

    def _yo(self, i: int, item: Item) -> None:
        if self.profile is None:
            self.issue(i, "command", item.command, "a yo needs a 31000 yo profile before it")
            return
        b = self.unpack(i, item, YO, into=_Built({"type": "yo"}, i))
        b.merge(self.profile, ("profile",))
        self.attach(i, b, Cmd.GS_YO)

    def _dock(self, i: int, item: Item) -> None:
        b = self.unpack(i, item, DOCK, into=_Built({"type": "dock"}, i))
        self.attach(i, b, Cmd.GS_DOCK)
        lat, lon = item.params[4], item.params[5]
        if not (math.isnan(lat) or math.isnan(lon)):
            self.here = (lat, lon)

    def explain(self, err: Mapping[str, Any]) -> Issue:
        """A schema error, placed on the item slot the value came from."""
        loc: Key = tuple(err["loc"])
        reason = str(err["msg"]).removeprefix("Value error, ")
        value = err.get("input")
        if isinstance(value, Mapping):  # a check across fields: show the fields it names
            value = {k: v for k, v in value.items() if k in reason} or None
        head = loc[0] if loc else ""
        if head == "behaviours" and len(loc) > 1 and isinstance(loc[1], int):
            built, sub, label = self.behaviours[loc[1]], loc[3:], f"behaviours[{loc[1]}]"
        elif isinstance(head, str) and head in self.sections:
            built, sub, label = self.sections[head], loc[1:], head
        elif head == "origin":
            slot = "y" if loc[1:] == ("lon_deg",) else "x"
            return Issue(self.locate.home(slot), value, f"{reason} (home: the mission origin)")
        else:
            return Issue(_dotted(loc) or "(mission)", value, reason)
        i, slot = built.anchor, "command"
        for n in range(len(sub), -1, -1):
            if sub[:n] in built.where:
                i, slot = built.where[sub[:n]]
                break
        field_ = label + ("." if sub and not isinstance(sub[0], int) else "") + _dotted(sub)
        return Issue(self.locate.item(i, slot), value, f"{reason} ({field_})")


def mission_from_items(
    home: tuple[float, float], items: list[Item], vehicle: str, name: str, locate: Locator
) -> Mission:
    """Rebuilds the behaviours from mission items; every problem names its item and value."""
    reader = _Reader(home, items, locate)
    behaviours = reader.run()
    if reader.issues:
        raise MissionError(reader.issues)
    doc: dict[str, Any] = {
        "name": name,
        "vehicle": vehicle,
        "origin": {"lat_deg": home[0], "lon_deg": home[1]},
        "behaviours": [b.doc for b in behaviours],
        **{k: s.doc for k, s in reader.sections.items()},
    }
    try:
        return Mission.model_validate(doc)
    except ValidationError as e:
        raise MissionError([reader.explain(err) for err in e.errors()]) from None

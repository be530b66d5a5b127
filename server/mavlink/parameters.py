"""The vehicle's parameters: mission fields (and the run's speed) under MAVLink names.

Every value is a REAL32. Setting a mission field stores a new, validated revision of the
vehicle's mission; on a live run the surfacing triggers and the yo profile take effect at once
(the yo or goto flying retunes its cycle, in the same phase); safety limits apply to the next
run. ``GS_SPEED`` changes the live run's speed factor at once. The table is in
docs/mavlink.md.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from typing import Any

from missions.runner import MissionRunner
from missions.schema import Mission

from .dialect import mavlink as m

REAL32 = m.MAV_PARAM_TYPE_REAL32


@dataclass(frozen=True)
class Param:
    name: str  # at most 16 characters
    section: str  # "profile" (every yo profile), "surfacing", "safety" or "run"
    field: str
    zero_is_none: bool = False  # 0 stands for "not set"
    whole: bool = False  # an integer field
    flag: bool = False  # a 0/1 field


SPEED = Param("GS_SPEED", "run", "speed")  # 0: as fast as possible
SPEEDS = (0.0, 1.0, 10.0, 100.0)  # the speeds a run may have (0: as fast as possible)
TABLE: tuple[Param, ...] = (
    SPEED,
    Param("YO_TOP_M", "profile", "top_depth_m"),
    Param("YO_BOTTOM_M", "profile", "bottom_depth_m"),
    Param("YO_DIVE_PITCH", "profile", "dive_pitch_deg"),
    Param("YO_CLIMB_PITCH", "profile", "climb_pitch_deg"),
    Param("SURF_EVERY_YOS", "surfacing", "every_yos", zero_is_none=True, whole=True),
    Param("SURF_EVERY_S", "surfacing", "every_s", zero_is_none=True),
    Param("SURF_AT_WP", "surfacing", "at_waypoints", flag=True),
    Param("SURF_GPS_S", "surfacing", "gps_fix_s"),
    Param("SURF_COMMS_S", "surfacing", "comms_s"),
    Param("SAFE_MAX_DEPTH", "safety", "max_depth_m", zero_is_none=True),
    Param("SAFE_MIN_ALT", "safety", "min_altitude_m"),
    Param("SAFE_TIMEOUT_S", "safety", "timeout_s", zero_is_none=True),
    Param("SAFE_BATT_RES", "safety", "battery_reserve"),
)
BY_NAME = {p.name: p for p in TABLE}


def _profiles(mission: Mission) -> list[Any]:
    return [b.profile for b in mission.behaviours if getattr(b, "profile", None) is not None]


def params_of(mission: Mission) -> list[Param]:
    """The parameters this mission has (the yo ones only if it flies a yo profile)."""
    has_profile = bool(_profiles(mission))
    return [p for p in TABLE if p.section != "profile" or has_profile]


def value(mission: Mission, p: Param, speed: float | None) -> float:
    if p.section == "run":
        return 0.0 if speed is None else float(speed)
    if p.section == "profile":
        v = getattr(_profiles(mission)[0], p.field)
    else:
        v = getattr(getattr(mission, p.section), p.field)
    if v is None:
        return 0.0
    return float(v)


class ParamError(ValueError):
    pass


def _field_value(p: Param, v: float) -> Any:
    if p.zero_is_none and v == 0:
        return None
    if p.flag:
        if v not in (0.0, 1.0):
            raise ParamError(f"{p.name} must be 0 or 1, got {v:g}")
        return v == 1.0
    if p.whole:
        if not float(v).is_integer():
            raise ParamError(f"{p.name} must be a whole number, got {v:g}")
        return int(v)
    return float(v)


def with_value(document: dict[str, Any], p: Param, v: float) -> dict[str, Any]:
    """The stored mission document with one field changed (validation comes after)."""
    doc = copy.deepcopy(document)
    new = _field_value(p, v)
    if p.section == "profile":
        for b in doc["behaviours"]:
            if isinstance(b.get("profile"), dict):
                b["profile"][p.field] = new
    else:
        section = doc.setdefault(p.section, {})
        if new is None:
            section.pop(p.field, None)
        else:
            section[p.field] = new
    return doc


def apply_live(runner: MissionRunner, mission: Mission) -> None:
    """Give a flying run the retuned mission; called by the run's worker between control
    updates. The triggers are read every update; the behaviour flying retunes its yo cycle
    at once (in the same phase), queued ones take their new specs when they start."""
    runner.resolved.mission = runner.resolved.mission.model_copy(
        update={"surfacing": mission.surfacing}
    )
    behaviours = mission.behaviours
    first = len(behaviours) - len(runner.queue)
    for i, b in enumerate(runner.queue):
        new = behaviours[first + i]
        if not hasattr(b, "spec") or type(new) is not type(b.spec):
            continue
        if b is runner.active and hasattr(b, "retune"):
            b.retune(runner.ctx, new)
        elif b is not runner.active:
            b.spec = new


def param_message(name: str, v: float, index: int, count: int) -> Any:
    return m.MAVLink_param_value_message(name.encode(), v, REAL32, count, index)

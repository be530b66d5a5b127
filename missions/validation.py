"""Loading and validating missions: every rejection names the field path, the value, the reason.

``load_mission`` checks the document against the schema; ``resolve`` checks it against the
vehicle and the environment (ratings, seabed, what the vehicle can fly) and returns the mission
in local coordinates, ready to plan or fly.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import ValidationError

import sim_core
from sim_core import Vehicle
from sim_core.documents import parse_document
from sim_core.errors import GlideStationError, field_path, jsonable

from .geodesy import LocalFrame
from .schema import Dock, Goto, Hover, Mission, Point, Spiral, Yo, YoProfile
from .steady_cache import SteadyCache, Unsolved


@dataclass(frozen=True)
class Issue:
    path: str
    value: Any
    reason: str

    def as_dict(self) -> dict[str, Any]:
        return {"path": self.path, "value": jsonable(self.value), "reason": self.reason}


class MissionError(GlideStationError):
    """A mission that does not validate; ``issues`` lists every problem found."""

    def __init__(self, issues: list[Issue]) -> None:
        self.issues = issues
        first = issues[0]
        more = f" (and {len(issues) - 1} more)" if len(issues) > 1 else ""
        super().__init__(first.path, first.value, first.reason + more)


# discriminator tags of the mission schema's unions (behaviours, density models)
_TAGS = frozenset({"yo", "goto", "spiral", "hover", "surface", "dock", "constant", "teos10"})


EnvironmentLookup = Callable[[str], Mapping[str, Any] | None]


def _named_environment(name: str, lookup: EnvironmentLookup | None) -> Mapping[str, Any]:
    """The document of the environment a mission names: one of ``lookup``'s, or a site."""
    doc = lookup(name) if lookup is not None else None
    if doc is not None:
        return doc
    if name in sim_core.sites():
        return sim_core.site_document(name)
    known = ", ".join(sim_core.sites())
    reason = f"no such environment; bundled sites are {known}, or a stored environment's name"
    raise MissionError([Issue("environment", name, reason)])


def parse_mission(doc: Any, environments: EnvironmentLookup | None = None) -> Mission:
    """Validate a mission document (parsed YAML/JSON) against the schema.

    An ``environment`` given by name is replaced by that environment's document (from
    ``environments``, else a bundled site), so the mission carries the water it flies in.
    """
    if not isinstance(doc, Mapping):
        raise MissionError([Issue("(mission)", type(doc).__name__, "a mission is a mapping")])
    if isinstance(doc.get("environment"), str):
        doc = {**doc, "environment": _named_environment(doc["environment"], environments)}
    try:
        return Mission.model_validate(doc)
    except ValidationError as e:
        issues = []
        for err in e.errors():
            reason = err["msg"].removeprefix("Value error, ")
            value = err.get("input")
            if isinstance(value, Mapping):  # a check across fields: show the fields it names
                value = {k: v for k, v in value.items() if k in reason} or None
            issues.append(Issue(field_path(tuple(err["loc"]), _TAGS, "(mission)"), value, reason))
        raise MissionError(issues) from None


def load_mission(path: str | Path) -> Mission:
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as e:
        raise MissionError([Issue("mission", str(path), f"cannot read: {e.strerror}")]) from None
    try:
        doc = parse_document(text, p.name, json_only=p.suffix == ".json")
    except GlideStationError as e:
        where = "(mission)" if e.field == "(file)" else e.field.replace("(file)", "(mission)")
        raise MissionError([Issue(where, e.value, e.message)]) from None
    return parse_mission(doc)


@dataclass
class ResolvedMission:
    """A validated mission in local coordinates with its vehicle loaded."""

    mission: Mission
    vehicle: Vehicle
    frame: LocalFrame
    environment: sim_core.Environment
    start_ne: tuple[float, float]
    max_depth_m: float
    waypoints: dict[int, list[tuple[float, float]]] = field(default_factory=dict)
    stations: dict[int, tuple[float, float]] = field(default_factory=dict)

    def local(self, p: Point) -> tuple[float, float]:
        if p.north_m is not None and p.east_m is not None:
            return (p.north_m, p.east_m)
        return self.frame.to_local(p.lat_deg, p.lon_deg)  # type: ignore[arg-type]


def _glide_feasible(
    vehicle: Vehicle, env: sim_core.Environment, profile: YoProfile, path: str, steady: SteadyCache
) -> list[Issue]:
    """Can the vehicle hold the profile's pitches on its buoyancy? (steady-glide solver)"""
    issues = []
    lo, hi = vehicle.net_buoyancy_range_kg(env.surface_density)
    b = profile.net_buoyancy_kg if profile.net_buoyancy_kg is not None else 0.5 * min(-lo, hi)
    if b > min(-lo, hi) + 1e-9:
        issues.append(
            Issue(
                f"{path}.net_buoyancy_kg", b, f"beyond the engine's range [{lo:.3f}, {hi:.3f}] kg"
            )
        )
        return issues
    water, still = steady.still_water(env)
    for name, pitch, sign in (
        ("dive_pitch_deg", profile.dive_pitch_deg, -1.0),
        ("climb_pitch_deg", profile.climb_pitch_deg, 1.0),
    ):
        pitch_rad, buoyancy = sign * math.radians(pitch), sign * b
        try:
            steady.get(
                vehicle, water, ("glide", pitch_rad, buoyancy),
                lambda p=pitch_rad, nb=buoyancy: sim_core.steady_glide(
                    vehicle, pitch_rad=p, net_buoyancy_kg=nb, environment=still
                ),
            )  # fmt: skip
        except Unsolved as e:
            issues.append(
                Issue(f"{path}.{name}", pitch, f"beyond what {vehicle.name} can hold: {e.reason}")
            )
    return issues


def resolve(
    mission: Mission, vehicle: Vehicle | None = None, steady: SteadyCache | None = None
) -> ResolvedMission:
    """Check the mission against its vehicle and environment; every problem is reported.

    ``vehicle`` flies instead of the one the mission names (a variant built from a document,
    as ensembles and sweeps do); ``steady`` keeps the steady glides it solves (see
    ``SteadyCache``).
    """
    steady = steady if steady is not None else SteadyCache()
    if vehicle is None:
        try:
            vehicle = sim_core.load_vehicle(mission.vehicle)
        except GlideStationError as e:
            raise MissionError([Issue("vehicle", mission.vehicle, e.message)]) from None
    env = mission.environment
    frame = LocalFrame(mission.origin.lat_deg, mission.origin.lon_deg)
    rating = vehicle.spec.limits.max_depth_m.value
    issues: list[Issue] = []
    max_depth = mission.safety.max_depth_m or rating
    if max_depth > rating:
        issues.append(
            Issue(
                "safety.max_depth_m", max_depth, f"deeper than {vehicle.name}'s rating {rating} m"
            )
        )
    bathy = env.bathymetry
    propelled = bool(vehicle.propulsion_thrusters())
    resolved = ResolvedMission(mission, vehicle, frame, env, (0.0, 0.0), min(max_depth, rating))
    if mission.start.position is not None:
        resolved.start_ne = resolved.local(mission.start.position)

    def check_depth(path: str, depth: float) -> None:
        if depth > rating:
            issues.append(Issue(path, depth, f"deeper than {vehicle.name}'s rating {rating} m"))
        elif depth > max_depth:
            issues.append(Issue(path, depth, f"deeper than safety.max_depth_m {max_depth} m"))

    def check_point(path: str, ne: tuple[float, float], depth: float | None) -> None:
        if bathy is None:
            return
        if not bathy.contains(*ne):
            issues.append(
                Issue(path, [round(ne[0], 1), round(ne[1], 1)], "outside the bathymetry grid")
            )
            return
        if depth is not None and depth >= bathy.depth_at(*ne):
            issues.append(
                Issue(path, depth, f"below the seabed there ({bathy.depth_at(*ne):.1f} m)")
            )

    for i, b in enumerate(mission.behaviours):
        path = f"behaviours[{i}]"
        if isinstance(b, Yo | Goto) and b.profile is not None:
            check_depth(f"{path}.profile.bottom_depth_m", b.profile.bottom_depth_m)
            issues.extend(_glide_feasible(vehicle, env, b.profile, f"{path}.profile", steady))
        if isinstance(b, Goto):
            if b.leg_mode != "glide" and not propelled:
                issues.append(
                    Issue(
                        f"{path}.leg_mode", b.leg_mode, f"{vehicle.name} has no propulsion thruster"
                    )
                )
            if b.depth_m is not None:
                check_depth(f"{path}.depth_m", b.depth_m)
            wps = []
            for j, wp in enumerate(b.waypoints):
                ne = resolved.local(wp)
                wps.append(ne)
                check_point(
                    f"{path}.waypoints[{j}]", ne, b.depth_m if b.leg_mode != "glide" else None
                )
            resolved.waypoints[i] = wps
        elif isinstance(b, Spiral):
            check_depth(f"{path}.target_depth_m", b.target_depth_m)
        elif isinstance(b, Hover):
            check_depth(f"{path}.depth_m", b.depth_m)
        elif isinstance(b, Dock):
            if not propelled:
                issues.append(
                    Issue(f"{path}", "dock", f"{vehicle.name} has no propulsion to dock with")
                )
            check_depth(f"{path}.station.depth_m", b.station.depth_m)
            ne = resolved.local(b.station.position)
            check_point(f"{path}.station.position", ne, b.station.depth_m)
            resolved.stations[i] = ne
    if issues:
        raise MissionError(issues)
    return resolved


def validate_document(doc: Any) -> ResolvedMission:
    """Schema and semantic validation in one call."""
    return resolve(parse_mission(doc))

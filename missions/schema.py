"""The mission file: a versioned pydantic schema (``glidestation schema mission`` exports it).

A mission is a geodetic origin, a vehicle, an environment and an ordered list of behaviours,
each with its own parameters and end conditions, plus the surfacing triggers and the safety
limits that hold for the whole mission. Angles are degrees and speeds m/s at this edge
(named so); the mission layer converts to SI radians inside.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, field_validator, model_validator

from sim_core import Environment

SCHEMA_ID = "glidestation.mission/1"
MAX_BEHAVIOURS = 1000
MAX_WAYPOINTS = 10000

Finite = Annotated[float, Field(allow_inf_nan=False)]
Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0, allow_inf_nan=False)]
Depth = Annotated[float, Field(ge=0, allow_inf_nan=False, description="m, positive down")]
Latitude = Annotated[float, Field(ge=-90, le=90, allow_inf_nan=False)]
Longitude = Annotated[float, Field(ge=-180, le=360, allow_inf_nan=False)]
PitchDeg = Annotated[float, Field(gt=0, lt=90, allow_inf_nan=False, description="magnitude")]
HeadingDeg = Annotated[float, Field(ge=-360, le=360, allow_inf_nan=False)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class GeoOrigin(_Strict):
    """Origin of the local tangent plane (north, east, down) the mission is flown in."""

    lat_deg: Latitude
    lon_deg: Longitude


class Point(_Strict):
    """A horizontal position: geodetic (lat/lon) or local (north/east from the origin)."""

    lat_deg: Latitude | None = None
    lon_deg: Longitude | None = None
    north_m: Finite | None = None
    east_m: Finite | None = None
    name: str | None = None

    @model_validator(mode="after")
    def _one_form(self) -> Point:
        geo = self.lat_deg is not None or self.lon_deg is not None
        local = self.north_m is not None or self.east_m is not None
        if geo == local:
            raise ValueError("give lat_deg and lon_deg, or north_m and east_m")
        if geo and (self.lat_deg is None or self.lon_deg is None):
            raise ValueError("a geodetic point needs both lat_deg and lon_deg")
        if local and (self.north_m is None or self.east_m is None):
            raise ValueError("a local point needs both north_m and east_m")
        return self


class YoProfile(_Strict):
    """A sawtooth between a top and a bottom (depth limits and/or altitude above the seabed)."""

    top_depth_m: Depth = 5.0
    bottom_depth_m: Depth
    min_altitude_m: Positive | None = Field(
        default=None, description="climb early when the altimeter reads less than this"
    )
    dive_pitch_deg: PitchDeg = 26.0
    climb_pitch_deg: PitchDeg = 26.0
    net_buoyancy_kg: Positive | None = Field(
        default=None, description="magnitude either way; default: half the engine's range"
    )
    anticipate_lag: bool = Field(
        default=True,
        description="turn early by the depth covered while the buoyancy engine swings "
        "through neutral (at most half the band); off: turn at the limits themselves",
    )
    hold_buoyancy_until_pitch_deg: NonNegative | None = Field(
        default=None,
        description="at an inflection keep the old buoyancy until the pitch has come round "
        "past this (RHUG sea trial: −5°); none: buoyancy and pitch change together",
    )

    @field_validator("bottom_depth_m")
    @classmethod
    def _band(cls, bottom: float, info: ValidationInfo) -> float:
        top = info.data.get("top_depth_m")
        if top is not None and bottom <= top:
            raise ValueError(f"must be deeper than top_depth_m {top} (inverted depth band)")
        return bottom


class Yo(_Strict):
    """Yo-yo in place along a heading, a number of times."""

    type: Literal["yo"]
    profile: YoProfile
    count: Annotated[int, Field(ge=1, le=100000)] = 1
    heading_deg: HeadingDeg | None = Field(default=None, description="default: current heading")


class Goto(_Strict):
    """Fly a waypoint list; glide legs yo-yo on the profile, propelled legs hold a depth."""

    type: Literal["goto"]
    waypoints: list[Point] = Field(min_length=1, max_length=MAX_WAYPOINTS)
    capture_radius_m: Positive = 30.0
    leg_mode: Literal["glide", "propelled", "hybrid"] = "glide"
    profile: YoProfile | None = Field(default=None, description="glide legs: the yo-yo")
    speed_mps: Positive | None = Field(default=None, description="propelled legs")
    depth_m: Depth | None = Field(default=None, description="propelled legs")
    current_correction: bool = Field(
        default=True, description="crab into the estimated depth-averaged current"
    )

    @model_validator(mode="after")
    def _mode_needs(self) -> Goto:
        if self.leg_mode in ("glide", "hybrid") and self.profile is None:
            raise ValueError(f"leg_mode {self.leg_mode!r} needs a yo profile")
        if self.leg_mode in ("propelled", "hybrid") and (
            self.speed_mps is None or self.depth_m is None
        ):
            raise ValueError(f"leg_mode {self.leg_mode!r} needs speed_mps and depth_m")
        return self


class Spiral(_Strict):
    """Descending or ascending spiral (THAUV stages 2 and 4) to a target depth."""

    type: Literal["spiral"]
    target_depth_m: Depth
    direction: Literal["port", "starboard"] = "starboard"
    net_buoyancy_kg: Positive | None = None
    pitch_deg: PitchDeg = 20.0
    roll_mass_deg: Annotated[float, Field(gt=0, le=90)] | None = Field(
        default=None, description="rotation of the roll mass; default: half its travel"
    )
    differential_thrust_n: NonNegative = Field(
        default=0.0, description="thrust on the outer thruster of a pair to tighten the turn"
    )


class Hover(_Strict):
    """Hold depth (and position) for a duration: sampling at depth (eFolaga)."""

    type: Literal["hover"]
    depth_m: Depth
    duration_s: Positive
    depth_tolerance_m: Positive = 0.5


class Surface(_Strict):
    """Come up, hold at the surface for a GPS fix and communications."""

    type: Literal["surface"]
    gps_fix_s: NonNegative = 60.0
    comms_s: NonNegative = 120.0


class DockGates(_Strict):
    """Range gates of the staged approach (MBARI LRAUV docking uses 650 m / 40 m / 4 m)."""

    terminal_homing_m: Positive = 650.0
    final_approach_m: Positive = 40.0
    heading_freeze_m: Positive = 4.0

    @model_validator(mode="after")
    def _ordered(self) -> DockGates:
        if not self.terminal_homing_m > self.final_approach_m > self.heading_freeze_m:
            raise ValueError(
                "gates must shrink: terminal_homing_m > final_approach_m > heading_freeze_m"
            )
        return self


class Usbl(_Strict):
    """Range/bearing fixes of the station as a USBL gives them."""

    range_noise_m: NonNegative = 0.5
    bearing_noise_deg: NonNegative = 1.0
    rate_hz: Positive = 1.0
    median_window: Annotated[int, Field(ge=1, le=51)] = 5
    max_range_m: Positive = 1000.0


class Station(_Strict):
    position: Point
    depth_m: Depth
    heading_deg: HeadingDeg = Field(description="the dock axis: direction the vehicle enters")


class Dock(_Strict):
    """Dock with an underwater station in propelled (AUV) mode (Zhejiang docking glider)."""

    type: Literal["dock"]
    station: Station
    gates: DockGates = DockGates()
    usbl: Usbl = Usbl()
    approach_speed_mps: Positive = 0.5
    final_speed_mps: Positive = 0.3
    capture_cone_half_angle_deg: Annotated[float, Field(gt=0, lt=90)] = 20.0
    cross_track_limit_m: Positive = 0.5
    retries: Annotated[int, Field(ge=0, le=20)] = 3
    backoff_m: Positive = 30.0
    recharge_power_w: NonNegative = 200.0
    recharge_s: NonNegative = 3600.0
    upload_s: NonNegative = 600.0


Behaviour = Annotated[Yo | Goto | Spiral | Hover | Surface | Dock, Field(discriminator="type")]


class SurfacingTriggers(_Strict):
    every_yos: Annotated[int, Field(ge=1)] | None = None
    every_s: Positive | None = None
    at_waypoints: bool = False
    gps_fix_s: NonNegative = 60.0
    comms_s: NonNegative = 120.0


class Fault(_Strict):
    """A fault injected at a time, to exercise the abort logic."""

    t_s: NonNegative
    kind: Literal["leak", "stuck_pump", "actuator_fault"]


class Safety(_Strict):
    max_depth_m: Positive | None = Field(default=None, description="default: vehicle rating")
    min_altitude_m: Positive = 3.0
    timeout_s: Positive | None = None
    battery_reserve: Annotated[float, Field(ge=0, lt=1)] = 0.1
    no_progress_s: Positive = 3600.0
    faults: list[Fault] = Field(default=[], max_length=100)


class Start(_Strict):
    position: Point | None = Field(default=None, description="default: the origin")
    depth_m: Depth = 0.0
    heading_deg: HeadingDeg = 0.0


def _environment_or_name(schema: dict[str, Any]) -> None:
    """In the JSON Schema, ``environment`` is a document or a name (see ``parse_mission``)."""
    ref = schema.pop("$ref", None) or schema.pop("allOf")[0]["$ref"]
    schema["anyOf"] = [{"$ref": ref}, {"type": "string", "minLength": 1}]


class Mission(_Strict):
    schema_: Literal["glidestation.mission/1"] = Field(alias="schema", default=SCHEMA_ID)
    name: str = Field(min_length=1, max_length=200)
    vehicle: str = Field(description="preset name or vehicle file")
    origin: GeoOrigin
    start: Start = Start()
    environment: Environment = Field(
        default_factory=Environment,
        description="the water, currents and seabed; or the name of a bundled site or stored "
        "environment, replaced by its document when the mission is loaded",
        json_schema_extra=_environment_or_name,
    )
    behaviours: list[Behaviour] = Field(min_length=1, max_length=MAX_BEHAVIOURS)
    surfacing: SurfacingTriggers = SurfacingTriggers()
    safety: Safety = Safety()
    seed: Annotated[int, Field(ge=0)] = 0

    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)

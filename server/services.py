"""What the routes ask of the mission layer and sim_core, in the API's terms.

No physics here: validation, planning, steady states and the file formats are the lower
layers'; this module picks the vehicle a document names (a preset or a stored custom vehicle),
converts degrees at the edge and turns the lower layers' errors into problem details.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
import threading
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from functools import cache
from pathlib import Path
from typing import Any

import sim_core
from missions.formats import (
    mission_from_qgc_plan,
    mission_from_wpl,
    mission_to_qgc_plan,
    mission_to_wpl,
)
from missions.planner import check_fits, plan_mission
from missions.schema import SCHEMA_ID, Mission
from missions.steady_cache import SteadyCache
from missions.validation import (
    EnvironmentLookup,
    Issue,
    MissionError,
    ResolvedMission,
    parse_mission,
    resolve,
)
from sim_core import Environment, Vehicle
from sim_core.errors import NESTED_TOO_DEEPLY, GlideStationError, SimulationError, VehicleError
from sim_core.vehicle import read_vehicle_document

from .nesting import json_too_deep
from .problems import (
    CONFLICT,
    INVALID,
    INVALID_VEHICLE,
    NO_STEADY_STATE,
    ApiProblem,
    input_problem,
    mission_problem,
)
from .schemas import SteadyGlideRequest, SteadySpiralRequest

MAX_VEHICLE_NAME = 100

# a custom vehicle's document by name, or None: the routes look it up in the database
CustomLookup = Callable[[str], Mapping[str, Any] | None]
# steady states of every validation and plan the server makes: the planner page asks again on
# each edit, and one mission's legs ask the same pitches over and over
STEADY = SteadyCache()


@cache
def presets() -> tuple[str, ...]:
    return tuple(sim_core.list_vehicles())


@cache
def preset(name: str) -> Vehicle:
    """Preset vehicles ship with the package and do not change while the server runs."""
    return sim_core.load_vehicle(name)


@cache
def preset_document(name: str) -> dict[str, Any]:
    return read_vehicle_document(name)


# vehicles ------------------------------------------------------------------------------------
@contextmanager
def _document_file(doc: Mapping[str, Any], scratch: Path) -> Iterator[Path]:
    """A vehicle document as a file, for the loaders that read vehicles from files."""
    scratch.mkdir(mode=0o700, parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(suffix=".json", dir=scratch)
    path = Path(name)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            json.dump(doc, f)
        yield path
    finally:
        path.unlink(missing_ok=True)


def _merged_document(doc: Mapping[str, Any], scratch: Path) -> Any:
    """The document with ``extends`` resolved; only presets may be extended, so a document
    cannot make the server read a file of its choosing."""
    if "extends" not in doc:
        return dict(doc)
    base = doc["extends"]
    if base not in presets():
        raise VehicleError(
            "extends", base, f"a custom vehicle extends a preset: {', '.join(presets())}"
        )
    with _document_file(doc, scratch) as path:
        return read_vehicle_document(path)


class VehicleCatalogue:
    """Presets and custom vehicles built from their documents, kept by content."""

    def __init__(self, scratch: Path, size: int = 64) -> None:
        self.scratch = scratch
        self.size = size
        self._built: dict[str, Vehicle] = {}
        self._lock = threading.Lock()  # routes run on the server's worker threads

    def build(self, doc: Any) -> Vehicle:
        """Validate a custom vehicle document; raises a 422 problem naming the field."""
        if not isinstance(doc, Mapping):
            raise input_problem(
                VehicleError("(vehicle)", type(doc).__name__, "a vehicle document is a mapping"),
                "Invalid vehicle", INVALID_VEHICLE,
            )  # fmt: skip
        key = json.dumps(doc, sort_keys=True)
        with self._lock:
            found = self._built.get(key)
        if found is not None:
            return found
        try:
            merged = _merged_document(doc, self.scratch)
            vehicle = Vehicle(sim_core.parse_vehicle(merged, str(doc.get("name", "vehicle"))))
        except GlideStationError as e:
            raise input_problem(e, "Invalid vehicle", INVALID_VEHICLE) from None
        if len(vehicle.name) > MAX_VEHICLE_NAME:
            raise input_problem(
                VehicleError("name", vehicle.name, f"at most {MAX_VEHICLE_NAME} characters"),
                "Invalid vehicle", INVALID_VEHICLE,
            )  # fmt: skip
        with self._lock:
            if len(self._built) >= self.size:  # the oldest goes first
                self._built.pop(next(iter(self._built)))
            self._built[key] = vehicle
        return vehicle

    def check_new_name(self, vehicle: Vehicle) -> None:
        if vehicle.name in presets():
            raise ApiProblem(
                409, f"{vehicle.name!r} is a preset; give the custom vehicle another name",
                type_=CONFLICT,
            )  # fmt: skip

    @contextmanager
    def file_for(self, doc: Mapping[str, Any]) -> Iterator[Path]:
        """A custom vehicle as a self-contained file (``extends`` resolved)."""
        with _document_file(_merged_document(doc, self.scratch), self.scratch) as path:
            yield path


def describe(vehicle: Vehicle, kind: str) -> dict[str, Any]:
    d = vehicle.describe()
    return {**{k: d[k] for k in ("name", "title", "actuators")}, "kind": kind,
            "length_m": float(d["length_m"]), "mass_kg": float(d["mass_kg"]),
            "max_depth_m": float(d["max_depth_m"])}  # fmt: skip


def detail(vehicle: Vehicle, kind: str, document: Mapping[str, Any]) -> dict[str, Any]:
    return {
        **describe(vehicle, kind),
        "spec": vehicle.spec.model_dump(mode="json", by_alias=True),
        "document": dict(document),
    }


# steady states -------------------------------------------------------------------------------
def _environment(density: float | None) -> Environment:
    return Environment.constant(density) if density is not None else Environment()


def finite(obj: Any) -> Any:
    """JSON has no infinity: a turn radius of a straight glide is null."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, Mapping):
        return {k: finite(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [finite(v) for v in obj]
    return obj


# the solvers' own names for what the API takes in degrees
_EDGE_NAMES = {"glide_angle_rad": "glide_angle_deg", "pitch_rad": "pitch_deg"}


def _solver_problem(e: GlideStationError | SimulationError, roll_name: str = "") -> ApiProblem:
    if isinstance(e, SimulationError):
        return ApiProblem(422, e.reason, type_=NO_STEADY_STATE, title="No steady state")
    field, value = e.field, e.value
    if field in _EDGE_NAMES and isinstance(value, int | float):
        field, value = _EDGE_NAMES[field], math.degrees(value)
    elif field == "moving_mass_roll" and roll_name:
        field = roll_name
    return input_problem(GlideStationError(field, value, e.message))


def steady_glide(vehicle: Vehicle, req: SteadyGlideRequest) -> dict[str, Any]:
    kw: dict[str, float] = {}
    if req.glide_angle_deg is not None:
        kw["glide_angle_rad"] = math.radians(req.glide_angle_deg)
    if req.pitch_deg is not None:
        kw["pitch_rad"] = math.radians(req.pitch_deg)
    for name in ("speed_mps", "net_buoyancy_kg", "moving_mass_x_m"):
        if getattr(req, name) is not None:
            kw[name] = getattr(req, name)
    try:
        g = sim_core.steady_glide(vehicle, environment=_environment(req.water_density_kgm3), **kw)
    except (GlideStationError, SimulationError) as e:
        raise _solver_problem(e) from None
    return finite(g.as_dict())


def steady_spiral(vehicle: Vehicle, req: SteadySpiralRequest) -> dict[str, Any]:
    if req.moving_mass_roll_deg is not None:
        roll, roll_name = math.radians(req.moving_mass_roll_deg), "moving_mass_roll_deg"
    else:
        roll, roll_name = float(req.moving_mass_y_m or 0.0), "moving_mass_y_m"
    try:
        s = sim_core.steady_spiral(
            vehicle, net_buoyancy_kg=req.net_buoyancy_kg, moving_mass_x_m=req.moving_mass_x_m,
            moving_mass_roll=roll, environment=_environment(req.water_density_kgm3),
        )  # fmt: skip
    except (GlideStationError, SimulationError) as e:
        raise _solver_problem(e, roll_name) from None
    return finite(s.as_dict())


# missions ------------------------------------------------------------------------------------
def mission_document(mission: Mission) -> dict[str, Any]:
    """The stored form: what was given, in the schema's types."""
    doc = mission.model_dump(mode="json", by_alias=True, exclude_unset=True)
    return {"schema": SCHEMA_ID, **doc}


def _unknown_vehicle(name: str) -> MissionError:
    reason = f"no such vehicle; presets are {', '.join(presets())}, or a custom vehicle's name"
    return MissionError([Issue("vehicle", name, reason)])


def parse(doc: Any, custom: CustomLookup, environments: EnvironmentLookup | None = None) -> Mission:
    """A mission document checked against the schema and naming a vehicle the server has.

    Only vehicle names are taken, never paths: a document must not make the server read
    files. An environment given by name (a stored one from ``environments``, or a bundled
    site) is copied into the mission, so a run does not change when that environment does.
    """
    try:
        mission = parse_mission(doc, environments)
        if mission.vehicle not in presets() and custom(mission.vehicle) is None:
            raise _unknown_vehicle(mission.vehicle)
    except MissionError as e:
        raise mission_problem(e) from None
    return mission


def _resolve(
    mission: Mission, custom: CustomLookup, catalogue: VehicleCatalogue
) -> ResolvedMission:
    if mission.vehicle in presets():
        return resolve(mission, steady=STEADY)
    doc = custom(mission.vehicle)
    if doc is None:
        raise _unknown_vehicle(mission.vehicle)
    with catalogue.file_for(doc) as path:
        try:
            resolved = resolve(mission.model_copy(update={"vehicle": str(path)}), steady=STEADY)
        except MissionError as e:
            issues = [
                Issue(i.path, mission.vehicle, i.reason) if i.path == "vehicle" else i
                for i in e.issues
            ]
            raise MissionError(issues) from None
    resolved.mission = mission
    return resolved


def checked(
    doc: Any,
    custom: CustomLookup,
    catalogue: VehicleCatalogue,
    environments: EnvironmentLookup | None = None,
) -> tuple[ResolvedMission, Any]:
    """The resolved mission and its plan once schema, vehicle, environment and predictions
    (battery, limits) all pass: 422 on any."""
    mission = parse(doc, custom, environments)
    try:
        resolved = _resolve(mission, custom, catalogue)
        plan = check_fits(resolved, cache=STEADY)
    except MissionError as e:
        raise mission_problem(e) from None
    except VehicleError as e:  # a stored custom vehicle that a newer version rejects
        raise input_problem(e, "Invalid vehicle", INVALID_VEHICLE) from None
    return resolved, plan


def validate(
    doc: Any,
    custom: CustomLookup,
    catalogue: VehicleCatalogue,
    environments: EnvironmentLookup | None = None,
) -> dict[str, Any]:
    """Schema, vehicle and environment, then the predictions (battery, limits): 422 on any."""
    resolved, plan = checked(doc, custom, catalogue, environments)
    mission = resolved.mission
    return finite(
        {
            "valid": True,
            "name": mission.name,
            "vehicle": resolved.vehicle.name,
            "behaviours": [b.type for b in mission.behaviours],
            "max_depth_m": resolved.max_depth_m,
            "duration_s": plan.duration_s,
            "energy_used_j": plan.energy.total,
            "battery_end_fraction": plan.battery_end_fraction,
            "warnings": list(plan.warnings),
        }
    )


def plan(
    doc: Any,
    custom: CustomLookup,
    catalogue: VehicleCatalogue,
    environments: EnvironmentLookup | None = None,
) -> dict[str, Any]:
    """The planner's predictions; a mission that does not fit is a plan with its reasons."""
    mission = parse(doc, custom, environments)
    try:
        resolved = _resolve(mission, custom, catalogue)
    except MissionError as e:
        raise mission_problem(e) from None
    except VehicleError as e:
        raise input_problem(e, "Invalid vehicle", INVALID_VEHICLE) from None
    return finite(plan_mission(resolved, cache=STEADY).as_dict())


EXPORT_TYPES = {
    "qgc-plan": ("application/json", ".plan"),
    "wpl": ("text/plain; charset=utf-8", ".waypoints"),
    "json": ("application/json", ".json"),
}


def export(doc: Mapping[str, Any], fmt: str) -> tuple[str, str, str]:
    """Text, media type and file suffix of a stored mission in a format."""
    try:
        mission = parse_mission(doc)
    except MissionError as e:
        raise mission_problem(e, "Stored mission no longer validates") from None
    media, suffix = EXPORT_TYPES[fmt]
    if fmt == "qgc-plan":
        text = json.dumps(mission_to_qgc_plan(mission), indent=2)
    elif fmt == "wpl":
        text = mission_to_wpl(mission)
    else:
        text = json.dumps(dict(doc), indent=2)
    return text, media, suffix


def import_document(
    body: bytes, fmt: str, vehicle: str | None, name: str | None, custom: CustomLookup
) -> Mission:
    """A mission out of a QGC plan, a WPL file or a mission JSON document."""
    try:
        text = body.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise ApiProblem(
            422, f"the file is not UTF-8 text (byte {e.start})", type_=INVALID,
            title="Invalid file",
        ) from None  # fmt: skip
    if fmt != "json" and not vehicle:
        raise ApiProblem(
            422, f"a {fmt} file names no vehicle: give ?vehicle=", type_=INVALID,
            title="Invalid request", issues=[{"path": "query.vehicle", "value": None,
                                              "reason": "required for this format"}],
        )  # fmt: skip
    deep = None if fmt == "wpl" else json_too_deep(body)
    try:
        if deep is not None:
            raise MissionError([Issue(deep, None, NESTED_TOO_DEEPLY)])
        if fmt == "qgc-plan":
            mission = mission_from_qgc_plan(text, vehicle or "", name)
        elif fmt == "wpl":
            mission = mission_from_wpl(text, vehicle or "", name)
        else:
            try:
                doc = json.loads(text)
            except json.JSONDecodeError as e:
                raise MissionError([Issue("(mission)", text[:40], f"not JSON: {e}")]) from None
            if isinstance(doc, dict):
                doc.update({k: v for k, v in (("vehicle", vehicle), ("name", name)) if v})
            mission = parse_mission(doc)
    except MissionError as e:
        raise mission_problem(e, "Invalid mission file") from None
    return parse(mission_document(mission), custom)

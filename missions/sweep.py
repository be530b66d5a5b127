"""Parameter sweeps: a grid or a list over vehicle, mission and operating parameters.

A sweep spec (YAML/JSON, ``glidestation.sweep/1``) names what to evaluate at each point —
``steady_glide``, ``steady_spiral``, ``simulate`` (held commands for ``duration_s``),
``mission`` (fly it) or ``plan`` (predict it) — the parameters and the outputs to keep.

A parameter is one of:

- ``vehicle``: the base vehicle (a preset name or a vehicle file);
- ``vehicle.<path>``: a number in the vehicle document, e.g. ``vehicle.hull.mass_kg`` or
  ``vehicle.control_surfaces[elevators].coefficients.lift`` (``[name]`` picks a named item of a
  list, ``[2]`` an index; a ``{value, source}`` number gets its value set);
- ``mission.<path>``: a field of the mission document, e.g.
  ``mission.behaviours[0].profile.dive_pitch_deg``;
- an operating value of the evaluation (``OPERATING``): ``pitch_deg``, ``net_buoyancy_kg``,
  ``buoyancy_volume_l`` (displaced-volume change, converted to net buoyancy with the water
  density), ``moving_mass_roll_deg``, ``elevator_deg``, … (signed: negative pitch and buoyancy
  dive).

``sweep_points(spec)`` lists the points; ``evaluate_point(plan, index, point)`` is the pure
function one point runs (documents in, numbers out).
"""

from __future__ import annotations

import copy
import csv
import io
import itertools
import math
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

import sim_core
from sim_core import Controls, Environment, InitialState, Vehicle, parse_vehicle
from sim_core.documents import parse_document
from sim_core.errors import GlideStationError, SimulationError, field_path
from sim_core.simulation import summarize
from sim_core.vehicle import read_vehicle_document

from .planner import plan_mission
from .runner import MissionRunner
from .validation import parse_mission, resolve

SCHEMA_ID = "glidestation.sweep/1"
MAX_POINTS = 100_000
Evaluation = Literal["steady_glide", "steady_spiral", "simulate", "mission", "plan"]

_HELD = {"elevator_deg", "rudder_deg", "thrust_n", "thruster_angle_deg"}
_WATER = {"water_density_kgm3", "depth_m"}
_BUOYANCY = {"net_buoyancy_kg", "buoyancy_volume_l"}
OPERATING: dict[str, set[str]] = {
    "steady_glide": {"pitch_deg", "glide_angle_deg", "speed_mps", "moving_mass_x_m"},
    "steady_spiral": {"pitch_deg", "moving_mass_x_m", "moving_mass_roll_deg", "moving_mass_y_m"},
    "simulate": {
        "moving_mass_x_m",
        "moving_mass_y_m",
        "moving_mass_roll_deg",
        "duration_s",
        "dt_s",
    },
    "mission": set(),
    "plan": set(),
}
for _name in ("steady_glide", "steady_spiral", "simulate"):
    OPERATING[_name] |= _BUOYANCY | _HELD | _WATER
_GLIDE_OUT = {
    "alpha_deg", "pitch_deg", "glide_angle_deg", "speed_mps", "horizontal_speed_mps",
    "vertical_speed_mps", "net_buoyancy_kg", "moving_mass_x_m",
}  # fmt: skip
OUTPUTS: dict[str, set[str] | None] = {
    "steady_glide": _GLIDE_OUT,
    "steady_spiral": _GLIDE_OUT | {"roll_deg", "sideslip_deg", "turn_rate_dps", "turn_radius_m"},
    "simulate": None,  # the trajectory summary's keys; checked when evaluated
    "mission": None,
    "plan": None,
}


class PlotSpec(BaseModel):
    """A PNG figure: one panel per ``y`` output against ``x``, a line per ``series`` value."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    file: str = Field(pattern=r"^[A-Za-z0-9_.-]+\.png$")
    x: str
    y: list[str] = Field(min_length=1, max_length=8)
    series: str | None = None
    title: str | None = None
    labels: dict[str, str] = Field(default={}, description="axis/legend label per name")


class SweepSpec(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)
    schema_: Literal["glidestation.sweep/1"] = Field(alias="schema", default=SCHEMA_ID)
    name: str = Field(min_length=1, max_length=200)
    title: str = ""
    evaluate: Evaluation
    vehicle: str | None = Field(default=None, description="base vehicle: preset or file")
    mission: str | dict[str, Any] | None = Field(
        default=None, description="mission/plan evaluations: a mission file or document"
    )
    fixed: dict[str, Any] = Field(default={}, description="parameters held at every point")
    grid: dict[str, list[Any]] = Field(default={}, description="every combination")
    points: list[dict[str, Any]] = Field(default=[], description="listed points (× the grid)")
    outputs: list[str] = Field(min_length=1, max_length=50)
    plots: list[PlotSpec] = Field(default=[], max_length=20)

    @model_validator(mode="after")
    def _check(self) -> SweepSpec:
        names = set(self.fixed) | set(self.grid) | {k for p in self.points for k in p}
        for name in sorted(names):
            try:
                check_parameter(self.evaluate, name)
            except ValueError as e:
                raise SweepError(self._where(name), name, str(e)) from None
        for name, values in self.grid.items():
            if not values:
                raise SweepError(f"grid.{name}", values, f"grid.{name}: needs at least one value")
        vehicles = [("vehicle", self.vehicle), ("fixed.vehicle", self.fixed.get("vehicle"))]
        vehicles += [(f"grid.vehicle[{i}]", v) for i, v in enumerate(self.grid.get("vehicle", []))]
        vehicles += [(f"points[{i}].vehicle", p.get("vehicle")) for i, p in enumerate(self.points)]
        for where, v in vehicles:
            if v is not None and not isinstance(v, str):
                raise SweepError(where, v, f"vehicle {v!r}: a vehicle is a preset name or a file")
        if self.evaluate in ("mission", "plan") and self.mission is None:
            raise SweepError("mission", None, f"evaluate {self.evaluate!r} needs a mission")
        if (
            self.evaluate not in ("mission", "plan")
            and self.vehicle is None
            and ("vehicle" not in names)
        ):
            raise SweepError("vehicle", None, "give a vehicle (or sweep the parameter 'vehicle')")
        known = OUTPUTS[self.evaluate]
        if known is not None:
            for i, out in enumerate(self.outputs):
                if out not in known:
                    raise SweepError(
                        f"outputs[{i}]", out,
                        f"output {out!r}: {self.evaluate} gives {', '.join(sorted(known))}",
                    )  # fmt: skip
        size = math.prod(len(v) for v in self.grid.values()) * max(1, len(self.points))
        if size > MAX_POINTS:
            raise SweepError("grid", size, f"{size} points: at most {MAX_POINTS}")
        for i, p in enumerate(self.plots):
            for key, name in (("x", p.x), ("series", p.series)):
                if name is not None and name not in names:
                    reason = f"plot {p.file}: {name!r} is not a swept parameter"
                    raise SweepError(f"plots[{i}].{key}", name, reason)
            for j, y in enumerate(p.y):
                if y not in self.outputs:
                    reason = f"plot {p.file}: {y!r} is not among the outputs"
                    raise SweepError(f"plots[{i}].y[{j}]", y, reason)
        return self

    def _where(self, name: str) -> str:
        """Where a parameter is first given: fixed, grid or a listed point."""
        if name in self.fixed:
            return f"fixed.{name}"
        if name in self.grid:
            return f"grid.{name}"
        i = next(i for i, p in enumerate(self.points) if name in p)
        return f"points[{i}].{name}"


def check_parameter(evaluation: str, name: str) -> None:
    if name == "vehicle" or name.startswith("vehicle."):
        return
    if name.startswith("mission."):
        if evaluation not in ("mission", "plan"):
            raise ValueError(f"parameter {name!r}: only mission and plan evaluations fly one")
        return
    allowed = OPERATING[evaluation]
    if name not in allowed:
        choices = ", ".join(sorted(allowed)) or "none"
        raise ValueError(
            f"parameter {name!r}: not a vehicle./mission. path nor an operating value of "
            f"{evaluation} ({choices})"
        )


class SweepError(GlideStationError):
    """A sweep spec that does not load or validate."""


def parse_sweep(doc: Any, source: str = "sweep") -> SweepSpec:
    if not isinstance(doc, dict):
        raise SweepError("(sweep)", type(doc).__name__, "a sweep spec is a mapping")
    try:
        return SweepSpec.model_validate(doc)
    except ValidationError as e:
        err = e.errors()[0]
        cause = err.get("ctx", {}).get("error")
        if isinstance(cause, SweepError):  # a check across fields: it knows the path
            raise cause from None
        path = field_path(tuple(err["loc"]), frozenset(), "(sweep)")
        raise SweepError(path, err.get("input"), err["msg"].removeprefix("Value error, ")) from None


@dataclass(frozen=True)
class SweepPlan:
    """A spec with the documents it names loaded, so a point needs no files to evaluate."""

    spec: SweepSpec
    vehicles: dict[str, dict[str, Any]] = field(default_factory=dict)
    mission: dict[str, Any] | None = None


def _read(path: Path) -> Any:
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise SweepError("(file)", str(path), f"cannot read: {e.strerror}") from None
    return load_text(text, path.name, json_only=path.suffix == ".json")


def load_text(text: str, source: str, json_only: bool = False, aliases: bool = True) -> Any:
    """The document of a YAML or JSON text (JSON is YAML too; ``json_only``: strict JSON;
    ``aliases=False`` for text from elsewhere)."""
    try:
        return parse_document(text, source, json_only=json_only, aliases=aliases)
    except GlideStationError as e:
        raise SweepError(e.field, e.value, e.message) from None


EXAMPLES_DIR = Path(__file__).resolve().parent / "examples" / "sweeps"


def bundled_specs() -> list[tuple[str, str]]:
    """The seed-study specs shipped with the package: (file name, YAML text), by name."""
    return [(p.name, p.read_text(encoding="utf-8")) for p in sorted(EXAMPLES_DIR.glob("*.yaml"))]


def _vehicle_name(name: str, base: Path) -> str:
    """A vehicle file relative to the spec, or a preset name as given."""
    candidate = base / name
    return str(candidate) if candidate.is_file() else name


def prepare(
    spec: SweepSpec,
    base_dir: Path | None = None,
    vehicle_document: Callable[[str], dict[str, Any]] | None = None,
) -> SweepPlan:
    """Load the vehicle documents and the mission the spec names: by ``vehicle_document``
    (name → document), else presets and files relative to ``base_dir``."""
    base = base_dir or Path.cwd()
    mission = spec.mission
    if isinstance(mission, str):
        mission = _read(base / mission)
        if not isinstance(mission, dict):
            raise SweepError("mission", spec.mission, "a mission file holds a mapping")
    names = {spec.vehicle} if spec.vehicle else set()
    names |= {v for v in spec.grid.get("vehicle", [])} | {spec.fixed.get("vehicle")}
    names |= {p["vehicle"] for p in spec.points if "vehicle" in p}
    if mission is not None and not spec.vehicle:
        name = mission.get("vehicle")
        if not isinstance(name, str):
            raise SweepError("mission.vehicle", name, "a preset name or a vehicle file")
        names.add(name)
    lookup = vehicle_document or (lambda name: read_vehicle_document(_vehicle_name(name, base)))
    vehicles = {}
    for name in sorted(n for n in names if n is not None):
        vehicles[name] = lookup(name)
    return SweepPlan(spec, vehicles, mission)


def load_sweep(path: str | Path) -> SweepPlan:
    p = Path(path)
    return prepare(parse_sweep(_read(p), p.name), p.parent)


def sweep_points(spec: SweepSpec) -> list[dict[str, Any]]:
    """Fixed values, then every grid combination, then each listed point over those."""
    keys = list(spec.grid)
    combos = [dict(zip(keys, c, strict=True)) for c in itertools.product(*spec.grid.values())]
    listed = spec.points or [{}]
    return [{**spec.fixed, **c, **p} for c in combos for p in listed]


# setting values by path ------------------------------------------------------------------------
_TOKEN = re.compile(r"([^.\[\]]+)|\[([^\]]+)\]")


def set_path(doc: dict[str, Any], path: str, value: Any) -> None:
    """Set ``path`` (``a.b[name].c`` / ``a[0].b``) in a nested document, in place."""
    tokens = [m.group(1) or m.group(2) for m in _TOKEN.finditer(path)]
    if not tokens:
        raise GlideStationError(path, value, "an empty parameter path")
    node: Any = doc
    for i, tok in enumerate(tokens):
        last = i == len(tokens) - 1
        where = ".".join(tokens[: i + 1])
        if isinstance(node, list):
            if tok.lstrip("-").isdigit():
                k = int(tok)
                if not -len(node) <= k < len(node):
                    raise GlideStationError(path, value, f"{where}: no item {k}")
            else:
                named = [
                    j for j, x in enumerate(node) if isinstance(x, dict) and x.get("name") == tok
                ]
                if not named:
                    raise GlideStationError(path, value, f"{where}: no item named {tok!r}")
                k = named[0]
        elif isinstance(node, dict):
            k = tok
            if k not in node and not last:
                raise GlideStationError(path, value, f"{where}: no such field")
        else:
            raise GlideStationError(path, value, f"{where}: not a mapping or a list")
        if last:
            current = node[k] if isinstance(node, list) or k in node else None
            if isinstance(current, dict) and "value" in current and "source" in current:
                current["value"] = value
                current["source"] = f"{current['source']} (set by sweep)"
            else:
                node[k] = value
        else:
            node = node[k]


def _split(point: dict[str, Any]) -> tuple[dict, dict, dict, str | None]:
    vehicle_paths, mission_paths, operating = {}, {}, {}
    vehicle = None
    for k, v in point.items():
        if k == "vehicle":
            vehicle = v
        elif k.startswith("vehicle."):
            vehicle_paths[k.removeprefix("vehicle.")] = v
        elif k.startswith("mission."):
            mission_paths[k.removeprefix("mission.")] = v
        else:
            operating[k] = v
    return vehicle_paths, mission_paths, operating, vehicle


def _number(op: dict[str, Any], name: str) -> float | None:
    v = op.get(name)
    if v is None:
        return None
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
        raise GlideStationError(name, v, "must be a finite number")
    return float(v)


def _rad(op: dict[str, Any], name: str) -> float | None:
    v = _number(op, name)
    return None if v is None else math.radians(v)


def _net_buoyancy(op: dict[str, Any], env: Environment, depth_m: float | None) -> float | None:
    litres = _number(op, "buoyancy_volume_l")
    if litres is not None:
        if "net_buoyancy_kg" in op:
            raise GlideStationError("buoyancy_volume_l", litres, "give it or net_buoyancy_kg")
        return env.density_at(depth_m or 0.0) * litres / 1000.0
    return _number(op, "net_buoyancy_kg")


def _held(op: dict[str, Any]) -> Controls | None:
    held = Controls(
        elevator_rad=_rad(op, "elevator_deg"), rudder_rad=_rad(op, "rudder_deg"),
        thrust_n=_number(op, "thrust_n"), thruster_angle_rad=_rad(op, "thruster_angle_deg"),
    )  # fmt: skip
    return None if held == Controls() else held


def _steady_glide(vehicle: Vehicle, op: dict[str, Any]) -> dict[str, Any]:
    rho = _number(op, "water_density_kgm3")
    env = Environment.constant(rho if rho is not None else 1025.0)
    depth = _number(op, "depth_m")
    kw = {
        "pitch_rad": _rad(op, "pitch_deg"),
        "glide_angle_rad": _rad(op, "glide_angle_deg"),
        "speed_mps": _number(op, "speed_mps"),
        "net_buoyancy_kg": _net_buoyancy(op, env, depth),
        "moving_mass_x_m": _number(op, "moving_mass_x_m"),
    }
    given = {k: v for k, v in kw.items() if v is not None}
    return {"env": env, "depth": depth, "held": _held(op), **given}


def _evaluate_steady(evaluation: str, vehicle: Vehicle, op: dict[str, Any]) -> dict[str, Any]:
    kw = _steady_glide(vehicle, op)
    env, depth, held = kw.pop("env"), kw.pop("depth"), kw.pop("held")
    common = {"environment": env, "depth_m": depth, "held": held}
    if evaluation == "steady_glide":
        return sim_core.steady_glide(vehicle, **kw, **common).as_dict()
    if "net_buoyancy_kg" not in kw:
        raise GlideStationError("net_buoyancy_kg", None, "a spiral needs the net buoyancy")
    x = kw.get("moving_mass_x_m")
    if x is None:
        if "pitch_rad" not in kw:
            raise GlideStationError("pitch_deg", None, "give pitch_deg or moving_mass_x_m")
        glide = sim_core.steady_glide(
            vehicle, pitch_rad=kw["pitch_rad"], net_buoyancy_kg=kw["net_buoyancy_kg"], **common
        )
        x = glide.moving_mass_x_m
    roll = _rad(op, "moving_mass_roll_deg")
    if roll is None:
        roll = _number(op, "moving_mass_y_m")
    if roll is None:
        raise GlideStationError(
            "moving_mass_roll_deg", None, "give moving_mass_roll_deg or moving_mass_y_m"
        )
    return sim_core.steady_spiral(
        vehicle, net_buoyancy_kg=kw["net_buoyancy_kg"], moving_mass_x_m=x,
        moving_mass_roll=roll, **common,
    ).as_dict()  # fmt: skip


def _evaluate_simulate(vehicle: Vehicle, op: dict[str, Any]) -> dict[str, Any]:
    duration = _number(op, "duration_s")
    if duration is None or duration <= 0:
        raise GlideStationError("duration_s", duration, "simulate needs a positive duration_s")
    rho = _number(op, "water_density_kgm3")
    env = Environment.constant(rho) if rho is not None else Environment()
    depth = _number(op, "depth_m") or 0.0
    held = _held(op) or Controls()
    controls = Controls(
        net_buoyancy_kg=_net_buoyancy(op, env, depth),
        moving_mass_x_m=_number(op, "moving_mass_x_m"),
        moving_mass_y_m=_number(op, "moving_mass_y_m"),
        moving_mass_roll_rad=_rad(op, "moving_mass_roll_deg"),
        thrust_n=held.thrust_n, thruster_angle_rad=held.thruster_angle_rad,
        elevator_rad=held.elevator_rad, rudder_rad=held.rudder_rad,
    )  # fmt: skip
    traj = sim_core.simulate(
        vehicle, controls, duration, _number(op, "dt_s") or 0.1, env,
        InitialState(position_ned_m=(0.0, 0.0, depth)), record_dt=max(1.0, duration / 1000),
    )  # fmt: skip
    if traj.failure:
        raise SimulationError(traj.failure, float(traj.t[-1]))
    out = summarize(traj, vehicle, env)
    out.pop("failure", None)
    return out


def _evaluate_mission(
    plan: SweepPlan, evaluation: str, vehicle: Vehicle, mission_paths: dict[str, Any]
) -> dict[str, Any]:
    doc = copy.deepcopy(plan.mission or {})
    for path, value in mission_paths.items():
        set_path(doc, path, value)
    resolved = resolve(parse_mission(doc), vehicle=vehicle)
    if evaluation == "plan":
        return plan_mission(resolved).as_dict()
    summary = dict(MissionRunner(resolved, record_dt=10.0).run().summary)
    summary.pop("events")
    return summary


def evaluate_point(plan: SweepPlan, index: int, point: dict[str, Any]) -> dict[str, Any]:
    """Evaluate one point: ``{"index", "point", "outputs", "error"}``; the outputs the spec
    asks for, or the error that stopped this point (the sweep goes on)."""
    spec = plan.spec
    vehicle_paths, mission_paths, op, name = _split(point)
    name = name or spec.vehicle or (plan.mission or {}).get("vehicle")
    try:
        if name not in plan.vehicles:
            raise GlideStationError("vehicle", name, "not among the vehicles the sweep loaded")
        vdoc = copy.deepcopy(plan.vehicles[name])
        for path, value in vehicle_paths.items():
            set_path(vdoc, path, value)
        vehicle = Vehicle(parse_vehicle(vdoc, str(name)))
        if spec.evaluate in ("steady_glide", "steady_spiral"):
            result = _evaluate_steady(spec.evaluate, vehicle, op)
        elif spec.evaluate == "simulate":
            result = _evaluate_simulate(vehicle, op)
        else:
            result = _evaluate_mission(plan, spec.evaluate, vehicle, mission_paths)
        missing = [k for k in spec.outputs if k not in result]
        if missing:
            raise GlideStationError(
                "outputs", missing, f"{spec.evaluate} gives {', '.join(sorted(result))}"
            )
        outputs = {k: result[k] for k in spec.outputs}
        return {"index": index, "point": point, "outputs": outputs, "error": None}
    except (GlideStationError, SimulationError) as e:
        return failed_point(index, point, str(e))


def failed_point(index: int, point: dict[str, Any], error: BaseException | str) -> dict[str, Any]:
    """The record of a point that could not be evaluated."""
    text = error if isinstance(error, str) else f"{type(error).__name__}: {error}"
    return {"index": index, "point": point, "outputs": {}, "error": text}


def rows_csv(spec: SweepSpec, results: list[dict[str, Any]]) -> str:
    """One row per point: the parameters, the outputs, the error."""
    params = sorted({k for r in results for k in r["point"]})
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["index", *params, *spec.outputs, "error"])
    for r in sorted(results, key=lambda r: r["index"]):
        row = [r["index"], *(r["point"].get(k) for k in params)]
        row += [r["outputs"].get(k) for k in spec.outputs]
        w.writerow([*("" if v is None else v for v in row), r["error"] or ""])
    return buf.getvalue()

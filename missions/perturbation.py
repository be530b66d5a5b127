"""Perturbations of a mission, its vehicle and its water, drawn from declared distributions.

An ensemble member is the base mission with one draw applied. A draw depends only on the
declared perturbations and the member's seed, so a member can be flown again exactly.

What each perturbation changes:

- ``current``: ``scale`` multiplies the mission's current field, ``direction_deg`` turns its
  horizontal part about the vertical, ``layer_noise_mps`` adds independent normal noise (this
  standard deviation) to the north and east velocity of every time and depth of the field;
- ``vehicle``: ``drag_scale`` multiplies the drag coefficients (K_D0, K_D_alpha2 of a
  lift/drag model; the axial X_u… derivatives of a derivative model), ``lift_scale`` the lift
  coefficients (K_L0, K_L_alpha; Z_w), ``mass_kg`` is added to the dry hull mass (a trim
  error), ``buoyancy_rate_scale`` multiplies the rate of every buoyancy engine;
- ``start``: ``north_m``/``east_m`` offset the start position, ``heading_deg`` the heading;
- ``faults``: each fault happens with its probability, at a time drawn from ``t_s``.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from sim_core import CurrentField

from .schema import Fault, Mission

Finite = Annotated[float, Field(allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0, allow_inf_nan=False)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Normal(_Strict):
    """Normal, optionally clipped to [low, high]."""

    dist: Literal["normal"]
    mean: Finite = 0.0
    std: NonNegative
    low: Finite | None = None
    high: Finite | None = None

    @model_validator(mode="after")
    def _bounds(self) -> Normal:
        if self.low is not None and self.high is not None and self.low > self.high:
            raise ValueError(f"low {self.low} is above high {self.high}")
        return self

    def draw(self, rng: np.random.Generator) -> float:
        v = float(rng.normal(self.mean, self.std))
        lo = -math.inf if self.low is None else self.low
        hi = math.inf if self.high is None else self.high
        return min(max(v, lo), hi)


class Uniform(_Strict):
    dist: Literal["uniform"]
    low: Finite
    high: Finite

    @model_validator(mode="after")
    def _bounds(self) -> Uniform:
        if self.low > self.high:
            raise ValueError(f"low {self.low} is above high {self.high}")
        return self

    def draw(self, rng: np.random.Generator) -> float:
        return float(rng.uniform(self.low, self.high))


Distribution = Annotated[Normal | Uniform, Field(discriminator="dist")]


class CurrentPerturbation(_Strict):
    scale: Distribution | None = None
    direction_deg: Distribution | None = None
    layer_noise_mps: NonNegative = 0.0


class VehiclePerturbation(_Strict):
    drag_scale: Distribution | None = None
    lift_scale: Distribution | None = None
    mass_kg: Distribution | None = None
    buoyancy_rate_scale: Distribution | None = None


class StartPerturbation(_Strict):
    north_m: Distribution | None = None
    east_m: Distribution | None = None
    heading_deg: Distribution | None = None


class FaultPerturbation(_Strict):
    kind: Literal["leak", "stuck_pump", "actuator_fault"]
    probability: Annotated[float, Field(ge=0, le=1)]
    t_s: Distribution


class Perturbations(_Strict):
    """What varies between the members of an ensemble."""

    current: CurrentPerturbation = CurrentPerturbation()
    vehicle: VehiclePerturbation = VehiclePerturbation()
    start: StartPerturbation = StartPerturbation()
    faults: list[FaultPerturbation] = Field(default=[], max_length=20)


def member_seed(ensemble_seed: int, index: int) -> int:
    """The seed of member ``index``: independent streams from one ensemble seed."""
    return int(np.random.SeedSequence([ensemble_seed, index]).generate_state(1)[0])


@dataclass
class Draw:
    """One member's drawn values (what was applied, for the record) and its current noise."""

    values: dict[str, float] = field(default_factory=dict)
    layer_noise: np.ndarray | None = None  # (times, depths, 2) north/east noise
    faults: list[Fault] = field(default_factory=list)


_ORDER = (
    ("current", ("scale", "direction_deg")),
    ("vehicle", ("drag_scale", "lift_scale", "mass_kg", "buoyancy_rate_scale")),
    ("start", ("north_m", "east_m", "heading_deg")),
)


def draw(p: Perturbations, seed: int, current: CurrentField) -> Draw:
    """The values of one member. Every declared variable has its own stream, so declaring
    another one does not change the draws of the others."""
    out = Draw()
    for k, (group, names) in enumerate(_ORDER):
        spec = getattr(p, group)
        for j, name in enumerate(names):
            dist = getattr(spec, name)
            if dist is not None:
                rng = np.random.default_rng([seed, k, j])
                out.values[f"{group}.{name}"] = dist.draw(rng)
    if p.current.layer_noise_mps > 0:
        rng = np.random.default_rng([seed, len(_ORDER)])
        shape = (len(current.times_s), len(current.depths_m), 2)
        out.layer_noise = rng.normal(0.0, p.current.layer_noise_mps, shape)
    for i, f in enumerate(p.faults):
        rng = np.random.default_rng([seed, len(_ORDER) + 1, i])
        happens = bool(rng.random() < f.probability)
        t = max(f.t_s.draw(rng), 0.0)
        if happens:
            out.faults.append(Fault(t_s=t, kind=f.kind))
            out.values[f"faults[{i}].t_s"] = t
    return out


def perturbed_current(current: CurrentField, d: Draw) -> CurrentField:
    v = np.asarray(current.velocity_ned_mps, dtype=float).reshape(
        len(current.times_s), len(current.depths_m), 3
    )
    v = v * d.values.get("current.scale", 1.0)
    turn = math.radians(d.values.get("current.direction_deg", 0.0))
    c, s = math.cos(turn), math.sin(turn)
    north = c * v[..., 0] - s * v[..., 1]
    east = s * v[..., 0] + c * v[..., 1]
    v = np.stack([north, east, v[..., 2]], axis=-1)
    if d.layer_noise is not None:
        v[..., :2] += d.layer_noise
    rows = [[tuple(float(x) for x in cell) for cell in row] for row in v]
    return current.model_copy(update={"velocity_ned_mps": rows})


def perturbed_mission(mission: Mission, d: Draw, seed: int) -> Mission:
    """The mission flown by the member: its water, start heading, faults and seed."""
    env = mission.environment
    env = env.model_copy(update={"current": perturbed_current(env.current, d)})
    heading = mission.start.heading_deg + d.values.get("start.heading_deg", 0.0)
    heading = (heading + 180.0) % 360.0 - 180.0
    start = mission.start.model_copy(update={"heading_deg": heading})
    safety = mission.safety.model_copy(update={"faults": [*mission.safety.faults, *d.faults]})
    return mission.model_copy(
        update={"environment": env, "start": start, "safety": safety, "seed": seed}
    )


def _scale(num: dict[str, Any], factor: float, why: str) -> None:
    num["value"] = num["value"] * factor
    num["source"] = f"{num['source']} (× {factor:.6g}, {why})"


def perturbed_vehicle_document(doc: dict[str, Any], d: Draw) -> dict[str, Any]:
    """The vehicle document of the member (a deep copy; the base is left as it was)."""
    out = copy.deepcopy(doc)
    why = "ensemble perturbation"
    hydro = out["hydrodynamics"]
    drag = d.values.get("vehicle.drag_scale")
    lift = d.values.get("vehicle.lift_scale")
    coeffs = hydro["coefficients"]
    if hydro.get("model") == "lift_drag":
        drag_keys, lift_keys = ("K_D0", "K_D_alpha2"), ("K_L0", "K_L_alpha")
    else:
        drag_keys = tuple(k for k in coeffs if k.startswith("X_u"))
        lift_keys = ("Z_w",)
    for keys, factor in ((drag_keys, drag), (lift_keys, lift)):
        if factor is None:
            continue
        for k in keys:
            if k in coeffs:
                _scale(coeffs[k], factor, why)
    mass = d.values.get("vehicle.mass_kg")
    if mass is not None:
        m = out["hull"]["mass_kg"]
        m["value"] = m["value"] + mass
        m["source"] = f"{m['source']} ({mass:+.6g} kg, {why})"
    rate = d.values.get("vehicle.buoyancy_rate_scale")
    if rate is not None:
        for engine in out.get("buoyancy_engines", []):
            r = engine["rate"]
            if r["model"] == "constant":
                _scale(r["up"], rate, why)
                _scale(r["down"], rate, why)
            elif r["model"] == "piston_pump":
                _scale(r["nominal_speed_rps"], rate, why)
            else:  # depth table: plain lists of rates
                for key in ("up", "down", "up_per_level", "down_per_level"):
                    if r.get(key) is not None:
                        r[key] = [x * rate for x in r[key]]
    return out


def start_offset(d: Draw) -> tuple[float, float]:
    return d.values.get("start.north_m", 0.0), d.values.get("start.east_m", 0.0)

"""Vehicles: loading and validating vehicle files, and packing them for the compiled core."""

from __future__ import annotations

import copy
import hashlib
import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property, lru_cache
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import ValidationError

from .core import layout as L
from .documents import parse_document
from .errors import CommandError, GlideStationError, VehicleError, field_path
from .vehicle_spec import (
    AXES,
    DERIVATIVE_ALIASES,
    DERIVATIVE_TERMS,
    ConstantRate,
    DepthTableRate,
    DerivativeModel,
    LiftDragModel,
    PistonPumpRate,
    VehicleSpec,
)

PRESET_DIR = Path(__file__).parent / "vehicles"

# loop gains of the drives (1/s): properties of the servo electronics, not of the vehicle data,
# fast against the vehicle's motion (a double pole at KV/2 = KP·2, critically damped, 0.4 s)
# and slow enough for RK4 at a glider's half-second step (stable to 2.8/KV = 0.56 s)
DRIVE_KP = 1.25
DRIVE_KV = 5.0
ENGINE_GAIN = 2.0
MOUNT_GAIN = 5.0
SURFACE_GAIN = 5.0


@dataclass(frozen=True)
class Dof:
    """One actuated degree of freedom of a moving mass."""

    name: str  # command name, "<mass>.translation" or "<mass>.rotation"
    mass: str
    kind: str  # "translation" (m) or "rotation" (rad)
    axis: tuple[float, float, float]
    travel: tuple[float, float]
    trim: float
    rate: float  # m/s or rad/s at most


# discriminator tags of the vehicle schema's unions
_TAGS = frozenset({"constant", "depth_table", "piston_pump", "lift_drag", "derivatives"})


def _validation_error(err: ValidationError, source: str) -> VehicleError:
    first = err.errors()[0]
    msg = first["msg"].removeprefix("Value error, ")
    more = len(err.errors()) - 1
    if more:
        msg += f" (and {more} more problem{'s' if more > 1 else ''})"
    return VehicleError(
        field_path(tuple(first["loc"]), _TAGS, "(file)"), first.get("input"), msg, source
    )


def parse_vehicle(data: Mapping[str, Any], source: str = "vehicle") -> VehicleSpec:
    """Validate a vehicle document (already parsed from YAML or JSON)."""
    if not isinstance(data, Mapping):
        raise VehicleError("(file)", type(data).__name__, "a vehicle file is a mapping", source)
    try:
        return VehicleSpec.model_validate(data)
    except ValidationError as e:
        raise _validation_error(e, source) from None


def list_vehicles() -> list[str]:
    """Names of the preset vehicles shipped with Glide Station."""
    return sorted(p.stem for p in PRESET_DIR.glob("*.yaml"))


@lru_cache(maxsize=256)
def _parsed_file(path: Path, mtime_ns: int, size: int) -> Any:
    """A file's document, parsed once per version of the file (its mtime and size)."""
    text = path.read_text(encoding="utf-8")
    try:
        return parse_document(text, path.name, json_only=path.suffix == ".json")
    except GlideStationError as e:
        raise VehicleError(e.field, e.value, e.message, str(path)) from None


def _read_document(path: Path) -> Any:
    st = path.stat()
    # a copy: callers merge and pop keys, the cached document stays as read
    return copy.deepcopy(_parsed_file(path.resolve(), st.st_mtime_ns, st.st_size))


def _merge(base: Any, override: Any) -> Any:
    """Deep merge for ``extends``: mappings key by key, lists of named items name by name."""
    if isinstance(base, dict) and isinstance(override, dict):
        out = dict(base)
        for k, v in override.items():
            out[k] = _merge(base[k], v) if k in base else v
        return out
    if (
        isinstance(base, list)
        and isinstance(override, list)
        and all(isinstance(x, dict) and "name" in x for x in base + override)
    ):
        merged = {x["name"]: x for x in base}
        for x in override:
            merged[x["name"]] = _merge(merged[x["name"]], x) if x["name"] in merged else x
        return list(merged.values())
    return override


def _resolve_path(name_or_path: str | Path) -> Path:
    path = Path(name_or_path)
    if path.is_file():
        return path
    preset = PRESET_DIR / f"{name_or_path}.yaml"
    if preset.is_file():
        return preset
    raise VehicleError(
        "vehicle",
        str(name_or_path),
        f"no such preset or file; presets are {', '.join(list_vehicles())}",
    )


def read_vehicle_document(name_or_path: str | Path, _seen: tuple[str, ...] = ()) -> Any:
    """The vehicle document with ``extends: BASE`` resolved (a variant of another vehicle)."""
    path = _resolve_path(name_or_path)
    doc = _read_document(path)
    if isinstance(doc, dict) and "extends" in doc:
        base_name = doc.pop("extends")
        if str(base_name) in _seen:
            raise VehicleError("extends", base_name, "vehicles extend each other in a loop")
        doc = _merge(read_vehicle_document(base_name, (*_seen, str(base_name))), doc)
    return doc


def load_vehicle(name_or_path: str | Path) -> Vehicle:
    """A preset by name (see ``list_vehicles``) or a vehicle file (.yaml, .yml, .json)."""
    path = _resolve_path(name_or_path)
    return Vehicle(parse_vehicle(read_vehicle_document(path), str(path.name)))


def _rate_table(rate: ConstantRate | DepthTableRate | PistonPumpRate) -> np.ndarray:
    if isinstance(rate, ConstantRate):
        return np.array([[0.0], [rate.up.value], [rate.down.value], [0.0], [0.0]])
    if isinstance(rate, PistonPumpRate):
        q = (
            rate.displacement_m3_per_rev.value
            * rate.nominal_speed_rps.value
            * rate.volumetric_efficiency.value
        )
        return np.array([[0.0], [q], [q], [0.0], [0.0]])
    n = len(rate.depth_m)
    zeros = [0.0] * n
    return np.array(
        [
            rate.depth_m,
            rate.up,
            rate.down,
            rate.up_per_level or zeros,
            rate.down_per_level or zeros,
        ],
        dtype=float,
    )


def _pad_rows(tables: list[np.ndarray], axis_row: int, rows: int) -> np.ndarray:
    """Stack per-actuator tables to one array, padding short ones with their last sample
    (the abscissa row keeps increasing so the interpolation stays well defined)."""
    n = max((t.shape[1] for t in tables), default=1)
    out = np.zeros((len(tables), rows, n))
    for j, t in enumerate(tables):
        k = t.shape[1]
        out[j, :, :k] = t
        for extra in range(k, n):
            out[j, :, extra] = t[:, -1]
            out[j, axis_row, extra] = t[axis_row, -1] + 1000.0 * (extra - k + 1)
    return out


def _derivative_matrix(h: DerivativeModel, rho: float) -> np.ndarray:
    C = np.zeros((6, L.N_FEATURES))
    length = h.reference_length_m.value if h.reference_length_m else 1.0
    for key, num in h.coefficients.items():
        axis, _, term = key.partition("_")
        term = DERIVATIVE_ALIASES.get(term, term)
        i = AXES.index(axis)
        k = DERIVATIVE_TERMS[term]
        scale = 1.0
        # linear low-speed terms are always written dimensional
        if h.dimensionless and L.FEATURE_VELOCITY_ORDER[k] == 2:
            power = 2 + L.FEATURE_ANGULAR_ORDER[k] + (1 if i >= 3 else 0)
            scale = 0.5 * rho * length**power
        C[i, k] = num.value * scale
    return C


class Vehicle:
    """A validated vehicle and the arrays the compiled core reads.

    Commands are named: ``<mass>.translation`` (m), ``<mass>.rotation`` (rad), ``<engine>``
    (m^3 for displacement engines, kg for ballast tanks), ``<thruster>`` (N),
    ``<thruster>.mount`` (rad), ``<surface>`` (rad).
    """

    def __init__(self, spec: VehicleSpec) -> None:
        self.spec = spec
        self.name = spec.name
        self.dofs: list[Dof] = []
        self._pack()

    @cached_property
    def fingerprint(self) -> str:
        """A digest of every parameter: equal for vehicles that fly the same (cache keys)."""
        return hashlib.sha256(self.spec.model_dump_json().encode()).hexdigest()

    # packing ------------------------------------------------------------------------------
    def _pack(self) -> None:
        s = self.spec
        h = s.hull
        self.reference_density = h.reference_density_kgm3.value
        hull = np.zeros(L.HULL_SIZE)
        hull[L.HULL_MASS] = h.mass_kg.value
        hull[L.HULL_VOLUME] = h.displaced_mass_kg.value / self.reference_density
        hull[L.HULL_COMPRESSIBILITY] = h.compressibility_per_pa.value
        hull[L.HULL_CG : L.HULL_CG + 3] = h.cg_m.value
        hull[L.HULL_HOTEL_POWER] = h.hotel_power_w.value
        hull[L.HULL_HEIGHT] = s.geometry.diameter_m.value
        J = h.inertia_kgm2.as_array(3)
        M_A = s.added_mass.matrix.as_array(6)

        hydro = s.hydrodynamics
        ld = np.zeros(L.LD_SIZE)
        deriv = np.zeros((6, L.N_FEATURES))
        if isinstance(hydro, LiftDragModel):
            kind = L.HYDRO_LIFT_DRAG
            c = hydro.coefficients
            for idx, num in (
                (L.LD_KL0, c.K_L0), (L.LD_KL_ALPHA, c.K_L_alpha), (L.LD_KD0, c.K_D0),
                (L.LD_KD_ALPHA2, c.K_D_alpha2), (L.LD_KY_BETA, c.K_Y_beta),
                (L.LD_KROLL_BETA, c.K_roll_beta), (L.LD_KM0, c.K_M0),
                (L.LD_KM_ALPHA, c.K_M_alpha), (L.LD_KN_BETA, c.K_N_beta), (L.LD_KP, c.K_p),
                (L.LD_KQ, c.K_q), (L.LD_KR, c.K_r),
            ):  # fmt: skip
                ld[idx] = num.value
            ld[L.LD_STALL] = math.radians(hydro.stall_angle_deg.value)
        else:
            kind = L.HYDRO_DERIVATIVES
            deriv = _derivative_matrix(hydro, self.reference_density)
        damp = np.zeros(L.DAMP_SIZE)
        for idx, name in enumerate(("uu", "vv", "ww", "pp", "qq", "rr")):
            num = getattr(hydro.damping, name)
            damp[idx] = num.value if num is not None else 0.0

        names = [m.name for m in s.moving_masses]
        masses = np.zeros((len(s.moving_masses), L.MM_SIZE))
        dof_rows: list[list[float]] = []
        for i, m in enumerate(s.moving_masses):
            row = masses[i]
            row[L.MM_MASS] = m.mass_kg.value
            row[L.MM_ORIGIN : L.MM_ORIGIN + 3] = m.origin_m.value
            row[L.MM_CARRIER] = names.index(m.rides_on) if m.rides_on else -1
            row[L.MM_DOF_TRANSLATE] = row[L.MM_DOF_ROTATE] = -1
            if m.translation is not None:
                t = m.translation
                row[L.MM_AXIS : L.MM_AXIS + 3] = t.axis.value
                row[L.MM_DOF_TRANSLATE] = len(dof_rows)
                lo, hi = t.travel_m.value
                rate = t.max_rate_mps.value
                dof_rows.append([lo, hi, rate, DRIVE_KP, DRIVE_KV, t.power_w.value])
                self.dofs.append(
                    Dof(f"{m.name}.translation", m.name, "translation", t.axis.value, (lo, hi),
                        t.trim_m.value, rate)
                )  # fmt: skip
            if m.rotation is not None:
                r = m.rotation
                row[L.MM_OFFSET : L.MM_OFFSET + 3] = r.offset_m.value
                row[L.MM_DOF_ROTATE] = len(dof_rows)
                lo, hi = (math.radians(v) for v in r.travel_deg.value)
                rate = math.radians(r.max_rate_dps.value)
                dof_rows.append([lo, hi, rate, DRIVE_KP, DRIVE_KV, r.power_w.value])
                self.dofs.append(
                    Dof(
                        f"{m.name}.rotation",
                        m.name,
                        "rotation",
                        (1.0, 0.0, 0.0),
                        (lo, hi),
                        0.0,
                        rate,
                    )
                )
        dofs = np.array(dof_rows, dtype=float).reshape(-1, L.DOF_SIZE)

        engines = np.zeros((len(s.buoyancy_engines), L.EN_SIZE))
        for j, e in enumerate(s.buoyancy_engines):
            row = engines[j]
            row[L.EN_KIND] = L.ENGINE_DISPLACEMENT if e.kind == "displacement" else L.ENGINE_BALLAST
            row[L.EN_POSITION : L.EN_POSITION + 3] = e.position_m.value
            row[L.EN_MIN], row[L.EN_MAX] = e.range.value
            row[L.EN_GAIN] = ENGINE_GAIN
            # the loop stops within half a resolution step, so levels land on the step grid
            row[L.EN_DEADBAND] = 0.5 * e.resolution.value
            row[L.EN_EFFICIENCY] = e.efficiency.value
            row[L.EN_MOVE_POWER] = e.move_power_w.value
        eng_tab = _pad_rows(
            [_rate_table(e.rate) for e in s.buoyancy_engines], L.ET_DEPTH, L.ET_ROWS
        )

        thrusters = np.zeros((len(s.thrusters), L.TH_SIZE))
        for k, t in enumerate(s.thrusters):
            row = thrusters[k]
            d = np.asarray(t.direction.value, dtype=float)
            if not math.isclose(float(np.linalg.norm(d)), 1.0, rel_tol=1e-6):
                raise VehicleError(
                    f"thrusters[{k}].direction.value", list(t.direction.value), "not a unit vector"
                )
            row[L.TH_POSITION : L.TH_POSITION + 3] = t.position_m.value
            row[L.TH_DIRECTION : L.TH_DIRECTION + 3] = d
            row[L.TH_MIN], row[L.TH_MAX] = t.thrust_n.value
            row[L.TH_TAU] = t.time_constant_s.value
            row[L.TH_TORQUE] = t.torque_per_thrust_m.value
            if t.mount is not None:
                lo, hi = (math.radians(v) for v in t.mount.travel_deg.value)
                row[L.TH_MOUNT_MIN], row[L.TH_MOUNT_MAX] = lo, hi
                row[L.TH_MOUNT_RATE] = math.radians(t.mount.max_rate_dps.value)
            row[L.TH_MOUNT_GAIN] = MOUNT_GAIN
            row[L.TH_DISK_AREA] = math.pi * t.disk_diameter_m.value**2 / 4
            row[L.TH_EFFICIENCY] = t.efficiency.value

        curves = [
            np.array([t.thrust_curve.advance_speed_mps, t.thrust_curve.fraction])
            if t.thrust_curve
            else np.array([[0.0], [1.0]])
            for t in s.thrusters
        ]
        th_tab = _pad_rows(curves, L.TT_SPEED, L.TT_ROWS)

        surfaces = np.zeros((len(s.control_surfaces), L.CS_SIZE))
        for k, c in enumerate(s.control_surfaces):
            row = surfaces[k]
            row[L.CS_MIN], row[L.CS_MAX] = (math.radians(v) for v in c.travel_deg.value)
            row[L.CS_RATE] = math.radians(c.max_rate_dps.value)
            row[L.CS_GAIN] = SURFACE_GAIN
            k_ = c.coefficients
            row[L.CS_KL], row[L.CS_KD], row[L.CS_KY] = k_.lift.value, k_.drag.value, k_.side.value
            row[L.CS_KROLL], row[L.CS_KPITCH] = k_.roll.value, k_.pitch.value
            row[L.CS_KYAW] = k_.yaw.value

        self.hull_array = hull
        self.arrays = (
            hull, J, M_A, np.array([kind], dtype=np.int64), ld, deriv, damp, masses, dofs,
            engines, eng_tab, thrusters, surfaces, th_tab,
        )  # fmt: skip
        self.engine_names = [e.name for e in s.buoyancy_engines]
        self.thruster_names = [t.name for t in s.thrusters]
        self.surface_names = [c.name for c in s.control_surfaces]
        self.n_state = L.state_size(
            len(self.dofs), len(self.engine_names), len(self.thruster_names),
            len(self.surface_names),
        )  # fmt: skip
        self.command_names = (
            [d.name for d in self.dofs]
            + self.engine_names
            + self.thruster_names
            + [f"{t}.mount" for t in self.thruster_names]
            + self.surface_names
        )
        self._command_limits = (
            [d.travel for d in self.dofs]
            + [tuple(e.range.value) for e in s.buoyancy_engines]
            + [tuple(t.thrust_n.value) for t in s.thrusters]
            + [(row[L.TH_MOUNT_MIN], row[L.TH_MOUNT_MAX]) for row in thrusters]
            + [(row[L.CS_MIN], row[L.CS_MAX]) for row in surfaces]
        )  # fmt: skip

    # offsets --------------------------------------------------------------------------------
    @cached_property
    def state_offsets(self) -> dict[str, slice]:
        """Slices of the state vector by block name."""
        nd, ne, nt, ns = (
            len(self.dofs),
            len(self.engine_names),
            len(self.thruster_names),
            len(self.surface_names),
        )
        o = L.X_ACT
        return {
            "position": slice(L.X_POS, L.X_POS + 3),
            "quaternion": slice(L.X_QUAT, L.X_QUAT + 4),
            "velocity": slice(L.X_VEL, L.X_VEL + 3),
            "omega": slice(L.X_OMEGA, L.X_OMEGA + 3),
            "dof": slice(o, o + nd),
            "dof_rate": slice(o + nd, o + 2 * nd),
            "engine": slice(o + 2 * nd, o + 2 * nd + ne),
            "thrust": slice(o + 2 * nd + ne, o + 2 * nd + ne + nt),
            "mount": slice(o + 2 * nd + ne + nt, o + 2 * nd + ne + 2 * nt),
            "surface": slice(o + 2 * nd + ne + 2 * nt, o + 2 * nd + ne + 2 * nt + ns),
            "energy": slice(self.n_state - L.N_ENERGY, self.n_state),
        }

    @property
    def stiffest_rate(self) -> float:
        """Fastest actuator pole (1/s); RK4 needs dt times this well below 2.8."""
        rates = [DRIVE_KV if self.dofs else 0.0, ENGINE_GAIN if self.engine_names else 0.0]
        rates += [1.0 / t.time_constant_s.value for t in self.spec.thrusters]
        if self.thruster_names:
            rates.append(MOUNT_GAIN)
        if self.surface_names:
            rates.append(SURFACE_GAIN)
        return max(rates)

    # mass properties ---------------------------------------------------------------------------
    @cached_property
    def moving_mass_total(self) -> float:
        return sum(m.mass_kg.value for m in self.spec.moving_masses)

    def net_buoyancy_kg(self, engine_levels: np.ndarray, rho: float, depth_m: float = 0.0) -> float:
        """Net buoyancy ρV − m in kg (positive rises) of the submerged vehicle at a depth.

        The hull is compressed by the hydrostatic pressure ρ g z of water of density ρ.
        """
        hull = self.hull_array
        volume = hull[L.HULL_VOLUME] * (1 - hull[L.HULL_COMPRESSIBILITY] * rho * 9.81 * depth_m)
        mass = self.hull_array[L.HULL_MASS] + self.moving_mass_total
        for e, level in zip(self.spec.buoyancy_engines, engine_levels, strict=True):
            if e.kind == "displacement":
                volume += level
            else:
                mass += level
        return float(rho * volume - mass)

    def net_buoyancy_range_kg(self, rho: float, depth_m: float = 0.0) -> tuple[float, float]:
        """Lowest and highest net buoyancy the engines reach together."""
        engines = self.spec.buoyancy_engines
        ends = [
            self.net_buoyancy_kg(np.array([e.range.value[k] for e in engines]), rho, depth_m)
            for k in (0, 1)
        ]
        return min(ends), max(ends)

    def engine_swing_time_s(self, net_buoyancy_kg: float, rho: float) -> float:
        """Seconds for the engines, sharing the work, to change the net buoyancy by an amount
        at their slowest rate (0 with no engine)."""
        times = []
        engines = self.spec.buoyancy_engines
        for e in engines:
            r = e.rate
            if r.model == "constant":
                rate = min(r.up.value, r.down.value)
            elif r.model == "piston_pump":
                rate = (r.displacement_m3_per_rev.value * r.nominal_speed_rps.value
                        * r.volumetric_efficiency.value)  # fmt: skip
            else:
                rate = max(min(min(r.up), min(r.down)), 1e-9)
            per_kg = 1.0 / rho if e.kind == "displacement" else 1.0  # m³ or kg per kg
            times.append(abs(net_buoyancy_kg) / len(engines) * per_kg / rate)
        return max(times, default=0.0)

    def engine_levels_for(
        self, net_buoyancy_kg: float, rho: float, check: bool = True, depth_m: float = 0.0
    ) -> np.ndarray:
        """Engine levels giving the net buoyancy at a depth, the change shared equally."""
        engines = self.spec.buoyancy_engines
        if not engines:
            raise CommandError(
                "net_buoyancy_kg", net_buoyancy_kg, f"vehicle {self.name} has no buoyancy engine"
            )
        base = np.array([e.neutral_level.value for e in engines])
        at_base = self.net_buoyancy_kg(base, rho, depth_m)
        delta = net_buoyancy_kg - at_base
        levels = base.copy()
        lo_b = hi_b = at_base
        for j, e in enumerate(engines):
            per_unit = rho if e.kind == "displacement" else -1.0
            levels[j] += delta / len(engines) / per_unit
            lo, hi = e.range.value
            ends = sorted(((lo - base[j]) * per_unit, (hi - base[j]) * per_unit))
            lo_b += ends[0]
            hi_b += ends[1]
        for j, e in enumerate(engines):
            lo, hi = e.range.value
            if check and not lo - 1e-12 <= levels[j] <= hi + 1e-12:
                raise CommandError(
                    "net_buoyancy_kg",
                    net_buoyancy_kg,
                    f"outside what {self.name}'s buoyancy engines reach at density {rho:.2f} "
                    f"kg/m³: [{lo_b:.4f}, {hi_b:.4f}] kg",
                )
        return levels

    def level_trim_x(self, engine_levels: np.ndarray, rho: float) -> float:
        """Pitch-mass travel that puts the centre of gravity straight under the centre of
        buoyancy (no pitching moment when level) for these engine levels, other drives at trim.

        The balance is static: it is the feed-forward for flight that is not a steady glide.
        """
        pitch = self.find_dofs("translation", 0)
        if not pitch:
            raise CommandError("moving_mass_x_m", None, f"vehicle {self.name} has no pitch mass")
        s = self.spec
        moved = {d.mass for d in pitch}
        masses = {m.name: m for m in s.moving_masses}
        moment = s.hull.mass_kg.value * s.hull.cg_m.value[0]
        per_metre = 0.0  # moment per metre of pitch travel
        for m in s.moving_masses:
            x = m.origin_m.value[0] + (m.rotation.offset_m.value[0] if m.rotation else 0.0)
            for src in (m, masses.get(m.rides_on or "")):
                if src is None or src.translation is None:
                    continue
                ax = src.translation.axis.value[0]
                if src.name in moved:
                    per_metre += m.mass_kg.value * ax
                else:
                    x += ax * src.translation.trim_m.value
            moment += m.mass_kg.value * x
        for e, level in zip(s.buoyancy_engines, engine_levels, strict=True):
            arm = e.position_m.value[0]
            moment += (level if e.kind == "ballast" else -rho * level) * arm
        return -moment / per_metre

    @property
    def command_limits(self) -> dict[str, tuple[float, float]]:
        """Travel of every command, SI."""
        return dict(zip(self.command_names, self._command_limits, strict=True))

    def propulsion_thrusters(self) -> list[str]:
        """Thrusters that push along the body x axis (jets for attitude are not among them)."""
        return [t.name for t in self.spec.thrusters if abs(t.direction.value[0]) > 0.9]

    def vertical_thrusters(self) -> list[str]:
        """Thrusters that push along the body z axis (eFolaga's heave jets)."""
        return [t.name for t in self.spec.thrusters if abs(t.direction.value[2]) > 0.9]

    @property
    def changes_depth_vertically(self) -> bool:
        """Heave jets and a buoyancy engine: hover depth changes and surfacing go straight up
        or down on the engine (the eFolaga), not along a glide."""
        return bool(self.vertical_thrusters() and self.engine_names)

    def find_dofs(self, kind: str, axis_index: int | None = None) -> list[Dof]:
        """Drives of a kind (and, for translations, along a body axis)."""
        return [
            d
            for d in self.dofs
            if d.kind == kind and (axis_index is None or abs(d.axis[axis_index]) > 0.99)
        ]

    # commands ------------------------------------------------------------------------------------
    def trim_commands(self, rho: float | None = None, depth_m: float = 0.0) -> dict[str, float]:
        """Commands of the trimmed vehicle: neutral at the depth, drives at trim, thrusters off."""
        rho = self.reference_density if rho is None else rho
        cmd: dict[str, float] = {d.name: d.trim for d in self.dofs}
        if self.engine_names:
            levels = self.engine_levels_for(0.0, rho, depth_m=depth_m)
            cmd.update(zip(self.engine_names, levels.tolist(), strict=True))
        cmd.update({t: 0.0 for t in self.thruster_names})
        cmd.update({f"{t}.mount": 0.0 for t in self.thruster_names})
        cmd.update({c: 0.0 for c in self.surface_names})
        return cmd

    def command_vector(
        self,
        commands: Mapping[str, float],
        base: Mapping[str, float] | None = None,
        check: bool = True,
    ) -> np.ndarray:
        """Named commands (SI) to the core's command vector; unnamed ones keep ``base`` (trim).

        ``check=False`` lets solvers look beyond the actuators' travel (the core clips there).
        """
        merged = dict(self.trim_commands() if base is None else base)
        for name, value in commands.items():
            if name not in merged:
                known = ", ".join(self.command_names) or "none"
                raise CommandError(
                    name, value, f"vehicle {self.name} has no such actuator; it has {known}"
                )
            if not isinstance(value, int | float) or not math.isfinite(value):
                raise CommandError(name, value, "command must be a finite number")
            merged[name] = float(value)
        out = np.array([merged[n] for n in self.command_names], dtype=float)
        if not check:
            return out
        for i, (name, (lo, hi)) in enumerate(
            zip(self.command_names, self._command_limits, strict=True)
        ):
            if not lo - 1e-9 <= out[i] <= hi + 1e-9:
                raise CommandError(name, out[i], f"outside its travel [{lo:.6g}, {hi:.6g}]")
        return out

    def describe(self) -> dict[str, Any]:
        """A short summary for listings."""
        s = self.spec
        return {
            "name": s.name,
            "title": s.title,
            "length_m": s.geometry.length_m.value,
            "mass_kg": s.hull.mass_kg.value + self.moving_mass_total,
            "max_depth_m": s.limits.max_depth_m.value,
            "actuators": self.command_names,
        }

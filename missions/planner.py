"""Predictions before flight: a mission's legs, times, dives and energy from steady states.

``plan_mission`` walks a resolved mission behaviour by behaviour on the vehicle's steady glides,
spirals and level flights (``sim_core.steady``) instead of integrating the full model:

- glide legs fly the yo profile's dive and climb glides; a yo lasts H/w_dive + H/w_climb
  (H = bottom − top) and covers u_dive·H/w_dive + u_climb·H/w_climb through the water; the
  current, averaged over the depths each stretch crosses, is added to the velocity, and with
  current correction on the heading crabs into the band-averaged current to hold the track;
- surfacings (every N yos or T seconds, checked at the top of each climb; at waypoints; the
  ``surface`` behaviour) add the ascent from the top, the GPS fix and communications at the
  surface (drifting with the surface current) and the descent;
- propelled legs transit to depth on a glide, then fly level at neutral buoyancy on the thrust
  ``steady_level_flight`` solves; hover holds depth (and, with propulsion, station against the
  current); spirals descend or climb at the steady spiral's vertical speed; docking approaches
  under thrust, recharges and uploads;
- energy is booked by the consumers of ``Trajectory.energy_by_consumer``: hotel load × time;
  the buoyancy engine's p·ΔV/η at the depth of each change plus its motor power × pumping time
  at its rate there; the moving masses' power × travel time; the thrusters' actuator-disk power
  of ``sim_core.core.dynamics``.

A case the planner cannot predict (a current too strong, a vehicle without the actuator a
behaviour needs, a speed beyond its thrust) becomes a reason in the plan, never an exception.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, fields
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

import sim_core
from sim_core import SteadyGlide
from sim_core.core import layout as L
from sim_core.core.environment import current as _current_ned
from sim_core.errors import GlideStationError
from sim_core.steady import SteadyLevelFlight, steady_level_flight

from . import vertical_transit
from .behaviours.surface import AT_SURFACE_M
from .schema import Dock, Goto, Hover, Spiral, Surface, Yo, YoProfile
from .steady_cache import SteadyCache, Unsolved
from .validation import Issue, MissionError, ResolvedMission, load_mission, resolve

DEPTH_EPS_M = 1e-6
# below 1 cm/s made good a 1 km leg takes more than a day: call it no progress
MIN_PROGRESS_MPS = 0.01
# re-aim often enough that the drift across the aim line stays within half the capture radius
LATERAL_SHARE = 0.5
# a current that varies in time is resampled at least this often
MAX_STEP_S = 600.0
MAX_STEPS = 2_000_000
# depth holding nudges the engine by its resolution step each way about once a minute
# (estimated: the dead-band loop of the simulated engine, disturbed by internal waves)
HOVER_TRIM_PERIOD_S = 60.0
# station keeping against a current slower than this is left to drift
HOLD_CURRENT_MPS = 0.02
TRANSIT_PITCHES_DEG = (26.0, 20.0, 15.0, 10.0)

_HOTEL, _ENGINE, _MASSES, _THRUST = (
    L.ENERGY_HOTEL, L.ENERGY_BUOYANCY, L.ENERGY_MASSES, L.ENERGY_THRUSTERS,
)  # fmt: skip


class _Unplannable(Unsolved):
    """A reason the mission cannot be planned, reported in the plan."""


class _NoWay(_Unplannable):
    """The current beats the vehicle on this leg (a hybrid leg may motor instead)."""


@dataclass(frozen=True)
class Energy:
    """Electrical energy drawn, J, by the consumers of ``Trajectory.energy_by_consumer``."""

    hotel: float = 0.0
    buoyancy_engine: float = 0.0
    moving_masses: float = 0.0
    thrusters: float = 0.0

    @property
    def total(self) -> float:
        return self.hotel + self.buoyancy_engine + self.moving_masses + self.thrusters

    def as_dict(self) -> dict[str, float]:
        return {f.name: float(getattr(self, f.name)) for f in fields(self)}

    @classmethod
    def from_list(cls, values: list[float]) -> Energy:
        return cls(*(float(v) for v in values))


@dataclass(frozen=True)
class LegPlan:
    """One waypoint leg of a goto, or one other behaviour (or the final recovery ascent)."""

    behaviour: int  # index in mission.behaviours; -1 for the recovery at the end
    kind: str  # glide, propelled, yo, spiral, hover, surface, dock, recovery
    waypoint: int | None
    start_ne_m: tuple[float, float]
    end_ne_m: tuple[float, float]
    start_depth_m: float
    end_depth_m: float
    distance_m: float  # to the waypoint for legs, start to end over ground otherwise
    start_s: float
    eta_s: float  # arrival at the waypoint; the end for other behaviours
    end_s: float  # after any surfacing at the waypoint
    yos: int
    surfacings: int
    energy: Energy
    horizontal_speed_mps: float | None = None  # through the water, yo mean or level flight
    ground_speed_mps: float | None = None  # distance made good over time to arrival
    crab_angle_rad: float | None = None  # heading minus track at the start, + to starboard
    current_ne_mps: tuple[float, float] | None = None  # depth-averaged at the start
    propelled_s: float = 0.0
    thrust_n: float | None = None  # on each propulsion thruster
    thruster_power_w: float | None = None
    planned: bool = True
    notes: tuple[str, ...] = ()

    @property
    def duration_s(self) -> float:
        return self.end_s - self.start_s

    def as_dict(self) -> dict[str, Any]:
        def opt(v: float | None) -> float | None:
            return None if v is None else float(v)

        return {
            "behaviour": self.behaviour,
            "kind": self.kind,
            "waypoint": self.waypoint,
            "start_ne_m": [float(x) for x in self.start_ne_m],
            "end_ne_m": [float(x) for x in self.end_ne_m],
            "start_depth_m": float(self.start_depth_m),
            "end_depth_m": float(self.end_depth_m),
            "distance_m": float(self.distance_m),
            "start_s": float(self.start_s),
            "eta_s": float(self.eta_s),
            "end_s": float(self.end_s),
            "duration_s": float(self.duration_s),
            "yos": self.yos,
            "surfacings": self.surfacings,
            "energy_by_consumer_j": self.energy.as_dict(),
            "energy_j": float(self.energy.total),
            "horizontal_speed_mps": opt(self.horizontal_speed_mps),
            "ground_speed_mps": opt(self.ground_speed_mps),
            "crab_angle_deg": None
            if self.crab_angle_rad is None
            else math.degrees(self.crab_angle_rad),
            "current_ne_mps": None
            if self.current_ne_mps is None
            else [float(c) for c in self.current_ne_mps],
            "propelled_s": float(self.propelled_s),
            "thrust_n": opt(self.thrust_n),
            "thruster_power_w": opt(self.thruster_power_w),
            "planned": self.planned,
            "notes": list(self.notes),
        }


@dataclass(frozen=True)
class Plan:
    """A mission predicted from steady states: legs, totals, energy, battery and the verdict."""

    mission: str
    vehicle: str
    legs: tuple[LegPlan, ...]
    duration_s: float
    energy: Energy
    recharged_j: float
    battery_capacity_j: float
    battery_end_j: float
    battery_min_j: float
    battery_reserve: float  # share of the capacity the mission must keep
    fits: bool
    complete: bool  # every leg could be predicted; if not, the totals are lower bounds
    reasons: tuple[str, ...]  # why it does not fit
    warnings: tuple[str, ...]  # outside the vehicle's stated envelopes, assumptions made
    steady: tuple[tuple[str, SteadyGlide], ...]  # the steady states the plan flies on

    @property
    def distance_m(self) -> float:
        return sum(leg.distance_m for leg in self.legs)

    @property
    def yos(self) -> int:
        return sum(leg.yos for leg in self.legs)

    @property
    def surfacings(self) -> int:
        return sum(leg.surfacings for leg in self.legs)

    @property
    def battery_end_fraction(self) -> float:
        return self.battery_end_j / self.battery_capacity_j

    @property
    def battery_min_fraction(self) -> float:
        return self.battery_min_j / self.battery_capacity_j

    def waypoint_etas(self) -> list[dict[str, Any]]:
        return [
            {
                "behaviour": leg.behaviour,
                "waypoint": leg.waypoint,
                "north_m": float(leg.end_ne_m[0]) if leg.planned else None,
                "east_m": float(leg.end_ne_m[1]) if leg.planned else None,
                "eta_s": float(leg.eta_s) if leg.planned else None,
            }
            for leg in self.legs
            if leg.waypoint is not None
        ]

    def as_dict(self) -> dict[str, Any]:
        """JSON-friendly: metres, seconds, joules, degrees."""
        return {
            "mission": self.mission,
            "vehicle": self.vehicle,
            "fits": self.fits,
            "complete": self.complete,
            "reasons": list(self.reasons),
            "warnings": list(self.warnings),
            "distance_m": float(self.distance_m),
            "duration_s": float(self.duration_s),
            "yos": self.yos,
            "surfacings": self.surfacings,
            "energy_by_consumer_j": self.energy.as_dict(),
            "energy_used_j": float(self.energy.total),
            "recharged_j": float(self.recharged_j),
            "battery_capacity_j": float(self.battery_capacity_j),
            "battery_end_j": float(self.battery_end_j),
            "battery_end_fraction": float(self.battery_end_fraction),
            "battery_min_j": float(self.battery_min_j),
            "battery_min_fraction": float(self.battery_min_fraction),
            "battery_reserve_fraction": float(self.battery_reserve),
            "waypoints": self.waypoint_etas(),
            "legs": [leg.as_dict() for leg in self.legs],
            "steady": {k: s.as_dict() for k, s in self.steady},
        }


@dataclass(frozen=True)
class _Pair:
    """The dive and climb glides of a profile's pitches and buoyancy."""

    dive: SteadyGlide
    climb: SteadyGlide
    buoyancy_kg: float

    @cached_property
    def yo_speed_mps(self) -> float:
        """Mean horizontal speed of a yo: the band cancels, time per metre of depth weighs."""
        wd, wc = abs(self.dive.vertical_speed_mps), abs(self.climb.vertical_speed_mps)
        ud, uc = self.dive.horizontal_speed_mps, self.climb.horizontal_speed_mps
        return (ud / wd + uc / wc) / (1.0 / wd + 1.0 / wc)


class _State:
    def __init__(self, resolved: ResolvedMission, capacity: float) -> None:
        m = resolved.mission
        self.t = 0.0
        self.n, self.e = resolved.start_ne
        self.z = m.start.depth_m
        self.heading = math.radians(m.start.heading_deg)
        self.mode: str | None = None  # "dive" or "climb" while yo-ing
        self.surface_pending = False
        self.top_done = False  # a yo behaviour ended at the top, its turn there decided
        self.yos = 0
        self.surfacings = 0
        self.yos_since_surface = 0
        self.last_surface_t = 0.0
        self.energy = [0.0, 0.0, 0.0, 0.0]
        self.battery = capacity
        self.battery_min = capacity
        self.recharged = 0.0
        self.propelled_s = 0.0
        v = resolved.vehicle
        self.buoyancy = 0.0  # trimmed neutral at the start
        pitch = v.find_dofs("translation", 0)
        self.x = pitch[0].trim if pitch else 0.0
        roll = v.find_dofs("rotation") or v.find_dofs("translation", 1)
        self.roll = roll[0].trim if roll else 0.0


class _Planner:
    def __init__(self, resolved: ResolvedMission, cache: SteadyCache) -> None:
        self.r = resolved
        self.m = resolved.mission
        self.v = resolved.vehicle
        self.env = resolved.environment
        self.cache = cache
        self.water, self.still = cache.still_water(self.env)
        spec = self.v.spec
        self.hotel_w = spec.hull.hotel_power_w.value
        self.capacity = spec.battery.capacity_j.value
        self.s = _State(resolved, self.capacity)
        self.z_tab, self.rho_tab, self.p_tab = self.env.density_table
        arrays = self.env.arrays
        self.cur_t, self.cur_z, self.cur_v = arrays[4], arrays[5], arrays[6]
        self.time_varying = len(self.cur_t) > 1
        self._cur_memo: dict[tuple[float, float, float], tuple[float, float]] = {}
        self.reasons: dict[str, None] = {}  # ordered sets
        self.warnings: dict[str, None] = {}
        self.steady: dict[str, SteadyGlide] = {}
        self.steps = 0
        self.last_pair: _Pair | None = None
        self._pairs: dict[tuple[float, float, float], _Pair] = {}
        self._moves: dict[tuple[float, float, float], tuple[float, str | None]] = {}
        self.legs: list[LegPlan] = []
        self.pitch_dofs = [self.v.dofs.index(d) for d in self.v.find_dofs("translation", 0)]
        roll = self.v.find_dofs("rotation") or self.v.find_dofs("translation", 1)
        self.roll_dofs = [self.v.dofs.index(d) for d in roll]
        lo = hi = 0.0
        if spec.buoyancy_engines:
            lo, hi = self.v.net_buoyancy_range_kg(self.env.surface_density)
        self.default_buoyancy = 0.5 * min(-lo, hi)  # as validation assumes

    # water ------------------------------------------------------------------------------------
    def _rho(self, z: float) -> float:
        return float(np.interp(z, self.z_tab, self.rho_tab))

    def _pressure(self, z: float) -> float:
        return float(np.interp(z, self.z_tab, self.p_tab))

    def _current(self, t: float, z0: float, z1: float) -> tuple[float, float]:
        """Horizontal current averaged over the depths between z0 and z1 (the vehicle crosses
        them at a steady rate, so the depth average is the time average); exact for the
        field's piecewise-linear depth profile."""
        lo, hi = min(z0, z1), max(z0, z1)
        key = (t if self.time_varying else 0.0, lo, hi)
        got = self._cur_memo.get(key)
        if got is not None:
            return got
        zs = [lo, *(float(d) for d in self.cur_z if lo < d < hi), hi]
        vals = [_current_ned(self.cur_t, self.cur_z, self.cur_v, t, z)[0] for z in zs]
        if hi - lo < DEPTH_EPS_M:
            got = (vals[0][0], vals[0][1])
        else:
            cn = ce = 0.0
            for k in range(len(zs) - 1):
                dz = zs[k + 1] - zs[k]
                cn += 0.5 * (vals[k][0] + vals[k + 1][0]) * dz
                ce += 0.5 * (vals[k][1] + vals[k + 1][1]) * dz
            got = (cn / (hi - lo), ce / (hi - lo))
        self._cur_memo[key] = got
        return got

    # bookkeeping ------------------------------------------------------------------------------
    def _reason(self, text: str) -> None:
        self.reasons[text] = None

    def _warn(self, text: str) -> None:
        self.warnings[text] = None

    def _use(self, consumer: int, joules: float) -> None:
        s = self.s
        s.energy[consumer] += joules
        s.battery -= joules
        s.battery_min = min(s.battery_min, s.battery)

    def _advance(self, dt: float, vn: float, ve: float, sink: float, thrust_w: float) -> None:
        s = self.s
        s.t += dt
        s.n += vn * dt
        s.e += ve * dt
        s.z += sink * dt
        self._use(_HOTEL, self.hotel_w * dt)
        if thrust_w > 0.0:
            self._use(_THRUST, thrust_w * dt)
            s.propelled_s += dt

    # steady states ----------------------------------------------------------------------------
    def _glide(self, pitch_rad: float, buoyancy_kg: float) -> SteadyGlide:
        g = self.cache.get(
            self.v, self.water, ("glide", pitch_rad, buoyancy_kg),
            lambda: sim_core.steady_glide(
                self.v, pitch_rad=pitch_rad, net_buoyancy_kg=buoyancy_kg, environment=self.still
            ),
        )  # fmt: skip
        label = f"glide(pitch_deg={math.degrees(pitch_rad):.4g}, net_buoyancy_kg="
        label += f"{buoyancy_kg:.4g})"
        self.steady[label] = g
        lim = self.v.spec.limits.glide_speed_mps
        if lim is not None and not lim.value[0] <= g.horizontal_speed_mps <= lim.value[1]:
            self._warn(
                f"{label}: horizontal speed {g.horizontal_speed_mps:.3f} m/s is outside "
                f"{self.v.name}'s glide speeds {lim.value[0]}–{lim.value[1]} m/s"
            )
        return g

    def _pair(self, dive_pitch_deg: float, climb_pitch_deg: float, b: float | None) -> _Pair:
        b = self.default_buoyancy if b is None else b
        key = (dive_pitch_deg, climb_pitch_deg, b)
        if key in self._pairs:
            return self._pairs[key]
        if b <= 0:
            raise _Unplannable(f"{self.v.name} has no buoyancy range to glide on")
        dive = self._glide(-math.radians(dive_pitch_deg), -b)
        climb = self._glide(math.radians(climb_pitch_deg), b)
        self._pairs[key] = pair = _Pair(dive, climb, b)
        return pair

    def _profile_pair(self, p: YoProfile) -> _Pair:
        pair = self._pair(p.dive_pitch_deg, p.climb_pitch_deg, p.net_buoyancy_kg)
        self.last_pair = pair
        return pair

    def _transit_pair(self) -> _Pair:
        """Glides for changing depth outside a yo: the last profile flown, else the mission's
        first, else the yo defaults at the steepest pitch the vehicle holds."""
        if self.last_pair is not None:
            return self.last_pair
        for b in self.m.behaviours:
            if isinstance(b, Yo | Goto) and b.profile is not None:
                try:
                    return self._pair(
                        b.profile.dive_pitch_deg, b.profile.climb_pitch_deg,
                        b.profile.net_buoyancy_kg,
                    )  # fmt: skip
                except Unsolved:
                    break
        last = "no pitch held"
        for pitch in TRANSIT_PITCHES_DEG:
            try:
                pair = self._pair(pitch, pitch, None)
            except Unsolved as e:
                last = e.reason
                continue
            self._warn(
                f"depth changes outside a yo glide at ±{pitch:g}° pitch on "
                f"{pair.buoyancy_kg:.3g} kg (the mission has no yo profile)"
            )
            self.last_pair = pair
            return pair
        raise _Unplannable(f"cannot change depth: no steady glide for {self.v.name} ({last})")

    def _level(self, speed: float, depth: float) -> SteadyLevelFlight:
        lf = self.cache.get(
            self.v, self.water, ("level", speed, depth),
            lambda: steady_level_flight(
                self.v, speed_mps=speed, environment=self.still, depth_m=depth
            ),
        )  # fmt: skip
        self.steady[f"level(speed_mps={speed:.4g}, depth_m={depth:.4g})"] = lf
        lim = self.v.spec.limits.propelled_speed_mps
        if lim is not None and not lim.value[0] <= speed <= lim.value[1]:
            self._warn(
                f"propelled speed {speed:.3g} m/s is outside {self.v.name}'s "
                f"{lim.value[0]}–{lim.value[1]} m/s"
            )
        return lf

    def _thrust_power(self, lf: SteadyLevelFlight, depth: float) -> float:
        """Electrical power of the propulsion thrusters: actuator-disk power on the inflow
        along each thrust axis over the thruster efficiency (as sim_core.core.dynamics)."""
        return self._disk_power(lf.speed_mps, lf.alpha_rad, lf.thrust_n, lf.thrusters, depth)

    def _disk_power(
        self, speed: float, alpha: float, thrust: float, names: tuple[str, ...], depth: float
    ) -> float:
        rho = self._rho(depth)
        vr = (speed * math.cos(alpha), 0.0, speed * math.sin(alpha))
        T = abs(thrust)
        total = 0.0
        for name in names:
            t = self.v.spec.thrusters[self.v.thruster_names.index(name)]
            d = t.direction.value
            ua = (vr[0] * d[0] + vr[1] * d[1] + vr[2] * d[2]) * (1.0 if thrust >= 0 else -1.0)
            area = math.pi * t.disk_diameter_m.value**2 / 4
            ideal = 0.5 * T * (ua + math.sqrt(ua * ua + 2.0 * T / (rho * area)))
            total += max(ideal, 0.0) / t.efficiency.value
        return total

    # actuators ---------------------------------------------------------------------------------
    def _engine_move(self, old: np.ndarray, new: np.ndarray, z: float) -> float:
        """Energy of moving the engines between levels at depth z, as the core books it."""
        rho, p = self._rho(z), self._pressure(z)
        tab = self.v.arrays[10]
        energy = 0.0
        for j, e in enumerate(self.v.spec.buoyancy_engines):
            dL = float(new[j] - old[j])
            if dL == 0.0:
                continue
            zs = tab[j, L.ET_DEPTH]
            mid = 0.5 * float(new[j] + old[j])
            rows = (L.ET_UP, L.ET_UP_PER_LEVEL) if dL > 0 else (L.ET_DOWN, L.ET_DOWN_PER_LEVEL)
            rate = np.interp(z, zs, tab[j, rows[0]]) + np.interp(z, zs, tab[j, rows[1]]) * mid
            if rate <= 0.0:
                self._reason(f"buoyancy engine {e.name} cannot pump at {z:.1f} m")
                continue
            energy += e.move_power_w.value * abs(dL) / rate  # motor power × pumping time
            # only pushing against the sea costs hydraulic work: p·ΔV over the efficiency
            if e.kind == "displacement" and dL > 0:
                energy += p * dL / e.efficiency.value
            elif e.kind == "ballast" and dL < 0:
                energy += p * (-dL) / rho / e.efficiency.value
        return energy

    def _set(
        self, buoyancy: float | None = None, x: float | None = None, roll: float | None = None
    ) -> None:
        """Move the engines and masses to new settings at the present depth, booking it."""
        s = self.s
        if buoyancy is not None and buoyancy != s.buoyancy and self.v.engine_names:
            # the same changes recur at the same depths: the bottom, the top, the surface
            key = (s.buoyancy, buoyancy, s.z)
            if key not in self._moves:
                rho = self._rho(s.z)
                problem = None
                try:
                    new = self.v.engine_levels_for(buoyancy, rho, True, s.z)
                except GlideStationError as e:
                    problem = f"at {s.z:.1f} m: {e.message}"
                    new = self.v.engine_levels_for(buoyancy, rho, False, s.z)
                old = self.v.engine_levels_for(s.buoyancy, rho, False, s.z)
                self._moves[key] = (self._engine_move(old, new, s.z), problem)
            energy, problem = self._moves[key]
            if problem:
                self._reason(problem)
            self._use(_ENGINE, energy)
            s.buoyancy = buoyancy
        dofs = self.v.arrays[8]
        for target, attr, rows in ((x, "x", self.pitch_dofs), (roll, "roll", self.roll_dofs)):
            if target is None or target == getattr(s, attr):
                continue
            travel = abs(target - getattr(s, attr))
            self._use(
                _MASSES, sum(dofs[k, L.DOF_POWER] * travel / dofs[k, L.DOF_RATE] for k in rows)
            )
            setattr(s, attr, target)

    def _level_roll(self) -> float:
        return self.v.dofs[self.roll_dofs[0]].trim if self.roll_dofs else 0.0

    def _begin_dive(self, pair: _Pair) -> None:
        self._set(-pair.buoyancy_kg, pair.dive.moving_mass_x_m, self._level_roll())
        self.s.mode = "dive"
        self.s.yos += 1

    def _begin_climb(self, pair: _Pair) -> None:
        self._set(pair.buoyancy_kg, pair.climb.moving_mass_x_m, self._level_roll())
        self.s.mode = "climb"

    # motion ------------------------------------------------------------------------------------
    def _fly(
        self,
        *,
        u: float,
        sink: float,
        z_end: float | None = None,
        duration: float | None = None,
        target: tuple[float, float] | None = None,
        correction: bool = True,
        u_est: float = 0.0,
        c_est: tuple[float, float] = (0.0, 0.0),
        capture_m: float = 30.0,
        thrust_w: float = 0.0,
    ) -> bool:
        """Fly at horizontal speed u through the water and ``sink`` m/s down, to depth z_end
        (or for a duration, or until arrival when level); toward ``target`` when given, else
        on the present heading. True when the target was reached (the flight stops there)."""
        s = self.s
        if sink != 0.0 and z_end is not None:
            remaining = max((z_end - s.z) / sink, 0.0)
        else:
            remaining = math.inf if duration is None else duration
        while remaining > 1e-9:
            self.steps += 1
            if self.steps > MAX_STEPS:
                raise _Unplannable("the plan needs too many steps (a leg making almost no way)")
            R = 0.0
            an = ae = 0.0
            if target is not None:
                dn, de = target[0] - s.n, target[1] - s.e
                R = math.hypot(dn, de)
                if R < 1e-6:
                    s.n, s.e = target
                    return True
                an, ae = dn / R, de / R
                hn, he = self._heading(an, ae, correction, u_est, c_est)
            else:
                hn, he = math.cos(s.heading), math.sin(s.heading)
            dt = remaining
            if self.time_varying:
                dt = min(dt, MAX_STEP_S)
            for _ in range(2):  # a shorter step samples the current over its own depths
                z1 = s.z if sink == 0.0 else s.z + sink * dt
                cn, ce = self._current(s.t, s.z, z1)
                vn, ve = u * hn + cn, u * he + ce
                if target is None:
                    break
                lateral = abs(-vn * ae + ve * an)
                if lateral < 1e-12 or lateral * dt <= LATERAL_SHARE * capture_m:
                    break
                dt = LATERAL_SHARE * capture_m / lateral
            if u > 0.0:
                s.heading = math.atan2(he, hn)
            if target is not None:
                closing = vn * an + ve * ae
                if closing > 0.0 and closing * dt >= R:
                    self._advance(R / closing, 0.0, 0.0, sink, thrust_w)
                    s.n, s.e = target
                    return True
            if not math.isfinite(dt):
                raise _NoWay("the current holds the vehicle off the waypoint: it never arrives")
            self._advance(dt, vn, ve, sink, thrust_w)
            remaining -= dt
        if z_end is not None and sink != 0.0:
            s.z = z_end
        return False

    def _heading(
        self, an: float, ae: float, correction: bool, u_est: float, c_est: tuple[float, float]
    ) -> tuple[float, float]:
        """Heading through the water toward a bearing: crabbed into the estimated current to
        hold the track, or straight at it (pursuit) without correction."""
        across = -c_est[0] * ae + c_est[1] * an  # to starboard of the track
        along = c_est[0] * an + c_est[1] * ae
        if not correction:
            if u_est <= math.hypot(*c_est) + MIN_PROGRESS_MPS:
                raise _NoWay(
                    f"current {math.hypot(*c_est):.3f} m/s is as fast as the vehicle "
                    f"({u_est:.3f} m/s) and current correction is off: it cannot reach the "
                    "waypoint"
                )
            return an, ae
        if abs(across) >= u_est:
            raise _NoWay(
                f"cross-track current {abs(across):.3f} m/s is faster than the vehicle "
                f"({u_est:.3f} m/s through the water): it cannot hold the track"
            )
        sd = -across / u_est
        cd = math.sqrt(1.0 - sd * sd)
        made_good = u_est * cd + along
        if made_good <= MIN_PROGRESS_MPS:
            raise _NoWay(
                f"current too strong to make progress: {made_good:.3f} m/s made good toward "
                f"the waypoint ({along:.3f} m/s along the track, vehicle {u_est:.3f} m/s)"
            )
        return cd * an - sd * ae, cd * ae + sd * an

    def _track_info(
        self, target: tuple[float, float], correction: bool, u_est: float, c: tuple[float, float]
    ) -> float | None:
        """Crab angle at the leg's start (heading minus track, + to starboard)."""
        dn, de = target[0] - self.s.n, target[1] - self.s.e
        R = math.hypot(dn, de)
        if R < 1e-6:
            return 0.0
        try:
            hn, he = self._heading(dn / R, de / R, correction, u_est, c)
        except Unsolved:
            return None
        d = math.atan2(he, hn) - math.atan2(de, dn)
        return (d + math.pi) % (2 * math.pi) - math.pi

    def _bottom(self, p: YoProfile) -> float:
        bottom = p.bottom_depth_m
        if self.env.bathymetry is not None:
            alt = max(p.min_altitude_m or 0.0, self.m.safety.min_altitude_m)
            bottom = min(bottom, self.env.seabed_depth_at(self.s.n, self.s.e) - alt)
        return bottom

    def _surfacing_due(self) -> bool:
        trig, s = self.m.surfacing, self.s
        return (trig.every_yos is not None and s.yos_since_surface >= trig.every_yos) or (
            trig.every_s is not None and s.t - s.last_surface_t >= trig.every_s
        )

    def _hold_surface(self, hold_s: float) -> None:
        cn, ce = self._current(self.s.t, 0.0, 0.0)
        self._advance(hold_s, cn, ce, 0.0, 0.0)  # drifting while it fixes and calls
        s = self.s
        s.surfacings += 1
        s.yos_since_surface = 0
        s.last_surface_t = s.t
        s.surface_pending = False
        s.mode = None

    def _change_depth(
        self,
        z_target: float,
        target: tuple[float, float] | None = None,
        correction: bool = True,
        capture_m: float = 30.0,
    ) -> None:
        """Glide to a depth outside a yo, toward a target when given; past it, circle."""
        s = self.s
        if abs(z_target - s.z) < DEPTH_EPS_M:
            s.z = z_target
            return
        pair = self._transit_pair()
        if z_target > s.z:
            self._set(-pair.buoyancy_kg, pair.dive.moving_mass_x_m, self._level_roll())
            g = pair.dive
        else:
            self._set(pair.buoyancy_kg, pair.climb.moving_mass_x_m, self._level_roll())
            g = pair.climb
        sink = -g.vertical_speed_mps
        u_est = pair.yo_speed_mps
        c_est = self._current(s.t, s.z, z_target)
        try:
            arrived = self._fly(
                u=g.horizontal_speed_mps, sink=sink, z_end=z_target, target=target,
                correction=correction, u_est=u_est, c_est=c_est, capture_m=capture_m,
            )  # fmt: skip
        except _NoWay:  # the glide cannot make way here: change depth drifting, motor after
            arrived = True
        if arrived and abs(s.z - z_target) > DEPTH_EPS_M:
            self._fly(u=0.0, sink=sink, z_end=z_target)
        s.mode = None

    def _vertical_transit(self, z_target: float, slow_down: bool, tolerance_m: float) -> None:
        """Straight up or down on the buoyancy engine, as vehicles with heave jets hover."""
        s = self.s
        dz = z_target - s.z
        b_full, w_full = self.cache.get(
            self.v, self.water, ("vertical", dz < 0),
            lambda: vertical_transit.full_speed(self.v, self.still, dz < 0),
        )  # fmt: skip
        if w_full <= 0.0:
            raise _Unplannable(f"{self.v.name} has no vertical transit on buoyancy here")
        swing = self.v.engine_swing_time_s(b_full, self._rho(0.0))
        dt = vertical_transit.transit_time_s(
            dz, b_full, w_full, swing, slow_down=slow_down, tolerance_m=tolerance_m
        )
        if dt > 0.0:
            self._set(b_full)
            power, vn, ve = self._station_keeping(i=None, depth=0.5 * (s.z + z_target))
            self._advance(dt, vn, ve, dz / dt, power)
        s.z = z_target
        s.mode = None

    def _surface(self, hold_s: float, final: bool = False) -> None:
        """Climb to the surface from wherever the vehicle is, and hold there."""
        s = self.s
        if s.z > DEPTH_EPS_M and self.v.changes_depth_vertically:
            self._vertical_transit(0.0, slow_down=False, tolerance_m=AT_SURFACE_M)
        elif s.z > DEPTH_EPS_M:
            self._change_depth(0.0)
        if final:
            s.surfacings += 1
            s.mode = None
        else:
            self._hold_surface(hold_s)

    # behaviours --------------------------------------------------------------------------------
    def _yo_loop(
        self,
        pair: _Pair,
        p: YoProfile,
        *,
        target: tuple[float, float] | None = None,
        n_yos: int | None = None,
        correction: bool = True,
        capture_m: float = 30.0,
    ) -> None:
        s = self.s
        top = p.top_depth_m
        trig = self.m.surfacing
        dives = 0
        if s.mode is None:
            s.top_done = False
            if s.z < self._bottom(p) - DEPTH_EPS_M:
                self._begin_dive(pair)
                dives += 1
            else:
                self._begin_climb(pair)
        elif s.mode == "climb" and s.top_done:  # at the top where the last yo behaviour ended
            s.top_done = False
            if self._surfacing_due():
                s.surface_pending = True
            else:
                self._begin_dive(pair)
                dives += 1
        while True:
            if s.mode == "dive":
                z_end = self._bottom(p)
                if z_end <= top + DEPTH_EPS_M:
                    raise _Unplannable(
                        f"the seabed at ({s.n:.0f}, {s.e:.0f}) m leaves no room for the "
                        f"{top:g}–{p.bottom_depth_m:g} m band"
                    )
                g = pair.dive
            else:
                z_end = 0.0 if s.surface_pending else top
                g = pair.climb
            if (s.mode == "dive" and s.z < z_end) or (s.mode == "climb" and s.z > z_end):
                arrived = self._fly(
                    u=g.horizontal_speed_mps, sink=-g.vertical_speed_mps, z_end=z_end,
                    target=target, correction=correction, u_est=pair.yo_speed_mps,
                    c_est=self._current(s.t, top, p.bottom_depth_m), capture_m=capture_m,
                )  # fmt: skip
                if arrived:
                    return
            # the inflection or surfacing at the end of this stretch
            if s.mode == "dive":
                self._begin_climb(pair)
            elif z_end == 0.0:
                self._hold_surface(trig.gps_fix_s + trig.comms_s)
                self._begin_dive(pair)
                dives += 1
            else:
                s.yos_since_surface += 1
                if n_yos is not None and dives >= n_yos:
                    s.top_done = True
                    return
                if self._surfacing_due():
                    s.surface_pending = True
                else:
                    self._begin_dive(pair)
                    dives += 1

    def _glide_leg(self, b: Goto, wp: tuple[float, float]) -> dict[str, Any]:
        assert b.profile is not None
        pair = self._profile_pair(b.profile)
        s = self.s
        c = self._current(s.t, b.profile.top_depth_m, b.profile.bottom_depth_m)
        info = {
            "horizontal_speed_mps": pair.yo_speed_mps,
            "current_ne_mps": c,
            "crab_angle_rad": self._track_info(wp, b.current_correction, pair.yo_speed_mps, c),
        }
        self._yo_loop(
            pair, b.profile, target=wp, correction=b.current_correction,
            capture_m=b.capture_radius_m,
        )  # fmt: skip
        return info

    def _propelled_leg(
        self, wp: tuple[float, float], speed: float, depth: float, correction: bool,
        capture_m: float, surface_on_timer: bool = True,
    ) -> dict[str, Any]:  # fmt: skip
        s = self.s
        lf = self._level(speed, depth)
        power = self._thrust_power(lf, depth)
        self._change_depth(depth, wp, correction, capture_m)
        c = self._current(s.t, depth, depth)
        info = {
            "horizontal_speed_mps": speed,
            "current_ne_mps": c,
            "crab_angle_rad": self._track_info(wp, correction, speed, c),
            "thrust_n": lf.thrust_n,
            "thruster_power_w": power,
        }
        every = self.m.surfacing.every_s if surface_on_timer else None
        resurfaced = False
        while True:
            self._set(0.0, lf.moving_mass_x_m, self._level_roll())
            s.mode = None
            due = None if every is None else max(every - (s.t - s.last_surface_t), 0.0)
            if resurfaced and due is not None and due <= 0.0:
                raise _Unplannable(
                    f"surfacing every {every:g} s leaves no time at {depth:g} m: the way down "
                    "takes longer"
                )
            arrived = self._fly(
                u=speed, sink=0.0, duration=due, target=wp, correction=correction,
                u_est=speed, c_est=self._current(s.t, depth, depth), capture_m=capture_m,
                thrust_w=power,
            )  # fmt: skip
            if arrived:
                return info
            trig = self.m.surfacing
            self._surface(trig.gps_fix_s + trig.comms_s)
            self._change_depth(depth, wp, correction, capture_m)
            resurfaced = True

    def _goto(self, i: int, b: Goto) -> None:
        for j, wp in enumerate(self.r.waypoints[i]):
            # a hybrid leg yo-yos with the propeller holding speed_mps through the water (as the
            # runner flies it): its time and thrust are those of propelled flight at that speed
            kind = "glide" if b.leg_mode == "glide" else "propelled"
            start = self._snapshot()
            notes: list[str] = []
            info: dict[str, Any] = {}
            eta = None
            planned = True
            try:
                if kind == "glide":
                    info = self._glide_leg(b, wp)
                if kind == "propelled":
                    assert b.speed_mps is not None and b.depth_m is not None
                    t0 = self.s.t
                    info = self._propelled_leg(
                        wp, b.speed_mps, b.depth_m, b.current_correction, b.capture_radius_m
                    )
                    if b.leg_mode == "hybrid" and b.profile is not None:
                        self._hybrid_yos(b.profile, self.s.t - t0, b.speed_mps)
                eta = self.s.t
                if self.m.surfacing.at_waypoints:
                    trig = self.m.surfacing
                    self._surface(trig.gps_fix_s + trig.comms_s)
            except Unsolved as e:
                planned = False
                notes.append(e.reason)
                self._reason(f"behaviours[{i}].waypoints[{j}]: {e.reason}")
                self.s.n, self.s.e = wp  # plan on from the waypoint
                self.s.mode = None
            self._leg(i, kind, j, start, eta, planned, notes, info, target=wp)
        if b.leg_mode == "hybrid":
            self._warn(
                "hybrid legs are planned as propelled flight at speed_mps and depth_m; the "
                "buoyancy engine's yo-yo energy on them is not included"
            )

    def _hybrid_yos(self, p: YoProfile, duration: float, speed: float) -> None:
        """The buoyancy engine still yo-yos on a hybrid leg: its pumping, at the band's ends.

        The propeller drives the glide path at ``speed`` through the water, so the vehicle
        crosses the band faster than the unpowered glide, by the ratio of the speeds.
        """
        pair = self._profile_pair(p)
        band = self._bottom(p) - p.top_depth_m

        def crossing(g: SteadyGlide) -> float:
            return band / (abs(g.vertical_speed_mps) * max(speed / g.speed_mps, 1.0))

        period = crossing(pair.dive) + crossing(pair.climb)
        n = duration / period
        b = pair.buoyancy_kg
        for z, old, new in ((self._bottom(p), -b, b), (p.top_depth_m, b, -b)):
            rho = self._rho(z)
            levels_old = self.v.engine_levels_for(old, rho, False, z)
            levels_new = self.v.engine_levels_for(new, rho, False, z)
            self._use(_ENGINE, n * self._engine_move(levels_old, levels_new, z))
        self.s.yos += int(n)

    def _yo(self, i: int, b: Yo) -> dict[str, Any]:
        if b.heading_deg is not None:
            self.s.heading = math.radians(b.heading_deg)
        pair = self._profile_pair(b.profile)
        c = self._current(self.s.t, b.profile.top_depth_m, b.profile.bottom_depth_m)
        self._yo_loop(pair, b.profile, n_yos=b.count)
        return {"horizontal_speed_mps": pair.yo_speed_mps, "current_ne_mps": c}

    def _spiral(self, i: int, b: Spiral) -> dict[str, Any]:
        s = self.s
        z0, z1 = s.z, b.target_depth_m
        if abs(z1 - z0) < DEPTH_EPS_M:
            return {}
        sign = 1.0 if z1 < z0 else -1.0  # climbing spirals are buoyant and nose up
        B = sign * (b.net_buoyancy_kg or self.default_buoyancy)
        pitch = sign * math.radians(b.pitch_deg)
        glide = self._glide(pitch, B)
        rot = self.v.find_dofs("rotation")
        lat = self.v.find_dofs("translation", 1)
        if rot:
            hi = rot[0].travel[1]
            setting = math.radians(b.roll_mass_deg) if b.roll_mass_deg else 0.5 * hi
        elif lat:
            setting = 0.5 * lat[0].travel[1]
            if b.roll_mass_deg:
                self._warn(
                    f"behaviours[{i}].roll_mass_deg: {self.v.name}'s roll mass slides sideways; "
                    "planned at half its travel"
                )
        else:
            raise _Unplannable(f"{self.v.name} has no roll mass to spiral with")
        want = 1.0 if b.direction == "starboard" else -1.0
        x = glide.moving_mass_x_m

        def solve(roll: float) -> sim_core.SteadySpiral:
            return self.cache.get(
                self.v, self.water, ("spiral", B, x, roll),
                lambda: sim_core.steady_spiral(
                    self.v, net_buoyancy_kg=B, moving_mass_x_m=x, moving_mass_roll=roll,
                    environment=self.still,
                ),
            )  # fmt: skip

        sp = solve(setting)
        if sp.turn_rate_rps * want < 0:  # the roll mass's sign convention is the vehicle's
            setting = -setting
            sp = solve(setting)
        self.steady[
            f"spiral(net_buoyancy_kg={B:.4g}, moving_mass_x_m={x:.4g}, roll={setting:.4g})"
        ] = sp
        thrust_w = 0.0
        if b.differential_thrust_n > 0 and len(self.v.propulsion_thrusters()) >= 2:
            # one thruster of the pair pushes; its turn-tightening is not in the steady spiral
            outer = (self.v.propulsion_thrusters()[0],)
            thrust_w = self._disk_power(
                sp.speed_mps, sp.alpha_rad, b.differential_thrust_n, outer, s.z
            )
            self._warn(
                f"behaviours[{i}].differential_thrust_n: its energy is planned, its tighter "
                "turn and faster descent are not"
            )
        r_min = self.v.spec.limits.min_turn_radius_m
        if r_min is not None and sp.turn_radius_m < r_min.value:
            self._warn(
                f"behaviours[{i}]: spiral radius {sp.turn_radius_m:.1f} m is below "
                f"{self.v.name}'s {r_min.value} m"
            )
        self._set(B, x, setting)
        # circling in place: over whole turns only the current moves the vehicle
        self._fly(u=0.0, sink=-sp.vertical_speed_mps, z_end=z1, thrust_w=thrust_w)
        s.mode = None
        return {"horizontal_speed_mps": sp.horizontal_speed_mps}

    def _hover(self, i: int, b: Hover) -> dict[str, Any]:
        s = self.s
        if self.v.changes_depth_vertically:
            self._vertical_transit(b.depth_m, slow_down=True, tolerance_m=b.depth_tolerance_m)
        else:
            self._change_depth(b.depth_m)
        pitch = self.v.find_dofs("translation", 0)
        self._set(0.0, pitch[0].trim if pitch else None, self._level_roll())
        info: dict[str, Any] = {"current_ne_mps": self._current(s.t, b.depth_m, b.depth_m)}
        power, vn, ve = self._station_keeping(i, b.depth_m, info)
        self._use(_ENGINE, self._trim_energy(b.depth_m, b.duration_s))
        self._advance(b.duration_s, vn, ve, 0.0, power)
        s.mode = None
        return info

    def _station_keeping(
        self, i: int | None, depth: float, info: dict[str, Any] | None = None
    ) -> tuple[float, float, float]:
        """(thruster power, drift north, drift east) holding a position against the current:
        level flight into the current at its speed, or drifting with it when that fails."""
        s = self.s
        cn, ce = self._current(s.t, depth, depth)
        speed = math.hypot(cn, ce)
        if not self.v.propulsion_thrusters() or speed <= HOLD_CURRENT_MPS:
            return 0.0, cn, ce
        try:
            lf = self._level(speed, depth)
        except Unsolved as e:
            if i is not None:
                self._warn(f"behaviours[{i}]: cannot hold station ({e.reason}); drifting")
            return 0.0, cn, ce
        self._set(x=lf.moving_mass_x_m)
        power = self._thrust_power(lf, depth)
        s.heading = math.atan2(-ce, -cn)
        if info is not None:
            info.update(thrust_n=lf.thrust_n, thruster_power_w=power)
        return power, 0.0, 0.0

    def _trim_energy(self, z: float, duration: float) -> float:
        levels = (
            self.v.engine_levels_for(0.0, self._rho(z), False, z) if self.v.engine_names else None
        )
        if levels is None:
            return 0.0
        step = np.array([e.resolution.value for e in self.v.spec.buoyancy_engines])
        per_cycle = self._engine_move(levels, levels + step, z) + self._engine_move(
            levels + step, levels, z
        )
        return per_cycle * duration / HOVER_TRIM_PERIOD_S

    def _dock(self, i: int, b: Dock) -> dict[str, Any]:
        if not self.v.propulsion_thrusters():
            raise _Unplannable(f"{self.v.name} has no propulsion to dock with")
        s = self.s
        station = self.r.stations[i]
        depth = b.station.depth_m
        info = self._propelled_leg(
            self._short_of(station, b.gates.final_approach_m), b.approach_speed_mps, depth,
            True, b.cross_track_limit_m, surface_on_timer=False,
        )  # fmt: skip
        self._propelled_leg(
            station, b.final_speed_mps, depth, True, b.cross_track_limit_m,
            surface_on_timer=False,
        )  # fmt: skip
        s.heading = math.radians(b.station.heading_deg)
        # docked: the station charges the battery while the hotel load runs on
        self._advance(b.recharge_s, 0.0, 0.0, 0.0, 0.0)
        before = s.battery
        s.battery = min(self.capacity, s.battery + b.recharge_power_w * b.recharge_s)
        s.recharged += s.battery - before
        self._advance(b.upload_s, 0.0, 0.0, 0.0, 0.0)
        s.mode = None
        return info

    def _short_of(self, station: tuple[float, float], gap: float) -> tuple[float, float]:
        dn, de = station[0] - self.s.n, station[1] - self.s.e
        dist = math.hypot(dn, de)
        if dist <= gap:
            return (self.s.n, self.s.e)
        return (station[0] - dn / dist * gap, station[1] - de / dist * gap)

    # legs --------------------------------------------------------------------------------------
    def _snapshot(self) -> tuple:
        s = self.s
        return (s.t, s.n, s.e, s.z, list(s.energy), s.yos, s.surfacings, s.propelled_s)

    def _leg(
        self,
        i: int,
        kind: str,
        waypoint: int | None,
        start: tuple,
        eta: float | None,
        planned: bool,
        notes: list[str],
        info: dict[str, Any],
        target: tuple[float, float] | None = None,
    ) -> None:
        s = self.s
        t0, n0, e0, z0, en0, yos0, surf0, prop0 = start
        eta = s.t if eta is None else eta
        end = target if target is not None else (s.n, s.e)
        distance = math.hypot(end[0] - n0, end[1] - e0)
        ground = distance / (eta - t0) if planned and eta > t0 else None
        self.legs.append(
            LegPlan(
                behaviour=i,
                kind=kind,
                waypoint=waypoint,
                start_ne_m=(n0, e0),
                end_ne_m=(s.n, s.e),
                start_depth_m=z0,
                end_depth_m=s.z,
                distance_m=distance,
                start_s=t0,
                eta_s=eta,
                end_s=s.t,
                yos=s.yos - yos0,
                surfacings=s.surfacings - surf0,
                energy=Energy.from_list([a - b for a, b in zip(s.energy, en0, strict=True)]),
                horizontal_speed_mps=info.get("horizontal_speed_mps"),
                ground_speed_mps=ground,
                crab_angle_rad=info.get("crab_angle_rad"),
                current_ne_mps=info.get("current_ne_mps"),
                propelled_s=s.propelled_s - prop0,
                thrust_n=info.get("thrust_n"),
                thruster_power_w=info.get("thruster_power_w"),
                planned=planned,
                notes=tuple(notes),
            )
        )

    def run(self) -> Plan:
        handlers: dict[type, Callable[[int, Any], dict[str, Any] | None]] = {
            Yo: self._yo,
            Spiral: self._spiral,
            Hover: self._hover,
            Dock: self._dock,
        }
        for i, b in enumerate(self.m.behaviours):
            if isinstance(b, Goto):
                self._goto(i, b)
                continue
            start = self._snapshot()
            notes: list[str] = []
            info: dict[str, Any] = {}
            planned = True
            try:
                if isinstance(b, Surface):
                    self._surface(b.gps_fix_s + b.comms_s)
                else:
                    info = handlers[type(b)](i, b) or {}
            except Unsolved as e:
                planned = False
                notes.append(e.reason)
                self._reason(f"behaviours[{i}] ({b.type}): {e.reason}")
                self.s.mode = None
            self._leg(i, b.type, None, start, None, planned, notes, info)
        if self.s.z > DEPTH_EPS_M:  # missions end at the surface, where the vehicle is found
            start = self._snapshot()
            try:
                self._surface(0.0, final=True)
                self._leg(-1, "recovery", None, start, None, True, [], {})
            except Unsolved as e:
                self._reason(f"recovery: {e.reason}")
                self._leg(-1, "recovery", None, start, None, False, [e.reason], {})
        return self._verdict()

    def _verdict(self) -> Plan:
        s = self.s
        safety = self.m.safety
        complete = all(leg.planned for leg in self.legs)
        reserve_j = safety.battery_reserve * self.capacity
        if s.battery_min < reserve_j:
            where = "runs out" if s.battery_min < 0 else "falls"
            self._reason(
                f"battery {where} to {s.battery_min / self.capacity:.1%} of its "
                f"{self.capacity / 1e6:.3g} MJ, below the {safety.battery_reserve:.0%} reserve"
            )
        if safety.timeout_s is not None and s.t > safety.timeout_s:
            self._reason(f"the plan takes {s.t:.0f} s, beyond safety.timeout_s {safety.timeout_s}")
        return Plan(
            mission=self.m.name,
            vehicle=self.v.name,
            legs=tuple(self.legs),
            duration_s=s.t,
            energy=Energy.from_list(s.energy),
            recharged_j=s.recharged,
            battery_capacity_j=self.capacity,
            battery_end_j=s.battery,
            battery_min_j=s.battery_min,
            battery_reserve=safety.battery_reserve,
            fits=not self.reasons,
            complete=complete,
            reasons=tuple(self.reasons),
            warnings=tuple(self.warnings),
            steady=tuple(self.steady.items()),
        )


def plan_mission(resolved: ResolvedMission, *, cache: SteadyCache | None = None) -> Plan:
    """Predict a resolved mission from steady states: legs, ETAs, dives, energy, battery.

    ``cache`` keeps steady solutions between plans; by default each plan solves its own.
    """
    return _Planner(resolved, cache if cache is not None else SteadyCache()).run()


def check_fits(resolved: ResolvedMission, *, cache: SteadyCache | None = None) -> Plan:
    """The plan, or a ``MissionError`` when the mission does not fit the battery or its limits
    (the validation step that needs the predictions)."""
    plan = plan_mission(resolved, cache=cache)
    if not plan.fits:
        issues = []
        soc = round(plan.battery_min_j / plan.battery_capacity_j, 4)
        for reason in plan.reasons:
            if reason.startswith("behaviours["):
                issues.append(Issue(reason.split(":")[0], None, reason))
            elif reason.startswith("battery"):
                issues.append(Issue("battery", soc, reason))
            elif "timeout" in reason:
                issues.append(Issue("safety.timeout_s", plan.duration_s, reason))
            else:
                issues.append(Issue("(mission)", None, reason))
        raise MissionError(issues)
    return plan


def plan_file(path: str | Path) -> dict[str, Any]:
    """Load, validate and plan a mission file; the plan as a JSON-friendly dict.

    A mission that does not validate raises ``MissionError`` naming its fields.
    """
    return plan_mission(resolve(load_mission(path))).as_dict()

"""Flying a mission in the full simulation: behaviours → setpoints → control → physics.

The runner is the controller callable of ``sim_core.simulate``: every control period it reads
the navigation picture, lets the safety layer and the surfacing triggers have their say, steps
the active behaviour and turns its setpoint into actuator commands. Physics runs in the compiled
core between control updates. Docking holds the vehicle at the station (recharging, uploading)
without integrating; long missions are flown in chunks so memory stays bounded.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any, Literal

import numpy as np

import sim_core
from sim_core import InitialState, StopRun, Trajectory
from sim_core.core.layout import ENERGY_HOTEL
from sim_core.sensors import SensorSuite
from sim_core.simulation import actuator_names, initial_state

from .behaviours import (
    Behaviour,
    Context,
    DockBehaviour,
    GotoBehaviour,
    HoverBehaviour,
    SpiralBehaviour,
    SurfaceBehaviour,
    YoBehaviour,
)
from .control.backstepping import BacksteppingController
from .control.vehicle_controller import VehicleController
from .events import Event, EventLog
from .navigation import Nav, read_nav
from .safety import SafetyMonitor
from .schema import Dock, Goto, Hover, Spiral, Surface, Yo
from .setpoint import Setpoint
from .validation import ResolvedMission

CHUNK_S = 6 * 3600.0  # simulate in pieces of this length
ABORT_ALLOWANCE_S = 3 * 3600.0  # time given to an abort to reach the surface
DEFAULT_CONTROL_DT = 1.0
SAME_ORIGIN_M = 1.0  # a revision whose origin moved less than this may replace a live run's


@dataclass
class MissionResult:
    status: str  # completed, aborted or failed
    reason: str
    events: list[Event]
    trajectory: Trajectory
    summary: dict[str, Any] = field(default_factory=dict)


def build_behaviours(resolved: ResolvedMission) -> list[Behaviour]:
    out: list[Behaviour] = []
    for i, b in enumerate(resolved.mission.behaviours):
        if isinstance(b, Yo):
            out.append(YoBehaviour(b))
        elif isinstance(b, Goto):
            out.append(GotoBehaviour(b, resolved.waypoints[i]))
        elif isinstance(b, Spiral):
            out.append(SpiralBehaviour(b))
        elif isinstance(b, Hover):
            out.append(HoverBehaviour(b))
        elif isinstance(b, Surface):
            out.append(SurfaceBehaviour(b.gps_fix_s, b.comms_s, glide_up=False))
        elif isinstance(b, Dock):
            out.append(DockBehaviour(b, resolved.stations[i], resolved.mission.seed))
    return out


class MissionRunner:
    def __init__(
        self,
        resolved: ResolvedMission,
        dt: float | None = None,
        record_dt: float = 1.0,
        speed_factor: float | None = None,
        progress: Callable[[float, float], None] | None = None,
        navigation: str = "truth",
        controller: Literal["pid", "backstepping"] = "pid",
    ) -> None:
        """``navigation``: "truth" flies on the simulated state; "dead_reckoning" on the
        vehicle's sensors (position dead-reckoned under water, reset by GPS at the surface, the
        depth-averaged current estimated from each surfacing)."""
        if navigation not in ("truth", "dead_reckoning"):
            raise ValueError(f"navigation must be 'truth' or 'dead_reckoning', got {navigation!r}")
        self.resolved = resolved
        self.vehicle = resolved.vehicle
        self.env = resolved.environment
        spec = self.vehicle.spec
        self.control_dt = spec.control.period_s.value if spec.control else DEFAULT_CONTROL_DT
        default_dt = spec.control.physics_dt_s.value if spec.control else 0.1
        self.dt = dt or min(default_dt, self.control_dt)
        self.record_dt = record_dt
        self.speed_factor = speed_factor
        self.progress = progress
        self.events = EventLog()
        self.ctx = Context(resolved, self.events, control_dt=self.control_dt)
        if controller not in ("pid", "backstepping"):
            raise ValueError(f"controller must be 'pid' or 'backstepping', not {controller!r}")
        # hover and propelled loops: the default PID/allocation or the thesis' adaptive design
        kind = BacksteppingController if controller == "backstepping" else VehicleController
        self.controller = kind(self.vehicle, self.env)
        m = resolved.mission
        self.queue = build_behaviours(resolved)
        self.sensors = SensorSuite(seed=m.seed) if navigation == "dead_reckoning" else None
        if self.sensors is not None and self.sensors.dead_reckoning is not None:
            self.sensors.dead_reckoning.set_position(0.0, *resolved.start_ne)
        self.stack: list[Behaviour] = []  # interrupts (surfacing, abort) above the queue
        self.active: Behaviour | None = None
        self.safety = SafetyMonitor(m.safety, resolved.max_depth_m, spec.battery.capacity_j.value)
        self.status: str | None = None
        self.reason = ""
        self.aborting = False
        self.docked_hold: tuple[float, float] | None = None  # (seconds, recharge W)
        self.base = self.vehicle.trim_commands(self.env.surface_density)
        self.u = self.vehicle.command_vector(self.base)
        self.faults = sorted(m.safety.faults, key=lambda f: f.t_s)
        self.setpoints: list[tuple[float, Setpoint]] = []
        self._wall0 = 0.0
        self.control_wall_s = 0.0  # wall time spent in guidance and control
        # past the timeout the safety layer aborts; the horizon leaves time to come up
        self._horizon = (m.safety.timeout_s or 30 * 86400.0) + ABORT_ALLOWANCE_S

    # the control cycle -------------------------------------------------------------------------
    def _energy(self, x: np.ndarray) -> float:
        """Net energy taken from the battery: drawn so far less what docking put back."""
        return float(x[self.vehicle.state_offsets["energy"]].sum()) - self.ctx.recharged_j

    def _next(self) -> Behaviour | None:
        if self.stack:
            b = self.stack[-1]
        elif self.queue:
            b = self.queue[0]
        else:
            return None
        if b is not self.active:
            self.active = b
            b.start(self.ctx)
            self.safety.progress_reset(self.ctx.nav.t_s if self.ctx.nav else 0.0)
        return b

    def _finish_active(self) -> None:
        if self.stack and self.active is self.stack[-1]:
            self.stack.pop()
        elif self.queue and self.active is self.queue[0]:
            self.queue.pop(0)
        self.active = None

    def jump(self, behaviour: int, waypoint: int = 0, item: int | None = None) -> None:
        """Continue from behaviour ``behaviour`` (a goto from its waypoint ``waypoint``),
        skipping or repeating what lies between. The behaviour flying now ends where it is; an
        interrupt under way (a surfacing) finishes first. ``item`` names the target in the
        event (a MAVLink mission item). Raises ValueError, changing nothing, for a place the
        mission does not have or a run that is aborting or over."""
        target = self._continue_from(behaviour, waypoint, item)
        self.ctx.event("jump", f"jumped to {target}", **self._place(behaviour, waypoint, item))

    def replace(
        self, resolved: ResolvedMission, behaviour: int = 0, waypoint: int = 0,
        item: int | None = None, revision: int | None = None,
    ) -> None:  # fmt: skip
        """Fly another revision of the mission from now on, from behaviour ``behaviour`` (a
        goto from its waypoint ``waypoint``) as ``jump`` does. The run keeps its vehicle,
        environment and faults; the safety limits and surfacing triggers become the new
        revision's. Raises ValueError, changing nothing, for a revision of another vehicle or
        origin, or a place it does not have."""
        if resolved.vehicle.name != self.vehicle.name:
            raise ValueError(f"the run flies {self.vehicle.name}, not {resolved.vehicle.name}")
        here = self.resolved.frame
        moved = math.hypot(*resolved.frame.to_local(here.lat_deg, here.lon_deg))
        if moved > SAME_ORIGIN_M:  # the run's state is in its own local frame
            raise ValueError(f"the revision's origin is {moved:.0f} m from the run's")
        previous = self.resolved
        # the state integrates in the run's frame with its own vehicle and environment objects
        self.resolved = replace(resolved, vehicle=self.vehicle, environment=self.env)
        try:
            target = self._continue_from(behaviour, waypoint, item)
        except ValueError:
            self.resolved = previous
            raise
        self.ctx.resolved = self.resolved
        self.safety.limits = resolved.mission.safety
        self.safety.max_depth_m = resolved.max_depth_m
        named = f"mission revision {revision}" if revision is not None else "a new mission"
        self.ctx.event("mission_replaced", f"{named}: flying from {target}",
                       revision=revision, **self._place(behaviour, waypoint, item))  # fmt: skip

    def _continue_from(self, behaviour: int, waypoint: int, item: int | None) -> str:
        """Make the queue the mission's behaviours from ``behaviour`` on; the target named."""
        count = len(self.resolved.mission.behaviours)
        if not 0 <= behaviour < count:
            raise ValueError(f"behaviour {behaviour} is not in the mission (0 to {count - 1})")
        if self.aborting or self.status is not None:
            raise ValueError(f"the run is {'aborting' if self.aborting else 'over'}")
        queue = build_behaviours(self.resolved)[behaviour:]  # fresh: nothing left from before
        first = queue[0]
        if isinstance(first, GotoBehaviour):
            if not 0 <= waypoint < len(first.waypoints):
                raise ValueError(f"waypoint {waypoint} is not in behaviours[{behaviour}] "
                                 f"(0 to {len(first.waypoints) - 1})")  # fmt: skip
            first.index = waypoint
        elif waypoint != 0:
            raise ValueError(f"behaviours[{behaviour}] is a {first.name}: it has no waypoints")
        if self.active is not None and self.active not in self.stack:
            self.active = None
        self.queue = queue
        place = f"behaviours[{behaviour}]" + (
            f" waypoint {waypoint}" if isinstance(first, GotoBehaviour) else "")  # fmt: skip
        return f"item {item} ({place})" if item is not None else place

    @staticmethod
    def _place(behaviour: int, waypoint: int, item: int | None) -> dict[str, Any]:
        data: dict[str, Any] = {"behaviour": behaviour, "waypoint": waypoint}
        if item is not None:
            data["item"] = item
        return data

    def _abort(self, reason: str) -> None:
        if self.aborting:
            return
        self.aborting = True
        self.reason = reason
        self.ctx.event("abort", f"abort: {reason}", reason=reason)
        self.queue.clear()
        self.stack = [SurfaceBehaviour(0.0, 0.0, reason="abort", glide_up=False)]
        self.active = None

    def _sensed(self, t: float, x: np.ndarray, nav: Nav) -> Nav:
        """The navigation picture with the position the vehicle itself believes."""
        reading = self.sensors.read(t, x, self.env)  # type: ignore[union-attr]
        est = reading.navigation
        if est is None:
            return nav
        dr = self.sensors.dead_reckoning  # type: ignore[union-attr]
        if dr is not None and dr.surfacings:
            self.ctx.current_estimate = dr.current_mps
        return replace(nav, north_m=est.north_m, east_m=est.east_m)

    def _surfacing_due(self, b: Behaviour, nav: Nav) -> bool:
        """Surfacing triggers fire at the top of a climb, or any time on a propelled leg."""
        trig = self.resolved.mission.surfacing
        if isinstance(b, GotoBehaviour) and b.reached_waypoint and trig.at_waypoints:
            return True
        if isinstance(b, YoBehaviour):
            may_surface = b.at_top
        elif isinstance(b, GotoBehaviour):
            may_surface = b.at_top or b.cycle is None
        else:
            return False
        if not may_surface:
            return False
        if self.ctx.surface_requested:
            return True
        if trig.every_yos is not None and self.ctx.yos_since_surface >= trig.every_yos:
            return True
        return trig.every_s is not None and nav.t_s - self.ctx.last_surface_s >= trig.every_s

    def __call__(self, t: float, x: np.ndarray) -> np.ndarray:
        started = time.perf_counter()
        try:
            return self._control(t, x)
        finally:
            self.control_wall_s += time.perf_counter() - started

    def _control(self, t: float, x: np.ndarray) -> np.ndarray:
        if self.speed_factor:
            lag = (t / self.speed_factor) - (time.perf_counter() - self._wall0)
            if lag > 0:
                time.sleep(lag)
        nav = read_nav(t, x, self.env, self.vehicle.spec.geometry.diameter_m.value)
        if self.sensors is not None:
            nav = self._sensed(t, x, nav)
        self.ctx.nav = nav
        self.ctx.x = x
        energy = self._energy(x)
        while self.faults and t >= self.faults[0].t_s:
            f = self.faults.pop(0)
            self.ctx.event("fault", f"fault: {f.kind}", fault=f.kind)
            if f.kind == "stuck_pump":
                off = self.vehicle.state_offsets["engine"]
                self.safety.stuck_levels = dict(
                    zip(self.vehicle.engine_names, x[off].tolist(), strict=True)
                )
            self._abort(f"{f.kind.replace('_', ' ')} at {f.t_s:.0f} s")
        goal = None
        if isinstance(self.active, GotoBehaviour):
            wn, we = self.active.waypoints[min(self.active.index, len(self.active.waypoints) - 1)]
            goal = math.hypot(wn - nav.north_m, we - nav.east_m)
        if not self.aborting:
            reason = self.safety.check(nav, energy, goal)
            if reason:
                self._abort(reason)
        sp = None
        while sp is None:
            b = self._next()
            if b is None:
                self.status = "aborted" if self.aborting else "completed"
                raise StopRun
            sp = b.step(self.ctx)
            if sp is None:
                self._finish_active()
                continue
            if not self.aborting and not self.stack and self._surfacing_due(b, nav):
                trig = self.resolved.mission.surfacing
                reason = "requested" if self.ctx.surface_requested else "scheduled"
                self.stack.append(SurfaceBehaviour(trig.gps_fix_s, trig.comms_s, reason))
                sp = None
        if sp.mode == "docked":
            hold = getattr(self.active, "hold", None)
            assert hold is not None
            self.docked_hold = hold
            raise StopRun
        cmd = self.controller.commands(sp, nav, x, self.u, self.control_dt)
        if self.safety.stuck_levels:
            cmd.update(self.safety.stuck_levels)
        self.u = self.vehicle.command_vector(cmd, self.base, check=False)
        self.setpoints.append((t, sp))
        return self.u  # the vector: the simulation need not convert the names again

    # the flight --------------------------------------------------------------------------------
    def run(self) -> MissionResult:
        m = self.resolved.mission
        start = InitialState(
            position_ned_m=(*self.resolved.start_ne, m.start.depth_m),
            euler_rad=(0.0, 0.0, math.radians(m.start.heading_deg)),
        )
        x = initial_state(self.vehicle, self.u, start)
        t = 0.0
        pieces_t: list[np.ndarray] = []
        pieces_x: list[np.ndarray] = []
        steps = 0
        self._wall0 = time.perf_counter()
        wall = 0.0
        while self.status is None:
            chunk = min(CHUNK_S, self._horizon - t)
            if chunk <= 0:
                self._abort_at_horizon(t)
                break
            traj = sim_core.simulate(
                self.vehicle, self, chunk, self.dt, self.env, x, control_dt=self.control_dt,
                record_dt=self.record_dt, t0_s=t,
            )  # fmt: skip
            steps += traj.steps
            wall += traj.wall_s
            # each chunk starts where the last ended (its first row repeats that state)
            skip = 1 if pieces_t else 0
            pieces_t.append(traj.t[skip:])
            pieces_x.append(traj.states[skip:])
            x = traj.states[-1].copy()
            t = float(traj.t[-1])
            if self.progress:
                self.progress(t, self._horizon)
            if traj.failure:
                self.status, self.reason = "failed", traj.failure
                self.ctx.event("failed", f"simulation failed: {traj.failure}")
                break
            if self.docked_hold is not None:
                t, x = self._hold_docked(t, x, pieces_t, pieces_x)
        trajectory = Trajectory(
            vehicle=self.vehicle.name,
            t=np.concatenate(pieces_t) if pieces_t else np.zeros(0),
            states=np.concatenate(pieces_x) if pieces_x else np.zeros((0, self.vehicle.n_state)),
            offsets=self.vehicle.state_offsets,
            actuator_names=actuator_names(self.vehicle),
            steps=steps,
            wall_s=wall,
            battery_capacity_j=self.vehicle.spec.battery.capacity_j.value,
        )
        result = MissionResult(
            self.status or "failed", self.reason, list(self.events.events), trajectory
        )
        result.summary = summarize(result, self)
        return result

    def _abort_at_horizon(self, t: float) -> None:
        self.status = "aborted"
        self.reason = self.reason or f"mission did not end within {self._horizon:.0f} s"
        self.events.add(t, "abort", self.reason, reason=self.reason)

    def _hold_docked(
        self, t: float, x: np.ndarray, pieces_t: list, pieces_x: list
    ) -> tuple[float, np.ndarray]:
        seconds, power = self.docked_hold  # type: ignore[misc]
        self.docked_hold = None
        capacity = self.vehicle.spec.battery.capacity_j.value
        hotel_j = self.vehicle.spec.hull.hotel_power_w.value * seconds
        used = self._energy(x) + hotel_j
        gained = min(power * seconds, max(used, 0.0))
        self.ctx.recharged_j += gained
        x = x.copy()
        x[7:13] = 0.0  # latched in the dock
        n = max(2, int(seconds / max(self.record_dt, 60.0)) + 1)
        ts = t + np.linspace(0.0, seconds, n)
        held = np.repeat(x[None, :], n, axis=0)
        # the hotel load runs on in the dock (the charger covers it, the record still books it)
        hotel = self.vehicle.state_offsets["energy"].start + ENERGY_HOTEL
        held[:, hotel] += self.vehicle.spec.hull.hotel_power_w.value * (ts - t)
        x = held[-1].copy()
        pieces_t.append(ts[1:])
        pieces_x.append(held[1:])
        self.ctx.nav = None
        self.events.add(ts[-1], "undocked", f"undocked after {seconds:.0f} s, "
                        f"{gained / 3.6e6:.3f} kWh recharged", recharged_j=gained,
                        soc=1.0 - (used - gained) / capacity)  # fmt: skip
        return float(ts[-1]), x


def summarize(result: MissionResult, runner: MissionRunner) -> dict[str, Any]:
    traj = result.trajectory
    pos = traj.position_ned
    dist = float(np.sum(np.hypot(np.diff(pos[:, 0]), np.diff(pos[:, 1])))) if len(pos) > 1 else 0.0
    energy = float(traj.energy_used_j[-1]) if len(traj.t) else 0.0
    dock = [e for e in result.events if e.kind in ("docked", "dock_failed")]
    return {
        "status": result.status,
        "reason": result.reason,
        "duration_s": float(traj.t[-1]) if len(traj.t) else 0.0,
        "distance_m": dist,
        "energy_j": energy,
        "energy_by_consumer_j": traj.energy_by_consumer() if len(traj.t) else {},
        "recharged_j": runner.ctx.recharged_j,
        "battery_soc": 1.0 - (energy - runner.ctx.recharged_j) / traj.battery_capacity_j,
        "dives": sum(1 for e in result.events if e.kind == "dive"),
        "max_depth_m": float(traj.depth.max()) if len(traj.t) else 0.0,
        "waypoints_reached": sum(1 for e in result.events if e.kind == "waypoint"),
        "dock": dock[-1].data if dock else None,
        "steps": traj.steps,
        "wall_s": traj.wall_s,
        "events": [e.as_dict() for e in result.events],
    }


def run_mission(resolved: ResolvedMission, **kw: Any) -> MissionResult:
    return MissionRunner(resolved, **kw).run()

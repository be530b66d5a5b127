"""From a setpoint and the navigation picture to actuator commands, for any vehicle.

- Glide: net buoyancy from the setpoint; pitch by the moving mass, a feed-forward position from
  the steady-glide solver plus a PID on the pitch error scaled by the solver's sensitivity;
  heading by the roll mass, the roll setting for a wanted turn rate taken from the
  steady-spiral solver (the sign flips between dive and climb on some vehicles, the solver says
  which).
- Propelled and hover: thrusters, jets, mounts and surfaces by bounded least-squares
  allocation of wanted body accelerations (surge from a speed PI, pitch and yaw from PD laws,
  sway damped where lateral jets can push without turning) through the effectiveness matrix of
  the model; the moving masses and the buoyancy engine trim slowly underneath.
- Hover depth changes are the eFolaga's glider-like heave: the buoyancy engine carries the
  vehicle up or down at the speed its present setting sustains (the steady vertical solver),
  slowing as the depth nears so the engine has time to swing back; the jets only brake and
  hold, and their mean push is handed over to the engine (no integrator to wind up).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import lsq_linear

import sim_core
from sim_core import Controls
from sim_core.angles import wrap_angle
from sim_core.errors import GlideStationError, SimulationError

from .. import vertical_transit
from ..navigation import Nav
from ..setpoint import Setpoint
from .effectiveness import Effectiveness
from .pid import Pid

# closed-loop shapes (rad/s natural frequencies, damping ratios) of the allocated loops
PITCH_OMEGA, PITCH_ZETA = 0.6, 0.9
YAW_OMEGA, YAW_ZETA = 0.4, 0.9
ROLL_OMEGA, ROLL_ZETA = 0.8, 0.9
HEAVE_RATE = 0.5  # 1/s: vertical-speed errors close at this rate on the jets
OFFLOAD_TIME_S = 30.0  # the jets' mean heave push moves to the buoyancy engine over this time
SWAY_RATE = 0.5  # 1/s: side-slip through the water damped at this rate
HOLD_BAND_M = 1.0  # hover: within this of the depth the jets are holding, not braking
STATION_OMEGA, STATION_ZETA = 0.15, 1.0
HEADING_TIME_S = 40.0  # glide: wanted turn rate = heading error / this
DEPTH_TO_PITCH = 0.05  # propelled: rad of pitch per m of depth error
MAX_PROPELLED_PITCH = math.radians(20.0)


@dataclass(frozen=True)
class Gains:
    """Pitch gains normalised by the model's own sensitivity dx/dθ (1: a correction that large)."""

    pitch_kp: float = 0.5
    pitch_ki: float = 0.02
    pitch_kd: float = 4.0
    speed_rate: float = 0.2  # 1/s: propelled speed errors close at this rate


class VehicleController:
    def __init__(self, vehicle: sim_core.Vehicle, env: sim_core.Environment) -> None:
        self.vehicle = vehicle
        self.env = env
        self.rho = env.surface_density
        c = vehicle.spec.control
        self.gains = Gains()
        if c is not None:
            self.gains = Gains(
                c.pitch_kp.value,
                c.pitch_ki.value,
                c.pitch_kd.value,
                c.speed_rate_per_s.value,
            )
        self.eff = Effectiveness(vehicle, env)
        spec = vehicle.spec
        self.pitch_dofs = [d.name for d in vehicle.find_dofs("translation", 0)]
        self.roll_dofs = [d.name for d in vehicle.find_dofs("rotation")] or [
            d.name for d in vehicle.find_dofs("translation", 1)
        ]
        self.roll_field = (
            "moving_mass_roll_rad" if vehicle.find_dofs("rotation") else "moving_mass_y_m"
        )
        self.roll_travel = (
            min(abs(v) for v in vehicle.command_limits[self.roll_dofs[0]])
            if self.roll_dofs
            else 0.0
        )
        # fast actuators for the allocator: every thruster and jet, mounts, surfaces
        self.fast = (
            list(vehicle.thruster_names)
            + [f"{t.name}.mount" for t in spec.thrusters if t.mount is not None]
            + list(vehicle.surface_names)
        )
        self.trim = vehicle.trim_commands(self.rho)
        # output in radians of pitch correction, limited so a dive from rest does not stand
        # the vehicle on its nose before it has speed
        self.pitch_pid = Pid(
            self.gains.pitch_kp, self.gains.pitch_ki, self.gains.pitch_kd, -0.3, 0.3
        )
        self.b_range = vehicle.net_buoyancy_range_kg(self.rho) if vehicle.engine_names else (0, 0)
        # hover: the engine's share of holding a depth (kg), from the jets' mean push
        self.hover_trim_kg = 0.0
        # N down in the body frame per N of each thruster's thrust
        self._heave_push = {t.name: t.direction.value[2] for t in spec.thrusters}
        self._vertical: dict[bool, tuple[float, float]] = {}  # rising → (buoyancy, speed)
        # lateral jets in pairs push sideways without turning: side-slip can be held at zero
        self.lateral_pairs = sum(abs(t.direction.value[1]) > 0.9 for t in spec.thrusters) >= 4
        # propelled: rad of pitch per m of depth error (nose down to go deeper), rate damped
        self.depth_pitch_pid = Pid(
            -DEPTH_TO_PITCH, -0.002, 8.0 * DEPTH_TO_PITCH, -MAX_PROPELLED_PITCH, MAX_PROPELLED_PITCH
        )
        self._glide_cache: dict[tuple[float, float], tuple[float, float]] = {}
        self._turn_cache: dict[tuple[float, float], float] = {}
        self._thrust_cache: dict[float, float] = {}
        self._engine_cache: dict[float, dict[str, float]] = {}
        self.last_mode: str | None = None
        self._heave_w: float | None = None  # hover: wanted vertical speed (down +) this update

    def _engine_commands(self, b: float) -> dict[str, float]:
        """Engine levels for a net buoyancy at the surface (the glider's setting), cached."""
        key = round(float(b), 5)
        if key not in self._engine_cache:
            self._engine_cache[key] = Controls(net_buoyancy_kg=key).to_commands(
                self.vehicle, self.rho, False
            )
        return self._engine_cache[key]

    # feed-forward from the steady solvers ------------------------------------------------------
    def _glide_ff(self, pitch: float, b: float) -> tuple[float, float]:
        """(pitch-mass position, its sensitivity dx/dθ) of the steady glide at pitch and b."""
        key = (pitch, b)  # setpoints repeat exactly through a glide: no rounding needed
        if key not in self._glide_cache:
            try:
                g0 = sim_core.steady_glide(
                    self.vehicle, pitch_rad=key[0], net_buoyancy_kg=key[1], environment=self.env
                )
                g1 = sim_core.steady_glide(
                    self.vehicle, pitch_rad=key[0] + 0.02, net_buoyancy_kg=key[1],
                    environment=self.env,
                )  # fmt: skip
                self._glide_cache[key] = (
                    g0.moving_mass_x_m,
                    (g1.moving_mass_x_m - g0.moving_mass_x_m) / 0.02,
                )
            except (GlideStationError, SimulationError):
                # no steady glide there (beyond the travel): hold the nearest end of the travel
                lo, hi = self.vehicle.command_limits[self.pitch_dofs[0]]
                self._glide_cache[key] = (hi if pitch < 0 else lo, -(hi - lo) / 1.0)
        return self._glide_cache[key]

    def _turn_gain(self, b: float, x_ff: float) -> tuple[float, float]:
        """Turn rate (rad/s) per unit of roll setting in the glide at (b, x_ff), and the
        glide's speed through the water there."""
        key = (b, x_ff)
        if key not in self._turn_cache:
            setting = 0.1 * self.roll_travel
            try:
                s = sim_core.steady_spiral(
                    self.vehicle, net_buoyancy_kg=key[0], moving_mass_x_m=key[1],
                    moving_mass_roll=setting, environment=self.env, continuation_steps=3,
                )  # fmt: skip
                self._turn_cache[key] = (s.turn_rate_rps / setting, s.speed_mps)
            except (GlideStationError, SimulationError):
                self._turn_cache[key] = (0.0, 0.0)
        return self._turn_cache[key]

    def _level_thrust(self, speed: float, nav: Nav, x: np.ndarray, u: np.ndarray) -> float:
        """Thrust (per propulsion thruster) that balances drag in level flight at a speed
        through the water, heading north (the current is added so the flow is pure surge)."""
        key = round(speed, 2)
        if key not in self._thrust_cache:
            t = nav.t_s
            c = nav.current_ned
            xs = x.copy()
            xs[2] = max(nav.depth_m, 2.0 * self.vehicle.spec.geometry.diameter_m.value)
            xs[3:7] = (1.0, 0.0, 0.0, 0.0)
            xs[7:13] = (key + c[0], c[1], c[2], 0.0, 0.0, 0.0)
            names = self.vehicle.propulsion_thrusters()
            off = self.vehicle.state_offsets["thrust"].start
            for n in names:
                xs[off + self.vehicle.thruster_names.index(n)] = 0.0
            a0 = self.eff.accelerations(t, xs, u)[0]
            b = self.eff.matrix(t, xs, u, names)[0].sum()
            self._thrust_cache[key] = -a0 / b if b > 0 else 0.0
        return self._thrust_cache[key]

    # the loops ---------------------------------------------------------------------------------
    def commands(
        self, sp: Setpoint, nav: Nav, x: np.ndarray, u: np.ndarray, dt: float
    ) -> dict[str, float]:
        if sp.mode != self.last_mode:
            self.pitch_pid.reset()
            self.depth_pitch_pid.reset()
            self.last_mode = sp.mode
        cmd: dict[str, float] = {}
        b = sp.net_buoyancy_kg if sp.net_buoyancy_kg is not None else 0.0
        self._heave_w = None
        if sp.mode == "hover" and sp.depth_m is not None:
            b = self._hover_heave(sp, nav, x, b)
        if self.vehicle.engine_names:
            b = min(max(b, self.b_range[0]), self.b_range[1])
            cmd.update(self._engine_commands(b))
        if sp.mode in ("glide", "spiral", "surface"):
            self._glide(sp, nav, b, cmd, dt, x)
        else:
            self._allocated(sp, nav, x, u, b, cmd, dt)
        return self._clip(cmd)

    # hover heave ------------------------------------------------------------------------------
    def _vertical_speed(self, rising: bool) -> tuple[float, float]:
        """(net buoyancy, speed) of the fastest vertical transit on buoyancy alone, one way."""
        if rising not in self._vertical:
            self._vertical[rising] = vertical_transit.full_speed(self.vehicle, self.env, rising)
        return self._vertical[rising]

    def _hover_heave(self, sp: Setpoint, nav: Nav, x: np.ndarray, b: float) -> float:
        """Buoyancy for a hover depth, and the vertical speed the jets are to keep (down +)."""
        assert sp.depth_m is not None
        dz = sp.depth_m - nav.depth_m
        rising = dz < 0
        b_full, w_full = self._vertical_speed(rising)
        if not self.vehicle.engine_names or w_full <= 0.0:
            self._heave_w = math.copysign(min(abs(dz) * HEAVE_RATE, 0.3), dz)
            return b
        swing = self.vehicle.engine_swing_time_s(b_full, self.rho)
        # surfacing (the behaviour asks for all the buoyancy there is) does not slow down
        surfacing = sp.net_buoyancy_kg is not None and sp.net_buoyancy_kg * b_full > 0
        w_want = vertical_transit.wanted_speed(dz, w_full, swing, slow_down=not surfacing)
        b_cmd = vertical_transit.buoyancy_for(w_want, b_full, w_full) + self.hover_trim_kg
        if surfacing:
            b_cmd = sp.net_buoyancy_kg
        # what the present setting sustains: the jets do not push a transit faster than that
        levels = x[self.vehicle.state_offsets["engine"]]
        b_now = self.vehicle.net_buoyancy_kg(levels, self.rho, nav.depth_m) - self.hover_trim_kg
        w_now = vertical_transit.speed_of(b_now, b_full, w_full)
        self._heave_w = math.copysign(min(w_want, w_now), dz)
        return b_cmd

    def _offload_heave(self, names: list[str], values: np.ndarray, dt: float) -> None:
        """Move the jets' mean heave push onto the buoyancy engine, slowly."""
        push = sum(f * self._heave_push.get(n, 0.0) for n, f in zip(names, values, strict=True))
        lo, hi = self.b_range
        self.hover_trim_kg -= push / 9.81 * min(dt / OFFLOAD_TIME_S, 1.0)
        self.hover_trim_kg = min(max(self.hover_trim_kg, lo), hi)

    def _pitch_mass(
        self, pitch_cmd: float, nav: Nav, b: float, cmd: dict, dt: float, x: np.ndarray
    ) -> float:
        if pitch_cmd * b > 0 and abs(b) > 1e-3:  # a steady glide exists: fly its mass position
            x_ff, sens = self._glide_ff(pitch_cmd, b)
        else:  # level, propelled or at the surface: balance the present ballast statically
            levels = x[self.vehicle.state_offsets["engine"]]
            x_ff, sens = self.vehicle.level_trim_x(levels, self.rho), self._nominal_sensitivity()
        out = self.pitch_pid.update(pitch_cmd - nav.pitch_rad, dt, -nav.rates_body[1])
        for n in self.pitch_dofs:
            cmd[n] = x_ff + sens * out
        return x_ff

    def _nominal_sensitivity(self) -> float:
        return self._glide_ff(-0.4, 0.5 * self.b_range[0])[1]

    def _glide(self, sp: Setpoint, nav: Nav, b: float, cmd: dict, dt: float, x: np.ndarray) -> None:
        pitch_cmd = sp.pitch_rad if sp.pitch_rad is not None else 0.0
        powered = sp.speed_mps is not None and bool(self.vehicle.propulsion_thrusters())
        if pitch_cmd * b > 0 and self.vehicle.engine_names and not powered:
            # unpowered, the pitch follows the buoyancy round: nosing down while still buoyant
            # (leaving the surface, the engine still pumping) only stands the hull on its nose
            levels = x[self.vehicle.state_offsets["engine"]]
            swung = self.vehicle.net_buoyancy_kg(levels, self.rho) / b
            # in tenths: the steady-glide feed-forward is solved once per step of the ramp
            pitch_cmd *= round(min(max(swung, 0.0), 1.0), 1)
        x_ff = 0.0
        if self.pitch_dofs:
            x_ff = self._pitch_mass(pitch_cmd, nav, b, cmd, dt, x)
        setting = 0.0
        gain = 0.0
        if self.roll_dofs and sp.roll_mass is not None:
            setting = sp.roll_mass
        elif self.roll_dofs and sp.heading_rad is not None and abs(b) > 1e-3:
            gain, speed = self._turn_gain(b, x_ff)
            # the turn gain is the steady glide's: steer once the pitch and the speed are near
            # it (a roll set while the hull still gathers way overshoots the turn once it has)
            settled = abs(nav.pitch_rad - pitch_cmd) < 0.5 * abs(pitch_cmd)
            if gain and settled and nav.speed_mps > 0.7 * speed:
                r_max = abs(gain) * 0.5 * self.roll_travel
                e = wrap_angle(sp.heading_rad - nav.yaw_rad)
                setting = min(max(e / HEADING_TIME_S, -r_max), r_max) / gain
        for n in self.roll_dofs:
            cmd[n] = setting
        assist = powered
        # thrusters turn the vehicle where the roll mass cannot (none, or no turn from it in
        # this glide) and whenever they are running anyway (a hybrid leg's speed)
        yaw_by_thrust = (
            sp.heading_rad is not None and sp.roll_mass is None and (assist or gain == 0.0)
        )
        if self.fast and (assist or yaw_by_thrust):
            self._thrusters_in_glide(sp, nav, x, cmd, yaw=yaw_by_thrust)
        if sp.differential_thrust_n and len(self.vehicle.propulsion_thrusters()) >= 2:
            self._differential(sp.differential_thrust_n, cmd)

    def _thrusters_in_glide(
        self, sp: Setpoint, nav: Nav, x: np.ndarray, cmd: dict, yaw: bool
    ) -> None:
        """Surge for a hybrid leg's speed, yaw by thrusters (RHUG's rear pair while gliding)."""
        want = np.zeros(6)
        weight = np.zeros(6)
        if sp.speed_mps is not None:
            want[0] = self.gains.speed_rate * (sp.speed_mps - nav.velocity_water_body[0])
            weight[0] = 1.0
        if yaw and sp.heading_rad is not None:
            e = wrap_angle(sp.heading_rad - nav.yaw_rad)
            want[5] = YAW_OMEGA**2 * e - 2 * YAW_ZETA * YAW_OMEGA * nav.rates_body[2]
            weight[5] = 1.0
        self._allocate(nav, x, self._u_guess(cmd, x), want, weight, cmd)

    def _u_guess(self, cmd: dict, x: np.ndarray) -> np.ndarray:
        return self.vehicle.command_vector(cmd, self.trim, check=False)

    def _differential(self, thrust: float, cmd: dict) -> None:
        """Push on the thruster on the side that tightens a starboard/port turn."""
        for t in self.vehicle.spec.thrusters:
            if t.name in self.vehicle.propulsion_thrusters():
                side = t.position_m.value[1]
                cmd[t.name] = max(0.0, math.copysign(thrust, -side * math.copysign(1.0, thrust)))

    def _allocated(
        self, sp: Setpoint, nav: Nav, x: np.ndarray, u: np.ndarray, b: float, cmd: dict, dt: float
    ) -> None:
        want = np.zeros(6)
        weight = np.zeros(6)
        # surge: the speed error closes at the speed rate; the model supplies the drag to beat
        if sp.speed_mps is not None and self.vehicle.propulsion_thrusters():
            want[0] = self.gains.speed_rate * (sp.speed_mps - nav.velocity_water_body[0])
            weight[0] = 1.0
        elif sp.mode == "hover":
            # keep station: a PD on the position error in body axes, over ground
            err = (0.0, 0.0)
            if sp.hold_ne is not None:
                err = (sp.hold_ne[0] - nav.north_m, sp.hold_ne[1] - nav.east_m)
            c, s_ = math.cos(nav.yaw_rad), math.sin(nav.yaw_rad)
            e_body = (c * err[0] + s_ * err[1], -s_ * err[0] + c * err[1])
            vg = nav.velocity_ground_ned
            v_body = (c * vg[0] + s_ * vg[1], -s_ * vg[0] + c * vg[1])
            for axis in (0, 1):
                want[axis] = (STATION_OMEGA**2 * e_body[axis]
                              - 2 * STATION_ZETA * STATION_OMEGA * v_body[axis])  # fmt: skip
                weight[axis] = 1.0
        pitch_cmd = 0.0
        if sp.depth_m is not None:
            dz = sp.depth_m - nav.depth_m
            zdot = -nav.vertical_speed_mps
            if sp.mode == "hover" and self._heave_w is not None:
                want[2] = HEAVE_RATE * (self._heave_w - zdot)
                weight[2] = 1.0
            else:
                pitch_cmd = self.depth_pitch_pid.update(dz, dt, zdot)
        if sp.pitch_rad is not None:
            pitch_cmd = sp.pitch_rad
        q, r, p = nav.rates_body[1], nav.rates_body[2], nav.rates_body[0]
        want[4] = PITCH_OMEGA**2 * (pitch_cmd - nav.pitch_rad) - 2 * PITCH_ZETA * PITCH_OMEGA * q
        weight[4] = 1.0
        want[3] = ROLL_OMEGA**2 * (0.0 - nav.roll_rad) - 2 * ROLL_ZETA * ROLL_OMEGA * p
        weight[3] = 0.5
        if sp.heading_rad is not None:
            e = wrap_angle(sp.heading_rad - nav.yaw_rad)
            want[5] = YAW_OMEGA**2 * e - 2 * YAW_ZETA * YAW_OMEGA * r
        else:
            want[5] = -2 * YAW_ZETA * YAW_OMEGA * r
        weight[5] = 1.0
        if self.lateral_pairs and sp.mode != "hover":
            want[1] = -SWAY_RATE * nav.velocity_water_body[1]
            weight[1] = 1.0
        # slow trims: the pitch mass at its level-flight place, the roll mass against roll
        if self.pitch_dofs:
            self._pitch_mass(pitch_cmd, nav, 0.0, cmd, dt, x)
        if self.roll_dofs:
            for n in self.roll_dofs:
                cmd[n] = u[self.vehicle.command_names.index(n)]
        names, values = self._allocate(nav, x, u, want, weight, cmd)
        holding = sp.depth_m is not None and abs(sp.depth_m - nav.depth_m) < HOLD_BAND_M
        if self._heave_w is not None and sp.net_buoyancy_kg is None and holding:
            self._offload_heave(names, values, dt)

    def _allocate(
        self,
        nav: Nav,
        x: np.ndarray,
        u: np.ndarray,
        want: np.ndarray,
        weight: np.ndarray,
        cmd: dict,
    ) -> tuple[list[str], np.ndarray]:
        """Fast actuators for the wanted body accelerations (bounded least squares); the
        actuators allocated and their new settings."""
        names = [n for n in self.fast if n not in cmd]
        if not names:
            return names, np.zeros(0)
        B = self.eff.matrix(nav.t_s, x, u, names)
        a0 = self.eff.accelerations(nav.t_s, x, u)
        # only the change the loops ask for, relative to the present accelerations of the axes
        # they hold, is allocated; the rest of the dynamics is the vehicle's own
        target = np.where(weight > 0, want - a0, 0.0)
        rows = weight > 0
        now = np.array([x[self.eff.actuators[n].state_index] for n in names])
        lo = np.array([self.eff.actuators[n].low for n in names]) - now
        hi = np.array([self.eff.actuators[n].high for n in names]) - now
        scale = np.maximum(hi - lo, 1e-9)
        A = (B[rows] * weight[rows, None]) * scale
        res = lsq_linear(
            # small penalties keep the commands steady and pull idle actuators to zero: an
            # opposing pair of jets is switched off rather than left pushing against itself
            np.vstack([A, 0.05 * np.eye(len(names)), 0.02 * np.eye(len(names))]),
            np.concatenate(
                [target[rows] * weight[rows], np.zeros(len(names)), -0.02 * now / scale]
            ),
            bounds=(lo / scale, hi / scale + 1e-12),
        )
        values = now + res.x * scale
        for n, value in zip(names, values, strict=True):
            cmd[n] = float(value)
        return names, values

    def _clip(self, cmd: dict[str, float]) -> dict[str, float]:
        limits = self.vehicle.command_limits
        return {n: min(max(v, limits[n][0]), limits[n][1]) for n, v in cmd.items()}

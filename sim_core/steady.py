"""Steady glides and steady spirals: states where the full model's accelerations vanish.

The solvers root-find on the same compiled right-hand side that the simulation integrates, so
a steady state here is exactly what a long simulation settles into (the tests check both
against Graver's closed-form glide).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict, dataclass

import numpy as np
from scipy.optimize import root

from .controls import Controls
from .core import integrator
from .core.dynamics import rhs
from .core.quaternion import body_to_ned, from_euler
from .environment import CurrentField, Environment
from .errors import CommandError, SimulationError
from .simulation import initial_state
from .vehicle import Vehicle

MAX_ALPHA = math.radians(15.0)  # beyond this a "glide" is a stall branch, not a flight state


@dataclass(frozen=True)
class SteadyGlide:
    alpha_rad: float
    pitch_rad: float
    glide_angle_rad: float  # flight-path angle, negative descending
    speed_mps: float
    net_buoyancy_kg: float
    moving_mass_x_m: float

    @property
    def horizontal_speed_mps(self) -> float:
        return self.speed_mps * math.cos(self.glide_angle_rad)

    @property
    def vertical_speed_mps(self) -> float:
        """Positive rising."""
        return self.speed_mps * math.sin(self.glide_angle_rad)

    def as_dict(self) -> dict[str, float]:
        """The CLI's keys, angles in degrees."""
        out = {
            "alpha_deg": math.degrees(self.alpha_rad),
            "pitch_deg": math.degrees(self.pitch_rad),
            "glide_angle_deg": math.degrees(self.glide_angle_rad),
            "speed_mps": self.speed_mps,
            "horizontal_speed_mps": self.horizontal_speed_mps,
            "vertical_speed_mps": self.vertical_speed_mps,
            "net_buoyancy_kg": self.net_buoyancy_kg,
            "moving_mass_x_m": self.moving_mass_x_m,
        }
        return {k: float(v) for k, v in out.items()}


@dataclass(frozen=True)
class SteadySpiral(SteadyGlide):
    roll_rad: float = 0.0
    sideslip_rad: float = 0.0
    turn_rate_rps: float = 0.0  # about the vertical, positive clockwise seen from above
    moving_mass_roll: float = 0.0  # rad for a rotating mass, m for a lateral one

    @property
    def turn_radius_m(self) -> float:
        return (
            self.horizontal_speed_mps / abs(self.turn_rate_rps) if self.turn_rate_rps else math.inf
        )

    def as_dict(self) -> dict[str, float]:
        out = super().as_dict()
        out.update(
            roll_deg=math.degrees(self.roll_rad),
            sideslip_deg=math.degrees(self.sideslip_rad),
            turn_rate_dps=math.degrees(self.turn_rate_rps),
            turn_radius_m=float(self.turn_radius_m),
        )
        return out


class _Model:
    """Accelerations of the vehicle for a pose, a velocity and held actuators."""

    def __init__(
        self, vehicle: Vehicle, env: Environment, depth_m: float | None, held: Controls | None
    ) -> None:
        self.vehicle = vehicle
        # a steady glide is flight through the water: the same water, standing still
        self.env = (
            env.model_copy(update={"current": CurrentField()})
            if env.current != CurrentField()
            else env
        )
        # by default just under the surface: fully wet, at surface density and pressure
        self.depth_m = vehicle.spec.geometry.diameter_m.value if depth_m is None else depth_m
        self.rho = env.density_at(self.depth_m)
        if not vehicle.find_dofs("translation", 0):
            raise CommandError("moving_mass_x_m", None, f"vehicle {vehicle.name} has no pitch mass")
        sc = integrator.Scratch(vehicle.n_state, len(vehicle.spec.moving_masses))
        self.k, self.work, self.mpos, self.mvel, self.macc = sc.arrays()
        self.dx = np.zeros(vehicle.n_state)
        self.base = vehicle.trim_commands(self.rho, self.depth_m)
        if held is not None:
            if held.net_buoyancy_kg is not None or held.moving_mass_x_m is not None:
                raise CommandError(
                    "held", held, "net buoyancy and pitch-mass position are the solver's own"
                )
            self.base.update(held.to_commands(vehicle, self.rho, depth_m=self.depth_m))

    def commands(
        self,
        net_buoyancy_kg: float,
        x_m: float,
        roll_field: str | None = None,
        roll: float = 0.0,
        check: bool = False,
    ) -> np.ndarray:
        """Command vector; unchecked while root-finding, checked for the answer."""
        c = Controls(net_buoyancy_kg=net_buoyancy_kg, moving_mass_x_m=x_m)
        if roll_field:
            c = Controls(**{**asdict(c), roll_field: roll})
        # engine levels follow the density at the solve depth: the net buoyancy holds there
        named = c.to_commands(self.vehicle, self.rho, check, self.depth_m)
        return self.vehicle.command_vector(named, self.base, check)

    def accel(
        self, u_cmd: np.ndarray, euler: tuple[float, float, float], vel: tuple, omega: tuple
    ) -> np.ndarray:
        x = initial_state(self.vehicle, u_cmd)
        x[2] = self.depth_m
        x[3:7] = from_euler(*euler)
        x[7:10] = vel
        x[10:13] = omega
        if not rhs(0.0, x, u_cmd, self.vehicle.arrays, self.env.arrays, self.dx, self.work,
                   self.mpos, self.mvel, self.macc):  # fmt: skip
            raise SimulationError("mass matrix not positive definite", 0.0)
        return self.dx[7:13].copy()


def _solve(
    fun: Callable[[np.ndarray], np.ndarray],
    guesses: list[np.ndarray],
    accept: Callable[[np.ndarray], bool],
) -> np.ndarray:
    best = None
    for g in guesses:
        sol = root(fun, g, method="hybr", options={"xtol": 1e-13})
        if sol.success and np.max(np.abs(fun(sol.x))) < 1e-9 and accept(sol.x):
            return sol.x
        if best is None:
            best = sol
    raise SimulationError(f"no steady state found ({best.message if best else 'no guess'})", 0.0)


def steady_glide(
    vehicle: Vehicle,
    *,
    glide_angle_rad: float | None = None,
    speed_mps: float | None = None,
    pitch_rad: float | None = None,
    net_buoyancy_kg: float | None = None,
    moving_mass_x_m: float | None = None,
    environment: Environment | None = None,
    depth_m: float | None = None,
    held: Controls | None = None,
) -> SteadyGlide:
    """Steady wings-level glide from one of three pairs of givens:

    (a) glide angle and speed → α, pitch, net buoyancy, moving-mass position;
    (b) pitch and net buoyancy → speed, α, glide angle, moving-mass position;
    (c) net buoyancy and moving-mass position → the whole steady state.

    ``held`` keeps other actuators at a setting during the glide (elevator, thrust, ...).
    """
    env = environment or Environment.constant()
    m = _Model(vehicle, env, depth_m, held)
    given = {
        "glide_angle_rad": glide_angle_rad,
        "speed_mps": speed_mps,
        "pitch_rad": pitch_rad,
        "net_buoyancy_kg": net_buoyancy_kg,
        "moving_mass_x_m": moving_mass_x_m,
    }
    for k, v in given.items():
        if v is not None and not math.isfinite(v):
            raise CommandError(k, v, "must be finite")

    def resid(alpha: float, V: float, pitch: float, B: float, x: float) -> np.ndarray:
        u = m.commands(B, x)
        a = m.accel(
            u, (0.0, pitch, 0.0), (V * math.cos(alpha), 0.0, V * math.sin(alpha)), (0, 0, 0)
        )
        return np.array([a[0], a[2], a[4]])

    def accept_alpha(alpha: float, V: float) -> bool:
        return abs(alpha) < MAX_ALPHA and V > 0

    if glide_angle_rad is not None and speed_mps is not None:
        if speed_mps <= 0:
            raise CommandError("speed_mps", speed_mps, "must be positive")
        if abs(glide_angle_rad) < 1e-3 or abs(glide_angle_rad) >= math.pi / 2:
            raise CommandError(
                "glide_angle_rad", glide_angle_rad, "a glide needs 0 < |angle| < 90°"
            )
        sgn = math.copysign(1.0, glide_angle_rad)
        guesses = [
            np.array([sgn * a, sgn * b, 0.0]) for a in (0.03, 0.01, 0.08) for b in (0.1, 0.3, 1.0)
        ]
        sol = _solve(
            lambda p: resid(p[0], speed_mps, glide_angle_rad + p[0], p[1], p[2]),
            guesses,
            lambda p: accept_alpha(p[0], speed_mps),
        )
        alpha, B, x = sol
        m.commands(B, x, check=True)
        return SteadyGlide(alpha, glide_angle_rad + alpha, glide_angle_rad, speed_mps, B, x)
    if pitch_rad is not None and net_buoyancy_kg is not None:
        if net_buoyancy_kg == 0 or pitch_rad * net_buoyancy_kg <= 0:
            raise CommandError(
                "pitch_rad",
                pitch_rad,
                "pitch must have the sign of the net buoyancy (nose down to dive)",
            )
        sgn = math.copysign(1.0, net_buoyancy_kg)
        guesses = [np.array([sgn * a, V, 0.0]) for a in (0.03, 0.005, 0.1) for V in (0.3, 1.0, 0.1)]
        sol = _solve(
            lambda p: resid(p[0], p[1], pitch_rad, net_buoyancy_kg, p[2]),
            guesses,
            lambda p: accept_alpha(p[0], p[1]),
        )
        alpha, V, x = sol
        m.commands(net_buoyancy_kg, x, check=True)
        return SteadyGlide(alpha, pitch_rad, pitch_rad - alpha, V, net_buoyancy_kg, x)
    if net_buoyancy_kg is not None and moving_mass_x_m is not None:
        if net_buoyancy_kg == 0:
            raise CommandError("net_buoyancy_kg", 0.0, "a glide needs non-zero net buoyancy")
        sgn = math.copysign(1.0, net_buoyancy_kg)
        guesses = [
            np.array([sgn * a, V, sgn * th])
            for th in (0.45, 0.2, 0.7, 1.0)
            for a in (0.03, 0.1)
            for V in (0.3, 1.0)
        ]
        sol = _solve(
            lambda p: resid(p[0], p[1], p[2], net_buoyancy_kg, moving_mass_x_m),
            guesses,
            lambda p: accept_alpha(p[0], p[1]) and abs(p[2]) < math.pi / 2,
        )
        alpha, V, pitch = sol
        m.commands(net_buoyancy_kg, moving_mass_x_m, check=True)
        return SteadyGlide(alpha, pitch, pitch - alpha, V, net_buoyancy_kg, moving_mass_x_m)
    raise CommandError(
        "steady_glide",
        {k: v for k, v in given.items() if v is not None},
        "give glide angle and speed, or pitch and net buoyancy, or net buoyancy and moving-mass x",
    )


def steady_spiral(
    vehicle: Vehicle,
    *,
    net_buoyancy_kg: float,
    moving_mass_x_m: float,
    moving_mass_roll: float,
    environment: Environment | None = None,
    depth_m: float | None = None,
    continuation_steps: int = 12,
    held: Controls | None = None,
) -> SteadySpiral:
    """Steady spiral for net buoyancy, pitch-mass position and roll-mass setting.

    ``moving_mass_roll`` is the rotation (rad) of the vehicle's rotating mass, or, for a vehicle
    whose roll mass slides sideways, its lateral position (m). Solved by continuation from the
    wings-level glide.
    """
    env = environment or Environment.constant()
    m = _Model(vehicle, env, depth_m, held)
    if vehicle.find_dofs("rotation"):
        roll_field = "moving_mass_roll_rad"
    elif vehicle.find_dofs("translation", 1):
        roll_field = "moving_mass_y_m"
    else:
        raise CommandError(
            "moving_mass_roll", moving_mass_roll, f"vehicle {vehicle.name} has no roll mass"
        )
    glide = steady_glide(
        vehicle, net_buoyancy_kg=net_buoyancy_kg, moving_mass_x_m=moving_mass_x_m,
        environment=env, depth_m=depth_m, held=held,
    )  # fmt: skip

    def resid(p: np.ndarray, roll_cmd: float) -> np.ndarray:
        u_, v_, w_, phi, theta, Om = p
        u = m.commands(net_buoyancy_kg, moving_mass_x_m, roll_field, roll_cmd)
        omega = (
            -Om * math.sin(theta),
            Om * math.sin(phi) * math.cos(theta),
            Om * math.cos(phi) * math.cos(theta),
        )
        return m.accel(u, (phi, theta, 0.0), (u_, v_, w_), omega)

    V = glide.speed_mps
    p = np.array(
        [
            V * math.cos(glide.alpha_rad),
            0.0,
            V * math.sin(glide.alpha_rad),
            0.0,
            glide.pitch_rad,
            0.0,
        ]
    )
    for k in range(1, continuation_steps + 1):
        target = moving_mass_roll * k / continuation_steps
        sol = root(resid, p, args=(target,), method="hybr", options={"xtol": 1e-13})
        if not sol.success or np.max(np.abs(resid(sol.x, target))) > 1e-9:
            raise SimulationError(
                f"no steady spiral at roll setting {target:.4g} ({sol.message})", 0.0
            )
        p = sol.x
    m.commands(net_buoyancy_kg, moving_mass_x_m, roll_field, moving_mass_roll, check=True)
    u_, v_, w_, phi, theta, Om = p
    speed = math.sqrt(u_ * u_ + v_ * v_ + w_ * w_)
    # glide angle from the vertical component of the velocity in NED
    q = from_euler(phi, theta, 0.0)
    vn = body_to_ned(q, (u_, v_, w_))
    gamma = math.atan2(-vn[2], math.hypot(vn[0], vn[1]))
    return SteadySpiral(
        alpha_rad=math.atan2(w_, u_),
        pitch_rad=theta,
        glide_angle_rad=gamma,
        speed_mps=speed,
        net_buoyancy_kg=net_buoyancy_kg,
        moving_mass_x_m=moving_mass_x_m,
        roll_rad=phi,
        sideslip_rad=math.asin(v_ / speed),
        turn_rate_rps=Om,
        moving_mass_roll=moving_mass_roll,
    )


@dataclass(frozen=True)
class SteadyLevelFlight(SteadyGlide):
    thrust_n: float = 0.0  # on each propulsion thruster
    thrusters: tuple[str, ...] = ()

    @property
    def total_thrust_n(self) -> float:
        return self.thrust_n * len(self.thrusters)

    def as_dict(self) -> dict[str, float]:
        out = super().as_dict()
        out.update(thrust_n=float(self.thrust_n), total_thrust_n=float(self.total_thrust_n))
        return out


def steady_level_flight(
    vehicle: Vehicle,
    *,
    speed_mps: float,
    environment: Environment | None = None,
    depth_m: float | None = None,
) -> SteadyLevelFlight:
    """Propelled wings-level flight at neutral buoyancy and a speed through the water.

    Solves the thrust of every propulsion thruster (the same on each, as ``Controls`` gives
    it), the angle of attack (= pitch, the path being level) and the pitch-mass position.
    """
    if not isinstance(speed_mps, int | float) or not math.isfinite(speed_mps) or speed_mps <= 0:
        raise CommandError("speed_mps", speed_mps, "must be a positive finite speed")
    names = vehicle.propulsion_thrusters()
    if not names:
        raise CommandError("speed_mps", speed_mps, f"vehicle {vehicle.name} has no propulsion")
    env = environment or Environment.constant()
    m = _Model(vehicle, env, depth_m, None)
    cols = [vehicle.command_names.index(n) for n in names]
    neutral = 0.0 if vehicle.engine_names else None  # no engine: trimmed neutral as built
    V = speed_mps

    def commands(T: float, x: float, check: bool = False) -> np.ndarray:
        named = Controls(net_buoyancy_kg=neutral, moving_mass_x_m=x).to_commands(
            vehicle, m.rho, check, m.depth_m
        )
        u = vehicle.command_vector(named, m.base, check)
        u[cols] = T
        return u

    def resid(p: np.ndarray) -> np.ndarray:
        alpha, T, x = p
        # the thrust state equals the command: the thruster has settled
        a = m.accel(commands(T, x), (0.0, alpha, 0.0),
                    (V * math.cos(alpha), 0.0, V * math.sin(alpha)), (0, 0, 0))  # fmt: skip
        return np.array([a[0], a[2], a[4]])

    trim = vehicle.find_dofs("translation", 0)[0].trim
    # first guess: the thrust that cancels the deceleration of the coasting, trimmed vehicle
    a0 = resid(np.array([0.0, 0.0, trim]))[0]
    M_A = vehicle.arrays[2]
    mass = vehicle.spec.hull.mass_kg.value + vehicle.moving_mass_total
    T0 = max(-a0 * (mass + M_A[0, 0]) / len(names), 1e-3)
    guesses = [np.array([a, T0 * k, trim]) for k in (1.0, 2.0, 0.5) for a in (0.0, 0.03, -0.03)]
    alpha, T, x = _solve(resid, guesses, lambda p: abs(p[0]) < MAX_ALPHA)
    for name in names:
        t = vehicle.spec.thrusters[vehicle.thruster_names.index(name)]
        lo, hi = t.thrust_n.value
        share = 1.0
        if t.thrust_curve is not None:  # less thrust available as the propeller advances
            c = t.thrust_curve
            share = float(np.interp(V * math.cos(alpha), c.advance_speed_mps, c.fraction))
        if not lo * share - 1e-9 <= T <= hi * share + 1e-9:
            raise CommandError(
                "speed_mps",
                speed_mps,
                f"level flight needs {T:.3g} N from {name}, which gives "
                f"[{lo * share:.3g}, {hi * share:.3g}] N at this speed",
            )
    commands(T, x, check=True)
    net = 0.0 if neutral is not None else vehicle.net_buoyancy_kg(np.zeros(0), m.rho, m.depth_m)
    return SteadyLevelFlight(
        alpha, alpha, 0.0, V, net, x, thrust_n=float(T), thrusters=tuple(names)
    )


def steady_vertical(
    vehicle: Vehicle,
    *,
    net_buoyancy_kg: float,
    environment: Environment | None = None,
    depth_m: float | None = None,
) -> SteadyGlide:
    """Straight up or down at level pitch on buoyancy alone (eFolaga's vertical transits).

    Solves the vertical speed at which the hull's heave drag carries the net buoyancy, and the
    pitch-mass position that keeps the pitch level meanwhile. Left to itself the hull slides
    off into a steep glide (the state is unstable in pitch); a pitch loop holds it, as the hover
    controller does. The answer has a ±90° path (``vertical_speed_mps`` positive rising).
    """
    if not isinstance(net_buoyancy_kg, int | float) or not math.isfinite(net_buoyancy_kg):
        raise CommandError("net_buoyancy_kg", net_buoyancy_kg, "must be finite")
    if abs(net_buoyancy_kg) < 1e-9:
        raise CommandError("net_buoyancy_kg", net_buoyancy_kg, "neutral: the vehicle does not move")
    env = environment or Environment.constant()
    m = _Model(vehicle, env, depth_m, None)
    sign = -1.0 if net_buoyancy_kg > 0 else 1.0  # body z is down: buoyant means w < 0

    def resid(p: np.ndarray) -> np.ndarray:
        w, x = p
        a = m.accel(m.commands(net_buoyancy_kg, x), (0.0, 0.0, 0.0), (0.0, 0.0, w), (0, 0, 0))
        return np.array([a[2], a[4]])

    trim = vehicle.find_dofs("translation", 0)[0].trim
    guesses = [np.array([sign * s, trim]) for s in (0.1, 0.3, 0.03, 1.0)]
    w, x = _solve(resid, guesses, lambda p: p[0] * sign > 0)
    m.commands(net_buoyancy_kg, x, check=True)
    return SteadyGlide(
        sign * math.pi / 2, 0.0, -sign * math.pi / 2, abs(float(w)), net_buoyancy_kg, float(x)
    )

"""Instruments: what a glider's sensors report of the true state, with noise, rates and validity.

Each sensor reads the true state vector (``x[0:3]`` NED position, ``x[3:7]`` attitude
quaternion, ``x[7:10]`` body velocity over ground) and the ``Environment``, and draws its noise
from a ``numpy.random.Generator`` it is handed, so a ``SensorSuite`` with one seeded generator
reproduces its readings exactly. Sensors sample and hold at their own rate; ``None`` stands for
no valid value (GPS under water, seabed out of altimeter range, no USBL reply).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import gsw
import numpy as np

from .angles import wrap_angle
from .core.environment import current
from .core.quaternion import ned_to_body, to_euler
from .environment import ConstantDensity, Environment
from .errors import GlideStationError
from .trajectory import Trajectory

# a sensor is due when its period has passed, give or take float round-off in the read times
_DUE_TOLERANCE = 1e-6


def _non_negative(name: str, value: float) -> float:
    if not isinstance(value, int | float) or not math.isfinite(value) or value < 0:
        raise GlideStationError(name, value, "must be a finite number >= 0")
    return float(value)


def _positive(name: str, value: float) -> float:
    if not isinstance(value, int | float) or not math.isfinite(value) or value <= 0:
        raise GlideStationError(name, value, "must be a finite number > 0")
    return float(value)


def _noise(rng: np.random.Generator, std: float) -> float:
    # no draw for a noiseless channel, so switching one off leaves the others' noise unchanged
    return float(rng.normal(0.0, std)) if std > 0 else 0.0


def _attitude(x: np.ndarray) -> tuple[float, float, float]:
    return to_euler(float(x[3]), float(x[4]), float(x[5]), float(x[6]))


def speed_through_water(t: float, x: np.ndarray, env: Environment) -> float:
    """True speed of the vehicle through the water, m/s (over-ground velocity minus current)."""
    c_ned, _, _ = current(*env.arrays[4:7], float(t), float(x[2]))
    q = (float(x[3]), float(x[4]), float(x[5]), float(x[6]))
    c_body = ned_to_body(q, c_ned)
    return math.sqrt(sum((float(x[7 + i]) - c_body[i]) ** 2 for i in range(3)))


class _Periodic:
    """Sample and hold at no more than ``rate_hz``; remembers when it last updated."""

    def __init__(self, rate_hz: float) -> None:
        self.rate_hz = _positive("rate_hz", rate_hz)
        self.last_update_s: float | None = None

    @property
    def period_s(self) -> float:
        return 1.0 / self.rate_hz

    def due(self, t: float) -> bool:
        if self.last_update_s is None:
            return True
        return t - self.last_update_s >= self.period_s * (1.0 - _DUE_TOLERANCE)

    def reset(self) -> None:
        self.last_update_s = None


@dataclass(frozen=True)
class Attitude:
    t_s: float
    roll_rad: float
    pitch_rad: float
    yaw_rad: float  # heading from north, [-π, π)


@dataclass(frozen=True)
class GpsFix:
    t_s: float
    north_m: float  # local tangent plane of the mission origin
    east_m: float


@dataclass(frozen=True)
class UsblFix:
    t_s: float
    range_m: float  # slant range from the vehicle to the station
    bearing_rad: float  # from north, clockwise, [-π, π)
    elevation_rad: float  # above the vehicle's horizontal: positive with the station shallower


class _ScalarSensor(_Periodic):
    """A sensor reading one number from the state and the water, held between updates."""

    value: float | None = None

    def measure(self, x: np.ndarray, env: Environment, rng: np.random.Generator) -> float | None:
        raise NotImplementedError

    def update(
        self, t: float, x: np.ndarray, env: Environment, rng: np.random.Generator
    ) -> float | None:
        if self.due(t):
            self.value = self.measure(x, env, rng)
            self.last_update_s = t
        return self.value

    def reset(self) -> None:
        super().reset()
        self.value = None


class DepthSensor(_ScalarSensor):
    """Depth from a pressure transducer at the body origin.

    The true gauge pressure comes from the environment's hydrostatic table; the vehicle turns it
    back into depth either with that same table (``density_kgm3=None``, the ideal conversion) or
    with a fixed density as on-board firmware does, p / (ρ g), which leaves a depth-growing bias
    where the water is denser. Noise (std, m) is the transducer's, then the output is quantised.
    """

    def __init__(
        self,
        noise_std_m: float = 0.02,
        resolution_m: float = 0.01,
        rate_hz: float = 1.0,
        density_kgm3: float | None = None,
    ) -> None:
        super().__init__(rate_hz)
        self.noise_std_m = _non_negative("noise_std_m", noise_std_m)
        self.resolution_m = _non_negative("resolution_m", resolution_m)
        self.density_kgm3 = (
            None if density_kgm3 is None else _positive("density_kgm3", density_kgm3)
        )
        self.value: float | None = None

    def measure(self, x: np.ndarray, env: Environment, rng: np.random.Generator) -> float:
        z, _, p = env.density_table
        # above the water the gauge reads atmospheric pressure: zero, not a negative depth
        pressure = float(np.interp(float(x[2]), z, p))
        if self.density_kgm3 is None:
            depth = float(np.interp(pressure, p, z))
        else:
            depth = pressure / (self.density_kgm3 * env.gravity_mps2)
        depth += _noise(rng, self.noise_std_m)
        if self.resolution_m > 0:
            depth = round(depth / self.resolution_m) * self.resolution_m
        return depth


class Ahrs(_Periodic):
    """Roll, pitch and heading with white noise (std, rad) and a constant heading bias
    (a compass miscalibration, rad)."""

    def __init__(
        self,
        roll_pitch_noise_std_rad: float = math.radians(0.2),
        heading_noise_std_rad: float = math.radians(0.5),
        heading_bias_rad: float = 0.0,
        rate_hz: float = 1.0,
    ) -> None:
        super().__init__(rate_hz)
        self.roll_pitch_noise_std_rad = _non_negative(
            "roll_pitch_noise_std_rad", roll_pitch_noise_std_rad
        )
        self.heading_noise_std_rad = _non_negative("heading_noise_std_rad", heading_noise_std_rad)
        if not math.isfinite(heading_bias_rad):
            raise GlideStationError("heading_bias_rad", heading_bias_rad, "must be finite")
        self.heading_bias_rad = float(heading_bias_rad)
        self.value: Attitude | None = None

    def measure(self, t: float, x: np.ndarray, rng: np.random.Generator) -> Attitude:
        roll, pitch, yaw = _attitude(x)
        s = self.roll_pitch_noise_std_rad
        return Attitude(
            t_s=t,
            roll_rad=wrap_angle(roll + _noise(rng, s)),
            pitch_rad=max(-math.pi / 2, min(math.pi / 2, pitch + _noise(rng, s))),
            yaw_rad=wrap_angle(
                yaw + self.heading_bias_rad + _noise(rng, self.heading_noise_std_rad)
            ),
        )

    def update(self, t: float, x: np.ndarray, rng: np.random.Generator) -> Attitude | None:
        if self.due(t):
            self.value = self.measure(t, x, rng)
            self.last_update_s = t
        return self.value

    def reset(self) -> None:
        super().reset()
        self.value = None


class Gps(_Periodic):
    """A horizontal fix only with the antenna out of the water.

    The antenna counts as dry while the body origin is shallower than ``surface_depth_m``; the
    receiver then needs ``time_to_first_fix_s`` of continuous surface time before its first
    fix. Noise is white, ``noise_std_m`` on each of north and east.
    """

    def __init__(
        self,
        noise_std_m: float = 2.0,
        rate_hz: float = 1.0,
        surface_depth_m: float = 0.1,
        time_to_first_fix_s: float = 30.0,
    ) -> None:
        super().__init__(rate_hz)
        self.noise_std_m = _non_negative("noise_std_m", noise_std_m)
        if not math.isfinite(surface_depth_m):
            raise GlideStationError("surface_depth_m", surface_depth_m, "must be finite")
        self.surface_depth_m = float(surface_depth_m)
        self.time_to_first_fix_s = _non_negative("time_to_first_fix_s", time_to_first_fix_s)
        self.surfaced_at_s: float | None = None
        self.value: GpsFix | None = None

    def update(self, t: float, x: np.ndarray, rng: np.random.Generator) -> GpsFix | None:
        # validity is checked on every read, not at the fix rate: a dive cuts the fix at once
        if float(x[2]) >= self.surface_depth_m:
            self.surfaced_at_s = None
            self.value = None
            return None
        if self.surfaced_at_s is None:
            self.surfaced_at_s = t
        if t - self.surfaced_at_s < self.time_to_first_fix_s * (1.0 - _DUE_TOLERANCE):
            return None
        if self.due(t):
            self.value = GpsFix(
                t_s=t,
                north_m=float(x[0]) + _noise(rng, self.noise_std_m),
                east_m=float(x[1]) + _noise(rng, self.noise_std_m),
            )
            self.last_update_s = t
        return self.value

    def reset(self) -> None:
        super().reset()
        self.surfaced_at_s = None
        self.value = None


@dataclass(frozen=True)
class CtdSample:
    """One CTD scan. Temperature, conductivity and salinity are None in water given only as a
    constant density (no temperature/salinity profile to measure)."""

    t_s: float
    pressure_dbar: float  # gauge: zero at the surface
    temperature_c: float | None  # in-situ, ITS-90
    conductivity_spm: float | None  # S/m
    practical_salinity: float | None  # PSS-78, from the measured C, T and p


def water_at(env: Environment, depth_m: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """True gauge pressure (dbar), in-situ temperature (°C) and practical salinity of the
    environment's water at each depth; temperature and salinity are NaN in constant-density water.

    Pressure is the environment's hydrostatic table (what ``DepthSensor`` reads too); the
    temperature and salinity profiles are the TEOS-10 density option's, linear in between and
    held beyond the ends, as the density table interpolates them.
    """
    depth = np.asarray(depth_m, dtype=float)
    z, _, p = env.density_table
    # above the water the gauge reads atmospheric pressure: zero, not negative
    pressure_dbar = np.interp(np.maximum(depth, 0.0), z, p) / 1e4
    d = env.density
    if isinstance(d, ConstantDensity):
        nan = np.full(depth.shape, np.nan)
        return pressure_dbar, nan, nan.copy()
    temperature = np.interp(depth, d.depth_m, d.temperature_c)
    salinity = np.interp(depth, d.depth_m, d.practical_salinity)
    return pressure_dbar, temperature, salinity


class Ctd(_Periodic):
    """A pumped glider CTD: in-situ temperature, conductivity and pressure of the water at the
    body origin, each with white noise, and practical salinity computed from those three
    readings (TEOS-10 / gsw), so the noise propagates into salinity as it does on a real CTD.

    Conductivity is what the environment's temperature and salinity give through gsw
    (``C_from_SP``). The default noise is about a Sea-Bird glider CTD's stated accuracy.
    """

    def __init__(
        self,
        temperature_noise_std_c: float = 0.002,
        conductivity_noise_std_spm: float = 0.0003,
        pressure_noise_std_dbar: float = 0.05,
        rate_hz: float = 1.0,
    ) -> None:
        super().__init__(rate_hz)
        self.temperature_noise_std_c = _non_negative(
            "temperature_noise_std_c", temperature_noise_std_c
        )
        self.conductivity_noise_std_spm = _non_negative(
            "conductivity_noise_std_spm", conductivity_noise_std_spm
        )
        self.pressure_noise_std_dbar = _non_negative(
            "pressure_noise_std_dbar", pressure_noise_std_dbar
        )
        self.value: CtdSample | None = None

    def measure(
        self, t: float, depth_m: float, env: Environment, rng: np.random.Generator
    ) -> CtdSample:
        p, temp, sp = (float(v[0]) for v in water_at(env, np.array([depth_m])))
        # drawn in a fixed order (T, C, p) so a seed reproduces the scan
        dt = _noise(rng, self.temperature_noise_std_c)
        dc = _noise(rng, self.conductivity_noise_std_spm)
        pressure = max(0.0, p + _noise(rng, self.pressure_noise_std_dbar))
        if math.isnan(temp):
            return CtdSample(t, pressure, None, None, None)
        # gsw works in mS/cm; 1 S/m = 10 mS/cm
        conductivity = float(gsw.C_from_SP(sp, temp, p)) / 10.0 + dc
        temperature = temp + dt
        salinity = float(gsw.SP_from_C(conductivity * 10.0, temperature, pressure))
        return CtdSample(t, pressure, temperature, conductivity, salinity)

    def update_at(
        self, t: float, depth_m: float, env: Environment, rng: np.random.Generator
    ) -> CtdSample | None:
        """The scan at ``depth_m``, taken if one is due, else the one held."""
        if self.due(t):
            self.value = self.measure(t, depth_m, env, rng)
            self.last_update_s = t
        return self.value

    def update(
        self, t: float, x: np.ndarray, env: Environment, rng: np.random.Generator
    ) -> CtdSample | None:
        return self.update_at(t, float(x[2]), env, rng)

    def reset(self) -> None:
        super().reset()
        self.value = None


class Altimeter(_ScalarSensor):
    """Vertical distance from the body origin down to the seabed, within ``max_range_m``."""

    def __init__(
        self, max_range_m: float = 30.0, noise_std_m: float = 0.1, rate_hz: float = 1.0
    ) -> None:
        super().__init__(rate_hz)
        self.max_range_m = _positive("max_range_m", max_range_m)
        self.noise_std_m = _non_negative("noise_std_m", noise_std_m)
        self.value: float | None = None

    def measure(self, x: np.ndarray, env: Environment, rng: np.random.Generator) -> float | None:
        # no bathymetry means an infinitely deep seabed: never in range
        altitude = env.seabed_depth_at(float(x[0]), float(x[1])) - float(x[2])
        if not math.isfinite(altitude) or altitude < 0 or altitude > self.max_range_m:
            return None
        return max(0.0, altitude + _noise(rng, self.noise_std_m))


class Usbl(_Periodic):
    """Acoustic range, bearing and elevation from the vehicle to a station at ``station_ned_m``.

    A fix is an event: ``update`` returns one only on the instant a ping is due and the station
    is within ``max_range_m``, and ``None`` otherwise.
    """

    def __init__(
        self,
        station_ned_m: Sequence[float],
        max_range_m: float = 1000.0,
        range_noise_std_m: float = 0.1,
        bearing_noise_std_rad: float = math.radians(1.0),
        elevation_noise_std_rad: float = 0.0,
        rate_hz: float = 1.0,
    ) -> None:
        super().__init__(rate_hz)
        station = np.asarray(station_ned_m, dtype=float)
        if station.shape != (3,) or not np.all(np.isfinite(station)):
            raise GlideStationError("station_ned_m", station_ned_m, "must be 3 finite numbers")
        self.station_ned_m = station
        self.max_range_m = _positive("max_range_m", max_range_m)
        self.range_noise_std_m = _non_negative("range_noise_std_m", range_noise_std_m)
        self.bearing_noise_std_rad = _non_negative("bearing_noise_std_rad", bearing_noise_std_rad)
        self.elevation_noise_std_rad = _non_negative(
            "elevation_noise_std_rad", elevation_noise_std_rad
        )

    def update(self, t: float, x: np.ndarray, rng: np.random.Generator) -> UsblFix | None:
        if not self.due(t):
            return None
        self.last_update_s = t  # the ping goes out whether or not the station answers
        d = self.station_ned_m - np.asarray(x[0:3], dtype=float)
        rng_m = float(np.linalg.norm(d))
        if rng_m > self.max_range_m:
            return None
        horizontal = math.hypot(d[0], d[1])
        return UsblFix(
            t_s=t,
            range_m=max(0.0, rng_m + _noise(rng, self.range_noise_std_m)),
            bearing_rad=wrap_angle(
                math.atan2(d[1], d[0]) + _noise(rng, self.bearing_noise_std_rad)
            ),
            elevation_rad=math.atan2(-d[2], horizontal) + _noise(rng, self.elevation_noise_std_rad),
        )


@dataclass(frozen=True)
class NavEstimate:
    """The vehicle's own idea of where it is."""

    t_s: float
    north_m: float
    east_m: float
    current_north_mps: float  # the current the estimate is integrating with
    current_east_mps: float
    since_fix_s: float
    distance_since_fix_m: float  # through the water: position error grows with it


@dataclass(frozen=True)
class Surfacing:
    """What the first fix after a dive told the dead reckoning."""

    dive_start_s: float  # time of the last fix before the dive
    fix_s: float  # time of the first fix after it
    correction_north_m: float  # GPS fix minus dead-reckoned position
    correction_east_m: float
    current_north_mps: float  # depth-averaged current over the dive
    current_east_mps: float


class DeadReckoning:
    """Position under water from speed through the water along the AHRS heading and pitch.

    Horizontal velocity is speed × cos(|pitch| + α) along the heading, plus the current
    estimate: α is the assumed angle of attack (a glide path is steeper than the pitch by it, the
    flight-model assumption), zero for a vehicle that flies along its axis. The speed comes from
    the vehicle's flight model or log, with white noise and a scale error.
    Every GPS fix resets the position. The first fix after a dive of at least ``min_dive_s``
    gives the depth-averaged current the way a Slocum does: the fix minus the dead-reckoned
    position, over the time since the last fix before the dive, added to the current used. With
    ``apply_current_estimate`` the next dive integrates with it.

    Error grows with time under water: the unknown part of the current (m/s × s), the heading
    bias and speed scale error (a fraction of the distance run), and the noise (a random walk).
    """

    def __init__(
        self,
        speed_noise_std_mps: float = 0.01,
        speed_scale: float = 1.0,
        angle_of_attack_rad: float = 0.0,
        current_ned_mps: tuple[float, float] = (0.0, 0.0),
        apply_current_estimate: bool = True,
        min_dive_s: float = 60.0,
    ) -> None:
        self.speed_noise_std_mps = _non_negative("speed_noise_std_mps", speed_noise_std_mps)
        self.speed_scale = _positive("speed_scale", speed_scale)
        self.angle_of_attack_rad = _non_negative("angle_of_attack_rad", angle_of_attack_rad)
        if len(current_ned_mps) != 2 or not all(math.isfinite(c) for c in current_ned_mps):
            raise GlideStationError("current_ned_mps", current_ned_mps, "must be 2 finite numbers")
        self.initial_current_mps = (float(current_ned_mps[0]), float(current_ned_mps[1]))
        self.apply_current_estimate = bool(apply_current_estimate)
        self.min_dive_s = _non_negative("min_dive_s", min_dive_s)
        self.surfacings: list[Surfacing] = []
        self._clear()

    def _clear(self) -> None:
        self.current_mps = self.initial_current_mps
        self._t: float | None = None
        self._n = self._e = 0.0
        self._fix_t: float | None = None
        self._distance = 0.0
        self._fix_lost = False
        self._velocity = (0.0, 0.0)

    def set_position(self, t: float, north_m: float, east_m: float) -> None:
        """Set the position to a known one (a fix, the launch point) at time ``t``."""
        self._t, self._n, self._e = float(t), float(north_m), float(east_m)
        self._fix_t = float(t)
        self._distance = 0.0
        self._fix_lost = False

    def reset(self) -> None:
        """Forget everything: position, current estimate and surfacings."""
        self.surfacings = []
        self._clear()

    @property
    def depth_averaged_current_mps(self) -> tuple[float, float] | None:
        """Depth-averaged current (north, east) from the latest dive, None before the first."""
        if not self.surfacings:
            return None
        s = self.surfacings[-1]
        return (s.current_north_mps, s.current_east_mps)

    @property
    def estimate(self) -> NavEstimate | None:
        if self._t is None or self._fix_t is None:
            return None
        return NavEstimate(
            t_s=self._t,
            north_m=self._n,
            east_m=self._e,
            current_north_mps=self.current_mps[0],
            current_east_mps=self.current_mps[1],
            since_fix_s=self._t - self._fix_t,
            distance_since_fix_m=self._distance,
        )

    def _integrate(self, t: float) -> None:
        if self._t is None:
            return
        dt = t - self._t
        if dt > 0:
            vn, ve = self._velocity
            self._n += (vn + self.current_mps[0]) * dt
            self._e += (ve + self.current_mps[1]) * dt
            self._distance += math.hypot(vn, ve) * dt
            self._t = t

    def advance(
        self, t: float, attitude: Attitude | None, speed_mps: float, fix: GpsFix | None
    ) -> NavEstimate | None:
        """Step the estimate to ``t`` with the measured speed through the water and attitude
        (held from here on), taking a GPS fix if there is a new one."""
        # the velocity measured at the last step carries the estimate over the interval since
        self._integrate(t)
        if fix is None:
            self._fix_lost = self._fix_t is not None
        elif self._fix_t is None or fix.t_s > self._fix_t:
            self._take_fix(fix)
            self._integrate(t)
        if attitude is not None:
            horizontal = speed_mps * math.cos(abs(attitude.pitch_rad) + self.angle_of_attack_rad)
            self._velocity = (
                horizontal * math.cos(attitude.yaw_rad),
                horizontal * math.sin(attitude.yaw_rad),
            )
        return self.estimate

    def _take_fix(self, fix: GpsFix) -> None:
        if self._fix_lost and self._fix_t is not None and self._t is not None:
            duration = fix.t_s - self._fix_t
            if duration >= self.min_dive_s:
                dn = fix.north_m - self._n
                de = fix.east_m - self._e
                cn = self.current_mps[0] + dn / duration
                ce = self.current_mps[1] + de / duration
                self.surfacings.append(Surfacing(self._fix_t, fix.t_s, dn, de, cn, ce))
                if self.apply_current_estimate:
                    self.current_mps = (cn, ce)
        self.set_position(fix.t_s, fix.north_m, fix.east_m)

    def update(
        self,
        t: float,
        x: np.ndarray,
        env: Environment,
        rng: np.random.Generator,
        attitude: Attitude | None,
        fix: GpsFix | None,
    ) -> NavEstimate | None:
        """``advance`` with the speed through the water measured from the true state."""
        speed = speed_through_water(t, x, env) * self.speed_scale
        speed = max(0.0, speed + _noise(rng, self.speed_noise_std_mps))
        return self.advance(t, attitude, speed, fix)


@dataclass(frozen=True)
class Reading:
    """The latest value of every instrument at ``t_s``; None where absent or invalid."""

    t_s: float
    depth_m: float | None
    attitude: Attitude | None
    gps: GpsFix | None
    altitude_m: float | None
    usbl: UsblFix | None  # only on the instant of a reply
    navigation: NavEstimate | None
    ctd: CtdSample | None = None


@dataclass
class SensorSuite:
    """A vehicle's instruments sharing one seeded generator, read together.

    Sensors are sampled in a fixed order, so the same seed and the same sequence of reads give
    the same readings. A sensor set to None is absent and reads None.
    """

    seed: int = 0
    depth: DepthSensor | None = field(default_factory=DepthSensor)
    ahrs: Ahrs | None = field(default_factory=Ahrs)
    gps: Gps | None = field(default_factory=Gps)
    altimeter: Altimeter | None = field(default_factory=Altimeter)
    usbl: Usbl | None = None
    dead_reckoning: DeadReckoning | None = field(default_factory=DeadReckoning)
    ctd: Ctd | None = None  # last in the read order: adding one leaves the others' noise as it was

    def __post_init__(self) -> None:
        if self.dead_reckoning is not None and self.ahrs is None:
            raise GlideStationError("ahrs", None, "dead reckoning needs an AHRS for heading")
        self.reset()

    def reset(self) -> None:
        """Back to the state just after construction: the generator re-seeded, sensors empty."""
        self.rng = np.random.default_rng(self.seed)
        self.last_read_s: float | None = None
        sensors = (self.depth, self.ahrs, self.gps, self.altimeter, self.usbl,
                   self.dead_reckoning, self.ctd)  # fmt: skip
        for s in sensors:
            if s is not None:
                s.reset()

    def read(self, t: float, x: np.ndarray, env: Environment) -> Reading:
        if not math.isfinite(t) or (self.last_read_s is not None and t < self.last_read_s):
            raise GlideStationError("t", t, f"must not go back before {self.last_read_s} s")
        x = np.asarray(x, dtype=float)
        if x.ndim != 1 or x.shape[0] < 13:
            raise GlideStationError("x", x.shape, "must be a state vector of at least 13 values")
        self.last_read_s = t
        rng = self.rng
        depth = self.depth.update(t, x, env, rng) if self.depth else None
        attitude = self.ahrs.update(t, x, rng) if self.ahrs else None
        fix = self.gps.update(t, x, rng) if self.gps else None
        altitude = self.altimeter.update(t, x, env, rng) if self.altimeter else None
        usbl = self.usbl.update(t, x, rng) if self.usbl else None
        nav = (
            self.dead_reckoning.update(t, x, env, rng, attitude, fix)
            if self.dead_reckoning
            else None
        )
        ctd = self.ctd.update(t, x, env, rng) if self.ctd else None
        return Reading(t, depth, attitude, fix, altitude, usbl, nav, ctd)

    def read_trajectory(self, traj: Trajectory, env: Environment) -> list[Reading]:
        """Readings at every recorded instant of a simulated run, in order."""
        return [self.read(float(t), x, env) for t, x in zip(traj.t, traj.states, strict=True)]

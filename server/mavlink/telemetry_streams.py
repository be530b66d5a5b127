"""The telemetry a vehicle streams: default rates, per-peer intervals and the messages.

Rates start at ArduSub-like defaults; each ground station may change them for itself with
SET_MESSAGE_INTERVAL or REQUEST_DATA_STREAM and ask for one message with REQUEST_MESSAGE.
Messages are built from the vehicle's ``VehicleState``; glider values go out as
NAMED_VALUE_FLOAT.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any, Protocol

from .dialect import mavlink as m
from .endpoint import Peer
from .identity import Identity
from .state import VehicleState

UINT16_MAX = 65535
INT32_MAX = 2**31 - 1
# guidance modes as NAMED_VALUE_FLOAT "GS_MODE"
GUIDANCE_MODES = {None: 0, "glide": 1, "propelled": 2, "hover": 3, "spiral": 4, "surface": 5,
                  "docked": 6}  # fmt: skip


class Telemetry(Protocol):
    """What the message builders read of a vehicle."""

    identity: Identity
    system_id: int
    armed: bool
    mode: str
    state: VehicleState
    home: tuple[float, float]
    critical: bool

    def boot_ms(self) -> int: ...
    def mission_current(self) -> Any: ...
    def navigation_target(self) -> tuple[float, float] | None: ...


def _deg_e7(deg: float) -> int:
    return int(round(deg * 1e7))


def heartbeat(v: Telemetry) -> Any:
    return m.MAVLink_heartbeat_message(
        m.MAV_TYPE_SUBMARINE, v.identity.autopilot, v.identity.base_mode(v.mode, v.armed),
        v.identity.custom_mode(v.mode), v.identity.system_status(v.armed, v.critical), 3,
    )  # fmt: skip


def attitude(v: Telemetry) -> Any:
    s = v.state
    return m.MAVLink_attitude_message(v.boot_ms(), s.roll_rad, s.pitch_rad, s.yaw_rad,
                                      *s.rates_rad_s)  # fmt: skip


def _heading_cdeg(s: VehicleState) -> int:
    return int(round(math.degrees(s.yaw_rad) % 360.0 * 100)) % 36000


def global_position_int(v: Telemetry) -> Any:
    s = v.state
    alt_mm = int(round(-s.depth_m * 1000))  # the sea surface is 0 m above mean sea level
    return m.MAVLink_global_position_int_message(
        v.boot_ms(), _deg_e7(s.lat_deg), _deg_e7(s.lon_deg), alt_mm, alt_mm,
        int(round(s.v_north_mps * 100)), int(round(s.v_east_mps * 100)),
        int(round(s.v_down_mps * 100)), _heading_cdeg(s),
    )  # fmt: skip


def local_position_ned(v: Telemetry) -> Any:
    s = v.state
    return m.MAVLink_local_position_ned_message(
        v.boot_ms(), s.north_m, s.east_m, s.depth_m, s.v_north_mps, s.v_east_mps, s.v_down_mps
    )


def vfr_hud(v: Telemetry) -> Any:
    s = v.state
    throttle = 0
    return m.MAVLink_vfr_hud_message(
        s.speed_mps, s.ground_speed_mps, int(math.degrees(s.yaw_rad) % 360.0), throttle,
        -s.depth_m, -s.v_down_mps,
    )  # fmt: skip


def scaled_pressure2(v: Telemetry) -> Any:
    """The external depth sensor, as ArduSub reports its Bar30."""
    s = v.state
    return m.MAVLink_scaled_pressure2_message(v.boot_ms(), s.pressure_hpa, 0.0, 1500, 0)


def _remaining(s: VehicleState) -> int:
    return max(0, min(100, int(round(s.battery_soc * 100))))


_SENSORS = (
    m.MAV_SYS_STATUS_SENSOR_3D_GYRO | m.MAV_SYS_STATUS_SENSOR_3D_ACCEL
    | m.MAV_SYS_STATUS_SENSOR_3D_MAG | m.MAV_SYS_STATUS_SENSOR_ABSOLUTE_PRESSURE
    | m.MAV_SYS_STATUS_SENSOR_GPS | m.MAV_SYS_STATUS_SENSOR_BATTERY
)  # fmt: skip


# as ArduPilot: no fence, and so none breached (MAVProxy reads a missing health bit as a breach)
_HEALTHY = _SENSORS | m.MAV_SYS_STATUS_GEOFENCE


def sys_status(v: Telemetry) -> Any:
    # the energy model has no bus voltage or current: sent as "not measured"
    return m.MAVLink_sys_status_message(
        _SENSORS, _SENSORS, _HEALTHY, 0, UINT16_MAX, -1, _remaining(v.state), 0, 0, 0, 0, 0, 0
    )


def battery_status(v: Telemetry) -> Any:
    s = v.state
    voltages = [UINT16_MAX] * 10
    return m.MAVLink_battery_status_message(
        0, m.MAV_BATTERY_FUNCTION_ALL, m.MAV_BATTERY_TYPE_UNKNOWN, 32767, voltages, -1, -1,
        int(s.energy_used_j / 100.0), _remaining(s),
    )  # fmt: skip


def gps_raw_int(v: Telemetry) -> Any:
    """A 3-D fix only with the antenna out of the water; under water, no fix."""
    s = v.state
    fix = m.GPS_FIX_TYPE_3D_FIX if s.at_surface else m.GPS_FIX_TYPE_NO_FIX
    sats = 10 if s.at_surface else 0
    eph = 120 if s.at_surface else UINT16_MAX
    cog = int(round(math.degrees(math.atan2(s.v_east_mps, s.v_north_mps)) % 360.0 * 100))
    return m.MAVLink_gps_raw_int_message(
        int(time.time() * 1e6), fix, _deg_e7(s.lat_deg), _deg_e7(s.lon_deg),
        int(round(-s.depth_m * 1000)), eph, eph, int(round(s.ground_speed_mps * 100)),
        cog % 36000, sats,
    )  # fmt: skip


def home_position(v: Telemetry) -> Any:
    lat, lon = v.home
    return m.MAVLink_home_position_message(
        _deg_e7(lat), _deg_e7(lon), 0, 0.0, 0.0, 0.0, [1.0, 0.0, 0.0, 0.0], 0.0, 0.0, 0.0,
        int(time.time() * 1e6),
    )  # fmt: skip


def extended_sys_state(v: Telemetry) -> Any:
    landed = m.MAV_LANDED_STATE_IN_AIR if v.armed else m.MAV_LANDED_STATE_ON_GROUND
    return m.MAVLink_extended_sys_state_message(m.MAV_VTOL_STATE_UNDEFINED, landed)


def mission_current(v: Telemetry) -> Any:
    return v.mission_current()


def nav_controller_output(v: Telemetry) -> Any:
    """Bearing and distance to the item being flown to (no setpoint angles: the current
    attitude stands in for them)."""
    s = v.state
    target = v.navigation_target()
    bearing, dist = int(math.degrees(s.yaw_rad)), 0
    if target is not None:
        dn, de = target[0] - s.north_m, target[1] - s.east_m
        bearing = int(round(math.degrees(math.atan2(de, dn))))
        dist = min(int(math.hypot(dn, de)), UINT16_MAX)
    return m.MAVLink_nav_controller_output_message(
        math.degrees(s.roll_rad), math.degrees(s.pitch_rad), bearing, bearing, dist, 0.0, 0.0,
        0.0,
    )  # fmt: skip


def system_time(v: Telemetry) -> Any:
    return m.MAVLink_system_time_message(int(time.time() * 1e6), v.boot_ms())


def named_values(v: Telemetry) -> list[Any]:
    """The glider's own values: guidance mode and each actuator (buoyancy, moving masses)."""
    s = v.state
    out = [m.MAVLink_named_value_float_message(v.boot_ms(), b"GS_MODE",
                                               float(GUIDANCE_MODES.get(s.mode, 0)))]  # fmt: skip
    for i, (name, value) in enumerate(sorted(s.actuators.items())):
        label = f"ACT{i}_{name.split('.')[0]}"[:10].encode()
        out.append(m.MAVLink_named_value_float_message(v.boot_ms(), label, value))
    return out


Builder = Callable[[Telemetry], Any]
BUILDERS: dict[int, Builder] = {
    m.MAVLINK_MSG_ID_HEARTBEAT: heartbeat,
    m.MAVLINK_MSG_ID_ATTITUDE: attitude,
    m.MAVLINK_MSG_ID_GLOBAL_POSITION_INT: global_position_int,
    m.MAVLINK_MSG_ID_LOCAL_POSITION_NED: local_position_ned,
    m.MAVLINK_MSG_ID_VFR_HUD: vfr_hud,
    m.MAVLINK_MSG_ID_SCALED_PRESSURE2: scaled_pressure2,
    m.MAVLINK_MSG_ID_SYS_STATUS: sys_status,
    m.MAVLINK_MSG_ID_BATTERY_STATUS: battery_status,
    m.MAVLINK_MSG_ID_GPS_RAW_INT: gps_raw_int,
    m.MAVLINK_MSG_ID_HOME_POSITION: home_position,
    m.MAVLINK_MSG_ID_EXTENDED_SYS_STATE: extended_sys_state,
    m.MAVLINK_MSG_ID_MISSION_CURRENT: mission_current,
    m.MAVLINK_MSG_ID_NAV_CONTROLLER_OUTPUT: nav_controller_output,
    m.MAVLINK_MSG_ID_SYSTEM_TIME: system_time,
    m.MAVLINK_MSG_ID_NAMED_VALUE_FLOAT: named_values,
}

# default rates in Hz (ArduSub's SR0 defaults where it has one)
DEFAULT_HZ: dict[int, float] = {
    m.MAVLINK_MSG_ID_HEARTBEAT: 1.0,
    m.MAVLINK_MSG_ID_ATTITUDE: 10.0,
    m.MAVLINK_MSG_ID_GLOBAL_POSITION_INT: 3.0,
    m.MAVLINK_MSG_ID_LOCAL_POSITION_NED: 3.0,
    m.MAVLINK_MSG_ID_VFR_HUD: 4.0,
    m.MAVLINK_MSG_ID_SCALED_PRESSURE2: 2.0,
    m.MAVLINK_MSG_ID_SYS_STATUS: 2.0,
    m.MAVLINK_MSG_ID_BATTERY_STATUS: 1.0,
    m.MAVLINK_MSG_ID_GPS_RAW_INT: 2.0,
    m.MAVLINK_MSG_ID_HOME_POSITION: 0.2,
    m.MAVLINK_MSG_ID_EXTENDED_SYS_STATE: 1.0,
    m.MAVLINK_MSG_ID_MISSION_CURRENT: 2.0,
    m.MAVLINK_MSG_ID_NAV_CONTROLLER_OUTPUT: 2.0,
    m.MAVLINK_MSG_ID_SYSTEM_TIME: 1.0,
    m.MAVLINK_MSG_ID_NAMED_VALUE_FLOAT: 1.0,
}

# REQUEST_DATA_STREAM groups, as ArduPilot assigns the messages to them
DATA_STREAMS: dict[int, tuple[int, ...]] = {
    m.MAV_DATA_STREAM_EXTENDED_STATUS: (
        m.MAVLINK_MSG_ID_SYS_STATUS, m.MAVLINK_MSG_ID_GPS_RAW_INT,
        m.MAVLINK_MSG_ID_MISSION_CURRENT, m.MAVLINK_MSG_ID_NAV_CONTROLLER_OUTPUT,
        m.MAVLINK_MSG_ID_BATTERY_STATUS, m.MAVLINK_MSG_ID_EXTENDED_SYS_STATE,
    ),
    m.MAV_DATA_STREAM_POSITION: (
        m.MAVLINK_MSG_ID_GLOBAL_POSITION_INT, m.MAVLINK_MSG_ID_LOCAL_POSITION_NED,
    ),
    m.MAV_DATA_STREAM_EXTRA1: (m.MAVLINK_MSG_ID_ATTITUDE,),
    m.MAV_DATA_STREAM_EXTRA2: (m.MAVLINK_MSG_ID_VFR_HUD,),
    m.MAV_DATA_STREAM_EXTRA3: (
        m.MAVLINK_MSG_ID_SYSTEM_TIME, m.MAVLINK_MSG_ID_SCALED_PRESSURE2,
        m.MAVLINK_MSG_ID_NAMED_VALUE_FLOAT, m.MAVLINK_MSG_ID_HOME_POSITION,
    ),
}  # fmt: skip
MIN_INTERVAL_S = 0.01  # at most 100 Hz a message


def start_streams(peer: Peer, now: float) -> None:
    """A new ground station gets the default rates."""
    peer.streams = {k: 1.0 / hz for k, hz in DEFAULT_HZ.items()}
    peer.due = dict.fromkeys(peer.streams, now)


def set_interval(peer: Peer, msg_id: int, interval_us: float, now: float) -> bool:
    """SET_MESSAGE_INTERVAL: -1 stops, 0 restores the default; False for a message we lack."""
    if msg_id not in BUILDERS:
        return False
    if interval_us < 0:
        peer.streams.pop(msg_id, None)
        peer.due.pop(msg_id, None)
        return True
    if interval_us == 0:
        if msg_id not in DEFAULT_HZ:
            return True
        interval = 1.0 / DEFAULT_HZ[msg_id]
    else:
        interval = max(interval_us / 1e6, MIN_INTERVAL_S)
    peer.streams[msg_id] = interval
    peer.due[msg_id] = now
    return True


def request_data_stream(peer: Peer, stream_id: int, rate_hz: int, start: bool, now: float) -> None:
    groups = DATA_STREAMS.values() if stream_id == m.MAV_DATA_STREAM_ALL else (
        DATA_STREAMS.get(stream_id, ()),
    )  # fmt: skip
    for group in groups:
        for msg_id in group:
            if start and rate_hz > 0:
                set_interval(peer, msg_id, 1e6 / rate_hz, now)
            else:
                set_interval(peer, msg_id, -1, now)


def due(peer: Peer, now: float) -> list[int]:
    """The messages due to this peer now; their next times move on."""
    out = []
    for msg_id, t in peer.due.items():
        if t <= now:
            out.append(msg_id)
            interval = peer.streams[msg_id]
            # keep the cadence; after a stall start again from now rather than burst
            peer.due[msg_id] = t + interval if now - t < interval else now + interval
    return out


def build(v: Telemetry, msg_id: int) -> list[Any]:
    made = BUILDERS[msg_id](v)
    return made if isinstance(made, list) else [made]

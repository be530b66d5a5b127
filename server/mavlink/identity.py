"""How a vehicle introduces itself: autopilot type, flight modes, heartbeat flags.

Two identities: ArduPilot (ArduSub's custom modes, base_mode and system_status as ArduSub sets
them; home is mission item 0) and PX4 (main/sub custom modes; the mission list has no home),
for tools such as MAVSDK that only start and pause missions on PX4.
"""

from __future__ import annotations

from dataclasses import dataclass

from .dialect import mavlink as m

# the gateway's flight modes; what each does to a run is in docs/mavlink.md
MODES = ("manual", "stabilize", "alt_hold", "auto", "guided", "surface", "poshold")
HOLD_MODES = frozenset(("manual", "stabilize", "alt_hold", "guided", "poshold"))

ARDUSUB_MODES = {
    "stabilize": 0, "alt_hold": 2, "auto": 3, "guided": 4, "surface": 9, "poshold": 16,
    "manual": 19,
}  # fmt: skip
# PX4 custom mode: main mode in byte 2, sub mode in byte 3
PX4_MODES = {
    "manual": (1, 0), "alt_hold": (2, 0), "poshold": (3, 0), "guided": (4, 3),
    "auto": (4, 4), "surface": (4, 6), "stabilize": (7, 0),
}  # fmt: skip

_CAPABILITIES = (
    m.MAV_PROTOCOL_CAPABILITY_MISSION_FLOAT
    | m.MAV_PROTOCOL_CAPABILITY_PARAM_FLOAT
    | m.MAV_PROTOCOL_CAPABILITY_MISSION_INT
    | m.MAV_PROTOCOL_CAPABILITY_COMMAND_INT
    | m.MAV_PROTOCOL_CAPABILITY_MAVLINK2
)


@dataclass(frozen=True)
class Identity:
    name: str
    autopilot: int
    capabilities: int
    home_is_item_zero: bool  # ArduPilot keeps home as mission item 0

    def custom_mode(self, mode: str) -> int:
        if self.name == "ardupilot":
            return ARDUSUB_MODES[mode]
        main, sub = PX4_MODES[mode]
        return (main << 16) | (sub << 24)

    def mode_of(self, custom_mode: int) -> str | None:
        """The gateway mode a custom mode number asks for (None: not one of ours)."""
        if self.name == "ardupilot":
            return next((k for k, v in ARDUSUB_MODES.items() if v == custom_mode), None)
        main, sub = (custom_mode >> 16) & 0xFF, (custom_mode >> 24) & 0xFF
        for k, (mm, ss) in PX4_MODES.items():
            if mm == main and (ss == sub or (ss == 0 and sub == 0)):
                return k
        return None

    def base_mode(self, mode: str, armed: bool) -> int:
        """ArduSub: stabilize and manual input always, guided in the navigating modes."""
        flags = m.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | m.MAV_MODE_FLAG_STABILIZE_ENABLED
        if self.name == "ardupilot":
            flags |= m.MAV_MODE_FLAG_MANUAL_INPUT_ENABLED
            if mode in ("auto", "guided", "poshold"):
                flags |= m.MAV_MODE_FLAG_GUIDED_ENABLED
        elif mode in ("auto", "guided", "surface"):
            flags |= m.MAV_MODE_FLAG_AUTO_ENABLED | m.MAV_MODE_FLAG_GUIDED_ENABLED
        elif mode == "manual":
            flags |= m.MAV_MODE_FLAG_MANUAL_INPUT_ENABLED
        if armed:
            flags |= m.MAV_MODE_FLAG_SAFETY_ARMED
        return flags

    def system_status(self, armed: bool, critical: bool) -> int:
        if critical:
            return m.MAV_STATE_CRITICAL
        return m.MAV_STATE_ACTIVE if armed else m.MAV_STATE_STANDBY


IDENTITIES = {
    "ardupilot": Identity(
        "ardupilot", m.MAV_AUTOPILOT_ARDUPILOTMEGA,
        _CAPABILITIES | m.MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_C_CAST, True,
    ),
    "px4": Identity(
        "px4", m.MAV_AUTOPILOT_PX4, _CAPABILITIES | m.MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE,
        False,
    ),
}  # fmt: skip

"""The MAVLink 2 dialect the gateway speaks (ardupilotmega: common plus ArduPilot's own)."""

from pymavlink.dialects.v20 import ardupilotmega as mavlink

__all__ = ["mavlink"]

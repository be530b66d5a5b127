"""COMMAND_LONG and COMMAND_INT: one COMMAND_ACK for every command message.

Commands that change the vehicle (arm, start, mode) are idempotent under retries: a repeat of
a command carried out within ``RETRY_WINDOW_S`` gets ACCEPTED again without running it twice,
and a repeat of one still being carried out waits for its answer. A refused command changed
nothing, so its repeat is tried afresh. Anything the gateway
does not implement is answered UNSUPPORTED.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from .dialect import mavlink as m
from .endpoint import Peer

if TYPE_CHECKING:
    from .vehicle import Vehicle

log = logging.getLogger("glidestation.mavlink")

RETRY_WINDOW_S = 5.0
STATEFUL = frozenset(
    (m.MAV_CMD_COMPONENT_ARM_DISARM, m.MAV_CMD_MISSION_START, m.MAV_CMD_DO_SET_MODE,
     m.MAV_CMD_DO_SET_MISSION_CURRENT)
)  # fmt: skip

# a result now, or a deferred one: the vehicle calls back with it when the work is done
Result = int | None
Reply = Callable[[int], None]


def command_params(msg: Any) -> tuple[float, ...]:
    if msg.get_type() == "COMMAND_INT":
        return (msg.param1, msg.param2, msg.param3, msg.param4, float(msg.x), float(msg.y),
                msg.z)  # fmt: skip
    return (msg.param1, msg.param2, msg.param3, msg.param4, msg.param5, msg.param6, msg.param7)


def ack(command: int, result: int, peer: Peer) -> Any:
    return m.MAVLink_command_ack_message(command, result, 0, 0, peer.system, peer.component)


def handle(vehicle: Vehicle, peer: Peer, msg: Any) -> None:
    command = int(msg.command)
    params = command_params(msg)
    now = time.monotonic()
    cache: dict[tuple[Any, ...], tuple[float, int | None]] = peer.state.setdefault("commands", {})
    key = (command, params)
    if command in STATEFUL:
        for k, (t, _) in list(cache.items()):
            if now - t > RETRY_WINDOW_S:
                del cache[k]
        if key in cache:
            _, done = cache[key]
            if done is not None:  # a retry of a command already carried out
                vehicle.send(peer, ack(command, done, peer))
            return  # else its answer is on the way
        cache[key] = (now, None)

    def reply(result: int) -> None:
        if command in STATEFUL:
            if result == m.MAV_RESULT_ACCEPTED:
                cache[key] = (time.monotonic(), result)
            else:  # it changed nothing: a retry may be tried afresh
                cache.pop(key, None)
        vehicle.send(peer, ack(command, result, peer))

    try:
        result = dispatch(vehicle, peer, command, params, reply)
    except Exception:  # still one answer for the command
        log.exception("MAVLink system %d: command %d", vehicle.system_id, command)
        result = m.MAV_RESULT_FAILED
    if result is not None:
        reply(result)


def dispatch(
    vehicle: Vehicle, peer: Peer, command: int, p: tuple[float, ...], reply: Reply
) -> Result:
    if command == m.MAV_CMD_COMPONENT_ARM_DISARM:
        if p[0] not in (0.0, 1.0):  # as ArduPilot: 1 arms, 0 disarms, nothing else
            return m.MAV_RESULT_UNSUPPORTED
        return vehicle.arm(p[0] == 1.0, reply)
    if command == m.MAV_CMD_MISSION_START:
        return vehicle.mission_start(int(p[0]), int(p[1]), reply)
    if command == m.MAV_CMD_DO_SET_MODE:
        if not int(p[0]) & m.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED:
            return m.MAV_RESULT_DENIED
        # PX4 sends its main and sub mode apart; ArduPilot the mode number
        px4 = vehicle.identity.name == "px4"
        custom = (int(p[1]) << 16) | (int(p[2]) << 24) if px4 else int(p[1])
        mode = vehicle.identity.mode_of(custom)
        if mode is None:
            return m.MAV_RESULT_DENIED
        return vehicle.set_mode(mode, reply)
    if command == m.MAV_CMD_REQUEST_MESSAGE:
        return vehicle.request_message(peer, int(p[0]))
    if command == m.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES:
        return vehicle.request_message(peer, m.MAVLINK_MSG_ID_AUTOPILOT_VERSION)
    if command == m.MAV_CMD_GET_HOME_POSITION:
        return vehicle.request_message(peer, m.MAVLINK_MSG_ID_HOME_POSITION)
    if command == m.MAV_CMD_SET_MESSAGE_INTERVAL:
        return vehicle.set_interval(peer, int(p[0]), p[1])
    if command == m.MAV_CMD_DO_SET_MISSION_CURRENT:
        if p[0] == -1:  # only a reset of the jump counters, which these missions do not have
            return vehicle.set_current(None, reply)
        if not float(p[0]).is_integer():
            return m.MAV_RESULT_FAILED
        return vehicle.set_current(int(p[0]), reply)
    return m.MAV_RESULT_UNSUPPORTED

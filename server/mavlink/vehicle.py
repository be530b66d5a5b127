"""One simulated glider as a MAVLink vehicle: bound to a stored mission, flying its runs.

Before a run the vehicle sits disarmed on the surface at the mission's start. ARM and then
MISSION_START (or mode AUTO while armed) start a run through the RunManager; telemetry then
comes from that run's frames and MISSION_CURRENT / MISSION_ITEM_REACHED / STATUSTEXT from its
events. Set current and a mission uploaded during the run change what the run flies through
its run control (``RunManager.jump`` / ``replace_mission``). Every method runs on the
gateway's loop thread; database work and run control go to its worker threads and come back
through ``Gateway.submit``.
"""

from __future__ import annotations

import logging
import math
import time
from functools import partial
from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as package_version
from typing import TYPE_CHECKING, Any

from missions.formats.items import Place
from missions.geodesy import LocalFrame

from ..run_manager import RunControl, Speed
from . import commands, parameters, telemetry_streams
from .backend import StoredMission, keep_not_carried, reason_of
from .dialect import mavlink as m
from .endpoint import Endpoint, Peer
from .identity import HOLD_MODES, Identity
from .mission_transfer import (
    MISSION,
    RETRIES,
    OnboardList,
    Upload,
    item_from_message,
    item_message,
    mission_of,
    onboard,
    result_for,
)
from .progress import Progress
from .state import VehicleState, at_rest, from_row
from .tlog import Tlog, tlog_path

if TYPE_CHECKING:
    from .gateway import Gateway

log = logging.getLogger("glidestation.mavlink")

STATUSTEXT_LEN = 50
SEVERITY = {"abort": m.MAV_SEVERITY_CRITICAL, "failed": m.MAV_SEVERITY_CRITICAL,
            "fault": m.MAV_SEVERITY_WARNING, "dock_failed": m.MAV_SEVERITY_WARNING,
            "dock_miss": m.MAV_SEVERITY_NOTICE}  # fmt: skip
FTP_NAK, FTP_FILE_NOT_FOUND, FTP_UNKNOWN_COMMAND = 129, 10, 7
FTP_OPEN = frozenset((4, 6, 11))  # OpenFileRO, CreateFile, OpenFileWO


def _version() -> int:
    """The package version as ArduPilot packs it: major, minor, patch, release type."""
    try:
        parts = [int(p) for p in package_version("glidestation").split(".")[:3] if p.isdigit()]
    except PackageNotFoundError:
        parts = []
    major, minor, patch = [*parts, 0, 0, 0][:3]
    return (major << 24) | (minor << 16) | (patch << 8) | m.FIRMWARE_VERSION_TYPE_OFFICIAL


class Vehicle:
    """A MAVLink system for one stored mission: its onboard list, mode, arming, the run it
    flies and what it tells its ground stations."""

    def __init__(
        self, gateway: Gateway, stored: StoredMission, system_id: int, identity: Identity,
        speed: Speed,
    ) -> None:  # fmt: skip
        self.gateway = gateway
        self.system_id = system_id
        self.identity = identity
        self.speed = speed
        self.endpoint: Endpoint | None = None
        self.armed = False
        self.mode = "manual"
        self.critical = False
        self.run_id: int | None = None  # the live run, or the last one
        self.control: RunControl | None = None  # while a run is live
        self.upload: Upload | None = None
        self.tlog: Tlog | None = None
        self.auto_close = False  # opened for a run started through the API
        self.ended = time.monotonic()  # when the last run ended (or the vehicle opened)
        self._boot = time.monotonic()
        self._frame_seq = -1
        self._events_seen = 0
        self._text_id = 0
        self._after_run: StoredMission | None = None
        self._start_at: tuple[int, Place] | None = None  # set current before a run: its start
        self._adopt(stored)
        self.state = self._rest_state()
        self.progress = Progress.of(self.onboard, self.frame)

    # the mission -------------------------------------------------------------------------
    def _adopt(self, stored: StoredMission) -> None:
        self.stored = stored
        mission = stored.mission
        self.frame = LocalFrame(mission.origin.lat_deg, mission.origin.lon_deg)
        self.home = (mission.origin.lat_deg, mission.origin.lon_deg)
        self.onboard: OnboardList = onboard(mission, self.identity)

    def _replace_list(self, stored: StoredMission) -> None:
        """A new revision becomes the onboard list of a vehicle between runs."""
        self._adopt(stored)
        self.progress = Progress.of(self.onboard, self.frame)
        self.state = self._rest_state(self.state)
        self._start_at = None

    def _rest_state(self, previous: VehicleState | None = None) -> VehicleState:
        m_ = self.stored.mission
        north, east = self.stored.start_ne
        return at_rest(self.frame, north, east, m_.start.depth_m,
                       math.radians(m_.start.heading_deg), previous)  # fmt: skip

    @property
    def mission_id(self) -> int:
        return self.stored.id

    @property
    def live(self) -> bool:
        return self.control is not None

    def describe(self) -> dict[str, Any]:
        return {
            "mission_id": self.mission_id,
            "mission_revision": self.stored.revision,
            "system_id": self.system_id,
            "port": self.endpoint.port if self.endpoint else None,
            "autopilot": self.identity.name,
            "signed": bool(self.endpoint and self.endpoint.key),
            "armed": self.armed,
            "mode": self.mode,
            "run_id": self.run_id if self.live else None,
            "last_run_id": self.run_id,
            "peers": [f"{a[0]}:{a[1]}" for a in self.endpoint.peers] if self.endpoint else [],
            "received": self.endpoint.received if self.endpoint else 0,
            "sent": self.endpoint.sent if self.endpoint else 0,
            "errors": dict(self.endpoint.errors) if self.endpoint else {},
        }

    # what telemetry reads ----------------------------------------------------------------
    def boot_ms(self) -> int:
        return int((time.monotonic() - self._boot) * 1000) & 0xFFFFFFFF

    def mission_current(self) -> Any:
        p = self.progress
        state = p.state
        if self.live and state != m.MISSION_STATE_COMPLETE:
            paused = self.control is not None and not self.control.go.is_set()
            state = m.MISSION_STATE_PAUSED if paused else m.MISSION_STATE_ACTIVE
        in_mission = 1 if self.mode == "auto" else 2 if self.live else 0
        return m.MAVLink_mission_current_message(p.current_seq, self.onboard.count, state,
                                                 in_mission)  # fmt: skip

    def navigation_target(self) -> tuple[float, float] | None:
        target = self.progress.current_target
        return target.north_east if target else None

    # sending -----------------------------------------------------------------------------
    def send(self, peer: Peer, msg: Any) -> None:
        assert self.endpoint is not None
        self.endpoint.send(peer, msg)

    def broadcast(self, msg: Any) -> None:
        if self.endpoint is not None:
            self.endpoint.broadcast(msg)

    def text(
        self, text: str, severity: int = m.MAV_SEVERITY_INFO, peer: Peer | None = None
    ) -> None:
        """STATUSTEXT, in 50-character chunks sharing an id when it is longer."""
        raw = text.encode("utf-8", "replace")
        chunks = [raw[i : i + STATUSTEXT_LEN] for i in range(0, len(raw), STATUSTEXT_LEN)] or [b""]
        text_id = 0
        if len(chunks) > 1:
            self._text_id = self._text_id % 65535 + 1
            text_id = self._text_id
        for i, chunk in enumerate(chunks):
            msg = m.MAVLink_statustext_message(severity, chunk, text_id, i)
            if peer is None:
                self.broadcast(msg)
            else:
                self.send(peer, msg)

    # the loop's tick ---------------------------------------------------------------------
    def tick(self, now: float) -> None:
        self._follow_run()
        self._upload_timeouts(now)
        endpoint = self.endpoint
        if endpoint is None:
            return
        built: dict[int, list[Any]] = {}
        for peer in list(endpoint.peers.values()):
            for msg_id in telemetry_streams.due(peer, now):
                if msg_id not in built:
                    built[msg_id] = telemetry_streams.build(self, msg_id)
                for msg in built[msg_id]:
                    endpoint.send(peer, msg)

    def _follow_run(self) -> None:
        c = self.control
        if c is None:
            return
        seq, row, _ = c.frame.get()
        if row is not None and seq != self._frame_seq:
            self._frame_seq = seq
            self.state = from_row(self.frame, row, self.state)
        events = c.events
        while self._events_seen < len(events):
            event = events[self._events_seen]
            self._events_seen += 1
            self._on_event(event)
        if c.finished:
            self._run_ended(c)

    def _on_event(self, event: Any) -> None:
        self.text(event.message, SEVERITY.get(event.kind, m.MAV_SEVERITY_INFO))
        if event.kind in ("abort", "failed"):
            self.critical = True
        pending = self._after_run
        replaced = event.kind == "mission_replaced"
        if replaced and pending is not None and pending.revision == event.data.get("revision"):
            # the events from here on are the new list's
            self._after_run = None
            self._adopt(pending)
            self.progress = Progress.of(self.onboard, self.frame)
            self.progress.state = m.MISSION_STATE_ACTIVE
        if event.kind in ("jump", "mission_replaced"):
            seq = self.onboard.seq_of(Place(event.data["behaviour"], event.data["waypoint"]))
            if seq is not None:
                self.progress.jump(seq)
                self.broadcast(self.mission_current())
        for seq in self.progress.event(event.kind):
            self.broadcast(m.MAVLink_mission_item_reached_message(seq))
        if self.progress.state == m.MISSION_STATE_NOT_STARTED:
            self.progress.state = m.MISSION_STATE_ACTIVE

    def _run_ended(self, c: RunControl) -> None:
        self.ended = time.monotonic()
        if c.status == "completed":
            for seq in self.progress.complete():
                self.broadcast(m.MAVLink_mission_item_reached_message(seq))
        severity = m.MAV_SEVERITY_INFO if c.status == "completed" else m.MAV_SEVERITY_WARNING
        self.text(f"run {c.run_id} {c.status}", severity)
        self.broadcast(self.mission_current())
        self.control = None  # the vehicle stays where the run ended
        if self._after_run is not None:  # a mission uploaded during the run
            self._adopt(self._after_run)
            self._after_run = None
        if self.tlog is not None:
            self.tlog.close()
            if self.endpoint is not None and self.tlog.write in self.endpoint.hooks:
                self.endpoint.hooks.remove(self.tlog.write)
            self.tlog = None

    # messages in -------------------------------------------------------------------------
    def on_new_peer(self, peer: Peer) -> None:
        telemetry_streams.start_streams(peer, time.monotonic())

    def handle(self, endpoint: Endpoint, peer: Peer, msg: Any) -> None:
        kind = msg.get_type()
        target = getattr(msg, "target_system", None)
        if target not in (None, 0, self.system_id):
            return  # for another system on this link
        handler = _HANDLERS.get(kind)
        if handler is not None:
            handler(self, peer, msg)

    def _command(self, peer: Peer, msg: Any) -> None:
        commands.handle(self, peer, msg)

    def _set_mode_message(self, peer: Peer, msg: Any) -> None:
        mode = self.identity.mode_of(int(msg.custom_mode))
        if mode is not None:
            self.set_mode(mode, lambda result: None)

    def _data_stream(self, peer: Peer, msg: Any) -> None:
        telemetry_streams.request_data_stream(
            peer, msg.req_stream_id, msg.req_message_rate, bool(msg.start_stop), time.monotonic()
        )

    def _ftp(self, peer: Peer, msg: Any) -> None:
        """No MAVLink FTP: a NAK, so ground stations fall back to the parameter protocol."""
        payload = bytes(msg.payload)
        seq = int.from_bytes(payload[0:2], "little")
        opcode = payload[3]
        error = FTP_FILE_NOT_FOUND if opcode in FTP_OPEN else FTP_UNKNOWN_COMMAND
        reply = bytearray(251)
        reply[0:2] = ((seq + 1) % 65536).to_bytes(2, "little")
        reply[2], reply[3], reply[4], reply[5] = payload[2], FTP_NAK, 1, opcode
        reply[12] = error
        self.send(peer, m.MAVLink_file_transfer_protocol_message(
            0, peer.system, peer.component, list(reply)))  # fmt: skip

    # commands ----------------------------------------------------------------------------
    def request_message(self, peer: Peer, msg_id: int) -> int:
        if msg_id == m.MAVLINK_MSG_ID_AUTOPILOT_VERSION:
            msgs = [self._autopilot_version()]
        elif msg_id in telemetry_streams.BUILDERS:
            msgs = telemetry_streams.build(self, msg_id)
        else:
            return m.MAV_RESULT_UNSUPPORTED
        self.gateway.after_ack(lambda: [self.send(peer, x) for x in msgs])
        return m.MAV_RESULT_ACCEPTED

    def _autopilot_version(self) -> Any:
        uid = self.system_id
        return m.MAVLink_autopilot_version_message(
            self.identity.capabilities, _version(), 0, 0, 0, bytes(8), bytes(8), bytes(8),
            0, 0, uid, bytes(18),
        )  # fmt: skip

    def set_interval(self, peer: Peer, msg_id: int, interval_us: float) -> int:
        if not math.isfinite(interval_us):
            return m.MAV_RESULT_DENIED
        ok = telemetry_streams.set_interval(peer, msg_id, interval_us, time.monotonic())
        return m.MAV_RESULT_ACCEPTED if ok else m.MAV_RESULT_UNSUPPORTED

    def set_current(self, seq: int | None, reply: commands.Reply) -> int | None:
        """Make item ``seq`` current (None: keep it). A live run continues from it (MISSION_CURRENT
        follows once it has jumped); between runs the next run starts there. A setting moves on
        to the navigation item after it, home to the first item; no such item: FAILED."""
        count = self.onboard.count
        if seq is None or seq == self.progress.current_seq:
            self.broadcast(self.mission_current())
            return m.MAV_RESULT_ACCEPTED
        target = self.onboard.jump_target(seq) if 0 <= seq < count else None
        if target is None:
            why = f"no item {seq}: the mission has items 0 to {count - 1}" if not (
                0 <= seq < count) else f"no navigation item at or after item {seq}"  # fmt: skip
            self.text(why, m.MAV_SEVERITY_WARNING)
            self.broadcast(self.mission_current())
            return m.MAV_RESULT_FAILED
        item, place = target
        if item != seq:
            self.text(f"item {seq} is a setting: flying from item {item}")
        if self.live and self.run_id is not None:
            self._work(partial(self.gateway.backend.jump, self.run_id, place, item), reply)
            return None
        self._start_at = target
        self.progress.jump(item)
        if self.progress.targets:
            self.progress.state = m.MISSION_STATE_NOT_STARTED
        self.broadcast(self.mission_current())
        return m.MAV_RESULT_ACCEPTED

    def arm(self, arm: bool, reply: commands.Reply) -> int | None:
        if arm:
            self.armed = True
            if self.mode == "auto" and not self.live:
                return self._start(reply)
            return m.MAV_RESULT_ACCEPTED
        self.armed = False
        if self.live and self.run_id is not None:
            self._work(partial(self.gateway.backend.stop, self.run_id, "disarmed over MAVLink"),
                       reply)  # fmt: skip
            return None
        return m.MAV_RESULT_ACCEPTED

    def mission_start(self, first: int, last: int, reply: commands.Reply) -> int | None:
        if not self.armed:
            self.text("arm before MISSION_START", m.MAV_SEVERITY_WARNING)
            return m.MAV_RESULT_DENIED
        if first != 0 and self.live:
            self.text("the run is flying: make an item current with DO_SET_MISSION_CURRENT",
                      m.MAV_SEVERITY_WARNING)  # fmt: skip
            return m.MAV_RESULT_DENIED
        if first != 0 and self.set_current(first, lambda r: None) != m.MAV_RESULT_ACCEPTED:
            return m.MAV_RESULT_DENIED
        self.mode = "auto"
        if self.live:
            return self._resume(reply)
        return self._start(reply)

    def set_mode(self, mode: str, reply: commands.Reply) -> int | None:
        previous, self.mode = self.mode, mode
        if not self.live:
            if mode == "auto" and self.armed:
                return self._start(reply)
            return m.MAV_RESULT_ACCEPTED
        run_id = self.run_id
        assert run_id is not None
        if mode == "auto":
            return self._resume(reply)
        if mode in HOLD_MODES and previous not in HOLD_MODES:
            self._work(partial(self.gateway.backend.pause, run_id), reply)
            return None
        if mode == "surface":
            self._work(partial(self.gateway.backend.surface, run_id), reply)
            return None
        return m.MAV_RESULT_ACCEPTED

    def _resume(self, reply: commands.Reply) -> int | None:
        c = self.control
        if c is not None and not c.go.is_set() and self.run_id is not None:
            self._work(partial(self.gateway.backend.resume, self.run_id), reply)
            return None
        return m.MAV_RESULT_ACCEPTED

    def _work(self, work: Any, reply: commands.Reply) -> None:
        def done(result: Any) -> None:
            if isinstance(result, Exception):
                self.text(reason_of(result)[1], m.MAV_SEVERITY_WARNING)
                reply(m.MAV_RESULT_FAILED)
            else:
                reply(m.MAV_RESULT_ACCEPTED)

        self.gateway.submit(work, done)

    def _start(self, reply: commands.Reply) -> None:
        def done(result: Any) -> None:
            if isinstance(result, Exception):
                path, reason = reason_of(result)
                self.text(f"run not started: {path + ': ' if path else ''}{reason}",
                          m.MAV_SEVERITY_ERROR)  # fmt: skip
                reply(m.MAV_RESULT_FAILED)
                return
            run_id, control, stored = result
            self.attach(run_id, control, stored)
            reply(m.MAV_RESULT_ACCEPTED)

        start = partial(self.gateway.backend.start, self.mission_id, self.speed, self._start_at)
        self._start_at = None
        self.gateway.submit(start, done)
        return None

    def attach(self, run_id: int, control: RunControl, stored: StoredMission) -> None:
        """Follow a run of this vehicle's mission (started here or through the API); its
        onboard list becomes the revision the run flies."""
        self._adopt(stored)
        self.run_id, self.control = run_id, control
        self.armed, self.mode, self.critical = True, "auto", False
        self._frame_seq, self._events_seen = -1, 0
        self.state = self._rest_state()
        self.progress = Progress.of(self.onboard, self.frame)
        self.progress.state = m.MISSION_STATE_ACTIVE
        if self.gateway.data_dir is not None and self.endpoint is not None:
            self.tlog = Tlog(tlog_path(self.gateway.data_dir, run_id))
            self.endpoint.hooks.append(self.tlog.write)
        self.text(f"run {run_id} started")

    # parameters --------------------------------------------------------------------------
    def _params(self) -> list[parameters.Param]:
        return parameters.params_of(self.stored.mission)

    def _param_value(self, p: parameters.Param, index: int, count: int) -> Any:
        v = parameters.value(self.stored.mission, p, self.speed)
        return parameters.param_message(p.name, v, index, count)

    def _param_list(self, peer: Peer, msg: Any) -> None:
        params = self._params()
        for i, p in enumerate(params):
            self.send(peer, self._param_value(p, i, len(params)))

    def _param_read(self, peer: Peer, msg: Any) -> None:
        params = self._params()
        name = msg.param_id.decode("ascii", "replace") if isinstance(msg.param_id, bytes) else (
            msg.param_id)  # fmt: skip
        for i, p in enumerate(params):
            if (msg.param_index >= 0 and i == msg.param_index) or (
                msg.param_index < 0 and p.name == name
            ):
                self.send(peer, self._param_value(p, i, len(params)))
                return

    def _param_set(self, peer: Peer, msg: Any) -> None:
        name = msg.param_id.decode("ascii", "replace") if isinstance(msg.param_id, bytes) else (
            msg.param_id)  # fmt: skip
        params = self._params()
        p = parameters.BY_NAME.get(name)
        if p is None or p not in params:
            self.text(f"no parameter {name}", m.MAV_SEVERITY_WARNING, peer)
            return
        index, value = params.index(p), float(msg.param_value)

        def answer(_: Any = None) -> None:
            """The value now in force, to every ground station (as ArduPilot does)."""
            self.broadcast(self._param_value(p, index, len(params)))

        def refuse(reason: str) -> None:
            answer()
            self.text(f"{name} not set: {reason}", m.MAV_SEVERITY_WARNING, peer)

        if not math.isfinite(value):
            refuse("not a number")
            return
        if p is parameters.SPEED:
            if value not in parameters.SPEEDS:
                refuse(f"1, 10, 100 or 0 (as fast as possible), got {value:g}")
                return
            self.speed = None if value == 0 else value
            if self.live and self.run_id is not None:
                self.gateway.submit(partial(self.gateway.backend.set_speed, self.run_id,
                                            self.speed), answer)  # fmt: skip
            else:
                answer()
            return
        try:  # the value checked here; applied to the mission as stored when it is written
            parameters.with_value(self.stored.document, p, value)
        except parameters.ParamError as e:
            refuse(str(e))
            return
        control = self.control

        def done(result: Any) -> None:
            if isinstance(result, Exception):
                path, reason = reason_of(result)
                refuse(f"{path + ': ' if path else ''}{reason}")
                return
            self._adopt(result)
            # a setting may add or drop an item, but the items flown stay the same ones
            self.progress = self.progress.carried_to(Progress.of(self.onboard, self.frame))
            if self._start_at is not None:
                self._start_at = self.onboard.jump_target(self.progress.current_seq)
            if control is not None and not control.finished:
                control.edits.put(partial(parameters.apply_live, mission=result.mission))
            answer()

        change = partial(parameters.with_value, p=p, v=value)
        self.gateway.submit(partial(self.gateway.backend.revise, self.mission_id, change), done)

    # the mission protocol ----------------------------------------------------------------
    def _mission_ack(self, peer: Peer, result: int, mission_type: int = MISSION) -> None:
        self.send(peer, m.MAVLink_mission_ack_message(peer.system, peer.component, result,
                                                      mission_type))  # fmt: skip

    def _request_item(self, upload: Upload) -> None:
        upload.asked = time.monotonic()
        peer = upload.peer
        self.send(peer, m.MAVLink_mission_request_int_message(
            peer.system, peer.component, upload.expected, MISSION))  # fmt: skip

    def _mission_count(self, peer: Peer, msg: Any) -> None:
        if msg.mission_type != MISSION:
            self._mission_ack(peer, m.MAV_MISSION_UNSUPPORTED, msg.mission_type)
            return
        busy = self.upload
        if busy is not None and busy.peer is not peer:
            self._mission_ack(peer, m.MAV_MISSION_DENIED)
            return
        if busy is not None and busy.validating:
            return  # the answer to the previous count is on its way
        if msg.count <= self.onboard.offset:
            self.text("a mission needs at least one item", m.MAV_SEVERITY_WARNING, peer)
            self._mission_ack(peer, m.MAV_MISSION_DENIED)
            return
        self.upload = Upload(peer, msg.count)
        peer.state.pop("mission_result", None)
        self._request_item(self.upload)

    def _mission_item(self, peer: Peer, msg: Any) -> None:
        upload = self.upload
        if upload is None or upload.peer is not peer:
            done = peer.state.get("mission_result")
            if done is not None:  # the ground station missed our ACK: say it again
                self._mission_ack(peer, done)
            return
        if upload.validating or msg.mission_type != MISSION:
            return
        if msg.seq >= upload.count:
            self._mission_ack(peer, m.MAV_MISSION_INVALID_SEQUENCE)
            self.upload = None
            return
        if not upload.take(msg.seq, item_from_message(msg), self.onboard.home_first):
            self._request_item(upload)  # a repeat or one out of order: ask for the right one
            return
        if not upload.complete:
            self._request_item(upload)
            return
        upload.validating = True
        self._validate(upload)

    def _validate(self, upload: Upload) -> None:
        offset = self.onboard.offset
        items = [it for it in upload.items[offset:] if it is not None]
        home = upload.home if upload.home is not None else self.home
        stored = self.stored
        backend = self.gateway.backend

        def work() -> StoredMission:
            mission = mission_of(home, items, offset, stored.mission.vehicle,
                                 stored.mission.name)  # fmt: skip
            return backend.revise(stored.id, keep_not_carried(mission))

        def done(result: Any) -> None:
            self.upload = None
            peer = upload.peer
            if isinstance(result, Exception):
                path, reason = reason_of(result)
                code = result_for(path)
                peer.state["mission_result"] = code
                self._mission_ack(peer, code)
                self.text(f"{path}: {reason}" if path else reason, m.MAV_SEVERITY_ERROR, peer)
                return
            if self.live:
                self._fly_now(result)
            else:
                self._replace_list(result)
            peer.state["mission_result"] = m.MAV_MISSION_ACCEPTED
            self._mission_ack(peer, m.MAV_MISSION_ACCEPTED)
            self.text(f"mission revision {result.revision} stored", peer=peer)

        self.gateway.submit(work, done)

    def _fly_now(self, stored: StoredMission) -> None:
        """An upload during a run: the run flies the new revision from the item with the
        current item's number (a setting moved on to the navigation item after it; the first
        item when the new list has none there), as ArduPilot keeps its current index across
        an upload. The onboard list becomes the new one when the run has switched (its
        ``mission_replaced`` event); if the run cannot switch, when it ends."""
        self._after_run = stored
        new = onboard(stored.mission, self.identity)
        target = new.jump_target(self.progress.current_seq) or new.jump_target(0)
        if target is None or self.run_id is None:
            return
        item, place = target

        def done(result: Any) -> None:
            if isinstance(result, Exception):
                self.text(f"the run flies on with its mission: {reason_of(result)[1]}",
                          m.MAV_SEVERITY_WARNING)  # fmt: skip

        replace = self.gateway.backend.replace_mission
        self.gateway.submit(partial(replace, self.run_id, stored, place, item), done)

    def _upload_timeouts(self, now: float) -> None:
        upload = self.upload
        if upload is None or upload.validating or not upload.timed_out(now):
            return
        upload.tries += 1
        if upload.tries > RETRIES:
            self.upload = None
            self._mission_ack(upload.peer, m.MAV_MISSION_OPERATION_CANCELLED)
            return
        self._request_item(upload)

    def _mission_request_list(self, peer: Peer, msg: Any) -> None:
        """A download starts from the mission as stored now (the API may have changed it)."""
        if msg.mission_type != MISSION:
            self._mission_ack(peer, m.MAV_MISSION_UNSUPPORTED, msg.mission_type)
            return

        def done(result: Any) -> None:
            if isinstance(result, Exception):
                self._mission_ack(peer, m.MAV_MISSION_ERROR)
                self.text(f"mission {self.mission_id}: {reason_of(result)[1]}",
                          m.MAV_SEVERITY_ERROR, peer)  # fmt: skip
                return
            if result.revision != self.stored.revision and not self.live:
                self._replace_list(result)
            self.send(peer, m.MAVLink_mission_count_message(
                peer.system, peer.component, self.onboard.count, MISSION))  # fmt: skip

        self.gateway.submit(partial(self.gateway.backend.load, self.mission_id), done)

    def _mission_request(self, peer: Peer, msg: Any) -> None:
        if msg.mission_type != MISSION:
            self._mission_ack(peer, m.MAV_MISSION_UNSUPPORTED, msg.mission_type)
            return
        if not 0 <= msg.seq < self.onboard.count:
            self._mission_ack(peer, m.MAV_MISSION_INVALID_SEQUENCE)
            return
        as_int = msg.get_type() == "MISSION_REQUEST_INT"
        self.send(peer, item_message(self.onboard.wire(msg.seq), msg.seq,
                                     (peer.system, peer.component), as_int))  # fmt: skip

    def _mission_clear(self, peer: Peer, msg: Any) -> None:
        if msg.mission_type != MISSION:
            self._mission_ack(peer, m.MAV_MISSION_UNSUPPORTED, msg.mission_type)
            return
        self.text("a stored mission cannot be empty: upload one to replace it",
                  m.MAV_SEVERITY_WARNING, peer)  # fmt: skip
        self._mission_ack(peer, m.MAV_MISSION_DENIED)

    def _mission_set_current(self, peer: Peer, msg: Any) -> None:
        """The legacy message: no ACK; MISSION_CURRENT says what is current."""
        self.set_current(int(msg.seq), lambda result: None)


_HANDLERS = {
    "COMMAND_LONG": Vehicle._command,
    "COMMAND_INT": Vehicle._command,
    "SET_MODE": Vehicle._set_mode_message,
    "REQUEST_DATA_STREAM": Vehicle._data_stream,
    "FILE_TRANSFER_PROTOCOL": Vehicle._ftp,
    "PARAM_REQUEST_LIST": Vehicle._param_list,
    "PARAM_REQUEST_READ": Vehicle._param_read,
    "PARAM_SET": Vehicle._param_set,
    "MISSION_COUNT": Vehicle._mission_count,
    "MISSION_ITEM_INT": Vehicle._mission_item,
    "MISSION_ITEM": Vehicle._mission_item,
    "MISSION_REQUEST_LIST": Vehicle._mission_request_list,
    "MISSION_REQUEST_INT": Vehicle._mission_request,
    "MISSION_REQUEST": Vehicle._mission_request,
    "MISSION_CLEAR_ALL": Vehicle._mission_clear,
    "MISSION_SET_CURRENT": Vehicle._mission_set_current,
}

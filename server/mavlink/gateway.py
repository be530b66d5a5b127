"""The gateway: every vehicle endpoint, one loop thread for all their sockets, workers.

The loop thread receives, handles and sends every packet of every vehicle (so sequence
numbers and per-peer state need no locks) and paces the telemetry. Work that may block —
database writes, validation, starting or pausing runs — goes to a small thread pool; its
result comes back to the loop through ``submit``'s callback.
"""

from __future__ import annotations

import contextlib
import logging
import queue
import selectors
import socket
import threading
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any, TypeVar

from missions.validation import ResolvedMission

from ..db.models import MissionRecord
from ..problems import CONFLICT, ApiProblem
from ..run_manager import RunControl, Speed
from .backend import Backend, StoredMission
from .endpoint import Endpoint
from .identity import IDENTITIES
from .signing import key_from_passphrase
from .vehicle import Vehicle

log = logging.getLogger("glidestation.mavlink")

T = TypeVar("T")
TICK_S = 0.01  # the loop wakes at least this often to send what is due
IDLE_S = 1.0  # ... or this often with no vehicle open
# a vehicle opened for an API run closes once that run has ended and no ground station has
# talked to it for this long
AUTO_CLOSE_S = 120.0
PORT_SEARCH = 200  # how many ports past the base an automatic port may be
FLUSH_S = 1.0


class Gateway:
    def __init__(
        self, backend: Backend, host: str, base_port: int, first_system_id: int,
        autopilot: str, signing: dict[int, str], speed: Speed, data_dir: Path | None,
    ) -> None:  # fmt: skip
        self.backend = backend
        self.host = host
        self.base_port = base_port
        self.first_system_id = first_system_id
        self.autopilot = autopilot
        self.keys = {sid: key_from_passphrase(p) for sid, p in signing.items()}
        self.speed = speed
        self.data_dir = data_dir
        self.vehicles: dict[int, Vehicle] = {}  # by system id
        self._lock = threading.Lock()  # guards ``vehicles`` for the API threads
        self._calls: queue.SimpleQueue[Callable[[], None]] = queue.SimpleQueue()
        # the loop's selector and its wake-up pair exist while it runs (from ``start``)
        self._selector: selectors.BaseSelector | None = None
        self._wake_r: socket.socket | None = None
        self._wake_w: socket.socket | None = None
        self._workers = ThreadPoolExecutor(max_workers=2, thread_name_prefix="mavlink-work")
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self.cpu_s = 0.0  # CPU time of the loop thread
        self.started = time.monotonic()

    # life ----------------------------------------------------------------------------------
    def start(self) -> None:
        self._selector = selectors.DefaultSelector()
        self._wake_r, self._wake_w = socket.socketpair()
        self._wake_r.setblocking(False)
        self._wake_w.setblocking(False)  # a full pipe already means "wake up"
        self._selector.register(self._wake_r, selectors.EVENT_READ, None)
        for v in list(self.vehicles.values()):  # opened before the loop started
            self._watch(v.endpoint)
        self._thread = threading.Thread(target=self._loop, name="mavlink", daemon=True)
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        self._wake()
        if self._thread is not None:
            self._thread.join(5.0)
        self._workers.shutdown(wait=False, cancel_futures=True)
        for v in list(self.vehicles.values()):
            if v.tlog is not None:
                v.tlog.close()
            if v.endpoint is not None:
                v.endpoint.close()
        for closable in (self._selector, self._wake_r, self._wake_w):
            if closable is not None:
                closable.close()

    def _wake(self) -> None:
        if self._wake_w is not None:
            with contextlib.suppress(OSError):
                self._wake_w.send(b"\0")

    def _watch(self, endpoint: Endpoint | None) -> None:
        """Have the loop read an endpoint's socket (on the loop thread, or before it runs)."""
        if self._selector is not None and endpoint is not None:
            with contextlib.suppress(KeyError):  # already watched
                self._selector.register(endpoint.sock, selectors.EVENT_READ, endpoint)

    # calls between threads -----------------------------------------------------------------
    def call_soon(self, fn: Callable[[], None]) -> None:
        """Run ``fn`` on the loop thread."""
        self._calls.put(fn)
        if threading.current_thread() is not self._thread:
            self._wake()

    after_ack = call_soon

    def submit(self, work: Callable[[], T], done: Callable[[T | Exception], None]) -> None:
        """Run ``work`` on a worker; then ``done`` with its result (or error) on the loop."""

        def run() -> None:
            try:
                result: Any = work()
            except Exception as e:  # the error goes back to the vehicle to answer with
                if not isinstance(e, ApiProblem):
                    log.warning("MAVLink work failed: %s: %s", type(e).__name__, e)
                result = e
            self.call_soon(lambda: done(result))

        self._workers.submit(run)

    def call(self, fn: Callable[[], T], timeout: float = 10.0) -> T:
        """Run ``fn`` on the loop thread and wait for its result (for the API threads)."""
        if self._thread is None or not self._thread.is_alive():
            return fn()
        box: queue.SimpleQueue[tuple[bool, Any]] = queue.SimpleQueue()

        def run() -> None:
            try:
                box.put((True, fn()))
            except Exception as e:
                box.put((False, e))

        self.call_soon(run)
        ok, value = box.get(timeout=timeout)
        if not ok:
            raise value
        return value

    # vehicles ------------------------------------------------------------------------------
    def open(
        self, mission_id: int, port: int | None = None, system_id: int | None = None,
        autopilot: str | None = None, stored: StoredMission | None = None,
    ) -> dict[str, Any]:  # fmt: skip
        """Open a vehicle for a stored mission (on an API thread); its description."""
        stored = stored or self.backend.load(mission_id)
        identity = IDENTITIES[autopilot or self.autopilot]
        with self._lock:
            if system_id is None:
                system_id = next(
                    (s for s in range(self.first_system_id, 255) if s not in self.vehicles), None
                )
                if system_id is None:
                    raise ApiProblem(
                        409, f"every MAVLink system id from {self.first_system_id} to 254 is "
                        "in use", type_=CONFLICT,
                    )  # fmt: skip
            elif system_id in self.vehicles:
                raise ApiProblem(
                    409, f"system id {system_id} is taken by the vehicle of mission "
                    f"{self.vehicles[system_id].mission_id}", type_=CONFLICT,
                )  # fmt: skip
            vehicle = Vehicle(self, stored, system_id, identity, self.speed)
            vehicle.endpoint = self._bind(vehicle, port)
            self.vehicles[system_id] = vehicle
        self.call_soon(lambda: self._watch(vehicle.endpoint))
        log.info("MAVLink vehicle %d (mission %d, %s) on udp %s:%d", system_id, mission_id,
                 identity.name, self.host, vehicle.endpoint.port)  # fmt: skip
        return vehicle.describe()

    def _bind(self, vehicle: Vehicle, port: int | None) -> Endpoint:
        key = self.keys.get(vehicle.system_id)
        candidates = [port] if port is not None else [
            p for p in range(self.base_port, self.base_port + PORT_SEARCH)
            if p not in {v.endpoint.port for v in self.vehicles.values() if v.endpoint}
        ]  # fmt: skip
        for p in candidates:
            try:
                return Endpoint(self.host, p, vehicle.system_id, key, vehicle.handle,
                                vehicle.on_new_peer)  # fmt: skip
            except OSError as e:
                if port is not None:
                    raise ApiProblem(409, f"udp port {port} is not free: {e.strerror}",
                                     type_=CONFLICT) from None  # fmt: skip
        raise ApiProblem(409, f"no free udp port from {self.base_port}", type_=CONFLICT)

    def close(self, system_id: int) -> bool:
        """Close a vehicle (from an API thread); False if there is none."""
        return self.call(lambda: self.close_now(system_id))

    def close_now(self, system_id: int) -> bool:
        with self._lock:
            vehicle = self.vehicles.pop(system_id, None)
        if vehicle is None:
            return False
        if vehicle.endpoint is not None:
            if self._selector is not None:
                with contextlib.suppress(KeyError, ValueError):
                    self._selector.unregister(vehicle.endpoint.sock)
            vehicle.endpoint.close()
        if vehicle.tlog is not None:
            vehicle.tlog.close()
        log.info("MAVLink vehicle %d closed", system_id)
        return True

    def list(self) -> list[dict[str, Any]]:
        with self._lock:
            vehicles = list(self.vehicles.values())
        return [v.describe() for v in vehicles]

    def stats(self) -> dict[str, float | int]:
        """The loop thread's CPU time and the packets of every open vehicle."""
        vehicles = list(self.vehicles.values())
        return {
            "uptime_s": time.monotonic() - self.started,
            "cpu_s": self.cpu_s,
            "vehicles": len(vehicles),
            "sent": sum(v.endpoint.sent for v in vehicles if v.endpoint),
            "received": sum(v.endpoint.received for v in vehicles if v.endpoint),
        }

    def _close_idle(self, now: float) -> None:
        for v in list(self.vehicles.values()):
            quiet = v.endpoint is not None and not v.endpoint.peers
            if v.auto_close and not v.live and quiet and now - v.ended > AUTO_CLOSE_S:
                self.close_now(v.system_id)

    def run_started(
        self, mission: MissionRecord, resolved: ResolvedMission, run_id: int, control: RunControl
    ) -> None:
        """A run started through the API: an idle vehicle of its mission follows it, or a new
        vehicle opens for it."""
        stored = StoredMission.of(mission, resolved)
        with self._lock:
            idle = next((v for v in self.vehicles.values()
                         if v.mission_id == mission.id and not v.live), None)  # fmt: skip
        if idle is None:
            system_id = self.open(mission.id, stored=stored)["system_id"]
            idle = self.vehicles[system_id]
            idle.auto_close = True
        vehicle = idle
        self.call_soon(lambda: vehicle.attach(run_id, control, stored))

    # the loop ------------------------------------------------------------------------------
    def _loop(self) -> None:
        assert self._selector is not None and self._wake_r is not None
        flushed = time.monotonic()
        cpu0 = time.thread_time()
        while not self._stop.is_set():
            self.cpu_s = time.thread_time() - cpu0
            try:
                for key, _ in self._selector.select(TICK_S if self.vehicles else IDLE_S):
                    if key.data is None:
                        try:
                            while self._wake_r.recv(4096):
                                pass
                        except BlockingIOError:
                            pass
                    else:
                        key.data.receive()
                while True:
                    try:
                        fn = self._calls.get_nowait()
                    except queue.Empty:
                        break
                    fn()
                now = time.monotonic()
                for v in list(self.vehicles.values()):
                    v.tick(now)
                if now - flushed > FLUSH_S:
                    flushed = now
                    for v in list(self.vehicles.values()):
                        if v.tlog is not None:
                            v.tlog.flush()
                        if v.endpoint is not None:
                            v.endpoint.expire(now)
                    self._close_idle(now)
            except Exception:  # the loop carries on whatever one vehicle did
                log.exception("MAVLink gateway loop")
                time.sleep(TICK_S)

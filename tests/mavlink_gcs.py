"""A ground station for the MAVLink tests: stock pymavlink over real UDP, nothing of ours."""

from __future__ import annotations

import os

os.environ["MAVLINK20"] = "1"  # before pymavlink loads its dialect

import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import httpx
from pymavlink import mavutil
from server_harness import auth

mavlink = mavutil.mavlink

SHORT_ROUTE = {
    "schema": "glidestation.mission/1",
    "name": "short propelled route",
    "vehicle": "efolaga",
    "origin": {"lat_deg": 43.7, "lon_deg": 10.3},
    "environment": {"density": {"model": "constant", "density_kgm3": 1025}},
    "behaviours": [
        {
            "type": "goto", "leg_mode": "propelled", "speed_mps": 1.0, "depth_m": 3,
            "capture_radius_m": 5,
            "waypoints": [{"north_m": 25, "east_m": 0}, {"north_m": 25, "east_m": 25},
                          {"north_m": 0, "east_m": 25}],
        },
        {"type": "surface", "gps_fix_s": 5, "comms_s": 5},
    ],
}  # fmt: skip


class Gcs:
    """One ground station talking to one vehicle port."""

    def __init__(self, port: int, system: int = 255, target: int = 1) -> None:
        self.conn = mavutil.mavlink_connection(
            f"udpout:127.0.0.1:{port}", source_system=system, source_component=190
        )
        self.target = target
        self.mav = self.conn.mav

    def close(self) -> None:
        self.conn.close()

    def hello(self) -> Any:
        """Announce ourselves and wait for the vehicle's heartbeat."""
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline:
            self.mav.heartbeat_send(mavlink.MAV_TYPE_GCS, mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0)
            hb = self.conn.recv_match(type="HEARTBEAT", blocking=True, timeout=1)
            if hb is not None:
                return hb
        raise AssertionError("no HEARTBEAT from the vehicle")

    def wait(self, kind: str | list[str], timeout: float = 5.0, **fields: Any) -> Any:
        deadline = time.monotonic() + timeout
        while (left := deadline - time.monotonic()) > 0:
            msg = self.conn.recv_match(type=kind, blocking=True, timeout=left)
            if msg is None:
                break
            if all(getattr(msg, k) == v for k, v in fields.items()):
                return msg
        raise AssertionError(f"no {kind} {fields or ''} within {timeout} s")

    def drain(self) -> None:
        while self.conn.recv_match(blocking=False) is not None:
            pass

    def command(self, command: int, *params: float, timeout: float = 10.0) -> int:
        p = [*params, *[0.0] * (7 - len(params))]
        self.mav.command_long_send(self.target, 1, command, 0, *p)
        return self.wait("COMMAND_ACK", timeout, command=command).result

    def upload(self, items: list[Any]) -> int:
        """Upload as a ground station does: count, then each requested item; the ACK type."""
        self.mav.mission_count_send(self.target, 1, len(items), 0)
        while True:
            msg = self.wait(["MISSION_REQUEST_INT", "MISSION_REQUEST", "MISSION_ACK"], 10)
            if msg.get_type() == "MISSION_ACK":
                return msg.type
            it = items[msg.seq]
            it.target_system, it.seq = self.target, msg.seq
            self.mav.send(it)

    def download(self) -> list[Any]:
        self.mav.mission_request_list_send(self.target, 1, 0)
        count = self.wait("MISSION_COUNT").count
        out = []
        for seq in range(count):
            self.mav.mission_request_int_send(self.target, 1, seq, 0)
            out.append(self.wait("MISSION_ITEM_INT", seq=seq))
        self.mav.mission_ack_send(self.target, 1, 0, 0)
        return out


@contextmanager
def gcs(port: int, **kw: Any) -> Iterator[Gcs]:
    g = Gcs(port, **kw)
    try:
        g.hello()
        yield g
    finally:
        g.close()


def open_vehicle(http: httpx.Client, mission: dict, **body: Any) -> dict:
    mission_id = http.post("/missions", json=mission, headers=auth()).json()["id"]
    r = http.post("/mavlink/vehicles", json={"mission_id": mission_id, **body}, headers=auth())
    assert r.status_code == 201, r.text
    return r.json()


def follow_items(g: Gcs, until: int, timeout: float = 60.0) -> tuple[list[int], list[str]]:
    """MISSION_ITEM_REACHED seqs and STATUSTEXT texts until item ``until`` is reached."""
    reached: list[int] = []
    texts: list[str] = []
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and until not in reached:
        msg = g.conn.recv_match(type=["MISSION_ITEM_REACHED", "STATUSTEXT"], blocking=True,
                                timeout=1)  # fmt: skip
        if msg is None:
            continue
        if msg.get_type() == "MISSION_ITEM_REACHED":
            reached.append(msg.seq)
        else:
            texts.append(msg.text)
    assert until in reached, (reached, texts)
    return reached, texts


def last_run(http: httpx.Client, system_id: int) -> dict[str, Any]:
    """The vehicle's last run, once it is no longer running."""
    vehicle = next(x for x in http.get("/mavlink/vehicles").json()["items"]
                   if x["system_id"] == system_id)  # fmt: skip
    deadline = time.monotonic() + 20
    while (run := http.get(f"/runs/{vehicle['last_run_id']}").json())["status"] == "running":
        assert time.monotonic() < deadline, run
        time.sleep(0.2)
    return run

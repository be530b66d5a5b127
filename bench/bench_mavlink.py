"""Benchmark of the MAVLink gateway against a real ``glidestation serve``.

Twenty vehicles, each with a pymavlink ground station, stream their default telemetry while
their runs fly at 10x: packets/s sent by the gateway and the CPU of its loop thread (read from
``GET /mavlink/vehicles``), and the CPU of the whole server process for scale. Then the time
of a 500-item mission upload (count to ACK, validation and the new revision included) on
loopback. Targets (issue 6): under 0.5 core for the gateway; upload under 2 s.

    python bench/bench_mavlink.py [--vehicles N] [--seconds S] [--items N]
"""

from __future__ import annotations

import argparse
import os
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ["MAVLINK20"] = "1"

import httpx
from pymavlink import mavutil

ROOT = Path(__file__).resolve().parent.parent
TOKEN = "bench-token-0123456789abcdef"
AUTH = {"Authorization": f"Bearer {TOKEN}"}
CORE_TARGET = 0.5
UPLOAD_TARGET_S = 2.0
mavlink = mavutil.mavlink


def route(n_waypoints: int, name: str) -> dict:
    """A propelled zig-zag of 30 m legs at 3 m depth (long enough to outlast the benchmark)."""
    waypoints = [{"north_m": 30.0 * (k + 1), "east_m": 30.0 * (k % 2)} for k in range(n_waypoints)]
    return {
        "name": name, "vehicle": "efolaga", "origin": {"lat_deg": 43.7, "lon_deg": 10.3},
        "environment": {"density": {"model": "constant", "density_kgm3": 1025}},
        "behaviours": [{"type": "goto", "leg_mode": "propelled", "speed_mps": 1.0,
                        "depth_m": 3, "capture_radius_m": 5, "waypoints": waypoints}],
    }  # fmt: skip


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def process_cpu_s(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def connect(port: int, target: int, system: int) -> mavutil.mavfile:
    conn = mavutil.mavlink_connection(f"udpout:127.0.0.1:{port}", source_system=system)
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        conn.mav.heartbeat_send(mavlink.MAV_TYPE_GCS, mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0)
        if conn.recv_match(type="HEARTBEAT", blocking=True, timeout=1) is not None:
            return conn
    raise RuntimeError(f"no heartbeat from system {target}")


def wait(conn: mavutil.mavfile, kind: str | list[str], timeout: float = 10.0) -> object:
    msg = conn.recv_match(type=kind, blocking=True, timeout=timeout)
    if msg is None:
        raise RuntimeError(f"no {kind}")
    return msg


def command(conn: mavutil.mavfile, target: int, cmd: int, *p: float) -> int:
    conn.mav.command_long_send(target, 1, cmd, 0, *[*p, *[0.0] * (7 - len(p))])
    while True:
        ack = wait(conn, "COMMAND_ACK")
        if ack.command == cmd:
            return ack.result


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--vehicles", type=int, default=20)
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--items", type=int, default=500)
    args = ap.parse_args()
    data = Path(tempfile.mkdtemp(prefix="bench-mavlink-")) / "data"
    port = free_port()
    env = {k: v for k, v in os.environ.items() if not k.startswith("GLIDESTATION_")}
    env.update(GLIDESTATION_DATA_DIR=str(data), GLIDESTATION_TOKEN=TOKEN,
               GLIDESTATION_MAX_CONCURRENT_RUNS=str(args.vehicles + 1),
               GLIDESTATION_MAVLINK_BASE_PORT=str(free_port()), GLIDESTATION_VIEWER="false",
               GLIDESTATION_MAVLINK_SPEED="10")  # fmt: skip
    log = data.parent / "server.log"
    with log.open("w") as out:
        serve = [sys.executable, "-m", "server.cli", "serve", "--port", str(port)]
        proc = subprocess.Popen(serve, cwd=ROOT, env=env, stdout=out, stderr=subprocess.STDOUT)
    try:
        run(proc, f"http://127.0.0.1:{port}/api/v1", args)
    finally:
        proc.terminate()
        proc.wait(10)


def run(proc: subprocess.Popen, api: str, args: argparse.Namespace) -> None:
    http = httpx.Client(base_url=api, timeout=60)
    deadline = time.monotonic() + 60
    while True:
        try:
            if http.get("/health").status_code == 200:
                break
        except httpx.TransportError:
            pass
        if time.monotonic() > deadline:
            raise RuntimeError("the server did not start")
        time.sleep(0.2)
    vehicles, links = [], []
    for i in range(args.vehicles):
        mission_id = http.post("/missions", json=route(40, f"bench {i}"), headers=AUTH).json()["id"]
        v = http.post("/mavlink/vehicles", json={"mission_id": mission_id}, headers=AUTH).json()
        vehicles.append(v)
        links.append(connect(v["port"], v["system_id"], 255))
    for v, conn in zip(vehicles, links, strict=True):
        assert command(conn, v["system_id"], mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1) == 0
        assert command(conn, v["system_id"], mavlink.MAV_CMD_MISSION_START) == 0
    time.sleep(2.0)  # runs under way
    for conn in links:  # what came before the window is not counted
        while conn.recv_match(blocking=False) is not None:
            pass
    stats0 = http.get("/mavlink/vehicles").json()["gateway"]
    cpu0, wall0 = process_cpu_s(proc.pid), time.monotonic()
    received = 0
    end = wall0 + args.seconds
    while time.monotonic() < end:  # keep every ground station's socket drained
        for conn in links:
            while conn.recv_match(blocking=False) is not None:
                received += 1
        time.sleep(0.01)
    stats1 = http.get("/mavlink/vehicles").json()["gateway"]
    wall = time.monotonic() - wall0
    cpu_process = (process_cpu_s(proc.pid) - cpu0) / wall
    sent = (stats1["sent"] - stats0["sent"]) / wall
    gateway_cores = (stats1["cpu_s"] - stats0["cpu_s"]) / wall
    live = sum(1 for v in http.get("/mavlink/vehicles").json()["items"] if v["run_id"])

    busy = upload(http, args.items)  # while the runs fly
    for v, conn in zip(vehicles, links, strict=True):  # disarming stops each run
        assert command(conn, v["system_id"], mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0) == 0
        conn.close()
    idle = upload(http, args.items)

    print(f"{args.vehicles} vehicles, default telemetry, runs at 10x ({live} live), "
          f"{args.seconds:.0f} s on {os.cpu_count()} cores")  # fmt: skip
    print(f"{'':42}{'measured':>12}{'target':>10}{'ratio':>8}")
    print(f"{'gateway packets sent / s':42}{sent:12.0f}")
    print(f"{'ground stations received / s':42}{received / wall:12.0f}")
    print(f"{'gateway loop thread, cores':42}{gateway_cores:12.3f}{CORE_TARGET:10.2f}"
          f"{gateway_cores / CORE_TARGET:8.2f}")  # fmt: skip
    print(f"{'server process (runs too), cores':42}{cpu_process:12.3f}")
    for label, (total, transfer) in (("while the runs fly", busy), ("runs stopped", idle)):
        print(f"{f'{args.items}-item upload, {label}, s':42}{total:12.3f}{UPLOAD_TARGET_S:10.2f}"
              f"{total / UPLOAD_TARGET_S:8.2f}")  # fmt: skip
        print(f"{'  item transfer / validate+store, s':42}{transfer:12.3f}{total - transfer:10.3f}")


def upload(http: httpx.Client, n_items: int) -> tuple[float, float]:
    """A mission of ``n_items`` (home, leg mode, speed, waypoints) uploaded to a new vehicle:
    (count to ACK, count to the last item sent) in seconds."""
    mission_id = http.post("/missions", json=route(3, "upload"), headers=AUTH).json()["id"]
    v = http.post("/mavlink/vehicles", json={"mission_id": mission_id}, headers=AUTH).json()
    conn = connect(v["port"], v["system_id"], 254)
    conn.mav.mission_request_list_send(v["system_id"], 1, 0)
    items = []
    for seq in range(3):  # home, leg mode, speed as the vehicle has them
        conn.mav.mission_request_int_send(v["system_id"], 1, seq, 0)
        items.append(wait(conn, "MISSION_ITEM_INT"))
    for k in range(n_items - len(items)):
        lat, lon = 43.7 + 30.0 * (k + 1) / 111_100, 10.3 + 30.0 * (k % 2) / 80_400
        items.append(mavlink.MAVLink_mission_item_int_message(
            v["system_id"], 1, 0, 3, 16, 0, 1, 0, 5, 0, float("nan"), int(lat * 1e7),
            int(lon * 1e7), -3.0, 0))  # fmt: skip
    t0 = last = time.monotonic()
    conn.mav.mission_count_send(v["system_id"], 1, len(items), 0)
    while True:
        msg = wait(conn, ["MISSION_REQUEST_INT", "MISSION_ACK"], 60)
        if msg.get_type() == "MISSION_ACK":
            break
        it = items[msg.seq]
        it.target_system, it.seq = v["system_id"], msg.seq
        conn.mav.send(it)
        last = time.monotonic()
    total = time.monotonic() - t0
    assert msg.type == mavlink.MAV_MISSION_ACCEPTED, msg
    assert http.get(f"/missions/{mission_id}").json()["revision"] == 2
    conn.close()
    return total, last - t0


if __name__ == "__main__":
    main()

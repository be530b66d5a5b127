"""MAVProxy, a ground station in daily use with ArduPilot vehicles, as a real subprocess driven
through its command line over real UDP against ``glidestation serve``: it detects the vehicle
and names its mode, fetches and sets parameters, downloads the mission, makes an item current,
arms, changes mode, follows the run to its end and loads a waypoint file. What is asserted is
what MAVProxy prints and what the API then holds."""

from __future__ import annotations

import copy
import os
import queue
import re
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
from mavlink_gcs import SHORT_ROUTE, open_vehicle
from server_harness import Server, auth

pytest.importorskip("MAVProxy", reason="MAVProxy (the mavproxy package) is not installed")

MAVPROXY = Path(sys.executable).with_name("mavproxy.py")
# the modules a session here needs; the default list also loads terrain, adsb, rally...
MODULES = "param,wp,mode,arm,cmdlong,misc,fence"


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    s = Server(tmp_path_factory.mktemp("gs") / "data")
    s.extra_env = {"GLIDESTATION_MAVLINK_BASE_PORT": "16200"}
    s.start()
    yield s
    s.kill()


class MavProxy:
    """``mavproxy.py`` on a vehicle port: commands on its standard input, its output read
    line by line."""

    def __init__(self, port: int, cwd: Path) -> None:
        self.proc = subprocess.Popen(
            [sys.executable, str(MAVPROXY), f"--master=udpout:127.0.0.1:{port}", "--no-state",
             f"--default-modules={MODULES}"],
            cwd=cwd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
            text=True, bufsize=1, env={**os.environ, "PYTHONUNBUFFERED": "1"},
        )  # fmt: skip
        self.lines: queue.SimpleQueue[str] = queue.SimpleQueue()
        self.seen: list[str] = []
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self) -> None:
        assert self.proc.stdout is not None
        for line in self.proc.stdout:
            self.lines.put(line.rstrip("\n"))

    def send(self, command: str) -> None:
        assert self.proc.stdin is not None
        self.proc.stdin.write(command + "\n")
        self.proc.stdin.flush()

    def expect(self, pattern: str, timeout: float = 10.0) -> re.Match[str]:
        """The first line from here on that matches (MAVProxy prefixes its prompt)."""
        regex = re.compile(pattern)
        deadline = time.monotonic() + timeout
        while (left := deadline - time.monotonic()) > 0:
            try:
                line = self.lines.get(timeout=left)
            except queue.Empty:
                break
            self.seen.append(line)
            found = regex.search(line)
            if found:
                return found
        raise AssertionError(f"MAVProxy printed no {pattern!r} within {timeout} s:\n"
                             + "\n".join(self.seen[-40:]))  # fmt: skip

    def expect_all(self, patterns: list[str], timeout: float) -> list[int]:
        """Each pattern on some line from here on, in any order (a mode change comes with a
        heartbeat, a run's events as they happen); the index in ``seen`` of each."""
        at: dict[str, int] = {}
        deadline = time.monotonic() + timeout
        while len(at) < len(patterns):
            left = [p for p in patterns if p not in at]
            self.expect("|".join(f"(?:{p})" for p in left), deadline - time.monotonic())
            line = self.seen[-1]
            at.update({p: len(self.seen) - 1 for p in left if re.search(p, line)})
        return [at[p] for p in patterns]

    def show(self, name: str, value: str, timeout: float = 10.0) -> None:
        """``param show`` until it prints ``value`` (it shows what it last received)."""
        deadline = time.monotonic() + timeout
        while True:
            self.send(f"param show {name}")
            try:
                self.expect(rf"{name}\s+{re.escape(value)}$", 1.0)
                return
            except AssertionError:
                if time.monotonic() > deadline:
                    raise

    def close(self) -> None:
        self.proc.terminate()
        try:
            self.proc.wait(10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait(10)


@pytest.fixture()
def mission_vehicle(http: httpx.Client) -> dict:
    return open_vehicle(http, SHORT_ROUTE)


def test_mavproxy_flies_a_simulated_glider(
    http: httpx.Client, mission_vehicle: dict, tmp_path: Path
) -> None:
    v = mission_vehicle
    mp = MavProxy(v["port"], tmp_path)
    try:
        assert int(mp.expect(r"Detected vehicle (\d+):1").group(1)) == v["system_id"]
        mp.expect(r"Mode MANUAL")  # ArduSub's mode names from the heartbeat
        # parameters: the whole list, one read, one set that changes the stored mission
        mp.send("param fetch")
        assert int(mp.expect(r"Received (\d+) parameters").group(1)) == 10
        mp.show("GS_SPEED", "1.0")
        mp.send("param set SURF_GPS_S 7")
        mp.show("SURF_GPS_S", "7.0")
        stored = http.get(f"/missions/{v['mission_id']}").json()
        assert stored["mission"]["surfacing"]["gps_fix_s"] == 7 and stored["revision"] == 2
        mp.send("param set GS_SPEED 100")
        mp.show("GS_SPEED", "100.0")
        # the mission as downloaded: home, the surfacing triggers the new SURF_GPS_S made
        # an item of, and the route's seven
        mp.send("wp list")
        mp.expect(r"Requesting 9 waypoints")
        rows = [mp.expect(r"^(\d+) (\d+) (\S+) (\S+) (\S+) p1=") for _ in range(9)]
        assert [int(r.group(1)) for r in rows] == [16, 31005, 31001, 178, 16, 16, 16, 31009, 21]
        assert [float(r.group(3)) for r in rows[4:7]] == [43.700225, 43.700225, 43.7]
        assert [float(r.group(5)) for r in rows[4:7]] == [-3.0, -3.0, -3.0]  # 3 m deep
        # the second waypoint made current before the run: the run starts there
        mp.send("wp set 5")
        mp.expect(r"^(\S+> )*waypoint 5$")  # MISSION_CURRENT, then the ACK
        mp.expect(r"DO_SET_MISSION_CURRENT: ACCEPTED")
        mp.send("arm throttle")
        mp.expect(r"^(\S+> )*ARMED$")
        mp.send("mode AUTO")
        events = [r"AP: run \d+ started", r"AP: jumped to item 5 \(behaviours\[0\] waypoint 1\)",
                  r"AP: waypoint 1 reached", r"AP: waypoint 2 reached",
                  r"AP: run \d+ completed"]  # fmt: skip
        at = mp.expect_all([r"Mode AUTO", *events], 40)
        assert at[1:] == sorted(at[1:])  # the run's events in the order they happened
        run_id = int(re.findall(r"run (\d+) started", mp.seen[at[1]])[0])
        mp.send("disarm")
        mp.expect(r"^(\S+> )*DISARMED$")
        mp.send("mode POSHOLD")
        mp.expect(r"Mode POSHOLD")
        # a WPL file of another route, exported by the API, loaded by MAVProxy: an upload
        other = copy.deepcopy(SHORT_ROUTE)
        other["behaviours"][0]["waypoints"] = [{"north_m": -30, "east_m": 0}]
        other_id = http.post("/missions", json=other, headers=auth()).json()["id"]
        wpl = http.get(f"/missions/{other_id}/export", params={"format": "wpl"}).text
        (tmp_path / "route.waypoints").write_text(wpl)
        # MAVProxy turns file items into MISSION_ITEM_INT and cannot turn a glider item's "not
        # set" (NaN) x/y into an integer: the float MISSION_ITEM carries them
        mp.send("set wp_use_mission_int 0")
        mp.send("wp load route.waypoints")
        mp.expect(r"Loaded 6 waypoints")
        mp.expect(r"AP: mission revision 3 stored")
        assert not [line for line in mp.seen if "fence breach" in line]
    finally:
        mp.close()
    stored = http.get(f"/missions/{v['mission_id']}").json()
    assert stored["revision"] == 3
    (waypoint,) = stored["mission"]["behaviours"][0]["waypoints"]  # float32 on the wire: ~1 m
    assert (waypoint["lat_deg"], waypoint["lon_deg"]) == pytest.approx((43.69973, 10.3), abs=1e-5)
    run = http.get(f"/runs/{run_id}").json()
    assert run["status"] == "completed"
    assert [e["data"]["index"] for e in run["events"] if e["kind"] == "waypoint"] == [1, 2]
    gps = next(e for e in run["events"] if e["kind"] == "surfaced")
    assert gps["t_s"] > 0

"""The MAVLink gateway against a stock pymavlink ground station over real UDP, with a real
``glidestation serve`` subprocess: identity, telemetry and intervals, commands, the mission
protocol (round trip, validation into revisions), parameters, and runs flown to the end."""

from __future__ import annotations

import copy
import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
from mavlink_gcs import SHORT_ROUTE, Gcs, gcs, mavlink, open_vehicle
from pymavlink import mavutil
from server_harness import Server, assert_problem, auth, example

from server.client import GlideStation

BASE_PORT = 15700


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    s = Server(tmp_path_factory.mktemp("gs") / "data")
    s.extra_env = {"GLIDESTATION_MAVLINK_BASE_PORT": str(BASE_PORT)}
    s.start()
    yield s
    s.kill()


def _set_param(g: Gcs, name: str, value: float) -> float:
    g.mav.param_set_send(g.target, 1, name.encode(), value, mavlink.MAV_PARAM_TYPE_REAL32)
    return g.wait("PARAM_VALUE", 10, param_id=name).param_value


def _run(http: httpx.Client, run_id: int) -> dict:
    return http.get(f"/runs/{run_id}").json()


def test_identity_heartbeat_and_autopilot_version(http: httpx.Client) -> None:
    v = open_vehicle(http, SHORT_ROUTE)
    assert v["autopilot"] == "ardupilot" and 1 <= v["system_id"] <= 254
    with gcs(v["port"], target=v["system_id"]) as g:
        hb = g.wait("HEARTBEAT")
        assert hb.get_srcSystem() == v["system_id"] and hb.get_srcComponent() == 1
        assert hb.type == mavlink.MAV_TYPE_SUBMARINE
        assert hb.autopilot == mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA
        assert hb.custom_mode == 19  # ArduSub MANUAL
        assert hb.system_status == mavlink.MAV_STATE_STANDBY
        assert not hb.base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED
        assert hb.base_mode & mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
        # heartbeats at 1 Hz
        g.drain()
        t0 = time.monotonic()
        beats = [g.wait("HEARTBEAT", 3) for _ in range(3)]
        assert 1.5 < time.monotonic() - t0 < 3.6 and len(beats) == 3
        for command, param in ((mavlink.MAV_CMD_REQUEST_MESSAGE, 148),
                               (mavlink.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES, 1)):  # fmt: skip
            assert g.command(command, param) == mavlink.MAV_RESULT_ACCEPTED
            caps = g.wait("AUTOPILOT_VERSION").capabilities
            for bit in ("MISSION_INT", "COMMAND_INT", "MAVLINK2", "PARAM_ENCODE_C_CAST"):
                assert caps & getattr(mavlink, f"MAV_PROTOCOL_CAPABILITY_{bit}"), bit
            assert not caps & mavlink.MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE
        # disarmed at the start, on the surface: a 3-D fix, depth 0
        gps = g.wait("GPS_RAW_INT")
        assert gps.fix_type == mavlink.GPS_FIX_TYPE_3D_FIX
        assert abs(gps.lat - 437000000) < 10 and abs(gps.lon - 103000000) < 10
        pos = g.wait("GLOBAL_POSITION_INT")
        assert pos.relative_alt == 0
        assert g.wait("SCALED_PRESSURE2").press_abs == pytest.approx(1013.25, abs=0.01)
        assert g.wait("HOME_POSITION", 8).latitude == 437000000
        assert g.wait("MISSION_CURRENT").total == 8  # home + 7 items
        battery = g.wait("BATTERY_STATUS")
        assert battery.battery_remaining == 100
        assert g.wait("EXTENDED_SYS_STATE").landed_state == mavlink.MAV_LANDED_STATE_ON_GROUND
        for kind in ("ATTITUDE", "LOCAL_POSITION_NED", "VFR_HUD", "SYS_STATUS", "SYSTEM_TIME",
                     "NAV_CONTROLLER_OUTPUT", "NAMED_VALUE_FLOAT"):  # fmt: skip
            g.wait(kind, 3)
        assert g.command(42424) == mavlink.MAV_RESULT_UNSUPPORTED
    listed = http.get("/mavlink/vehicles").json()["items"]
    assert any(x["system_id"] == v["system_id"] and x["received"] > 0 for x in listed)


def _rate(g: Gcs, kind: str, seconds: float) -> float:
    g.drain()
    n, t0 = 0, time.monotonic()
    while time.monotonic() - t0 < seconds:
        if g.conn.recv_match(type=kind, blocking=True, timeout=0.2) is not None:
            n += 1
    return n / seconds


def test_message_intervals_and_requests(http: httpx.Client) -> None:
    v = open_vehicle(http, SHORT_ROUTE)
    with gcs(v["port"], target=v["system_id"]) as g:
        assert 7 <= _rate(g, "ATTITUDE", 2.0) <= 13  # the 10 Hz default
        interval = mavlink.MAV_CMD_SET_MESSAGE_INTERVAL
        assert g.command(interval, 30, 40_000) == mavlink.MAV_RESULT_ACCEPTED  # 25 Hz
        assert 20 <= _rate(g, "ATTITUDE", 2.0) <= 30
        assert g.command(interval, 24, -1) == mavlink.MAV_RESULT_ACCEPTED  # GPS_RAW_INT off
        assert _rate(g, "GPS_RAW_INT", 1.5) == 0
        assert g.command(interval, 24, 0) == mavlink.MAV_RESULT_ACCEPTED  # back to default
        assert 1 <= _rate(g, "GPS_RAW_INT", 2.0) <= 3
        assert g.command(interval, 9999, 100_000) == mavlink.MAV_RESULT_UNSUPPORTED
        assert g.command(interval, 30, float("nan")) == mavlink.MAV_RESULT_DENIED
        arm = mavlink.MAV_CMD_COMPONENT_ARM_DISARM
        assert g.command(arm, float("nan")) == mavlink.MAV_RESULT_UNSUPPORTED
        # the legacy stream request: position at 1 Hz
        g.mav.request_data_stream_send(g.target, 1, mavlink.MAV_DATA_STREAM_POSITION, 1, 1)
        time.sleep(0.3)
        assert 0.5 <= _rate(g, "GLOBAL_POSITION_INT", 3.0) <= 1.5
        # a second ground station keeps its own rates
        with gcs(v["port"], target=v["system_id"], system=254) as other:
            assert 1.5 <= _rate(other, "GLOBAL_POSITION_INT", 2.0) <= 4.5
        assert g.command(mavlink.MAV_CMD_GET_HOME_POSITION) == mavlink.MAV_RESULT_ACCEPTED
        g.wait("HOME_POSITION", 2)


def _items_with(items: list, **changes: dict) -> list:
    out = []
    for it in items:
        it = copy.copy(it)
        for k, v in changes.get(str(it.seq), {}).items():
            setattr(it, k, v)
        out.append(it)
    return out


def _wire(it: object) -> tuple:
    fields = ("command", "frame", "param1", "param2", "param3", "param4", "x", "y", "z")
    return tuple(None if v != v else v for v in (getattr(it, f) for f in fields))


def test_mission_round_trip_becomes_a_revision(http: httpx.Client) -> None:
    v = open_vehicle(http, SHORT_ROUTE)
    with gcs(v["port"], target=v["system_id"]) as g:
        items = g.download()
        assert items[0].command == 16 and items[0].x == 437000000  # ArduPilot: home first
        waypoints = [it for it in items if it.command == 16][1:]
        assert len(waypoints) == 3 and all(it.z == -3 for it in waypoints)
        # move the last waypoint and the surfacing there 10 m east (about 1.24e-4 degrees)
        last = waypoints[-1]
        land = next(it for it in items if it.command == 21)
        moved = _items_with(
            items, **{str(last.seq): {"y": last.y + 1240}, str(land.seq): {"y": land.y + 1240}}
        )
        assert g.upload(moved) == mavlink.MAV_MISSION_ACCEPTED
        g.wait("STATUSTEXT", 3)
        mission = http.get(f"/missions/{v['mission_id']}").json()
        assert mission["revision"] == 2
        route = mission["mission"]["behaviours"][0]
        assert route["waypoints"][-1]["lon_deg"] == pytest.approx((last.y + 1240) / 1e7, abs=1e-7)
        assert mission["mission"]["environment"] == SHORT_ROUTE["environment"]  # kept
        again = g.download()
        assert [_wire(i) for i in again] == [_wire(i) for i in moved]
        # a bad item: the error result, the reason as STATUSTEXT, the mission unchanged
        bad = _items_with(items, **{str(waypoints[0].seq): {"command": 22}})
        g.drain()
        assert g.upload(bad) == mavlink.MAV_MISSION_UNSUPPORTED
        text = g.wait("STATUSTEXT", 3, severity=mavlink.MAV_SEVERITY_ERROR).text
        assert f"item {waypoints[0].seq}.command" in text
        deep = _items_with(items, **{str(waypoints[0].seq): {"z": 5.0}})  # above the surface
        assert g.upload(deep) == mavlink.MAV_MISSION_INVALID_PARAM7
        assert http.get(f"/missions/{v['mission_id']}").json()["revision"] == 2
        # fence and rally are not kept
        g.mav.mission_count_send(g.target, 1, 3, mavlink.MAV_MISSION_TYPE_FENCE)
        ack = g.wait("MISSION_ACK")
        assert ack.type == mavlink.MAV_MISSION_UNSUPPORTED
        g.mav.mission_request_list_send(g.target, 1, mavlink.MAV_MISSION_TYPE_RALLY)
        assert g.wait("MISSION_ACK").type == mavlink.MAV_MISSION_UNSUPPORTED
        g.mav.mission_clear_all_send(g.target, 1, 0)
        assert g.wait("MISSION_ACK").type == mavlink.MAV_MISSION_DENIED
        # an edit through the API is what the next download shows
        edited = copy.deepcopy(SHORT_ROUTE)
        edited["behaviours"][0]["depth_m"] = 4
        r = http.put(f"/missions/{v['mission_id']}", json={"revision": 2, "mission": edited},
                     headers=auth())  # fmt: skip
        assert r.status_code == 200, r.text
        assert {it.z for it in g.download() if it.command == 16 and it.seq > 0} == {-4.0}


def test_upload_retries_out_of_order_and_second_upload_denied(http: httpx.Client) -> None:
    v = open_vehicle(http, SHORT_ROUTE)
    with (
        gcs(v["port"], target=v["system_id"]) as a,
        gcs(v["port"], target=v["system_id"], system=250) as b,
    ):
        items = a.download()
        a.mav.mission_count_send(a.target, 1, len(items), 0)
        assert a.wait("MISSION_REQUEST_INT").seq == 0
        b.mav.mission_count_send(b.target, 1, len(items), 0)
        assert b.wait("MISSION_ACK").type == mavlink.MAV_MISSION_DENIED
        # silence: the vehicle asks again after its timeout
        t0 = time.monotonic()
        assert a.wait("MISSION_REQUEST_INT", 4).seq == 0
        assert time.monotonic() - t0 > 1.0
        # an item out of order is not taken: the expected one is asked for again
        items[2].target_system, items[2].seq = a.target, 2
        a.mav.send(items[2])
        assert a.wait("MISSION_REQUEST_INT").seq == 0
        for seq, it in enumerate(items):
            it.target_system, it.seq = a.target, seq
            a.mav.send(it)
            if seq < len(items) - 1:
                assert a.wait("MISSION_REQUEST_INT").seq == seq + 1
        assert a.wait("MISSION_ACK", 10).type == mavlink.MAV_MISSION_ACCEPTED


def test_arm_start_fly_to_the_end(http: httpx.Client, gs: GlideStation, tmp_path: Path) -> None:
    v = open_vehicle(http, SHORT_ROUTE)
    with gcs(v["port"], target=v["system_id"]) as g:
        items = g.download()
        nav = [it.seq for it in items[1:] if it.command in (16, 21)]
        assert _set_param(g, "GS_SPEED", 100) == 100
        assert _set_param(g, "GS_SPEED", 60) == 100  # not a run speed
        assert g.command(mavlink.MAV_CMD_MISSION_START) == mavlink.MAV_RESULT_DENIED  # disarmed
        assert g.command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1) == mavlink.MAV_RESULT_ACCEPTED
        hb = g.wait("HEARTBEAT")
        assert hb.base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED
        assert hb.system_status == mavlink.MAV_STATE_ACTIVE
        g.mav.command_long_send(g.target, 1, mavlink.MAV_CMD_MISSION_START, 0, 0, 0, 0, 0, 0, 0, 0)
        g.mav.command_long_send(g.target, 1, mavlink.MAV_CMD_MISSION_START, 0, 0, 0, 0, 0, 0, 0, 0)
        assert g.wait("COMMAND_ACK", 10, command=300).result == mavlink.MAV_RESULT_ACCEPTED
        g.mav.heartbeat_send(mavlink.MAV_TYPE_GCS, mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0)
        reached, texts, depths = [], [], []
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and (not reached or reached[-1] != nav[-1]):
            kinds = ["MISSION_ITEM_REACHED", "STATUSTEXT", "GLOBAL_POSITION_INT"]
            msg = g.conn.recv_match(type=kinds, blocking=True, timeout=1)
            if msg is None:
                continue
            if msg.get_type() == "MISSION_ITEM_REACHED":
                reached.append(msg.seq)
            elif msg.get_type() == "STATUSTEXT":
                texts.append(msg.text)
            else:
                depths.append(-msg.relative_alt / 1000)
        assert reached == nav, (reached, texts)
        assert "waypoint 0 reached" in texts and "surfaced (scheduled)" in texts
        assert max(depths) > 2.0  # flew at the 3 m leg depth
        assert g.wait("HEARTBEAT").custom_mode == 3  # AUTO
        run_id = next(x["last_run_id"] for x in http.get("/mavlink/vehicles").json()["items"]
                      if x["system_id"] == v["system_id"])  # fmt: skip
        deadline = time.monotonic() + 20
        while (run := _run(http, run_id))["status"] != "completed":
            assert time.monotonic() < deadline, run
            time.sleep(0.2)
        g.wait("MISSION_CURRENT", 3, mission_state=mavlink.MISSION_STATE_COMPLETE)
        runs = http.get("/runs", params={"mission_id": v["mission_id"]}).json()
        assert runs["total"] == 1  # the repeated MISSION_START started one run
    time.sleep(1.5)  # the log is flushed every second
    path = tmp_path / f"run-{run_id}.tlog"
    path.write_bytes(gs.download_tlog(run_id))
    log = mavutil.mavlink_connection(str(path))
    kinds, beating = set(), set()
    while (msg := log.recv_match()) is not None:
        kinds.add(msg.get_type())
        if msg.get_type() == "HEARTBEAT":
            beating.add(msg.get_srcSystem())
    assert {"HEARTBEAT", "MISSION_ITEM_REACHED", "GLOBAL_POSITION_INT", "STATUSTEXT"} <= kinds
    assert beating == {v["system_id"], 255}  # what it sent and what it received


def test_modes_pause_and_resume_a_run_started_through_the_api(http: httpx.Client) -> None:
    route = copy.deepcopy(SHORT_ROUTE)
    mission_id = http.post("/missions", json=route, headers=auth()).json()["id"]
    run = http.post(f"/missions/{mission_id}/runs", json={"speed": 1}, headers=auth()).json()
    time.sleep(0.3)
    vehicle = next(x for x in http.get("/mavlink/vehicles").json()["items"]
                   if x["mission_id"] == mission_id)  # fmt: skip
    assert vehicle["run_id"] == run["id"] and vehicle["armed"]
    with gcs(vehicle["port"], target=vehicle["system_id"]) as g:
        assert g.wait("HEARTBEAT").custom_mode == 3
        set_mode = mavlink.MAV_CMD_DO_SET_MODE
        custom = mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
        assert g.command(set_mode, custom, 16) == mavlink.MAV_RESULT_ACCEPTED  # POSHOLD
        assert _run(http, run["id"])["status"] == "paused"
        assert g.wait("HEARTBEAT").custom_mode == 16
        # AUTO again, as COMMAND_INT this time
        g.mav.command_int_send(g.target, 1, 0, set_mode, 0, 0, custom, 3, 0, 0, 0, 0, 0)
        assert g.wait("COMMAND_ACK", command=set_mode).result == mavlink.MAV_RESULT_ACCEPTED
        assert _run(http, run["id"])["status"] == "running"
        assert g.command(set_mode, custom, 77) == mavlink.MAV_RESULT_DENIED  # no such mode
        assert _set_param(g, "GS_SPEED", 10) == 10
        assert _run(http, run["id"])["speed"] == 10  # live
        assert g.command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0) == mavlink.MAV_RESULT_ACCEPTED
        assert _run(http, run["id"])["status"] == "stopped"


def test_parameters_change_the_mission(http: httpx.Client) -> None:
    v = open_vehicle(http, example("hsug_pool"))
    with gcs(v["port"], target=v["system_id"]) as g:
        g.mav.param_request_list_send(g.target, 1)
        params = {}
        while len(params) < 14:
            p = g.wait("PARAM_VALUE")
            params[p.param_id] = p.param_value
            assert p.param_count == 14
        assert params["YO_BOTTOM_M"] == 1.5 and params["YO_DIVE_PITCH"] == 20
        assert params["SURF_EVERY_YOS"] == 0 and params["GS_SPEED"] == 1
        g.mav.param_request_read_send(g.target, 1, b"YO_TOP_M", -1)
        assert g.wait("PARAM_VALUE", param_id="YO_TOP_M").param_value == 0.5
        # a bad value is refused with the reason and the old value
        assert _set_param(g, "YO_BOTTOM_M", 0.2) == 1.5
        assert "bottom" in g.wait("STATUSTEXT", 3).text.lower()
        assert _set_param(g, "SURF_EVERY_YOS", 1.5) == 0
        assert _set_param(g, "YO_BOTTOM_M", 1.0) == 1.0
        mission = http.get(f"/missions/{v['mission_id']}").json()
        assert mission["revision"] == 2
        assert mission["mission"]["behaviours"][0]["profile"]["bottom_depth_m"] == 1.0
        # fly it: the dives now turn at the new bottom
        assert _set_param(g, "GS_SPEED", 0) == 0
        assert g.command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1) == mavlink.MAV_RESULT_ACCEPTED
        assert g.command(mavlink.MAV_CMD_MISSION_START) == mavlink.MAV_RESULT_ACCEPTED
        climbs = []
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            msg = g.conn.recv_match(type="STATUSTEXT", blocking=True, timeout=1)
            if msg is not None and msg.text.startswith("climb"):
                climbs.append(float(msg.text.split(" at ")[1].rstrip(" m")))
            if msg is not None and msg.text.startswith("run ") and "started" not in msg.text:
                break
        assert len(climbs) == 3 and all(0.6 < d < 1.1 for d in climbs), climbs


def test_surfacing_trigger_set_during_a_run_takes_effect(http: httpx.Client) -> None:
    v = open_vehicle(http, example("hsug_pool"))  # no surfacing triggers: it never surfaces
    with gcs(v["port"], target=v["system_id"]) as g:
        assert _set_param(g, "GS_SPEED", 10) == 10
        assert _set_param(g, "SURF_GPS_S", 5) == 5  # short holds at the surface
        assert _set_param(g, "SURF_COMMS_S", 5) == 5
        assert g.command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1) == mavlink.MAV_RESULT_ACCEPTED
        assert g.command(mavlink.MAV_CMD_MISSION_START) == mavlink.MAV_RESULT_ACCEPTED
        assert _set_param(g, "SURF_EVERY_YOS", 1) == 1  # while the first dive flies
        texts, modes = [], set()
        deadline = time.monotonic() + 40
        while time.monotonic() < deadline:
            msg = g.conn.recv_match(type=["STATUSTEXT", "NAMED_VALUE_FLOAT"], blocking=True,
                                    timeout=1)  # fmt: skip
            if msg is None:
                continue
            if msg.get_type() == "NAMED_VALUE_FLOAT":
                if msg.name == "GS_MODE":
                    modes.add(msg.value)
                continue
            texts.append(msg.text)
            if msg.text.startswith("run ") and "started" not in msg.text:
                break
        assert texts.count("surfaced (scheduled)") >= 2, texts
        assert texts[-1].endswith("completed"), " | ".join(texts)
        assert 1.0 in modes  # glide, as NAMED_VALUE_FLOAT GS_MODE
    mission = http.get(f"/missions/{v['mission_id']}").json()
    assert mission["mission"]["surfacing"]["every_yos"] == 1


def test_yo_profile_set_during_a_run_retunes_the_yo_flying(http: httpx.Client) -> None:
    v = open_vehicle(http, example("hsug_pool"))  # one yo behaviour, three yos to 1.5 m
    with gcs(v["port"], target=v["system_id"]) as g:
        assert _set_param(g, "GS_SPEED", 10) == 10
        assert g.command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1) == mavlink.MAV_RESULT_ACCEPTED
        assert g.command(mavlink.MAV_CMD_MISSION_START) == mavlink.MAV_RESULT_ACCEPTED
        climbs: list[float] = []
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            msg = g.conn.recv_match(type="STATUSTEXT", blocking=True, timeout=1)
            if msg is None:
                continue
            if msg.text.startswith("climb"):
                climbs.append(float(msg.text.split(" at ")[1].rstrip(" m")))
                if len(climbs) == 1:  # the first yo turned at the old bottom: shallower now
                    assert _set_param(g, "YO_BOTTOM_M", 1.0) == 1.0
            if msg.text.startswith("run ") and "started" not in msg.text:
                break
        assert len(climbs) == 3, climbs
        # the turns come early by the depth the engine's swing takes (about 0.4 m here): the
        # first at the 1.5 m bottom, the two after it at the 1.0 m one
        assert climbs[0] > 1.05 and all(0.6 < d < climbs[0] - 0.15 for d in climbs[1:]), climbs


def test_vehicle_endpoints_refuse_bad_requests_and_close(
    http: httpx.Client, gs: GlideStation
) -> None:
    mission_id = gs.create_mission(SHORT_ROUTE)["id"]
    v = gs.open_mavlink_vehicle(mission_id, autopilot="px4")
    assert v["autopilot"] == "px4" and v["mission_id"] == mission_id
    r = http.post("/mavlink/vehicles", json={"mission_id": 999}, headers=auth())
    assert_problem(r, 404)
    r = http.post("/mavlink/vehicles", json={"mission_id": v["mission_id"], "port": v["port"]},
                  headers=auth())  # fmt: skip
    assert "port" in assert_problem(r, 409)["detail"]
    body = {"mission_id": v["mission_id"], "system_id": v["system_id"]}
    assert_problem(http.post("/mavlink/vehicles", json=body, headers=auth()), 409)
    body = {"mission_id": v["mission_id"], "system_id": 255}
    assert_problem(http.post("/mavlink/vehicles", json=body, headers=auth()), 422)
    body = {"mission_id": v["mission_id"], "autopilot": "inav"}
    assert_problem(http.post("/mavlink/vehicles", json=body, headers=auth()), 422)
    assert_problem(http.post("/mavlink/vehicles", json={"mission_id": v["mission_id"]}), 401)
    assert_problem(http.get("/runs/99999/tlog"), 404)
    with gcs(v["port"], target=v["system_id"]) as g:
        gs.close_mavlink_vehicle(v["system_id"])
        time.sleep(0.3)
        g.drain()
        assert g.conn.recv_match(type="HEARTBEAT", blocking=True, timeout=2.0) is None
    assert_problem(http.delete(f"/mavlink/vehicles/{v['system_id']}", headers=auth()), 404)
    listed = gs.mavlink_vehicles()["items"]
    assert all(x["system_id"] != v["system_id"] for x in listed)

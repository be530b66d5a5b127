"""Missions to and from QGroundControl ``.plan`` JSON and ``QGC WPL 110`` text."""

import copy
import json
import math
import random
import re
from pathlib import Path

import pytest

from missions.formats import items as fm
from missions.formats import (
    mission_from_qgc_plan,
    mission_from_wpl,
    mission_to_qgc_plan,
    mission_to_wpl,
)
from missions.geodesy import LocalFrame
from missions.schema import (
    Dock,
    DockGates,
    Goto,
    Hover,
    Mission,
    Safety,
    Spiral,
    Start,
    Station,
    Surface,
    SurfacingTriggers,
    Usbl,
    Yo,
    YoProfile,
)
from missions.validation import MissionError, load_mission, parse_mission, resolve

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "missions" / "examples" / "slocum_route.yaml"

PROFILE = {
    "top_depth_m": 4,
    "bottom_depth_m": 80,
    "dive_pitch_deg": 22,
    "climb_pitch_deg": 24.5,
    "net_buoyancy_kg": 0.35,
    "min_altitude_m": 6,
    "hold_buoyancy_until_pitch_deg": 5,
    "anticipate_lag": False,
}

EVERY_BEHAVIOUR = {
    "name": "every behaviour",
    "vehicle": "zju-hybrid",
    "origin": {"lat_deg": 30.25, "lon_deg": 122.125},
    "start": {"position": {"north_m": -50, "east_m": 20}, "depth_m": 1.5, "heading_deg": 45},
    "behaviours": [
        {"type": "yo", "count": 3, "heading_deg": -90.5, "profile": PROFILE},
        {"type": "yo", "profile": {"bottom_depth_m": 30}},
        {
            "type": "goto",
            "capture_radius_m": 25,
            "profile": PROFILE,
            "waypoints": [{"north_m": 1000, "east_m": 500}, {"lat_deg": 30.27, "lon_deg": 122.14}],
        },
        {
            "type": "goto",
            "leg_mode": "propelled",
            "speed_mps": 1.2,
            "depth_m": 15,
            "current_correction": False,
            "waypoints": [{"north_m": 2500, "east_m": 1500}, {"north_m": 2500.5, "east_m": 0.25}],
        },
        {
            "type": "goto",
            "leg_mode": "hybrid",
            "speed_mps": 0.8,
            "depth_m": 10,
            "profile": {"bottom_depth_m": 60, "dive_pitch_deg": 30},
            "waypoints": [{"north_m": 3000, "east_m": -200}],
        },
        {
            "type": "spiral",
            "target_depth_m": 60,
            "direction": "port",
            "pitch_deg": 18,
            "roll_mass_deg": 30,
            "net_buoyancy_kg": 0.2,
            "differential_thrust_n": 1.5,
        },
        {"type": "spiral", "target_depth_m": 5},
        {"type": "hover", "depth_m": 12, "duration_s": 600, "depth_tolerance_m": 0.8},
        {"type": "hover", "depth_m": 0, "duration_s": 60},
        {"type": "surface", "gps_fix_s": 90, "comms_s": 300},
        {
            "type": "dock",
            "station": {
                "position": {"north_m": 800, "east_m": -300},
                "depth_m": 40,
                "heading_deg": 135,
            },
            "gates": {"terminal_homing_m": 500, "final_approach_m": 30, "heading_freeze_m": 3},
            "usbl": {
                "range_noise_m": 0.3,
                "bearing_noise_deg": 2,
                "rate_hz": 0.5,
                "median_window": 7,
                "max_range_m": 800,
            },
            "approach_speed_mps": 0.6,
            "final_speed_mps": 0.25,
            "capture_cone_half_angle_deg": 15,
            "cross_track_limit_m": 0.4,
            "retries": 5,
            "backoff_m": 25,
            "recharge_power_w": 150,
            "recharge_s": 1800,
            "upload_s": 300,
        },
        {"type": "surface"},
        {
            "type": "dock",
            "station": {
                "position": {"lat_deg": 30.26, "lon_deg": 122.13},
                "depth_m": 30,
                "heading_deg": -10,
            },
        },
    ],
    "surfacing": {"every_s": 7200, "at_waypoints": True, "gps_fix_s": 45, "comms_s": 200},
    "safety": {
        "max_depth_m": 150,
        "min_altitude_m": 4,
        "timeout_s": 86400,
        "battery_reserve": 0.15,
        "no_progress_s": 1800,
    },
}


def example() -> Mission:
    return load_mission(EXAMPLE)


def every_behaviour() -> Mission:
    return parse_mission(EVERY_BEHAVIOUR)


def via_plan(m: Mission) -> Mission:
    text = json.dumps(mission_to_qgc_plan(m), allow_nan=False)  # strict JSON, as QGC reads it
    return mission_from_qgc_plan(json.loads(text), m.vehicle, m.name)


def via_wpl(m: Mission) -> Mission:
    return mission_from_wpl(mission_to_wpl(m), m.vehicle, m.name)


def carried(m: Mission) -> object:
    """What the formats carry, every point as (lat, lon)."""
    frame = LocalFrame(m.origin.lat_deg, m.origin.lon_deg)

    def walk(v: object) -> object:
        if isinstance(v, dict):
            if set(v) == {"lat_deg", "lon_deg", "north_m", "east_m", "name"}:  # a Point
                if v["lat_deg"] is None:
                    return ("point", *frame.to_geodetic(v["north_m"], v["east_m"]))
                return ("point", v["lat_deg"], v["lon_deg"])
            return {k: walk(x) for k, x in v.items()}
        if isinstance(v, list):
            return [walk(x) for x in v]
        return v

    return walk(m.model_dump(include={"origin", "start", "behaviours", "surfacing", "safety"}))


def assert_same(a: object, b: object, path: str = "") -> None:
    """Positions within 1e-7 degrees, everything else exactly."""
    if isinstance(a, tuple) and a[:1] == ("point",):
        assert isinstance(b, tuple), path
        assert b[0] == "point", path
        assert abs(a[1] - b[1]) < 1e-7, path
        assert abs(a[2] - b[2]) < 1e-7, path
    elif isinstance(a, dict):
        assert isinstance(b, dict), path
        assert a.keys() == b.keys(), path
        for k in a:
            assert_same(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list), path
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            assert_same(x, y, f"{path}[{i}]")
    else:
        assert a == b, f"{path}: {a!r} != {b!r}"


TRIPS = {"plan": via_plan, "wpl": via_wpl}
MISSIONS = {"example": example, "every_behaviour": every_behaviour}


@pytest.mark.parametrize("trip", TRIPS)
@pytest.mark.parametrize("which", MISSIONS)
def test_round_trip_keeps_the_mission(which, trip):
    m = MISSIONS[which]()
    once = TRIPS[trip](m)
    assert_same(carried(m), carried(once))
    assert [type(b) for b in once.behaviours] == [type(b) for b in m.behaviours]
    twice = TRIPS[trip](once)
    assert twice == once  # a second trip changes nothing, bit for bit
    if trip == "plan":
        assert mission_to_qgc_plan(twice) == mission_to_qgc_plan(once)
    else:
        assert mission_to_wpl(twice) == mission_to_wpl(once)


def test_imported_example_still_resolves_for_its_vehicle():
    m = via_plan(example())
    assert m.environment == Mission.model_fields["environment"].default_factory()
    r = resolve(m)
    assert r.max_depth_m == 200
    n, e = r.waypoints[0][1]  # the local waypoint came back as lat/lon at the same place
    assert n == pytest.approx(3000, abs=1e-3)
    assert e == pytest.approx(3000, abs=1e-3)


def test_plan_and_wpl_carry_the_same_items():
    m = every_behaviour()
    plan = mission_to_qgc_plan(m)
    lines = mission_to_wpl(m).splitlines()
    assert lines[0] == "QGC WPL 110"
    rows = [line.split("\t") for line in lines[1:]]
    assert all(len(r) == 12 for r in rows)
    assert rows[0][:4] == ["0", "1", "0", "16"]  # home
    assert [float(rows[0][8]), float(rows[0][9])] == plan["mission"]["plannedHomePosition"][:2]
    items = plan["mission"]["items"]
    assert [int(r[3]) for r in rows[1:]] == [it["command"] for it in items]
    assert [int(r[2]) for r in rows[1:]] == [it["frame"] for it in items]
    for r, it in zip(rows[1:], items, strict=True):
        for x, p in zip(r[4:11], it["params"], strict=True):
            assert float(x) == p or (p is None and math.isnan(float(x)))


def test_plan_document_shape():
    plan = mission_to_qgc_plan(example())
    assert plan["fileType"] == "Plan"
    assert plan["version"] == 1
    assert isinstance(plan["groundStation"], str)
    mission = plan["mission"]
    assert mission["version"] == 2
    assert mission["plannedHomePosition"] == [40.5, -70.0, 0.0]
    assert {"firmwareType", "vehicleType", "cruiseSpeed", "hoverSpeed"} <= mission.keys()
    assert plan["geoFence"]["polygons"] == plan["geoFence"]["circles"] == []
    assert plan["rallyPoints"]["points"] == []
    commands = [it["command"] for it in mission["items"]]
    # safety, surfacing, then the goto: leg mode and profile once, then its three waypoints
    assert commands == [31010, 31005, 31001, 31000, 16, 16, 16]
    wps = mission["items"][4:]
    assert [it["doJumpId"] for it in mission["items"]] == list(range(1, 8))
    assert all(it["frame"] == 3 and it["params"][1] == 50 for it in wps)
    assert all(it["params"][6] == 0 for it in wps)  # glide legs: the band is in the profile
    assert wps[2]["params"][4:6] == [40.5, -70.0]


def test_depth_is_negative_altitude_and_speed_a_do_change_speed():
    plan = mission_to_qgc_plan(every_behaviour())
    items = plan["mission"]["items"]
    speeds = [it for it in items if it["command"] == 178]
    assert [s["params"][1] for s in speeds] == [1.2, 0.8]
    assert plan["mission"]["cruiseSpeed"] == 1.2
    propelled = [it for it in items if it["command"] == 16 and it["params"][6] == -15]
    assert len(propelled) == 2
    assert all(it["params"][1] == 30 for it in propelled)  # the default capture radius
    loiter = next(it for it in items if it["command"] == 19)
    assert loiter["params"][0] == 600
    assert loiter["params"][6] == -12
    # the hover is drawn where the vehicle is: the last waypoint before it
    last_wp = [it for it in items[: items.index(loiter)] if it["command"] == 16][-1]
    assert loiter["params"][4:6] == last_wp["params"][4:6]


# A plan as QGroundControl 4 writes it for a submarine: a speed change, waypoints at depth,
# a loiter at the second waypoint, a throttle-only change (speed -1: no change), one more
# waypoint deeper down, and a landing.
QGC_PLAN = """
{
    "fileType": "Plan",
    "geoFence": {"circles": [], "polygons": [], "version": 2},
    "groundStation": "QGroundControl",
    "mission": {
        "cruiseSpeed": 1,
        "firmwareType": 12,
        "globalPlanAltitudeMode": 1,
        "hoverSpeed": 1,
        "items": [
            {"autoContinue": true, "command": 178, "doJumpId": 1, "frame": 2,
             "params": [1, 1.2, -1, 0, 0, 0, 0], "type": "SimpleItem"},
            {"AMSLAltAboveTerrain": null, "Altitude": -20, "AltitudeMode": 1,
             "autoContinue": true, "command": 16, "doJumpId": 2, "frame": 3,
             "params": [0, 0, 0, null, 30.2610000, 122.1250000, -20], "type": "SimpleItem"},
            {"AMSLAltAboveTerrain": null, "Altitude": -20, "AltitudeMode": 1,
             "autoContinue": true, "command": 16, "doJumpId": 3, "frame": 3,
             "params": [0, 0, 0, null, 30.2610000, 122.1400000, -20], "type": "SimpleItem"},
            {"AMSLAltAboveTerrain": null, "Altitude": -20, "AltitudeMode": 1,
             "autoContinue": true, "command": 19, "doJumpId": 4, "frame": 3,
             "params": [300, 0, 0, 1, 30.2610500, 122.1400000, -20], "type": "SimpleItem"},
            {"autoContinue": true, "command": 178, "doJumpId": 5, "frame": 2,
             "params": [1, -1, 60, 0, 0, 0, 0], "type": "SimpleItem"},
            {"AMSLAltAboveTerrain": null, "Altitude": -35, "AltitudeMode": 1,
             "autoContinue": true, "command": 16, "doJumpId": 6, "frame": 3,
             "params": [0, 15, 0, null, 30.2500000, 122.1400000, -35], "type": "SimpleItem"},
            {"AMSLAltAboveTerrain": null, "Altitude": 0, "AltitudeMode": 1,
             "autoContinue": true, "command": 21, "doJumpId": 7, "frame": 3,
             "params": [0, 0, 0, null, 30.2500000, 122.1400000, 0], "type": "SimpleItem"}
        ],
        "plannedHomePosition": [30.25, 122.125, 0],
        "vehicleType": 12,
        "version": 2
    },
    "rallyPoints": {"points": [], "version": 2},
    "version": 1
}
"""


def test_hand_written_qgc_plan_imports_to_the_expected_behaviours():
    m = mission_from_qgc_plan(json.loads(QGC_PLAN), "zju-hybrid")
    assert m.name == "QGC plan"
    assert m.vehicle == "zju-hybrid"
    assert (m.origin.lat_deg, m.origin.lon_deg) == (30.25, 122.125)
    wp = [{"lat_deg": 30.261, "lon_deg": 122.125}, {"lat_deg": 30.261, "lon_deg": 122.14}]
    assert m.behaviours == [
        Goto(type="goto", leg_mode="propelled", speed_mps=1.2, depth_m=20, waypoints=wp),
        Hover(type="hover", depth_m=20, duration_s=300),
        Goto(
            type="goto",
            leg_mode="propelled",
            speed_mps=1.2,  # MAVLink: a speed holds until it is changed; -1 changes nothing
            depth_m=35,
            capture_radius_m=15,
            waypoints=[{"lat_deg": 30.25, "lon_deg": 122.14}],
        ),
        Surface(type="surface"),
    ]
    assert m.surfacing == SurfacingTriggers()
    assert m.safety == Safety()
    assert m.start == Start()
    assert mission_from_qgc_plan(QGC_PLAN, "zju-hybrid") == m  # the JSON text reads the same


# A WPL file the way Mission Planner writes one (fixed decimals, CRLF), with a comment and a
# space-separated line, using every Glide Station command: it pins the documented slots.
KNOWN_WPL = (
    "QGC WPL 110\r\n"
    "0\t1\t0\t16\t0.000000\t0.000000\t0.000000\t0.000000\t43.000000\t5.500000\t0.000000\t1\r\n"
    "1\t0\t2\t31010\t300\t5\t43200\t0.2\t900\tnan\tnan\t1\r\n"
    "2\t0\t3\t31011\t90\tnan\tnan\tnan\t43.001\t5.5\t-2\t1\r\n"
    "3\t0\t2\t31005\t4\t0\t30\t90\t1\t0\t0\t1\r\n"
    "# glide out on the profile, spiral down, yo, hover, surface, dock\r\n"
    "4\t0\t2\t31001\t0\tnan\t0\t0\t0\t0\t0\t1\r\n"
    "5\t0\t2\t31000\t5\t150\t25\t28\t0.4\t8\t3\t1\r\n"
    "6\t0\t3\t16\t0.000000\t40.000000\t0.000000\t0.000000\t43.010000\t5.500000\t0.000000\t1\r\n"
    "7\t0\t3\t16\t0.000000\t40.000000\t0.000000\t0.000000\t43.010000\t5.520000\t0.000000\t1\r\n"
    "8\t0\t2\t31002\t100\t-1\t20\t35\t0.25\t2\t0\t1\r\n"
    "9\t0\t2\t31006\t2\t180\t0\t0\t0\t0\t0\t1\r\n"
    "10\t0\t2\t31008\t1.5\tnan\tnan\tnan\tnan\tnan\tnan\t1\r\n"
    "11\t0\t3\t19\t120\t0\t0\t0\t0\t0\t-30\t1\r\n"
    "12\t0\t2\t31009\t20\t40\t0\t0\t0\t0\t0\t1\r\n"
    "13 0 3 21 0 0 0 0 43.01 5.52 0 1\r\n"
    "14\t0\t2\t31004\t600\t50\t5\t20\t900\t120\t100\t1\r\n"
    "15\t0\t2\t31007\t25\t0.6\t0.4\t1.5\t2\t3\t900\t1\r\n"
    "16\t0\t3\t31003\t270\t0.7\t0.35\t2\t43.02\t5.53\t-45\t1\r\n"
)


def test_known_wpl_file_parses():
    m = mission_from_wpl(KNOWN_WPL, "zju-hybrid", "Ligurian test")
    assert m.name == "Ligurian test"
    assert (m.origin.lat_deg, m.origin.lon_deg) == (43.0, 5.5)
    assert m.safety == Safety(
        max_depth_m=300, min_altitude_m=5, timeout_s=43200, battery_reserve=0.2, no_progress_s=900
    )
    assert m.start == Start(position={"lat_deg": 43.001, "lon_deg": 5.5}, depth_m=2, heading_deg=90)
    assert m.surfacing == SurfacingTriggers(
        every_yos=4, gps_fix_s=30, comms_s=90, at_waypoints=True
    )
    profile = YoProfile(
        top_depth_m=5,
        bottom_depth_m=150,
        dive_pitch_deg=25,
        climb_pitch_deg=28,
        net_buoyancy_kg=0.4,
        min_altitude_m=8,
        hold_buoyancy_until_pitch_deg=3,
    )
    assert m.behaviours == [
        Goto(
            type="goto",
            capture_radius_m=40,
            profile=profile,
            current_correction=False,
            waypoints=[{"lat_deg": 43.01, "lon_deg": 5.5}, {"lat_deg": 43.01, "lon_deg": 5.52}],
        ),
        Spiral(
            type="spiral",
            target_depth_m=100,
            direction="port",
            pitch_deg=20,
            roll_mass_deg=35,
            net_buoyancy_kg=0.25,
            differential_thrust_n=2,
        ),
        Yo(type="yo", count=2, heading_deg=180, profile=profile),  # the profile in effect
        Hover(type="hover", depth_m=30, duration_s=120, depth_tolerance_m=1.5),  # 0/0: in place
        Surface(type="surface", gps_fix_s=20, comms_s=40),
        Dock(
            type="dock",
            station=Station(
                position={"lat_deg": 43.02, "lon_deg": 5.53}, depth_m=45, heading_deg=270
            ),
            approach_speed_mps=0.7,
            final_speed_mps=0.35,
            retries=2,
            gates=DockGates(terminal_homing_m=600, final_approach_m=50, heading_freeze_m=5),
            backoff_m=20,
            recharge_s=900,
            upload_s=120,
            recharge_power_w=100,
            capture_cone_half_angle_deg=25,
            cross_track_limit_m=0.6,
            usbl=Usbl(
                range_noise_m=0.4,
                bearing_noise_deg=1.5,
                rate_hz=2,
                median_window=3,
                max_range_m=900,
            ),
        ),
    ]


def test_dock_and_options_come_back_whole():
    m = every_behaviour()
    back = via_wpl(m)
    dock = back.behaviours[10]
    assert isinstance(dock, Dock)
    assert dock.gates == DockGates(terminal_homing_m=500, final_approach_m=30, heading_freeze_m=3)
    assert dock.usbl == Usbl(
        range_noise_m=0.3, bearing_noise_deg=2, rate_hz=0.5, median_window=7, max_range_m=800
    )
    assert isinstance(dock.station, Station)
    assert dock.station.depth_m == 40
    # options at their defaults are left out of the file
    commands = [int(line.split()[3]) for line in mission_to_wpl(example()).splitlines()[1:]]
    assert not {31004, 31007, 31008, 31009, 31011} & set(commands)


def test_speed_written_after_the_first_waypoint_sets_its_leg():
    """MAVSDK's Mission plugin writes each leg's DO_CHANGE_SPEED after its waypoint."""

    def wp(lat: float, lon: float) -> dict:
        return {"type": "SimpleItem", "command": 16, "frame": 3, "autoContinue": True,
                "params": [0, 0, 0, None, lat, lon, -5.0]}  # fmt: skip

    def speed(v: float) -> dict:
        return {"type": "SimpleItem", "command": 178, "frame": 2, "autoContinue": True,
                "params": [0, v, -1, 0, 0, 0, 0]}  # fmt: skip

    plan = plan_of(every_behaviour())
    plan["mission"]["items"] = [wp(30.001, 122.0), speed(1.2), wp(30.002, 122.0), speed(0.8),
                                wp(30.002, 122.001)]  # fmt: skip
    m = mission_from_qgc_plan(plan, "zju-hybrid")
    legs = [(b.leg_mode, b.speed_mps, len(b.waypoints)) for b in m.behaviours]
    assert legs == [("propelled", 1.2, 1), ("propelled", 1.2, 1), ("propelled", 0.8, 1)]
    plan["mission"]["items"][1]["params"][1] = -3.0  # a bad speed ahead is reported once
    with pytest.raises(MissionError) as info:
        mission_from_qgc_plan(plan, "zju-hybrid")
    assert [i.path for i in info.value.issues].count("items[1].params[1]") == 1


# ------------------------------------------------------------------ bad input


def plan_of(m: Mission) -> dict:
    return json.loads(json.dumps(mission_to_qgc_plan(m)))


def index_of(plan: dict, command: int, nth: int = 0) -> int:
    found = [i for i, it in enumerate(plan["mission"]["items"]) if it["command"] == command]
    return found[nth]


def edit_item(command: int, k: int, value: object, nth: int = 0):
    def edit(plan: dict) -> str:
        i = index_of(plan, command, nth)
        plan["mission"]["items"][i]["params"][k] = value
        return f"items[{i}].params[{k}]"

    return edit


def set_key(path: tuple, value: object, where: str):
    def edit(plan: dict) -> str:
        d = plan
        for key in path[:-1]:
            d = d[key]
        d[path[-1]] = value
        return where

    return edit


def set_command(command: int, new: object):
    def edit(plan: dict) -> str:
        i = index_of(plan, command)
        plan["mission"]["items"][i]["command"] = new
        return f"items[{i}].command"

    return edit


def truncate_params(plan: dict) -> str:
    plan["mission"]["items"][2]["params"] = [0, 0, 0, 0, 0, 0]
    return "items[2].params"


def complex_item(plan: dict) -> str:
    plan["mission"]["items"][0] = {"type": "ComplexItem", "complexItemType": "survey"}
    return "items[0].type"


def fence(plan: dict) -> str:
    plan["geoFence"]["polygons"] = [{"inclusion": True, "polygon": [[30, 122]], "version": 1}]
    return "geoFence"


def waypoints_only(plan: dict) -> str:
    items = plan["mission"]["items"]
    plan["mission"]["items"] = [it for it in items if it["command"] == 16]
    return "items[0].command"


def shrink_gates_wrongly(plan: dict) -> str:
    i = index_of(plan, 31004)
    plan["mission"]["items"][i]["params"][1] = 900.0  # final approach beyond terminal homing
    return f"items[{i}].params[0]"  # a check across the gates: on the first of them


PLAN_CASES = [
    ("wrong fileType", set_key(("fileType",), "Mission", "fileType"), "Mission", "Plan"),
    ("wrong file version", set_key(("version",), 2, "version"), 2, "version 1"),
    (
        "wrong mission version",
        set_key(("mission", "version"), 1, "mission.version"),
        1,
        "version 2",
    ),
    (
        "home not a position",
        set_key(("mission", "plannedHomePosition"), [30.2], "mission.plannedHomePosition"),
        [30.2],
        "latitude",
    ),
    ("unknown command", set_command(31002, 22), 22, "NAV_TAKEOFF"),
    ("command not a number", set_command(31002, "spiral"), "spiral", "whole number"),
    ("param not a number", edit_item(178, 1, "fast"), "fast", "not a number"),
    ("param infinite", edit_item(16, 4, math.inf), math.inf, "not finite"),
    ("six params", truncate_params, [0, 0, 0, 0, 0, 0], "7 numbers"),
    ("complex item", complex_item, "ComplexItem", "SimpleItem"),
    ("latitude out of range", edit_item(16, 4, 95.0, nth=1), 95.0, "waypoints[1].lat_deg"),
    ("waypoint above the surface", edit_item(16, 6, 10.0, nth=2), 10.0, "above the surface"),
    ("inverted yo band", edit_item(31000, 1, 2.0), 2.0, "inverted depth band"),
    ("spiral direction", edit_item(31002, 1, 0.0), 0.0, "starboard"),
    ("fractional yo count", edit_item(31006, 0, 2.5), 2.5, "whole number"),
    ("negative hover time", edit_item(19, 0, -5.0), -5.0, "behaviours[7].duration_s"),
    ("hover far away", edit_item(19, 4, 31.0), [31.0], "NAV_WAYPOINT there first"),
    ("negative speed", edit_item(178, 1, -3.0), -3.0, "positive"),
    ("bad leg mode", edit_item(31001, 0, 7.0), 7.0, "hybrid"),
    ("fence", fence, "not empty", "fences"),
    ("waypoints without leg settings", waypoints_only, 16, "DO_CHANGE_SPEED"),
    ("dock gates not shrinking", shrink_gates_wrongly, None, "gates must shrink"),
]


@pytest.mark.parametrize("label,edit,value,words", PLAN_CASES, ids=[c[0] for c in PLAN_CASES])
def test_bad_plan_names_item_and_value(label, edit, value, words):
    plan = plan_of(every_behaviour())
    path = edit(plan)
    with pytest.raises(MissionError) as info:
        mission_from_qgc_plan(plan, "zju-hybrid")
    first = info.value.issues[0]
    assert first.path == path, info.value.issues
    if isinstance(value, list):  # a position: check the latitude given
        assert first.value[0] == value[0]
    elif value is not None:
        assert first.value == value
    assert words in first.reason
    assert path in str(info.value)


def test_plan_text_that_is_not_json():
    with pytest.raises(MissionError) as info:
        mission_from_qgc_plan('{"fileType": "Plan",', "slocum")
    assert info.value.issues[0].path == "(plan)"
    assert "not JSON" in info.value.issues[0].reason


def wpl_lines() -> list[str]:
    return mission_to_wpl(every_behaviour()).splitlines()


def wpl_with(n: int, col: int, text: str) -> str:
    lines = wpl_lines()
    fields = lines[n - 1].split("\t")
    fields[col] = text
    lines[n - 1] = "\t".join(fields)
    return "\n".join(lines)


def first_line_of(command: int) -> int:
    lines = wpl_lines()
    return next(n for n, line in enumerate(lines[2:], 3) if line.split("\t")[3] == str(command))


WPL_CASES = [
    ("wrong header", lambda: "QGC WPL 120\n" + "\n".join(wpl_lines()[1:]), "line 1", "110"),
    ("five fields", lambda: "\n".join([*wpl_lines()[:3], "3\t0\t3\t16\t0"]), "line 4", "12"),
    ("bad number", lambda: wpl_with(5, 5, "abc"), "line 5.p2", "not a number"),
    ("infinite", lambda: wpl_with(5, 8, "inf"), "line 5.x", "not finite"),
    ("seq out of order", lambda: wpl_with(6, 0, "9"), "line 6.seq", "expected 4"),
    ("unknown command", lambda: wpl_with(3, 3, "22"), "line 3.command", "NAV_TAKEOFF"),
    ("frame not a number", lambda: wpl_with(3, 2, "x"), "line 3.frame", "whole number"),
    (
        "waypoint in a local frame",
        lambda: wpl_with(first_line_of(16), 2, "1"),
        f"line {first_line_of(16)}.frame",
        "global",
    ),
    ("home is not a waypoint", lambda: wpl_with(2, 3, "21"), "line 2.command", "home"),
    ("empty", lambda: "", "line 1", "QGC WPL 110"),
    ("only home", lambda: "\n".join(wpl_lines()[:2]), "line 2", "no behaviour"),
]


@pytest.mark.parametrize("label,text,path,words", WPL_CASES, ids=[c[0] for c in WPL_CASES])
def test_bad_wpl_names_line_and_value(label, text, path, words):
    with pytest.raises(MissionError) as info:
        mission_from_wpl(text(), "zju-hybrid")
    first = info.value.issues[0]
    assert first.path == path, info.value.issues
    assert words in first.reason


def test_every_problem_is_reported_not_just_the_first():
    text = wpl_with(5, 5, "abc")
    bad_seq = "\t".join(["9", "0", "2", "16", *(["0"] * 7), "1"])
    text = "\n".join([*text.splitlines()[:6], bad_seq])
    with pytest.raises(MissionError) as info:
        mission_from_wpl(text, "slocum")
    assert [i.path for i in info.value.issues] == ["line 5.p2", "line 7.seq"]


def test_random_damage_gives_mission_errors_only():
    """Whatever a file holds, the importer answers with a mission or a MissionError."""
    rng = random.Random(7)
    base = plan_of(every_behaviour())
    junk = [None, "x", True, -1.0, 0.0, 1e9, -1e9, 2.5, 360.0, math.nan, [], {}]
    for _ in range(150):
        plan = copy.deepcopy(base)
        it = rng.choice(plan["mission"]["items"])
        where = rng.choice(["params", "command", "frame", "type", "autoContinue"])
        if where == "params":
            it["params"][rng.randrange(7)] = rng.choice(junk)
        elif where == "command":
            it["command"] = rng.choice([16, 19, 21, 178, *range(31000, 31012), 22, "16"])
        else:
            it[where] = rng.choice(junk)
        try:
            mission_from_qgc_plan(plan, "zju-hybrid")
        except MissionError as e:
            assert all(i.path and i.reason for i in e.issues)


# ------------------------------------------------------------------ the mapping stays whole

DOCK_SPECS = fm.DOCK + fm.DOCK_PARAMS + fm.DOCK_APPROACH


def fields_in(spec: fm.Spec, prefix: str = "") -> set[str]:
    return {p.removeprefix(prefix).split(".")[0] for _, p, _ in spec if p.startswith(prefix)}


# fields carried outside the slot tables: the waypoint list and capture radius (NAV_WAYPOINT),
# the speed (DO_CHANGE_SPEED p2), a profile (its own 31000 item); not carried: safety.faults
COVERAGE = [
    (YoProfile, fields_in(fm.PROFILE + fm.PROFILE_OPTIONS), set()),
    (Yo, fields_in(fm.YO), {"type", "profile"}),
    (Goto, fields_in(fm.LEG), {"type", "waypoints", "capture_radius_m", "speed_mps", "profile"}),
    (Spiral, fields_in(fm.SPIRAL), {"type"}),
    (Hover, fields_in(fm.HOVER + fm.HOVER_OPTIONS), {"type"}),
    (Surface, fields_in(fm.SURFACE_OPTIONS), {"type"}),
    (Dock, fields_in(DOCK_SPECS), {"type"}),
    (Station, fields_in(DOCK_SPECS, "station."), set()),
    (DockGates, fields_in(DOCK_SPECS, "gates."), set()),
    (Usbl, fields_in(DOCK_SPECS, "usbl."), set()),
    (SurfacingTriggers, fields_in(fm.SURFACING), set()),
    (Safety, fields_in(fm.SAFETY), {"faults"}),
    (Start, fields_in(fm.START), set()),
]


@pytest.mark.parametrize("model,mapped,elsewhere", COVERAGE, ids=[c[0].__name__ for c in COVERAGE])
def test_every_schema_field_has_a_place(model, mapped, elsewhere):
    """A field added to the schema fails here until the formats carry it (or say they drop it)."""
    assert mapped | elsewhere == set(model.model_fields)


SPECS = {
    name: getattr(fm, name)
    for name in (
        "PROFILE", "PROFILE_OPTIONS", "LEG", "YO", "SPIRAL", "HOVER", "HOVER_OPTIONS",
        "SURFACE_OPTIONS", "DOCK", "DOCK_PARAMS", "DOCK_APPROACH", "SURFACING", "SAFETY", "START",
    )
}  # fmt: skip


@pytest.mark.parametrize("name", sorted(SPECS))
def test_no_two_fields_share_a_slot(name):
    slots = [slot for slot, _, _ in SPECS[name]]
    assert len(slots) == len(set(slots))
    assert set(slots) <= set(fm.SLOTS)


def test_every_command_is_documented():
    doc = (ROOT / "docs" / "mission-formats.md").read_text(encoding="utf-8")
    table = set(int(n) for n in re.findall(r"^\| `?(\d+)`? ", doc, flags=re.M))
    assert {int(c) for c in fm.Cmd} <= table

"""Set current: a ground station makes another mission item current and the run continues from
it. The runner's jump on its own, then stock pymavlink over real UDP against ``glidestation
serve``: DO_SET_MISSION_CURRENT and the legacy MISSION_SET_CURRENT during a run (ahead and
back), settings and home moved on to the next navigation item, a bad sequence refused, and a
current item set before the run as its start."""

from __future__ import annotations

import re
from collections.abc import Iterator

import httpx
import numpy as np
import pytest
from mavlink_gcs import SHORT_ROUTE, Gcs, follow_items, gcs, last_run, mavlink, open_vehicle
from server_harness import Server

from missions.formats.items import Place, items_and_places, mission_to_items, next_place
from missions.runner import MissionRunner
from missions.schema import Mission
from missions.validation import parse_mission, resolve

# SHORT_ROUTE on the wire (ArduPilot: home first): 1 leg mode, 2 speed, 3-5 the waypoints,
# 6 surface options, 7 the surface
WAYPOINTS = (3, 4, 5)
SURFACE = 7
SET_CURRENT = mavlink.MAV_CMD_DO_SET_MISSION_CURRENT


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    s = Server(tmp_path_factory.mktemp("gs") / "data")
    s.extra_env = {"GLIDESTATION_MAVLINK_BASE_PORT": "16000"}
    s.start()
    yield s
    s.kill()


def test_item_places_follow_the_items() -> None:
    mission = Mission.model_validate(SHORT_ROUTE)
    home, items, places = items_and_places(mission)
    plain_home, plain_items = mission_to_items(mission)
    assert home == plain_home and [it.command for it in items] == [it.command for it in plain_items]
    assert len(places) == len(items)
    assert places == [None, None, Place(0, 0), Place(0, 1), Place(0, 2), None, Place(1, 0)]
    assert next_place(places, 0) == (2, Place(0, 0))  # a setting: the next navigation item
    assert next_place(places, 5) == (6, Place(1, 0))
    assert next_place(places, 7) is None


class _JumpingRunner(MissionRunner):
    """Jumps once, at a chosen simulated time, as a run's control edits do."""

    def __init__(self, at_s: float, *jump: int) -> None:
        super().__init__(resolve(parse_mission(SHORT_ROUTE)))
        self.at_s, self.target, self.jumped = at_s, jump, False

    def __call__(self, t: float, x: np.ndarray) -> dict[str, float]:
        if t >= self.at_s and not self.jumped:
            self.jumped = True
            self.jump(*self.target)
        return super().__call__(t, x)


def test_runner_jumps_to_a_waypoint_and_refuses_what_the_mission_lacks() -> None:
    runner = _JumpingRunner(3.0, 0, 2, 5)
    result = runner.run()
    assert result.status == "completed"
    kinds = [(e.kind, e.data.get("index")) for e in result.events if e.kind in ("waypoint", "jump")]
    assert kinds == [("jump", None), ("waypoint", 2)]  # waypoints 0 and 1 skipped
    jump = next(e for e in result.events if e.kind == "jump")
    assert jump.message == "jumped to item 5 (behaviours[0] waypoint 2)"
    assert jump.data == {"behaviour": 0, "waypoint": 2, "item": 5}
    reached = next(e for e in result.events if e.kind == "waypoint")
    traj = result.trajectory
    at = traj.position_ned[np.searchsorted(traj.t, reached.t_s)]
    assert np.hypot(at[0] - 0.0, at[1] - 25.0) < 6  # flew straight there: (0, 25) m
    assert reached.t_s < 50  # 35 m at 1 m/s, not the 77 s of the whole route
    fresh = MissionRunner(resolve(parse_mission(SHORT_ROUTE)))
    for args, reason in (((2,), "behaviour 2 is not in the mission"),
                         ((0, 3), "waypoint 3 is not in behaviours[0]"),
                         ((1, 1), "behaviours[1] is a surface")):  # fmt: skip
        with pytest.raises(ValueError, match=re.escape(reason)):
            fresh.jump(*args)
    assert not fresh.events.events  # a refused jump changes nothing


def _set_current(g: Gcs, seq: float) -> tuple[int, list[str]]:
    """DO_SET_MISSION_CURRENT: its result and the STATUSTEXT sent before the ACK."""
    g.mav.command_long_send(g.target, 1, SET_CURRENT, 0, seq, 0, 0, 0, 0, 0, 0)
    texts = []
    while (msg := g.wait(["COMMAND_ACK", "STATUSTEXT"], 10)).get_type() == "STATUSTEXT":
        texts.append(msg.text)
    assert msg.command == SET_CURRENT
    return msg.result, texts


def _start(g: Gcs) -> None:
    g.mav.param_set_send(g.target, 1, b"GS_SPEED", 10, mavlink.MAV_PARAM_TYPE_REAL32)
    assert g.wait("PARAM_VALUE", 10, param_id="GS_SPEED").param_value == 10
    assert g.command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1) == mavlink.MAV_RESULT_ACCEPTED
    assert g.command(mavlink.MAV_CMD_MISSION_START) == mavlink.MAV_RESULT_ACCEPTED


def test_set_current_skips_ahead_during_a_run(http: httpx.Client) -> None:
    v = open_vehicle(http, SHORT_ROUTE)
    with gcs(v["port"], target=v["system_id"]) as g:
        _start(g)
        g.wait("MISSION_CURRENT", 5, seq=WAYPOINTS[0])  # flying to the first waypoint
        g.drain()
        assert g.command(SET_CURRENT, WAYPOINTS[2]) == mavlink.MAV_RESULT_ACCEPTED
        current = g.wait("MISSION_CURRENT", 3)
        assert current.seq == WAYPOINTS[2] and current.mission_state == mavlink.MISSION_STATE_ACTIVE
        reached, texts = follow_items(g, SURFACE)
        assert reached == [WAYPOINTS[2], SURFACE], (reached, texts)
        assert "waypoint 2 reached" in texts and "waypoint 0 reached" not in texts
    run = last_run(http, v["system_id"])
    jump = next(e for e in run["events"] if e["kind"] == "jump")
    assert jump["message"] == "jumped to item 5 (behaviours[0] waypoint 2)"
    events = [e for e in run["events"] if e["kind"] in ("jump", "waypoint")]
    assert [(e["kind"], e["data"].get("item"), e["data"].get("index")) for e in events] == [
        ("jump", 5, None), ("waypoint", None, 2)]  # fmt: skip


def test_legacy_set_current_goes_ahead_then_back(http: httpx.Client) -> None:
    v = open_vehicle(http, SHORT_ROUTE)
    with gcs(v["port"], target=v["system_id"]) as g:
        _start(g)
        g.wait("MISSION_CURRENT", 5, seq=WAYPOINTS[0])
        g.mav.mission_set_current_send(g.target, 1, WAYPOINTS[1])
        assert g.wait("MISSION_CURRENT", 3, seq=WAYPOINTS[1]).total == 8
        reached, _ = follow_items(g, WAYPOINTS[1])
        assert reached == [WAYPOINTS[1]]
        g.mav.mission_set_current_send(g.target, 1, WAYPOINTS[0])  # back to the first
        g.wait("MISSION_CURRENT", 3, seq=WAYPOINTS[0])
        reached, _ = follow_items(g, SURFACE)
        assert reached == [*WAYPOINTS, SURFACE]
    run = last_run(http, v["system_id"])
    order = [e["data"]["index"] for e in run["events"] if e["kind"] == "waypoint"]
    assert order == [1, 0, 1, 2]


def test_settings_home_and_bad_sequences(http: httpx.Client) -> None:
    v = open_vehicle(http, SHORT_ROUTE)
    with gcs(v["port"], target=v["system_id"]) as g:
        # before a run: the current item is where the next run starts
        result, texts = _set_current(g, 6)  # surface options
        assert result == mavlink.MAV_RESULT_ACCEPTED
        assert texts == ["item 6 is a setting: flying from item 7"]
        current = g.wait("MISSION_CURRENT", 3)
        assert current.seq == SURFACE
        assert current.mission_state == mavlink.MISSION_STATE_NOT_STARTED
        assert g.command(SET_CURRENT, 0) == mavlink.MAV_RESULT_ACCEPTED  # home: from the top
        g.wait("MISSION_CURRENT", 3, seq=WAYPOINTS[0])
        assert g.command(SET_CURRENT, 4) == mavlink.MAV_RESULT_ACCEPTED
        g.drain()
        # out of range: FAILED, as the protocol and ArduPilot answer, and nothing changed
        result, texts = _set_current(g, 8)
        assert result == mavlink.MAV_RESULT_FAILED
        assert texts == ["no item 8: the mission has items 0 to 7"]
        assert g.command(SET_CURRENT, 2.5) == mavlink.MAV_RESULT_FAILED
        g.mav.mission_set_current_send(g.target, 1, 500)
        assert g.wait("STATUSTEXT", 3).text == "no item 500: the mission has items 0 to 7"
        assert g.wait("MISSION_CURRENT", 3).seq == 4
        _start(g)  # the run starts at the current item: waypoint 1
        reached, _ = follow_items(g, SURFACE)
        assert reached == [4, 5, SURFACE]
        # the run is over; the mission as a whole is still there to fly
        g.wait("MISSION_CURRENT", 5, mission_state=mavlink.MISSION_STATE_COMPLETE)
    run = last_run(http, v["system_id"])
    assert run["status"] == "completed"
    assert [e["data"]["index"] for e in run["events"] if e["kind"] == "waypoint"] == [1, 2]


def test_px4_identity_has_no_home_item(http: httpx.Client) -> None:
    v = open_vehicle(http, SHORT_ROUTE, autopilot="px4")
    with gcs(v["port"], target=v["system_id"]) as g:
        result, texts = _set_current(g, 0)  # PX4: item 0 is the leg mode, a setting
        assert result == mavlink.MAV_RESULT_ACCEPTED
        assert texts == ["item 0 is a setting: flying from item 2"]
        current = g.wait("MISSION_CURRENT", 3, seq=2)
        assert current.total == 7
        assert _set_current(g, 7) == (mavlink.MAV_RESULT_FAILED,
                                      ["no item 7: the mission has items 0 to 6"])  # fmt: skip

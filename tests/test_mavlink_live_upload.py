"""A mission uploaded during a run replaces the plan being flown: stock pymavlink over real UDP
against ``glidestation serve``. The run continues on the new list from the item with the
current item's number; an upload the run cannot take (another origin) is stored and flown
from the next run, and the run flies on as it was."""

from __future__ import annotations

import copy
import re
from collections.abc import Iterator
from typing import Any

import httpx
import numpy as np
import pytest
from mavlink_gcs import SHORT_ROUTE, Gcs, follow_items, gcs, last_run, mavlink, open_vehicle
from server_harness import Server

from missions.runner import MissionRunner
from missions.validation import parse_mission, resolve

NEW_ROUTE = copy.deepcopy(SHORT_ROUTE)
NEW_ROUTE["name"] = "route to the south-west"
NEW_ROUTE["behaviours"][0]["waypoints"] = [{"north_m": -25, "east_m": 0},
                                           {"north_m": -25, "east_m": -25}]  # fmt: skip
# on the wire: 0 home, 1 leg mode, 2 speed, 3-4 the waypoints, 5 surface options, 6 surface
SET_MODE = mavlink.MAV_CMD_DO_SET_MODE
CUSTOM = mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    s = Server(tmp_path_factory.mktemp("gs") / "data")
    s.extra_env = {"GLIDESTATION_MAVLINK_BASE_PORT": "16100"}
    s.start()
    yield s
    s.kill()


def test_runner_replace_refuses_what_the_run_cannot_fly() -> None:
    runner = MissionRunner(resolve(parse_mission(SHORT_ROUTE)))
    flying = runner.resolved
    moved = copy.deepcopy(NEW_ROUTE)
    moved["origin"]["lat_deg"] += 0.001
    other = copy.deepcopy(NEW_ROUTE)
    other["vehicle"] = "rhug"
    refused = [
        (moved, (), "the revision's origin is 111 m from the run's"),
        (other, (), "the run flies efolaga, not rhug"),
        (NEW_ROUTE, (0, 2), "waypoint 2 is not in behaviours[0] (0 to 1)"),
    ]
    for doc, args, reason in refused:
        with pytest.raises(ValueError, match=re.escape(reason)):
            runner.replace(resolve(parse_mission(doc)), *args)
        assert runner.resolved is flying and not runner.events.events  # nothing changed
    runner.replace(resolve(parse_mission(NEW_ROUTE)), 0, 1, item=4, revision=2)
    assert [len(b.waypoints) for b in runner.queue[:1]] == [2] and runner.queue[0].index == 1
    (event,) = runner.events.events
    assert event.message == "mission revision 2: flying from item 4 (behaviours[0] waypoint 1)"


def _items_of(http: httpx.Client, mission: dict) -> list[Any]:
    """The items a ground station would send for ``mission``: downloaded from a vehicle."""
    v = open_vehicle(http, mission)
    with gcs(v["port"], target=v["system_id"]) as g:
        return g.download()


def _start(g: Gcs) -> None:
    g.mav.param_set_send(g.target, 1, b"GS_SPEED", 10, mavlink.MAV_PARAM_TYPE_REAL32)
    assert g.wait("PARAM_VALUE", 10, param_id="GS_SPEED").param_value == 10
    assert g.command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1) == mavlink.MAV_RESULT_ACCEPTED
    assert g.command(mavlink.MAV_CMD_MISSION_START) == mavlink.MAV_RESULT_ACCEPTED
    g.wait("MISSION_CURRENT", 5, seq=3)  # flying to the first waypoint


def test_upload_during_a_run_replaces_the_plan_flown(http: httpx.Client) -> None:
    new_items = _items_of(http, NEW_ROUTE)
    v = open_vehicle(http, SHORT_ROUTE)
    with gcs(v["port"], target=v["system_id"]) as g:
        _start(g)
        # held while the list goes up, so that the run is still flying to item 3 when it
        # switches (at 10x it would reach it in under 3 s); a held run switches as it resumes
        assert g.command(SET_MODE, CUSTOM, 16) == mavlink.MAV_RESULT_ACCEPTED  # POSHOLD
        assert g.upload(new_items) == mavlink.MAV_MISSION_ACCEPTED
        assert g.wait("MISSION_CURRENT", 3).total == 8  # still the list being flown
        assert g.command(SET_MODE, CUSTOM, 3) == mavlink.MAV_RESULT_ACCEPTED  # AUTO
        current = g.wait("MISSION_CURRENT", 5, total=7)  # the new list, same item number
        assert current.seq == 3 and current.mission_state == mavlink.MISSION_STATE_ACTIVE
        reached, texts = follow_items(g, 6)
        assert reached == [3, 4, 6], (reached, texts)
        assert len(g.download()) == 7  # what the vehicle holds is what it flies
    run = last_run(http, v["system_id"])
    assert run["status"] == "completed" and run["mission_revision"] == 1  # started on 1
    replaced = next(e for e in run["events"] if e["kind"] == "mission_replaced")
    assert replaced["data"] == {"revision": 2, "behaviour": 0, "waypoint": 0, "item": 3}
    assert (
        replaced["message"] == "mission revision 2: flying from item 3 (behaviours[0] waypoint 0)"
    )
    legs = [(e["data"]["north_m"], e["data"]["east_m"]) for e in run["events"]
            if e["kind"] == "waypoint"]  # fmt: skip
    assert np.allclose(legs, [(-25, 0), (-25, -25)], atol=0.5)  # the new route's waypoints
    stored = http.get(f"/missions/{v['mission_id']}").json()
    assert stored["revision"] == 2


def test_upload_the_run_cannot_take_is_flown_from_the_next_run(http: httpx.Client) -> None:
    moved = _items_of(http, NEW_ROUTE)
    moved[0].x += 10_000  # home 111 m further north: another origin for the run's frame
    v = open_vehicle(http, SHORT_ROUTE)
    with gcs(v["port"], target=v["system_id"]) as g:
        _start(g)
        g.drain()
        assert g.upload(moved) == mavlink.MAV_MISSION_ACCEPTED  # stored all the same
        reached, texts = follow_items(g, 7)
        assert reached == [3, 4, 5, 7], (reached, texts)  # the old list to its end
        said = "".join(texts)  # a long text comes in 50-character chunks
        assert "the run flies on with its mission: run " in said, texts
        assert "cannot take the new mission: the revision's origin is 111 m from the run's" in said
        g.wait("MISSION_CURRENT", 5, total=7)  # between runs: the new list
    run = last_run(http, v["system_id"])
    assert not [e for e in run["events"] if e["kind"] == "mission_replaced"]

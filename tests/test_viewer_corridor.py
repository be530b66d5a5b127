"""An ensemble's probability corridor in the 3D viewer: the geometry from a hand-made summary,
its scene nodes on a real viser server, and a real server's ensemble shown through the relay
(scripted viser client and headless Chromium)."""

from __future__ import annotations

import copy
import re
import time
from collections.abc import Iterator

import httpx
import numpy as np
import pytest
import viser
from browser_harness import ARTIFACTS
from server_harness import TOKEN, Server, auth
from test_ensemble import SHORT
from test_viewer import ViserClient

from missions.planner import plan_mission
from missions.validation import parse_mission, resolve
from server.viewer import frames
from server.viewer.corridor import (
    LEG_LIFT_M,
    CorridorScene,
    corridor_geometry,
    leg_geometry,
    percentile_pairs,
    time_geometry,
)
from server.viewer.scene import planned_points, polyline_segments

# the short route of the ensemble tests with legs long enough for a corridor to take shape
ROUTE = copy.deepcopy(SHORT)
ROUTE["name"] = "corridor route"
ROUTE["behaviours"][0]["waypoints"] = [{"north_m": 1000, "east_m": 0},
                                       {"north_m": 1000, "east_m": 800}]  # fmt: skip
PERTURB = {
    "current": {"scale": {"dist": "normal", "mean": 1.0, "std": 0.3}},
    "start": {
        "heading_deg": {"dist": "uniform", "low": -30, "high": 30},
        "east_m": {"dist": "normal", "std": 15.0},
    },
}


# the geometry ----------------------------------------------------------------------------------
def test_percentile_pairs_widest_first() -> None:
    keys = ["p5", "p25", "p50", "p75", "p95"]
    assert percentile_pairs(keys) == [("p5", "p95"), ("p25", "p75")]
    assert percentile_pairs(["p10", "p50", "p90", "p30", "mean"]) == [("p10", "p90")]
    assert percentile_pairs(["p50"]) == []


def _time_corridor(heading: str) -> dict:
    """Four stations 100 m apart heading north or east, a fifth with no member flying."""
    along = [0.0, 100.0, 200.0, 300.0, None]
    zero = [0.0, 0.0, 0.0, 0.0, None]
    spread = {"p5": [-1.0, -5.0, -10.0, -20.0, None], "p95": [2.0, 6.0, 12.0, 25.0, None]}
    across = {"p50": zero, **spread}
    forward = {"p5": along, "p50": along, "p95": along}
    n, e = (forward, across) if heading == "north" else (across, forward)
    depth = {"p5": [0.0, 10.0, 20.0, 5.0, None], "p50": [0.0, 20.0, 35.0, 15.0, None],
             "p95": [0.0, 30.0, 50.0, 25.0, None]}  # fmt: skip
    return {"t_s": [0, 60, 120, 180, 240], "north_m": n, "east_m": e, "depth_m": depth,
            "members": [5, 5, 5, 5, 0]}  # fmt: skip


@pytest.mark.parametrize("heading", ["north", "east"])
def test_time_corridor_median_line_and_tube(heading: str) -> None:
    c = _time_corridor(heading)
    g = time_geometry(c)
    assert g.pairs == [("p5", "p95")]
    (median,) = g.lines
    medians = np.column_stack([c[k]["p50"][:4] for k in ("north_m", "east_m", "depth_m")])
    # the line passes through the medians, in the scene frame as frames.py maps NED
    points = np.vstack([median.segments[:, 0], median.segments[-1:, 1]])
    assert np.allclose(points, frames.ned_to_scene(medians))
    assert np.allclose(points[2], frames.position(*medians[2]))
    (tube,) = g.meshes
    assert tube.name == "time/p5_p95"
    corners = frames.scene_to_ned(tube.vertices).reshape(4, 4, 3)  # station, corner
    spread = c["east_m" if heading == "north" else "north_m"]
    lo, hi = np.array(spread["p5"][:4]), np.array(spread["p95"][:4])
    across = 1 if heading == "north" else 0  # the NED axis across the track
    width = np.abs(corners[:, 1, across] - corners[:, 0, across])
    assert np.allclose(width, hi - lo)  # as wide as p95 − p5 at every station
    assert np.allclose(corners[:, 0, across] + corners[:, 1, across], lo + hi)  # centred on them
    assert np.allclose(corners[:, 0, 2], c["depth_m"]["p5"][:4])  # top: the shallow percentile
    assert np.allclose(corners[:, 2, 2], c["depth_m"]["p95"][:4])  # bottom: the deep one
    assert tube.faces.max() < len(tube.vertices) and len(tube.faces) == 3 * 4 * 2


def test_leg_corridor_ribbon_is_as_wide_as_the_spread() -> None:
    cross = {"p5": [-4.0, -9.0, None, -9.0], "p25": [-1.0, -3.0, None, -6.0],
             "p50": [0.0, 5.0, None, -5.0], "p75": [1.0, 8.0, None, -4.0],
             "p95": [3.0, 20.0, None, 1.0]}  # fmt: skip
    leg = {"leg": 1, "from_ne_m": [100.0, 0.0], "to_ne_m": [100.0, 400.0],
           "along_fraction": [0.125, 0.375, 0.625, 0.875], "cross_track_m": cross,
           "members": [4, 4, 0, 4]}  # fmt: skip
    g = leg_geometry([leg])
    assert [line.name for line in g.lines] == ["legs/1/median"]
    assert [m.name for m in g.meshes] == ["legs/1/p5_p95", "legs/1/p25_p75"]
    keep = [0, 1, 3]  # the empty bin is left out
    east = 400.0 * np.array(leg["along_fraction"])[keep]
    # the leg heads east: its right (positive offsets) is south
    expected = np.column_stack([100.0 - np.array(cross["p50"], float)[keep], east,
                                np.full(3, -LEG_LIFT_M)])  # fmt: skip
    median = g.lines[0].segments
    assert np.allclose(np.vstack([median[:, 0], median[-1:, 1]]), frames.ned_to_scene(expected))
    for mesh, (lo, hi) in zip(g.meshes, g.pairs, strict=True):
        edges = frames.scene_to_ned(mesh.vertices).reshape(3, 2, 3)
        low, high = np.array(cross[lo], float)[keep], np.array(cross[hi], float)[keep]
        width = np.linalg.norm(edges[:, 1] - edges[:, 0], axis=1)
        assert np.allclose(width, high - low)
        assert np.allclose(edges[:, 0, 0], 100.0 - low)  # the low offset on its side
        assert np.allclose(edges[:, :, 2], -LEG_LIFT_M)  # just above the sea surface
    assert g.meshes[0].opacity < g.meshes[1].opacity  # the outer band the fainter


def test_empty_and_partial_summaries_draw_what_they_have() -> None:
    assert corridor_geometry({}).names() == []
    assert corridor_geometry({"corridor_time": {"t_s": [], "members": []}}).names() == []
    one = _time_corridor("north")
    for k in ("north_m", "east_m", "depth_m"):
        one[k] = {p: v[:1] + [None] * 4 for p, v in one[k].items()}
    assert time_geometry(one).names() == []  # one station is no line yet


@pytest.fixture(scope="module")
def viser_server() -> Iterator[viser.ViserServer]:
    s = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    yield s
    s.stop()


def test_corridor_scene_is_placed_and_redrawn(viser_server: viser.ViserServer) -> None:
    full = {"corridor_time": _time_corridor("north"),
            "corridor_legs": [
                {"leg": 0, "from_ne_m": [0.0, 0.0], "to_ne_m": [300.0, 0.0],
                 "along_fraction": [0.25, 0.75],
                 "cross_track_m": {"p5": [-1.0, -2.0], "p50": [0.0, 0.0], "p95": [1.0, 2.0]},
                 "members": [3, 3]}]}  # fmt: skip
    track = np.array([[0.0, 0.0, 0.0], [300.0, 0.0, 40.0]])
    scene = CorridorScene(viser_server.scene, 77, (1000.0, -50.0), track)
    nodes = viser_server.scene._handle_from_node_name
    assert np.allclose(nodes["/ensembles/77"].position, frames.position(1000.0, -50.0, 0.0))
    scene.show(corridor_geometry(full))
    assert {
        "/ensembles/77/plan/track",
        "/ensembles/77/time/median",
        "/ensembles/77/time/p5_p95",
        "/ensembles/77/legs/0/median",
        "/ensembles/77/legs/0/p5_p95",
    } <= set(nodes)
    scene.show(corridor_geometry({"corridor_time": full["corridor_time"]}))
    assert "/ensembles/77/legs/0/p5_p95" not in nodes and "/ensembles/77/time/p5_p95" in nodes
    scene.remove()
    assert not any(n.startswith("/ensembles/77") for n in nodes)


# a real server: an ensemble flies, the viewer shows its corridor -------------------------------
def _wait_finished(http: httpx.Client, ensemble_id: int, timeout_s: float = 60.0) -> dict:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        status = http.get(f"/ensembles/{ensemble_id}").json()
        if status["status"] in ("completed", "failed", "cancelled", "interrupted"):
            return status
        time.sleep(0.2)
    raise AssertionError(f"ensemble {ensemble_id} still {status}")


def _points(message: dict) -> np.ndarray:
    """A line-segments message's points as (N, 2, 3) segments."""
    return np.asarray(message["props"]["points"], dtype=float).reshape(-1, 2, 3)


@pytest.fixture(scope="module")
def http(server: Server) -> Iterator[httpx.Client]:
    with httpx.Client(base_url=f"{server.url}/api/v1", headers=auth(), timeout=60) as c:
        yield c


@pytest.fixture(scope="module")
def finished(http: httpx.Client) -> int:
    r = http.post("/ensembles", json={"mission": ROUTE, "members": 6, "seed": 3,
                                      "perturbations": PERTURB})  # fmt: skip
    assert r.status_code == 201, r.text
    ensemble_id = r.json()["id"]
    assert _wait_finished(http, ensemble_id)["status"] == "completed"
    return ensemble_id


@pytest.mark.timeout(90)
def test_viewer_shows_a_finished_ensembles_corridor(server, http, finished) -> None:
    summary = http.get(f"/ensembles/{finished}/results").json()["summary"]
    expected = corridor_geometry(summary)
    root = f"/ensembles/{finished}"
    client = ViserClient(
        server.url.replace("http://", "ws://") + f"/viewer?token={TOKEN}&ensemble={finished}"
    )
    try:
        client.report_camera()
        seen: dict[str, dict] = {}

        def all_there(m: dict) -> bool:
            if str(m.get("name", "")).startswith(root) and "props" in m:  # a node's creation
                seen[m["name"]] = m
            return {f"{root}/{n}" for n in ("plan/track", *expected.names())} <= set(seen)

        client.until(all_there)
    finally:
        client.close()
    # the median track as the summary's p50 over time, in the scene frame
    (median,) = [line for line in expected.lines if line.name == "time/median"]
    assert np.allclose(_points(seen[f"{root}/time/median"]), median.segments, atol=1e-3)
    # the planned track of the ensemble's mission beside it, as the planner predicts it
    resolved = resolve(parse_mission(ROUTE))
    planned = planned_points(plan_mission(resolved), resolved.mission.behaviours)
    track = _points(seen[f"{root}/plan/track"])
    assert np.allclose(track, polyline_segments(frames.ned_to_scene(planned)), atol=0.5)


@pytest.mark.timeout(90)
def test_corridor_refreshes_while_members_arrive(server, http) -> None:
    r = http.post("/ensembles", json={"mission": ROUTE, "members": 16, "seed": 5,
                                      "perturbations": PERTURB})  # fmt: skip
    assert r.status_code == 201, r.text
    ensemble_id = r.json()["id"]
    deadline = time.monotonic() + 60
    while http.get(f"/ensembles/{ensemble_id}").json()["done"] < 2:
        assert time.monotonic() < deadline
        time.sleep(0.1)
    tube = f"/ensembles/{ensemble_id}/time/p5_p95"
    client = ViserClient(
        server.url.replace("http://", "ws://") + f"/viewer?token={TOKEN}&ensemble={ensemble_id}"
    )
    drawn = 0  # tube creations: the first drawing and each redraw
    counts: list[int] = []  # members in the panel's status, as it changes

    def completed(m: dict) -> bool:
        nonlocal drawn
        drawn += m.get("name") == tube and "props" in m
        found = re.search(r"(\w+) · (\d+)/16 members", str(m))
        if found:
            counts.append(int(found.group(2)))
        return bool(found) and found.group(1) == "completed"

    try:
        client.report_camera()
        client.until(completed, timeout=60)
    finally:
        client.close()
    assert counts[0] < 16 and counts[-1] == 16 and counts == sorted(counts)
    assert drawn >= 2  # drawn while running, and again as members arrived
    assert _wait_finished(http, ensemble_id)["status"] == "completed"


@pytest.mark.timeout(90)
def test_corridor_in_a_browser(server, browser, finished) -> None:
    context = browser.new_context(viewport={"width": 1280, "height": 800})
    try:
        page = context.new_page()
        page.goto(f"{server.url}/viewer/?token={TOKEN}&ensemble={finished}")
        page.wait_for_selector("canvas", timeout=60_000)
        page.get_by_text(f"ensemble {finished} · corridor route").first.wait_for(timeout=60_000)
        page.get_by_text("corridor of 6 flown").first.wait_for(timeout=30_000)
        # the picker shows the ensemble the page asked for
        picked = page.locator(f"input[value='ensemble {finished} · corridor route']")
        picked.first.wait_for(timeout=30_000)
        software = page.get_by_text("Software WebGL rendering detected")
        if software.count():
            software.locator("xpath=../..").get_by_role("button").first.click()
        page.wait_for_timeout(3000)
        ARTIFACTS.mkdir(exist_ok=True)
        page.screenshot(path=str(ARTIFACTS / "viewer-corridor.png"))
    finally:
        context.close()


@pytest.mark.timeout(60)
def test_unknown_ensemble_in_the_address_is_named_in_the_panel(server) -> None:
    client = ViserClient(server.url.replace("http://", "ws://") + f"/viewer?token={TOKEN}"
                         "&ensemble=999999")  # fmt: skip
    try:
        client.report_camera()
        client.until(lambda m: "no ensemble 999999" in str(m.get("props", "")))
    finally:
        client.close()

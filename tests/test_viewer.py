"""The 3D viewer: vehicle models, the NED ↔ scene frame, and a real server's viewer in a real
browser (headless Chromium) through the token-checking relay on the public port."""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Iterator
from pathlib import Path
from urllib.parse import urlsplit

import httpx
import msgspec
import numpy as np
import pytest
import viser
import zstandard
from browser_harness import ARTIFACTS
from fastapi.testclient import TestClient
from server_harness import TOKEN, Server, auth, example
from websockets.exceptions import ConnectionClosed
from websockets.sync.client import connect

from missions.planner import plan_mission
from missions.validation import parse_mission, resolve
from server.app import create_app
from server.settings import Settings
from server.viewer import frames
from server.viewer.scene import TRAIL_CHUNK_POINTS, TRAIL_MERGE, RunScene, configure_world
from server.viewer.vehicle_models import vehicle_model
from sim_core import list_vehicles, load_vehicle

VISER_PROTOCOL = f"viser-v{viser.__version__}"


# models ----------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", list_vehicles())
def test_model_matches_the_vehicle_file(name: str) -> None:
    v = load_vehicle(name)
    model = vehicle_model(v)
    g = v.spec.geometry
    hull = model.hull().mesh
    assert hull.is_watertight and hull.is_volume
    assert hull.extents[0] == pytest.approx(g.length_m.value, rel=1e-6)
    extent = model.extent_m()
    # propellers may stand just behind the hull; nothing else sticks out along x
    assert g.length_m.value <= extent[0] <= 1.1 * g.length_m.value
    if g.span_m is not None:
        assert extent[1] == pytest.approx(g.span_m.value, rel=0.02)
    for part in [*model.parts, *(j.part for j in model.joints)]:
        assert np.isfinite(part.mesh.vertices).all() and len(part.mesh.faces) > 0, part.name
    thrusters = {t.name for t in v.spec.thrusters if abs(t.direction.value[0]) > 0.9}
    assert {j.column for j in model.joints if j.kind == "spin"} == thrusters


def test_models_show_what_makes_each_vehicle() -> None:
    zju = vehicle_model(load_vehicle("zju-hybrid"))
    joints = {j.name: j for j in zju.joints}
    # the ZJU propeller turns on a vectoring mount that turns about body z
    assert joints["propeller_thruster"].parent == "mount_thruster"
    assert joints["mount_thruster"].column == "thruster.mount"
    assert list(joints["mount_thruster"].axis) == [0.0, 0.0, 1.0]
    thauv = vehicle_model(load_vehicle("thauv-90"))
    assert "surface_elevators" in {j.name for j in thauv.joints}
    assert {"wing", "hull"} <= {p.name for p in thauv.parts}
    assert thauv.hull().mesh.body_count == 2  # twin hulls
    efolaga = vehicle_model(load_vehicle("efolaga"))
    assert sum(p.name.startswith("tunnel_") for p in efolaga.parts) == 4  # jet tunnels
    rhug = vehicle_model(load_vehicle("rhug")).hull().mesh.extents
    assert rhug[2] < 0.25 * rhug[1]  # a flat ray, wide and thin
    for name in ("slocum", "hsug", "zju-hybrid"):
        assert "wings" in {p.name for p in vehicle_model(load_vehicle(name)).parts}


# the frame -------------------------------------------------------------------------------------
def test_ned_maps_onto_east_north_up() -> None:
    assert list(frames.position(10.0, 20.0, 5.0)) == [20.0, 10.0, -5.0]
    pts = np.array([[1.0, 2.0, 3.0], [-4.0, 5.0, 0.5]])
    assert np.allclose(frames.scene_to_ned(frames.ned_to_scene(pts)), pts)
    assert np.linalg.det(frames.NED_TO_SCENE) == pytest.approx(1.0)  # a rotation, no mirror


def _rotate(wxyz: np.ndarray, v: np.ndarray) -> np.ndarray:
    w, x, y, z = wxyz
    r = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])  # fmt: skip
    return r @ v


@pytest.mark.parametrize(
    ("roll", "pitch", "yaw", "forward", "down"),
    [
        (0, 0, 0, [0, 1, 0], [0, 0, -1]),  # heading north: nose along scene +y (north)
        (0, 0, 90, [1, 0, 0], [0, 0, -1]),  # heading east: nose along scene +x
        (0, -30, 0, [0, math.cos(math.radians(30)), -0.5], None),  # nose down, diving
        (90, 0, 0, None, [-1, 0, 0]),  # rolled to starboard: body down points west
    ],
)
def test_body_orientation_in_the_scene(roll, pitch, yaw, forward, down) -> None:
    q = frames.body_wxyz(math.radians(roll), math.radians(pitch), math.radians(yaw))
    assert np.linalg.norm(q) == pytest.approx(1.0)
    if forward is not None:
        assert np.allclose(_rotate(q, np.array([1.0, 0, 0])), forward, atol=1e-9)
    if down is not None:
        assert np.allclose(_rotate(q, np.array([0, 0, 1.0])), down, atol=1e-9)


# the scene of a run, on a real viser server in this process ----------------------------------
@pytest.fixture(scope="module")
def viser_server() -> Iterator[viser.ViserServer]:
    s = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    yield s
    s.stop()


def _run_scene(viser_server: viser.ViserServer, doc: dict, run_id: int) -> RunScene:
    resolved = resolve(parse_mission(doc))
    plan = plan_mission(resolved)
    return RunScene(viser_server, run_id, resolved, plan, vehicle_model(resolved.vehicle))


def test_trail_goes_out_in_chunks_of_new_segments(viser_server) -> None:
    scene = _run_scene(viser_server, example("slocum_route"), 901)
    assert "/runs/901/plan/yo_band" in viser_server.scene._handle_from_node_name
    track = np.asarray(viser_server.scene._handle_from_node_name["/runs/901/plan/track"].points)
    depths = -track[:, :, 2]  # the planned yo-yo: down to its bottom, up to its top
    assert depths.max() == pytest.approx(200.0) and (np.isclose(depths, 5.0)).any()
    rows = [
        {"t_s": 4.0 * k, "north_m": 0.5 * k, "east_m": 0.0, "depth_m": 0.1 * k,
         "roll_deg": 0.0, "pitch_deg": -26.0, "yaw_deg": 0.0}
        for k in range(4000)
    ]  # fmt: skip
    for row in rows:
        scene.pose(row)
    scene.flush_trail()
    chunks = [np.asarray(h.points) for _, h in scene.trail]
    levels = [level for level, _ in scene.trail]
    # whole chunks merge into bigger ones; the newest chunk holds only the newest steps
    assert levels == sorted(levels, reverse=True) and max(levels) >= 1
    assert len(chunks[-1]) <= TRAIL_CHUNK_POINTS
    # each step on show once in the newest chunks; merged ones keep a coarser track
    assert sum(len(c) for c, lv in zip(chunks, levels, strict=True) if lv == 0) == (
        (len(rows) - 1) % (TRAIL_MERGE * TRAIL_CHUNK_POINTS)
    )
    assert sum(len(c) for c in chunks) <= len(rows) - 1
    # each step sent once per level at most, never the whole line again with each chunk
    assert scene.trail_segments_sent <= (max(levels) + 1) * (len(rows) - 1)
    for a, b in itertools.pairwise(chunks):
        assert np.allclose(a[-1, 1], b[0, 0])  # each chunk starts where the last ended
    assert np.allclose(chunks[-1][-1, 1], frames.position(1999.5, 0.0, 399.9), atol=1e-4)
    assert np.allclose(scene.vehicle.position, frames.position(1999.5, 0.0, 399.9))
    # between frames the vehicle goes on at its last velocity, at most two frames ahead
    scene.advance(4 * 3999.0 + 2.0)
    assert np.allclose(scene.vehicle.position, frames.position(1999.75, 0.0, 399.95))
    scene.advance(4 * 3999.0 + 60.0)
    assert np.allclose(scene.vehicle.position, frames.position(2000.5, 0.0, 400.1))
    scene.remove()


def test_scene_of_a_docking_mission(viser_server) -> None:
    scene = _run_scene(viser_server, _mission_with_seabed("zju_dock", 60.0), 902)
    names = set(viser_server.scene._handle_from_node_name)
    root = "/runs/902"
    for part in ("surface", "currents", "plan/track", "dock_1/station",
                 "dock_1/capture_cone", "dock_1/approach_corridor", "vehicle/hull",
                 "vehicle/mount_thruster/propeller_thruster/mesh"):  # fmt: skip
        assert f"{root}/{part}" in names, part
    assert any(n.startswith(f"{root}/seabed/band_") for n in names)
    row = {"t_s": 20.0, "north_m": 10.0, "east_m": 0.0, "depth_m": 5.0, "roll_deg": 0.0,
           "pitch_deg": 0.0, "yaw_deg": 0.0, "thruster": 4.1,
           "thruster.mount": math.radians(30)}  # fmt: skip
    scene.pose(row)
    mount = viser_server.scene._handle_from_node_name[f"{root}/vehicle/mount_thruster"]
    assert np.allclose(mount.wxyz, [math.cos(math.radians(15)), 0, 0, math.sin(math.radians(15))])
    prop = viser_server.scene._handle_from_node_name[
        f"{root}/vehicle/mount_thruster/propeller_thruster"
    ]
    scene.advance(20.0)
    before = np.array(prop.wxyz)
    time.sleep(0.05)
    scene.advance(20.0)
    assert not np.allclose(prop.wxyz, before)  # the propeller turns with its thrust
    scene.remove()
    assert not any(n.startswith(root) for n in viser_server.scene._handle_from_node_name)


# a real server and a real browser --------------------------------------------------------------
def _mission_with_seabed(name: str, deepest_m: float) -> dict:
    """An example mission over a rolling seabed from ``deepest_m`` at the south of its
    waypoints to 25 % shallower at the north."""
    doc = example(name)
    points = [p for b in doc["behaviours"] for p in b.get("waypoints", []) if "north_m" in p]
    points += [b["station"]["position"] for b in doc["behaviours"] if b["type"] == "dock"]
    n = [0.0] + [p["north_m"] for p in points]
    e = [0.0] + [p["east_m"] for p in points]
    north = np.linspace(min(n) - 500, max(n) + 500, 30)
    east = np.linspace(min(e) - 500, max(e) + 500, 30)
    slope = (north[:, None] - north[0]) / (north[-1] - north[0])
    depth = deepest_m * (1 - 0.25 * slope) + 0.04 * deepest_m * np.sin(east[None, :] / 80.0)
    doc.setdefault("environment", {})["bathymetry"] = {
        "north_m": north.tolist(), "east_m": east.tolist(), "depth_m": depth.tolist(),
    }  # fmt: skip
    return doc


def _start_run(server: Server, doc: dict, speed: int) -> int:
    with httpx.Client(base_url=f"{server.url}/api/v1", headers=auth(), timeout=60) as http:
        r = http.post("/missions", json=doc)
        assert r.status_code == 201, r.text
        r = http.post(f"/missions/{r.json()['id']}/runs", json={"speed": speed})
        assert r.status_code == 201, r.text
        return r.json()["id"]


def _stop_run(server: Server, run_id: int) -> None:
    httpx.post(f"{server.url}/api/v1/runs/{run_id}/stop", headers=auth(), timeout=30)


class Watch:
    """What one page asked the network for, and what its sockets carried."""

    def __init__(self, page) -> None:
        self.requests: list[str] = []
        self.sockets: list[str] = []
        self.frames_in = 0
        self.bytes_in = 0
        page.on("request", lambda r: self.requests.append(r.url))
        page.on("websocket", self._socket)

    def _socket(self, ws) -> None:
        self.sockets.append(ws.url)

        def received(payload) -> None:
            self.frames_in += 1
            self.bytes_in += len(payload)

        ws.on("framereceived", received)

    def foreign(self) -> list[str]:
        """Every request to a host other than this machine's loopback."""
        hosts = {"127.0.0.1", "localhost", "::1"}
        return [
            u for u in self.requests + self.sockets
            if urlsplit(u).scheme not in ("data", "blob") and urlsplit(u).hostname not in hosts
        ]  # fmt: skip


def _open_viewer(browser, server: Server, run_id: int, name: str) -> tuple[object, Watch]:
    context = browser.new_context(viewport={"width": 1280, "height": 800})
    # anything for another host would be refused here and show in the requests list
    context.route(
        lambda url: urlsplit(url).hostname not in ("127.0.0.1", "localhost"),
        lambda route: route.abort(),
    )
    page = context.new_page()
    watch = Watch(page)
    page.goto(f"{server.url}/viewer/?token={TOKEN}&run={run_id}")
    page.wait_for_selector("canvas", timeout=60_000)
    software = page.get_by_text("Software WebGL rendering detected")  # SwiftShader, expected
    page.get_by_text(f"run {run_id}").first.wait_for(timeout=60_000)  # the panel's run picker
    deadline = time.monotonic() + 30
    while watch.frames_in < 50 and time.monotonic() < deadline:
        page.wait_for_timeout(250)
    if software.count():
        software.locator("xpath=../..").get_by_role("button").first.click()
    page.wait_for_timeout(4000)  # the follow camera settles behind the vehicle
    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / f"viewer-{name}-follow.png"))
    page.get_by_role("button", name="Overview").click()
    page.wait_for_timeout(3000)
    page.screenshot(path=str(ARTIFACTS / f"viewer-{name}-overview.png"))
    return context, watch


@pytest.mark.timeout(240)
@pytest.mark.parametrize(("mission", "seabed_m"), [("zju_dock", 60.0), ("slocum_route", 280.0)])
def test_viewer_in_a_browser_through_the_relay(server, browser, mission, seabed_m) -> None:
    run_id = _start_run(server, _mission_with_seabed(mission, seabed_m), speed=10)
    try:
        context, watch = _open_viewer(browser, server, run_id, mission)
        try:
            ws_urls = [u for u in watch.sockets if urlsplit(u).path.rstrip("/") == "/viewer"]
            assert ws_urls, watch.sockets  # viser's socket goes through the public port
            assert all(urlsplit(u).port == urlsplit(server.url).port for u in ws_urls)
            assert watch.frames_in >= 50, watch.frames_in  # the scene and live poses flowed
            assert watch.foreign() == []
        finally:
            context.close()
    finally:
        _stop_run(server, run_id)


def _handshake(url: str, **kw) -> tuple[int | None, str]:
    """Connect as viser's client does; the close code and reason the server sends (or None,
    '' when it streams)."""
    with connect(url, subprotocols=[VISER_PROTOCOL], **kw) as ws:
        try:
            ws.recv(timeout=10)
        except ConnectionClosed as e:
            return (e.rcvd.code, e.rcvd.reason) if e.rcvd else (None, "")
        return None, ""


def test_relay_refuses_without_the_token(server) -> None:
    ws = server.url.replace("http://", "ws://") + "/viewer"
    code, reason = _handshake(ws)
    assert code == 4401 and "token" in reason
    assert _handshake(ws + "?token=wrong-token-0123456789")[0] == 4401
    assert _handshake(ws, additional_headers={"Cookie": "glidestation_token=nope"})[0] == 4401
    # the token as a cookie (what the page's socket carries) or in the query opens it
    assert _handshake(ws, additional_headers={"Cookie": f"glidestation_token={TOKEN}"}) == (
        None,
        "",
    )
    assert _handshake(f"{ws}?token={TOKEN}") == (None, "")
    r = httpx.get(f"{server.url}/viewer/", timeout=30)
    assert r.status_code == 401 and "token" in r.json()["detail"]
    r = httpx.get(f"{server.url}/viewer/?token=wrong-token-0123456789", timeout=30)
    assert r.status_code == 401


def test_viewer_files_are_relayed_with_cookies(server) -> None:
    with httpx.Client(base_url=server.url, timeout=30) as http:
        r = http.get("/viewer", params={"token": TOKEN, "run": 3})
        assert r.status_code == 307  # /viewer → /viewer/, query kept
        r = http.get(r.headers["location"])
        # the token goes into a cookie and out of the address bar
        assert r.status_code == 303 and r.headers["location"] == "/viewer/?run=3"
        cookies = r.headers.get_list("set-cookie")
        token = next(c for c in cookies if c.startswith("glidestation_token="))
        assert "HttpOnly" in token and "samesite=lax" in token.lower() and "Path=/viewer" in token
        assert any(c.startswith("glidestation_viewer_run=3") for c in cookies)
        r = http.get(r.headers["location"])  # with the cookie now
        assert r.status_code == 200 and r.headers["content-type"].startswith("text/html")
        assert http.get("/viewer/nothing-here.js").status_code == 404


def _messages(raw: bytes) -> list[dict]:
    """The scene messages in one of viser's server → client frames: two sizes, then
    zstd-compressed msgpack, then the binary buffers (each 8-byte aligned) that its
    ``{"__binary_index", "dtype"}`` placeholders stand for, put back as flat arrays."""
    compressed = int.from_bytes(raw[8:16], "little")
    inner = msgspec.msgpack.decode(
        zstandard.ZstdDecompressor().decompress(raw[16 : 16 + compressed])
    )
    buffers, offset = [], 16 + compressed
    for length in inner.get("binaryBufferLengths", ()):
        offset += (8 - offset % 8) % 8
        buffers.append(raw[offset : offset + length])
        offset += length

    def resolved(value):
        if isinstance(value, dict) and "__binary_index" in value and "dtype" in value:
            return np.frombuffer(buffers[value["__binary_index"]], dtype=value["dtype"])
        if isinstance(value, dict):
            return {k: resolved(v) for k, v in value.items()}
        return value

    return [resolved(m) for m in inner["messages"]]


class ViserClient:
    """A minimal viser client through the relay: reads scene messages, sends gestures."""

    def __init__(self, url: str) -> None:
        self.ws = connect(url, subprotocols=[VISER_PROTOCOL], max_size=None)

    def close(self) -> None:
        self.ws.close()

    def until(self, found, timeout: float = 30.0) -> dict:
        """Read until a message for which ``found`` is true; that message."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            for m in _messages(self.ws.recv(timeout=max(deadline - time.monotonic(), 0.01))):
                if found(m):
                    return m
        raise AssertionError("no such message")

    def report_camera(self) -> None:
        """Send a camera pose, as a browser does once its canvas is up: viser counts a client
        as connected (and builds its panel) from its first camera message."""
        self.ws.send(msgspec.msgpack.encode({
            "type": "ViewerCameraMessage", "wxyz": [1.0, 0.0, 0.0, 0.0],
            "position": [-120.0, -120.0, 80.0], "fov": 1.0, "near": 0.1, "far": 50_000.0,
            "image_height": 800, "image_width": 1280, "look_at": [0.0, 0.0, -10.0],
            "up_direction": [0.0, 0.0, 1.0],
        }))  # fmt: skip

    def drag(self, gizmo: str, to_scene: tuple[float, float, float]) -> None:
        """Drag a transform gizmo as viser's client does: start, move, end."""
        for message in (
            {"type": "TransformControlsDragStartMessage", "name": gizmo, "owner": ""},
            {"type": "TransformControlsUpdateMessage", "name": gizmo, "owner": "",
             "wxyz": [1.0, 0.0, 0.0, 0.0], "position": list(to_scene)},
            {"type": "TransformControlsDragEndMessage", "name": gizmo, "owner": ""},
        ):  # fmt: skip
            self.ws.send(msgspec.msgpack.encode(message))


@pytest.fixture()
def viser_client(server) -> Iterator[ViserClient]:
    client = ViserClient(server.url.replace("http://", "ws://") + f"/viewer?token={TOKEN}")
    yield client
    client.close()


@pytest.mark.timeout(120)
def test_live_pose_and_a_waypoint_drag_through_the_relay(server, viser_client) -> None:
    doc = _mission_with_seabed("zju_dock", 60.0)
    run_id = _start_run(server, doc, speed=1)
    try:
        with httpx.Client(base_url=f"{server.url}/api/v1", headers=auth(), timeout=30) as http:
            mission_id = http.get(f"/runs/{run_id}").json()["mission_id"]
            assert http.get(f"/missions/{mission_id}").json()["revision"] == 1
            gizmo = f"/runs/{run_id}/waypoints/b0_w0"
            vehicle = f"/runs/{run_id}/vehicle"
            viser_client.until(lambda m: m.get("name") == gizmo)  # the viewer has the run
            # the vehicle is posed from the live run: its node moves
            first = viser_client.until(
                lambda m: m["type"] == "SetPositionMessage" and m["name"] == vehicle
            )
            viser_client.until(
                lambda m: m["type"] == "SetPositionMessage" and m["name"] == vehicle
                and m["position"] != first["position"]
            )  # fmt: skip
            # waypoint 1 of behaviour 0 from (600 N, 0 E) to (550 N, 40 E): scene (E, N, U)
            viser_client.drag(gizmo, (40.0, 550.0, 0.0))
            # the prediction of the moved mission comes back as a new planned track
            viser_client.until(lambda m: m.get("name") == f"/runs/{run_id}/plan/track")
            deadline = time.monotonic() + 20
            while time.monotonic() < deadline:
                stored = http.get(f"/missions/{mission_id}").json()
                if stored["revision"] == 2:
                    break
                time.sleep(0.2)
            assert stored["revision"] == 2
            wp = stored["mission"]["behaviours"][0]["waypoints"][0]
            assert wp["north_m"] == pytest.approx(550.0) and wp["east_m"] == pytest.approx(40.0)
            # the rest of the mission is as it was
            dock = stored["mission"]["behaviours"][1]
            assert dock["station"]["position"] == doc["behaviours"][1]["station"]["position"]
            plan = http.post(f"/missions/{mission_id}/plan").json()
            assert plan["waypoints"][0]["north_m"] == pytest.approx(550.0, abs=35)
            # edited elsewhere (revision 3): a drag from the viewer's revision 2 is refused
            r = http.put(
                f"/missions/{mission_id}", json={"revision": 2, "mission": stored["mission"]}
            )
            assert r.status_code == 200 and r.json()["revision"] == 3
            viser_client.drag(gizmo, (-40.0, 500.0, 0.0))
            # the refused drag puts the gizmo back where the viewer's mission has it
            back = viser_client.until(
                lambda m: m.get("name") == gizmo and m["type"] == "TransformControlsMessage"
            )
            assert back is not None
            time.sleep(0.5)
            again = http.get(f"/missions/{mission_id}").json()
            assert again["revision"] == 3
            assert again["mission"]["behaviours"][0]["waypoints"][0]["north_m"] == 550.0
    finally:
        _stop_run(server, run_id)


@pytest.mark.timeout(180)
def test_panel_controls_the_run_and_notifies_events(server, browser) -> None:
    run_id = _start_run(server, _mission_with_seabed("zju_dock", 60.0), speed=1)
    newer = _start_run(server, _mission_with_seabed("zju_dock", 60.0), speed=1)
    context = browser.new_context(viewport={"width": 1280, "height": 800})
    try:
        page = context.new_page()
        page.goto(f"{server.url}/viewer/?token={TOKEN}&run={run_id}")  # not the newest run
        page.get_by_text(f"run {run_id}").first.wait_for(timeout=60_000)
        with httpx.Client(base_url=f"{server.url}/api/v1", headers=auth(), timeout=30) as http:

            def status_becomes(want: str) -> str:
                deadline = time.monotonic() + 15
                while (now := http.get(f"/runs/{run_id}").json()["status"]) != want:
                    if time.monotonic() > deadline:
                        break
                    time.sleep(0.2)
                return now

            page.get_by_role("button", name="Pause").click()
            assert status_becomes("paused") == "paused"
            assert http.get(f"/runs/{newer}").json()["status"] == "running"  # not that one
            page.get_by_role("button", name="Play").click()
            assert status_becomes("running") == "running"
            r = http.post(f"/runs/{run_id}/speed", json={"speed": 100})
            assert r.status_code == 200, r.text
            # the first waypoint is 600 m out: reached within about 10 s at 100×
            page.get_by_text(f"Waypoint reached (run {run_id})").wait_for(timeout=60_000)
            page.screenshot(path=str(ARTIFACTS / "viewer-notification.png"))
    finally:
        context.close()
        _stop_run(server, run_id)
        _stop_run(server, newer)


@pytest.mark.timeout(120)
def test_several_runs_at_once_where_their_origins_are(server, viser_client) -> None:
    here = _mission_with_seabed("zju_dock", 60.0)
    there = _mission_with_seabed("zju_dock", 60.0)
    there["origin"] = {
        "lat_deg": here["origin"]["lat_deg"] + 0.01,
        "lon_deg": here["origin"]["lon_deg"],
    }
    runs = [_start_run(server, doc, speed=10) for doc in (here, there)]
    try:
        roots: dict[int, list[float]] = {}
        moved: set[int] = set()

        def found(m: dict) -> bool:
            for r in runs:
                if m.get("name") == f"/runs/{r}":  # the run's root frame, then its pose
                    roots[r] = m.get("position", roots.get(r, [0.0, 0.0, 0.0]))
                if m.get("type") == "SetPositionMessage" and m["name"] == f"/runs/{r}/vehicle":
                    moved.add(r)
            return len(moved) == len(runs) and len(roots) == len(runs)

        viser_client.until(found)
        # 0.01° of latitude north: about 1.1 km, east the same
        offsets = [np.subtract(roots[r], roots[runs[0]]) for r in runs]
        assert offsets[1][1] == pytest.approx(1109.0, rel=0.01) and abs(offsets[1][0]) < 1.0
    finally:
        for r in runs:
            _stop_run(server, r)


@pytest.mark.timeout(120)
def test_model_gallery_in_a_browser(viser_server, browser) -> None:
    """Every preset nose to tail, heading east and pitched 15° nose down, seen from the south:
    for a look at the artifact."""
    names = list_vehicles()
    for k, name in enumerate(names):
        model = vehicle_model(load_vehicle(name))
        root = f"/gallery/{name}"
        viser_server.scene.add_frame(
            root, show_axes=False, position=(4.0 * k, 0.0, 0.0),
            wxyz=frames.body_wxyz(math.radians(-20), math.radians(-15), math.radians(90)),
        )  # fmt: skip
        for p in model.parts:
            viser_server.scene.add_mesh_simple(f"{root}/{p.name}", p.mesh.vertices, p.mesh.faces,
                                               color=p.color)  # fmt: skip
        for j in model.joints:
            parent = f"{root}/{j.parent}" if j.parent else root
            viser_server.scene.add_frame(f"{parent}/{j.name}", show_axes=False, position=j.pivot_m)
            viser_server.scene.add_mesh_simple(f"{parent}/{j.name}/mesh", j.part.mesh.vertices,
                                               j.part.mesh.faces, color=j.part.color)  # fmt: skip
        viser_server.scene.add_label(f"{root}/label", name, position=(0.0, 0.0, -0.8))
    configure_world(viser_server)
    viser_server.initial_camera.position = (14.0, -9.0, 10.0)
    viser_server.initial_camera.look_at = (14.0, 0.0, 0.0)
    context = browser.new_context(viewport={"width": 1400, "height": 900})
    try:
        page = context.new_page()
        page.goto(f"http://127.0.0.1:{viser_server.get_port()}/")
        page.wait_for_selector("canvas", timeout=60_000)
        page.wait_for_timeout(4000)
        ARTIFACTS.mkdir(exist_ok=True)
        page.screenshot(path=str(ARTIFACTS / "viewer-models.png"))
    finally:
        context.close()
        for name in names:
            viser_server.scene._handle_from_node_name[f"/gallery/{name}"].remove()


def _listening(port: int) -> set[str]:
    """The local addresses a TCP port listens on (from /proc/net/tcp and tcp6)."""
    found = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        for line in Path(table).read_text().splitlines()[1:]:
            local, state = line.split()[1], line.split()[3]
            address, _, hex_port = local.partition(":")
            if state == "0A" and int(hex_port, 16) == port:  # 0A: LISTEN
                found.add(address)
    return found


def test_viewer_listens_on_loopback_only_and_can_be_off(tmp_path: Path) -> None:
    on = Settings(data_dir=tmp_path / "on", token=TOKEN)
    with TestClient(create_app(on)) as client:
        port = client.app.state.viewer.port
        assert _listening(port) == {"0100007F"}  # 127.0.0.1, and nothing else
        assert client.get("/viewer/", params={"token": TOKEN}).status_code == 200
    assert _listening(port) == set()  # stopped with the app
    off = Settings(data_dir=tmp_path / "off", token=TOKEN, viewer=False)
    with TestClient(create_app(off)) as client:
        r = client.get("/viewer/", params={"token": TOKEN})
        assert r.status_code == 404 and "GLIDESTATION_VIEWER" in r.json()["detail"]

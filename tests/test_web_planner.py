"""The planner page in a real browser: headless Chromium against a real ``glidestation serve``.

Each test drives the page with the mouse and keyboard the way a pilot would, and checks the
result through the API as well as on the page.
"""

from __future__ import annotations

import json
import re
import time
from collections.abc import Iterator
from pathlib import Path
from urllib.parse import urlsplit

import httpx
import pytest
from browser_harness import ARTIFACTS
from playwright.sync_api import Browser, Page, expect
from server_harness import TOKEN, Databases, Server, auth, example

from missions.geodesy import LocalFrame

VIEWPORT = {"width": 1280, "height": 800}
DURATION = '.card .v[data-metric="Duration"]'
DISTANCE = '.card .v[data-metric="Distance"]'
ROWS = ".waypoints .wp-row[data-path]"

# a propelled eFolaga leg at 20 m over a seabed that shoals to the north: 34 m deep under the
# waypoint at 100 m north, 13.4 m at 380 m north
SEABED = {
    "name": "Seabed check",
    "vehicle": "efolaga",
    "origin": {"lat_deg": 43.7, "lon_deg": 10.3},
    "environment": {
        "bathymetry": {
            "north_m": [-100, 150, 400],
            "east_m": [-100, 150, 400],
            "depth_m": [[50, 50, 50], [30, 35, 40], [10, 12, 14]],
        }
    },
    "behaviours": [
        {"type": "goto", "leg_mode": "propelled", "speed_mps": 1.0, "depth_m": 20,
         "capture_radius_m": 10, "waypoints": [{"north_m": 100, "east_m": 100}]},
        {"type": "surface", "gps_fix_s": 10, "comms_s": 10},
    ],
}  # fmt: skip


@pytest.fixture(scope="module")
def databases(request: pytest.FixtureRequest) -> Databases:
    """The page reaches the database only through the API: one backend is enough here."""
    return Databases("sqlite", request)


class Watched:
    """A page with everything it requested, every console error it printed and every uncaught
    exception it raised."""

    def __init__(self, page: Page) -> None:
        self.page = page
        self.requests: list[str] = []
        self.errors: list[str] = []
        self.exceptions: list[str] = []
        page.on("request", lambda r: self.requests.append(r.url))
        page.on("pageerror", lambda e: self.exceptions.append(str(e)))
        page.on("console", lambda m: m.type == "error" and self.errors.append(m.text))


@pytest.fixture()
def watched(browser: Browser, server: Server) -> Iterator[Watched]:
    """A fresh browser context (its own storage) on the planner, holding the token."""
    context = browser.new_context(viewport=VIEWPORT, accept_downloads=True)
    page = context.new_page()
    w = Watched(page)
    page.goto(f"{server.url}/#token={TOKEN}")
    expect(page.locator("#vehicle")).to_be_visible()
    yield w
    context.close()
    assert w.exceptions == [], "the page raised"


def store(server: Server, doc: dict) -> dict:
    r = httpx.post(f"{server.url}/api/v1/missions", json=doc, headers=auth(), timeout=30)
    assert r.status_code == 201, r.text
    return r.json()


def plan_box(page: Page) -> dict:
    box = page.locator("#plan").bounding_box()
    assert box is not None
    return box


def click_plan(page: Page, fx: float, fy: float) -> tuple[float, float]:
    """Click at a fraction of the plan view; returns the page coordinates clicked."""
    box = plan_box(page)
    x, y = box["x"] + fx * box["width"], box["y"] + fy * box["height"]
    page.mouse.click(x, y)
    return x, y


def row_values(page: Page, j: int) -> list[float]:
    inputs = page.locator(ROWS).nth(j).locator("input")
    return [float(inputs.nth(k).input_value()) for k in range(inputs.count())]


def rows_become(page: Page, j: int, want: list[float], equal: bool = True) -> None:
    """Waits until row `j` holds (or, with equal=False, no longer holds) these coordinates."""
    deadline = time.monotonic() + 10
    while (row_values(page, j) == want) != equal:
        assert time.monotonic() < deadline, (row_values(page, j), want)
        page.wait_for_timeout(50)


def wait_settled(page: Page) -> None:
    """The prediction has answered the last edit."""
    expect(page.locator("#prediction.busy")).to_have_count(0, timeout=20_000)


# ----------------------------------------------------------------------------------------------
def test_page_loads_offline_keeps_the_token_and_logs_no_error(watched: Watched) -> None:
    page = watched.page
    wait_settled(page)
    # the fragment's token is kept for the site and gone from the address bar
    assert page.evaluate("localStorage.getItem('glidestation.token')") == TOKEN
    assert "token" not in page.url
    expect(page.locator("#token-button")).not_to_have_class(re.compile("warn"))
    hosts = {urlsplit(u).hostname for u in watched.requests if urlsplit(u).scheme != "data"}
    assert hosts == {"127.0.0.1"}, hosts
    modules = {urlsplit(u).path for u in watched.requests if u.endswith(".js")}
    assert "/modules/app.js" in modules and "/modules/plan_view.js" in modules
    expect(page.locator("#prediction")).to_contain_text("Click on the plan")
    assert watched.errors == [] and watched.exceptions == []


def test_page_geodesy_matches_the_mission_layer(watched: Watched) -> None:
    origin = (43.7, 10.3)
    points = [(43.71, 10.31), (43.6, 10.1), (44.2, 11.0), (43.7, 10.3)]
    got = watched.page.evaluate(
        """async ([origin, points]) => {
            const { LocalFrame } = await import("/modules/geodesy.js");
            const f = new LocalFrame(...origin);
            return points.map(([lat, lon]) => {
                const ne = f.toLocal(lat, lon);
                return [ne, f.toGeodetic(...ne)];
            });
        }""",
        [origin, points],
    )
    frame = LocalFrame(*origin)
    for (lat, lon), (ne, back) in zip(points, got, strict=True):
        assert ne == pytest.approx(frame.to_local(lat, lon), abs=1e-6)
        assert back == pytest.approx([lat, lon], abs=1e-9)


def test_static_files_do_not_shadow_the_api(server: Server) -> None:
    assert httpx.get(f"{server.url}/api/v1/health").json()["status"] == "ok"
    for method in ("GET", "POST", "PATCH"):
        r = httpx.request(method, f"{server.url}/api/v1/no-such-endpoint")
        assert r.status_code == 404
        assert r.headers["content-type"].startswith("application/problem+json")
    # a known path with a method it lacks stays a 405 of the API, not a file lookup
    r = httpx.patch(f"{server.url}/api/v1/missions")
    assert r.status_code == 405 and "allow" in r.headers
    assert httpx.get(f"{server.url}/no-such-page").status_code == 404
    page = httpx.get(f"{server.url}/")
    assert page.status_code == 200 and "modules/app.js" in page.text


def test_plan_of_an_unsaved_document_stores_nothing(server: Server) -> None:
    api = f"{server.url}/api/v1"
    before = httpx.get(f"{api}/missions").json()["total"]
    r = httpx.post(f"{api}/missions/plan", json=SEABED, timeout=30)
    assert r.status_code == 200, r.text
    plan = r.json()
    assert plan["fits"] and [w["waypoint"] for w in plan["waypoints"]] == [0]
    assert plan["waypoints"][0]["eta_s"] > 0
    shoal = json.loads(json.dumps(SEABED))
    shoal["behaviours"][0]["waypoints"][0]["north_m"] = 380
    r = httpx.post(f"{api}/missions/plan", json=shoal, timeout=30)
    assert r.status_code == 422
    assert r.headers["content-type"].startswith("application/problem+json")
    assert r.json()["issues"][0]["path"] == "behaviours[0].waypoints[0]"
    assert "below the seabed" in r.json()["issues"][0]["reason"]
    assert httpx.get(f"{api}/missions").json()["total"] == before


def test_plan_by_clicking_then_drag_updates_the_prediction_and_saves(
    watched: Watched, server: Server
) -> None:
    page = watched.page
    points = [click_plan(page, fx, fy) for fx, fy in ((0.5, 0.25), (0.8, 0.3), (0.75, 0.7))]
    expect(page.locator(ROWS)).to_have_count(3)
    expect(page.locator(DURATION)).to_have_text(re.compile(r"\d"), timeout=20_000)
    wait_settled(page)
    first = page.locator(DISTANCE).inner_text()
    etas = page.locator("table.eta-table tr")
    expect(etas).to_have_count(3)
    # drag the second waypoint well away: the route gets longer, the prediction follows
    before = row_values(page, 1)
    x, y = points[1]
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x + 60, y - 60, steps=8)
    page.mouse.up()
    expect(page.locator(DISTANCE)).not_to_have_text(first, timeout=20_000)
    wait_settled(page)
    after = row_values(page, 1)
    assert after[0] > before[0] and after[1] > before[1]
    page.screenshot(path=str(ARTIFACTS / "planner-route.png"))
    # right-click deletes a waypoint
    page.mouse.click(*points[2], button="right")
    expect(page.locator(ROWS)).to_have_count(2)
    page.locator("#save").click()
    expect(page.locator("#mission-title")).to_contain_text("r1")
    mission_id = int(re.search(r"mission=(\d+)", page.url).group(1))
    stored = httpx.get(f"{server.url}/api/v1/missions/{mission_id}").json()["mission"]
    wps = stored["behaviours"][0]["waypoints"]
    assert [[w["north_m"], w["east_m"]] for w in wps] == [row_values(page, 0), after]
    # the next save is a new revision of the same mission
    page.locator("[data-path='name'] input").fill("Clicked route")
    page.locator("[data-path='name'] input").press("Enter")
    page.keyboard.press("Control+s")
    expect(page.locator("#mission-title")).to_contain_text("r2")
    assert httpx.get(f"{server.url}/api/v1/missions/{mission_id}").json()["name"] == "Clicked route"


def test_bad_value_shows_its_error_next_to_the_field_until_fixed(watched: Watched) -> None:
    page = watched.page
    click_plan(page, 0.5, 0.3)
    wait_settled(page)
    bottom = page.locator("[data-path='behaviours[0].profile.bottom_depth_m']")
    bottom.locator("input").fill("5000")
    bottom.locator("input").press("Enter")
    expect(bottom.locator(".field-error")).to_contain_text("rating", timeout=20_000)
    expect(bottom).to_have_class(re.compile("has-error"))
    expect(page.locator("#prediction .badge")).to_have_text(re.compile("invalid", re.I))
    top = page.locator("[data-path='behaviours[0].profile.top_depth_m']")
    expect(top.locator(".field-error")).to_be_empty()
    bottom.locator("input").fill("150")
    bottom.locator("input").press("Enter")
    expect(bottom.locator(".field-error")).to_be_empty(timeout=20_000)
    expect(page.locator("#prediction .badge")).to_have_text(re.compile("fits", re.I))


def test_leg_mode_and_profile_editors(watched: Watched) -> None:
    page = watched.page
    click_plan(page, 0.5, 0.3)
    wait_settled(page)
    # the Slocum has no propeller: a propelled leg is refused next to the leg mode
    leg_mode = page.locator("[data-path='behaviours[0].leg_mode']")
    leg_mode.locator("select").select_option("propelled")
    expect(page.locator("[data-path='behaviours[0].speed_mps'] input")).to_have_value(
        re.compile(r"\d")
    )
    expect(leg_mode.locator(".field-error")).to_contain_text("propulsion", timeout=20_000)
    expect(page.locator(".profile-canvas")).to_have_count(0)  # propelled legs hold a depth
    leg_mode.locator("select").select_option("glide")
    expect(leg_mode.locator(".field-error")).to_be_empty(timeout=20_000)
    # dragging the band's bottom line in the drawing sets the bottom depth
    bottom = page.locator("[data-path='behaviours[0].profile.bottom_depth_m'] input")
    before = float(bottom.input_value())
    box = page.locator(".profile-canvas").bounding_box()
    assert box is not None
    x = box["x"] + box["width"] / 2
    y_bottom = box["y"] + box["height"] * (14 + before / (before * 1.6) * 96) / 120
    page.mouse.move(x, y_bottom)
    page.mouse.down()
    page.mouse.move(x, y_bottom - 25, steps=5)
    page.mouse.up()
    expect(bottom).not_to_have_value(str(int(before)))
    after = float(bottom.input_value())
    assert 5 < after < before
    wait_settled(page)
    expect(page.locator("#prediction .badge")).to_have_text(re.compile("fits", re.I))


def test_vehicle_picker_lists_custom_vehicles_with_their_limits(
    watched: Watched, server: Server
) -> None:
    r = httpx.post(
        f"{server.url}/api/v1/vehicles",
        json={"extends": "zju-hybrid", "name": "zju-picker", "title": "ZJU for the picker"},
        headers=auth(),
    )
    assert r.status_code == 201, r.text
    page = watched.page
    page.reload()
    picker = page.locator("#vehicle")
    expect(picker.locator("optgroup[label='Custom vehicles'] option")).to_have_text(
        [re.compile("zju-picker")]
    )
    click_plan(page, 0.5, 0.3)
    picker.select_option("zju-picker")
    expect(page.locator(".vehicle-box .limits")).to_contain_text("Propelled speed")
    expect(page.locator(".vehicle-box .limits")).to_contain_text("0.3–0.9 m/s")
    expect(page.locator(".vehicle-box")).to_contain_text("Custom vehicle")
    # the draft now names it: the planner's prediction is for that vehicle
    wait_settled(page)
    expect(page.locator("#prediction .badge")).to_have_text(re.compile("fits", re.I))
    page.locator("[data-path='behaviours[0].leg_mode'] select").select_option("hybrid")
    wait_settled(page)
    expect(page.locator("[data-path='behaviours[0].leg_mode'] .field-error")).to_be_empty()
    expect(page.locator("table.legs-table")).to_contain_text("propelled")


def test_waypoint_below_the_seabed_is_marked_until_moved(watched: Watched, server: Server) -> None:
    record = store(server, SEABED)
    page = watched.page
    page.goto(f"{watched.page.url.split('#')[0]}#mission={record['id']}")
    expect(page.locator("#prediction .badge")).to_have_text(re.compile("fits", re.I))

    def set_north(value: str) -> None:
        north = page.locator(ROWS).first.locator("input").first
        north.fill(value)
        north.press("Enter")

    row = page.locator("[data-path='behaviours[0].waypoints[0]']")
    expect(row.locator(".field-error")).to_be_empty()
    set_north("380")  # over the shoal: the leg's depth is below the seabed there
    expect(row.locator(".field-error")).to_contain_text("below the seabed", timeout=20_000)
    expect(page.locator("[data-chip='behaviours[0]']")).to_have_class(re.compile("has-issue"))
    expect(page.locator("#unplaced-issues")).to_contain_text("behaviours[0].waypoints[0]")
    page.screenshot(path=str(ARTIFACTS / "planner-seabed.png"))
    set_north("100")
    expect(row.locator(".field-error")).to_be_empty(timeout=20_000)
    expect(page.locator("#prediction .badge")).to_have_text(re.compile("fits", re.I))
    expect(page.locator("[data-chip='behaviours[0]']")).not_to_have_class(re.compile("has-issue"))


def test_escape_cancels_a_drag_and_leaves_the_add_tool(watched: Watched) -> None:
    page = watched.page
    x, y = click_plan(page, 0.5, 0.4)
    expect(page.locator(ROWS)).to_have_count(1)
    start = row_values(page, 0)
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x + 80, y + 50, steps=6)
    assert row_values(page, 0) == start  # the table waits for the drag to finish
    page.keyboard.press("Escape")
    page.mouse.up()
    wait_settled(page)
    assert row_values(page, 0) == start
    # Esc again: the add tool is left, a click no longer adds
    expect(page.locator("#tool-add")).to_have_class(re.compile("active"))
    page.keyboard.press("Escape")
    expect(page.locator("#tool-select")).to_have_class(re.compile("active"))
    click_plan(page, 0.3, 0.6)
    expect(page.locator(ROWS)).to_have_count(1)


def test_undo_and_redo_edits_and_drags(watched: Watched) -> None:
    page = watched.page
    x, y = click_plan(page, 0.4, 0.4)
    click_plan(page, 0.6, 0.4)
    expect(page.locator(ROWS)).to_have_count(2)
    first = row_values(page, 0)
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x - 40, y + 60, steps=5)
    page.mouse.up()
    expect(page.locator(ROWS)).to_have_count(2)
    assert row_values(page, 0) != first
    page.keyboard.press("Control+z")  # the whole drag is one edit
    rows_become(page, 0, first)
    page.keyboard.press("Control+z")
    expect(page.locator(ROWS)).to_have_count(1)
    page.locator("#redo").click()
    expect(page.locator(ROWS)).to_have_count(2)
    page.keyboard.press("Control+Shift+z")
    rows_become(page, 0, first, equal=False)
    expect(page.locator("#redo")).to_be_disabled()


def test_wheel_zooms_about_the_cursor_and_dragging_empty_water_pans(watched: Watched) -> None:
    page = watched.page
    x, y = click_plan(page, 0.5, 0.5)
    page.mouse.click(x + 100, y)
    expect(page.locator(ROWS)).to_have_count(2)
    n0, e0 = row_values(page, 0)
    wide = row_values(page, 1)[1] - e0
    page.mouse.move(x, y)
    page.mouse.wheel(0, -600)  # zoom in about the first waypoint: it stays under the cursor
    page.mouse.click(x + 100, y + 40)
    expect(page.locator(ROWS)).to_have_count(3)
    close = row_values(page, 2)[1] - e0
    assert 0 < close < wide / 2
    # drag empty water 150 px to the right: the map moves with it
    page.mouse.move(x - 150, y + 150)
    page.mouse.down()
    page.mouse.move(x, y + 150, steps=6)
    page.mouse.up()
    expect(page.locator(ROWS)).to_have_count(3)  # a pan adds nothing
    page.mouse.click(x, y)
    expect(page.locator(ROWS)).to_have_count(4)
    n3, e3 = row_values(page, 3)
    assert e3 == pytest.approx(e0 - 1.5 * close, abs=0.05 * close)
    assert n3 == pytest.approx(n0, abs=0.05 * close)


def test_export_import_round_trip(watched: Watched, server: Server, tmp_path: Path) -> None:
    record = store(server, example("slocum_route"))
    page = watched.page
    base = page.url.split("#")[0]
    page.goto(f"{base}#mission={record['id']}")
    expect(page.locator(ROWS)).to_have_count(3)
    source = httpx.get(f"{server.url}/api/v1/missions/{record['id']}").json()["mission"]
    want = [[w.get("north_m"), w.get("east_m")] for w in source["behaviours"][0]["waypoints"]]
    for fmt, suffix in (("qgc-plan", ".plan"), ("wpl", ".waypoints"), ("json", ".json")):
        page.goto(f"{base}#mission={record['id']}")
        expect(page.locator(ROWS)).to_have_count(3)
        page.locator("#export-menu summary").click()
        with page.expect_download() as info:
            page.locator(f"#export-items [data-format='{fmt}']").click()
        path = tmp_path / f"export{suffix}"
        info.value.save_as(path)
        assert info.value.suggested_filename.endswith(suffix)
        text = path.read_text()
        if fmt == "wpl":
            assert text.startswith("QGC WPL 110")
        else:
            json.loads(text)
        before = page.url
        page.locator("#import-file").set_input_files(str(path))
        expect(page).not_to_have_url(before, timeout=20_000)
        new_id = int(re.search(r"mission=(\d+)", page.url).group(1))
        assert new_id != record["id"]
        expect(page.locator("#mission-title")).to_contain_text(f"#{new_id}")
        got = httpx.get(f"{server.url}/api/v1/missions/{new_id}").json()["mission"]
        assert got["vehicle"] == "slocum"
        wps = [w for b in got["behaviours"] if b["type"] == "goto" for w in b["waypoints"]]
        assert len(wps) == 3, (fmt, got)
        if fmt == "json":
            assert [[w.get("north_m"), w.get("east_m")] for w in wps] == want
    # the mission list pages through what is stored
    page.locator("#open-missions").click()
    expect(page.locator("table.missions tbody tr").first).to_be_visible()
    assert page.locator("table.missions tbody tr").count() >= 4


def test_fly_in_simulation_opens_the_monitor(watched: Watched, server: Server) -> None:
    record = store(server, example("efolaga_sample"))
    page = watched.page
    page.goto(f"{page.url.split('#')[0]}#mission={record['id']}")
    expect(page.locator(ROWS)).to_have_count(1)
    wait_settled(page)
    page.locator("#fly-speed").select_option("10")
    page.locator("#fly").click()
    expect(page.locator("#monitor")).to_be_visible(timeout=20_000)
    run_id = int(re.search(r"run=(\d+)", page.url).group(1))
    assert page.locator("#viewer").get_attribute("src").startswith(f"/viewer/?run={run_id}&token=")
    progress = page.locator("#run-progress")
    expect(page.locator("#run-link")).to_have_text(re.compile("live"), timeout=20_000)
    samples = []
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and len(set(samples)) < 3:
        samples.append(float(progress.evaluate("p => p.value")))
        page.wait_for_timeout(300)
    values = [samples[-1]]
    assert len(set(samples)) >= 3 and samples == sorted(samples), samples
    page.screenshot(path=str(ARTIFACTS / "planner-monitor-live.png"))
    assert samples[-1] < 1
    # the speed control reaches the run: as fast as possible, it finishes in seconds
    page.locator("#run-speed").select_option("max")
    expect(page.locator("#run-status")).to_have_text("completed", timeout=60_000)
    values.append(float(progress.evaluate("p => p.value")))
    assert values[-1] == 1.0
    run = httpx.get(f"{server.url}/api/v1/runs/{run_id}").json()
    assert run["speed"] == "max" and run["status"] == "completed"
    expect(page.locator("#events li")).to_have_count(len(run["events"]))
    assert len(run["events"]) >= 3
    expect(page.locator("#events")).to_contain_text("waypoint")
    for column in ("depth_m", "pitch_deg", "speed_mps", "battery_soc"):
        readout = page.locator(f"figure.chart:has(canvas[data-column='{column}']) .readout")
        expect(readout).to_have_text(re.compile(r"\d"))
    expect(page.locator("#run-summary")).to_contain_text("Distance")
    with page.expect_download() as info:
        page.locator("#run-downloads a", has_text="Telemetry CSV").click()
    assert info.value.suggested_filename == f"run-{run_id}-telemetry.csv"
    assert Path(info.value.path()).read_text().startswith("t_s,")
    netcdf = page.locator("#run-downloads a", has_text="NetCDF").get_attribute("href")
    assert netcdf == f"/api/v1/runs/{run_id}/telemetry.nc"
    page.screenshot(path=str(ARTIFACTS / "planner-monitor-done.png"))


def test_pause_resume_and_stop_from_the_monitor(watched: Watched, server: Server) -> None:
    record = store(server, example("slocum_route"))
    r = httpx.post(
        f"{server.url}/api/v1/missions/{record['id']}/runs", json={"speed": 10}, headers=auth()
    )
    assert r.status_code == 201, r.text
    run_id = r.json()["id"]
    page = watched.page
    page.goto(f"{page.url.split('#')[0]}#run={run_id}")
    expect(page.locator("#run-status")).to_have_text("running", timeout=20_000)
    expect(page.locator("#run-speed")).to_have_value("10")
    page.locator("#run-pause").click()
    expect(page.locator("#run-status")).to_have_text("paused")
    expect(page.locator("#run-pause")).to_have_text("Resume")
    page.locator("#run-pause").click()
    expect(page.locator("#run-status")).to_have_text("running")
    page.locator("#run-stop").click()
    expect(page.locator("#run-status")).to_have_text("stopped", timeout=20_000)
    assert httpx.get(f"{server.url}/api/v1/runs/{run_id}").json()["status"] == "stopped"
    expect(page.locator("#run-stop")).to_be_disabled()


def test_a_missing_token_is_asked_for_once(browser: Browser, server: Server) -> None:
    context = browser.new_context(viewport=VIEWPORT)
    page = context.new_page()
    page.goto(f"{server.url}/")
    expect(page.locator("#token-button")).to_have_class(re.compile("warn"))
    click_plan(page, 0.5, 0.3)
    page.locator("#save").click()
    dialog = page.locator("#token-dialog")
    expect(dialog).to_be_visible()
    page.locator("#token-input").fill("wrong-token-0123456789")
    page.locator("#token-save").click()
    # the wrong token is refused by the server and asked for again
    expect(dialog).to_be_visible()
    expect(page.locator("#token-error")).to_contain_text("refused")
    page.locator("#token-input").fill(TOKEN)
    page.locator("#token-save").click()
    expect(page.locator("#mission-title")).to_contain_text("r1", timeout=20_000)
    assert page.evaluate("localStorage.getItem('glidestation.token')") == TOKEN
    context.close()


def test_a_run_opened_without_a_token_says_what_its_3d_view_needs(
    browser: Browser, server: Server
) -> None:
    record = store(server, example("efolaga_sample"))
    r = httpx.post(f"{server.url}/api/v1/missions/{record['id']}/runs", json={"speed": "max"},
                   headers=auth(), timeout=30)  # fmt: skip
    assert r.status_code == 201, r.text
    run_id = r.json()["id"]
    context = browser.new_context(viewport=VIEWPORT)
    page = context.new_page()
    page.goto(f"{server.url}/#run={run_id}")  # reads are open: the run shows, the 3D view waits
    viewer = page.locator("#viewer")
    expect(page.locator("#monitor")).to_be_visible()
    expect(page.frame_locator("#viewer").locator("body")).to_contain_text("needs the API token")
    assert viewer.get_attribute("src") is None
    page.locator("#token-button").click()
    page.locator("#token-input").fill(TOKEN)
    page.locator("#token-save").click()
    expect(viewer).to_have_attribute("src", re.compile(rf"^/viewer/\?run={run_id}&token="))
    context.close()

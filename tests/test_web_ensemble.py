"""Ensembles and MAVLink endpoints on the planner page: headless Chromium against a real
``glidestation serve`` (its Dask cluster and its MAVLink gateway), checked against the API."""

from __future__ import annotations

import time

import httpx
import pytest
import test_web_planner as planner
from browser_harness import ARTIFACTS
from mavlink_gcs import Gcs
from playwright.sync_api import Page, expect
from server_harness import Server, auth, example
from test_ensemble import SHORT
from test_web_planner import Watched, store

# the planner tests' page, on a server with one SQLite database
databases = planner.databases
watched = planner.watched

PROGRESS = "#ensemble-progress"


def api(server: Server, method: str, path: str, **kw: object) -> httpx.Response:
    return httpx.request(method, f"{server.url}/api/v1{path}", headers=auth(), timeout=30, **kw)


def set_field(page: Page, path: str, value: str) -> None:
    box = page.locator(f'#ensemble-form [data-path="{path}"]')
    control = box.locator("input, select").first
    if control.evaluate("n => n.tagName") == "SELECT":
        control.select_option(value)
    else:
        control.fill(value)
        control.press("Tab")  # the change event


def field_error(page: Page, path: str) -> str:
    return page.locator(f'#ensemble-form [data-path="{path}"] > .field-error').inner_text()


def open_ensembles(page: Page, server: Server, mission_id: int) -> None:
    page.goto(f"{server.url}/#ensemble={mission_id}")
    expect(page.locator("#ensemble-start")).to_be_visible()
    expect(page.locator("#mission-title")).to_contain_text(f"#{mission_id}")
    page.wait_for_load_state("networkidle")  # the mission, its vehicle and history all in


def painted_pixels(page: Page, selector: str) -> int:
    """Pixels of a canvas that are neither white nor blank: something was drawn."""
    return page.locator(selector).evaluate(
        """c => { const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
                  let n = 0;
                  for (let i = 0; i < d.length; i += 4) {
                    if (d[i + 3] && (d[i] < 200 || d[i + 1] < 200 || d[i + 2] < 200)) n++;
                  }
                  return n; }"""
    )


def test_ensemble_from_the_page_progress_results_and_downloads(
    watched: Watched, server: Server
) -> None:
    page = watched.page
    mission = store(server, SHORT)
    open_ensembles(page, server, mission["id"])
    set_field(page, "members", "5")
    set_field(page, "seed", "7")
    set_field(page, "perturbations.current.scale.std", "0.3")
    set_field(page, "perturbations.start.heading_deg.std", "10")
    page.click("#ensemble-start")
    expect(page.locator("#ensemble-status")).to_be_visible()
    # the bar as the pilot sees it, sampled while the members fly
    seen = []
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        seen.append(int(page.locator(PROGRESS).get_attribute("data-done") or 0))
        if page.locator("#ensemble-status").inner_text().lower() == "completed":
            break
        page.wait_for_timeout(100)
    expect(page.locator("#ensemble-status")).to_have_text("completed")
    expect(page.locator(PROGRESS)).to_have_attribute("data-done", "5")
    assert seen == sorted(seen) and seen[-1] <= 5, seen
    # while it ran the page asked only for the members new since its last call, without tracks
    follows = [u for u in watched.requests if "/members?" in u]
    assert follows and all("since=" in u and "track=false" in u for u in follows), follows
    results = [u for u in watched.requests if u.split("?")[0].endswith("/results")]
    assert results and all("corridors=false" in u for u in results), results

    listed = api(server, "GET", "/ensembles").json()["items"]
    ours = [e for e in listed if e["mission_id"] == mission["id"]]
    assert len(ours) == 1
    ensemble = ours[0]
    assert (ensemble["members"], ensemble["seed"], ensemble["done"]) == (5, 7, 5)
    assert ensemble["perturbations"]["current"]["scale"] == {
        "dist": "normal", "mean": 1.0, "std": 0.3,
    }  # fmt: skip
    assert ensemble["perturbations"]["start"]["heading_deg"]["std"] == 10
    assert ensemble["perturbations"]["faults"] == []
    assert page.url.endswith(f"#ensemble={mission['id']}&id={ensemble['id']}")

    summary = api(server, "GET", f"/ensembles/{ensemble['id']}/results").json()["summary"]
    expect(page.locator('.card .v[data-metric="Flown"]')).to_have_text(f"{summary['flown']} of 5")
    expect(page.locator('.card .v[data-metric="Abort rate"]')).to_have_text(
        f"{summary['abort_rate'] * 100:.1f} %"
    )
    rows = page.locator(".arrival-table tr[data-waypoint]")
    expect(rows).to_have_count(len(summary["arrival_s"]))
    reached = summary["arrival_s"][-1]["reached"]
    expect(rows.last).to_contain_text(f"{reached} / {summary['flown']}")
    for title in ("Duration", "Energy", "Dives", "Arrival time"):
        assert painted_pixels(page, f'figure[data-plot="{title}"] canvas') > 200, title
    expect(page.locator(f'#ensemble-history tr[data-ensemble="{ensemble["id"]}"]')).to_be_visible()
    page.screenshot(path=str(ARTIFACTS / "ensemble-done.png"))

    with page.expect_download() as caught:
        page.click('a[data-file="members.csv"]')
    lines = caught.value.path().read_text().strip().splitlines()
    assert len(lines) == 6 and "duration_s" in lines[0]
    with page.expect_download() as caught:
        page.click('a[data-file="ensemble.nc"]')
    assert caught.value.path().read_bytes()[:4] == b"\x89HDF"  # NetCDF-4

    # reopening the page at its address shows the same ensemble again
    page.reload()
    expect(page.locator("#ensemble-status")).to_have_text("completed")
    expect(page.locator('.card .v[data-metric="Flown"]')).to_have_text(f"{summary['flown']} of 5")
    # and a fresh ensemble view reopens it from the mission's past ensembles, settings and all
    page.goto(f"{server.url}/#ensemble={mission['id']}")
    page.reload()
    expect(page.locator("#ensemble-results .empty")).to_be_visible()
    page.click(f'#ensemble-history tr[data-ensemble="{ensemble["id"]}"] button')
    expect(page.locator('.card .v[data-metric="Flown"]')).to_have_text(f"{summary['flown']} of 5")
    assert page.locator('[data-path="seed"] input').input_value() == "7"
    assert (
        page.locator('[data-path="perturbations.current.scale.std"] input').input_value() == "0.3"
    )
    assert watched.errors == []


def test_bad_perturbation_shows_its_error_next_to_the_field(
    watched: Watched, server: Server
) -> None:
    page = watched.page
    mission = store(server, {**SHORT, "name": "bad perturbations"})
    open_ensembles(page, server, mission["id"])
    before = api(server, "GET", "/ensembles").json()["total"]
    set_field(page, "perturbations.current.scale.std", "-0.3")
    set_field(page, "perturbations.faults[0].probability", "1.5")
    set_field(page, "perturbations.faults[0].t_s.low", "500")
    set_field(page, "perturbations.faults[0].t_s.high", "400")
    page.click("#ensemble-start")
    expect(
        page.locator('[data-path="perturbations.current.scale.std"] .field-error')
    ).to_contain_text("greater than or equal to 0")
    assert "-0.3" in field_error(page, "perturbations.current.scale.std")
    assert "less than or equal to 1" in field_error(page, "perturbations.faults[0].probability")
    assert "above high" in field_error(page, "perturbations.faults[0].t_s")
    expect(page.locator('[data-path="perturbations.current.scale.std"]')).to_have_class(
        "field number has-error"
    )
    page.screenshot(path=str(ARTIFACTS / "ensemble-errors.png"))
    assert api(server, "GET", "/ensembles").json()["total"] == before
    # fixed, it starts
    set_field(page, "perturbations.current.scale.std", "0.3")
    set_field(page, "perturbations.faults[0].probability", "0.5")
    set_field(page, "perturbations.faults[0].t_s.low", "100")
    set_field(page, "members", "2")
    page.click("#ensemble-start")
    expect(page.locator("#ensemble-status")).to_have_text("completed", timeout=60_000)
    assert field_error(page, "perturbations.current.scale.std") == ""
    items = api(server, "GET", "/ensembles").json()["items"]
    fault = next(e for e in items if e["mission_id"] == mission["id"])["perturbations"]["faults"]
    assert fault == [
        {"kind": "leak", "probability": 0.5, "t_s": {"dist": "uniform", "low": 100, "high": 400}}
    ]


def test_cancel_a_bigger_ensemble(watched: Watched, server: Server) -> None:
    page = watched.page
    mission = store(server, {**SHORT, "name": "many members"})
    open_ensembles(page, server, mission["id"])
    set_field(page, "members", "400")
    page.click("#ensemble-start")
    # cancelled while it runs: some members done, most not
    page.wait_for_function(
        f"Number(document.querySelector('{PROGRESS}')?.dataset.done) >= 2", timeout=60_000
    )
    page.click("#ensemble-cancel")
    expect(page.locator("#ensemble-status")).to_have_text("cancelled", timeout=30_000)
    expect(page.locator("#ensemble-cancel")).to_be_disabled()
    items = api(server, "GET", "/ensembles").json()["items"]
    ensemble = next(e for e in items if e["mission_id"] == mission["id"])
    assert ensemble["status"] == "cancelled" and 2 <= ensemble["done"] < 400
    expect(page.locator("#ensemble-progress-text")).to_contain_text(f"{ensemble['done']} / 400")
    page.screenshot(path=str(ARTIFACTS / "ensemble-cancelled.png"))


def mavlink_vehicles(server: Server) -> dict:
    r = api(server, "GET", "/mavlink/vehicles")
    if r.status_code == 404:
        pytest.skip("the server runs without the MAVLink gateway")
    return r.json()


def test_monitor_and_planner_show_the_mavlink_endpoint(watched: Watched, server: Server) -> None:
    page = watched.page
    mission = store(server, {**SHORT, "name": "mavlink endpoint"})
    # the planner opens an endpoint for the saved mission and shows its port
    page.goto(f"{server.url}/#mission={mission['id']}")
    expect(page.locator("#mission-title")).to_contain_text(f"#{mission['id']}")
    page.click("#mavlink-menu summary")
    expect(page.locator(".mavlink-items")).to_contain_text("No endpoint for this mission yet")
    page.click("#mavlink-open")
    port = page.locator(".mavlink-items .mavlink-port")
    expect(port).to_have_count(1)
    opened = [v for v in mavlink_vehicles(server)["items"] if v["mission_id"] == mission["id"]]
    assert len(opened) == 1
    expect(port).to_have_text(f"udp 127.0.0.1:{opened[0]['port']}")
    page.screenshot(path=str(ARTIFACTS / "planner-mavlink.png"))

    # a live run: the monitor shows the vehicle that follows it
    run = api(server, "POST", f"/missions/{mission['id']}/runs", json={"speed": 1}).json()
    try:
        page.goto(f"{server.url}/#run={run['id']}")
        facts = page.locator("#run-mavlink dl.mavlink")
        expect(facts).to_be_visible(timeout=15_000)
        following = [v for v in mavlink_vehicles(server)["items"] if v["run_id"] == run["id"]]
        assert len(following) == 1
        v = following[0]
        expect(facts.locator(".mavlink-port")).to_have_text(f"udp 127.0.0.1:{v['port']}")
        expect(facts).to_have_attribute("data-system-id", str(v["system_id"]))
        expect(facts).to_contain_text("ArduPilot")
        expect(facts).to_contain_text("none connected")
        # a ground station talks to it: the monitor lists it as the API does
        gcs = Gcs(v["port"], target=v["system_id"])
        try:
            gcs.hello()
            peers = next(
                x["peers"] for x in mavlink_vehicles(server)["items"] if x["run_id"] == run["id"]
            )
            assert len(peers) == 1
            expect(facts).to_contain_text(peers[0], timeout=10_000)
        finally:
            gcs.close()
        page.screenshot(path=str(ARTIFACTS / "monitor-mavlink.png"))
    finally:
        api(server, "POST", f"/runs/{run['id']}/stop")


def test_failed_members_are_listed_with_their_error(watched: Watched, server: Server) -> None:
    page = watched.page
    mission = store(server, {**SHORT, "name": "impossible trim"})
    open_ensembles(page, server, mission["id"])
    set_field(page, "members", "3")
    set_field(page, "perturbations.vehicle.mass_kg.std", "1000")  # no hull survives that
    page.click("#ensemble-start")
    expect(page.locator("#ensemble-status")).to_have_text("completed", timeout=60_000)
    items = api(server, "GET", "/ensembles").json()["items"]
    ensemble = next(e for e in items if e["mission_id"] == mission["id"])
    results = api(server, "GET", f"/ensembles/{ensemble['id']}/results").json()["summary"]
    assert ensemble["failed"] == len(results["errors"]) > 0
    expect(page.locator("#ensemble-progress-text")).to_contain_text(f"{ensemble['failed']} failed")
    listed = page.locator(".failed-members li")
    expect(listed).to_have_count(len(results["errors"]))
    first = results["errors"][0]
    expect(listed.first).to_have_text(
        f"member {first['index']} (seed {first['seed']}): {first['error']}"
    )


def test_docking_success_rate_and_attempts(watched: Watched, server: Server) -> None:
    page = watched.page
    mission = store(server, example("zju_dock"))
    open_ensembles(page, server, mission["id"])
    set_field(page, "members", "3")
    set_field(page, "perturbations.start.north_m.std", "5")
    page.click("#ensemble-start")
    expect(page.locator("#ensemble-status")).to_have_text("completed", timeout=60_000)
    items = api(server, "GET", "/ensembles").json()["items"]
    ensemble = next(e for e in items if e["mission_id"] == mission["id"])
    dock = api(server, "GET", f"/ensembles/{ensemble['id']}/results").json()["summary"]["dock"]
    assert dock["members"] == 3
    expect(page.locator('.card .v[data-metric="Dock success"]')).to_have_text(
        f"{dock['success_rate'] * 100:.1f} % of 3"
    )
    attempts = page.locator(".spread-table tr", has_text="Dock attempts")
    expect(attempts).to_contain_text(f"{dock['attempts']['p50']:.1f}")
    page.screenshot(path=str(ARTIFACTS / "ensemble-dock.png"))

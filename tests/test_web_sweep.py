"""The sweeps view of the planner page: headless Chromium against a real ``glidestation serve``
(its Dask cluster), driven as a designer would and checked against the API."""

from __future__ import annotations

import json
import math
import time

import test_web_planner as planner
import yaml
from browser_harness import ARTIFACTS
from playwright.sync_api import Page, expect
from server_harness import Server
from test_web_ensemble import api, painted_pixels
from test_web_planner import Watched

# the planner tests' page, on a server with one SQLite database
databases = planner.databases
watched = planner.watched

PROGRESS = "#sweep-progress"
STATUS = "#sweep-status"
CHART = "#sweep-results figure.xy"

# six steady glides of the HSUG: two buoyancies × three pitches, and a figure of them
SMALL = {
    "schema": "glidestation.sweep/1",
    "name": "small-glides",
    "evaluate": "steady_glide",
    "vehicle": "hsug",
    "grid": {"buoyancy_volume_l": [-1.0, -2.0], "pitch_deg": [-20, -30, -40]},
    "outputs": ["horizontal_speed_mps", "vertical_speed_mps", "glide_angle_deg"],
    "plots": [{"file": "small.png", "x": "pitch_deg", "y": ["horizontal_speed_mps"],
               "series": "buoyancy_volume_l"}],
}  # fmt: skip
# enough 100-minute glides (about a second each) that it is still running when cancelled
LONG = {
    "name": "long-glides",
    "evaluate": "simulate",
    "vehicle": "slocum",
    "fixed": {"duration_s": 6000},
    "grid": {
        "net_buoyancy_kg": [-0.1, -0.15, -0.2, -0.25, -0.3, -0.35, -0.4, -0.45],
        "moving_mass_x_m": [0.0, 0.0025, 0.005, 0.0075, 0.01],
    },
    "outputs": ["speed_mps", "pitch_deg"],
}


def open_sweeps(page: Page, server: Server) -> None:
    page.goto(f"{server.url}/#sweeps")
    expect(page.locator("#sweep-start")).to_be_visible()
    expect(page.locator("#sweep-example option")).to_have_count(3)  # the bundled seed studies


def paste(page: Page, doc: dict | str) -> None:
    text = doc if isinstance(doc, str) else yaml.safe_dump(doc, sort_keys=False)
    page.fill("#sweep-spec", text)


def ours(server: Server, name: str) -> dict:
    items = api(server, "GET", "/sweeps", params={"limit": 500}).json()["items"]
    (sweep,) = [s for s in items if s["name"] == name]
    return sweep


def drawn(page: Page, at_least: int) -> None:
    """The chart's canvas gets painted (it draws once laid out)."""
    deadline = time.monotonic() + 10
    while painted_pixels(page, f"{CHART} canvas") < at_least:
        assert time.monotonic() < deadline, "the chart was not drawn"
        page.wait_for_timeout(50)


def close(shown: str, value: float) -> bool:
    return math.isclose(float(shown), value, rel_tol=1e-4, abs_tol=1e-9)


def test_sweep_from_the_page_progress_table_plot_figures_and_csv(
    watched: Watched, server: Server
) -> None:
    page = watched.page
    open_sweeps(page, server)
    # a seed study loads as the server ships it
    page.select_option("#sweep-example", "hsug_figure8.yaml")
    page.click("#sweep-load")
    assert "name: hsug-figure-8" in page.input_value("#sweep-spec")
    expect(page.locator("#sweep-checked")).to_contain_text("77 points of steady_glide")

    paste(page, SMALL)
    page.click("#sweep-check")
    expect(page.locator("#sweep-checked")).to_contain_text("small-glides: 6 points")
    page.click("#sweep-start")
    expect(page.locator(STATUS)).to_be_visible()
    seen = []
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        seen.append(int(page.locator(PROGRESS).get_attribute("data-done") or 0))
        if page.locator(STATUS).inner_text().lower() == "completed":
            break
        page.wait_for_timeout(100)
    expect(page.locator(STATUS)).to_have_text("completed")
    expect(page.locator(PROGRESS)).to_have_attribute("data-done", "6")
    expect(page.locator("#sweep-progress-text")).to_contain_text("6 / 6 done")
    assert seen == sorted(seen), seen

    sweep = ours(server, "small-glides")
    assert (sweep["status"], sweep["done"], sweep["failed"]) == ("completed", 6, 0)
    assert page.url.endswith(f"#sweeps={sweep['id']}")
    results = api(server, "GET", f"/sweeps/{sweep['id']}/results").json()["results"]

    # the table: a row per point, its parameters and outputs as the API has them
    rows = page.locator("#sweep-table tr[data-index]")
    expect(rows).to_have_count(len(results))
    header = page.locator("#sweep-table tr").first.locator("th").all_inner_texts()
    assert header == ["#", "buoyancy_volume_l", "pitch_deg", *SMALL["outputs"], "error"]
    for r in results:
        cells = page.locator(f'#sweep-table tr[data-index="{r["index"]}"] td').all_inner_texts()
        assert int(cells[0]) == r["index"]
        want = [r["point"]["buoyancy_volume_l"], r["point"]["pitch_deg"]]
        want += [r["outputs"][k] for k in SMALL["outputs"]]
        assert all(close(c, v) for c, v in zip(cells[1:-1], want, strict=True)), (cells, r)
        assert cells[-1] == ""

    # the plot: the spec's figure's axes, a line per buoyancy; another output on request
    chart = page.locator(CHART)
    expect(chart).to_have_attribute("data-plot", "horizontal_speed_mps against pitch_deg")
    expect(chart).to_have_attribute("data-points", "6")
    expect(chart.locator(".legend span")).to_have_count(2)
    drawn(page, 500)
    page.select_option("#sweep-y", "glide_angle_deg")
    page.select_option("#sweep-series", "")
    expect(chart).to_have_attribute("data-plot", "glide_angle_deg against pitch_deg")
    expect(chart.locator(".legend span")).to_have_count(0)
    drawn(page, 300)

    # the spec's PNG figure, drawn by the server
    img = page.locator('.sweep-figure img[data-file="small.png"]')
    expect(img).to_be_visible()
    page.wait_for_function(
        "document.querySelector('.sweep-figure img')?.naturalWidth > 100", timeout=15_000
    )
    expect(page.locator(f'#sweep-history tr[data-sweep="{sweep["id"]}"]')).to_contain_text(
        "completed"
    )
    page.select_option("#sweep-y", "horizontal_speed_mps")
    page.select_option("#sweep-series", "buoyancy_volume_l")
    page.screenshot(path=str(ARTIFACTS / "sweep-done.png"), full_page=True)

    with page.expect_download() as caught:
        page.click('a[data-file="results.csv"]')
    lines = caught.value.path().read_text().strip().splitlines()
    assert len(lines) == 7 and lines[0].startswith("index,buoyancy_volume_l,pitch_deg")

    # reopened from its address, and from the list of stored sweeps, with its spec in the box
    page.reload()
    expect(page.locator(STATUS)).to_have_text("completed")
    expect(rows).to_have_count(6)
    expect(page.locator("#sweep-checked")).to_contain_text(f"sweep {sweep['id']} was started")
    assert json.loads(page.input_value("#sweep-spec")) == SMALL
    page.goto(f"{server.url}/#sweeps")
    page.fill("#sweep-spec", "")
    page.click(f'#sweep-history tr[data-sweep="{sweep["id"]}"] button')
    expect(page.locator(STATUS)).to_have_text("completed")
    expect(rows).to_have_count(6)
    expect(page.locator("#sweep-spec")).not_to_have_value("")
    assert json.loads(page.input_value("#sweep-spec")) == SMALL
    page.click("#sweep-check")  # as it was started: it checks again
    expect(page.locator("#sweep-checked")).to_contain_text("small-glides: 6 points")
    assert watched.errors == []


def test_cancel_a_longer_sweep(watched: Watched, server: Server) -> None:
    page = watched.page
    open_sweeps(page, server)
    asked: list[str] = []  # the results calls: all once, then only what is new
    page.on("request", lambda r: asked.append(r.url) if "/results" in r.url else None)
    paste(page, LONG)
    page.click("#sweep-start")
    page.wait_for_function(
        f"Number(document.querySelector('{PROGRESS}')?.dataset.done) >= 1", timeout=60_000
    )
    page.click("#sweep-cancel")
    expect(page.locator(STATUS)).to_have_text("cancelled", timeout=30_000)
    expect(page.locator("#sweep-cancel")).to_be_disabled()
    sweep = ours(server, "long-glides")
    assert sweep["status"] == "cancelled" and 1 <= sweep["done"] < 40, sweep
    expect(page.locator("#sweep-progress-text")).to_contain_text(f"{sweep['done']} / 40")
    results = api(server, "GET", f"/sweeps/{sweep['id']}/results").json()["results"]
    expect(page.locator("#sweep-table tr[data-index]")).to_have_count(len(results))
    shown = page.locator("#sweep-table tr[data-index]").evaluate_all(
        "rows => rows.map(r => Number(r.dataset.index))"
    )
    assert shown == [r["index"] for r in results]  # by index, each once
    assert len(asked) >= 2 and "since=" not in asked[0], asked
    assert all("since=" in url for url in asked[1:]), asked
    page.screenshot(path=str(ARTIFACTS / "sweep-cancelled.png"))


def test_bad_spec_shows_the_issue_and_keeps_the_text(watched: Watched, server: Server) -> None:
    page = watched.page
    open_sweeps(page, server)
    before = api(server, "GET", "/sweeps").json()["total"]
    issues = page.locator("#sweep-issues li")

    bad_vehicle = yaml.safe_dump({**SMALL, "name": "bad-vehicle", "vehicle": "hsug-mk9"})
    paste(page, bad_vehicle)
    page.click("#sweep-start")
    expect(issues).to_have_count(1)
    expect(issues.first).to_have_attribute("data-path", "vehicle")
    expect(issues.first).to_contain_text("vehicle: no such vehicle")
    expect(issues.first).to_contain_text("(got hsug-mk9)")
    expect(page.locator('#sweep-form [data-path="spec"]')).to_have_class("field has-error")
    assert page.input_value("#sweep-spec") == bad_vehicle  # nothing lost
    page.screenshot(path=str(ARTIFACTS / "sweep-errors.png"))

    paste(page, {**SMALL, "outputs": ["speed_mps", "turn_radius_m"]})
    page.click("#sweep-start")
    expect(issues.first).to_have_attribute("data-path", "outputs[1]")
    expect(issues.first).to_contain_text("output 'turn_radius_m'")
    expect(issues.first).to_contain_text("(got turn_radius_m)")
    paste(page, "name: broken\nevaluate: [steady_glide\n")
    page.click("#sweep-check")
    expect(issues.first).to_contain_text("not valid YAML/JSON")
    expect(issues.first).to_contain_text("line")
    assert api(server, "GET", "/sweeps").json()["total"] == before

    # fixed, it starts, and the issues go
    one_point = {"pitch_deg": [-25], "buoyancy_volume_l": [-1.5]}
    paste(page, {**SMALL, "name": "fixed-glides", "grid": one_point})
    page.click("#sweep-start")
    expect(page.locator(STATUS)).to_have_text("completed", timeout=60_000)
    expect(issues).to_have_count(0)
    assert ours(server, "fixed-glides")["done"] == 1


def test_the_top_bar_fits_with_its_title_at_narrow_widths(watched: Watched, server: Server) -> None:
    page = watched.page
    open_sweeps(page, server)
    for width in (1280, 1024):
        page.set_viewport_size({"width": width, "height": 720})
        page.click("#show-planner")
        expect(page.locator("#mission-title")).to_contain_text("New mission")
        fit = page.evaluate("""() => {
            const bar = document.querySelector('.topbar');
            const title = document.querySelector('#mission-title');
            const buttons = [...bar.querySelectorAll('button, summary, select')]
                .filter(b => b.checkVisibility());
            return {
                barOverflow: bar.scrollWidth - bar.clientWidth,
                titleClipped: title.scrollWidth - title.clientWidth,
                outside: buttons.filter(b => { const r = b.getBoundingClientRect();
                    return r.right > innerWidth || r.bottom > bar.getBoundingClientRect().bottom; })
                    .map(b => b.textContent.trim()),
                mainBottom: document.querySelector('#planner').getBoundingClientRect().bottom,
            };
        }""")  # fmt: skip
        assert fit["barOverflow"] <= 0 and fit["outside"] == [], (width, fit)
        assert fit["titleClipped"] <= 1, (width, fit)  # "New mission · not saved" in full
        assert fit["mainBottom"] <= 720, (width, fit)  # the view below fills the rest, no more
        page.screenshot(path=str(ARTIFACTS / f"topbar-{width}.png"), clip={
            "x": 0, "y": 0, "width": width, "height": 100})  # fmt: skip
    assert watched.errors == []

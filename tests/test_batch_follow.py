"""Following ensembles and sweeps cheaply, as the web page does, through a real server: the
members finished since a cursor, results without the corridors, the bundled sweep specs and a
spec checked without starting it."""

from __future__ import annotations

import time

import httpx
import pytest
import yaml
from server_harness import EXAMPLES, assert_problem, auth
from test_ensemble import SHORT

from missions.ensemble import CORRIDORS, aggregate
from missions.sweep import parse_sweep, sweep_points
from server.batch_jobs import RunningResults
from server.client import ApiError, GlideStation

MEMBERS = 12
SPREAD = {"start": {"heading_deg": {"dist": "normal", "std": 15}}}


def _finished(http: httpx.Client, path: str) -> bool:
    return http.get(path).json()["status"] not in ("queued", "running")


def test_members_since_a_cursor_come_once_each_while_it_runs(http: httpx.Client) -> None:
    body = {"mission": SHORT, "members": MEMBERS, "perturbations": SPREAD}
    r = http.post("/ensembles", json=body, headers=auth())
    assert r.status_code == 201, r.text
    eid = r.json()["id"]
    cursor, seen, calls = 0, [], 0
    deadline = time.monotonic() + 120
    while True:
        ended = _finished(http, f"/ensembles/{eid}")  # before the page: nothing after it is lost
        page = http.get(f"/ensembles/{eid}/members", params={"since": cursor, "limit": 5}).json()
        calls += 1
        assert len(page["items"]) <= 5 and page["cursor"] >= cursor
        seen += [m["index"] for m in page["items"]]
        cursor = page["cursor"]
        if ended and not page["items"]:
            break
        assert time.monotonic() < deadline
        time.sleep(0.05)
    assert sorted(seen) == list(range(MEMBERS)), seen  # every member, none twice
    assert page["total"] == MEMBERS and calls > 3

    # the cursor stays put at the end; earlier cursors give the members after them
    again = http.get(f"/ensembles/{eid}/members", params={"since": cursor}).json()
    assert (again["items"], again["cursor"]) == ([], cursor)
    everything = http.get(f"/ensembles/{eid}/members", params={"since": 0, "limit": 500}).json()
    assert sorted(m["index"] for m in everything["items"]) == list(range(MEMBERS))
    assert everything["cursor"] == cursor
    # without tracks the members are the same less their tracks
    light = http.get(f"/ensembles/{eid}/members",
                     params={"since": 0, "limit": 500, "track": False}).json()  # fmt: skip
    by_index = {m["index"]: m for m in everything["items"]}
    for m in light["items"]:
        full = by_index[m["index"]]
        assert "track" in full and "track" not in m
        assert m == {k: v for k, v in full.items() if k != "track"}
    # by index, as before, without a cursor
    paged = http.get(f"/ensembles/{eid}/members", params={"limit": 4, "offset": 4}).json()
    assert [m["index"] for m in paged["items"]] == [4, 5, 6, 7] and paged["cursor"] is None
    assert_problem(http.get(f"/ensembles/{eid}/members", params={"since": -1}), 422)

    # results without the corridors: the same numbers, a fraction of the size
    full = http.get(f"/ensembles/{eid}/results")
    light = http.get(f"/ensembles/{eid}/results", params={"corridors": False})
    summary, small = full.json()["summary"], light.json()["summary"]
    assert set(CORRIDORS) <= set(summary) and not set(CORRIDORS) & set(small)
    assert small == {k: v for k, v in summary.items() if k not in CORRIDORS}
    assert len(light.content) < len(full.content) / 3


def test_aggregate_without_corridors_is_the_aggregate_less_them(http: httpx.Client) -> None:
    items = http.get("/ensembles", params={"limit": 1}).json()["items"]
    members = http.get(f"/ensembles/{items[0]['id']}/members", params={"limit": 500}).json()
    full = aggregate(members["items"])
    assert aggregate(members["items"], corridors=False) == {
        k: v for k, v in full.items() if k not in CORRIDORS
    }


def test_a_running_summary_aggregates_again_only_when_a_member_arrives(
    http: httpx.Client,
) -> None:
    items = http.get("/ensembles", params={"limit": 1}).json()["items"]
    members = http.get(f"/ensembles/{items[0]['id']}/members", params={"limit": 500}).json()
    members = members["items"]
    running = RunningResults()
    for m in members[:-1]:
        running.add(m)
    first = running.summary()
    assert first == aggregate(members[:-1])
    assert running.summary() is first  # kept while no member arrives
    assert running.summary(corridors=False) == aggregate(members[:-1], corridors=False)
    running.add(members[-1])
    assert running.summary(corridors=False) == aggregate(members, corridors=False)
    again = running.summary()
    assert again is not first and again == aggregate(members)


def test_sweep_examples_are_the_bundled_specs(http: httpx.Client) -> None:
    items = http.get("/sweeps/examples").json()["items"]
    files = sorted(p.name for p in (EXAMPLES / "sweeps").glob("*.yaml"))
    assert [x["file"] for x in items] == files
    for x in items:
        text = (EXAMPLES / "sweeps" / x["file"]).read_text()
        spec = parse_sweep(yaml.safe_load(text))
        assert x["text"] == text and x["spec"] == yaml.safe_load(text)
        assert (x["name"], x["evaluate"]) == (spec.name, spec.evaluate)
        assert x["points"] == len(sweep_points(spec))
        assert x["parameters"] == list(spec.grid) and x["figures"] == [p.file for p in spec.plots]
        checked = http.post(
            "/sweeps/check", content=text, headers={"Content-Type": "application/yaml"}
        )
        assert checked.status_code == 200, checked.text
        assert checked.json() == {k: v for k, v in x.items() if k not in ("file", "text")}


def test_check_starts_nothing_and_names_the_field(http: httpx.Client) -> None:
    before = http.get("/sweeps").json()["total"]
    spec = {"name": "checked", "evaluate": "steady_glide", "vehicle": "hsug",
            "grid": {"pitch_deg": [-20, -30], "net_buoyancy_kg": [-1.0]},
            "outputs": ["speed_mps"]}  # fmt: skip
    ok = http.post("/sweeps/check", json=spec)  # JSON is YAML too
    assert ok.status_code == 200, ok.text
    assert (ok.json()["points"], ok.json()["spec"]) == (2, spec)

    def issue(body: bytes) -> dict:
        problem = assert_problem(http.post("/sweeps/check", content=body), 422)
        (found,) = problem["issues"]
        return found

    bad = issue(yaml.safe_dump({**spec, "vehicle": "hsug-mk9"}).encode())
    assert (bad["path"], bad["value"]) == ("vehicle", "hsug-mk9")
    assert "no such vehicle" in bad["reason"]
    bad = issue(yaml.safe_dump({**spec, "outputs": ["turn_radius_m"]}).encode())
    assert (bad["path"], bad["value"]) == ("outputs[0]", "turn_radius_m")
    assert "output 'turn_radius_m'" in bad["reason"]
    bad = issue(b"name: x\nevaluate: [steady_glide\n")
    assert bad["path"] == "(file)" and "line 2" in bad["reason"]
    bad = issue(b"grid: &g {pitch_deg: [-20]}\npoints: [*g]\n")  # aliases can blow up
    assert "aliases (*name) are not accepted" in bad["reason"]
    bad = issue(b'{"name": "\\ud800"}')
    assert "lone surrogate" in bad["reason"]
    bad = issue(b"[" * 5000)
    assert "nested too deeply" in bad["reason"]
    bad = issue(b"- just\n- a list\n")
    assert "a sweep spec is a mapping" in bad["reason"]
    assert (
        "not UTF-8"
        in assert_problem(http.post("/sweeps/check", content=b"\xff\xfe"), 422)["detail"]
    )
    assert http.get("/sweeps").json()["total"] == before  # checking starts nothing


def test_a_sweep_lists_its_parameters_outputs_and_figures(http: httpx.Client) -> None:
    text = (EXAMPLES / "sweeps" / "hsug_spiral_radius.yaml").read_text()
    spec = yaml.safe_load(text)
    spec["grid"]["moving_mass_roll_deg"] = [10, 20]
    spec["grid"]["net_buoyancy_kg"] = [-1.025]
    r = http.post("/sweeps", json={"spec": spec}, headers=auth())
    assert r.status_code == 201, r.text
    sweep = r.json()
    assert sweep["parameters"] == ["net_buoyancy_kg", "moving_mass_roll_deg"]
    assert sweep["outputs"] == spec["outputs"] and sweep["plots"] == spec["plots"]
    deadline = time.monotonic() + 60
    while not _finished(http, f"/sweeps/{sweep['id']}"):
        assert time.monotonic() < deadline
        time.sleep(0.1)
    listed = http.get("/sweeps", params={"limit": 500}).json()["items"]
    assert next(s for s in listed if s["id"] == sweep["id"])["parameters"] == sweep["parameters"]


def test_sweep_results_since_a_cursor_and_its_spec(http: httpx.Client) -> None:
    spec = {"name": "followed", "evaluate": "simulate", "vehicle": "slocum",
            "fixed": {"duration_s": 1500},
            "grid": {"net_buoyancy_kg": [-0.1, -0.2, -0.3, -0.4], "moving_mass_x_m": [0.0, 0.005]},
            "outputs": ["speed_mps", "pitch_deg"]}  # fmt: skip
    r = http.post("/sweeps", json={"spec": spec}, headers=auth())
    assert r.status_code == 201, r.text
    sid = r.json()["id"]
    path = f"/sweeps/{sid}/results"
    cursor, seen, deadline = 0, [], time.monotonic() + 120
    while True:
        ended = _finished(http, f"/sweeps/{sid}")  # before the page: nothing after it is lost
        page = http.get(path, params={"since": cursor, "limit": 3}).json()
        assert len(page["results"]) <= 3 and page["cursor"] == cursor + len(page["results"])
        assert page["cursor"] <= page["total"] == page["sweep"]["done"]
        seen += [p["index"] for p in page["results"]]
        cursor = page["cursor"]
        if ended and cursor == page["total"]:
            break
        assert time.monotonic() < deadline
        time.sleep(0.05)
    assert sorted(seen) == list(range(8)), seen  # every point, none twice

    # the cursor stays put at the end; from 0 the same points; without it all, by index
    again = http.get(path, params={"since": cursor}).json()
    assert (again["results"], again["cursor"]) == ([], cursor)
    everything = http.get(path, params={"since": 0}).json()
    assert [p["index"] for p in everything["results"]] == seen
    whole = http.get(path).json()
    assert [p["index"] for p in whole["results"]] == list(range(8))
    assert (whole["total"], whole["cursor"]) == (8, 8)
    assert sorted(everything["results"], key=lambda p: p["index"]) == whole["results"]
    assert_problem(http.get(path, params={"since": -1}), 422)
    assert_problem(http.get(path, params={"since": 0, "limit": 0}), 422)

    # the spec as it was sent, ready to check or start again
    assert http.get(f"/sweeps/{sid}/spec").json() == spec
    assert http.post("/sweeps/check", json=spec).json()["points"] == 8
    assert_problem(http.get("/sweeps/999999/spec"), 404)


def test_the_client_checks_and_follows_sweeps_and_ensembles(gs: GlideStation) -> None:
    examples = gs.sweep_examples()
    assert [x["file"] for x in examples] == sorted(
        p.name for p in (EXAMPLES / "sweeps").glob("*.yaml")
    )
    checked = gs.check_sweep(examples[0]["text"])  # YAML text
    assert checked["points"] == examples[0]["points"] and checked["spec"] == examples[0]["spec"]
    assert gs.check_sweep(examples[0]["spec"]) == checked  # a document
    with pytest.raises(ApiError) as refused:
        gs.check_sweep({**examples[0]["spec"], "vehicle": "hsug-mk9"})
    assert refused.value.status == 422 and refused.value.issues[0]["path"] == "vehicle"

    spec = {"name": "client-glides", "evaluate": "steady_glide", "vehicle": "hsug",
            "grid": {"pitch_deg": [-20, -30, -40]}, "outputs": ["speed_mps"]}  # fmt: skip
    sweep = gs.start_sweep(spec)
    assert gs.wait_for_batch("sweeps", sweep["id"], timeout=60)["status"] == "completed"
    whole = gs.sweep_results(sweep["id"])
    assert [p["index"] for p in whole["results"]] == [0, 1, 2] and whole["cursor"] == 3
    first = gs.sweep_results(sweep["id"], since=0, limit=2)
    rest = gs.sweep_results(sweep["id"], since=first["cursor"])
    assert (len(first["results"]), first["cursor"], rest["cursor"]) == (2, 2, 3)
    got = sorted(first["results"] + rest["results"], key=lambda p: p["index"])
    assert got == whole["results"]
    assert gs.sweep_spec(sweep["id"]) == spec

    job = gs.start_ensemble(3, mission=SHORT, perturbations=SPREAD)
    assert gs.wait_for_batch("ensembles", job["id"], timeout=90)["status"] == "completed"
    new = gs.ensemble_members(job["id"], since=0, track=False)
    assert sorted(m["index"] for m in new["items"]) == [0, 1, 2]
    assert all("track" not in m for m in new["items"])
    assert gs.ensemble_members(job["id"], since=new["cursor"])["items"] == []
    paged = gs.ensemble_members(job["id"], limit=2, offset=1)
    assert [m["index"] for m in paged["items"]] == [1, 2] and "track" in paged["items"][0]

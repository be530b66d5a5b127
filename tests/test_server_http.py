"""The service over real HTTP: ``python -m server.cli serve`` as a subprocess, httpx as client.

Covers every endpoint, the revision conflict, validation issues with their paths, planning,
the QGC/WPL round trip, problem details, refusals without the token (every mutating endpoint
listed by the server's own OpenAPI document) and data surviving a SIGKILL.
"""

from __future__ import annotations

import copy
import json
import re
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
from server_harness import (
    BODY_LIMIT,
    EXAMPLES,
    Databases,
    Server,
    assert_problem,
    auth,
    example,
)

import sim_core
from missions.validation import parse_mission
from server.client import ApiError, GlideStation
from server.db.engine import head_revision

# POSTs that compute and store nothing: open like reads
CALCULATORS = {
    "/api/v1/missions/validate",
    "/api/v1/missions/{mission_id}/validate",
    "/api/v1/missions/{mission_id}/plan",
    "/api/v1/missions/plan",
    "/api/v1/vehicles/{name}/steady-glide",
    "/api/v1/vehicles/{name}/steady-spiral",
    "/api/v1/sweeps/check",
}


def custom_slocum(name: str = "slocum_heavy") -> dict:
    doc = copy.deepcopy(sim_core.vehicle.read_vehicle_document("slocum"))
    doc["name"] = name
    doc["title"] = "Slocum with more drag"
    doc["hydrodynamics"]["coefficients"]["K_D0"] = {"value": 3.0, "source": "estimated: test"}
    return doc


# service --------------------------------------------------------------------------------------
def test_health_and_version(gs: GlideStation) -> None:
    assert gs.health() == {"status": "ok", "database": "ok"}
    v = gs.version()
    assert v["api"] == "v1" and v["mission_schema"] == "glidestation.mission/1"
    assert v["database_revision"] == head_revision()


# vehicles -------------------------------------------------------------------------------------
def test_presets_listed_with_parameters_and_provenance(gs: GlideStation) -> None:
    listed = {v["name"]: v for v in gs.vehicles()}
    assert set(sim_core.list_vehicles()) <= listed.keys()
    assert listed["slocum"]["kind"] == "preset"
    slocum = gs.vehicle("slocum")
    mass = slocum["spec"]["hull"]["mass_kg"]
    assert mass["value"] == 40.0 and "graver2005" in mass["source"]
    assert slocum["actuators"] == sim_core.load_vehicle("slocum").command_names


def test_custom_vehicle_lifecycle(gs: GlideStation, http: httpx.Client) -> None:
    created = gs.create_vehicle(custom_slocum())
    assert created["kind"] == "custom" and created["revision"] == 1
    assert created["spec"]["hydrodynamics"]["coefficients"]["K_D0"]["value"] == 3.0
    assert "slocum_heavy" in {v["name"] for v in gs.vehicles()}
    assert_problem(http.post("/vehicles", json=custom_slocum(), headers=auth()), 409)

    updated = gs.update_vehicle("slocum_heavy", {**custom_slocum(), "title": "v2"}, revision=1)
    assert updated["revision"] == 2 and updated["title"] == "v2"
    stale = {"revision": 1, "vehicle": custom_slocum()}
    body = assert_problem(http.put("/vehicles/slocum_heavy", json=stale, headers=auth()), 409)
    assert body["current_revision"] == 2

    # the steady solver flies the custom vehicle: more drag, same pitch and buoyancy → slower
    glide = gs.steady_glide("slocum_heavy", pitch_deg=-20, net_buoyancy_kg=-0.1)
    preset = gs.steady_glide("slocum", pitch_deg=-20, net_buoyancy_kg=-0.1)
    assert glide["pitch_deg"] == pytest.approx(-20)
    assert glide["speed_mps"] < preset["speed_mps"]

    gs.delete_vehicle("slocum_heavy")
    assert_problem(http.get("/vehicles/slocum_heavy"), 404)


def test_custom_vehicle_extending_a_preset(gs: GlideStation, http: httpx.Client) -> None:
    v = gs.create_vehicle({"extends": "thauv-90", "name": "thauv_wide", "title": "wide"})
    assert v["spec"]["control_surfaces"] == gs.vehicle("thauv-90")["spec"]["control_surfaces"]
    bad = {"extends": "/etc/passwd", "name": "sneaky"}
    body = assert_problem(http.post("/vehicles", json=bad, headers=auth()), 422)
    assert body["issues"][0]["path"] == "extends"
    gs.delete_vehicle("thauv_wide")


def test_invalid_vehicle_names_the_field(http: httpx.Client) -> None:
    doc = custom_slocum("broken")
    doc["hull"]["mass_kg"]["value"] = -1.0
    body = assert_problem(http.post("/vehicles", json=doc, headers=auth()), 422)
    assert body["issues"][0]["path"] == "hull.mass_kg.value"
    assert body["issues"][0]["value"] == -1.0
    preset_name = custom_slocum("slocum")
    assert_problem(http.post("/vehicles", json=preset_name, headers=auth()), 409)
    put = {"revision": 1, "vehicle": custom_slocum("slocum")}
    assert_problem(http.put("/vehicles/slocum", json=put, headers=auth()), 409)
    assert_problem(http.delete("/vehicles/slocum", headers=auth()), 409)


def test_steady_glide_and_spiral_keys_match_the_cli(gs: GlideStation, http: httpx.Client) -> None:
    a = gs.steady_glide("slocum", glide_angle_deg=-30, speed_mps=0.35, water_density_kgm3=1025)
    b = gs.steady_glide(
        "slocum",
        net_buoyancy_kg=a["net_buoyancy_kg"],
        moving_mass_x_m=a["moving_mass_x_m"],
        water_density_kgm3=1025,
    )
    assert b["speed_mps"] == pytest.approx(0.35, rel=1e-6)
    assert b["glide_angle_deg"] == pytest.approx(-30, abs=1e-6)
    s = gs.steady_spiral(
        "slocum", net_buoyancy_kg=-0.1, moving_mass_x_m=0.02, moving_mass_roll_deg=25
    )
    assert {"roll_deg", "turn_rate_dps", "turn_radius_m"} <= s.keys()
    body = assert_problem(
        http.post("/vehicles/slocum/steady-glide", json={"pitch_deg": 20, "net_buoyancy_kg": -0.1}),
        422,
    )
    assert body["issues"][0]["path"] == "pitch_deg"
    assert_problem(http.post("/vehicles/slocum/steady-glide", json={"speed_mps": 0.3}), 422)
    givens = {"pitch_deg": -20, "net_buoyancy_kg": -0.1}
    assert_problem(http.post("/vehicles/nosuch/steady-glide", json=givens), 404)


# missions -------------------------------------------------------------------------------------
def test_mission_crud_and_paging(gs: GlideStation, http: httpx.Client) -> None:
    doc = example("slocum_route")
    m = gs.create_mission(doc)
    assert m["revision"] == 1 and m["name"] == doc["name"] and m["vehicle"] == "slocum"
    assert gs.mission(m["id"])["mission"]["behaviours"][0]["waypoints"][0]["north_m"] == 3000

    renamed = gs.update_mission(m["id"], {**doc, "name": "Route B"}, revision=1)
    assert renamed["revision"] == 2 and renamed["name"] == "Route B"
    assert renamed["updated_at"] > renamed["created_at"]
    with pytest.raises(ApiError) as conflict:
        gs.update_mission(m["id"], {**doc, "name": "Route C"}, revision=1)
    assert conflict.value.status == 409 and conflict.value.problem["current_revision"] == 2
    assert gs.mission(m["id"])["name"] == "Route B"

    ids = [gs.create_mission({**doc, "name": f"page {i}"})["id"] for i in range(3)]
    total = gs.missions(limit=1)["total"]
    page = gs.missions(limit=2, offset=total - 3)
    assert [x["id"] for x in page["items"]] == ids[:2] and page["total"] == total
    assert_problem(http.get("/missions", params={"limit": 0}), 422)
    assert_problem(http.get("/missions", params={"limit": 501}), 422)

    for i in [m["id"], *ids]:
        gs.delete_mission(i)
    assert_problem(http.get(f"/missions/{m['id']}"), 404)
    assert_problem(http.delete(f"/missions/{m['id']}", headers=auth()), 404)
    stale = {"revision": 2, "mission": doc}
    assert_problem(http.put(f"/missions/{m['id']}", json=stale, headers=auth()), 404)


def test_schema_errors_are_422_with_paths(http: httpx.Client) -> None:
    doc = example("slocum_route")
    doc["behaviours"][0]["profile"]["bottom_depth_m"] = 2  # above the 5 m top
    doc["origin"]["lat_deg"] = 95
    body = assert_problem(http.post("/missions", json=doc, headers=auth()), 422)
    paths = {i["path"] for i in body["issues"]}
    assert {"origin.lat_deg", "behaviours[0].profile.bottom_depth_m"} <= paths
    assert body["type"] == "urn:glidestation:problem:invalid-mission"
    not_json = http.post(
        "/missions", content=b"{oops", headers={**auth(), "Content-Type": "application/json"}
    )
    assert assert_problem(not_json, 422)["issues"][0]["path"] == "(body)"
    # a vehicle is a name the server has, never a path on it
    body = assert_problem(
        http.post(
            "/missions", json={**example("slocum_route"), "vehicle": "/etc/passwd"}, headers=auth()
        ),
        422,
    )
    assert body["issues"][0] == {**body["issues"][0], "path": "vehicle", "value": "/etc/passwd"}


def test_validate_against_vehicle_and_battery(gs: GlideStation, http: httpx.Client) -> None:
    ok = gs.validate(example("slocum_route"))
    assert ok["valid"] is True and ok["vehicle"] == "slocum" and ok["duration_s"] > 0

    too_deep = {**example("slocum_route"), "safety": {"max_depth_m": 500}}
    m = gs.create_mission(too_deep)  # stored: the schema holds; the vehicle does not
    body = assert_problem(http.post(f"/missions/{m['id']}/validate"), 422)
    assert body["issues"][0]["path"] == "safety.max_depth_m"
    assert body["issues"][0]["value"] == 500

    hungry = example("slocum_route")
    hungry["behaviours"][0]["waypoints"] = [{"north_m": 900_000, "east_m": 0}]
    body = assert_problem(http.post("/missions/validate", json=hungry), 422)
    assert [i["path"] for i in body["issues"]] == ["battery"]
    gs.delete_mission(m["id"])


def test_validate_and_plan_with_a_custom_vehicle(gs: GlideStation, http: httpx.Client) -> None:
    gs.create_vehicle(custom_slocum("slocum_for_plan"))
    m = gs.create_mission({**example("slocum_route"), "vehicle": "slocum_for_plan"})
    assert gs.validate_mission(m["id"])["vehicle"] == "slocum_for_plan"
    assert gs.plan_mission(m["id"])["vehicle"] == "slocum_for_plan"
    gs.delete_vehicle("slocum_for_plan")
    body = assert_problem(http.post(f"/missions/{m['id']}/validate"), 422)
    assert body["issues"][0]["path"] == "vehicle"
    gs.delete_mission(m["id"])


def test_plan_is_the_planners(gs: GlideStation) -> None:
    from missions.planner import plan_file

    m = gs.create_mission(example("slocum_route"))
    plan = gs.plan_mission(m["id"])
    expected = plan_file(EXAMPLES / "slocum_route.yaml")
    assert plan["fits"] is True and plan["yos"] == expected["yos"] == 17
    assert plan["duration_s"] == pytest.approx(expected["duration_s"])
    assert len(plan["waypoints"]) == 3 and all(w["eta_s"] > 0 for w in plan["waypoints"])
    gs.delete_mission(m["id"])


@pytest.mark.parametrize("fmt", ["qgc-plan", "wpl", "json"])
def test_export_import_round_trip(gs: GlideStation, http: httpx.Client, fmt: str) -> None:
    doc = example("slocum_route")
    doc.pop("environment")  # not carried by the QGC formats
    m = gs.create_mission(doc)
    r = http.get(f"/missions/{m['id']}/export", params={"format": fmt})
    assert r.status_code == 200 and "attachment" in r.headers["content-disposition"]
    if fmt == "wpl":
        assert r.text.startswith("QGC WPL 110\n")
    elif fmt == "qgc-plan":
        assert json.loads(r.text)["fileType"] == "Plan"
    back = gs.import_mission(r.text, fmt, vehicle="slocum", name=doc["name"])
    assert back["id"] != m["id"] and back["vehicle"] == "slocum"
    original = parse_mission(gs.mission(m["id"])["mission"])
    imported = parse_mission(back["mission"])
    assert imported.behaviours[0].profile == original.behaviours[0].profile
    assert imported.surfacing == original.surfacing and imported.safety == original.safety
    assert gs.plan_mission(back["id"])["yos"] == gs.plan_mission(m["id"])["yos"]
    for i in (m["id"], back["id"]):
        gs.delete_mission(i)


def test_import_errors(http: httpx.Client) -> None:
    body = assert_problem(
        http.post(
            "/missions/import",
            params={"format": "wpl", "vehicle": "slocum"},
            content=b"not a waypoint file\n",
            headers=auth(),
        ),
        422,
    )
    assert body["issues"][0]["path"] == "line 1"
    no_vehicle = http.post(
        "/missions/import", params={"format": "qgc-plan"}, content=b"{}", headers=auth()
    )
    assert assert_problem(no_vehicle, 422)["issues"][0]["path"] == "query.vehicle"
    bad_format = http.post(
        "/missions/import", params={"format": "kml"}, content=b"", headers=auth()
    )
    assert assert_problem(bad_format, 422)["issues"][0]["path"] == "query.format"


# errors and auth ------------------------------------------------------------------------------
def test_problem_details_for_404_405_413(http: httpx.Client) -> None:
    assert assert_problem(http.get("/nowhere"), 404)["type"] == "about:blank"
    assert assert_problem(http.get("/missions/999999"), 404)["detail"] == "no mission 999999"
    assert_problem(http.patch("/missions"), 405)
    assert_problem(http.delete("/health"), 405)
    big = {"name": "x" * (BODY_LIMIT + 10)}
    body = assert_problem(http.post("/missions", json=big, headers=auth()), 413)
    assert body["type"] == "urn:glidestation:problem:body-too-large"

    def chunks() -> Iterator[bytes]:  # no Content-Length: counted as it streams
        for _ in range(BODY_LIMIT // 10_000 + 2):
            yield b" " * 10_000

    streamed = http.post(
        "/missions", content=chunks(), headers={**auth(), "Content-Type": "application/json"}
    )
    assert_problem(streamed, 413)


def _mutating(openapi: dict) -> list[tuple[str, str]]:
    return [
        (method.upper(), path)
        for path, ops in openapi["paths"].items()
        for method in ops
        if method in ("post", "put", "patch", "delete") and path not in CALCULATORS
    ]


def test_every_mutating_endpoint_refuses_a_missing_or_wrong_token(http: httpx.Client) -> None:
    openapi = http.get("/openapi.json").json()
    endpoints = _mutating(openapi)
    # at least vehicles: POST PUT DELETE; missions: + import; runs: start pause resume speed stop
    assert len(endpoints) >= 12 and ("POST", "/api/v1/runs/{run_id}/stop") in endpoints
    before = http.get("/missions").json()["total"], len(http.get("/vehicles").json()["vehicles"])
    body = {"revision": 1, "mission": example("slocum_route"), "vehicle": custom_slocum()}
    for method, path in endpoints:
        url = re.sub(
            r"\{\w+\}", "1", path.removeprefix("/api/v1").replace("{name}", "slocum_heavy")
        )
        for headers in ({}, auth("wrong-token-0123456789"), {"Authorization": "Basic abc"}):
            r = http.request(method, url, json=body, params={"format": "json"}, headers=headers)
            problem = assert_problem(r, 401)
            assert problem["type"] == "urn:glidestation:problem:unauthorized", (method, url)
            assert r.headers["www-authenticate"].startswith("Bearer")
    after = http.get("/missions").json()["total"], len(http.get("/vehicles").json()["vehicles"])
    assert after == before
    for path in CALCULATORS:  # listed in the API as they are here
        assert path in openapi["paths"]


def test_data_survives_sigkill(tmp_path: Path, databases: Databases) -> None:
    """First start generates and prints the token once; a SIGKILLed server loses nothing."""
    s = Server(tmp_path / "data", token=None, database_url=databases.url())
    s.start()
    try:
        token_file = s.data_dir / "token"
        token = token_file.read_text().strip()
        assert oct(token_file.stat().st_mode & 0o777) == "0o600"
        s.token = token
        with s.client() as gs:
            v = gs.create_vehicle(custom_slocum("slocum_kept"))
            m = gs.create_mission({**example("slocum_route"), "vehicle": "slocum_kept"})
            m = gs.update_mission(m["id"], {**m["mission"], "name": "kept"}, revision=1)
        first_log = s.log
        s.kill()  # no shutdown: only what was committed is there
        s.start()
        assert first_log.read_text().count(token) == 1
        assert token not in s.log.read_text()
        with s.client() as gs:
            again = gs.mission(m["id"])
            assert again["name"] == "kept" and again["revision"] == 2
            assert again["mission"] == m["mission"]
            assert gs.vehicle("slocum_kept")["spec"] == v["spec"]
            assert gs.validate_mission(m["id"])["vehicle"] == "slocum_kept"
    finally:
        s.kill()

"""Environments over real HTTP: bundled sites, stored environments, CSV/NetCDF uploads, and
missions that name an environment (copied into the mission when it is saved)."""

from __future__ import annotations

import io
import tempfile
from pathlib import Path

import httpx
import netCDF4
import numpy as np
import pytest
from server_harness import assert_problem, auth, example

import sim_core
from missions.geodesy import LocalFrame


def _netcdf(fill) -> bytes:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "f.nc"
        with netCDF4.Dataset(path, "w") as ds:
            fill(ds)
        return path.read_bytes()


def _put_file(http: httpx.Client, url: str, body: bytes, media: str, **params) -> httpx.Response:
    return http.put(url, content=body, params=params, headers={**auth(), "Content-Type": media})


def test_bundled_sites_are_listed_with_their_seabed(http: httpx.Client) -> None:
    listed = {e["name"]: e for e in http.get("/environments").json()["environments"]}
    assert set(sim_core.sites()) <= set(listed)
    shelf = listed["shelf-break"]
    assert shelf["kind"] == "site" and shelf["has_bathymetry"] and shelf["current"] == "layered"
    assert "synthetic" in shelf["source"]
    assert listed["dock-basin"]["current"] == "time-varying"
    detail = http.get("/environments/seamount").json()
    grid = detail["environment"]["bathymetry"]
    depths = np.array(grid["depth_m"])
    i, j = grid["north_m"].index(0.0), grid["east_m"].index(0.0)
    assert depths[i, j] == pytest.approx(500.0) and depths.max() == pytest.approx(2000, abs=1)
    r = http.put("/environments/seamount", json={"revision": 1, "environment": {}}, headers=auth())
    assert assert_problem(r, 409)["detail"].endswith("sites are read-only")


def test_stored_environment_lifecycle_and_errors(http: httpx.Client) -> None:
    body = {"name": "harbour", "description": "test basin",
            "environment": {"density": {"model": "constant", "density_kgm3": 1020}}}  # fmt: skip
    r = http.post("/environments", json=body, headers=auth())
    assert r.status_code == 201, r.text
    assert r.headers["location"].endswith("/environments/harbour")
    made = r.json()
    assert made["revision"] == 1 and made["kind"] == "stored" and made["current"] == "none"
    assert_problem(http.post("/environments", json=body, headers=auth()), 409)
    bad = {**body, "name": "bad", "environment": {"density": {"model": "constant",
                                                              "density_kgm3": 5000}}}  # fmt: skip
    problem = assert_problem(http.post("/environments", json=bad, headers=auth()), 422)
    assert problem["issues"][0]["path"] == "environment.density.density_kgm3"
    assert problem["issues"][0]["value"] == 5000
    update = {"revision": 1, "description": "renamed", "environment": body["environment"]}
    assert http.put("/environments/harbour", json=update, headers=auth()).json()["revision"] == 2
    stale = assert_problem(http.put("/environments/harbour", json=update, headers=auth()), 409)
    assert "revision 2" in stale["detail"]
    assert_problem(http.get("/environments/nowhere"), 404)
    assert http.delete("/environments/harbour", headers=auth()).status_code == 204
    assert_problem(http.get("/environments/harbour"), 404)


def test_current_uploads_csv_and_netcdf(http: httpx.Client) -> None:
    http.post("/environments", json={"name": "currents"}, headers=auth()).raise_for_status()
    csv_text = "depth_m,north_mps,east_mps\n0,0.3,0.1\n100,0.1,0.0\n500,0,0\n"
    r = _put_file(http, "/environments/currents/current", csv_text.encode(), "text/csv",
                  revision=1)  # fmt: skip
    assert r.status_code == 200, r.text
    current = r.json()["environment"]["current"]
    assert r.json()["current"] == "layered" and current["depths_m"] == [0, 100, 500]
    assert current["velocity_ned_mps"][0][0] == [0.3, 0.1, 0.0]

    def tidal(ds: netCDF4.Dataset) -> None:  # CF names, (time, depth), w upward
        ds.createDimension("time", 3)
        ds.createDimension("depth", 2)
        ds.createVariable("time", "f8", ("time",))[:] = [3600, 7200, 10800]
        ds.createVariable("depth", "f8", ("depth",))[:] = [0, 50]
        for name, std, values in (
            ("water_u", "eastward_sea_water_velocity", [[0.1, 0.05], [0, 0], [-0.1, -0.05]]),
            ("water_v", "northward_sea_water_velocity", [[0.2, 0.1], [0, 0], [-0.2, -0.1]]),
            ("water_w", "upward_sea_water_velocity", [[0.01, 0], [0, 0], [0, 0]]),
        ):
            var = ds.createVariable(name, "f8", ("time", "depth"))
            var.standard_name = std
            var[:] = values

    r = _put_file(http, "/environments/currents/current", _netcdf(tidal), "application/x-netcdf",
                  revision=2)  # fmt: skip
    assert r.status_code == 200, r.text
    current = r.json()["environment"]["current"]
    assert current["times_s"] == [0, 3600, 7200]  # from the file's first time
    assert current["velocity_ned_mps"][0][0] == pytest.approx([0.2, 0.1, -0.01])  # NED
    assert r.json()["current"] == "time-varying"

    broken = "depth_m,north_mps,east_mps\n0,0.3,0.1\n100,fast,0.0\n"
    r = _put_file(http, "/environments/currents/current", broken.encode(), "text/csv", revision=3)
    problem = assert_problem(r, 422)
    assert problem["issues"][0]["path"] == "north_mps (line 3)"
    assert problem["issues"][0]["value"] == "fast"
    r = _put_file(http, "/environments/currents/current", b"\x89HDF nonsense",
                  "application/x-netcdf", revision=3)  # fmt: skip
    assert "not a NetCDF file" in assert_problem(r, 422)["detail"]
    r = _put_file(http, "/environments/currents/current", b"{}", "application/json", revision=3)
    assert assert_problem(r, 422)["issues"][0]["path"] == "Content-Type"
    assert http.get("/environments/currents").json()["revision"] == 3  # refusals changed nothing


def test_bathymetry_uploads_metres_and_lat_lon(http: httpx.Client) -> None:
    http.post("/environments", json={"name": "seabed"}, headers=auth()).raise_for_status()
    rows = ["north_m,east_m,depth_m"] + [
        f"{n},{e},{50 + 0.01 * n}" for n in (1000, 0, -1000) for e in (-500, 500)
    ]
    r = _put_file(http, "/environments/seabed/bathymetry", "\n".join(rows).encode(), "text/csv",
                  revision=1)  # fmt: skip
    assert r.status_code == 200, r.text
    grid = r.json()["environment"]["bathymetry"]
    assert grid["north_m"] == [-1000, 0, 1000]  # sorted whatever the file's order
    assert grid["depth_m"][0] == [40, 40] and grid["depth_m"][2] == [60, 60]

    origin = (43.0, 10.0)
    lat, lon = np.array([42.99, 43.0, 43.01]), np.array([9.99, 10.0, 10.01])

    def gebco(ds: netCDF4.Dataset) -> None:  # GEBCO style: lat/lon, elevation positive up
        ds.createDimension("lat", 3)
        ds.createDimension("lon", 3)
        ds.createVariable("lat", "f8", ("lat",))[:] = lat
        ds.createVariable("lon", "f8", ("lon",))[:] = lon
        ds.createVariable("elevation", "f4", ("lat", "lon"))[:] = -np.full((3, 3), 120.0)

    nc = _netcdf(gebco)
    r = _put_file(http, "/environments/seabed/bathymetry", nc, "application/x-netcdf", revision=2)
    assert assert_problem(r, 422)["issues"][0]["path"] == "origin_lat_deg"
    r = _put_file(http, "/environments/seabed/bathymetry", nc, "application/x-netcdf", revision=2,
                  origin_lat_deg=origin[0], origin_lon_deg=origin[1])  # fmt: skip
    assert r.status_code == 200, r.text
    grid = r.json()["environment"]["bathymetry"]
    frame = LocalFrame(*origin)
    assert grid["north_m"][2] == pytest.approx(frame.to_local(43.01, 10.0)[0], rel=1e-9)
    assert grid["east_m"][0] == pytest.approx(frame.to_local(43.0, 9.99)[1], rel=1e-9)
    assert grid["depth_m"][1][1] == pytest.approx(120.0)

    dry = "north_m,east_m,depth_m\n0,0,10\n0,100,-2\n"
    r = _put_file(http, "/environments/seabed/bathymetry", dry.encode(), "text/csv", revision=3)
    assert "above sea level" in assert_problem(r, 422)["detail"]


def test_a_mission_names_an_environment_and_keeps_a_copy(http: httpx.Client) -> None:
    env = {"name": "deep-water", "environment": {"current": {"velocity_ned_mps": [[[0.1, 0, 0]]]}}}
    http.post("/environments", json=env, headers=auth()).raise_for_status()
    doc = {**example("slocum_route"), "environment": "deep-water"}
    assert http.post("/missions/validate", json=doc).status_code == 200
    made = http.post("/missions", json=doc, headers=auth()).json()
    assert made["mission"]["environment"]["current"]["velocity_ned_mps"] == [[[0.1, 0, 0]]]
    http.delete("/environments/deep-water", headers=auth()).raise_for_status()
    assert http.post(f"/missions/{made['id']}/validate").status_code == 200  # its own copy
    site = http.post("/missions", json={**doc, "environment": "shelf-break"}, headers=auth())
    assert site.json()["mission"]["environment"]["bathymetry"]["depth_m"]
    problem = assert_problem(http.post("/missions", json=doc, headers=auth()), 422)
    assert problem["issues"][0] == {
        "path": "environment", "value": "deep-water",
        "reason": problem["issues"][0]["reason"],
    }  # fmt: skip
    assert "no such environment" in problem["issues"][0]["reason"]


def test_uploads_need_the_token(http: httpx.Client) -> None:
    r = http.put("/environments/seamount/current", content=io.BytesIO(b"x").read(),
                 params={"revision": 1}, headers={"Content-Type": "text/csv"})  # fmt: skip
    assert_problem(r, 401)

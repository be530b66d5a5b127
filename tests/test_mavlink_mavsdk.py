"""MAVSDK-Python (the native 4.x binding) against the gateway's PX4 identity over real UDP:
connect, telemetry (position, depth, attitude, battery), a parameter, a mission exported by
the API as a QGC plan and uploaded with MAVSDK's raw mission plugin, arm, start, and the
mission's progress followed to the end."""

from __future__ import annotations

import asyncio
import math
import time
from collections.abc import AsyncIterator, Iterator
from typing import Any

import httpx
import pytest
from mavlink_gcs import SHORT_ROUTE, open_vehicle
from mavsdk import Autopilot
from mavsdk.asyncio import ComponentType, Configuration, Mavsdk
from mavsdk.asyncio.plugins.action import ActionAsync
from mavsdk.asyncio.plugins.mission import MissionAsync, MissionItem, MissionPlan
from mavsdk.asyncio.plugins.mission_raw import MissionRawAsync
from mavsdk.asyncio.plugins.param import ParamAsync
from mavsdk.asyncio.plugins.telemetry import TelemetryAsync
from server_harness import Server


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    s = Server(tmp_path_factory.mktemp("gs") / "data")
    s.extra_env = {"GLIDESTATION_MAVLINK_BASE_PORT": "15900",
                   "GLIDESTATION_MAVLINK_AUTOPILOT": "px4"}  # fmt: skip
    s.start()
    yield s
    s.kill()


async def _first(stream: AsyncIterator[Any], ok: Any, timeout: float = 10.0) -> Any:
    async def find() -> Any:
        async for value in stream:
            if ok(value):
                return value
        return None

    return await asyncio.wait_for(find(), timeout)


async def _fly(port: int, plan: str) -> dict[str, Any]:
    config = Configuration.create_with_component_type(ComponentType.GROUND_STATION)
    out: dict[str, Any] = {}
    async with Mavsdk(config) as sdk:
        await sdk.add_any_connection(f"udpout://127.0.0.1:{port}")
        system = await sdk.first_autopilot(timeout_s=10.0)
        assert system is not None
        out["autopilot"] = await system.autopilot_type()
        telemetry = TelemetryAsync(system)
        out["position"] = await _first(telemetry.subscribe_position(),
                                       lambda p: math.isfinite(p.latitude_deg))  # fmt: skip
        out["attitude"] = await _first(telemetry.subscribe_attitude_euler(),
                                       lambda a: math.isfinite(a.yaw_deg))  # fmt: skip
        out["battery"] = await _first(telemetry.subscribe_battery(),
                                      lambda b: math.isfinite(b.remaining_percent))  # fmt: skip
        param = ParamAsync(system)
        await param.set_param_float("GS_SPEED", 100.0)
        out["speed"] = await param.get_param_float("GS_SPEED")
        raw = MissionRawAsync(system)
        imported = await raw.import_qgroundcontrol_mission_from_string(plan)
        await raw.upload_mission(imported.mission_items)
        out["uploaded"] = len(imported.mission_items)
        await ActionAsync(system).arm()
        await raw.start_mission()
        progress, depths = [], []
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not await raw.is_mission_finished():
            p = await raw.mission_progress()
            if not progress or progress[-1] != (p.current, p.total):
                progress.append((p.current, p.total))
            depths.append(-(await telemetry.position()).relative_altitude_m)
            await asyncio.sleep(0.1)
        out["finished"] = await raw.is_mission_finished()
        out["progress"], out["max_depth"] = progress, max(depths)
    return out


def test_mavsdk_connects_uploads_starts_and_follows_to_the_end(
    server: Server, http: httpx.Client
) -> None:
    v = open_vehicle(http, SHORT_ROUTE)
    assert v["autopilot"] == "px4"
    plan = http.get(f"/missions/{v['mission_id']}/export", params={"format": "qgc-plan"}).text
    out = asyncio.run(asyncio.wait_for(_fly(v["port"], plan), 120))
    assert out["autopilot"] == Autopilot.PX4
    assert out["position"].latitude_deg == pytest.approx(43.7, abs=1e-6)
    assert out["position"].relative_altitude_m == pytest.approx(0.0, abs=0.01)  # on the surface
    assert out["battery"].remaining_percent == pytest.approx(100.0, abs=1.0)
    assert out["speed"] == 100.0
    assert out["uploaded"] == 7
    assert out["finished"], out["progress"]
    currents = [c for c, _ in out["progress"]]
    assert currents == sorted(currents) and currents[-1] >= 6  # forward to the last item
    assert out["max_depth"] > 2.0  # the legs are flown at 3 m
    mission = http.get(f"/missions/{v['mission_id']}").json()
    assert mission["revision"] == 2  # the upload became a revision
    runs = http.get("/runs", params={"mission_id": v["mission_id"]}).json()["items"]
    assert [r["status"] for r in runs] in (["completed"], ["running"])


async def _upload_with_mission_plugin(port: int, points: list[tuple[float, float]]) -> bool:
    config = Configuration.create_with_component_type(ComponentType.GROUND_STATION)
    async with Mavsdk(config) as sdk:
        await sdk.add_any_connection(f"udpout://127.0.0.1:{port}")
        system = await sdk.first_autopilot(timeout_s=10.0)
        assert system is not None
        items = [MissionItem(latitude_deg=lat, longitude_deg=lon, relative_altitude_m=-3.0,
                             speed_m_s=1.0, is_fly_through=True, acceptance_radius_m=5.0)
                 for lat, lon in points]  # fmt: skip
        await MissionAsync(system).upload_mission(MissionPlan(items))
        return True


def test_mavsdk_mission_plugin_upload_becomes_a_revision(
    server: Server, http: httpx.Client
) -> None:
    """The high-level Mission plugin writes each speed after its waypoint; the upload is a
    propelled route at that speed."""
    v = open_vehicle(http, SHORT_ROUTE)
    points = [(43.7002, 10.3), (43.7002, 10.3003), (43.7, 10.3003)]
    assert asyncio.run(asyncio.wait_for(_upload_with_mission_plugin(v["port"], points), 60))
    mission = http.get(f"/missions/{v['mission_id']}").json()
    legs = [b for b in mission["mission"]["behaviours"] if b["type"] == "goto"]
    assert mission["revision"] == 2
    assert [(b["leg_mode"], b["speed_mps"]) for b in legs] == [("propelled", 1.0)] * len(legs)
    flown = [c for b in legs for w in b["waypoints"] for c in (w["lat_deg"], w["lon_deg"])]
    assert flown == pytest.approx([c for p in points for c in p], abs=1e-7)

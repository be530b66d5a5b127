"""The Slocum reference mission: a 3-waypoint route of 0–200 m yo-yos in a 0.2 m/s current,
surfacing every 3 yos — what a pilot checks after the flight."""

import itertools
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from missions.runner import run_mission
from missions.validation import load_mission, resolve

ROUTE = Path(__file__).parent.parent / "missions" / "examples" / "slocum_route.yaml"


@pytest.fixture(scope="module")
def flown():
    return run_mission(resolve(load_mission(ROUTE)), record_dt=5.0)


def test_route_completes_with_every_waypoint(flown):
    s = flown.summary
    assert s["status"] == "completed", s["reason"]
    assert s["waypoints_reached"] == 3
    kinds = [e.kind for e in flown.events]
    reached = [e.data["index"] for e in flown.events if e.kind == "waypoint"]
    assert reached == [0, 1, 2]
    # dives and climbs alternate, every climb after its dive
    yo_events = [k for k in kinds if k in ("dive", "climb")]
    assert all(a != b for a, b in itertools.pairwise(yo_events))


def test_depth_band_is_respected(flown):
    depth = flown.trajectory.depth
    assert depth.max() < 200.0  # no deeper than the band's bottom and the vehicle's rating
    climbs = [e.data["depth_m"] for e in flown.events if e.kind == "climb"]
    assert min(climbs) > 185.0  # each dive used the band: inflection near 200 m


def test_surfaces_every_three_yos_with_a_fix(flown):
    surfaced = [e.t_s for e in flown.events if e.kind == "surfaced"]
    fixes = [e.t_s for e in flown.events if e.kind == "gps_fix"]
    assert len(fixes) == len(surfaced) >= 4
    assert flown.summary["dives"] // 3 - 1 <= len(surfaced) <= flown.summary["dives"] // 3 + 1
    for s_t, f_t in zip(surfaced, fixes, strict=True):
        assert f_t - s_t == pytest.approx(60.0, abs=1.5)  # gps_fix_s


def test_time_and_energy_are_sensible(flown):
    s = flown.summary
    # about 12 km of track at a Slocum's 0.25-0.5 m/s horizontal: 6 to 14 hours
    assert 9000.0 < s["distance_m"] < 14000.0
    assert 6 * 3600 < s["duration_s"] < 14 * 3600
    parts = s["energy_by_consumer_j"]
    assert parts["hotel"] == pytest.approx(1.0 * s["duration_s"], rel=1e-6)
    assert parts["buoyancy_engine"] > 0 and parts["thrusters"] == 0.0
    assert 0.9 < s["battery_soc"] < 1.0


def test_the_route_flies_the_same_at_half_the_physics_step(flown):
    """The preset's half-second RK4 step is converged for the mission: at a quarter second the
    same route takes the same time and energy, and reaches its waypoints at the same times
    (the tracks themselves drift apart by metres where a decision falls one 4 s control cycle
    later; tests/test_convergence.py holds the integration itself to the truth)."""
    resolved = resolve(load_mission(ROUTE))
    assert flown.summary["steps"] * 0.5 == pytest.approx(flown.summary["duration_s"], rel=0.01)
    fine = run_mission(resolved, record_dt=5.0, dt=0.25)
    for key in ("duration_s", "energy_j", "distance_m"):
        assert fine.summary[key] == pytest.approx(flown.summary[key], rel=0.01), key

    def arrivals(r):
        return [e.t_s for e in r.events if e.kind == "waypoint"]

    assert len(arrivals(fine)) == 3
    assert arrivals(fine) == pytest.approx(arrivals(flown), rel=0.01)


def test_crabs_into_the_cross_current(flown):
    """On the northward first leg the 0.2 m/s easterly current is crabbed out."""
    pos = flown.trajectory.position_ned
    first_leg = pos[(pos[:, 0] > 200) & (pos[:, 0] < 2800) & (flown.trajectory.t < 10000)]
    assert np.abs(first_leg[:, 1]).max() < 150.0


def test_cli_run_writes_the_flight(tmp_path):
    out = tmp_path / "run"
    plot = tmp_path / "run.png"
    r = subprocess.run(
        [sys.executable, "-m", "server.cli", "run", str(ROUTE), "--out", str(out),
         "--plot", str(plot), "--record-dt", "10", "--json"],
        capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    summary = json.loads(r.stdout)
    assert summary["status"] == "completed"
    keys = {"status", "reason", "duration_s", "distance_m", "energy_j", "dives", "max_depth_m",
            "waypoints_reached", "dock", "events"}  # fmt: skip
    assert keys <= summary.keys()
    assert (out / "trajectory.csv").stat().st_size > 10000
    assert json.loads((out / "events.json").read_text())[0]["kind"] == "dive"
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_flies_on_its_own_dead_reckoning():
    """On its sensors the glider believes its dead-reckoned position under water, learns the
    depth-averaged current from each surfacing's GPS fix, and still reaches every waypoint."""
    from missions.runner import MissionRunner

    resolved = resolve(load_mission(ROUTE))
    runner = MissionRunner(resolved, record_dt=5.0, navigation="dead_reckoning")
    result = runner.run()
    assert result.status == "completed", result.reason
    assert result.summary["waypoints_reached"] == 3
    dr = runner.sensors.dead_reckoning
    assert len(dr.surfacings) >= 4
    # the route's current is 0.2 m/s to the east, the same at every depth
    n, e = runner.ctx.current_estimate
    assert abs(n) < 0.05 and e == pytest.approx(0.2, abs=0.05)
    # each surfacing's GPS fix corrected a dead-reckoning error, smaller once the current is known
    errors = [np.hypot(s.correction_north_m, s.correction_east_m) for s in dr.surfacings]
    assert errors[0] > 100.0 and np.median(errors[1:]) < 0.5 * errors[0]

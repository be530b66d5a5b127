"""The papers' missions flown end to end; each asserts what a pilot would check afterwards."""

from pathlib import Path

import numpy as np
import pytest

from missions.planner import plan_mission
from missions.runner import run_mission
from missions.validation import load_mission, resolve

EXAMPLES = Path(__file__).parent.parent / "missions" / "examples"


def fly(name: str, record_dt: float = 1.0):
    resolved = resolve(load_mission(EXAMPLES / f"{name}.yaml"))
    return resolved, run_mission(resolved, record_dt=record_dt)


def kinds(result) -> list[str]:
    return [e.kind for e in result.events]


def test_rhug_sea_trial_yo_yo():
    """Seed 001 sea trial: two cycles at ±10° on the full piston stroke, switching at 2 m,
    pistons held until the pitch passes ∓5°."""
    _, r = fly("rhug_sea_trial", 0.5)
    assert r.status == "completed", r.reason
    assert kinds(r).count("dive") == 2 and kinds(r).count("climb") == 2
    t, depth = r.trajectory.t, r.trajectory.depth
    pitch = np.degrees(r.trajectory.euler[:, 1])
    climbs = [e.t_s for e in r.events if e.kind == "climb"]
    # each dive switched at the 2 m depth and the lag carried it past
    for e in (e for e in r.events if e.kind == "climb"):
        assert e.data["depth_m"] >= 2.0
        assert depth[(t >= e.t_s) & (t < e.t_s + 60)].max() > 2.1
    # dives nose down, climbs nose up, as in the trial's pitch trace
    assert pitch.min() < -8.0 and pitch.max() > 4.0
    # the pistons reversed only once the pitch had come through −5°
    acts = r.trajectory.actuators()
    piston = acts["piston_left"]
    first_climb = climbs[0]
    rising = np.flatnonzero((t > first_climb) & (np.gradient(piston, t) > 1e-7))
    assert rising.size and pitch[rising[0]] > -5.5


def test_thauv_four_stage_mission():
    """Seed 002: glide down, spiral down, level cruise, spiral up."""
    _, r = fly("thauv_four_stage")
    assert r.status == "completed", r.reason
    order = [k for k in kinds(r) if k in ("dive", "climb", "spiral", "spiral_done", "waypoint")]
    assert order == ["dive", "climb", "spiral", "spiral_done", "waypoint", "spiral", "spiral_done"]
    t, depth = r.trajectory.t, r.trajectory.depth
    spiral_down = next(e.t_s for e in r.events if e.kind == "spiral")
    cruise = next(e for e in r.events if e.kind == "waypoint").t_s
    # the spiral turned: heading swept a full circle on the way down
    yaw = np.unwrap(r.trajectory.euler[:, 2])
    seg = (t >= spiral_down) & (t <= cruise)
    assert np.ptp(yaw[seg]) > np.pi
    # level cruise at 60 m held depth within a metre once settled
    settled = (t > cruise - 200) & (t < cruise)
    assert np.abs(depth[settled] - 60.0).max() < 1.0
    assert depth[-1] < 6.0  # and it spiralled back up


def test_hsug_pool_test_stays_off_the_bottom():
    """Seed 003: yo-yo between 0.5 m and 1.5 m in a 2.7 m pool with the piston lag."""
    _, r = fly("hsug_pool", 0.5)
    assert r.status == "completed", r.reason
    assert kinds(r).count("climb") == 3
    depth = r.trajectory.depth
    assert depth.max() < 2.7 - 0.1 - 0.4  # hull half-height and the safety altitude
    # the pool test overshot the band by 12-25 %; here the lag shows as overshoot too
    assert 1.5 < depth.max() < 2.1


def test_efolaga_go_sample_resurface_in_a_current():
    """Seed 004: go to a point, hover and sample at depth, resurface vertically."""
    _, r = fly("efolaga_sample")
    assert r.status == "completed", r.reason
    assert kinds(r).index("waypoint") < kinds(r).index("hover") < kinds(r).index("surfaced")
    t, depth = r.trajectory.t, r.trajectory.depth
    start = next(e.t_s for e in r.events if e.kind == "hover")
    end = next(e.t_s for e in r.events if e.kind == "hover_done")
    held = depth[(t >= start) & (t <= end)]
    assert np.abs(held - 20.0).max() < 0.5  # sampled at 20 m
    # drifted little while sampling, though the current runs at 0.11 m/s
    pos = r.trajectory.position_ned[(t >= start) & (t <= end)]
    assert np.hypot(*(pos[-1, :2] - pos[0, :2])) < 10.0
    # resurfaced near vertically: little horizontal travel on the way up
    up = r.trajectory.position_ned[t >= end]
    assert np.hypot(*(up[-1, :2] - up[0, :2])) < 0.5 * (20.0)


def test_zju_glides_in_and_docks_in_a_cross_current():
    """Seed 000: glide towards the station, switch to AUV mode, dock under 0.3 m/s cross flow."""
    _, r = fly("zju_dock")
    assert r.status == "completed", r.reason
    k = kinds(r)
    assert k.index("waypoint") < k.index("dock_final") < k.index("docked") < k.index("undocked")
    docked = next(e for e in r.events if e.kind == "docked")
    assert docked.data["success"] and docked.data["miss_m"] <= 0.5
    assert r.summary["dock"]["attempts"] >= 1
    # held in the dock for the recharge and upload
    undocked = next(e for e in r.events if e.kind == "undocked")
    assert undocked.t_s - docked.t_s == pytest.approx(1800 + 300, abs=2.0)


COMPARED = ["slocum_route", "zju_dock", "thauv_four_stage", "efolaga_sample"]


@pytest.fixture(scope="module", params=COMPARED)
def compared(request):
    resolved, r = fly(request.param, 5.0)
    plan = plan_mission(resolved)
    print(
        f"\n{request.param}: plan {plan.duration_s:.0f} s / {plan.energy.total:.0f} J "
        f"{plan.energy.as_dict()}, flown {r.summary['duration_s']:.0f} s / "
        f"{r.summary['energy_j']:.0f} J {r.summary['energy_by_consumer_j']}"
    )
    return request.param, plan, r.summary


def test_predicted_duration_within_15_percent_of_the_flight(compared):
    _, plan, flown = compared
    assert plan.duration_s == pytest.approx(flown["duration_s"], rel=0.15)


def test_predicted_energy_within_15_percent_of_the_flight(compared):
    _, plan, flown = compared
    assert plan.energy.total == pytest.approx(flown["energy_j"], rel=0.15)

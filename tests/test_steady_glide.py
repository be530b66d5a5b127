"""Steady glide: the solver against Graver's closed form, and against the simulation."""

import math

import numpy as np
import pytest

import sim_core
from sim_core import Controls, InitialState

G = 9.81
# Slocum parameters as published from Graver's thesis (the preset's numbers)
KL0, KL, KD0, KD, KM0, KM = 0.0, 132.5, 2.15, 25.0, 0.0, -100.0
MF1, MF3, MBAR, RP3 = 5.0, 70.0, 9.0, 0.05


def graver_closed_form(xi: float, V: float) -> tuple[float, float, float, float]:
    """Leonard & Graver (2001) steady glide: α, net buoyancy (positive up), pitch, r_P1."""
    a = (
        0.5 * KL / KD * math.tan(xi)
        * (-1 + math.sqrt(1 - 4 * KD / KL**2 / math.tan(xi) * (KD0 / math.tan(xi) + KL0)))
    )  # fmt: skip
    excess_mass = (math.sin(xi) * (KD0 + KD * a * a) - math.cos(xi) * (KL0 + KL * a)) * V**2 / G
    theta = xi + a
    v1, v3 = V * math.cos(a), V * math.sin(a)
    rp1 = -RP3 * math.tan(theta) + ((MF3 - MF1) * v1 * v3 + (KM0 + KM * a) * V**2) / (
        MBAR * G * math.cos(theta)
    )
    return a, excess_mass, theta, rp1


@pytest.mark.parametrize("glide_deg", [-45.0, -35.0, -25.0, -15.0, 20.0, 30.0])
@pytest.mark.parametrize("speed", [0.2, 0.3, 0.4])
def test_solver_matches_graver_closed_form(slocum, still_water, glide_deg, speed):
    xi = math.radians(glide_deg)
    g = sim_core.steady_glide(slocum, glide_angle_rad=xi, speed_mps=speed, environment=still_water)
    a, m0, theta, rp1 = graver_closed_form(xi, speed)
    assert g.alpha_rad == pytest.approx(a, abs=1e-9)
    assert g.pitch_rad == pytest.approx(theta, abs=1e-9)
    assert g.net_buoyancy_kg == pytest.approx(m0, abs=1e-9)
    assert g.moving_mass_x_m == pytest.approx(rp1, abs=1e-9)


def test_three_modes_agree(slocum, still_water):
    a = sim_core.steady_glide(
        slocum, glide_angle_rad=math.radians(-30), speed_mps=0.4, environment=still_water
    )
    b = sim_core.steady_glide(
        slocum, pitch_rad=a.pitch_rad, net_buoyancy_kg=a.net_buoyancy_kg, environment=still_water
    )
    c = sim_core.steady_glide(
        slocum,
        net_buoyancy_kg=a.net_buoyancy_kg,
        moving_mass_x_m=a.moving_mass_x_m,
        environment=still_water,
    )
    for other in (b, c):
        assert other.speed_mps == pytest.approx(0.4, rel=1e-9)
        assert other.glide_angle_rad == pytest.approx(a.glide_angle_rad, abs=1e-9)
        assert other.moving_mass_x_m == pytest.approx(a.moving_mass_x_m, abs=1e-9)


def test_lift_over_drag_is_cot_glide_angle_and_powers_balance(slocum, still_water):
    for glide_deg in (-20.0, -35.0, 25.0):
        g = sim_core.steady_glide(
            slocum, glide_angle_rad=math.radians(glide_deg), speed_mps=0.3,
            environment=still_water,
        )  # fmt: skip
        V, a = g.speed_mps, g.alpha_rad
        lift = (KL0 + KL * a) * V**2
        drag = (KD0 + KD * a * a) * V**2
        assert abs(lift / drag) == pytest.approx(1 / math.tan(abs(g.glide_angle_rad)), rel=1e-9)
        # drag dissipates exactly the work the net buoyancy does
        assert drag * V == pytest.approx(
            abs(g.net_buoyancy_kg) * G * abs(g.vertical_speed_mps), rel=1e-9
        )


def test_dive_and_climb_are_mirror_images(slocum, still_water):
    dive = sim_core.steady_glide(
        slocum, net_buoyancy_kg=-0.1, moving_mass_x_m=0.02, environment=still_water
    )
    climb = sim_core.steady_glide(
        slocum, net_buoyancy_kg=0.1, moving_mass_x_m=-0.02, environment=still_water
    )
    assert climb.speed_mps == pytest.approx(dive.speed_mps, rel=1e-10)
    for attr in ("alpha_rad", "pitch_rad", "glide_angle_rad"):
        assert getattr(climb, attr) == pytest.approx(-getattr(dive, attr), abs=1e-10)


@pytest.mark.parametrize("buoyancy,mass_x", [(-0.1, 0.02), (0.15, -0.03)])
def test_simulation_converges_to_steady_glide(slocum, still_water, buoyancy, mass_x):
    g = sim_core.steady_glide(
        slocum, net_buoyancy_kg=buoyancy, moving_mass_x_m=mass_x, environment=still_water
    )
    # start level and at rest: far from the glide, which the motion must find on its own
    traj = sim_core.simulate(
        slocum,
        Controls(net_buoyancy_kg=buoyancy, moving_mass_x_m=mass_x),
        duration_s=1500.0,
        dt=0.1,
        environment=still_water,
        initial=InitialState(position_ned_m=(0, 0, 1000.0)),
        record_dt=10.0,
    )
    assert traj.ok and traj.depth.min() > 10.0
    v = traj.velocity_body[-1]
    speed = float(np.linalg.norm(v))
    alpha = math.atan2(v[2], v[0])
    pitch = traj.euler[-1, 1]
    assert speed == pytest.approx(g.speed_mps, rel=0.005)
    assert math.degrees(abs(alpha - g.alpha_rad)) < 0.05
    assert math.degrees(abs(pitch - g.pitch_rad)) < 0.05
    assert math.degrees(abs((pitch - alpha) - g.glide_angle_rad)) < 0.05


def test_glide_needs_consistent_givens(slocum):
    with pytest.raises(sim_core.CommandError, match="pitch"):
        sim_core.steady_glide(slocum, pitch_rad=0.3, net_buoyancy_kg=-0.1)
    with pytest.raises(sim_core.CommandError, match="net_buoyancy_kg"):
        sim_core.steady_glide(slocum, pitch_rad=-0.3, net_buoyancy_kg=-5.0)
    with pytest.raises(sim_core.CommandError):
        sim_core.steady_glide(slocum, speed_mps=0.3)


def test_steady_spiral_turns_with_roll_mass(slocum, still_water):
    left = sim_core.steady_spiral(
        slocum, net_buoyancy_kg=-0.1, moving_mass_x_m=0.02,
        moving_mass_roll=math.radians(20), environment=still_water,
    )  # fmt: skip
    right = sim_core.steady_spiral(
        slocum, net_buoyancy_kg=-0.1, moving_mass_x_m=0.02,
        moving_mass_roll=math.radians(-20), environment=still_water,
    )  # fmt: skip
    assert left.roll_rad < 0 < right.roll_rad
    assert left.turn_rate_rps == pytest.approx(-right.turn_rate_rps, rel=1e-8)
    assert 10.0 < left.turn_radius_m < 500.0
    # the simulation flies the same spiral: yaw rate and radius settle to the solver's
    traj = sim_core.simulate(
        slocum,
        Controls(net_buoyancy_kg=-0.1, moving_mass_x_m=0.02, moving_mass_roll_rad=math.radians(20)),
        duration_s=2000.0,
        dt=0.1,
        environment=still_water,
        initial=InitialState(position_ned_m=(0, 0, 500.0)),
        record_dt=10.0,
    )
    s = traj.summary()
    assert math.radians(s["turn_rate_dps"]) == pytest.approx(left.turn_rate_rps, rel=0.005)
    assert math.radians(s["roll_deg"]) == pytest.approx(left.roll_rad, abs=math.radians(0.05))


def test_hover_descent_flies_at_the_steady_vertical_speed():
    """eFolaga going down to hover: on full ballast the controlled hull sinks, level, at the
    speed the steady vertical solver gives (the pitch loop holds the unstable level state)."""
    from missions.runner import run_mission
    from missions.validation import parse_mission, resolve

    mission = parse_mission({
        "schema": "glidestation.mission/1", "name": "straight down", "vehicle": "efolaga",
        "origin": {"lat_deg": 43.7, "lon_deg": 10.3},
        "behaviours": [{"type": "hover", "depth_m": 60, "duration_s": 10}],
    })  # fmt: skip
    resolved = resolve(mission)
    r = run_mission(resolved, record_dt=2.0)
    assert r.status == "completed", r.reason
    env = resolved.environment
    rho = env.density_at(30.0)
    b = resolved.vehicle.net_buoyancy_range_kg(rho, 30.0)[0]
    g = sim_core.steady_vertical(resolved.vehicle, net_buoyancy_kg=b, environment=env, depth_m=30.0)
    t, depth = r.trajectory.t, r.trajectory.depth
    full = (depth > 20.0) & (depth < 45.0)  # the engine at full, before the slowing down
    sinking = np.gradient(depth, t)[full]
    assert sinking.mean() == pytest.approx(-g.vertical_speed_mps, rel=0.03)
    assert np.abs(np.degrees(r.trajectory.euler[full, 1])).max() < 1.0


def test_a_still_water_copy_of_an_environment_drops_its_current():
    """Derived arrays are not carried into copies: the steady solvers fly still water even when
    the environment's arrays were read before (they were not, once)."""
    env = sim_core.Environment.constant(current=sim_core.CurrentField.uniform(0.3, 0.1))
    assert env.arrays[6].ravel()[:2].tolist() == [0.3, 0.1]
    still = env.model_copy(update={"current": sim_core.CurrentField()})
    assert np.all(still.arrays[6] == 0.0)
    bed = env.model_copy(update={"bathymetry": sim_core.Bathymetry.flat(80.0)})
    assert bed.seabed_depth_at(0.0, 0.0) == 80.0 and bed.arrays[6].ravel()[0] == 0.3

"""Fixed-step RK4 converges at fourth order to the adaptive reference solution."""

import numpy as np
import pytest

import sim_core
from sim_core import Controls, InitialState
from sim_core.reference import reference_solution
from sim_core.simulation import command_vector, initial_state


def test_rk4_fourth_order_and_agrees_with_adaptive(slocum, still_water):
    controls = Controls(net_buoyancy_kg=-0.12, moving_mass_x_m=0.03, moving_mass_roll_rad=0.2)
    u = command_vector(slocum, controls, still_water)
    # a lively transient: pitched, rolled and moving, far from any steady state
    init = InitialState((0, 0, 20.0), (0.2, -0.5, 0.0), (0.3, 0.05, 0.02), (0.05, 0.02, -0.03))
    x0 = initial_state(slocum, u, init)
    t_end = 40.0
    ref, _ = reference_solution(slocum, u, x0, np.array([0.0, t_end]), still_water)
    errors = []
    for dt in (0.2, 0.1, 0.05):
        traj = sim_core.simulate(slocum, u, t_end, dt, still_water, x0, record_dt=t_end)
        assert traj.t[-1] == t_end
        errors.append(np.abs(traj.states[-1][:13] - ref[-1][:13]).max())
    ratios = [errors[0] / errors[1], errors[1] / errors[2]]
    assert all(12 < r < 20 for r in ratios), (errors, ratios)
    assert errors[1] < 1e-6  # at the default dt the fixed step agrees with the adaptive path


def test_moving_drives_converge_at_a_gliders_half_second_step(slocum, still_water):
    """The pitch mass, the roll and the engine driven back and forth every 100 s: halving the
    step from the Slocum preset's 0.5 s shrinks the error steadily (rate limits make the
    drives' motion piecewise, so the order is below four), and at 0.5 s the hull is within a
    few decimetres of the converged answer after 10 minutes and some 200 m of flight."""
    settings = [
        Controls(net_buoyancy_kg=-0.2, moving_mass_x_m=0.02, moving_mass_roll_rad=0.3),
        Controls(net_buoyancy_kg=-0.2, moving_mass_x_m=0.025, moving_mass_roll_rad=-0.3),
        Controls(net_buoyancy_kg=0.2, moving_mass_x_m=-0.02, moving_mass_roll_rad=0.0),
        Controls(net_buoyancy_kg=0.2, moving_mass_x_m=-0.025, moving_mass_roll_rad=0.4),
    ]

    def swing(t: float, x: np.ndarray) -> Controls:
        return settings[int(t // 100.0) % 4]

    end = {}
    for dt in (0.5, 0.25, 0.125, 0.0625):
        start = InitialState((0, 0, 200.0))
        traj = sim_core.simulate(
            slocum, swing, 600.0, dt, still_water, start, control_dt=4.0, record_dt=600.0
        )
        assert traj.ok
        end[dt] = traj.states[-1][:3]
    errors = [float(np.abs(end[dt] - end[0.0625]).max()) for dt in (0.5, 0.25, 0.125)]
    assert errors[0] > errors[1] * 2.5 and errors[1] > errors[2] * 2.5, errors
    assert errors[0] < 0.3, errors


def test_record_interval_does_not_change_the_answer(slocum, still_water):
    u = command_vector(slocum, Controls(net_buoyancy_kg=-0.1), still_water)
    x0 = initial_state(slocum, u, InitialState(velocity_body_mps=(0.2, 0, 0)))
    a = sim_core.simulate(slocum, u, 50.0, 0.1, still_water, x0)
    b = sim_core.simulate(slocum, u, 50.0, 0.1, still_water, x0, record_dt=5.0)
    assert len(a.t) == 501 and len(b.t) == 11
    np.testing.assert_array_equal(a.states[::50], b.states)


def test_callable_commands_run_a_yo(slocum, still_water):
    """A controller called at 1 Hz flips buoyancy and pitch mass at depth limits."""
    state = {"diving": True}

    def yo(t: float, x: np.ndarray) -> Controls:
        depth = x[2]
        if state["diving"] and depth > 30.0:
            state["diving"] = False
        elif not state["diving"] and depth < 5.0:
            state["diving"] = True
        if state["diving"]:
            return Controls(net_buoyancy_kg=-0.15, moving_mass_x_m=0.02)
        return Controls(net_buoyancy_kg=0.15, moving_mass_x_m=-0.02)

    traj = sim_core.simulate(
        slocum, yo, 1200.0, 0.1, still_water, InitialState((0, 0, 1.0)), control_dt=1.0
    )
    assert traj.ok
    depth = traj.depth
    # it went down past 30 m and back above 5 m at least once
    deep = np.flatnonzero(depth > 30.0)
    assert deep.size and (depth[deep[0] :] < 5.0).any()
    assert depth.max() < 45.0  # turned around within the actuator lag


def test_same_inputs_same_run(slocum):
    env = sim_core.Environment()
    a = sim_core.simulate(slocum, Controls(net_buoyancy_kg=-0.1), 100.0, 0.1, env)
    b = sim_core.simulate(slocum, Controls(net_buoyancy_kg=-0.1), 100.0, 0.1, env)
    np.testing.assert_array_equal(a.states, b.states)


def test_controller_can_stop_the_run_and_time_can_start_later(slocum, still_water):
    seen = []

    def until_60s(t: float, x: np.ndarray) -> Controls:
        seen.append(t)
        if t >= 1060.0:
            raise sim_core.StopRun
        return Controls(net_buoyancy_kg=-0.1)

    traj = sim_core.simulate(
        slocum, until_60s, 500.0, 0.1, still_water, control_dt=2.0, record_dt=1.0, t0_s=1000.0
    )
    assert seen[0] == 1000.0 and seen[-1] == pytest.approx(1060.0)
    assert traj.t[0] == 1000.0 and traj.t[-1] == pytest.approx(1060.0)
    assert traj.steps == 600

"""Ensembles and sweeps, the pure functions: perturbation draws, members, aggregation, sweeps."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

import sim_core
from missions.ensemble import (
    aggregate,
    failed_member,
    leg_corridors,
    members_csv,
    run_member,
    time_corridor,
)
from missions.ensemble import stats as ens_stats
from missions.perturbation import (
    Perturbations,
    draw,
    member_seed,
    perturbed_mission,
    perturbed_vehicle_document,
)
from missions.sweep import (
    SweepError,
    evaluate_point,
    load_sweep,
    parse_sweep,
    prepare,
    set_path,
    sweep_points,
)
from missions.validation import parse_mission
from sim_core import Controls, CurrentField
from sim_core.vehicle import read_vehicle_document

ROOT = Path(__file__).resolve().parent.parent
SWEEPS = ROOT / "missions" / "examples" / "sweeps"

SHORT = {
    "name": "short route",
    "vehicle": "slocum",
    "origin": {"lat_deg": 40.5, "lon_deg": -70.0},
    "environment": {"current": {"velocity_ned_mps": [[[0.0, 0.1, 0.0]]]}},
    "behaviours": [
        {
            "type": "goto",
            "capture_radius_m": 40,
            "profile": {"top_depth_m": 5, "bottom_depth_m": 40},
            "waypoints": [{"north_m": 250, "east_m": 0}, {"north_m": 250, "east_m": 250}],
        }
    ],
}
PERTURB = {
    "current": {
        "scale": {"dist": "normal", "mean": 1.0, "std": 0.3},
        "direction_deg": {"dist": "uniform", "low": -30, "high": 30},
        "layer_noise_mps": 0.01,
    },
    "vehicle": {
        "drag_scale": {"dist": "normal", "mean": 1.0, "std": 0.05},
        "mass_kg": {"dist": "normal", "std": 0.01},
        "buoyancy_rate_scale": {"dist": "uniform", "low": 0.8, "high": 1.2},
    },
    "start": {
        "north_m": {"dist": "normal", "std": 10},
        "heading_deg": {"dist": "normal", "std": 10},
    },
    "faults": [
        {"kind": "leak", "probability": 0.5, "t_s": {"dist": "uniform", "low": 100, "high": 400}}
    ],
}


@pytest.fixture(scope="module")
def slocum_doc() -> dict:
    return read_vehicle_document("slocum")


# perturbations ---------------------------------------------------------------------------------
def test_same_seed_same_draw_and_member(slocum_doc: dict) -> None:
    p = Perturbations.model_validate(PERTURB)
    current = CurrentField.uniform(0.0, 0.1)
    s = member_seed(7, 3)
    a, b = draw(p, s, current), draw(p, s, current)
    assert a.values == b.values
    assert np.array_equal(a.layer_noise, b.layer_noise)
    assert draw(p, member_seed(7, 4), current).values != a.values
    m1 = run_member(slocum_doc, SHORT, PERTURB, s, 3)
    m2 = run_member(slocum_doc, SHORT, PERTURB, s, 3)
    for key in ("status", "reason", "duration_s", "energy_j", "dives", "arrivals_s", "draw"):
        assert m1[key] == m2[key], key
    assert m1["track"] == m2["track"]


def test_declaring_another_variable_keeps_the_others_draws() -> None:
    current = CurrentField()
    one = Perturbations.model_validate(
        {"vehicle": {"drag_scale": PERTURB["vehicle"]["drag_scale"]}}
    )
    two = Perturbations.model_validate(
        {"vehicle": {"drag_scale": PERTURB["vehicle"]["drag_scale"],
                     "lift_scale": {"dist": "uniform", "low": 0.9, "high": 1.1}}}
    )  # fmt: skip
    assert draw(one, 11, current).values["vehicle.drag_scale"] == pytest.approx(
        draw(two, 11, current).values["vehicle.drag_scale"]
    )


def test_draws_follow_their_distributions() -> None:
    p = Perturbations.model_validate(
        {"vehicle": {"drag_scale": {"dist": "normal", "mean": 1.0, "std": 0.1, "high": 1.05},
                     "mass_kg": {"dist": "uniform", "low": -0.2, "high": 0.1}}}
    )  # fmt: skip
    values = [draw(p, member_seed(1, i), CurrentField()).values for i in range(400)]
    drag = np.array([v["vehicle.drag_scale"] for v in values])
    mass = np.array([v["vehicle.mass_kg"] for v in values])
    assert drag.max() <= 1.05 and abs(np.median(drag) - 1.0) < 0.03
    assert mass.min() >= -0.2 and mass.max() <= 0.1 and abs(mass.mean() + 0.05) < 0.02


def test_vehicle_perturbation_changes_the_named_coefficients(slocum_doc: dict) -> None:
    p = Perturbations.model_validate(
        {"vehicle": {"drag_scale": {"dist": "uniform", "low": 1.5, "high": 1.5},
                     "mass_kg": {"dist": "uniform", "low": 0.2, "high": 0.2},
                     "buoyancy_rate_scale": {"dist": "uniform", "low": 0.5, "high": 0.5}}}
    )  # fmt: skip
    d = draw(p, 1, CurrentField())
    out = perturbed_vehicle_document(slocum_doc, d)
    c0, c1 = slocum_doc["hydrodynamics"]["coefficients"], out["hydrodynamics"]["coefficients"]
    assert c1["K_D0"]["value"] == pytest.approx(1.5 * c0["K_D0"]["value"])
    assert c1["K_L_alpha"]["value"] == c0["K_L_alpha"]["value"]
    assert out["hull"]["mass_kg"]["value"] == pytest.approx(
        slocum_doc["hull"]["mass_kg"]["value"] + 0.2
    )
    r0, r1 = slocum_doc["buoyancy_engines"][0]["rate"], out["buoyancy_engines"][0]["rate"]
    assert r1["up"]["value"] == pytest.approx(0.5 * r0["up"]["value"])
    assert sim_core.parse_vehicle(out).hull.mass_kg.value == pytest.approx(
        slocum_doc["hull"]["mass_kg"]["value"] + 0.2
    )


def test_bad_perturbation_names_the_field() -> None:
    with pytest.raises(ValueError, match="std"):
        Perturbations.model_validate({"current": {"scale": {"dist": "normal", "std": -1}}})
    with pytest.raises(ValueError, match=r"low 2\.0 is above high 1\.0"):
        Perturbations.model_validate(
            {"start": {"north_m": {"dist": "uniform", "low": 2, "high": 1}}}
        )


def test_faults_and_current_turn_as_declared(slocum_doc: dict) -> None:
    p = {"current": {"direction_deg": {"dist": "uniform", "low": 90, "high": 90}},
         "faults": [{"kind": "leak", "probability": 1.0,
                     "t_s": {"dist": "uniform", "low": 200, "high": 200}}]}  # fmt: skip
    m = run_member(slocum_doc, SHORT, p, 5, 0)
    assert m["status"] == "aborted" and m["reason"] == "leak at 200 s"
    assert m["faults"] == [{"t_s": 200.0, "kind": "leak"}]
    # the eastward current turned by 90° clockwise (as headings turn) flows south
    base = parse_mission(SHORT)
    d = draw(Perturbations.model_validate(p), 5, base.environment.current)
    turned = perturbed_mission(base, d, 5).environment.current.velocity_ned_mps[0][0]
    assert turned == pytest.approx((-0.1, 0.0, 0.0), abs=1e-12)


# aggregation -------------------------------------------------------------------------------------
def _member(i: int, status: str, duration: float, arrivals: list[float], **kw: object) -> dict:
    t = list(np.arange(0.0, duration + 1e-9, 60.0))
    return {
        "index": i, "seed": i, "status": status, "reason": kw.get("reason", ""), "error": None,
        "duration_s": duration, "energy_j": kw.get("energy", 1000.0 * (i + 1)),
        "distance_m": 100.0, "dives": i + 1, "max_depth_m": 30.0, "battery_soc": 0.9,
        "arrivals_s": arrivals, "dock_success": kw.get("dock"), "dock_attempts": kw.get("attempts"),
        "faults": [], "draw": {"x": float(i)}, "start_ne_m": [0.0, 0.0],
        "route_ne_m": [[0.0, 600.0]],
        "track": {"t_s": t, "north_m": [float(i) * 10.0] * len(t),
                  "east_m": [x * 600.0 / duration for x in t], "depth_m": [10.0] * len(t)},
    }  # fmt: skip


def test_aggregate_against_hand_computed_percentiles() -> None:
    members = [
        _member(0, "completed", 600.0, [600.0], dock=True, attempts=1),
        _member(1, "completed", 720.0, [720.0], dock=False, attempts=4),
        _member(2, "aborted", 300.0, [], reason="leak at 100 s"),
        _member(3, "completed", 900.0, [900.0], dock=True, attempts=2),
        failed_member(4, 4, RuntimeError("worker died")),
    ]
    a = aggregate(members)
    assert a["members"] == 5 and a["flown"] == 4
    assert a["errors"] == [{"index": 4, "seed": 4, "error": "RuntimeError: worker died"}]
    assert a["status"] == {"completed": 3, "aborted": 1, "error": 1}
    assert a["abort_rate"] == 0.25 and a["abort_reasons"] == {"leak at 100 s": 1}
    arr = a["arrival_s"][0]
    # sorted 600, 720, 900: the median is 720; p25 = 600 + 0.5 * 120 = 660; p95 = 720 + 0.9 * 180
    assert arr["reached"] == 3 and arr["p50"] == 720.0 and arr["p25"] == 660.0
    assert arr["p95"] == pytest.approx(882.0) and arr["mean"] == pytest.approx(740.0)
    # energies 1000, 2000, 3000, 4000: p5 = 1000 + 0.15 * 1000, p75 = 3000 + 0.25 * 1000
    assert a["energy_j"]["p5"] == pytest.approx(1150.0) and a["energy_j"]["p75"] == 3250.0
    assert a["dock"]["members"] == 3 and a["dock"]["success_rate"] == pytest.approx(2 / 3)
    assert a["dock"]["attempts"]["p50"] == 2.0
    c = a["corridor_time"]
    # at 240 s all four fly (north 0, 10, 20, 30): median 15, p5 = 0 + 0.15 * 10; at 660 s two
    k = c["t_s"].index(240.0)
    assert c["members"][k] == 4 and c["north_m"]["p50"][k] == 15.0
    assert c["north_m"]["p5"][k] == pytest.approx(1.5)
    assert c["members"][c["t_s"].index(660.0)] == 2  # members 1 (to 720 s) and 3
    assert c["north_m"]["p50"][c["t_s"].index(900.0)] == 30.0
    assert c["north_m"]["p50"][-1] is not None


def test_leg_corridor_measures_cross_track_to_the_right() -> None:
    # a leg due east: a member 10 m north of it is 10 m to its left (negative)
    legs = leg_corridors([_member(1, "completed", 600.0, [600.0])], bins=4)
    assert len(legs) == 1 and legs[0]["to_ne_m"] == [0.0, 600.0]
    assert legs[0]["cross_track_m"]["p50"] == pytest.approx([-10.0] * 4)


def test_leg_corridor_of_a_short_leg_fills_every_bin_from_few_samples() -> None:
    """A 600 m leg flown in 240 s sampled every 60 s: five samples for twenty bins. A member on
    a slant from 0 to 20 m right of the leg reads the slant at every bin centre."""
    m = _member(0, "completed", 240.0, [240.0])
    t = m["track"]["t_s"]
    m["track"]["north_m"] = [-20.0 * x / 240.0 for x in t]  # drifting south: to the right
    legs = leg_corridors([m], bins=20)
    centres = legs[0]["along_fraction"]
    assert legs[0]["members"] == [1] * 20
    assert legs[0]["cross_track_m"]["p50"] == pytest.approx([20.0 * c for c in centres])


def test_stats_skip_missing_and_time_corridor_of_nothing() -> None:
    assert ens_stats([None, 1.0, 3.0])["p50"] == 2.0  # type: ignore[list-item]
    assert ens_stats([]) == {"n": 0}
    assert time_corridor([]) == {"t_s": [], "members": []}


def test_members_csv_has_draws_and_arrivals() -> None:
    text = members_csv([_member(1, "completed", 600.0, [600.0]), failed_member(0, 9, "boom")])
    lines = text.strip().splitlines()
    header = lines[0].split(",")
    assert "draw.x" in header and "arrival_wp0_s" in header
    assert lines[1].startswith("0,9,error,,boom")
    assert lines[2].split(",")[header.index("arrival_wp0_s")] == "600.0"


# sweeps ------------------------------------------------------------------------------------------
def test_sweep_points_match_direct_steady_glides() -> None:
    spec = parse_sweep(
        {"name": "glides", "evaluate": "steady_glide", "vehicle": "slocum",
         "grid": {"pitch_deg": [-20, -30], "net_buoyancy_kg": [-0.1, -0.2]},
         "outputs": ["speed_mps", "glide_angle_deg", "horizontal_speed_mps"]}
    )  # fmt: skip
    plan = prepare(spec)
    points = sweep_points(spec)
    assert len(points) == 4 and points[1] == {"pitch_deg": -20, "net_buoyancy_kg": -0.2}
    vehicle = sim_core.load_vehicle("slocum")
    for i, point in enumerate(points):
        r = evaluate_point(plan, i, point)
        assert r["error"] is None
        g = sim_core.steady_glide(
            vehicle, pitch_rad=math.radians(point["pitch_deg"]),
            net_buoyancy_kg=point["net_buoyancy_kg"],
        )  # fmt: skip
        assert r["outputs"]["speed_mps"] == pytest.approx(g.speed_mps, rel=1e-9)
        assert r["outputs"]["glide_angle_deg"] == pytest.approx(math.degrees(g.glide_angle_rad))


def test_sweep_over_a_vehicle_path_and_held_elevator() -> None:
    spec = parse_sweep(
        {"name": "mass", "evaluate": "steady_glide", "vehicle": "thauv-180",
         "fixed": {"net_buoyancy_kg": -0.3, "moving_mass_x_m": 0.0, "elevator_deg": 5},
         "grid": {"vehicle.control_surfaces[elevators].coefficients.pitch": [-0.5, -1.0]},
         "outputs": ["pitch_deg"]}
    )  # fmt: skip
    plan = prepare(spec)
    results = [evaluate_point(plan, i, p) for i, p in enumerate(sweep_points(spec))]
    assert all(r["error"] is None for r in results)
    doc = read_vehicle_document("thauv-180")
    set_path(doc, "control_surfaces[elevators].coefficients.pitch", -1.0)
    direct = sim_core.steady_glide(
        sim_core.Vehicle(sim_core.parse_vehicle(doc)), net_buoyancy_kg=-0.3,
        moving_mass_x_m=0.0, held=Controls(elevator_rad=math.radians(5)),
    )  # fmt: skip
    assert results[1]["outputs"]["pitch_deg"] == pytest.approx(math.degrees(direct.pitch_rad))
    assert results[0]["outputs"]["pitch_deg"] != pytest.approx(results[1]["outputs"]["pitch_deg"])


def test_spiral_and_plan_evaluations(tmp_path: Path) -> None:
    spiral = prepare(parse_sweep(
        {"name": "s", "evaluate": "steady_spiral", "vehicle": "hsug",
         "fixed": {"net_buoyancy_kg": -1.025, "moving_mass_x_m": 0.0},
         "grid": {"moving_mass_roll_deg": [20]}, "outputs": ["turn_radius_m"]}
    ))  # fmt: skip
    r = evaluate_point(spiral, 0, sweep_points(spiral.spec)[0])
    direct = sim_core.steady_spiral(
        sim_core.load_vehicle("hsug"), net_buoyancy_kg=-1.025, moving_mass_x_m=0.0,
        moving_mass_roll=math.radians(20),
    )  # fmt: skip
    assert r["outputs"]["turn_radius_m"] == pytest.approx(direct.turn_radius_m)
    plan = prepare(parse_sweep(
        {"name": "p", "evaluate": "plan", "mission": SHORT,
         "grid": {"mission.behaviours[0].profile.bottom_depth_m": [20, 40]},
         "outputs": ["duration_s", "energy_used_j"]}
    ))  # fmt: skip
    a, b = (evaluate_point(plan, i, p) for i, p in enumerate(sweep_points(plan.spec)))
    assert a["error"] is None and b["error"] is None
    assert a["outputs"]["duration_s"] != b["outputs"]["duration_s"]


def test_a_point_that_fails_is_reported_not_raised() -> None:
    plan = prepare(parse_sweep(
        {"name": "x", "evaluate": "steady_glide", "vehicle": "hsug",
         "grid": {"pitch_deg": [-60], "buoyancy_volume_l": [-0.43]}, "outputs": ["speed_mps"]}
    ))  # fmt: skip
    r = evaluate_point(plan, 0, sweep_points(plan.spec)[0])
    assert r["outputs"] == {} and "battery.translation" in r["error"]


@pytest.mark.parametrize(
    ("doc", "where", "reason"),
    [
        ({"evaluate": "steady_glide", "vehicle": "slocum", "grid": {"pitch": [1]},
          "outputs": ["speed_mps"]}, "grid.pitch", "parameter 'pitch'"),
        ({"evaluate": "steady_glide", "vehicle": "slocum", "outputs": ["turn_radius_m"]},
         "outputs[0]", "output 'turn_radius_m'"),
        ({"evaluate": "mission", "outputs": ["duration_s"]}, "mission", "needs a mission"),
        ({"evaluate": "steady_glide", "vehicle": "slocum", "grid": {"pitch_deg": []},
          "outputs": ["speed_mps"]}, "grid.pitch_deg", "needs at least one value"),
        ({"evaluate": "warp", "vehicle": "slocum", "outputs": ["x"]}, "evaluate", "Input should"),
    ],
)  # fmt: skip
def test_bad_sweep_specs_name_the_problem(doc: dict, where: str, reason: str) -> None:
    with pytest.raises(SweepError) as e:
        parse_sweep({"name": "bad", **doc})
    assert e.value.field == where and reason in str(e.value)


def test_set_path_errors_name_the_path() -> None:
    doc = read_vehicle_document("slocum")
    with pytest.raises(ValueError, match="no item named 'nope'"):
        set_path(doc, "moving_masses[nope].mass_kg", 1.0)
    with pytest.raises(ValueError, match=r"hull\.nothing: no such field"):
        set_path(doc, "hull.nothing.value", 1.0)


def test_example_sweeps_load() -> None:
    for path in sorted(SWEEPS.glob("*.yaml")):
        plan = load_sweep(path)
        assert plan.spec.plots and sweep_points(plan.spec)


def test_example_perturbations_validate() -> None:
    for path in sorted((ROOT / "missions" / "examples" / "ensembles").glob("*.yaml")):
        p = Perturbations.model_validate(yaml.safe_load(path.read_text()))
        assert p.current.scale is not None and p.faults

"""The command line: JSON contracts of vehicles, steady-glide, steady-spiral, simulate."""

import csv
import json
import math
import subprocess
import sys

import pytest

import sim_core

GLIDE_KEYS = {
    "alpha_deg", "pitch_deg", "glide_angle_deg", "speed_mps", "horizontal_speed_mps",
    "vertical_speed_mps", "net_buoyancy_kg", "moving_mass_x_m",
}  # fmt: skip


def cli(*args: str) -> dict:
    r = subprocess.run(
        [sys.executable, "-m", "server.cli", *args, "--json"],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def test_vehicles_lists_presets():
    names = [v["name"] for v in cli("vehicles")["vehicles"]]
    assert names == sim_core.list_vehicles() and "slocum" in names


def test_steady_glide_modes_agree():
    a = cli("steady-glide", "--vehicle", "slocum", "--glide-angle-deg", "-30", "--speed-mps",
            "0.35", "--water-density-kgm3", "1025")  # fmt: skip
    assert a.keys() >= GLIDE_KEYS
    water = ("--water-density-kgm3", "1025")
    b = cli("steady-glide", "--vehicle", "slocum", "--pitch-deg", str(a["pitch_deg"]),
            "--net-buoyancy-kg", str(a["net_buoyancy_kg"]), *water)  # fmt: skip
    c = cli("steady-glide", "--vehicle", "slocum", "--net-buoyancy-kg", str(a["net_buoyancy_kg"]),
            "--moving-mass-x-m", str(a["moving_mass_x_m"]), *water)  # fmt: skip
    for other in (b, c):
        assert other["speed_mps"] == pytest.approx(0.35, rel=1e-6)
        assert other["glide_angle_deg"] == pytest.approx(-30.0, abs=1e-6)
    assert a["horizontal_speed_mps"] == pytest.approx(0.35 * math.cos(math.radians(30)))


def test_steady_spiral_keys():
    s = cli("steady-spiral", "--vehicle", "slocum", "--net-buoyancy-kg", "-0.1",
            "--moving-mass-x-m", "0.02", "--moving-mass-roll-deg", "25")  # fmt: skip
    assert GLIDE_KEYS | {"roll_deg", "turn_rate_dps", "turn_radius_m"} <= s.keys()
    assert s["turn_radius_m"] == pytest.approx(
        s["horizontal_speed_mps"] / math.radians(abs(s["turn_rate_dps"])), rel=1e-9
    )


def test_simulate_json_and_csv(tmp_path):
    out = tmp_path / "run.csv"
    s = cli("simulate", "--vehicle", "slocum", "--net-buoyancy-kg", "-0.1", "--moving-mass-x-m",
            "0.02", "--duration-s", "600", "--dt", "0.1", "--current-ned-mps", "0.1,0.05,0",
            "--out", str(out), "--record-dt", "1")  # fmt: skip
    keys = GLIDE_KEYS | {"depth_m", "position_ned_m", "energy_used_j", "steps", "wall_s"}
    assert keys <= s.keys()
    assert s["steps"] == 6000 and s["depth_m"] > 50
    assert s["energy_used_j"] >= 600.0  # at least the hotel load for 600 s
    rows = list(csv.DictReader(out.open()))
    assert len(rows) == 601
    assert float(rows[-1]["depth_m"]) == pytest.approx(s["depth_m"], abs=1e-3)


def test_demo_runs():
    d = cli("demo")
    assert d["dive"]["depth_m"] > 10 and any(r["vehicle"] == "slocum" for r in d["steady_glides"])


def test_vehicle_schema_exports():
    schema = cli("schema", "vehicle")
    assert "hull" in schema["properties"] and "schema" in schema["properties"]


@pytest.mark.parametrize("suffix", [".yaml", ".json"])
def test_files_nested_absurdly_deep_exit_2_with_the_reason(tmp_path, suffix):
    """Python's parsers recurse: a file nested thousands deep is refused, not a traceback."""
    deep = "[" * 5000 + "]" * 5000
    mission = tmp_path / f"deep{suffix}"
    mission.write_text('{"schema": "glidestation.mission/1", "behaviours": ' + deep + "}")
    vehicle = tmp_path / f"vehicle{suffix}"
    vehicle.write_text('{"extends": "slocum", "hull": ' + deep + "}")
    for args in (("validate", str(mission)), ("plan", str(mission)),
                 ("steady-glide", "--vehicle", str(vehicle), "--pitch-deg", "-25",
                  "--net-buoyancy-kg", "-0.1")):  # fmt: skip
        r = subprocess.run([sys.executable, "-m", "server.cli", *args], capture_output=True,
                           text=True, timeout=120)  # fmt: skip
        assert r.returncode == 2, (args, r.stderr[-500:])
        assert "nested too deeply" in r.stderr and "Traceback" not in r.stderr, r.stderr[-500:]

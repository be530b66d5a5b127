"""The bundled synthetic sites: their seabeds follow their recipes, and missions name them."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

import sim_core
from missions.validation import MissionError, load_mission, parse_mission, resolve
from sim_core.errors import GlideStationError
from sim_core.sites import SITES_DIR


def test_every_site_loads_with_a_seabed_and_its_source() -> None:
    assert set(sim_core.sites()) >= {"shelf-break", "seamount", "dock-basin"}
    for name in sim_core.sites():
        env = sim_core.load_site(name)
        assert env.bathymetry is not None and np.all(np.array(env.bathymetry.depth_m) > 0)
        assert "synthetic" in sim_core.site_summary(name)["source"]
        assert sim_core.Environment.model_validate(sim_core.site_document(name)) == env


def test_seabeds_match_their_closed_forms() -> None:
    shelf = sim_core.load_site("shelf-break").bathymetry
    # the tanh break is halfway between shelf and deep water at its centre, 5 km east
    assert shelf.depth_at(0.0, 5000.0) == pytest.approx(0.5 * (80 + 1200), rel=1e-9)
    assert shelf.depth_at(0.0, -10000.0) == pytest.approx(80.0, abs=1e-3)
    mount = sim_core.load_site("seamount").bathymetry
    assert mount.depth_at(0.0, 0.0) == pytest.approx(500.0)
    # one radius out the mound has fallen to 1/e of its height
    assert mount.depth_at(4000.0, 0.0) == pytest.approx(2000 - 1500 / np.e, rel=1e-3)
    basin = sim_core.load_site("dock-basin").bathymetry
    assert basin.depth_at(1000.0, 0.0) == pytest.approx(50.0)


def test_unknown_site_names_the_field() -> None:
    with pytest.raises(GlideStationError) as e:
        sim_core.load_site("atlantis")
    assert e.value.field == "environment" and "shelf-break" in e.value.message


def test_a_mission_flies_over_a_named_site(tmp_path: Path) -> None:
    doc = yaml.safe_load(Path("missions/examples/slocum_route.yaml").read_text())
    doc["environment"] = "shelf-break"
    path = tmp_path / "m.yaml"
    path.write_text(yaml.safe_dump(doc))
    mission = load_mission(path)
    assert mission.environment == sim_core.load_site("shelf-break")
    resolve(mission)  # the route stays on the grid and above the seabed
    with pytest.raises(MissionError) as e:
        parse_mission({**doc, "environment": "atlantis"})
    assert e.value.issues[0].path == "environment" and e.value.issues[0].value == "atlantis"
    assert all(p.suffix == ".yaml" for p in SITES_DIR.iterdir())

"""The simulated CTD: the environment's water through gsw, with noise, a rate and a seed."""

import gsw
import numpy as np
import pytest

from sim_core import Environment
from sim_core.environment import Teos10Density
from sim_core.errors import GlideStationError
from sim_core.sensors import Ctd, SensorSuite, water_at

WATER = Environment(
    density=Teos10Density(
        depth_m=[0.0, 50.0, 200.0],
        practical_salinity=[34.0, 34.8, 35.1],
        temperature_c=[20.0, 14.0, 9.0],
        latitude_deg=40.5,
        longitude_deg=-70.0,
    )
)
DEPTHS = np.array([0.0, 10.0, 25.0, 50.0, 120.0, 200.0, 400.0])


def _scan(ctd: Ctd, depth: float, seed: int = 0, env: Environment = WATER):
    return ctd.update_at(0.0, depth, env, np.random.default_rng(seed))


def test_noiseless_ctd_reads_the_profile_and_salinity_comes_back_from_conductivity():
    ctd = Ctd(0.0, 0.0, 0.0)
    pressure, temperature, salinity = water_at(WATER, DEPTHS)
    assert temperature == pytest.approx(np.interp(DEPTHS, [0, 50, 200], [20, 14, 9]))
    for i, depth in enumerate(DEPTHS):
        ctd.reset()
        s = _scan(ctd, float(depth))
        assert s.temperature_c == pytest.approx(temperature[i])
        assert s.practical_salinity == pytest.approx(salinity[i], abs=1e-9)
        assert s.pressure_dbar == pytest.approx(pressure[i])
        # gsw round trip: conductivity (mS/cm = 10 S/m) back to the environment's salinity
        back = gsw.SP_from_C(s.conductivity_spm * 10.0, s.temperature_c, s.pressure_dbar)
        assert back == pytest.approx(salinity[i], abs=1e-9)
    # seawater at 35 and 15 °C conducts about 4.3 S/m; the gauge reads ~1 dbar per metre
    assert 3.5 < _scan(Ctd(0, 0, 0), 50.0).conductivity_spm < 5.5
    assert pressure[DEPTHS == 200.0][0] == pytest.approx(
        gsw.p_from_z(-200.0, 40.5), rel=0.01
    )  # the hydrostatic table agrees with gsw's pressure to within its gravity model


def test_noise_statistics_and_salinity_follows_the_measured_values():
    ctd = Ctd(temperature_noise_std_c=0.01, conductivity_noise_std_spm=0.002,
              pressure_noise_std_dbar=0.5, rate_hz=1.0)  # fmt: skip
    rng = np.random.default_rng(7)
    _, t_true, s_true = water_at(WATER, np.array([80.0]))
    scans = [ctd.update_at(float(t), 80.0, WATER, rng) for t in range(4000)]
    t = np.array([s.temperature_c for s in scans])
    c = np.array([s.conductivity_spm for s in scans])
    p = np.array([s.pressure_dbar for s in scans])
    sp = np.array([s.practical_salinity for s in scans])
    assert t.std() == pytest.approx(0.01, rel=0.1) and t.mean() == pytest.approx(
        t_true[0], abs=1e-3
    )
    assert c.std() == pytest.approx(0.002, rel=0.1)
    assert p.std() == pytest.approx(0.5, rel=0.1)
    # salinity is computed from the noisy readings, not copied from the truth
    assert np.allclose(sp, gsw.SP_from_C(c * 10.0, t, p), atol=1e-9)
    assert sp.std() > 0.005 and sp.mean() == pytest.approx(s_true[0], abs=2e-3)


def test_rate_holds_scans_and_a_seed_reproduces_them():
    ctd = Ctd(rate_hz=0.5)
    rng = np.random.default_rng(3)
    first = ctd.update_at(0.0, 30.0, WATER, rng)
    assert ctd.update_at(1.0, 31.0, WATER, rng) is first  # held between scans
    assert ctd.update_at(2.0, 32.0, WATER, rng) is not first

    def readings(seed: int) -> list:
        suite = SensorSuite(seed=seed, ctd=Ctd())
        x = np.zeros(13)
        x[3] = 1.0
        out = []
        for k in range(5):
            x[2] = 5.0 * k
            out.append(suite.read(float(k), x, WATER).ctd)
        return out

    assert readings(11) == readings(11) and readings(11) != readings(12)


def test_constant_density_water_has_no_temperature_or_salinity():
    s = _scan(Ctd(), 20.0, env=Environment.constant(1025.0))
    assert s.temperature_c is None and s.conductivity_spm is None and s.practical_salinity is None
    assert s.pressure_dbar == pytest.approx(1025.0 * 9.81 * 20.0 / 1e4, abs=0.3)


def test_settings_are_checked():
    with pytest.raises(GlideStationError, match="temperature_noise_std_c"):
        Ctd(temperature_noise_std_c=-1.0)
    with pytest.raises(GlideStationError, match="rate_hz"):
        Ctd(rate_hz=0.0)

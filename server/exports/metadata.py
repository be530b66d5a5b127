"""What both export conventions say about a run: names, provenance and the plain statement
that every value in the file is simulated."""

from __future__ import annotations

from datetime import UTC, datetime
from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as package_version

import numpy as np

from .series import RunSeries

CREATOR = "Glide Station"
SIMULATED = (
    "SIMULATED DATA, not observations: every value comes from a Glide Station simulation of "
    "the vehicle flying the mission in a modelled environment."
)
INSTRUMENTS = (
    "Simulated instruments: a CTD reads the environment's temperature and salinity profile "
    "with white noise (salinity computed from the simulated conductivity, temperature and "
    "pressure with TEOS-10), GPS gives positions only while the hull is at the surface, "
    "dead reckoning from heading, pitch and speed through the water gives them under water "
    "and the depth-averaged current from each dive."
)
# quality flags (the DAC's and Argo's scale): no QC test runs on simulated values, so a value
# present is 0, a dead-reckoned position 8 (estimated, not measured) and a missing one 9
NO_QC, ESTIMATED, MISSING = 0, 8, 9
QC_MEANINGS = (
    "no_qc_performed good_data probably_good_data bad_data_that_are_potentially_correctable "
    "bad_data value_changed not_used not_used interpolated_value missing_value"
)
# the NCEI platform types the Glider DAC accepts, by the preset they describe
_PLATFORM_TYPES = {"slocum": "Slocum Glider", "seaglider": "Seaglider",
                   "spray": "Spray Glider", "seaexplorer": "SeaExplorer"}  # fmt: skip


def source(series: RunSeries) -> str:
    return f"{SIMULATED} Run {series.run_id} of mission '{series.mission.name}' ({series.status})."


def platform_type(vehicle: str) -> str:
    """The Glider DAC's platform type for a vehicle; others are named as what they are."""
    for key, name in _PLATFORM_TYPES.items():
        if key in vehicle.lower():
            return name
    return f"Simulated glider ({vehicle})"


def trajectory_name(series: RunSeries) -> str:
    """``<vehicle>-<start yyyymmddTHHMM>-run<id>``, unique per run of one server."""
    return f"{series.mission.vehicle}-{series.started_at:%Y%m%dT%H%M}-run{series.run_id}"


def software_version() -> str:
    try:
        return package_version("glidestation")
    except PackageNotFoundError:  # an uninstalled checkout
        return "unknown"


def history(now: datetime) -> str:
    return (
        f"{now:%Y-%m-%dT%H:%M:%SZ} exported by Glide Station {software_version()} "
        "from the run's full-rate trajectory"
    )


def utc(seconds: float) -> datetime:
    return datetime.fromtimestamp(seconds, UTC)


def sea_name(lat_deg: float, lon_deg: float) -> str:
    """The ocean basin of a point in the NCEI sea names list: coarse, by latitude and longitude
    bands (a mission site has no sea name of its own)."""
    lon = (lon_deg + 180.0) % 360.0 - 180.0
    north = lat_deg >= 0
    if lat_deg >= 66:
        return "Arctic Ocean"
    if lat_deg <= -60:
        return "Southern Ocean"
    if (-80 if lat_deg >= 9 else -70) <= lon < 20:
        return "North Atlantic Ocean" if north else "South Atlantic Ocean"
    if 20 <= lon < (100 if lat_deg >= 24 else 147):
        return "Indian Ocean"
    return "North Pacific Ocean" if north else "South Pacific Ocean"


def present(values: np.ndarray) -> np.ndarray:
    """The quality flags of simulated values: NO_QC where there is one, MISSING where not."""
    return np.where(np.isfinite(values), NO_QC, MISSING).astype(np.int8)

"""IOOS National Glider DAC 2.0 trajectory file of a run.

The DAC's variables and attributes (https://ioos.github.io/glider-dac/), in one file for the
whole run rather than one per profile: every sample is a row on the ``time`` dimension, and
the profile variables (``profile_id``, ``profile_time``, ``profile_lat``, ``profile_lon``) and
the depth-averaged current of the dive (``time_uv``, ``lat_uv``, ``lon_uv``, ``u``, ``v``) are
given on every row of their profile, as the DAC's aggregated trajectory datasets carry them;
rows outside a profile hold fill values there.

Quality flags: no QC test runs on simulated values, so values present are flagged 0
(no_qc_performed), dead-reckoned positions 8 (interpolated_value, the DAC's flag for a value
that is estimated rather than measured) and missing values 9.
"""

from __future__ import annotations

from datetime import UTC, datetime
from typing import Any

import netCDF4
import numpy as np

from .metadata import (
    CREATOR,
    ESTIMATED,
    INSTRUMENTS,
    MISSING,
    NO_QC,
    QC_MEANINGS,
    SIMULATED,
    history,
    platform_type,
    present,
    sea_name,
    software_version,
    source,
    trajectory_name,
    utc,
)
from .netcdf import add_variable, to_bytes
from .series import RunSeries

FORMAT_VERSION = "IOOS_Glider_NetCDF_v2.0.nc"
TIME_UNITS = "seconds since 1970-01-01T00:00:00Z"
_T = ("time",)


def _qc(ds: netCDF4.Dataset, name: str, standard_name: str, flags: np.ndarray) -> None:
    add_variable(ds, f"{name}_qc", "i1", _T, flags.astype(np.int8), {
        "long_name": f"{name} Quality Flag", "standard_name": f"{standard_name} status_flag",
        "flag_meanings": QC_MEANINGS, "flag_values": np.arange(10), "valid_min": 0,
        "valid_max": 9,
    })  # fmt: skip


def _common(std: str, units: str, long_name: str, comment: str, **more: Any) -> dict[str, Any]:
    return {"standard_name": std, "units": units, "long_name": long_name, "comment": comment,
            "platform": "platform", **more}  # fmt: skip


def _measured(
    name: str,
    std: str,
    units: str,
    long_name: str,
    comment: str,
    accuracy: float,
    valid: tuple[float, float],
    observation: str = "measured",
) -> dict[str, Any]:
    return _common(
        std, units, long_name, comment, accuracy=accuracy, precision=accuracy,
        resolution=accuracy, instrument="instrument_ctd", observation_type=observation,
        ancillary_variables=f"{name}_qc", valid_min=valid[0], valid_max=valid[1],
    )  # fmt: skip


def _profile_columns(s: RunSeries) -> dict[str, np.ndarray]:
    """The per-profile variables spread over the rows of each profile (NaN outside)."""
    n = len(s.t_s)
    names = ("profile_time", "profile_lat", "profile_lon", "time_uv", "lat_uv", "lon_uv", "u", "v")
    out = {k: np.full(n, np.nan) for k in names}
    p = s.profiles
    for k in range(p.count):
        rows = slice(int(p.first[k]), int(p.last[k]) + 1)
        out["profile_time"][rows] = s.time_s[rows].mean()
        out["profile_lat"][rows] = s.lat_deg[rows].mean()
        out["profile_lon"][rows] = s.lon_deg[rows].mean()
        dive = s.dive_at(float(s.t_s[rows].mean()))
        if dive is not None:
            out["time_uv"][rows] = s.started_at.timestamp() + 0.5 * (dive.start_s + dive.end_s)
            out["lat_uv"][rows], out["lon_uv"][rows] = dive.mid_lat_deg, dive.mid_lon_deg
            out["u"][rows], out["v"][rows] = dive.u_mps, dive.v_mps
    return out


def _globals(s: RunSeries, now: datetime) -> dict[str, str | float]:
    m = s.mission
    t0, t1 = utc(float(s.time_s[0])), utc(float(s.time_s[-1]))
    stamp = f"{now:%Y-%m-%dT%H:%M:%SZ}"
    name = trajectory_name(s)
    return {
        "Conventions": "CF-1.6, Unidata Dataset Discovery v1.0",
        "Metadata_Conventions": "CF-1.6, Unidata Dataset Discovery v1.0",
        "featureType": "trajectory",
        "cdm_data_type": "Trajectory",
        "format_version": FORMAT_VERSION,
        "title": f"SIMULATED glider trajectory: {m.name} ({m.vehicle})",
        "summary": f"{SIMULATED} {INSTRUMENTS}",
        "comment": f"{SIMULATED} Do not use as observations or submit to a data assembly centre.",
        "source": source(s),
        "platform_type": platform_type(m.vehicle),
        "id": name,
        "naming_authority": "org.glidestation",
        "processing_level": "Simulated: no observations and no quality control (flags 0, 8, 9)",
        "project": "Glide Station simulation",
        "institution": "Glide Station (simulation)",
        "creator_name": CREATOR, "creator_email": "none (simulated data)",
        "creator_url": "none (simulated data)",
        "publisher_name": CREATOR, "publisher_email": "none (simulated data)",
        "publisher_url": "none (simulated data)",
        "contributor_name": CREATOR, "contributor_role": "simulation software",
        "date_created": stamp, "date_issued": stamp, "date_modified": stamp,
        "history": history(now),
        "keywords": "Simulated, Oceans > Ocean Temperature > Water Temperature, "
                    "Oceans > Salinity/Density > Salinity, Gliders",
        "keywords_vocabulary": "GCMD Science Keywords",
        "license": "Simulated data; no restrictions.",
        "metadata_link": "none (simulated data)",
        "references": "https://ioos.github.io/glider-dac/ngdac-netcdf-file-format-version-2.html",
        "standard_name_vocabulary": "CF Standard Name Table v27",
        "sea_name": sea_name(m.origin.lat_deg, m.origin.lon_deg),
        "wmo_id": "none (simulated platform)",
        "ioos_regional_association": "none (simulated data)",
        "software_version": software_version(),
        "time_coverage_start": f"{t0:%Y-%m-%dT%H:%M:%SZ}",
        "time_coverage_end": f"{t1:%Y-%m-%dT%H:%M:%SZ}",
        "geospatial_lat_min": float(np.nanmin(s.lat_deg)),
        "geospatial_lat_max": float(np.nanmax(s.lat_deg)),
        "geospatial_lon_min": float(np.nanmin(s.lon_deg)),
        "geospatial_lon_max": float(np.nanmax(s.lon_deg)),
        "geospatial_vertical_min": float(np.nanmin(s.depth_m)),
        "geospatial_vertical_max": float(np.nanmax(s.depth_m)),
        "geospatial_vertical_units": "m", "geospatial_vertical_positive": "down",
    }  # fmt: skip


def _write(ds: netCDF4.Dataset, s: RunSeries, now: datetime) -> None:
    ds.setncatts(_globals(s, now))
    name = trajectory_name(s)
    ds.createDimension("time", len(s.t_s))
    ds.createDimension("traj_strlen", len(name))
    traj = ds.createVariable("trajectory", "S1", ("traj_strlen",))
    traj.setncatts({"cf_role": "trajectory_id", "long_name": "Trajectory/Deployment Name",
                    "comment": f"{SIMULATED} One run of the mission."})  # fmt: skip
    traj[:] = netCDF4.stringtochar(np.array([name], dtype=f"S{len(name)}"))

    add_variable(ds, "time", "f8", _T, s.time_s, {
        "standard_name": "time", "units": TIME_UNITS, "calendar": "gregorian",
        "long_name": "Time", "observation_type": "measured", "axis": "T",
        "ancillary_variables": "time_qc",
        "comment": "Simulated: the run's start (wall clock, UTC) plus its simulation time",
    }, fill=False)  # fmt: skip
    _qc(ds, "time", "time", np.full(len(s.t_s), NO_QC))

    position_flags = np.where(s.gps, NO_QC, ESTIMATED)
    where = ("Simulated: a GPS fix while the hull is at the surface (flag 0), else dead "
             "reckoning from heading, pitch and speed through the water (flag 8)")  # fmt: skip
    for var, std, units, long_name, valid, values in (
        ("lat", "latitude", "degrees_north", "Latitude", (-90.0, 90.0), s.lat_deg),
        ("lon", "longitude", "degrees_east", "Longitude", (-180.0, 180.0), s.lon_deg),
    ):
        add_variable(ds, var, "f8", _T, values, _common(
            std, units, long_name, where, ancillary_variables=f"{var}_qc",
            coordinate_reference_frame="urn:ogc:crs:EPSG::4326", observation_type="measured",
            reference="WGS84", valid_min=valid[0], valid_max=valid[1],
            axis="Y" if var == "lat" else "X",
        ))  # fmt: skip
        _qc(ds, var, std, position_flags)

    add_variable(ds, "pressure", "f8", _T, s.pressure_dbar, _measured(
        "pressure", "sea_water_pressure", "dbar", "Pressure",
        "Simulated CTD pressure: the environment's hydrostatic pressure with noise", 0.05,
        (0.0, 2000.0)) | {"positive": "down", "reference_datum": "sea-surface"})  # fmt: skip
    _qc(ds, "pressure", "sea_water_pressure", present(s.pressure_dbar))
    add_variable(ds, "depth", "f8", _T, s.depth_m, _measured(
        "depth", "depth", "m", "Depth", "Simulated: the vehicle's true depth in the simulation",
        0.01, (0.0, 11000.0), observation="calculated",
    ) | {"positive": "down", "reference_datum": "sea-surface", "axis": "Z"})  # fmt: skip
    _qc(ds, "depth", "depth", present(s.depth_m))

    ctd = "Simulated CTD in the mission environment's water"
    for var, std, units, long_name, accuracy, valid, values, observation in (
        ("temperature", "sea_water_temperature", "degrees_C", "Temperature", 0.002,
         (-5.0, 40.0), s.temperature_c, "measured"),
        ("conductivity", "sea_water_electrical_conductivity", "S m-1", "Conductivity", 0.0003,
         (0.0, 10.0), s.conductivity_spm, "measured"),
        ("salinity", "sea_water_practical_salinity", "1", "Practical Salinity", 0.005,
         (0.0, 42.0), s.salinity, "calculated"),
        ("density", "sea_water_density", "kg m-3", "In-situ Density", 0.01,
         (900.0, 1100.0), s.density_kgm3, "calculated"),
    ):  # fmt: skip
        add_variable(
            ds,
            var,
            "f8",
            _T,
            values,
            _measured(var, std, units, long_name, ctd, accuracy, valid, observation),
        )
        _qc(ds, var, std, present(values))

    p = s.profiles
    n_profiles = max(p.count, 1)
    add_variable(ds, "profile_id", "i4", _T, np.ma.masked_less(p.index, 0), {
        "long_name": "Profile ID", "valid_min": 0, "valid_max": n_profiles - 1,
        "comment": "Simulated: 0-based number of the descent or ascent the row belongs to "
                   "(from the vertical speed); fill between profiles",
    })  # fmt: skip
    cols = _profile_columns(s)
    in_profile = np.where(p.index >= 0, NO_QC, MISSING)
    for var, std, units, long_name, valid in (
        ("profile_time", "time", TIME_UNITS, "Profile Center Time", None),
        ("profile_lat", "latitude", "degrees_north", "Profile Center Latitude", (-90.0, 90.0)),
        ("profile_lon", "longitude", "degrees_east", "Profile Center Longitude", (-180.0, 180.0)),
        ("time_uv", "time", TIME_UNITS, "Depth-Averaged Time", None),
        ("lat_uv", "latitude", "degrees_north", "Depth-Averaged Latitude", (-90.0, 90.0)),
        ("lon_uv", "longitude", "degrees_east", "Depth-Averaged Longitude", (-180.0, 180.0)),
        ("u", "eastward_sea_water_velocity", "m s-1", "Depth-Averaged Eastward Sea Water "
         "Velocity", (-10.0, 10.0)),
        ("v", "northward_sea_water_velocity", "m s-1", "Depth-Averaged Northward Sea Water "
         "Velocity", (-10.0, 10.0)),
    ):  # fmt: skip
        uv = var in ("time_uv", "lat_uv", "lon_uv", "u", "v")
        comment = (
            "Simulated: from the dive's GPS fixes and dead reckoning (fix minus estimate over "
            "the dive time), at the middle of the dive; fill before the dive has surfaced"
            if uv else "Simulated: mean over the profile's rows"
        )  # fmt: skip
        attrs: dict[str, Any] = {"standard_name": std, "units": units, "long_name": long_name,
                                 "comment": comment, "observation_type": "calculated",
                                 "platform": "platform"}  # fmt: skip
        if valid is not None:
            attrs |= {"valid_min": valid[0], "valid_max": valid[1]}
        if units == TIME_UNITS:
            attrs["calendar"] = "gregorian"
        add_variable(ds, var, "f8", _T, cols[var], attrs)
        flags = present(cols[var]) if uv else in_profile
        _qc(ds, var, std, flags)

    platform = ds.createVariable("platform", "i4", (), fill_value=-999)
    platform.setncatts({
        "long_name": f"Simulated {s.mission.vehicle}", "type": "platform",
        "id": trajectory_name(s), "wmo_id": "none (simulated platform)",
        "instrument": "instrument_ctd",
        "comment": f"{SIMULATED} Vehicle preset or custom vehicle '{s.mission.vehicle}'.",
    })  # fmt: skip
    ctd_var = ds.createVariable("instrument_ctd", "i4", (), fill_value=-999)
    ctd_var.setncatts({
        "long_name": "Simulated CTD", "type": "instrument", "platform": "platform",
        "make_model": "Simulated CTD (Glide Station)", "serial_number": "none (simulated)",
        "calibration_date": "none (simulated)", "calibration_report": "none (simulated)",
        "factory_calibrated": "none (simulated)",
        "comment": f"{SIMULATED} {INSTRUMENTS}",
    })  # fmt: skip


def export(series: RunSeries) -> bytes:
    """The run as a Glider DAC 2.0 trajectory NetCDF file."""
    now = datetime.now(UTC)
    return to_bytes(lambda ds: _write(ds, series, now), "NETCDF4_CLASSIC")

"""OceanGliders OG1 (format 1.0) file of a run.

One ``N_MEASUREMENTS`` dimension with a row per sample; the variable names of the OG1
parameter vocabulary (http://vocab.nerc.ac.uk/collection/OG1/current/), each measured
variable pointing to it with ``vocabulary`` and to its quality flags ``<NAME>_QC``; GPS fixes
in ``TIME_GPS``/``LATITUDE_GPS``/``LONGITUDE_GPS`` (fill away from the surface); ``PHASE`` in
the OceanGliders phase vocabulary; platform and deployment as scalar variables; the CTD as
the sensor variable the measured variables name. Quality flags as in the Glider DAC file
(0 no QC on a simulated value, 8 a dead-reckoned position, 9 missing).
"""

from __future__ import annotations

from datetime import UTC, datetime
from typing import Any

import netCDF4
import numpy as np

from missions.behaviours.surface import AT_SURFACE_M

from .metadata import (
    CREATOR,
    ESTIMATED,
    INSTRUMENTS,
    MISSING,
    NO_QC,
    QC_MEANINGS,
    SIMULATED,
    history,
    present,
    software_version,
    source,
    trajectory_name,
    utc,
)
from .netcdf import add_variable, to_bytes
from .profiles import DOWN, UP
from .series import RunSeries

VOCABULARY = "http://vocab.nerc.ac.uk/collection/OG1/current/{}/"
TIME_UNITS = "seconds since 1970-01-01T00:00:00Z"
SENSOR = "SENSOR_CTD_SIMULATED"
_N = ("N_MEASUREMENTS",)
# OceanGliders phase vocabulary (vocabularyCollection/phase.md of the format manual)
UNKNOWN, ASCENT, DESCENT, SURFACING, INFLEXION = 0, 1, 2, 3, 5
PHASE_MEANINGS = "unknown ascent descent surfacing parking inflexion propelled transition"


def _date(t: datetime) -> str:
    return f"{t:%Y%m%dT%H%M%S}"  # the format OG1 asks for


def phase(s: RunSeries) -> np.ndarray:
    """Descent and ascent from the profiles, surfacing at the surface, inflexion under water
    between a descent and an ascent (or back), else unknown."""
    p = s.profiles
    n = len(s.t_s)
    out = np.where(s.depth_m < AT_SURFACE_M, SURFACING, UNKNOWN).astype(np.int8)
    if p.count == 0:
        return out
    inside = p.index >= 0
    direction = np.where(inside, p.direction[np.maximum(p.index, 0)], 0)
    out[direction == DOWN] = DESCENT
    out[direction == UP] = ASCENT
    # the nearest profile row before and after each row (-1 / n where there is none)
    rows = np.arange(n)
    before = np.maximum.accumulate(np.where(inside, rows, -1))
    after = np.minimum.accumulate(np.where(inside, rows, n)[::-1])[::-1]
    turn = (~inside) & (out == UNKNOWN) & (before >= 0) & (after < n)
    turn[turn] = direction[before[turn]] != direction[after[turn]]
    out[turn] = INFLEXION
    return out


def _measured(
    ds: netCDF4.Dataset,
    name: str,
    values: np.ndarray,
    flags: np.ndarray | None,
    attrs: dict[str, Any],
) -> None:
    attrs = {"vocabulary": VOCABULARY.format(name), **attrs}
    if flags is not None:
        attrs["ancillary_variables"] = f"{name}_QC"
    add_variable(ds, name, "f8", _N, values, attrs)
    if flags is not None:
        add_variable(ds, f"{name}_QC", "i1", _N, flags, {
            "long_name": f"{attrs['long_name']} quality flag", "standard_name": "status_flag",
            "flag_values": np.arange(10), "flag_meanings": QC_MEANINGS,
            "valid_min": 0, "valid_max": 9,
        })  # fmt: skip


def _string(ds: netCDF4.Dataset, name: str, value: str, attrs: dict[str, str]) -> None:
    var = ds.createVariable(name, str, ())
    var.setncatts(attrs)
    var[0] = value


def _scalar(ds: netCDF4.Dataset, name: str, value: float, attrs: dict[str, Any]) -> None:
    var = ds.createVariable(name, "f8", ())
    var.setncatts(attrs)
    var.assignValue(value)


def _globals(s: RunSeries, now: datetime) -> dict[str, str | float]:
    m = s.mission
    t0, t1 = utc(float(s.time_s[0])), utc(float(s.time_s[-1]))
    return {
        "Conventions": "CF-1.10, OG-1.0",
        "featureType": "trajectory",
        "title": f"SIMULATED glider trajectory: {m.name} ({m.vehicle})",
        "summary": f"{SIMULATED} {INSTRUMENTS}",
        "comment": f"{SIMULATED} Do not use as observations or submit to a data centre.",
        "source": source(s),
        "platform": "sub-surface gliders",
        "platform_vocabulary": "https://vocab.nerc.ac.uk/collection/L06/current/27/",
        "id": f"{trajectory_name(s)}_R",
        "contributor_name": CREATOR, "contributor_email": "none (simulated data)",
        "contributor_role": "simulation software",
        "contributor_role_vocabulary": "https://vocab.nerc.ac.uk/collection/W08/",
        "contributing_institutions": "Glide Station (simulation)",
        "contributing_institutions_role": "simulation software",
        "contributing_institutions_role_vocabulary": "https://vocab.nerc.ac.uk/collection/W08/",
        "rtqc_method": "none: simulated data, no quality control",
        "rtqc_method_doi": "none",
        "data_mode": "simulated (no real-time or delayed-mode observations)",
        "start_date": _date(t0),
        "date_created": _date(now), "date_modified": _date(now),
        "time_coverage_start": _date(t0), "time_coverage_end": _date(t1),
        "history": history(now),
        "software_version": software_version(),
        "geospatial_lat_min": float(np.nanmin(s.lat_deg)),
        "geospatial_lat_max": float(np.nanmax(s.lat_deg)),
        "geospatial_lon_min": float(np.nanmin(s.lon_deg)),
        "geospatial_lon_max": float(np.nanmax(s.lon_deg)),
    }  # fmt: skip


def _write(ds: netCDF4.Dataset, s: RunSeries, now: datetime) -> None:
    ds.setncatts(_globals(s, now))
    ds.createDimension("N_MEASUREMENTS", len(s.t_s))
    coords = "TIME LATITUDE LONGITUDE DEPTH"
    time = {"standard_name": "time", "units": TIME_UNITS, "calendar": "gregorian"}
    _measured(ds, "TIME", s.time_s, None, time | {
        "long_name": "time of measurement", "axis": "T", "observation_type": "measured",
        "comment": "Simulated: the run's start (wall clock, UTC) plus its simulation time",
    })  # fmt: skip
    flags = np.where(s.gps, NO_QC, ESTIMATED).astype(np.int8)
    where = ("Simulated: a GPS fix while the hull is at the surface, else dead reckoning "
             "(quality flag 8)")  # fmt: skip
    for axis, name, std, units, values in (("Y", "LATITUDE", "latitude", "degrees_north",
                                            s.lat_deg),
                                           ("X", "LONGITUDE", "longitude", "degrees_east",
                                            s.lon_deg)):  # fmt: skip
        limit = 90.0 if axis == "Y" else 180.0
        _measured(ds, name, values, flags, {
            "long_name": f"{std} of each measurement and GPS location", "standard_name": std,
            "units": units, "axis": axis, "valid_min": -limit, "valid_max": limit,
            "reference": "WGS84", "coordinate_reference_frame": "urn:ogc:crs:EPSG::4326",
            "comment": where,
        })  # fmt: skip
    gps = {"TIME_GPS": s.time_s, "LATITUDE_GPS": s.lat_deg, "LONGITUDE_GPS": s.lon_deg}
    for name, values in gps.items():
        base = name.removesuffix("_GPS")
        attrs = ds[base].__dict__
        fixes = np.where(s.gps, values, np.nan)
        keep = {k: attrs[k] for k in ("standard_name", "units", "calendar", "valid_min",
                                      "valid_max") if k in attrs}  # fmt: skip
        _measured(ds, name, fixes, np.where(s.gps, NO_QC, MISSING).astype(np.int8), keep | {
            "long_name": f"{base.lower()} of each GPS location",
            "comment": "Simulated GPS fix: only while the hull is at the surface",
        })  # fmt: skip
    depth = {"positive": "down", "reference_datum": "sea-surface", "coordinates": coords}
    _measured(ds, "DEPTH", s.depth_m, present(s.depth_m), depth | {
        "long_name": "glider depth", "standard_name": "depth", "units": "m", "axis": "Z",
        "observation_type": "calculated", "valid_min": 0.0, "valid_max": 11000.0,
        "comment": "Simulated: the vehicle's true depth in the simulation",
    })  # fmt: skip
    ctd = {"sensor": SENSOR, "coordinates": coords, "observation_type": "measured",
           "comment": "Simulated CTD in the mission environment's water"}  # fmt: skip
    _measured(ds, "PRES", s.pressure_dbar, present(s.pressure_dbar), ctd | depth | {
        "long_name": "sea water pressure, equals 0 at sea-level",
        "standard_name": "sea_water_pressure", "units": "dbar",
        "valid_min": 0.0, "valid_max": 2000.0,
    })  # fmt: skip
    for name, std, units, long_name, values, lo, hi, kind in (
        ("TEMP", "sea_water_temperature", "degree_Celsius", "sea temperature in-situ ITS-90",
         s.temperature_c, -5.0, 40.0, "measured"),
        ("CNDC", "sea_water_electrical_conductivity", "mS cm-1", "electrical conductivity",
         s.conductivity_spm * 10.0, 0.0, 85.0, "measured"),
        ("PSAL", "sea_water_practical_salinity", "1", "practical salinity", s.salinity,
         0.0, 42.0, "calculated"),
        ("DENSITY", "sea_water_density", "kg m-3", "in-situ sea water density",
         s.density_kgm3, 900.0, 1100.0, "calculated"),
    ):  # fmt: skip
        _measured(ds, name, values, present(values), ctd | {
            "long_name": long_name, "standard_name": std, "units": units,
            "valid_min": lo, "valid_max": hi, "observation_type": kind,
        })  # fmt: skip
    for name, std, long_name, values in (
        ("HEADING", "platform_orientation", "glider heading angle", s.heading_deg),
        ("PITCH", "platform_pitch", "glider pitch angle", s.pitch_deg),
        ("ROLL", "platform_roll", "glider roll angle", s.roll_deg),
    ):
        _measured(ds, name, values, None, {
            "long_name": long_name, "standard_name": std, "units": "degrees",
            "comment": "Simulated: the vehicle's attitude in the simulation",
        })  # fmt: skip
    number = np.where(s.profiles.index >= 0, s.profiles.index, np.nan)
    _measured(ds, "PROFILE_NUMBER", number, None, {
        "long_name": "profile index", "units": "1",
        "comment": "Simulated: 0-based number of the descent or ascent the row belongs to "
                   "(from the vertical speed); fill between profiles",
    })  # fmt: skip
    add_variable(ds, "PHASE", "i1", _N, phase(s), {
        "long_name": "behavior of the glider at sea", "vocabulary": VOCABULARY.format("PHASE"),
        "flag_values": np.arange(8), "flag_meanings": PHASE_MEANINGS,
        "phase_vocabulary": "https://github.com/OceanGlidersCommunity/OG-format-user-manual/"
                            "blob/main/vocabularyCollection/phase.md",
    })  # fmt: skip

    name, m = trajectory_name(s), s.mission
    _string(ds, "TRAJECTORY", name, {"cf_role": "trajectory_id", "long_name": "trajectory name"})
    _string(ds, "PLATFORM_MODEL", f"simulated {m.vehicle}", {
        "long_name": "model of the glider", "comment": SIMULATED,
        "platform_model_vocabulary": "none (simulated platform)",
    })  # fmt: skip
    _string(
        ds,
        "PLATFORM_SERIAL_NUMBER",
        f"run{s.run_id}",
        {"long_name": "glider serial number", "comment": "Simulated: the run number"},
    )
    _string(ds, "WMO_IDENTIFIER", "none (simulated platform)", {"long_name": "wmo id"})
    t0, lat0, lon0 = s.deployment
    _scalar(ds, "DEPLOYMENT_TIME", t0, time | {"long_name": "date of deployment"})
    _scalar(ds, "DEPLOYMENT_LATITUDE", lat0, {"long_name": "latitude of deployment",
                                              "standard_name": "latitude",
                                              "units": "degrees_north"})  # fmt: skip
    _scalar(ds, "DEPLOYMENT_LONGITUDE", lon0, {"long_name": "longitude of deployment",
                                               "standard_name": "longitude",
                                               "units": "degrees_east"})  # fmt: skip
    _string(ds, SENSOR, "simulated CTD", {
        "long_name": "Simulated CTD", "sensor_type": "CTD",
        "sensor_type_vocabulary": "https://vocab.nerc.ac.uk/collection/L05/current/130/",
        "sensor_maker": "none (simulated)", "sensor_model": "Simulated CTD (Glide Station)",
        "serial_number": "none (simulated)", "comment": f"{SIMULATED} {INSTRUMENTS}",
    })  # fmt: skip


def export(series: RunSeries) -> bytes:
    """The run as an OceanGliders OG1 NetCDF file."""
    now = datetime.now(UTC)
    return to_bytes(lambda ds: _write(ds, series, now), "NETCDF4")

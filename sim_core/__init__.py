"""Glide Station simulation core: vehicles as data, a compiled 6-DOF multi-body model, solvers.

>>> import sim_core
>>> v = sim_core.load_vehicle("slocum")
>>> g = sim_core.steady_glide(v, pitch_rad=-0.44, net_buoyancy_kg=-0.1)
"""

from .bathymetry import Bathymetry
from .controls import Controls
from .environment import ConstantDensity, CurrentField, Environment, Teos10Density
from .errors import CommandError, GlideStationError, SimulationError, VehicleError
from .simulation import InitialState, StopRun, simulate
from .sites import load_site, site_document, site_summary, sites
from .steady import (
    SteadyGlide,
    SteadyLevelFlight,
    SteadySpiral,
    steady_glide,
    steady_level_flight,
    steady_spiral,
    steady_vertical,
)
from .trajectory import Trajectory
from .vehicle import Vehicle, list_vehicles, load_vehicle, parse_vehicle

__all__ = [
    "Bathymetry",
    "CommandError",
    "ConstantDensity",
    "Controls",
    "CurrentField",
    "Environment",
    "GlideStationError",
    "InitialState",
    "SimulationError",
    "SteadyGlide",
    "SteadyLevelFlight",
    "SteadySpiral",
    "StopRun",
    "Teos10Density",
    "Trajectory",
    "Vehicle",
    "VehicleError",
    "list_vehicles",
    "load_site",
    "load_vehicle",
    "parse_vehicle",
    "simulate",
    "site_document",
    "site_summary",
    "sites",
    "steady_glide",
    "steady_level_flight",
    "steady_spiral",
    "steady_vertical",
]

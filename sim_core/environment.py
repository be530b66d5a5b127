"""The water a vehicle flies in: density (TEOS-10 or constant), gravity and currents."""

from __future__ import annotations

from functools import cached_property
from itertools import pairwise
from typing import Annotated, Literal

import gsw
import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from .bathymetry import OPEN_OCEAN_DEPTH_M, Bathymetry
from .derived_model import DerivedModel

Finite = Annotated[float, Field(allow_inf_nan=False)]

# deepest point of the density and pressure tables; beyond it both are held/extrapolated
TABLE_DEPTH_M = 11000.0
TABLE_STEP_M = 10.0


class ConstantDensity(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)
    model: Literal["constant"] = "constant"
    density_kgm3: Annotated[float, Field(gt=900, lt=1100, allow_inf_nan=False)] = 1025.0


class Teos10Density(BaseModel):
    """In-situ density from practical salinity and temperature profiles through TEOS-10 (gsw)."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    model: Literal["teos10"] = "teos10"
    depth_m: list[Annotated[float, Field(ge=0, allow_inf_nan=False)]] = [0.0]
    # the default is warm surface seawater, about 1025 kg/m^3 at the surface like the presets'
    # reference density; real profiles come from the mission's environment
    practical_salinity: list[Annotated[float, Field(ge=0, le=42, allow_inf_nan=False)]] = [35.0]
    temperature_c: list[Annotated[float, Field(ge=-2.5, le=40, allow_inf_nan=False)]] = [19.0]
    latitude_deg: Annotated[float, Field(ge=-90, le=90)] = 45.0
    longitude_deg: Annotated[float, Field(ge=-180, le=360)] = 0.0

    @model_validator(mode="after")
    def _profiles(self) -> Teos10Density:
        n = len(self.depth_m)
        if len(self.practical_salinity) != n or len(self.temperature_c) != n:
            raise ValueError("depth_m, practical_salinity and temperature_c need equal lengths")
        if any(b <= a for a, b in pairwise(self.depth_m)):
            raise ValueError(f"depth_m must increase, got {self.depth_m}")
        return self


class CurrentField(BaseModel):
    """Current (north, east, down) in m/s on a grid of times and depths, linear in between.

    One time and one depth is a uniform current; one time and several depths a layered one.
    """

    model_config = ConfigDict(extra="forbid", frozen=True)
    times_s: list[Finite] = [0.0]
    depths_m: list[Finite] = [0.0]
    velocity_ned_mps: list[list[tuple[Finite, Finite, Finite]]] = [[(0.0, 0.0, 0.0)]]

    @model_validator(mode="after")
    def _shape(self) -> CurrentField:
        for name, xs in (("times_s", self.times_s), ("depths_m", self.depths_m)):
            if not xs or any(b <= a for a, b in pairwise(xs)):
                raise ValueError(f"{name} must be non-empty and increasing, got {xs}")
        v = self.velocity_ned_mps
        if len(v) != len(self.times_s) or any(len(row) != len(self.depths_m) for row in v):
            raise ValueError(
                f"velocity_ned_mps must be {len(self.times_s)} times x {len(self.depths_m)} depths"
            )
        return self

    @classmethod
    def uniform(cls, north: float, east: float, down: float = 0.0) -> CurrentField:
        return cls(velocity_ned_mps=[[(north, east, down)]])

    @classmethod
    def layered(
        cls, depths_m: list[float], velocity_ned_mps: list[tuple[float, float, float]]
    ) -> CurrentField:
        return cls(depths_m=depths_m, velocity_ned_mps=[list(velocity_ned_mps)])


class Environment(DerivedModel):
    model_config = ConfigDict(extra="forbid", frozen=True)
    density: ConstantDensity | Teos10Density = Field(
        default_factory=Teos10Density, discriminator="model"
    )
    current: CurrentField = Field(default_factory=CurrentField)
    bathymetry: Bathymetry | None = Field(default=None, description="none: open ocean")
    gravity_mps2: Annotated[float, Field(gt=9.7, lt=9.9)] = 9.81

    @classmethod
    def constant(cls, density_kgm3: float = 1025.0, **kw: object) -> Environment:
        return cls(density=ConstantDensity(density_kgm3=density_kgm3), **kw)

    @cached_property
    def density_table(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Depth grid, in-situ density and gauge pressure p = ∫ρ g dz on it."""
        d = self.density
        if isinstance(d, ConstantDensity):
            z = np.array([0.0, TABLE_DEPTH_M])
            rho = np.full(2, d.density_kgm3)
            return z, rho, rho * self.gravity_mps2 * z
        z = np.arange(0.0, TABLE_DEPTH_M + TABLE_STEP_M, TABLE_STEP_M)
        sp = np.interp(z, d.depth_m, d.practical_salinity)
        t = np.interp(z, d.depth_m, d.temperature_c)
        p_dbar = gsw.p_from_z(-z, d.latitude_deg)
        sa = gsw.SA_from_SP(sp, p_dbar, d.longitude_deg, d.latitude_deg)
        ct = gsw.CT_from_t(sa, t, p_dbar)
        rho = np.asarray(gsw.rho(sa, ct, p_dbar), dtype=float)
        dz = np.diff(z)
        p = np.concatenate([[0.0], np.cumsum(0.5 * (rho[1:] + rho[:-1]) * self.gravity_mps2 * dz)])
        return z, rho, p

    def seabed_depth_at(self, north_m: float, east_m: float) -> float:
        """Seabed depth under a point (m, positive down); infinite without bathymetry."""
        return self.bathymetry.depth_at(north_m, east_m) if self.bathymetry else float("inf")

    def density_at(self, depth_m: float) -> float:
        z, rho, _ = self.density_table
        return float(np.interp(depth_m, z, rho))

    @cached_property
    def surface_density(self) -> float:
        return self.density_at(0.0)

    @cached_property
    def arrays(self) -> tuple[np.ndarray, ...]:
        """The tuple the compiled core reads (see ``core.layout``)."""
        z, rho, p = self.density_table
        c = self.current
        bed = self.bathymetry or Bathymetry.flat(OPEN_OCEAN_DEPTH_M)
        return (
            np.array([self.gravity_mps2]),
            z,
            rho,
            p,
            np.asarray(c.times_s, dtype=float),
            np.asarray(c.depths_m, dtype=float),
            np.asarray(c.velocity_ned_mps, dtype=float).reshape(len(c.times_s), len(c.depths_m), 3),
            *bed.arrays,
        )

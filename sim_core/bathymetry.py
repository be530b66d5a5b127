"""The seabed: a depth grid over the local tangent plane (north, east) of the mission origin."""

from __future__ import annotations

from functools import cached_property
from itertools import pairwise
from typing import Annotated

import numpy as np
from pydantic import ConfigDict, Field, model_validator

from .core.environment import seabed_depth
from .derived_model import DerivedModel

Finite = Annotated[float, Field(allow_inf_nan=False)]
DepthValue = Annotated[float, Field(gt=0, allow_inf_nan=False)]

# stand-in for "no seabed in reach" when an environment has no bathymetry
OPEN_OCEAN_DEPTH_M = 1.0e5


class Bathymetry(DerivedModel):
    """Seabed depth (positive down, m) on a rectilinear grid, bilinear in between.

    Outside the grid the nearest edge value holds; ``contains`` tells whether a point is on it.
    """

    model_config = ConfigDict(extra="forbid", frozen=True)
    north_m: list[Finite] = Field(min_length=1)
    east_m: list[Finite] = Field(min_length=1)
    depth_m: list[list[DepthValue]] = Field(description="rows by north, columns by east")

    @model_validator(mode="after")
    def _grid(self) -> Bathymetry:
        for name, axis in (("north_m", self.north_m), ("east_m", self.east_m)):
            if any(b <= a for a, b in pairwise(axis)):
                raise ValueError(f"{name} must increase, got {axis[:5]}...")
        if len(self.depth_m) != len(self.north_m) or any(
            len(row) != len(self.east_m) for row in self.depth_m
        ):
            raise ValueError(
                f"depth_m must be {len(self.north_m)} rows x {len(self.east_m)} columns"
            )
        return self

    @classmethod
    def flat(cls, depth_m: float) -> Bathymetry:
        return cls(north_m=[0.0], east_m=[0.0], depth_m=[[depth_m]])

    @classmethod
    def from_arrays(
        cls, north_m: np.ndarray, east_m: np.ndarray, depth_m: np.ndarray
    ) -> Bathymetry:
        return cls(
            north_m=np.asarray(north_m, float).tolist(),
            east_m=np.asarray(east_m, float).tolist(),
            depth_m=np.asarray(depth_m, float).tolist(),
        )

    @cached_property
    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return (
            np.asarray(self.north_m, dtype=float),
            np.asarray(self.east_m, dtype=float),
            np.asarray(self.depth_m, dtype=float).reshape(len(self.north_m), len(self.east_m)),
        )

    def depth_at(self, north_m: float, east_m: float) -> float:
        return float(seabed_depth(*self.arrays, float(north_m), float(east_m)))

    def contains(self, north_m: float, east_m: float) -> bool:
        n, e, _ = self.arrays
        return bool(n[0] <= north_m <= n[-1] and e[0] <= east_m <= e[-1])

    @property
    def deepest_m(self) -> float:
        return float(self.arrays[2].max())

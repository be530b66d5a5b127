"""Bundled synthetic sites: named environments (water, currents, seabed) for demos and tests.

A site is a data file in ``sim_core/sites/``: an environment document plus a seabed recipe (a
shape and its parameters, evaluated on the grid the file gives), with where its numbers come
from. ``load_site(name)`` returns the ``Environment``; ``site_document(name)`` its JSON form.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from .bathymetry import Bathymetry
from .environment import Environment
from .errors import GlideStationError, field_path

SITES_DIR = Path(__file__).resolve().parent / "sites"
Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]
Finite = Annotated[float, Field(allow_inf_nan=False)]


class Axis(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)
    start: Finite
    stop: Finite
    count: Annotated[int, Field(ge=2, le=1001)]

    def values(self) -> np.ndarray:
        return np.linspace(self.start, self.stop, self.count)


class _Shape(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)
    north_m: Axis
    east_m: Axis

    def bathymetry(self) -> Bathymetry:
        n, e = np.meshgrid(self.north_m.values(), self.east_m.values(), indexing="ij")
        return Bathymetry.from_arrays(self.north_m.values(), self.east_m.values(), self.depth(n, e))

    def depth(self, north: np.ndarray, east: np.ndarray) -> np.ndarray:
        raise NotImplementedError


class ShelfSlope(_Shape):
    """A shelf break across east: tanh from the shelf depth to the deep depth."""

    shape: Literal["shelf_slope"]
    shelf_depth_m: Positive
    deep_depth_m: Positive
    break_east_m: Finite
    width_m: Positive

    def depth(self, north: np.ndarray, east: np.ndarray) -> np.ndarray:
        s = 0.5 * (1.0 + np.tanh((east - self.break_east_m) / (0.5 * self.width_m)))
        return self.shelf_depth_m + (self.deep_depth_m - self.shelf_depth_m) * s


class Seamount(_Shape):
    """A Gaussian mound at the origin rising from a plain to its summit."""

    shape: Literal["seamount"]
    plain_depth_m: Positive
    summit_depth_m: Positive
    radius_m: Positive

    def depth(self, north: np.ndarray, east: np.ndarray) -> np.ndarray:
        rise = self.plain_depth_m - self.summit_depth_m
        return self.plain_depth_m - rise * np.exp(-(north**2 + east**2) / self.radius_m**2)


class Plane(_Shape):
    """A planar seabed: the depth at the origin and its slopes (m per m, positive deepening)."""

    shape: Literal["plane"]
    depth_at_origin_m: Positive
    slope_north: Finite
    slope_east: Finite

    def depth(self, north: np.ndarray, east: np.ndarray) -> np.ndarray:
        depth = self.depth_at_origin_m + self.slope_north * north + self.slope_east * east
        return np.maximum(depth, 0.5)  # the grid never surfaces: a seabed at least 0.5 m down


class Site(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)
    name: str
    description: str
    source: str = Field(description="where the numbers come from")
    seabed: ShelfSlope | Seamount | Plane = Field(discriminator="shape")
    environment: Environment = Field(default_factory=Environment)


def sites() -> tuple[str, ...]:
    """The bundled sites' names."""
    return tuple(sorted(p.stem for p in SITES_DIR.glob("*.yaml")))


@cache
def _site(name: str) -> Site:
    path = SITES_DIR / f"{name}.yaml"
    if name not in sites():
        raise GlideStationError(
            "environment", name, f"no such site; sites are {', '.join(sites())}"
        )
    try:
        return Site.model_validate(yaml.safe_load(path.read_text(encoding="utf-8")))
    except ValidationError as e:
        err = e.errors()[0]
        tags = frozenset({"shelf_slope", "seamount", "plane", "constant", "teos10"})
        raise GlideStationError(
            field_path(tuple(err["loc"]), tags, name), name, err["msg"]
        ) from None


@cache
def load_site(name: str) -> Environment:
    """The environment of a bundled site, its seabed evaluated on the site's grid."""
    site = _site(name)
    return site.environment.model_copy(update={"bathymetry": site.seabed.bathymetry()})


def site_summary(name: str) -> dict[str, Any]:
    site = _site(name)
    return {"name": site.name, "description": site.description, "source": site.source}


def site_document(name: str) -> dict[str, Any]:
    """The site's environment as a document (what a mission's ``environment`` holds)."""
    return load_site(name).model_dump(mode="json")

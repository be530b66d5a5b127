"""Geodetic ↔ local tangent plane (north, east) at the mission origin, on the WGS84 ellipsoid."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

WGS84_A = 6378137.0
WGS84_F = 1.0 / 298.257223563
WGS84_E2 = WGS84_F * (2.0 - WGS84_F)


def _ecef(lat: np.ndarray, lon: np.ndarray) -> np.ndarray:
    """Earth-centred coordinates (..., 3) of points on the ellipsoid (radians)."""
    s, c = np.sin(lat), np.cos(lat)
    n = WGS84_A / np.sqrt(1.0 - WGS84_E2 * s * s)
    return np.stack([n * c * np.cos(lon), n * c * np.sin(lon), n * (1 - WGS84_E2) * s], axis=-1)


@dataclass(frozen=True)
class LocalFrame:
    """North-east-down plane tangent to the ellipsoid at the origin (degrees at this edge).

    The ``*_arrays`` methods convert whole tracks at once; the scalar ones are the same maths
    for one point.
    """

    lat_deg: float
    lon_deg: float

    @cached_property
    def _origin_ecef(self) -> np.ndarray:
        return _ecef(np.radians(self.lat_deg), np.radians(self.lon_deg))

    @cached_property
    def _rotation(self) -> np.ndarray:
        lat, lon = math.radians(self.lat_deg), math.radians(self.lon_deg)
        sl, cl = math.sin(lat), math.cos(lat)
        so, co = math.sin(lon), math.cos(lon)
        # rows: north, east, down in ECEF
        return np.array([[-sl * co, -sl * so, cl], [-so, co, 0.0], [-cl * co, -cl * so, -sl]])

    def to_local_arrays(
        self, lat_deg: np.ndarray, lon_deg: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        d = _ecef(np.radians(lat_deg), np.radians(lon_deg)) - self._origin_ecef
        ned = d @ self._rotation.T
        return ned[..., 0], ned[..., 1]

    def to_geodetic_arrays(
        self, north_m: np.ndarray, east_m: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """The points on the ellipsoid whose tangent-plane projections are (north, east)."""
        north_m, east_m = np.asarray(north_m, float), np.asarray(east_m, float)
        lat = np.full(north_m.shape, self.lat_deg)
        lon = np.full(north_m.shape, self.lon_deg)
        for _ in range(6):  # Newton on the forward map; converges in 2-3 steps near the origin
            n, e = self.to_local_arrays(lat, lon)
            dn, de = north_m - n, east_m - e
            if np.all(np.abs(dn) < 1e-6) and np.all(np.abs(de) < 1e-6):
                break
            lat = lat + np.degrees(dn / WGS84_A)
            lon = lon + np.degrees(de / (WGS84_A * np.cos(np.radians(lat))))
        return lat, lon

    def to_local(self, lat_deg: float, lon_deg: float) -> tuple[float, float]:
        n, e = self.to_local_arrays(np.float64(lat_deg), np.float64(lon_deg))
        return float(n), float(e)

    def to_geodetic(self, north_m: float, east_m: float) -> tuple[float, float]:
        lat, lon = self.to_geodetic_arrays(np.float64(north_m), np.float64(east_m))
        return float(lat), float(lon)

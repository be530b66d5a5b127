"""NED ↔ the viewer's scene frame, in this one place.

viser's scene is Z-up and right-handed. The viewer maps NED onto East-North-Up:
scene x = east, scene y = north, scene z = up = −down (so −depth). Vehicle meshes are built in
the body FRD frame of the vehicle files (x forward, y right, z down, origin at the centre of
buoyancy), and a node's orientation is the body → scene rotation ``R_scene←ned · R_ned←body``.
"""

from __future__ import annotations

import math

import numpy as np

from sim_core.core.quaternion import from_euler

# the rotation NED → ENU, (n, e, d) ↦ (e, n, −d): a half turn about (1, 1, 0)/√2
NED_TO_SCENE = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
_Q_SCENE_NED = (0.0, math.sqrt(0.5), math.sqrt(0.5), 0.0)


def ned_to_scene(points_ned: np.ndarray) -> np.ndarray:
    """Points or vectors (…, 3) in NED as scene coordinates (same shape, float32-safe)."""
    p = np.asarray(points_ned, dtype=float)
    return p @ NED_TO_SCENE.T


def scene_to_ned(points_scene: np.ndarray) -> np.ndarray:
    """The inverse of ``ned_to_scene`` (the map is its own inverse)."""
    return ned_to_scene(points_scene)


def position(north_m: float, east_m: float, depth_m: float) -> np.ndarray:
    """A NED position (depth positive down) in the scene."""
    return np.array([east_m, north_m, -depth_m])


def _multiply(a: tuple[float, ...], b: tuple[float, ...]) -> np.ndarray:
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array([
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    ])  # fmt: skip


def body_wxyz(roll_rad: float, pitch_rad: float, yaw_rad: float) -> np.ndarray:
    """The scene orientation (w, x, y, z) of a body FRD frame at these ZYX Euler angles."""
    return _multiply(_Q_SCENE_NED, from_euler(roll_rad, pitch_rad, yaw_rad))


def heading_wxyz(heading_rad: float) -> np.ndarray:
    """The scene orientation of a level FRD frame pointing along ``heading_rad`` (from north)."""
    return body_wxyz(0.0, 0.0, heading_rad)

"""An ensemble's probability corridor in the viewer's scene, built from its stored summary.

The summary (``missions.ensemble.aggregate``) holds two corridors, both in the mission's local
NED frame:

- ``corridor_time``: percentiles of north, east and depth across the members every 60 s. Shown
  as the median track (p50 north, east, depth) and, for each percentile pair (p5–p95, p25–p75
  …), a tube of rectangular section: across the track as wide as the pair's north/east spread
  seen across the direction of travel, from the pair's shallow to its deep depth;
- ``corridor_legs``: per leg of the route, percentiles of the cross-track offset in bins along
  the leg. Shown as the median line and a flat ribbon per pair, from the pair's low to its high
  offset, lying just above the sea surface (the offsets have no depth).

``corridor_geometry`` is pure (summary in, scene-frame arrays out); ``CorridorScene`` puts one
geometry under a scene node placed at the mission's origin, like a run's scene.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import viser

from . import frames
from .scene import TRACK, polyline_segments

TIME_MEDIAN: tuple[int, int, int] = (200, 120, 255)
TIME_TUBE: tuple[int, int, int] = (170, 100, 255)
LEG_MEDIAN: tuple[int, int, int] = (255, 110, 200)
LEG_RIBBON: tuple[int, int, int] = (255, 110, 200)
OUTER_OPACITY, INNER_OPACITY = 0.16, 0.30  # the widest pair, and every narrower one
LEG_LIFT_M = 0.5  # leg ribbons lie this far above the sea surface (never inside its plane)
MAX_STATIONS = 2000  # a longer corridor over time is drawn at every k-th station
# the quads between two stations of a tube, by corner: top left, top right, bottom right,
# bottom left (left and right seen along the direction of travel)
_TUBE_SIDES = ((0, 1), (1, 2), (2, 3), (3, 0))
_PERCENTILE = re.compile(r"^p(\d+(?:\.\d+)?)$")


@dataclass(frozen=True)
class Mesh:
    """A translucent surface in the scene frame (relative to the mission's origin)."""

    name: str
    vertices: np.ndarray  # (V, 3)
    faces: np.ndarray  # (F, 3)
    color: tuple[int, int, int]
    opacity: float


@dataclass(frozen=True)
class Line:
    """A polyline in the scene frame, as (N − 1, 2, 3) segments."""

    name: str
    segments: np.ndarray
    color: tuple[int, int, int]


@dataclass(frozen=True)
class CorridorGeometry:
    lines: list[Line] = field(default_factory=list)
    meshes: list[Mesh] = field(default_factory=list)
    pairs: list[tuple[str, str]] = field(default_factory=list)  # (low, high) keys, widest first

    def names(self) -> list[str]:
        return [x.name for x in (*self.lines, *self.meshes)]


def percentile_pairs(keys: Sequence[str]) -> list[tuple[str, str]]:
    """The symmetric pairs of percentile keys present (``p5`` with ``p95`` …), widest first."""
    present = {float(m.group(1)): k for k in keys if (m := _PERCENTILE.match(k))}
    return [(present[q], present[100.0 - q]) for q in sorted(present)
            if q < 50.0 and (100.0 - q) in present]  # fmt: skip


def _stations(columns: Mapping[str, Sequence[float | None]]) -> np.ndarray:
    """Indices where every column has a value (a percentile with no member flying is None)."""
    arrays = [np.array([np.nan if v is None else v for v in c], dtype=float)
              for c in columns.values()]  # fmt: skip
    if not arrays:
        return np.zeros(0, dtype=int)
    ok = np.logical_and.reduce([np.isfinite(a) for a in arrays])
    return np.flatnonzero(ok)


def _values(column: Sequence[float | None], idx: np.ndarray) -> np.ndarray:
    return np.array([column[i] for i in idx], dtype=float)


def _thin(idx: np.ndarray, limit: int = MAX_STATIONS) -> np.ndarray:
    """At most ``limit`` stations, evenly strided, the last one kept."""
    if len(idx) <= limit:
        return idx
    step = -(-len(idx) // (limit - 1))
    return np.unique(np.append(idx[::step], idx[-1]))


def _ribbon_faces(n_stations: int, corners: int, sides: Sequence[tuple[int, int]]) -> np.ndarray:
    """Two triangles per side quad between consecutive stations of ``corners`` vertices each."""
    faces = []
    for i in range(n_stations - 1):
        a, b = i * corners, (i + 1) * corners
        for c0, c1 in sides:
            faces.append((a + c0, a + c1, b + c1))
            faces.append((a + c0, b + c1, b + c0))
    return np.array(faces, dtype=np.int32).reshape(-1, 3)


def _across(north: np.ndarray, east: np.ndarray) -> np.ndarray:
    """Unit vectors (N, 2) in (north, east) to the right of the direction of travel."""
    ne = np.column_stack([north, east])
    if len(ne) < 2:
        return np.tile([0.0, 1.0], (len(ne), 1))
    tangent = np.gradient(ne, axis=0)
    length = np.linalg.norm(tangent, axis=1)
    for i in range(len(length)):  # standing still: keep the last direction (north at first)
        if length[i] < 1e-9:
            tangent[i] = tangent[i - 1] if i else (1.0, 0.0)
            length[i] = np.linalg.norm(tangent[i]) or 1.0
    unit = tangent / length[:, None]
    return np.column_stack([-unit[:, 1], unit[:, 0]])


def time_geometry(corridor: Mapping[str, Any]) -> CorridorGeometry:
    """The median track and a tube per percentile pair of the corridor over time."""
    if not corridor.get("t_s"):
        return CorridorGeometry()
    north, east, depth = corridor["north_m"], corridor["east_m"], corridor["depth_m"]
    pairs = percentile_pairs(list(north))
    if "p50" not in north:
        return CorridorGeometry()
    needed = {f"{axis}.{k}": c[k] for axis, c in (("n", north), ("e", east), ("d", depth))
              for k in ("p50", *(k for pair in pairs for k in pair))}  # fmt: skip
    idx = _thin(_stations(needed))
    if len(idx) < 2:
        return CorridorGeometry(pairs=pairs)
    median = np.column_stack([_values(c["p50"], idx) for c in (north, east, depth)])
    lines = [Line("time/median", polyline_segments(frames.ned_to_scene(median)), TIME_MEDIAN)]
    right = _across(median[:, 0], median[:, 1])
    meshes = []
    for k, (lo, hi) in enumerate(pairs):
        n_lo, n_hi = _values(north[lo], idx), _values(north[hi], idx)
        e_lo, e_hi = _values(east[lo], idx), _values(east[hi], idx)
        top, bottom = _values(depth[lo], idx), _values(depth[hi], idx)
        centre = np.column_stack([(n_lo + n_hi) / 2, (e_lo + e_hi) / 2])
        # the half-width of the pair's north/east box seen across the direction of travel
        half = 0.5 * (np.abs(right[:, 0]) * (n_hi - n_lo) + np.abs(right[:, 1]) * (e_hi - e_lo))
        left_ne, right_ne = centre - half[:, None] * right, centre + half[:, None] * right
        corners = np.stack([
            np.column_stack([left_ne, top]), np.column_stack([right_ne, top]),
            np.column_stack([right_ne, bottom]), np.column_stack([left_ne, bottom]),
        ], axis=1)  # fmt: skip
        vertices = frames.ned_to_scene(corners.reshape(-1, 3))
        faces = _ribbon_faces(len(idx), 4, _TUBE_SIDES)
        opacity = OUTER_OPACITY if k == 0 else INNER_OPACITY
        meshes.append(Mesh(f"time/{lo}_{hi}", vertices, faces, TIME_TUBE, opacity))
    return CorridorGeometry(lines, meshes, pairs)


def _offset_points(along_ne: np.ndarray, right_ne: np.ndarray, offset: np.ndarray) -> np.ndarray:
    """NED points ``offset`` metres to the right of points along a leg, just above the sea."""
    ne = along_ne + offset[:, None] * right_ne
    return np.column_stack([ne, np.full(len(ne), -LEG_LIFT_M)])


def leg_geometry(legs: Sequence[Mapping[str, Any]]) -> CorridorGeometry:
    """The median line and a flat ribbon per percentile pair along each leg."""
    lines: list[Line] = []
    meshes: list[Mesh] = []
    pairs: list[tuple[str, str]] = []
    for leg in legs:
        cross = leg["cross_track_m"]
        pairs = percentile_pairs(list(cross))
        if "p50" not in cross:
            continue
        idx = _stations({k: cross[k] for k in ("p50", *(k for p in pairs for k in p))})
        if len(idx) < 2:
            continue
        p0, p1 = np.asarray(leg["from_ne_m"], float), np.asarray(leg["to_ne_m"], float)
        length = float(np.hypot(*(p1 - p0)))
        if length < 1e-6:
            continue
        unit = (p1 - p0) / length
        right = np.array([-unit[1], unit[0]])  # the offsets are positive to the right
        along = p0 + np.asarray(leg["along_fraction"], float)[idx, None] * (p1 - p0)
        root = f"legs/{leg['leg']}"
        median = frames.ned_to_scene(_offset_points(along, right, _values(cross["p50"], idx)))
        lines.append(Line(f"{root}/median", polyline_segments(median), LEG_MEDIAN))
        for k, (lo, hi) in enumerate(pairs):
            edges = np.stack([_offset_points(along, right, _values(cross[lo], idx)),
                              _offset_points(along, right, _values(cross[hi], idx))],
                             axis=1)  # fmt: skip
            vertices = frames.ned_to_scene(edges.reshape(-1, 3))
            faces = _ribbon_faces(len(idx), 2, ((0, 1),))
            opacity = OUTER_OPACITY if k == 0 else INNER_OPACITY
            meshes.append(Mesh(f"{root}/{lo}_{hi}", vertices, faces, LEG_RIBBON, opacity))
    return CorridorGeometry(lines, meshes, pairs)


def corridor_geometry(summary: Mapping[str, Any]) -> CorridorGeometry:
    """Both corridors of an ensemble's summary (either may be empty while members fly)."""
    over_time = time_geometry(summary.get("corridor_time") or {})
    per_leg = leg_geometry(summary.get("corridor_legs") or [])
    return CorridorGeometry(
        [*over_time.lines, *per_leg.lines], [*over_time.meshes, *per_leg.meshes],
        over_time.pairs or per_leg.pairs,
    )  # fmt: skip


class CorridorScene:
    """One ensemble's corridor (and its mission's planned track) under ``/ensembles/N``, in one
    scene: the server's (every browser) or a client's (one browser)."""

    def __init__(
        self,
        scene: viser.SceneApi,
        ensemble_id: int,
        offset_ne_m: tuple[float, float],
        track_ned: np.ndarray | None = None,
    ) -> None:
        """``offset_ne_m``: where the mission's origin is in the viewer's reference frame;
        ``track_ned``: the mission's planned track (NED points), drawn beside the corridor."""
        self.scene = scene
        self.root = f"/ensembles/{ensemble_id}"
        self.offset = frames.position(offset_ne_m[0], offset_ne_m[1], 0.0)
        self._root = scene.add_frame(self.root, show_axes=False, position=self.offset)
        self._shown: dict[str, Any] = {}
        if track_ned is not None and len(track_ned) >= 2:
            scene.add_line_segments(
                f"{self.root}/plan/track", polyline_segments(frames.ned_to_scene(track_ned)),
                TRACK, thickness=3.0, thickness_units="screen",
            )  # fmt: skip

    def show(self, geometry: CorridorGeometry) -> None:
        """Draw a (new) geometry: nodes of the same name are replaced, stale ones removed."""
        shown: dict[str, Any] = {}
        for line in geometry.lines:
            shown[line.name] = self.scene.add_line_segments(
                f"{self.root}/{line.name}", line.segments, line.color, thickness=3.0,
                thickness_units="screen",
            )  # fmt: skip
        for mesh in geometry.meshes:
            shown[mesh.name] = self.scene.add_mesh_simple(
                f"{self.root}/{mesh.name}", mesh.vertices, mesh.faces, color=mesh.color,
                opacity=mesh.opacity, side="double", cast_shadow=False, receive_shadow=False,
            )  # fmt: skip
        for name, handle in self._shown.items():
            if name not in shown:
                handle.remove()
        self._shown = shown

    def handles(self) -> dict[str, Any]:
        """The corridor's nodes on show, by name under the ensemble's root."""
        return dict(self._shown)

    def remove(self) -> None:
        self._root.remove()

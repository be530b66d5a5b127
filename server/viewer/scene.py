"""The 3D scene of one run: its mission's world (seabed, surface, currents, dock), the planned
track with its waypoints and yo-yo band, the flown trail, and the vehicle posed from frames.

Everything of run ``N`` lives under the scene node ``/runs/N``. The trail goes out in chunks:
each chunk is a new node holding only the segments since the last one, so the cost of an update
does not grow with the length of the flight.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from typing import Any

import numpy as np
import trimesh
import viser

from missions.planner import Plan
from missions.schema import Dock, Goto, Yo
from missions.validation import ResolvedMission
from sim_core.core.environment import current

from . import frames
from .vehicle_models import Joint, VehicleModel, cylinder_along

TRACK: tuple[int, int, int] = (255, 140, 0)
TRAIL: tuple[int, int, int] = (0, 200, 255)
WAYPOINT: tuple[int, int, int] = (255, 60, 60)
BAND: tuple[int, int, int] = (255, 200, 80)
SURFACE: tuple[int, int, int] = (40, 110, 200)
CURRENT: tuple[int, int, int] = (120, 255, 200)
DOCK: tuple[int, int, int] = (150, 150, 160)
CONE: tuple[int, int, int] = (80, 255, 120)
SEABED_DEEP = (20, 45, 90)  # the seabed's colour at its deepest …
SEABED_SHALLOW = (150, 130, 80)  # … and at its shallowest
SEABED_BANDS = 8
SEABED_MAX_CELLS = 160  # per side: a bigger grid is subsampled for display
TRAIL_CHUNK_POINTS = 100  # a chunk closes at this many points …
TRAIL_CHUNK_S = 0.5  # … or this many wall seconds, whichever first
TRAIL_MIN_STEP_M = 0.25  # points closer than this to the last one are dropped
TRAIL_MERGE = 16  # chunks of one level that merge into one of the next
MAX_DRAWN_YOS = 500  # per leg: a longer leg's sawtooth is drawn this coarse
SPIN_REV_S = 2.5  # visible propeller turns per second at full thrust


def _axis_angle_wxyz(axis: np.ndarray, angle: float) -> np.ndarray:
    """A rotation about ``axis`` in the frame its node is in."""
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    return np.array([math.cos(angle / 2), *(math.sin(angle / 2) * a)])


def planned_points(plan: Plan, behaviours: Sequence[Any] = ()) -> np.ndarray:
    """The planned track as NED points: each leg from its start to its end, as a sawtooth
    between the yo-yo's top and bottom where the leg glides in yos."""
    pts: list[tuple[float, float, float]] = []
    for leg in plan.legs:
        if not leg.planned:
            continue
        start = (leg.start_ne_m[0], leg.start_ne_m[1], leg.start_depth_m)
        if not pts or np.linalg.norm(np.subtract(pts[-1], start)) > 1e-6:
            pts.append(start)
        b = behaviours[leg.behaviour] if 0 <= leg.behaviour < len(behaviours) else None
        profile = getattr(b, "profile", None)
        yos = min(leg.yos, MAX_DRAWN_YOS)
        if profile is not None and leg.kind in ("glide", "yo") and yos > 0:
            (n0, e0), (n1, e1) = leg.start_ne_m, leg.end_ne_m
            for k in range(1, yos + 1):
                for f, z in (
                    ((k - 0.5) / yos, profile.bottom_depth_m),
                    (k / yos, profile.top_depth_m),
                ):
                    pts.append((n0 + f * (n1 - n0), e0 + f * (e1 - e0), z))
        pts.append((leg.end_ne_m[0], leg.end_ne_m[1], leg.end_depth_m))
    return np.array(pts, dtype=float).reshape(-1, 3)


def _thinned(segments: np.ndarray, step_m: float) -> np.ndarray:
    """A continuous run of segments with points closer than ``step_m`` to the last one kept
    dropped (its two ends stay)."""
    points = np.vstack([segments[:1, 0], segments[:, 1]])
    keep = [0]
    for i in range(1, len(points) - 1):
        if np.linalg.norm(points[i] - points[keep[-1]]) >= step_m:
            keep.append(i)
    keep.append(len(points) - 1)
    return polyline_segments(points[keep])


def polyline_segments(points_scene: np.ndarray) -> np.ndarray:
    """Consecutive points as (N−1, 2, 3) segments."""
    return np.stack([points_scene[:-1], points_scene[1:]], axis=1)


def area_of(resolved: ResolvedMission, plan: Plan) -> tuple[float, float, float, float]:
    """(north min, north max, east min, east max) of the mission with a margin."""
    ne = [resolved.start_ne, *(p for wps in resolved.waypoints.values() for p in wps),
          *resolved.stations.values()]  # fmt: skip
    track = planned_points(plan)
    n = [p[0] for p in ne] + list(track[:, 0])
    e = [p[1] for p in ne] + list(track[:, 1])
    margin = max(50.0, 0.15 * max(max(n) - min(n), max(e) - min(e)))
    return min(n) - margin, max(n) + margin, min(e) - margin, max(e) + margin


class RunScene:
    """The scene nodes of one run and what the viewer loop updates on them."""

    def __init__(
        self,
        server: viser.ViserServer,
        run_id: int,
        resolved: ResolvedMission,
        plan: Plan,
        model: VehicleModel,
        offset_ne_m: tuple[float, float] = (0.0, 0.0),
    ) -> None:
        """``offset_ne_m``: where this mission's origin is in the viewer's reference frame (so
        runs of missions with different origins stand where they are to each other)."""
        self.server = server
        self.run_id = run_id
        self.root = f"/runs/{run_id}"
        self.resolved = resolved
        self.model = model
        self.area = area_of(resolved, plan)
        self._trail_last: np.ndarray | None = None  # scene position the trail got to
        self._trail_pending: list[np.ndarray] = []
        self._trail_opened = time.monotonic()
        self.trail: list[tuple[int, viser.LineSegmentsHandle]] = []  # (level, chunk) on show
        self._trail_serial = 0
        self.trail_segments_sent = 0  # over all chunks, merges included
        self._trail_head: viser.LineSegmentsHandle | None = None
        self._spin: dict[str, float] = {}
        self._frame: tuple[float, np.ndarray] | None = None  # (t_s, local position) of the last
        self._row: dict[str, Any] = {}
        self._velocity = np.zeros(3)  # scene m/s between the last two frames
        self._frame_dt = 0.0
        self._posed = time.monotonic()
        self.position = np.zeros(3)  # the vehicle's newest scene position (world)
        self.heading_rad = 0.0
        self.offset = frames.position(offset_ne_m[0], offset_ne_m[1], 0.0)
        self._root = server.scene.add_frame(self.root, show_axes=False, position=self.offset)
        self._world()
        self.show_plan(plan)
        self.vehicle = self._vehicle()

    # the mission's world ---------------------------------------------------------------------
    def _world(self) -> None:
        env = self.resolved.environment
        n0, n1, e0, e1 = self.area
        corners = np.array([[n0, e0, 0.0], [n0, e1, 0.0], [n1, e1, 0.0], [n1, e0, 0.0]])
        self.server.scene.add_mesh_simple(
            f"{self.root}/surface", frames.ned_to_scene(corners), np.array([[0, 1, 2], [0, 2, 3]]),
            color=SURFACE, opacity=0.25, side="double", cast_shadow=False, receive_shadow=False,
        )  # fmt: skip
        if env.bathymetry is not None:
            self._seabed()
        self._currents()
        for b, behaviour in enumerate(self.resolved.mission.behaviours):
            if isinstance(behaviour, Dock):
                self._dock(b, behaviour)

    def _seabed(self) -> None:
        """The bathymetry grid as a surface coloured by depth (deep blue to shallow sand)."""
        bathy = self.resolved.environment.bathymetry
        assert bathy is not None
        north, east, depth = bathy.arrays
        if len(north) < 2 or len(east) < 2:  # one value: a flat seabed over the mission area
            n0, n1, e0, e1 = self.area
            north, east = np.array([n0, n1]), np.array([e0, e1])
            depth = np.full((2, 2), float(depth.ravel()[0]))
        step_n = max(1, math.ceil(len(north) / SEABED_MAX_CELLS))
        step_e = max(1, math.ceil(len(east) / SEABED_MAX_CELLS))
        north, east, depth = north[::step_n], east[::step_e], depth[::step_n, ::step_e]
        nn, ee = np.meshgrid(north, east, indexing="ij")
        verts = frames.ned_to_scene(np.column_stack([nn.ravel(), ee.ravel(), depth.ravel()]))
        rows, cols = depth.shape
        idx = np.arange(rows * cols).reshape(rows, cols)
        a, b = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel()
        c, d = idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
        # wound counter-clockwise seen from above in the scene (x east, y north, z up)
        faces = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
        # one mesh per depth band, each its own colour (deep blue to shallow sand): plain
        # meshes, as the client draws them without a GLB loader
        face_depth = -verts[faces].mean(axis=1)[:, 2]
        low, high = float(face_depth.min()), float(face_depth.max())
        edges = np.linspace(low, high + 1e-9, SEABED_BANDS + 1)
        band = np.clip(np.searchsorted(edges, face_depth, side="right") - 1, 0, SEABED_BANDS - 1)
        for k in np.unique(band):
            shallow = 1.0 - k / max(SEABED_BANDS - 1, 1)
            rgb = np.asarray(SEABED_DEEP) + shallow * (np.subtract(SEABED_SHALLOW, SEABED_DEEP))
            self.server.scene.add_mesh_simple(
                f"{self.root}/seabed/band_{k}", verts, faces[band == k],
                color=tuple(int(c) for c in rgb), flat_shading=True, receive_shadow=False,
                cast_shadow=False,
            )  # fmt: skip

    def _currents(self) -> None:
        """Arrows of the current at t = 0 on a coarse grid, at each depth the field gives."""
        env = self.resolved.environment
        cur_t, cur_z, cur_v = env.arrays[4:7]  # as the simulation reads them
        depths = sorted(set(float(z) for z in env.current.depths_m))[:4]
        bottom = self.resolved.max_depth_m
        depths = [min(max(z, 0.0), bottom) for z in depths]
        n0, n1, e0, e1 = self.area
        grid = [(n, e) for n in np.linspace(n0, n1, 5)[1:-1] for e in np.linspace(e0, e1, 5)[1:-1]]
        starts, vectors = [], []
        for z in depths:
            v = np.array(current(cur_t, cur_z, cur_v, 0.0, z)[0])
            if np.linalg.norm(v) < 1e-3:
                continue
            for n, e in grid:
                starts.append((n, e, z))
                vectors.append(v)
        if not starts:
            return
        size = 0.08 * max(n1 - n0, e1 - e0)
        vec = np.array(vectors)
        tips = np.array(starts) + vec / np.linalg.norm(vec, axis=1).max() * size
        pts = np.stack([frames.ned_to_scene(np.array(starts)), frames.ned_to_scene(tips)], axis=1)
        self.server.scene.add_arrows(
            f"{self.root}/currents", pts, CURRENT, shaft_radius=size * 0.02,
            head_radius=size * 0.06, head_length=size * 0.15,
        )  # fmt: skip

    def _dock(self, index: int, dock: Dock) -> None:
        """The station, its capture cone and its approach corridor, along the dock axis."""
        n, e = self.resolved.stations[index]
        st = dock.station
        frame = f"{self.root}/dock_{index}"
        self.server.scene.add_frame(
            frame, show_axes=False, position=frames.position(n, e, st.depth_m),
            wxyz=frames.heading_wxyz(math.radians(st.heading_deg)),
        )  # fmt: skip
        # in the station's level FRD frame: the vehicle comes in along +x, from −x
        tube = cylinder_along(0.4, 3.0, np.array([1.0, 0.0, 0.0])).apply_translation([1.5, 0, 0])
        self.server.scene.add_mesh_trimesh(f"{frame}/station", tube.copy())
        half = math.radians(dock.capture_cone_half_angle_deg)
        length = dock.gates.final_approach_m
        cone = trimesh.creation.cone(length * math.tan(half), length, sections=32)
        # trimesh's cone stands on z = 0 with its apex at +z: turned to +x, the apex moved to
        # the station, the open end towards the approach
        cone.apply_transform(trimesh.geometry.align_vectors([0, 0, 1], [1, 0, 0]))
        cone.apply_translation([-cone.bounds[1][0], 0, 0])
        self.server.scene.add_mesh_simple(
            f"{frame}/capture_cone", cone.vertices, cone.faces, color=CONE, opacity=0.25,
            side="double", cast_shadow=False, receive_shadow=False,
        )  # fmt: skip
        width = max(2 * dock.cross_track_limit_m, 1.0)
        corridor = trimesh.creation.box([dock.gates.terminal_homing_m, width, width])
        corridor.apply_translation([-dock.gates.terminal_homing_m / 2, 0, 0])
        self.server.scene.add_mesh_simple(
            f"{frame}/approach_corridor", corridor.vertices, corridor.faces, color=CONE,
            opacity=0.15, cast_shadow=False, receive_shadow=False,
        )  # fmt: skip
        self.server.scene.add_label(f"{frame}/label", st.position.name or "dock",
                                    position=(0.0, 0.0, -3.0))  # fmt: skip

    # the plan: track, waypoints, yo-yo band --------------------------------------------------
    def show_plan(self, plan: Plan) -> None:
        """Draw (or redraw, after an edit) the predicted track and the yo-yo depth band."""
        track = planned_points(plan, self.resolved.mission.behaviours)
        if len(track) >= 2:
            self.server.scene.add_line_segments(
                f"{self.root}/plan/track", polyline_segments(frames.ned_to_scene(track)), TRACK,
                thickness=3.0, thickness_units="screen",
            )  # fmt: skip
        self._yo_band(plan)

    def _yo_band(self, plan: Plan) -> None:
        """A translucent ribbon from the top to the bottom of the yo-yo along each glide leg."""
        behaviours = self.resolved.mission.behaviours
        verts: list[np.ndarray] = []
        for leg in plan.legs:
            b = behaviours[leg.behaviour] if 0 <= leg.behaviour < len(behaviours) else None
            profile = b.profile if isinstance(b, Goto | Yo) else None
            if profile is None or not leg.planned or leg.kind not in ("glide", "yo"):
                continue
            (n0, e0), (n1, e1) = leg.start_ne_m, leg.end_ne_m
            top, bottom = profile.top_depth_m, profile.bottom_depth_m
            verts.append(np.array([[n0, e0, top], [n1, e1, top], [n1, e1, bottom],
                                   [n0, e0, bottom]]))  # fmt: skip
        if not verts:
            return
        v = frames.ned_to_scene(np.concatenate(verts))
        base = np.arange(len(verts))[:, None] * 4
        faces = np.concatenate([base + np.array([0, 1, 2]), base + np.array([0, 2, 3])])
        self.server.scene.add_mesh_simple(
            f"{self.root}/plan/yo_band", v, faces, color=BAND, opacity=0.18, side="double",
            cast_shadow=False, receive_shadow=False,
        )  # fmt: skip

    def waypoint_positions(self) -> list[tuple[int, int, np.ndarray]]:
        """(behaviour, index, scene position at the surface) of every waypoint."""
        return [
            (b, i, frames.position(n, e, 0.0))
            for b, wps in self.resolved.waypoints.items()
            for i, (n, e) in enumerate(wps)
        ]

    # the vehicle -----------------------------------------------------------------------------
    def _vehicle(self) -> viser.FrameHandle:
        root = f"{self.root}/vehicle"
        handle = self.server.scene.add_frame(root, show_axes=False)
        for p in self.model.parts:
            self.server.scene.add_mesh_simple(
                f"{root}/{p.name}", p.mesh.vertices, p.mesh.faces, color=p.color
            )
        self.joints: dict[str, tuple[Joint, viser.FrameHandle]] = {}
        for j in self.model.joints:  # parents come before their children
            parent = f"{root}/{j.parent}" if j.parent else root
            name = f"{parent}/{j.name}"
            jh = self.server.scene.add_frame(name, show_axes=False, position=j.pivot_m)
            self.server.scene.add_mesh_simple(
                f"{name}/mesh", j.part.mesh.vertices, j.part.mesh.faces, color=j.part.color
            )
            self.joints[j.name] = (j, jh)
        return handle

    def pose(self, row: dict[str, Any]) -> None:
        """Place the vehicle (and its moving parts) at a telemetry frame; extend the trail."""
        p = frames.position(row["north_m"], row["east_m"], row["depth_m"])
        t = float(row["t_s"])
        if self._frame is not None and t > self._frame[0]:
            self._velocity = (p - self._frame[1]) / (t - self._frame[0])
            self._frame_dt = t - self._frame[0]
        self._frame = (t, p)
        self._row = row
        yaw = math.radians(row["yaw_deg"])
        wxyz = frames.body_wxyz(math.radians(row["roll_deg"]), math.radians(row["pitch_deg"]), yaw)
        with self.server.atomic():
            self.vehicle.wxyz = wxyz
            for j, handle in self.joints.values():
                value = row.get(j.column)
                if j.kind == "angle" and value is not None:
                    handle.wxyz = _axis_angle_wxyz(j.axis, float(value))
        self.heading_rad = yaw
        self._place(p)
        self._extend_trail(p, time.monotonic())

    def advance(self, sim_t: float) -> None:
        """Between frames (a run's frames come at its control rate, seconds apart at 1x): move
        the vehicle on at its last velocity to the time the run shows, at most two frame
        intervals ahead, and turn the propellers with their thrust."""
        if self._frame is None:
            return
        now = time.monotonic()
        dt_wall, self._posed = now - self._posed, now
        t, p = self._frame
        ahead = min(max(sim_t - t, 0.0), 2.0 * self._frame_dt)
        with self.server.atomic():
            self._place(p + self._velocity * ahead)
            for j, handle in self.joints.values():
                value = self._row.get(j.column)
                if j.kind == "spin" and value is not None:
                    rate = 2 * math.pi * SPIN_REV_S * float(value) / j.max_value
                    angle = (self._spin.get(j.name, 0.0) + rate * dt_wall) % (2 * math.pi)
                    self._spin[j.name] = angle
                    handle.wxyz = _axis_angle_wxyz(j.axis, angle)
        self._move_trail_head(self.position - self.offset)

    def _place(self, p: np.ndarray) -> None:
        self.vehicle.position = p
        self.position = self.offset + p

    def set_model_scale(self, scale: float) -> None:
        self.vehicle.scale = scale

    def _extend_trail(self, p: np.ndarray, now: float) -> None:
        if self._trail_last is None:
            self._trail_last = p
            self._trail_opened = now
            return
        last = self._trail_pending[-1] if self._trail_pending else self._trail_last
        if np.linalg.norm(p - last) >= TRAIL_MIN_STEP_M:
            self._trail_pending.append(p)
        if self._trail_pending and (
            len(self._trail_pending) >= TRAIL_CHUNK_POINTS
            or now - self._trail_opened >= TRAIL_CHUNK_S
        ):
            self.flush_trail()
        self._move_trail_head(p)

    def _move_trail_head(self, p: np.ndarray) -> None:
        """The one segment from the last chunk to the vehicle, moved every update."""
        if self._trail_last is None:
            return
        head = np.stack([self._trail_last, p])[None]
        if self._trail_head is None:
            self._trail_head = self.server.scene.add_line_segments(
                f"{self.root}/trail_head", head, TRAIL, thickness=2.5, thickness_units="screen"
            )
        else:
            self._trail_head.points = head

    def flush_trail(self) -> None:
        """Send the points since the last chunk as a new chunk of segments."""
        if not self._trail_pending or self._trail_last is None:
            return
        pts = np.vstack([self._trail_last, *self._trail_pending])
        self._add_chunk(0, polyline_segments(pts))
        self._trail_last, self._trail_pending = pts[-1], []
        self._trail_opened = time.monotonic()
        self._merge_chunks()

    def _add_chunk(self, level: int, segments: np.ndarray) -> None:
        name = f"{self.root}/trail/{level}_{self._trail_serial:07d}"
        self._trail_serial += 1
        handle = self.server.scene.add_line_segments(
            name, segments, TRAIL, thickness=2.5, thickness_units="screen"
        )
        self.trail.append((level, handle))
        self.trail_segments_sent += len(segments)

    def _merge_chunks(self) -> None:
        """Merge the newest ``TRAIL_MERGE`` chunks of one level into one of the next, like the
        digits of a counter: a long flight stays at a few dozen nodes (viser keeps every node
        for the browsers that join later), each segment is sent again at most once per level,
        never the whole line, and older track is kept coarser."""
        while len(self.trail) >= TRAIL_MERGE:
            group = self.trail[-TRAIL_MERGE:]
            level = group[0][0]
            if any(lv != level for lv, _ in group):
                return
            segments = np.concatenate([np.asarray(h.points) for _, h in group])
            del self.trail[-TRAIL_MERGE:]
            # older track, coarser: a point per 4^level × the minimum step (a yo-yo is
            # hundreds of metres long; metres of detail of an hour ago are not missed)
            step = TRAIL_MIN_STEP_M * 4.0**level
            self._add_chunk(level + 1, _thinned(segments, step))  # before the small ones go
            for _, h in group:
                h.remove()

    def remove(self) -> None:
        """Take the run out of the scene (its children go with it)."""
        self._root.remove()


def configure_world(server: viser.ViserServer) -> None:
    """Scene-wide settings: Z up, and plain lights (an environment map's reflections wash the
    seabed out at the grazing angles an underwater view looks at)."""
    server.scene.set_up_direction("+z")
    server.scene.configure_environment_map(None)
    server.scene.configure_default_lights(enabled=True, cast_shadow=False)

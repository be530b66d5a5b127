"""A recognisable 3D model of a vehicle, built from its own file: hull shape, length, diameter,
span, thrusters and control surfaces.

Meshes are in the body FRD frame (x forward, y right, z down) with the origin at the centre of
buoyancy, taken at mid-length. Parts that move with the run (a propeller turning with its
thrust, a thruster mount or an elevator turning with its deflection) are ``Joint``s, posed from
the telemetry column of the same name.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
import trimesh

from sim_core import Vehicle
from sim_core.vehicle_spec import Thruster

Rgb = tuple[int, int, int]
SECTIONS = 32  # facets around a hull

# colours of the real vehicles where they have one
HULL_COLOURS: dict[str, Rgb] = {
    "slocum": (245, 205, 30),
    "efolaga": (250, 190, 20),
    "zju-hybrid": (240, 120, 30),
    "hsug": (235, 235, 235),
    "rhug": (70, 120, 200),
}
DEFAULT_HULL: Rgb = (230, 230, 235)
WING: Rgb = (40, 40, 45)
PROPELLER: Rgb = (60, 60, 60)
TUNNEL: Rgb = (25, 25, 25)
ACCENT: Rgb = (200, 40, 40)


@dataclass(frozen=True)
class Part:
    name: str
    mesh: trimesh.Trimesh
    color: Rgb


@dataclass(frozen=True)
class Joint:
    """A part that turns about ``axis`` (body FRD) through ``pivot_m`` (in its parent's frame).

    ``spin``: the telemetry column is a thrust, turned into a visible rate of turn; ``angle``:
    the column is a deflection in rad.
    """

    name: str
    part: Part
    pivot_m: np.ndarray
    axis: np.ndarray
    column: str
    kind: Literal["spin", "angle"]
    parent: str | None = None
    max_value: float = 1.0  # full-scale thrust of a spinning part


@dataclass(frozen=True)
class VehicleModel:
    vehicle: str
    length_m: float
    parts: list[Part] = field(default_factory=list)
    joints: list[Joint] = field(default_factory=list)

    def hull(self) -> Part:
        return next(p for p in self.parts if p.name == "hull")

    def extent_m(self) -> np.ndarray:
        """The size of the whole model at rest along body x, y, z."""
        meshes = [p.mesh for p in self.parts] + [self._at_rest(j) for j in self.joints]
        bounds = np.array([m.bounds for m in meshes])
        return bounds[:, 1].max(axis=0) - bounds[:, 0].min(axis=0)

    def _at_rest(self, j: Joint) -> trimesh.Trimesh:
        offset = np.array(j.pivot_m, dtype=float)
        parent = j.parent
        while parent is not None:
            p = next(k for k in self.joints if k.name == parent)
            offset = offset + p.pivot_m
            parent = p.parent
        return j.part.mesh.copy().apply_translation(offset)


# primitives ----------------------------------------------------------------------------------
_Z_TO_X = trimesh.transformations.rotation_matrix(math.pi / 2, [0, 1, 0])  # maps +z onto +x


def revolved_hull(length: float, diameter: float, nose: float = 0.12, tail: float = 0.22,
                  tail_radius: float = 0.25) -> trimesh.Trimesh:  # fmt: skip
    """A torpedo along body x from −L/2 to +L/2: elliptic nose, cylinder, tapered tail cone
    (fractions of the length) ending in a flat disc of ``tail_radius`` × the hull radius."""
    r, half = diameter / 2, length / 2
    nose_len, tail_len = nose * length, tail * length
    a = np.linspace(0.0, math.pi / 2, 9)
    nose_pts = [(r * math.sin(t), half - nose_len * (1 - math.cos(t))) for t in a]  # tip first
    profile = [
        (0.0, -half), (r * tail_radius, -half), (r, -half + tail_len),
        *reversed(nose_pts),
    ]  # fmt: skip
    profile[-1] = (0.0, half)
    mesh = trimesh.creation.revolve(np.array(profile), sections=SECTIONS)
    return mesh.apply_transform(_Z_TO_X)


def plate(outline_xy: np.ndarray, thickness: float, z: float = 0.0) -> trimesh.Trimesh:
    """A flat convex plate with this planform (body x, y), ``thickness`` thick about ``z``."""
    pts = np.asarray(outline_xy, dtype=float)
    top = np.column_stack([pts, np.full(len(pts), z - thickness / 2)])
    bottom = np.column_stack([pts, np.full(len(pts), z + thickness / 2)])
    return trimesh.convex.convex_hull(np.vstack([top, bottom]))


def fin(outline_xz: np.ndarray, thickness: float, y: float = 0.0) -> trimesh.Trimesh:
    """A vertical plate with this outline in body (x, z)."""
    pts = np.asarray(outline_xz, dtype=float)
    left = np.column_stack([pts[:, 0], np.full(len(pts), y - thickness / 2), pts[:, 1]])
    right = np.column_stack([pts[:, 0], np.full(len(pts), y + thickness / 2), pts[:, 1]])
    return trimesh.convex.convex_hull(np.vstack([left, right]))


def cylinder_along(radius: float, length: float, axis: np.ndarray) -> trimesh.Trimesh:
    """A closed cylinder centred at the origin along ``axis``."""
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    transform = trimesh.geometry.align_vectors([0, 0, 1], axis)
    return trimesh.creation.cylinder(radius, length, sections=SECTIONS, transform=transform)


def propeller(diameter: float, blades: int = 3) -> trimesh.Trimesh:
    """A hub and twisted blades turning about body x, centred at the origin."""
    r = diameter / 2
    parts = [cylinder_along(0.22 * r, 0.5 * r, np.array([1.0, 0.0, 0.0]))]
    for k in range(blades):
        blade = trimesh.creation.box([0.04 * diameter, 0.02 * diameter, 0.78 * r])
        blade.apply_translation([0, 0, -(0.22 * r + 0.39 * r)])
        pitch = trimesh.transformations.rotation_matrix(math.radians(35), [0, 0, 1])
        blade.apply_transform(pitch)
        turn = trimesh.transformations.rotation_matrix(2 * math.pi * k / blades, [1, 0, 0])
        parts.append(blade.apply_transform(turn))
    return trimesh.util.concatenate(parts)


# assembly ------------------------------------------------------------------------------------
def _wings(length: float, diameter: float, span: float, x_root: float) -> trimesh.Trimesh:
    """A swept wing pair through the hull, the root leading edge at ``x_root``."""
    root = 0.13 * length
    tip, sweep, s = 0.55 * root, 0.6 * root, span / 2
    outline = np.array([(x_root, diameter / 4), (x_root - sweep, s), (x_root - sweep - tip, s),
                        (x_root - root, diameter / 4)])  # fmt: skip
    right = plate(outline, 0.012 * length)
    left = plate(outline * [1, -1], 0.012 * length)
    return trimesh.util.concatenate([left, right])


def _tail_fin(length: float, diameter: float, y: float = 0.0) -> trimesh.Trimesh:
    """A swept vertical fin on top of the tail (z up is negative)."""
    half, r = length / 2, diameter / 2
    x0 = -half + 0.06 * length
    outline = [(x0 + 0.09 * length, -0.6 * r), (x0, -0.6 * r), (x0 - 0.03 * length, -1.9 * r),
               (x0 + 0.015 * length, -1.9 * r)]  # fmt: skip
    return fin(np.array(outline), 0.01 * length, y)


def _thruster_joints(v: Vehicle, prefix: str = "") -> tuple[list[Part], list[Joint]]:
    """Propellers of the thrusters along body x (their mounts too); tunnels of the others."""
    parts: list[Part] = []
    joints: list[Joint] = []
    seen: set[tuple[float, ...]] = set()
    for t in v.spec.thrusters:
        pos = np.array(t.position_m.value)
        direction = np.array(t.direction.value)
        if abs(direction[0]) > 0.9:
            joints.extend(_propeller_joints(t, pos))
            continue
        key = (*np.round(pos, 3), *np.round(np.abs(direction), 3))
        if key in seen:  # a one-way pump pair shares its tunnel
            continue
        seen.add(key)
        tunnel = cylinder_along(
            max(t.disk_diameter_m.value, 0.02) / 2, v.spec.geometry.diameter_m.value * 1.04,
            direction,
        ).apply_translation(pos)  # fmt: skip
        parts.append(Part(f"{prefix}tunnel_{t.name}", tunnel, TUNNEL))
    return parts, joints


def _propeller_joints(t: Thruster, pos: np.ndarray) -> list[Joint]:
    prop = Part(f"propeller_{t.name}", propeller(t.disk_diameter_m.value), PROPELLER)
    spin_axis = np.array([1.0, 0.0, 0.0])
    full = max(abs(t.thrust_n.value[0]), abs(t.thrust_n.value[1]), 1e-9)
    if t.mount is None:
        return [Joint(prop.name, prop, pos, spin_axis, t.name, "spin", max_value=full)]
    # a vectoring mount turns about body z at the thruster; the propeller sits on it
    housing = Part(
        f"mount_{t.name}", cylinder_along(t.disk_diameter_m.value * 0.18, 0.1 *
                                          t.disk_diameter_m.value, np.array([1.0, 0.0, 0.0])),
        PROPELLER,
    )  # fmt: skip
    mount = Joint(housing.name, housing, pos, np.array([0.0, 0.0, 1.0]), f"{t.name}.mount",
                  "angle")  # fmt: skip
    offset = np.array([-0.12 * t.disk_diameter_m.value, 0.0, 0.0])
    return [mount, Joint(prop.name, prop, offset, spin_axis, t.name, "spin", mount.name, full)]


def _torpedo(v: Vehicle, colour: Rgb) -> VehicleModel:
    g = v.spec.geometry
    length, diameter = g.length_m.value, g.diameter_m.value
    propelled = bool(v.propulsion_thrusters)
    hull = revolved_hull(length, diameter, tail_radius=0.45 if propelled else 0.2)
    parts = [Part("hull", hull, colour)]
    if g.span_m is not None:
        parts.append(Part("wings", _wings(length, diameter, g.span_m.value, 0.02 * length), WING))
    parts.append(Part("fin", _tail_fin(length, diameter), WING))
    more, joints = _thruster_joints(v)
    return VehicleModel(v.name, length, parts + more, joints)


def _ray(v: Vehicle, colour: Rgb) -> VehicleModel:
    g = v.spec.geometry
    length, thickness = g.length_m.value, g.diameter_m.value
    span = g.span_m.value if g.span_m is not None else length
    body = trimesh.creation.icosphere(subdivisions=4)
    body.apply_scale([length / 2, span / 2, thickness / 2])
    parts = [Part("hull", body, colour)]
    parts.append(Part("fin", _tail_fin(length, thickness * 0.9), WING))
    more, joints = _thruster_joints(v)
    for j in joints:  # a nacelle in front of each propeller
        nacelle = cylinder_along(0.3 * j.part.mesh.extents[1], 0.18 * length, np.array([1, 0, 0]))
        parts.append(Part(f"nacelle_{j.column}", nacelle.apply_translation(
            j.pivot_m + np.array([0.09 * length, 0, 0])), colour))  # fmt: skip
    return VehicleModel(v.name, length, parts + more, joints)


def _twin_hull(v: Vehicle, colour: Rgb) -> VehicleModel:
    g = v.spec.geometry
    length, diameter = g.length_m.value, g.diameter_m.value
    span = g.span_m.value if g.span_m is not None else 3 * diameter
    y = (span - diameter) / 2
    half = length / 2
    left = revolved_hull(length, diameter, tail_radius=0.45).apply_translation([0, -y, 0])
    right = revolved_hull(length, diameter, tail_radius=0.45).apply_translation([0, y, 0])
    parts = [
        Part("hull", trimesh.util.concatenate([left, right]), colour),
        # the fixed wing fills the gap between the hulls, centred a quarter length aft
        Part(
            "wing",
            plate(
                np.array([(0.0, -y), (0.0, y), (-0.33 * length, y), (-0.33 * length, -y)])
                - np.array([0.07 * length, 0]),
                0.02 * length,
            ),
            WING,
        ),
        Part("fin_left", _tail_fin(length, diameter).apply_translation([0, -y, 0]), ACCENT),
        Part("fin_right", _tail_fin(length, diameter).apply_translation([0, y, 0]), ACCENT),
    ]
    more, joints = _thruster_joints(v)
    for s in v.spec.control_surfaces:
        if s.kind != "elevator":
            continue
        chord = 0.06 * length
        pivot = np.array([-half + 0.02 * length + chord / 4, 0.0, 0.0])
        blade = plate(np.array([(chord / 4, -y), (chord / 4, y), (-0.75 * chord, y),
                                (-0.75 * chord, -y)]), 0.012 * length)  # fmt: skip
        part = Part(f"surface_{s.name}", blade, ACCENT)
        # positive deflection is trailing edge down: about body −y in FRD
        joints.append(Joint(part.name, part, pivot, np.array([0.0, -1.0, 0.0]), s.name, "angle"))
    return VehicleModel(v.name, length, parts + more, joints)


BUILDERS = {"torpedo": _torpedo, "ray": _ray, "twin_hull": _twin_hull}


def vehicle_model(v: Vehicle) -> VehicleModel:
    """The model of a vehicle, after its geometry's shape."""
    return BUILDERS[v.spec.geometry.shape](v, HULL_COLOURS.get(v.name, DEFAULT_HULL))

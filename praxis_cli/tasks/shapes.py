"""Small constructors for the geoms and marker poses the task definitions are made of."""

from __future__ import annotations

import numpy as np

from praxis_cli.geometry import SE3, SO3
from praxis_cli.tasks.base import GeomDef, MarkerDef

Rgba = tuple[float, float, float, float]


def pose(
    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0), rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
) -> SE3:
    """``SE3`` from URDF-style rpy [rad] and position [m]."""
    return SE3.from_rpy_xyz(rpy, xyz)


def box(
    half: tuple[float, float, float],
    xyz: tuple[float, float, float],
    rgba: Rgba,
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> GeomDef:
    """A box with half-sizes ``half`` [m] centred at ``xyz`` [m]."""
    return GeomDef("box", half, pose(xyz, rpy), rgba)


def cylinder(
    radius: float,
    half_length: float,
    xyz: tuple[float, float, float],
    rgba: Rgba,
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> GeomDef:
    """A cylinder along its local z, radius and half-length [m], centred at ``xyz`` [m]."""
    return GeomDef("cylinder", (radius, half_length), pose(xyz, rpy), rgba)


def ring_wall(
    radius: float, thickness: float, z0: float, height: float, rgba: Rgba, *, segments: int = 16
) -> tuple[GeomDef, ...]:
    """A cylindrical wall of ``segments`` boxes, centre-line ``radius`` [m], from height z0 [m] up."""
    half_width = radius * np.tan(np.pi / segments) * 1.08
    geoms = []
    for k in range(segments):
        yaw = 2.0 * np.pi * k / segments
        xyz = (radius * np.cos(yaw), radius * np.sin(yaw), z0 + height / 2.0)
        geoms.append(box((thickness / 2.0, half_width, height / 2.0), xyz, rgba, (0.0, 0.0, yaw)))
    return tuple(geoms)


def open_box(
    outer: tuple[float, float, float], wall: float, rgba: Rgba, *, z0: float = 0.0
) -> tuple[GeomDef, ...]:
    """An open-top box: floor and four walls, outer size ``outer`` (x, y, z) [m], from height z0 [m]."""
    lx, ly, lz = (s / 2.0 for s in outer)
    w = wall / 2.0
    return (
        box((lx, ly, w), (0.0, 0.0, z0 + w), rgba),
        box((w, ly, lz), (lx - w, 0.0, z0 + lz), rgba),
        box((w, ly, lz), (-lx + w, 0.0, z0 + lz), rgba),
        box((lx - wall, w, lz), (0.0, ly - w, z0 + lz), rgba),
        box((lx - wall, w, lz), (0.0, -ly + w, z0 + lz), rgba),
    )


def facing_robot(xyz: tuple[float, float, float], *, tilt_deg: float = 0.0) -> SE3:
    """Marker pose on a face looking along the object's -x (toward the robot), tilted back by ``tilt_deg``.

    Marker x = object -y (right as seen from the robot), marker y = object z (up), marker z = object -x.
    A positive tilt turns the face up toward the head camera.
    """
    columns = np.array([[0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]]).T
    tilt = SO3.from_rpy(0.0, np.deg2rad(tilt_deg), 0.0)
    return SE3.from_rotation_translation(tilt @ SO3.from_matrix(columns), xyz)


def facing_up(xyz: tuple[float, float, float]) -> SE3:
    """Marker pose on a top face: marker z = object z, marker y (up in the image) = object +x (away)."""
    columns = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]).T
    return SE3.from_rotation_translation(SO3.from_matrix(columns), xyz)


def marker(marker_id: int, size_m: float, T_object_marker: SE3, dictionary: str = "DICT_4X4_50") -> MarkerDef:
    """A marker of the project's default dictionary."""
    return MarkerDef(dictionary, marker_id, size_m, T_object_marker)


def wrist(
    xyz: tuple[float, float, float], x_axis: tuple[float, float, float], z_axis: tuple[float, float, float]
) -> SE3:
    """A wrist pose from its origin [m], finger direction (x) and palm normal (z), orthonormalised.

    ``z_axis`` is kept; ``x_axis`` is made orthogonal to it; y = z x x (CONVENTIONS hand frame).
    """
    z = np.asarray(z_axis, dtype=float) / np.linalg.norm(z_axis)
    x = np.asarray(x_axis, dtype=float)
    x = x - (x @ z) * z
    x /= np.linalg.norm(x)
    return SE3.from_rotation_translation(SO3.from_matrix(np.stack([x, np.cross(z, x), z], axis=1)), xyz)

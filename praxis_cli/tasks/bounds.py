"""Bounding cylinders of task objects, in each object's own frame, from its collision geoms.

Compile (which hand holds a carried object, ``compile/held_hands.py``) and the runtime (clearance of hand moves,
``runtime/clearance.py``) share them.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from praxis_cli.tasks.base import GeomDef, TaskDefinition


@dataclass(frozen=True)
class ObjectBounds:
    """A vertical cylinder bounding an object in its own frame, and whether the object is round.

    Attributes:
        radius_m: Largest distance of any collision geom from the object's z axis [m].
        z_min_m: Lowest point [m].
        z_max_m: Highest point [m].
        round_about_z: The object is round about its z axis (``ObjectDef.round_about_z``): its perceived spin
            is not used for re-grounding (``regrounding.align_spin``).
        geoms: The collision geoms it bounds, in the object frame (articulated parts at their joint's zero),
            for :func:`shape_distance`; empty where only the cylinder is known.
    """

    radius_m: float
    z_min_m: float
    z_max_m: float
    round_about_z: bool = False
    geoms: tuple[GeomDef, ...] = field(default=(), compare=False, repr=False)


def geom_extremes(g: GeomDef) -> np.ndarray:
    """(M, 3) extreme points of the geom in the object frame [m]: box corners, or rims of round geoms."""
    if g.shape == "box":
        local = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * np.asarray(g.size[:3])
    else:
        r = g.size[0]
        half = r if g.shape == "sphere" else g.size[1] + (r if g.shape == "capsule" else 0.0)
        a = np.linspace(0.0, 2.0 * np.pi, 12, endpoint=False)
        rim = np.stack([r * np.cos(a), r * np.sin(a)], axis=1)
        local = np.concatenate([np.column_stack([rim, np.full(12, z)]) for z in (-half, half)])
    return local @ g.T_object_geom.rotation.as_matrix().T + g.T_object_geom.translation


def object_bounds(task: TaskDefinition) -> dict[str, ObjectBounds]:
    """Object name -> its bounding cylinder, for every movable task object with collision geoms."""
    out = {}
    for obj in task.objects:
        geoms = [g for g in obj.geoms if g.collide]
        for part in obj.parts:  # at the joint's zero
            geoms += [replace(g, T_object_geom=part.T_object_part @ g.T_object_geom) for g in part.geoms if g.collide]
        if not geoms:
            continue
        pts = np.concatenate([geom_extremes(g) for g in geoms])
        out[obj.name] = ObjectBounds(float(np.hypot(pts[:, 0], pts[:, 1]).max()), float(pts[:, 2].min()),
                                     float(pts[:, 2].max()), obj.round_about_z, tuple(geoms))
    return out


def outside_distance(points_object: np.ndarray, b: ObjectBounds) -> np.ndarray:
    """(N,) distance [m] of points (N, 3) in the object frame outside its cylinder (negative inside)."""
    radial = np.hypot(points_object[:, 0], points_object[:, 1]) - b.radius_m
    vertical = np.maximum(b.z_min_m - points_object[:, 2], points_object[:, 2] - b.z_max_m)
    return _signed(np.stack([radial, vertical], axis=1))


def _signed(q: np.ndarray) -> np.ndarray:
    """(N,) signed distance from per-axis excesses (N, k) over a box-like shape's extents [m] (negative inside)."""
    return np.linalg.norm(np.maximum(q, 0.0), axis=1) + np.minimum(q.max(axis=1), 0.0)


def geom_distance(points_object: np.ndarray, g: GeomDef) -> np.ndarray:
    """(N,) signed distance [m] of points (N, 3) in the object frame from the geom ``g`` (negative inside)."""
    local = (np.asarray(points_object, float) - g.T_object_geom.translation) @ g.T_object_geom.rotation.as_matrix()
    if g.shape == "sphere":
        return np.linalg.norm(local, axis=1) - g.size[0]
    if g.shape == "capsule":
        on_axis = np.clip(local[:, 2], -g.size[1], g.size[1])
        return np.linalg.norm(local - on_axis[:, None] * np.array([0.0, 0.0, 1.0]), axis=1) - g.size[0]
    if g.shape == "cylinder":
        return _signed(np.stack([np.hypot(local[:, 0], local[:, 1]) - g.size[0], np.abs(local[:, 2]) - g.size[1]],
                                axis=1))
    return _signed(np.abs(local) - np.asarray(g.size[:3], float))


def shape_distance(points_object: np.ndarray, b: ObjectBounds) -> np.ndarray:
    """(N,) signed distance [m] of points (N, 3) in the object frame from its geoms, or its cylinder without them."""
    if not b.geoms:
        return outside_distance(points_object, b)
    return np.min([geom_distance(points_object, g) for g in b.geoms], axis=0)


__all__ = ["ObjectBounds", "geom_distance", "geom_extremes", "object_bounds", "outside_distance", "shape_distance"]

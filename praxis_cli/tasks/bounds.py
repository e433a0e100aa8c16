"""Bounding cylinders of task objects, in each object's own frame, from its collision geoms.

Compile (which hand holds a carried object, ``compile/held_hands.py``) and the runtime (clearance of hand moves,
``runtime/clearance.py``) share them.
"""

from __future__ import annotations

from dataclasses import dataclass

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
    """

    radius_m: float
    z_min_m: float
    z_max_m: float
    round_about_z: bool = False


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
        pts = [geom_extremes(g) for g in obj.geoms if g.collide]
        for part in obj.parts:  # at the joint's zero
            R, t = part.T_object_part.rotation.as_matrix(), part.T_object_part.translation
            pts += [geom_extremes(g) @ R.T + t for g in part.geoms if g.collide]
        if not pts:
            continue
        pts = np.concatenate(pts)
        out[obj.name] = ObjectBounds(float(np.hypot(pts[:, 0], pts[:, 1]).max()), float(pts[:, 2].min()),
                                     float(pts[:, 2].max()), obj.round_about_z)
    return out


def outside_distance(points_object: np.ndarray, b: ObjectBounds) -> np.ndarray:
    """(N,) distance [m] of points (N, 3) in the object frame outside its cylinder (negative inside)."""
    radial = np.hypot(points_object[:, 0], points_object[:, 1]) - b.radius_m
    vertical = np.maximum(b.z_min_m - points_object[:, 2], points_object[:, 2] - b.z_max_m)
    outside = np.hypot(np.maximum(radial, 0.0), np.maximum(vertical, 0.0))
    return np.where((radial > 0.0) | (vertical > 0.0), outside, np.maximum(radial, vertical))


__all__ = ["ObjectBounds", "geom_extremes", "object_bounds", "outside_distance"]

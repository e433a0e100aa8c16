"""Clearance of an empty hand's transit moves from the task objects (bounding cylinders, no physics).

The demonstrated paths between keyframes are a human hand's; the Revo2 is larger (palm 8.6 x 7.8 x 3.4 cm)
and a joint-space segment sweeps it on an arc. Moving to a waiting pose or to a demonstrated pre-grasp, the
hand pushed Pour Water's bottle over in simulation. Each object is bounded by a vertical cylinder in its own
frame (from the task's collision geoms); the open hand by points in its EE frame padded by
``HAND_POINT_RADIUS_M``; a segment is checked at evenly spaced joint-space samples.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping

import numpy as np

from praxis_cli.geometry import SE3
from praxis_cli.kinematics import ArmKinematics
from praxis_cli.robots.assembly import g1_revo2_model
from praxis_cli.robots.model import Box, Capsule
from praxis_cli.tasks.bounds import ObjectBounds, geom_extremes, object_bounds, outside_distance, shape_distance

HAND_POINT_RADIUS_M = 0.012
"""Padding of each hand point: about a finger's radius [m]."""


def _open_hand_points() -> np.ndarray:
    """(N, 3) points [m] of the open Revo2 hand in ``{side}_ee`` (x to the fingers, z out of the palm)."""
    palm = [(x, y, z) for x in (0.005, 0.045, 0.085) for y in (-0.035, 0.0, 0.035) for z in (-0.018, 0.01)]
    fingers = [(x, y, 0.0) for x in (0.105, 0.125, 0.145) for y in (-0.03, -0.01, 0.01, 0.03)]
    out = np.array(palm + fingers, dtype=float)
    out.setflags(write=False)
    return out


HAND_POINTS_EE = _open_hand_points()

_THUMB_AUX_UNITS = np.array([0.0, 333.0, 667.0, 1000.0])
_THUMB_BASE = np.array([[0.028, 0.033, 0.007], [0.028, 0.030, 0.014], [0.028, 0.024, 0.018], [0.028, 0.017, 0.019]])
_THUMB_TIP = np.array([[0.039, 0.111, 0.010], [0.039, 0.096, 0.055], [0.039, 0.060, 0.087], [0.039, 0.014, 0.096]])
"""The straight thumb's base and tip in the left ``left_ee`` [m] at ThumbAux 0, 333, 667, 1000 (MJCF FK; the
right hand's are y-mirrored)."""


def thumb_points(side: str, thumb_aux_units: float) -> np.ndarray:
    """(4, 3) points [m] along the straight Revo2 thumb in ``{side}_ee`` at ThumbAux ``thumb_aux_units``."""
    base = np.array([np.interp(thumb_aux_units, _THUMB_AUX_UNITS, _THUMB_BASE[:, j]) for j in range(3)])
    tip = np.array([np.interp(thumb_aux_units, _THUMB_AUX_UNITS, _THUMB_TIP[:, j]) for j in range(3)])
    points = base + np.linspace(0.0, 1.0, 4)[:, None] * (tip - base)
    return points * (1.0, 1.0 if side == "left" else -1.0, 1.0)


def hand_clearance(T_robot_ee: SE3, objects: Mapping[str, tuple[SE3, ObjectBounds]], side: str = "right",
                   thumb_aux_units: float = 0.0) -> tuple[float, str]:
    """Least distance [m] between the padded open hand at ``T_robot_ee`` and any object, and which object.

    The straight thumb is turned to ``thumb_aux_units`` (ThumbAux command) on ``side``.
    """
    return _points_clearance(np.concatenate([HAND_POINTS_EE, thumb_points(side, thumb_aux_units)]), T_robot_ee,
                             objects)


def _points_clearance(points_ee: np.ndarray, T_robot_ee: SE3,
                      objects: Mapping[str, tuple[SE3, ObjectBounds]]) -> tuple[float, str]:
    """Least distance [m] of the padded ``points_ee`` (N, 3) at ``T_robot_ee`` from any object, and which object."""
    best, name = np.inf, ""
    for obj, (T_robot_object, bounds) in objects.items():
        local = (T_robot_object.inverse() @ T_robot_ee) @ points_ee
        d = float(outside_distance(local, bounds).min()) - HAND_POINT_RADIUS_M
        if d < best:
            best, name = d, obj
    return best, name


def thumb_clearance(T_robot_ee: SE3, objects: Mapping[str, tuple[SE3, ObjectBounds]], side: str,
                    thumb_aux_units: float) -> float:
    """Least distance [m] of the padded straight thumb alone, turned to ``thumb_aux_units``, from ``objects``."""
    return _points_clearance(thumb_points(side, thumb_aux_units), T_robot_ee, objects)[0]


def thumb_sweep_dip(T_robot_ee: SE3, objects: Mapping[str, tuple[SE3, ObjectBounds]], side: str,
                    aux_from_units: float, aux_to_units: float, samples: int = 8) -> float:
    """How much nearer [m] to ``objects`` the thumb comes turning from ``aux_from_units`` to ``aux_to_units``.

    0 where the turn never brings it nearer than it starts. ThumbAux turns the thumb about the fingers' axis,
    from out of the palm (1000) to beside it (0): a cup lying across the palm is in that sweep.
    """
    start = thumb_clearance(T_robot_ee, objects, side, aux_from_units)
    sweep = min(thumb_clearance(T_robot_ee, objects, side, a)
                for a in np.linspace(aux_from_units, aux_to_units, samples + 1)[1:])
    return max(0.0, start - sweep)


PALM_CENTRE_EE = np.array([0.045, 0.0, 0.0])
"""The palm centre in ``{side}_ee`` [m] (4.5 cm along the fingers)."""


def palm_distance(T_robot_ee: SE3, T_robot_object: SE3, bounds: ObjectBounds) -> float:
    """Distance [m] of the palm centre from the object's bounding cylinder (negative inside)."""
    point = (T_robot_object.inverse() @ T_robot_ee) @ PALM_CENTRE_EE
    return float(outside_distance(np.asarray(point, float).reshape(1, 3), bounds)[0])


def segment_clearance(kin: ArmKinematics, side: str, q_from: np.ndarray, q_to: np.ndarray,
                      objects: Mapping[str, tuple[SE3, ObjectBounds]], samples: int = 10,
                      thumb_aux_units: float = 0.0) -> tuple[float, str]:
    """Least clearance [m] of the open hand along the joint-space segment ``q_from`` -> ``q_to`` (7,) [rad]."""
    best, name = np.inf, ""
    for s in np.linspace(0.0, 1.0, samples + 1)[1:]:
        T = kin.forward((1.0 - s) * q_from + s * q_to, side)
        d, obj = hand_clearance(T, objects, side, thumb_aux_units)
        if d < best:
            best, name = d, obj
    return best, name


def posed(obstacles: Mapping[str, ObjectBounds], poses: Mapping[str, SE3],
          without: str | None = None) -> dict[str, tuple[SE3, ObjectBounds]]:
    """Object name -> (pose, bounds) of the ``obstacles`` that have a pose in ``poses``, except ``without``."""
    return {n: (poses[n], b) for n, b in obstacles.items() if n in poses and n != without}


FOREARM_LINKS = ("elbow_link", "wrist_roll_link", "wrist_pitch_link", "wrist_yaw_link")
"""The links behind the hand (``{side}_`` + name) whose clearance from the objects a target is checked for."""


@functools.lru_cache(maxsize=2)
def forearm_spheres(side: str) -> tuple[tuple[str, np.ndarray, np.ndarray], ...]:
    """Per :data:`FOREARM_LINKS` link of ``side``: its name, sphere centres (N, 3) in its frame [m], radii (N,) [m].

    The spheres cover the link's collision capsules of the praxis description (centres along each axis no
    further apart than half the radius: the capsule's surface lies within 3 % of the radius of their union)
    and its spheres; boxes by their bounding sphere.
    """
    links = {link.name: link for link in g1_revo2_model().links}
    out = []
    for name in (f"{side}_{n}" for n in FOREARM_LINKS):
        centres, radii = [], []
        for p in links[name].collision:
            if isinstance(p, Capsule):
                a, b = np.asarray(p.a, float), np.asarray(p.b, float)
                n = int(np.ceil(np.linalg.norm(b - a) / (0.5 * p.radius))) + 1
                centres += list(a + np.linspace(0.0, 1.0, n)[:, None] * (b - a))
                radii += [p.radius] * n
            elif isinstance(p, Box):
                centres.append(np.asarray(p.center, float))
                radii.append(0.5 * float(np.linalg.norm(p.size)))
            else:
                centres.append(np.asarray(p.center, float))
                radii.append(p.radius)
        out.append((name, np.array(centres).reshape(-1, 3), np.array(radii)))
    return tuple(out)


def forearm_clearance(kin: ArmKinematics, side: str, q: np.ndarray,
                      objects: Mapping[str, tuple[SE3, ObjectBounds]]) -> tuple[float, str]:
    """Least distance [m] of ``side``'s forearm (:func:`forearm_spheres`) at ``q`` (7,) [rad] from ``objects``.

    Measured to the objects' collision geoms where their bounds carry them (the walls of an open tray, not its
    bounding cylinder), negative inside. Also returns which object ("" without objects).
    """
    spheres = forearm_spheres(str(side))
    poses = kin.link_poses(q, str(side), [name for name, _, _ in spheres])
    best, which = np.inf, ""
    for obj, (T_robot_object, bounds) in objects.items():
        T_object_robot = T_robot_object.inverse()
        for T_robot_link, (_, centres, radii) in zip(poses, spheres, strict=True):
            local = (T_object_robot @ T_robot_link) @ centres
            d = float(np.min(shape_distance(local, bounds) - radii))
            if d < best:
                best, which = d, obj
    return best, which


__all__ = ["FOREARM_LINKS", "HAND_POINTS_EE", "HAND_POINT_RADIUS_M", "PALM_CENTRE_EE", "ObjectBounds",
           "forearm_clearance", "forearm_spheres", "geom_extremes", "hand_clearance", "object_bounds", "palm_distance",
           "posed", "segment_clearance", "thumb_clearance", "thumb_points", "thumb_sweep_dip"]

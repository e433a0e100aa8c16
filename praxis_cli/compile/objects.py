"""Object poses in the robot frame: per arm sample (for contact detection) and filtered at keyframes."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from praxis_cli.perception.objects import ObjectObservations


def object_points(observations: ObjectObservations, frames: np.ndarray, T_robot_camera: np.ndarray,
                  task: Any) -> dict[str, np.ndarray]:
    """Object -> (N, M, 3) points (origin and markers) in the robot frame at each of ``frames`` [m].

    Each frame takes the nearest observation in time (objects move only when carried); NaN when never seen.
    """
    out = {}
    for obj in task.objects:
        local = local_points(obj)
        seen = observations.frames.get(obj.name)
        if seen is None or len(seen) == 0:
            out[obj.name] = np.full((len(frames), len(local), 3), np.nan)
            continue
        pos = np.clip(np.searchsorted(seen, frames), 0, len(seen) - 1)
        prev = np.clip(pos - 1, 0, len(seen) - 1)
        nearest = np.where(np.abs(seen[prev] - frames) < np.abs(seen[pos] - frames), prev, pos)
        T = T_robot_camera @ observations.T_camera_object[obj.name][nearest]  # (N, 4, 4)
        out[obj.name] = np.einsum("nij,mj->nmi", T[:, :3, :3], local) + T[:, None, :3, 3]
    return out


def local_points(obj: Any) -> np.ndarray:
    """(M, 3) points of a task object in its frame [m]: origin, markers, and each part's geoms at joint zero.

    The parts (a drawer and its handle, a button) are where a hand grasps an articulated object, often
    far from its origin and markers.
    """
    parts = [(p.T_object_part @ g.T_object_geom).translation for p in getattr(obj, "parts", ()) for g in p.geoms]
    return np.array([[0.0, 0.0, 0.0], *[m.T_object_marker.translation for m in obj.markers], *parts], dtype=float)


def poses_at(observations: ObjectObservations, frame: int, T_robot_camera: np.ndarray) -> dict[str, np.ndarray]:
    """Object -> filtered ``T_robot_object`` (4, 4) at a frame, for every object ever seen."""
    out = {}
    for name in sorted(observations.frames):
        T = observations.pose_at(name, frame)
        if T is not None:
            out[name] = T_robot_camera @ T
    return out


def rest_interval(frame: int, holds: list[tuple[int, int | None]]) -> tuple[int, int] | None:
    """The frames ``(first, last)`` around ``frame`` during which an object rests, or None while it is held.

    ``holds``: its (contact, release) frames, from every arm (release None: never let go). It is held strictly
    between a contact and its release; at the contact frame it still rests (the hand closes on it), from the
    release frame on it rests again.
    """
    if any(contact < frame and (release is None or frame < release) for contact, release in holds):
        return None
    first = max((r for _, r in holds if r is not None and r <= frame), default=0)
    last = min((c for c, _ in holds if c >= frame), default=np.iinfo(np.int64).max)
    return first, int(last)


UPRIGHT_MAX_TILT_RAD = float(np.deg2rad(10.0))
"""An object at rest whose estimated z axis is within this of the robot frame's z stands upright [rad]."""


def resting_poses(poses: dict[str, np.ndarray], frame: int, holds: dict[str, list[tuple[int, int | None]]],
                  observations: ObjectObservations, T_robot_camera: np.ndarray,
                  pivots: Mapping[str, np.ndarray] | None = None,
                  unseen: Callable[[str, tuple[int, int]], np.ndarray | None] | None = None) -> dict[str, np.ndarray]:
    """``poses`` with each object at rest at ``frame`` filtered over its whole rest (:func:`rest_interval`).

    An object at rest has one pose. Its marker, half covered by the approaching hand, gave Pour Water's cup
    (ground-truth hands) poses 14 mm apart at consecutive keyframes of one grasp, which read as the cup being
    carried and anchored the grasp on the wrong keyframe at run time. It is also stood upright when nearly
    so (:func:`stood_upright`, about its point in ``pivots``, object frame [m]; its origin without one).
    An object never seen during the rest takes ``unseen(name, rest)`` (:func:`unseen_rest_pose`), else
    its pose in ``poses`` (its nearest sighting).
    """
    out = dict(poses)
    for name in sorted(poses):
        span = rest_interval(frame, holds.get(name, []))
        if span is None:
            continue
        T = observations.pose_over(name, *span)
        if T is not None:
            T_robot = T_robot_camera @ T
        else:
            T_robot = None if unseen is None else unseen(name, span)
            T_robot = poses[name] if T_robot is None else T_robot
        out[name] = stood_upright(T_robot, np.zeros(3) if pivots is None else pivots.get(name, np.zeros(3)))
    return out


def stood_upright(T_robot_object: np.ndarray, pivot_object: np.ndarray,
                  max_tilt_rad: float = UPRIGHT_MAX_TILT_RAD) -> np.ndarray:
    """(4, 4) ``T_robot_object`` turned upright about ``pivot_object`` when it tilts by at most ``max_tilt_rad``.

    Objects rest upright on the table; a marker's rotation is the least certain part of its pose (1-5 deg on
    the sample demos, against a few mm of position), so a small tilt is taken for an error and removed. The
    turn keeps the object's yaw (the rotation about z closest to the estimate) and the robot-frame position
    of ``pivot_object`` (3,), the point the estimate measured best: its markers' centre [m]. An estimated
    5 deg tilt of Pour Water's cup moved the demonstrated grasp 5 mm down the cup, which at run time pressed
    the thumb under it and squeezed the cup up out of the hand. More tilted poses are kept as they are.
    """
    R = T_robot_object[:3, :3]
    if np.arccos(np.clip(R[2, 2], -1.0, 1.0)) > max_tilt_rad:
        return T_robot_object
    yaw = np.arctan2(R[1, 0] - R[0, 1], R[0, 0] + R[1, 1])
    c, s = np.cos(yaw), np.sin(yaw)
    out = np.eye(4)
    out[:3, :3] = ((c, -s, 0.0), (s, c, 0.0), (0.0, 0.0, 1.0))
    out[:3, 3] = T_robot_object[:3, 3] + R @ pivot_object - out[:3, :3] @ pivot_object
    return out


def marker_centres(task: Any) -> dict[str, np.ndarray]:
    """Object -> (3,) mean of its markers' positions in its frame [m] (objects with markers only)."""
    return {o.name: np.mean([m.T_object_marker.translation for m in o.markers], axis=0)
            for o in task.objects if o.markers}


def carried_poses(poses: dict[str, np.ndarray], held: dict[str, tuple[int, int | None]],
                  observations: ObjectObservations,
                  frame: int, ee_at_frame: Any, T_robot_camera: np.ndarray,
                  max_age_frames: int = 2, max_error_m: float = 0.03,
                  grasped: Callable[[str, int], np.ndarray | None] | None = None,
                  pivots: Mapping[str, np.ndarray] | None = None) -> dict[str, np.ndarray]:
    """``poses`` with each held object moved rigidly with the hand.

    For an object in ``held`` (name -> frames of its contact and of its release, None if never released), with
    ``grasped(name, contact)`` its pose (4, 4) at the contact (at rest, or carried by the other hand):
    ``T_robot_object = T_ee(frame) @ T_ee_object``, the hold's relation from :func:`hold_relation`. A marker on
    a carried object is half hidden by the hand that holds it: the sightings of Pour Water's cup in the hand
    turned it 3-5 deg and moved it 5-12 mm from frame to frame, the hand's carry of its well-seen rest pose
    1-2 deg and 1-2 mm.

    Without ``grasped``, or where it gives no pose, only a held object whose last sighting is stale (not seen
    within ``max_age_frames``) is carried: ``T_ee(frame) @ T_ee(ref)^-1 @ T_robot_object(ref)``, ``ref`` its
    sighting nearest to ``frame`` since the contact where the hand has a pose (``ee_at_frame(f) -> (4, 4) or
    None``), else the contact frame itself with the object where it was last seen before (it rests until
    grasped).

    Either carry is used only when it predicts the object's next sighting after ``frame`` within
    ``max_error_m``, with the hand's pose at that sighting or, when that is after the release, at the release
    (the object rests where it was let go). The recording is offline: a wrong grasp, a flipped hand frame or a
    missed release shows.
    """
    out = dict(poses)
    T_now = ee_at_frame(frame)
    for name in sorted(set(held) & set(poses)):
        if T_now is None:
            continue
        contact, release = held[name]
        if contact >= frame:  # the hand closes on it: it has not moved yet
            continue
        pivot = np.zeros(3) if pivots is None else pivots.get(name, np.zeros(3))
        carry = _relation_carry(name, held[name], grasped, ee_at_frame, observations, T_robot_camera, pivot)
        if carry is None:
            carry = _sighting_carry(name, frame, contact, observations, ee_at_frame, T_robot_camera, max_age_frames)
        if carry is not None and _confirmed(name, *carry, frame, release, observations, ee_at_frame,
                                            T_robot_camera, max_error_m):
            T_ref, T_obj = carry
            out[name] = T_now @ np.linalg.inv(T_ref) @ T_obj
    return out


def _relation_carry(name: str, hold: tuple[int, int | None], grasped: Callable[[str, int], np.ndarray | None] | None,
                    ee_at_frame: Any, observations: ObjectObservations, T_robot_camera: np.ndarray,
                    pivot: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """``(T_ee, T_robot_object)`` of one moment of the hold that :func:`hold_relation` gives, or None."""
    T_contact = None if grasped is None else grasped(name, hold[0])
    T_ee_contact = ee_at_frame(hold[0])
    if T_contact is None or T_ee_contact is None:
        return None
    T_ee_object = hold_relation(name, hold, T_ee_contact, T_contact, observations, ee_at_frame, T_robot_camera, pivot)
    return T_ee_contact, T_ee_contact @ T_ee_object


def hold_relation(name: str, hold: tuple[int, int | None], T_ee_contact: np.ndarray, T_contact: np.ndarray,
                  observations: ObjectObservations, ee_at_frame: Any, T_robot_camera: np.ndarray,
                  pivot: np.ndarray) -> np.ndarray:
    """(4, 4) ``T_ee_object`` of a hold: the rotation at the contact, the position from the sightings.

    The rotation is ``T_contact``'s (the object's pose at the contact, (4, 4), robot frame) in the hand's frame
    at the contact ``T_ee_contact``: a well-seen object at rest, stood upright. The position of ``pivot`` (its
    markers' centre, object frame [m]) in the hand is the median over the sightings during the hold where the
    hand has a pose (a marker's position is what a sighting measures best), else at the contact. The contact
    event lags the moment the hand takes the object: Pour Water's cup and bottle had been lifted 5 mm with it.
    """
    R = T_ee_contact[:3, :3].T @ T_contact[:3, :3]
    pivot_ee = pivot_in_hand(name, hold, observations, ee_at_frame, T_robot_camera, pivot)
    if pivot_ee is None:
        pivot_ee = _apply(np.linalg.inv(T_ee_contact), _apply(T_contact, pivot))
    out = np.eye(4)
    out[:3, :3] = R
    out[:3, 3] = pivot_ee - R @ pivot
    return out


def pivot_in_hand(name: str, hold: tuple[int, int | None], observations: ObjectObservations, ee_at_frame: Any,
                  T_robot_camera: np.ndarray, pivot: np.ndarray) -> np.ndarray | None:
    """(3,) median position of ``pivot`` (object frame [m]) in the hand's EE frame over the hold's sightings.

    Sightings after the contact, up to the release, where the hand has a pose; None without any.
    """
    contact, release = hold
    seen = observations.frames[name]
    inside = np.flatnonzero((seen > contact) & (seen <= (np.inf if release is None else release)))
    T_ee = [ee_at_frame(int(seen[i])) for i in inside]
    keep = [j for j, T in enumerate(T_ee) if T is not None]
    if not keep:
        return None
    T_ee_robot = np.linalg.inv(np.stack([T_ee[j] for j in keep]))  # (N, 4, 4)
    T_obj = T_robot_camera @ observations.T_camera_object[name][inside[keep]]
    p_robot = T_obj[:, :3, :3] @ pivot + T_obj[:, :3, 3]
    p_ee = (T_ee_robot[:, :3, :3] @ p_robot[:, :, None])[:, :, 0] + T_ee_robot[:, :3, 3]
    return np.median(p_ee, axis=0)


def unseen_rest_pose(T_sighting: np.ndarray, pivot: np.ndarray, T_ee_contact: np.ndarray,
                     pivot_ee: np.ndarray) -> np.ndarray:
    """(4, 4) pose of an object never seen at a rest that ends in a grasp, from the grasping hand.

    ``T_sighting``'s rotation (its nearest sighting), with ``pivot`` (object frame [m]) where the hand held
    it, ``pivot_ee`` (EE frame [m], :func:`pivot_in_hand`), at the contact ``T_ee_contact``.

    Hand Over's cup is first seen in the hand 2 frames after the contact, already 10 mm up.
    """
    out = np.array(T_sighting, dtype=float)
    out[:3, 3] = _apply(T_ee_contact, pivot_ee) - out[:3, :3] @ pivot
    return out


def _apply(T: np.ndarray, point: np.ndarray) -> np.ndarray:
    """(3,) ``point`` (3,) mapped by the (4, 4) transform ``T``."""
    return T[:3, :3] @ point + T[:3, 3]


def _sighting_carry(name: str, frame: int, contact: int, observations: ObjectObservations, ee_at_frame: Any,
                    T_robot_camera: np.ndarray, max_age_frames: int) -> tuple[np.ndarray, np.ndarray] | None:
    """``(T_ee, T_robot_object)`` at the sighting a stale held object is carried from, or None (see above)."""
    seen = observations.frames[name]
    if np.min(np.abs(seen - frame)) <= max_age_frames:
        return None
    during = [int(i) for i in np.flatnonzero((seen >= contact) & (seen <= frame))[::-1]
              if ee_at_frame(int(seen[i])) is not None]
    if during:
        ref, T_obj = int(seen[during[0]]), T_robot_camera @ observations.T_camera_object[name][during[0]]
    else:
        before = np.flatnonzero(seen <= contact)
        k = int(before[-1]) if len(before) else 0
        ref, T_obj = contact, T_robot_camera @ observations.T_camera_object[name][k]
    T_ref = ee_at_frame(ref)
    return None if T_ref is None else (T_ref, T_obj)


def _confirmed(name: str, T_ref: np.ndarray, T_obj: np.ndarray, frame: int, release: int | None,
               observations: ObjectObservations, ee_at_frame: Any, T_robot_camera: np.ndarray,
               max_error_m: float) -> bool:
    """Whether carrying ``T_obj`` with the hand from ``T_ref`` predicts the next sighting after ``frame``."""
    seen = observations.frames[name]
    later = np.flatnonzero(seen > frame)
    if len(later) == 0:
        return False
    i = int(later[0])
    T_then = ee_at_frame(int(seen[i]) if release is None else min(int(seen[i]), release))
    if T_then is None:
        return False
    predicted = T_then @ np.linalg.inv(T_ref) @ T_obj
    observed = T_robot_camera @ observations.T_camera_object[name][i]
    return float(np.linalg.norm(predicted[:3, 3] - observed[:3, 3])) <= max_error_m


def relative_pose(T_robot_object: np.ndarray, T_robot_ee: np.ndarray) -> np.ndarray:
    """The paper's Delta T = T_o^-1 T_a: the EE pose in the object frame (4, 4)."""
    return np.linalg.inv(T_robot_object) @ T_robot_ee

"""Object poses in the robot frame: per arm sample (for contact detection) and filtered at keyframes."""

from __future__ import annotations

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


def resting_poses(poses: dict[str, np.ndarray], frame: int, holds: dict[str, list[tuple[int, int | None]]],
                  observations: ObjectObservations, T_robot_camera: np.ndarray) -> dict[str, np.ndarray]:
    """``poses`` with each object at rest at ``frame`` filtered over its whole rest (:func:`rest_interval`).

    An object at rest has one pose. Its marker, half covered by the approaching hand, gave Pour Water's cup
    (ground-truth hands) poses 14 mm apart at consecutive keyframes of one grasp, which read as the cup being
    carried and anchored the grasp on the wrong keyframe at run time.
    """
    out = dict(poses)
    for name in sorted(poses):
        span = rest_interval(frame, holds.get(name, []))
        T = None if span is None else observations.pose_over(name, *span)
        if T is not None:
            out[name] = T_robot_camera @ T
    return out


def carried_poses(poses: dict[str, np.ndarray], held: dict[str, tuple[int, int | None]],
                  observations: ObjectObservations,
                  frame: int, ee_at_frame: Any, T_robot_camera: np.ndarray,
                  max_age_frames: int = 2, max_error_m: float = 0.03) -> dict[str, np.ndarray]:
    """``poses`` with each held object whose last sighting is stale moved rigidly with the hand.

    A held object out of view (or its marker covered) would keep its nearest observation, from before the
    hand moved it. For an object in ``held`` (name -> frames of its contact and of its release, None if never
    released) not seen within ``max_age_frames``,
    ``T_robot_object = T_ee(frame) @ T_ee(ref)^-1 @ T_robot_object(ref)``: ``ref`` is its sighting nearest to
    ``frame`` since the contact where the hand has a pose (``ee_at_frame(f) -> (4, 4) or None``), else the
    contact frame itself with the object where it was last seen before (it rests until grasped). The carry
    is used only when it predicts the object's next sighting after ``frame`` within ``max_error_m``, with the
    hand's pose at that sighting or, when that is after the release, at the release (the object rests where
    it was let go). The recording is offline: a wrong grasp, a flipped hand frame or a missed release shows.
    """
    out = dict(poses)
    T_now = ee_at_frame(frame)
    for name in sorted(set(held) & set(poses)):
        seen = observations.frames[name]
        if T_now is None or np.min(np.abs(seen - frame)) <= max_age_frames:
            continue
        contact, release = held[name]
        during = [int(i) for i in np.flatnonzero((seen >= contact) & (seen <= frame))[::-1]
                  if ee_at_frame(int(seen[i])) is not None]
        if during:
            ref, T_obj = int(seen[during[0]]), T_robot_camera @ observations.T_camera_object[name][during[0]]
        else:
            before = np.flatnonzero(seen <= contact)
            k = int(before[-1]) if len(before) else 0
            ref, T_obj = contact, T_robot_camera @ observations.T_camera_object[name][k]
        T_ref = ee_at_frame(ref)
        if T_ref is not None and _confirmed(name, T_ref, T_obj, frame, release, observations, ee_at_frame,
                                            T_robot_camera, max_error_m):
            out[name] = T_now @ np.linalg.inv(T_ref) @ T_obj
    return out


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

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


def relative_pose(T_robot_object: np.ndarray, T_robot_ee: np.ndarray) -> np.ndarray:
    """The paper's Delta T = T_o^-1 T_a: the EE pose in the object frame (4, 4)."""
    return np.linalg.inv(T_robot_object) @ T_robot_ee

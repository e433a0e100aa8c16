"""Per-frame object poses from ArUco markers, and their temporal filtering at a query frame.

Every frame where one of an object's markers is detected gives ``T_camera_object = T_camera_marker
T_object_marker^-1`` (the marker with the largest image area wins when several are seen). Objects that a
hand carries move, so poses are kept per frame; :meth:`ObjectObservations.pose_at` takes the median
position and the chordal-mean rotation of the observations within a window around the query frame, or
the nearest observation when the window holds none.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from praxis_cli.geometry import chordal_mean
from praxis_cli.perception.objects.aruco import detect_markers, make_detector, marker_pose, marker_pose_with_depth


@dataclass(frozen=True)
class MarkerSpec:
    """A marker of a task object.

    Attributes:
        object: Object name.
        dictionary: OpenCV dictionary name, e.g. ``DICT_4X4_50``.
        marker_id: Id in the dictionary.
        size_m: Side of the black square [m].
        T_object_marker: (4, 4) marker frame in the object frame.
    """

    object: str
    dictionary: str
    marker_id: int
    size_m: float
    T_object_marker: np.ndarray


def _area(corners: np.ndarray) -> float:
    x, y = corners[:, 0], corners[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, 1)) - np.dot(y, np.roll(x, 1))))


@dataclass(frozen=True)
class ObjectObservations:
    """Observed object poses per frame.

    Attributes:
        frames: object -> (M,) frame indices where it was seen, increasing.
        T_camera_object: object -> (M, 4, 4) poses in the camera optical frame [m].
        detections: (F,) number of markers (or, from a recorded track, objects) detected per frame.
        source: Where the poses came from, for messages: ``ArUco markers`` or ``object-track topic T``.
    """

    frames: dict[str, np.ndarray]
    T_camera_object: dict[str, np.ndarray]
    detections: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    source: str = "ArUco markers"

    def seen(self, name: str) -> int:
        """How many frames the object was seen in."""
        return len(self.frames.get(name, ()))

    def pose_at(self, name: str, frame: int, window: int = 2) -> np.ndarray | None:
        """Filtered ``T_camera_object`` (4, 4) at ``frame``, or None if the object was never seen."""
        frames = self.frames.get(name)
        if frames is None or len(frames) == 0:
            return None
        near = np.nonzero(np.abs(frames - frame) <= window)[0]
        if len(near) == 0:
            near = np.array([int(np.argmin(np.abs(frames - frame)))])
        return mean_pose(self.T_camera_object[name][near])

    def pose_over(self, name: str, first: int, last: int) -> np.ndarray | None:
        """Filtered ``T_camera_object`` (4, 4) over the frames ``first..last`` (an object at rest there).

        None when the object was not seen in them.
        """
        frames = self.frames.get(name)
        if frames is None:
            return None
        inside = np.nonzero((frames >= first) & (frames <= last))[0]
        return mean_pose(self.T_camera_object[name][inside]) if len(inside) else None


def mean_pose(poses: np.ndarray) -> np.ndarray:
    """(4, 4): the median position and chordal-mean rotation of (M, 4, 4) poses."""
    out = np.eye(4)
    out[:3, :3] = chordal_mean(poses[:, :3, :3])
    out[:3, 3] = np.median(poses[:, :3, 3], axis=0)
    return out


class ObjectTracker:
    """Accumulates marker detections frame by frame (mutable; one per recording pass).

    Args:
        markers: The task's markers.
        K: (3, 3) colour camera matrix [px].
        distortion: Distortion coefficients of the colour camera.
        use_depth: Refine each marker's distance with the aligned depth image.
    """

    def __init__(self, markers: Sequence[MarkerSpec], K: np.ndarray, distortion: Sequence[float],
                 use_depth: bool = True) -> None:
        self._markers = {(m.dictionary, m.marker_id): m for m in markers}
        self._detectors = {d: make_detector(d) for d in sorted({m.dictionary for m in markers})}
        self._K, self._dist, self._use_depth = np.asarray(K, float), np.asarray(distortion, float), use_depth
        self._seen: dict[str, list[tuple[int, np.ndarray]]] = {}
        self._counts: list[int] = []

    def observe(self, frame_index: int, color_rgb: np.ndarray, depth_mm: np.ndarray | None) -> None:
        """Detect the task's markers in one frame and record the objects' poses."""
        import cv2

        gray = cv2.cvtColor(np.ascontiguousarray(color_rgb), cv2.COLOR_RGB2GRAY)
        best: dict[str, tuple[float, np.ndarray]] = {}
        count = 0
        for dictionary, detector in self._detectors.items():
            for det in detect_markers(gray, detector):
                spec = self._markers.get((dictionary, det.marker_id))
                if spec is None:
                    continue
                count += 1
                T = self._marker_pose(det.corners_px, spec, depth_mm)
                area = _area(det.corners_px)
                if T is not None and area > best.get(spec.object, (0.0, None))[0]:
                    best[spec.object] = (area, T @ np.linalg.inv(spec.T_object_marker))
        for name, (_, T) in best.items():
            self._seen.setdefault(name, []).append((frame_index, T))
        self._counts.append(count)

    def _marker_pose(self, corners: np.ndarray, spec: MarkerSpec, depth_mm: np.ndarray | None) -> np.ndarray | None:
        if self._use_depth and depth_mm is not None:
            return marker_pose_with_depth(corners, spec.size_m, self._K, self._dist, depth_mm)
        return marker_pose(corners, spec.size_m, self._K, self._dist)

    def result(self) -> ObjectObservations:
        """The observations so far."""
        frames = {k: np.array([f for f, _ in v], dtype=int) for k, v in sorted(self._seen.items())}
        poses = {k: np.stack([T for _, T in v]) for k, v in sorted(self._seen.items())}
        return ObjectObservations(frames, poses, np.array(self._counts, dtype=int))

"""Camera object perception: the task's ArUco markers in head-camera frames (rendered in sim), at a set rate.

Uses the compile pipeline's detector (``praxis_cli.perception.objects.aruco``: OpenCV ArucoDetector, IPPE_SQUARE
PnP, the solution the depth image agrees with, depth refinement) on each captured frame, then
``T_robot_object = T_robot_camera T_camera_marker T_object_marker^-1`` (the marker with the largest image area
wins when an object shows several).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from praxis_cli.geometry import SE3
from praxis_cli.perception.objects.base import ObjectEstimate, RateGate
from praxis_cli.perception.objects.tracker import MarkerSpec
from praxis_cli.runtime.interface import CameraFrame


class CameraArucoEstimator:
    """Object poses from ArUco markers in frames from ``capture``, at most ``rate_hz`` times a second.

    Args:
        capture: Returns the current head-camera frame.
        markers: The task's markers (fixture included, if it should be seen).
        rate_hz: Detection rate [Hz].
        use_depth: Choose between the two PnP solutions of each marker by the depth image (the planar
            ambiguity; the compile's tracker does the same) and refine its distance with it; a marker whose depth
            agrees with neither is dropped.
    """

    name = "camera"

    def __init__(self, capture: Callable[[], CameraFrame], markers: Sequence[MarkerSpec], rate_hz: float = 10.0,
                 use_depth: bool = True) -> None:
        from praxis_cli.perception.objects.aruco import make_detector

        self.capture, self.use_depth = capture, use_depth
        self._markers = {(m.dictionary, m.marker_id): m for m in markers}
        self._detectors = {d: make_detector(d) for d in sorted({m.dictionary for m in markers})}
        self._gate = RateGate(rate_hz)
        self._estimate = ObjectEstimate(float("-inf"))
        self.frames = 0

    def reset(self) -> None:
        """Forget the estimates; the next call observes."""
        self._gate.reset()
        self._estimate = ObjectEstimate(float("-inf"))

    def estimate(self, t_s: float) -> ObjectEstimate:
        """A new detection when due, else the cached estimate (``fresh=False``)."""
        if not self._gate.due(t_s):
            e = self._estimate
            return ObjectEstimate(e.t_s, e.poses, e.stamps, fresh=False)
        frame = self.capture()
        self.frames += 1
        self._estimate = self._estimate.merged(self.detect(frame), t_s)
        return self._estimate

    def detect(self, frame: CameraFrame) -> dict[str, SE3]:
        """``T_robot_object`` of every object with a detected marker in ``frame``."""
        import cv2

        from praxis_cli.perception.objects.aruco import detect_markers, marker_pose, marker_pose_with_depth

        k = frame.intrinsics
        K = np.array([[k.fx, 0.0, k.cx], [0.0, k.fy, k.cy], [0.0, 0.0, 1.0]])
        dist = np.asarray(getattr(k, "distortion", ()) or np.zeros(5), float)
        gray = cv2.cvtColor(np.ascontiguousarray(frame.color_rgb), cv2.COLOR_RGB2GRAY)
        best: dict[str, tuple[float, np.ndarray]] = {}
        for dictionary, detector in self._detectors.items():
            for det in detect_markers(gray, detector):
                spec = self._markers.get((dictionary, det.marker_id))
                if spec is None:
                    continue
                T = (marker_pose_with_depth(det.corners_px, spec.size_m, K, dist, frame.depth_mm) if self.use_depth
                     else marker_pose(det.corners_px, spec.size_m, K, dist))
                if T is None:
                    continue
                area = _area(det.corners_px)
                if area > best.get(spec.object, (0.0, None))[0]:
                    best[spec.object] = (area, T @ np.linalg.inv(spec.T_object_marker))
        T_robot_camera = frame.T_robot_camera
        return {name: T_robot_camera @ SE3.from_matrix(T) for name, (_, T) in best.items()}


def _area(corners: np.ndarray) -> float:
    x, y = corners[:, 0], corners[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, 1)) - np.dot(y, np.roll(x, 1))))


__all__ = ["CameraArucoEstimator"]

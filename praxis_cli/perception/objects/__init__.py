"""Object perception: 6D poses of task objects from their ArUco markers (PnP, refined with depth)."""

from praxis_cli.perception.objects.aruco import MarkerDetection, detect_markers, marker_pose, refine_with_depth
from praxis_cli.perception.objects.tracker import MarkerSpec, ObjectObservations, ObjectTracker

__all__ = [
    "MarkerDetection",
    "MarkerSpec",
    "ObjectObservations",
    "ObjectTracker",
    "detect_markers",
    "marker_pose",
    "refine_with_depth",
]

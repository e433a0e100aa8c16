"""Object perception: 6D poses of task objects from ArUco markers, or from a recorded object-track topic.

ArUco: PnP on the marker corners, refined with depth (:mod:`.tracker`); the recorded track:
:mod:`.track_topic`.
"""

from praxis_cli.perception.objects.aruco import MarkerDetection, detect_markers, marker_pose, refine_with_depth
from praxis_cli.perception.objects.track_topic import (
    DEFAULT_OBJECT_TRACK_TOPIC,
    TrackedObject,
    read_object_observations,
    read_object_track,
    write_object_track,
)
from praxis_cli.perception.objects.tracker import MarkerSpec, ObjectObservations, ObjectTracker

__all__ = [
    "DEFAULT_OBJECT_TRACK_TOPIC",
    "MarkerDetection",
    "MarkerSpec",
    "ObjectObservations",
    "ObjectTracker",
    "TrackedObject",
    "detect_markers",
    "marker_pose",
    "read_object_observations",
    "read_object_track",
    "refine_with_depth",
    "write_object_track",
]

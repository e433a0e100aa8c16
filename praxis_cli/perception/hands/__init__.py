"""Hand perception: landmark tables, detectors and the 3D hand estimate (docs/HANDS.md).

MediaPipe (and MuJoCo, for its banded Cholesky in the fit) are imported only when a detection or a fit runs.
"""

from praxis_cli.perception.hands.estimator import (
    MediaPipeEstimator,
    RecordedTrackEstimator,
    estimate_hands,
    tracks_from_observations,
)
from praxis_cli.perception.hands.retarget import hand_angles_from_landmarks
from praxis_cli.perception.hands.skeleton import ANGLE_NAMES, BONES
from praxis_cli.perception.hands.track import (
    DEFAULT_HAND_TRACK_TOPIC,
    FitOptions,
    HandEstimator,
    HandObservation,
    HandOptions,
    HandTrack,
)
from praxis_cli.perception.hands.track_topic import TrackedHand, read_hand_track, write_hand_track

__all__ = [
    "ANGLE_NAMES",
    "BONES",
    "DEFAULT_HAND_TRACK_TOPIC",
    "FitOptions",
    "HandEstimator",
    "HandObservation",
    "HandOptions",
    "HandTrack",
    "MediaPipeEstimator",
    "RecordedTrackEstimator",
    "TrackedHand",
    "estimate_hands",
    "hand_angles_from_landmarks",
    "read_hand_track",
    "tracks_from_observations",
    "write_hand_track",
]

"""Test/benchmark utility: hand tracks and events from a synthetic demo's ``/praxis/ground_truth/*`` topics.

Compile never reads these topics; this stands in for the hand estimator (``estimate(recording, options)``).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from mcap.reader import make_reader

from praxis_cli.geometry import SE3, Side
from praxis_cli.perception.hands.track import HandTrack

FRAME_TOPIC = "/praxis/ground_truth/frame"
EVENTS_TOPIC = "/praxis/ground_truth/events"
STEPS_TOPIC = "/praxis/ground_truth/steps"


def _pose(d: dict) -> np.ndarray:
    return SE3.from_quat_wxyz_xyz(d["wxyz"], d["xyz"]).as_matrix()


def read_ground_truth(path: str | Path) -> dict:
    """{"frames": [...], "events": [...], "steps": [...]} decoded from the ground-truth topics."""
    out = {"frames": [], "events": [], "steps": []}
    with open(path, "rb") as f:
        for _, channel, message in make_reader(f).iter_messages(topics=[FRAME_TOPIC, EVENTS_TOPIC, STEPS_TOPIC]):
            key = {FRAME_TOPIC: "frames", EVENTS_TOPIC: "events", STEPS_TOPIC: "steps"}[channel.topic]
            out[key].append(json.loads(message.data))
    return out


def tracks_from_ground_truth(gt: dict, *, require_in_view: bool = True) -> dict[Side, HandTrack]:
    """Per side, a track over every frame (valid where the hand exists and is in view)."""
    frames = gt["frames"]
    n = len(frames)
    out = {}
    for side in Side:
        T = np.tile(np.eye(4), (n, 1, 1))
        lm, ang, ok = np.zeros((n, 21, 3)), np.zeros((n, 11)), np.zeros(n, dtype=bool)
        for i, fr in enumerate(frames):
            for h in fr["hands"]:
                if h["side"] == side.value and (h["in_view"] or not require_in_view):
                    T[i], lm[i], ang[i], ok[i] = (
                        _pose(h["T_camera_wrist"]),
                        h["landmarks_camera_m"],
                        h["finger_angles_deg"],
                        True,
                    )
        if ok.any():
            out[side] = HandTrack(
                side,
                np.array([f["t_s"] for f in frames]),
                np.array([f["frame"] for f in frames]),
                ok.copy(),
                ok.copy(),
                T,
                lm,
                ang,
                ok.astype(float),
                np.zeros(20),
            )
    return out


class GroundTruthEstimator:
    """A hand estimator that reads the ground truth of the recording it is given (after the frames pass)."""

    def __init__(self, path: str | Path, read_frames: bool = True) -> None:
        self.path, self.read_frames = Path(path), read_frames

    def estimate(self, recording, options) -> dict[Side, HandTrack]:  # noqa: ANN001 - interface
        if self.read_frames:
            for _ in recording.frames():
                pass
        return tracks_from_ground_truth(read_ground_truth(self.path))

"""Measure how MediaPipe sees a synthetic recording: detection and handedness rates against ground truth.

The recording is read through ``praxis_cli.recording.open_recording`` (compile's path) and the ground
truth from ``/praxis/ground_truth/frame``. A hand counts as *in view* when all 21 landmarks project inside
the image; it is *detected* when a MediaPipe hand's landmarks lie within ``match_px`` (mean) of its true
landmarks, and *correct* when that detection's side (mirrored label undone) is the true side.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from praxis_cli.synth.ground_truth import FRAME_TOPIC


@dataclass(frozen=True)
class DetectionRates:
    """MediaPipe's result on one recording.

    Attributes:
        in_view: Hand-frames with all 21 landmarks inside the image.
        visible: Of those, hand-frames not hidden behind objects (``fully_visible`` in the ground truth).
        visible_detected: Of the visible ones, hand-frames MediaPipe found.
        visible_correct: Of the visible ones, hand-frames found with the right handedness.
        detected: Of the in-view ones, hand-frames MediaPipe found.
        correct_side: Of the in-view ones, hand-frames found with the right handedness.
        mean_error_px: Mean landmark error of the found hands [px].
    """

    in_view: int
    visible: int
    visible_detected: int
    visible_correct: int
    detected: int
    correct_side: int
    mean_error_px: float

    @property
    def detection_rate(self) -> float:
        """Found / in view (nan when nothing was in view)."""
        return self.detected / self.in_view if self.in_view else float("nan")

    @property
    def correct_rate(self) -> float:
        """Found with the right side / in view (occluded hands included)."""
        return self.correct_side / self.in_view if self.in_view else float("nan")

    @property
    def visible_correct_rate(self) -> float:
        """Found with the right side / fully visible (the issue's ">= 90 %" figure)."""
        return self.visible_correct / self.visible if self.visible else float("nan")


def read_ground_truth(path: str | Path) -> dict[int, dict]:
    """Frame time stamp [ns] -> ground-truth frame message of a synthetic recording."""
    from mcap.reader import make_reader

    with open(path, "rb") as stream:
        reader = make_reader(stream)
        return {m.log_time: json.loads(m.data) for _, _, m in reader.iter_messages(topics=[FRAME_TOPIC])}


def measure_detection(path: str | Path, *, match_fraction: float = 0.08) -> DetectionRates:
    """Run MediaPipe (video mode, 2 hands) over a synthetic recording and score it.

    Args:
        path: A recording written by ``synthesize``.
        match_fraction: Largest mean landmark error of a match, as a fraction of the image width.
    """
    from praxis_cli.perception.hands.mediapipe_landmarker import HandLandmarker
    from praxis_cli.recording import open_recording

    truth = read_ground_truth(path)
    counts, visible, errors = np.zeros(3, dtype=int), np.zeros(3, dtype=int), []
    with HandLandmarker(num_hands=2) as landmarker:
        for frame in open_recording(path).frames():
            found = landmarker.detect(frame.color_rgb, frame.t_ns)
            width = frame.color_rgb.shape[1]
            for hand in truth[frame.t_ns]["hands"]:
                if hand["in_view"]:
                    score = _score(hand, found, match_fraction * width, errors)
                    counts += score
                    visible += score if hand["fully_visible"] else 0
    return DetectionRates(int(counts[0]), *map(int, visible), int(counts[1]), int(counts[2]),
                          float(np.mean(errors)) if errors else float("nan"))


def _score(hand: dict, found: list, match_px: float, errors: list) -> np.ndarray:
    true_px = np.asarray(hand["landmarks_px"])
    if not found:
        return np.array([1, 0, 0])
    error, best = min((float(np.linalg.norm(h.landmarks_px - true_px, axis=1).mean()), k) for k, h in enumerate(found))
    if error > match_px:
        return np.array([1, 0, 0])
    errors.append(error)
    return np.array([1, 1, int(found[best].side.value == hand["side"])])

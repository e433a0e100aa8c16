"""Hand estimators: MediaPipe on the color frames (default) or a recorded hand-track topic.

Each is followed by the depth lift, the side assignment over the clip and the temporal hand-model fit.
"""

from __future__ import annotations

import dataclasses
import logging
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from praxis_cli.errors import InvalidInputError
from praxis_cli.geometry import Side
from praxis_cli.perception.hands.depth_lift import lift_landmarks
from praxis_cli.perception.hands.fit import ClipObservations, FitResult, fit_hand
from praxis_cli.perception.hands.sides import assign_sides, in_image, of_hand_size
from praxis_cli.perception.hands.track import HandObservation, HandOptions, HandTrack
from praxis_cli.perception.hands.track_topic import TrackedHand, read_hand_track
from praxis_cli.recording import Intrinsics

if TYPE_CHECKING:
    from praxis_cli.recording import Recording

log = logging.getLogger(__name__)
MAX_RESIDUAL_PX = 20.0  # a detected frame whose fit misses the keypoints by more is not trusted
BRIDGED_CONFIDENCE = 0.3


def with_detector_offsets(options: HandOptions, mediapipe: bool) -> HandOptions:
    """``options`` with ``fit.detector_offsets`` decided (if None): on for MediaPipe's keypoints."""
    if options.fit.detector_offsets is not None:
        return options
    return dataclasses.replace(options, fit=dataclasses.replace(options.fit, detector_offsets=mediapipe))


def observe(
    frame: int,
    label: Side | None,
    score: float,
    landmarks_px: np.ndarray,
    depth_mm: np.ndarray | None,
    intrinsics: Intrinsics,
    options: HandOptions,
    world_landmarks_m: np.ndarray | None = None,
    points_camera: np.ndarray | None = None,
) -> HandObservation:
    """One hand in one frame, lifted to 3D (given ``points_camera`` are used as measured, weight 1)."""
    if points_camera is not None:
        return HandObservation(frame, label, score, landmarks_px, np.asarray(points_camera), np.ones(21), 1.0)
    if depth_mm is None:
        return HandObservation(frame, label, score, landmarks_px, np.full((21, 3), np.nan), np.zeros(21), 0.0)
    lift = lift_landmarks(landmarks_px, depth_mm, intrinsics, world_landmarks_m, options.patch_radius_px)
    return HandObservation(frame, label, score, landmarks_px, lift.points_camera, lift.weight, lift.agreement)


def _bridged(detected: np.ndarray, max_gap_frames: int) -> np.ndarray:
    """(T,) frames in a run of misses no longer than ``max_gap_frames`` between two detections."""
    idx = np.flatnonzero(detected)
    out = np.zeros_like(detected)
    for a, b in zip(idx[:-1], idx[1:], strict=True):
        if 1 < b - a <= max_gap_frames + 1:
            out[a + 1 : b] = True
    return out


def _track(
    side: Side,
    t_s: np.ndarray,
    obs: ClipObservations,
    fit: FitResult,
    max_gap_frames: int,
    pixel_sigma_px: float,
) -> HandTrack:
    residual = np.nan_to_num(fit.pixel_residual_px, nan=np.inf)
    detected_ok = obs.detected & (residual < MAX_RESIDUAL_PX)
    bridged = _bridged(detected_ok, max_gap_frames) & ~detected_ok
    with np.errstate(invalid="ignore"):
        fit_term = np.exp(-((residual / (3.0 * pixel_sigma_px)) ** 2))
    confidence = np.where(detected_ok, obs.score * (0.5 + 0.5 * obs.depth_agreement) * fit_term, 0.0)
    confidence = np.where(bridged, BRIDGED_CONFIDENCE, confidence)
    return HandTrack(
        side,
        t_s,
        np.arange(len(t_s)),
        obs.detected,
        detected_ok | bridged,
        fit.T_camera_wrist,
        fit.landmarks_camera,
        fit.angles_deg,
        np.clip(confidence, 0.0, 1.0),
        fit.bone_lengths_m,
    )


def tracks_from_observations(
    frames: Sequence[Sequence[HandObservation]],
    t_ns: np.ndarray,
    intrinsics: Intrinsics,
    options: HandOptions,
) -> dict[Side, HandTrack]:
    """Sides over the clip, then one fit per side seen.

    Args:
        frames: Per frame (all frames of the clip, in order), the hands observed.
        t_ns: (T,) frame times [ns].
        intrinsics: Color intrinsics.
        options: Settings.

    Raises:
        InvalidInputError: No hand in any frame.
    """
    t_s = (np.asarray(t_ns, dtype=np.int64) - int(t_ns[0])) * 1e-9 if len(t_ns) else np.zeros(0)
    dt_s = float(np.median(np.diff(t_s))) if len(t_s) > 1 else 1.0 / 30.0
    max_gap = max(int(round(options.max_gap_s / max(dt_s, 1e-6))), 0)
    frames = in_image(frames, intrinsics.width, intrinsics.height, options.edge_margin_px)
    if options.min_size_ratio is not None:
        frames = of_hand_size(frames, intrinsics.fx, options.min_size_ratio)
    stationary = None if options.stationary_s is None else max(round(options.stationary_s / dt_s), 2)
    sides = assign_sides(
        frames, max_gap, min_stationary_frames=stationary, max_stationary_motion_px=options.stationary_motion_px,
        working_sides=options.working_sides, center_u=intrinsics.cx,
    )
    tracks: dict[Side, HandTrack] = {}
    for side, observations in sides.items():
        if any(o is not None for o in observations):
            obs = ClipObservations.stack(observations)
            fit = fit_hand(obs, intrinsics, side, options.fit, dt_s=dt_s)
            tracks[side] = _track(side, t_s, obs, fit, max_gap, options.fit.pixel_sigma_px)
    if not tracks:
        raise InvalidInputError(
            f"no hands found: detection rate left 0.0%, right 0.0% over {len(frames)} frames; "
            "expected the demonstrator's hands in view"
        )
    rates = ", ".join(f"{s.value} {100 * t.detection_rate:.1f}%" for s, t in tracks.items())
    log.info("hands: detection rate %s over %d frames", rates, len(frames))
    return tracks


def observations_from_detections(hands, index: int, depth_mm: np.ndarray, intrinsics, options: HandOptions) -> list:
    """Depth-lifted observations of one frame's detected hands (frame ``index`` of the clip)."""
    return [
        observe(index, h.side, h.score, h.landmarks_px, depth_mm, intrinsics, options, h.world_landmarks_m)
        for h in hands
    ]


class MediaPipeEstimator:
    """The default estimator: MediaPipe (video mode, two hands) on the color frames, lifted with the depth."""

    def estimate(self, recording: Recording, options: HandOptions) -> dict[Side, HandTrack]:
        """Per-side tracks over every frame of ``recording``."""
        from praxis_cli.perception.hands.mediapipe_landmarker import HandLandmarker

        options = with_detector_offsets(options, mediapipe=True)
        frames, t_ns, k = [], [], recording.intrinsics
        with HandLandmarker(2, options.min_detection_confidence, model_file=options.model_path) as landmarker:
            for frame in recording.frames():
                hands = landmarker.detect(frame.color_rgb, frame.t_ns)
                frames.append(observations_from_detections(hands, len(t_ns), frame.depth_mm, k, options))
                t_ns.append(frame.t_ns)
        if not frames:
            raise InvalidInputError(
                f"recording {recording.path} has no RGB-D frames; expected color and depth"
            )
        return tracks_from_observations(frames, np.array(t_ns), k, options)


class RecordedTrackEstimator:
    """Hands from a recorded hand-track topic (docs/HANDS.md).

    The depth frames are read only for messages without camera-frame points.
    """

    def estimate(self, recording: Recording, options: HandOptions) -> dict[Side, HandTrack]:
        """Per-side tracks over the hand-track messages (one per color frame)."""
        topic = options.hand_track_topic
        assert topic is not None
        options = with_detector_offsets(options, mediapipe=False)
        messages = list(read_hand_track(recording.path, topic))
        if not messages:
            raise InvalidInputError(
                f"hand-track topic {topic} holds no messages; expected one per color frame"
            )
        t_ns = np.array([t for t, _ in messages], dtype=np.int64)
        needs_depth = any(h.landmarks_camera_m is None for _, hands in messages for h in hands)
        depth = _depth_lookup(recording, t_ns) if needs_depth else {}
        frames = [
            [_observe_tracked(i, h, depth.get(i), recording.intrinsics, options) for h in hands]
            for i, (_, hands) in enumerate(messages)
        ]
        return tracks_from_observations(frames, t_ns, recording.intrinsics, options)


def _observe_tracked(
    index: int, hand: TrackedHand, depth_mm: np.ndarray | None, intrinsics: Intrinsics, options: HandOptions
) -> HandObservation:
    return observe(
        index,
        hand.side,
        hand.score,
        hand.landmarks_px,
        depth_mm,
        intrinsics,
        options,
        hand.world_landmarks_m,
        hand.landmarks_camera_m,
    )


def _depth_lookup(
    recording: Recording, t_ns: np.ndarray, tolerance_ns: int = 20_000_000
) -> dict[int, np.ndarray]:
    """Message index -> the depth image of the color frame nearest in time (within ``tolerance_ns``)."""
    out: dict[int, np.ndarray] = {}
    for frame in recording.frames():
        i = int(np.argmin(np.abs(t_ns - frame.t_ns)))
        if abs(int(t_ns[i]) - frame.t_ns) <= tolerance_ns:
            out[i] = frame.depth_mm
    return out


def estimate_hands(recording: Recording, options: HandOptions | None = None) -> dict[Side, HandTrack]:
    """The demonstrator's hands over the recording: MediaPipe + depth + fit, or the recorded hand track.

    Args:
        recording: An opened recording.
        options: Settings; ``hand_track_topic`` set reads that topic instead of running MediaPipe.

    Returns:
        Side -> track over all frames; a side never seen is absent.

    Raises:
        InvalidInputError: No hand found, a bad model path or a malformed hand-track message.
        UnknownNameError: The hand-track topic is not in the recording.
    """
    options = options or HandOptions()
    estimator = RecordedTrackEstimator() if options.hand_track_topic else MediaPipeEstimator()
    return estimator.estimate(recording, options)

"""Which detection is which hand, consistently over the whole clip (no left/right swaps).

MediaPipe's handedness label is unreliable on some views (and on synthetic hands), so it is only a weak
vote. Detections are first linked into tracklets by continuity (nearest landmarks in the image, gated by the
hand's size, across short gaps); each tracklet's side is then decided by its geometry, summed over its frames:
the thumb side against the palmar normal (:func:`.hand_frame.chirality` of the lifted 3D points), plus the
labels. Tracklets that overlap in time get different sides, the most certain tracklet first.

Two kinds of detection are not the demonstrator's working hands and are dropped first: a hand whose wrist
landmark lies outside the image (a hand at the image edge, entering or resting there: its wrist, and so
its pose, is a guess), and a tracklet that never moves (a resting hand, or a hand-like pattern in the
scene), judged over at least ``min_stationary_frames``.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from praxis_cli.geometry import Side
from praxis_cli.perception.hands.hand_frame import chirality
from praxis_cli.perception.hands.track import HandObservation

LABEL_VOTE = 0.3  # weight of a label (times its score) against a clear geometric vote of 1
CHIRALITY_SCALE = 0.08  # chirality at which the geometric vote saturates (relaxed hand: about 0.2)
DUPLICATE_PX = 0.25  # two detections closer than this share of the hand size are one hand
WRIST = 0


@dataclass
class _Tracklet:
    observations: list[HandObservation] = field(default_factory=list)

    @property
    def last(self) -> HandObservation:
        return self.observations[-1]

    def frames(self) -> set[int]:
        return {o.frame for o in self.observations}

    def vote(self) -> float:
        """> 0 for a right hand, < 0 for a left one."""
        return _geometric_vote(self.observations) + float(sum(_label_vote(o) for o in self.observations))


def _hand_size_px(observation: HandObservation) -> float:
    px = observation.landmarks_px
    return max(float(np.linalg.norm(px[9] - px[0])), 10.0)


def _distance_px(a: HandObservation, b: HandObservation) -> float:
    d = a.landmarks_px - b.landmarks_px
    return float(np.mean(np.sqrt(np.sum(d * d, axis=1))))


def _geometric_vote(observations: Sequence[HandObservation]) -> float:
    """Sum over frames of each frame's chirality, saturated at +-1 (frames with unknown 3D points vote 0)."""
    points = np.stack([o.points_camera for o in observations])
    complete = np.all(np.isfinite(points), axis=(1, 2))
    if not np.any(complete):
        return 0.0
    return float(np.sum(np.clip(chirality(points[complete]) / CHIRALITY_SCALE, -1.0, 1.0)))


def _label_vote(observation: HandObservation) -> float:
    if observation.label is None:
        return 0.0
    return LABEL_VOTE * observation.score * (1.0 if observation.label is Side.RIGHT else -1.0)


def _deduplicated(observations: Sequence[HandObservation]) -> list[HandObservation]:
    kept: list[HandObservation] = []
    for o in sorted(observations, key=lambda o: -o.score):
        if all(_distance_px(o, k) > DUPLICATE_PX * _hand_size_px(k) for k in kept):
            kept.append(o)
    return kept


def _link(frame: Sequence[HandObservation], open_tracklets: list[_Tracklet]) -> list[tuple[int, int]]:
    """Best gated (detection, tracklet) pairs of one frame (brute force: a frame holds few hands)."""
    best: tuple[float, list[tuple[int, int]]] = (0.0, [])
    for perm in itertools.permutations(range(len(open_tracklets)), min(len(frame), len(open_tracklets))):
        pairs = [
            (d, t)
            for d, t in enumerate(perm)
            if _distance_px(frame[d], open_tracklets[t].last) < 1.5 * _hand_size_px(frame[d])
        ]
        gain = sum(1e6 - _distance_px(frame[d], open_tracklets[t].last) for d, t in pairs)
        if gain > best[0]:
            best = (gain, pairs)
    return best[1]


def tracklets(
    frames: Sequence[Sequence[HandObservation]], max_gap_frames: int
) -> list[list[HandObservation]]:
    """Link per-frame detections into tracklets by image continuity across gaps of <= ``max_gap_frames``."""
    done: list[_Tracklet] = []
    active: list[_Tracklet] = []
    for index, detections in enumerate(frames):
        still = [t for t in active if index - t.last.frame <= max_gap_frames + 1]
        done += [t for t in active if t not in still]
        detections = _deduplicated(detections)
        pairs = _link(detections, still)
        for d, t in pairs:
            still[t].observations.append(detections[d])
        linked = {d for d, _ in pairs}
        still += [_Tracklet([o]) for d, o in enumerate(detections) if d not in linked]
        active = still
    return [t.observations for t in done + active]


def in_image(
    frames: Sequence[Sequence[HandObservation]], width: int, height: int, margin_px: float = 0.0
) -> list[list[HandObservation]]:
    """``frames`` without the detections whose wrist landmark lies outside the image (by > ``margin_px``)."""
    lo, hi = -margin_px, np.array([width, height]) + margin_px
    return [
        [o for o in detections if np.all((o.landmarks_px[WRIST] >= lo) & (o.landmarks_px[WRIST] <= hi))]
        for detections in frames
    ]


def is_stationary(observations: Sequence[HandObservation], min_frames: int, max_motion_px: float) -> bool:
    """A tracklet over >= ``min_frames`` frames whose mean landmark never leaves a ``max_motion_px`` box."""
    if observations[-1].frame - observations[0].frame + 1 < min_frames:
        return False
    centres = np.stack([np.mean(o.landmarks_px, axis=0) for o in observations])
    return bool(np.all(np.ptp(centres, axis=0) < max_motion_px))


def assign_sides(
    frames: Sequence[Sequence[HandObservation]],
    max_gap_frames: int,
    *,
    min_stationary_frames: int | None = None,
    max_stationary_motion_px: float = 10.0,
) -> dict[Side, list[HandObservation | None]]:
    """Per side, its observation in each frame (None where not seen).

    Args:
        frames: Per frame, the hands detected (any number, labels possibly wrong).
        max_gap_frames: Longest run of missed frames a tracklet survives.
        min_stationary_frames: Tracklets this long or longer that never move by ``max_stationary_motion_px``
            [px] are dropped; None keeps every tracklet.
        max_stationary_motion_px: See ``min_stationary_frames`` [px].
    """
    chosen: list[tuple[_Tracklet, Side]] = []
    linked = tracklets(frames, max_gap_frames)
    if min_stationary_frames is not None:
        linked = [t for t in linked if not is_stationary(t, min_stationary_frames, max_stationary_motion_px)]
    voted = [(t, t.vote()) for t in (_Tracklet(o) for o in linked)]
    for tracklet, vote in sorted(voted, key=lambda item: -abs(item[1])):
        preferred = Side.RIGHT if vote >= 0.0 else Side.LEFT
        for side in (preferred, Side.LEFT if preferred is Side.RIGHT else Side.RIGHT):
            taken = set().union(*(t.frames() for t, s in chosen if s is side))
            if not taken & tracklet.frames():
                chosen.append((tracklet, side))
                break
    out: dict[Side, list[HandObservation | None]] = {s: [None] * len(frames) for s in Side}
    for tracklet, side in chosen:
        for o in tracklet.observations:
            out[side][o.frame] = o
    return out

"""Which detection is which hand, consistently over the whole clip (no left/right swaps).

Neither cue is reliable alone: on the rendered demos MediaPipe's handedness label is wrong in 5-45 % of
the frames (at scores up to 0.89), and the 3D check fails on a palm seen edge-on. Detections are first linked
into tracklets by continuity (nearest landmarks in the image, gated by the hand's size, across short gaps);
each tracklet's side is then decided by a sum over its frames of three votes: its geometry, the thumb side
against the palmar normal (:func:`.hand_frame.chirality` of the lifted 3D points) weighted by how far the
palm is from edge-on (:func:`.hand_frame.edge_on_confidence`), MediaPipe's label weighted by its log-odds, and
a weak one from where the wrist is in the image (the head camera looks ahead of the demonstrator, so a right
hand works mostly in the right half; ``POSITION_GAIN``).
Tracklets that overlap in time get different sides, the most certain tracklet first; one sure of a side that
is taken is dropped rather than given the other (``FALLBACK_MAX_MEAN_VOTE``).

Three kinds of detection are not the demonstrator's working hands and are dropped first: a hand whose wrist
landmark lies outside the image (a hand at the image edge, entering or resting there: its wrist, and so
its pose, is a guess), a hand far smaller than the demonstrator's (:func:`of_hand_size`: a hand-like
pattern on an object, or keypoints collapsed onto a hand hidden behind what it holds), and a tracklet that
never moves (a resting hand, or a hand-like pattern in the scene), judged over at least
``min_stationary_frames``.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from praxis_cli.geometry import Side
from praxis_cli.perception.hands.hand_frame import chirality, edge_on_confidence
from praxis_cli.perception.hands.track import HandObservation

# Vote of a label per unit of its log-odds log(score / (1 - score)), against a clear geometric vote of 1:
# 0.35 at a score of 0.95. Wrong labels on the rendered demos had scores up to 0.89 (a vote of 0.25).
LABEL_GAIN = 0.12
LABEL_MAX_SCORE = 0.99  # scores are clipped here (log-odds 4.6: a vote of at most 0.55)
POSITION_GAIN = 0.3
"""Vote of a wrist at the image's right (left) edge, per frame, falling linearly to 0 at the principal point.
Hand Over's right hand, first seen for 4 frames near the right edge as it takes the cup (the palm edge-on,
geometry -1.16, labels +0.94), went to the left by 0.22 without it; that left arm was then placed 55 cm
from the demonstrator's left wrist. A hand-over brings the right hand to the middle, not past it."""
CHIRALITY_SCALE = 0.08  # chirality at which the geometric vote saturates (relaxed hand: about 0.2)
DUPLICATE_PX = 0.25  # two detections closer than this share of the hand size are one hand
VELOCITY_FRAMES = 4  # observations a tracklet's image velocity is measured over
WRIST = 0
MAX_TRIMMED_OVERLAP = 0.1
"""A tracklet whose preferred side is taken in at most this share of its frames keeps the side without them:
one hand's track split where it jumped, with a few duplicate frames at the seam (manipulate_pipette's right
hand: 57 and 47 frames overlapping in 4, all voting right), is not two hands."""


FALLBACK_MAX_MEAN_VOTE = 0.8
"""A tracklet whose side is taken where it is seen gets the other side only if its mean vote per frame is at most
this; one more certain of its side is dropped (a duplicate or a false hand, not the other hand). Over the 25
renders of the accuracy benchmark (the samples and their variants) the other-side assignments have mean votes
0.14-0.40, except two single frames at the image's right edge on Pull Drawer with 0.21 m hands (1.21, 1.40,
beside the right hand's track): given to the left, they put its wrist 37 cm from the true one."""


@dataclass(eq=False)  # compared by identity
class _Tracklet:
    observations: list[HandObservation] = field(default_factory=list)

    @property
    def last(self) -> HandObservation:
        return self.observations[-1]

    def predicted_px(self, frame: int) -> np.ndarray:
        """(21, 2) the last landmarks moved on by the tracklet's recent image velocity to ``frame`` [px].

        The velocity is that of the landmarks' mean over the last ``VELOCITY_FRAMES`` observations, so two
        hands that vanish together and cross while unseen are told apart by where they were heading.
        """
        first = self.observations[max(len(self.observations) - VELOCITY_FRAMES, 0)]
        last = self.last
        if last.frame == first.frame:
            return last.landmarks_px
        velocity = np.mean(last.landmarks_px - first.landmarks_px, axis=0) / (last.frame - first.frame)
        return last.landmarks_px + velocity * (frame - last.frame)

    def frames(self) -> set[int]:
        return {o.frame for o in self.observations}

    def vote(self, center_u: float | None = None) -> float:
        """> 0 for a right hand, < 0 for a left one.

        ``center_u``: the image's principal point u [px] for the position vote, or None (none).
        """
        labels = float(sum(_label_vote(o) for o in self.observations))
        return _geometric_vote(self.observations) + labels + _position_vote(self.observations, center_u)


def _hand_size_px(observation: HandObservation) -> float:
    px = observation.landmarks_px
    return max(float(np.linalg.norm(px[9] - px[0])), 10.0)


def _mean_distance_px(a: np.ndarray, b: np.ndarray) -> float:
    """Mean distance [px] between corresponding landmarks of two (21, 2) sets."""
    d = a - b
    return float(np.mean(np.sqrt(np.sum(d * d, axis=1))))


def _distance_px(a: HandObservation, b: HandObservation) -> float:
    return _mean_distance_px(a.landmarks_px, b.landmarks_px)


def _geometric_vote(observations: Sequence[HandObservation]) -> float:
    """Sum over frames of each frame's chirality (saturated at +-1) times its confidence.

    Frames with unknown 3D points vote 0.
    """
    points = np.stack([o.points_camera for o in observations])
    complete = np.all(np.isfinite(points), axis=(1, 2))
    if not np.any(complete):
        return 0.0
    votes = np.clip(chirality(points[complete]) / CHIRALITY_SCALE, -1.0, 1.0)
    return float(np.sum(votes * edge_on_confidence(points[complete])))


def _position_vote(observations: Sequence[HandObservation], center_u: float | None) -> float:
    """Sum over frames of ``POSITION_GAIN`` times the wrist's image u offset from ``center_u``, as a share of it."""
    if center_u is None or center_u <= 0.0:
        return 0.0
    u = np.array([o.landmarks_px[WRIST, 0] for o in observations], dtype=float)
    return float(POSITION_GAIN * np.sum(np.clip((u - center_u) / center_u, -1.0, 1.0)))


def _label_vote(observation: HandObservation) -> float:
    """The label's log-odds times ``LABEL_GAIN`` (> 0 for right)."""
    if observation.label is None:
        return 0.0
    score = float(np.clip(observation.score, 0.5, LABEL_MAX_SCORE))
    vote = LABEL_GAIN * np.log(score / (1.0 - score))
    return vote if observation.label is Side.RIGHT else -vote


def _deduplicated(observations: Sequence[HandObservation]) -> list[HandObservation]:
    kept: list[HandObservation] = []
    for o in sorted(observations, key=lambda o: -o.score):
        if all(_distance_px(o, k) > DUPLICATE_PX * _hand_size_px(k) for k in kept):
            kept.append(o)
    return kept


def _link(frame: Sequence[HandObservation], open_tracklets: list[_Tracklet]) -> list[tuple[int, int]]:
    """Best gated (detection, tracklet) pairs of one frame (brute force: a frame holds few hands).

    Distances are to each tracklet's predicted landmarks at the detection's frame.
    """
    if not frame:
        return []
    predicted = [t.predicted_px(frame[0].frame) for t in open_tracklets]
    distance = np.array([[_mean_distance_px(d.landmarks_px, p) for p in predicted] for d in frame]).reshape(
        len(frame), len(open_tracklets)
    )
    gate = np.array([1.5 * _hand_size_px(d) for d in frame])
    best: tuple[float, list[tuple[int, int]]] = (0.0, [])
    for perm in itertools.permutations(range(len(open_tracklets)), min(len(frame), len(open_tracklets))):
        pairs = [(d, t) for d, t in enumerate(perm) if distance[d, t] < gate[d]]
        gain = sum(1e6 - distance[d, t] for d, t in pairs)
        if gain > best[0]:
            best = (gain, pairs)
    return best[1]


def tracklets(frames: Sequence[Sequence[HandObservation]], max_gap_frames: int) -> list[list[HandObservation]]:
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


PALM_PAIRS = ((0, 5), (0, 9), (0, 13), (0, 17), (5, 17), (5, 9), (9, 13), (13, 17))
"""Landmark pairs of the palm (wrist, MCPs) whose image distances measure a detection's size."""


def metric_size_m(observation: HandObservation, fx_px: float) -> float:
    """Median image distance of the palm pairs [px] times the hand's median lifted depth over ``fx_px`` [m].

    About 0.046 m for the rendered 0.185 m hands at 0.4-0.7 m (1 % of them under 0.029 m, seen edge-on or
    pointing at the camera); NaN where no landmark has a depth.
    """
    p = observation.landmarks_px
    spread = np.median([np.linalg.norm(p[a] - p[b]) for a, b in PALM_PAIRS])
    z = observation.points_camera[:, 2]
    z = z[np.isfinite(z) & (observation.point_weight > 0)]
    return float(spread * np.median(z) / fx_px) if len(z) else float("nan")


def of_hand_size(frames: Sequence[Sequence[HandObservation]], fx_px: float,
                 min_ratio: float) -> list[list[HandObservation]]:
    """``frames`` without the detections under ``min_ratio`` of the clip's median :func:`metric_size_m`.

    A person's hands do not shrink. Measured on the five sample demos (MediaPipe, 1,447 detections): at
    0.55 no detection within 40 px of a true hand is dropped, and 23 of the 43 farther off are: pull_drawer's
    hand-like pattern on the marked block (13 frames at scores up to 0.99, 0.40-0.55 of the median) and 8 of
    hand_over's 12 frames of the right hand edge-on behind the cup, its keypoints collapsed 62-67 px off.
    Detections without depth are kept.
    """
    sizes = [[metric_size_m(o, fx_px) for o in detections] for detections in frames]
    known = [s for row in sizes for s in row if np.isfinite(s)]
    if not known:
        return [list(d) for d in frames]
    floor = min_ratio * float(np.median(known))
    return [[o for o, s in zip(d, row, strict=True) if not s < floor] for d, row in zip(frames, sizes, strict=True)]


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
    working_sides: Sequence[Side] | None = None,
    center_u: float | None = None,
) -> dict[Side, list[HandObservation | None]]:
    """Per side, its observation in each frame (None where not seen).

    Args:
        frames: Per frame, the hands detected (any number, labels possibly wrong).
        max_gap_frames: Longest run of missed frames a tracklet survives.
        min_stationary_frames: Tracklets this long or longer that never move by ``max_stationary_motion_px``
            [px] are dropped; None keeps every tracklet.
        max_stationary_motion_px: See ``min_stationary_frames`` [px].
        working_sides: The sides the task uses. With a single one, a tracklet that no other overlaps in time
            (a hand seen alone) takes it; where two hands are seen together the votes decide. In a one-armed
            task the votes split the working hand into two sides where its view makes the geometry ambiguous
            (manipulate_pipette's turned grip: both tracks spread across 25 cm of robot y).
        center_u: The image's principal point u [px] for the position vote (``POSITION_GAIN``); None: none.
    """
    chosen: list[tuple[_Tracklet, Side]] = []
    linked = tracklets(frames, max_gap_frames)
    if min_stationary_frames is not None:
        linked = [t for t in linked if not is_stationary(t, min_stationary_frames, max_stationary_motion_px)]
    voted = [(t, t.vote(center_u)) for t in (_Tracklet(o) for o in linked)]
    only = working_sides[0] if working_sides is not None and len(set(working_sides)) == 1 else None
    for tracklet, vote in sorted(voted, key=lambda item: -abs(item[1])):
        alone = not any(t is not tracklet and t.frames() & tracklet.frames() for t, _ in voted)
        preferred = only if only is not None and alone else (Side.RIGHT if vote >= 0.0 else Side.LEFT)
        for side in (preferred, Side.LEFT if preferred is Side.RIGHT else Side.RIGHT):
            taken = set().union(*(t.frames() for t, s in chosen if s is side))
            shared = taken & tracklet.frames()
            if side is preferred and 0 < len(shared) <= MAX_TRIMMED_OVERLAP * len(tracklet.observations):
                tracklet = _Tracklet([o for o in tracklet.observations if o.frame not in shared])
                shared = set()
            if not shared and (side is preferred or abs(vote) <= FALLBACK_MAX_MEAN_VOTE * len(tracklet.observations)):
                chosen.append((tracklet, side))
                break
    out: dict[Side, list[HandObservation | None]] = {s: [None] * len(frames) for s in Side}
    for tracklet, side in chosen:
        for o in tracklet.observations:
            out[side][o.frame] = o
    return out

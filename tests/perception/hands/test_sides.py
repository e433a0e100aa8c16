from __future__ import annotations

import dataclasses

import numpy as np

from praxis_cli.geometry import Side
from praxis_cli.perception.hands.sides import assign_sides
from tests.perception.hands.clips import make_clip

OTHER = {Side.LEFT: Side.RIGHT, Side.RIGHT: Side.LEFT}


def _two_hands(n: int, seed: int):
    return make_clip(n, Side.RIGHT, seed=seed), make_clip(n, Side.LEFT, seed=seed + 1)


def _frames(right, left, label_of):
    out = []
    for i, (r, lf) in enumerate(zip(right.observations, left.observations, strict=True)):
        hands = [dataclasses.replace(o, label=label_of(i, o.label)) for o in (lf, r) if o is not None]
        out.append(hands)
    return out


def _check(assigned, right, left) -> None:
    for side, clip in ((Side.RIGHT, right), (Side.LEFT, left)):
        for i, o in enumerate(assigned[side]):
            truth = clip.observations[i]
            assert (o is None) == (truth is None)
            if o is not None:
                assert np.array_equal(o.landmarks_px, truth.landmarks_px), (side, i)


def test_injected_label_swaps_are_fixed() -> None:
    right, left = _two_hands(60, seed=5)
    rng = np.random.default_rng(0)
    swapped = set(rng.choice(60, 15, replace=False).tolist())
    frames = _frames(right, left, lambda i, label: OTHER[label] if i in swapped else label)
    _check(assign_sides(frames, max_gap_frames=5), right, left)


def test_labels_wrong_everywhere_lose_to_geometry() -> None:
    right, left = _two_hands(40, seed=6)
    frames = _frames(right, left, lambda i, label: OTHER[label])
    _check(assign_sides(frames, max_gap_frames=5), right, left)


def test_a_hand_missing_for_a_while_keeps_its_side() -> None:
    right = make_clip(50, Side.RIGHT, seed=7, gap=(20, 30))
    frames = [[dataclasses.replace(o, label=None)] if o is not None else [] for o in right.observations]
    assigned = assign_sides(frames, max_gap_frames=3)
    assert all(o is None for o in assigned[Side.LEFT])
    assert sum(o is not None for o in assigned[Side.RIGHT]) == 40


def test_a_duplicate_detection_of_one_hand_is_dropped() -> None:
    right = make_clip(10, Side.RIGHT, seed=8)
    frames = [
        [o, dataclasses.replace(o, score=0.5, landmarks_px=o.landmarks_px + 1.0, label=Side.LEFT)]
        for o in right.observations
    ]
    assigned = assign_sides(frames, max_gap_frames=3)
    assert all(o is None for o in assigned[Side.LEFT])
    assert all(o.score == 0.95 for o in assigned[Side.RIGHT])


def _at(o, shift_px):
    return dataclasses.replace(o, landmarks_px=o.landmarks_px + np.asarray(shift_px, dtype=float))


def test_a_hand_whose_wrist_is_outside_the_image_is_dropped() -> None:
    from praxis_cli.perception.hands.sides import in_image

    right = make_clip(6, Side.RIGHT, seed=9)
    frames = [[o, _at(o, (-o.landmarks_px[0, 0] - 16.0, 0.0))] for o in right.observations]
    kept = in_image(frames, 640, 480)
    assert [len(f) for f in kept] == [1] * 6
    assert all(f[0] is o for f, o in zip(kept, right.observations, strict=True))


def test_a_tracklet_that_never_moves_is_dropped_and_a_moving_one_kept() -> None:
    right = make_clip(60, Side.RIGHT, seed=10)
    still = right.observations[0]
    frames = [[o, dataclasses.replace(still, frame=i, label=Side.LEFT)] for i, o in enumerate(right.observations)]
    assigned = assign_sides(frames, max_gap_frames=3, min_stationary_frames=45)
    assert all(o is None for o in assigned[Side.LEFT])
    assert sum(o is not None for o in assigned[Side.RIGHT]) == 60
    kept = assign_sides(frames, max_gap_frames=3, min_stationary_frames=None)
    assert sum(o is not None for side in Side for o in kept[side]) > 100  # both hands kept

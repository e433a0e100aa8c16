from __future__ import annotations

import dataclasses

import numpy as np

from praxis_cli.geometry import Side
from praxis_cli.perception.hands.sides import assign_sides
from tests.perception.hands.clips import FACE_ON_RPY, make_clip

OTHER = {Side.LEFT: Side.RIGHT, Side.RIGHT: Side.LEFT}


def _two_hands(n: int, seed: int, **kwargs):
    return make_clip(n, Side.RIGHT, seed=seed, **kwargs), make_clip(n, Side.LEFT, seed=seed + 1, **kwargs)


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


def test_labels_wrong_everywhere_lose_to_the_geometry_of_a_palm_seen_face_on() -> None:
    right, left = _two_hands(40, seed=6, view_rpy=FACE_ON_RPY, missing_rate=0.0)
    frames = _frames(right, left, lambda i, label: OTHER[label])
    _check(assign_sides(frames, max_gap_frames=5), right, left)


def test_a_confident_label_beats_the_geometry_of_a_palm_seen_edge_on() -> None:
    """Regression (rendered manipulate_pipette): a right hand seen edge-on from the thumb side, its ring and
    pinky knuckles hidden behind the index so that their depths are the occluder's and the 3D check says
    "left"; MediaPipe says "right" at 0.9+ and is right."""
    right = make_clip(40, Side.RIGHT, seed=13, outlier_rate=0.0, missing_rate=0.0)
    frames = []
    for o in right.observations:
        points = o.points_camera.copy()
        points[13:21, 2] -= 0.08  # ring and pinky: the occluder's depth, 8 cm nearer
        frames.append([dataclasses.replace(o, points_camera=points, score=0.93)])
    from praxis_cli.perception.hands.hand_frame import chirality

    assert np.mean([chirality(f[0].points_camera) < 0 for f in frames]) > 0.9  # the 3D check is fooled
    assigned = assign_sides(frames, max_gap_frames=5)
    assert all(o is None for o in assigned[Side.LEFT])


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


def test_a_single_frame_sure_of_a_taken_side_is_dropped_not_given_the_other() -> None:
    right = make_clip(12, Side.RIGHT, seed=13, view_rpy=FACE_ON_RPY, missing_rate=0.0)
    frames = [[o] for o in right.observations]
    frames[5].append(_at(right.observations[5], (150.0, 60.0)))  # a second right hand, for one frame
    assigned = assign_sides(frames, max_gap_frames=3)
    assert all(o is None for o in assigned[Side.LEFT])
    assert all(a is o for a, o in zip(assigned[Side.RIGHT], right.observations, strict=True))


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


def test_two_hands_that_vanish_together_and_cross_unseen_keep_their_tracklets() -> None:
    """Regression (20 s skeleton clip): both hands missed for 8 frames, during which they pass each other;
    linking to the last seen positions swapped them, the velocity prediction does not."""
    n, gap = 40, (20, 28)
    clips = {
        Side.RIGHT: make_clip(n, Side.RIGHT, seed=12, gap=gap),
        Side.LEFT: make_clip(n, Side.LEFT, seed=13, gap=gap),
    }
    heading = {Side.RIGHT: 12.0, Side.LEFT: -12.0}  # [px / frame]: they cross at frame 24
    frames: list[list] = [[] for _ in range(n)]
    for side, clip in clips.items():
        for i, o in enumerate(clip.observations):
            if o is not None:
                shift = 320.0 + heading[side] * (i - 24) - np.mean(o.landmarks_px[:, 0])
                frames[i].append(dataclasses.replace(o, landmarks_px=o.landmarks_px + [shift, 0.0], label=None))
    assigned = assign_sides(frames, max_gap_frames=10)
    for side, clip in clips.items():
        seen = [o for o in assigned[side] if o is not None]
        assert len(seen) == n - (gap[1] - gap[0])
        assert all(
            np.array_equal(o.points_camera, clip.observations[o.frame].points_camera, equal_nan=True) for o in seen
        )


def test_in_a_one_armed_task_a_hand_seen_alone_is_the_working_hand() -> None:
    """The right hand's tracklets, each with left-looking labels and geometry (gaps split it), all go right
    when the task uses the right arm only; a second hand seen at the same time takes the other side."""
    right, left = _two_hands(60, seed=21, view_rpy=FACE_ON_RPY, missing_rate=0.0, gap=(20, 30))
    alone = [[dataclasses.replace(o, label=Side.LEFT)] if o is not None else [] for o in left.observations]
    assert all(o is None for o in assign_sides(alone, max_gap_frames=3)[Side.RIGHT])  # the votes alone: left
    assigned = assign_sides(alone, max_gap_frames=3, working_sides=(Side.RIGHT,))
    assert all(o is None for o in assigned[Side.LEFT])
    assert sum(o is not None for o in assigned[Side.RIGHT]) == 50
    both = _frames(right, left, lambda i, label: label)
    _check(assign_sides(both, max_gap_frames=3, working_sides=(Side.RIGHT,)), right, left)


def test_one_hand_split_with_a_few_duplicate_frames_at_the_seam_keeps_its_side() -> None:
    """Two tracklets of the right hand overlapping in 3 frames (a duplicate detection where the track jumped)
    stay right, the later one without the shared frames."""
    right = make_clip(60, Side.RIGHT, seed=23, outlier_rate=0.0, missing_rate=0.0)
    obs = right.observations
    moved = [dataclasses.replace(o, landmarks_px=o.landmarks_px + 200.0) for o in obs[27:60]]  # jumps at 27
    frames = [[o] for o in obs[:30]] + [[] for _ in range(30, 60)]
    for o in moved:
        frames[o.frame].append(o)
    assigned = assign_sides(frames, max_gap_frames=2)
    assert all(o is None for o in assigned[Side.LEFT])
    assert sum(o is not None for o in assigned[Side.RIGHT]) == 60  # every frame once: the seam frames trimmed


def test_a_brief_ambiguous_hand_near_the_images_right_edge_is_the_right_hand() -> None:
    """Regression (Hand Over sample): the right hand's first 4 detections as it takes the cup, palm edge-on
    (geometry -1.16), labels +0.94, near the image's right edge; it went to the left by 0.22."""
    from praxis_cli.perception.hands.sides import POSITION_GAIN, _geometric_vote, _label_vote

    right = make_clip(4, Side.RIGHT, seed=21, outlier_rate=0.0, missing_rate=0.0)
    frames = []
    for o in right.observations:
        mirrored = o.points_camera * np.array([-0.05, 1.0, 1.0])  # nearly edge-on, thumb side over: "left"
        u = o.landmarks_px - o.landmarks_px[0] + np.array([600.0, 240.0])  # wrist at u = 600 of 640
        frames.append([dataclasses.replace(o, points_camera=mirrored, landmarks_px=u, label=Side.RIGHT, score=0.95)])
    observations = [f[0] for f in frames]
    geometry_and_labels = _geometric_vote(observations) + sum(_label_vote(o) for o in observations)
    assert -4 * POSITION_GAIN * (280.0 / 320.0) < geometry_and_labels < 0.0  # left, by less than the position
    assert all(o is None for o in assign_sides(frames, max_gap_frames=5)[Side.RIGHT])
    assert all(o is None for o in assign_sides(frames, max_gap_frames=5, center_u=320.0)[Side.LEFT])


def _shrunk(o, factor: float):
    centre = o.landmarks_px.mean(axis=0)
    return dataclasses.replace(o, landmarks_px=centre + factor * (o.landmarks_px - centre))


def test_a_detection_far_smaller_than_the_clips_hands_is_dropped_and_one_without_depth_kept() -> None:
    from praxis_cli.perception.hands.sides import metric_size_m, of_hand_size
    from tests.perception.hands.clips import INTRINSICS

    right = make_clip(30, Side.RIGHT, seed=12, missing_rate=0.0)
    hands = [o for o in right.observations if o is not None]
    undepthed = dataclasses.replace(_shrunk(hands[0], 0.3), points_camera=np.full((21, 3), np.nan))
    frames = [[o, _shrunk(o, 0.35)] if i % 3 == 0 else [_shrunk(o, 0.9)] for i, o in enumerate(hands)]
    frames[1].append(undepthed)
    kept = of_hand_size(frames, INTRINSICS.fx, 0.55)
    assert [len(f) for f in kept] == [1 if i % 3 == 0 else len(f) for i, f in enumerate(frames)]
    assert all(f[0] is frames[i][0] for i, f in enumerate(kept))
    assert np.isnan(metric_size_m(undepthed, INTRINSICS.fx))
    # the measure is metric: 0.175 m hands at 0.4-0.7 m measure their palm, a few centimetres
    assert 0.02 < metric_size_m(hands[0], INTRINSICS.fx) < 0.08

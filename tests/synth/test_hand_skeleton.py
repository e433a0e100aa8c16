import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from praxis_cli.errors import InvalidInputError
from praxis_cli.geometry import SE3, SO3, Side
from praxis_cli.synth.hand_skeleton import DIP_PER_PIP, HandModel, elbow_position, landmarks_in_hand, pose_hand

OPEN = [0.0] * 11
angles = st.lists(st.floats(0.0, 90.0), min_size=11, max_size=11)


def test_open_hand_has_the_requested_length_wrist_to_middle_tip():
    for length in (0.16, 0.185, 0.21):
        points = landmarks_in_hand(HandModel(length), OPEN, left=False)
        assert np.linalg.norm(points[12] - points[0]) == pytest.approx(length, abs=1e-9)


def test_wrist_frame_x_points_at_the_middle_mcp():
    points = landmarks_in_hand(HandModel(), OPEN, left=False)
    assert np.allclose(points[0], 0.0)
    assert points[9][1:] == pytest.approx([0.0, 0.0]) and points[9][0] > 0.08


def test_right_thumb_is_on_minus_y_and_left_thumb_on_plus_y():
    model = HandModel()
    right, left = (landmarks_in_hand(model, OPEN, left=s) for s in (False, True))
    assert right[4, 1] < -0.05 and left[4, 1] > 0.05
    assert right[17, 1] > 0.0 and left[17, 1] < 0.0  # pinky on the other side


@given(angles)
@settings(max_examples=30, derandomize=True)
def test_left_hand_is_the_mirror_image_of_the_right(a):
    model = HandModel()
    right, left = landmarks_in_hand(model, a, left=False), landmarks_in_hand(model, a, left=True)
    assert np.allclose(left, right * [1.0, -1.0, 1.0])


def test_fingers_curl_toward_the_palmar_normal():
    bent = landmarks_in_hand(HandModel(), [0, 0, 0] + [60.0] * 8, left=False)
    assert np.all(bent[[8, 12, 16, 20], 2] > 0.02)


def test_dip_follows_pip_at_two_thirds():
    a = [0, 0, 0, 0.0, 45.0] + [0.0] * 6  # index PIP 45 deg
    p = landmarks_in_hand(HandModel(), a, left=False)
    prox, mid, dist = p[6] - p[5], p[7] - p[6], p[8] - p[7]
    angle = lambda u, v: np.degrees(np.arccos(u @ v / np.linalg.norm(u) / np.linalg.norm(v)))  # noqa: E731
    assert angle(prox, mid) == pytest.approx(45.0, abs=1e-6)
    assert angle(mid, dist) == pytest.approx(45.0 * DIP_PER_PIP, abs=1e-6)


@given(angles, st.floats(-3, 3), st.floats(-3, 3), st.floats(-3, 3))
@settings(max_examples=30, derandomize=True)
def test_bone_lengths_do_not_depend_on_the_pose(a, r, p, y):
    model = HandModel()
    T = SE3.from_rpy_xyz((r, p, y), (0.3, -0.1, 0.05))
    posed, flat = pose_hand(model, Side.RIGHT, T, a), pose_hand(model, Side.RIGHT, SE3.identity(), OPEN)
    for parent, child in ((1, 2), (2, 3), (3, 4), (5, 6), (6, 7), (7, 8), (17, 18)):
        assert np.linalg.norm(posed[child] - posed[parent]) == pytest.approx(
            np.linalg.norm(flat[child] - flat[parent]), abs=1e-9)


def test_pose_hand_applies_the_wrist_pose():
    T = SE3.from_rotation_translation(SO3.from_rpy(0.3, -0.2, 1.0), np.array([0.4, 0.1, 0.05]))
    local = landmarks_in_hand(HandModel(), OPEN, left=True)
    assert np.allclose(pose_hand(HandModel(), Side.LEFT, T, OPEN), T @ local)
    assert np.allclose(pose_hand(HandModel(), "left", T.as_matrix(), OPEN), T @ local)


def test_rejects_a_child_sized_hand():
    with pytest.raises(InvalidInputError, match="hand length"):
        HandModel(0.09)


def test_elbow_keeps_the_arm_segment_lengths():
    shoulder, wrist = np.array([0.0, 0.2, 0.25]), np.array([0.35, 0.15, 0.0])
    elbow = elbow_position(shoulder, wrist, np.array([0.0, 1.0, 0.0]))
    assert np.linalg.norm(elbow - shoulder) == pytest.approx(0.30)
    assert np.linalg.norm(wrist - elbow) == pytest.approx(0.26)
    assert elbow[2] < 0.25  # hangs below the shoulder

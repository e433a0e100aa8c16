from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from praxis_cli.geometry import SO3, Side
from praxis_cli.perception.hands import hand_angles_from_landmarks
from praxis_cli.perception.hands.hand_frame import chirality, wrist_rotation
from praxis_cli.perception.hands.skeleton import bone_lengths, landmarks_in_hand

BONES = bone_lengths(0.185)


def _pose(side: Side, angles: np.ndarray) -> np.ndarray:
    return landmarks_in_hand(BONES, angles, left=side is Side.LEFT)


@pytest.mark.parametrize("side", list(Side))
def test_straight_hand_reads_zero(side: Side) -> None:
    np.testing.assert_allclose(hand_angles_from_landmarks(_pose(side, np.zeros(11)), side), 0.0, atol=1e-9)


@pytest.mark.parametrize("side", list(Side))
def test_a_right_angle_mcp_bend_reads_ninety_proximal(side: Side) -> None:
    angles = np.zeros(11)
    angles[3] = 90.0  # index MCP
    got = hand_angles_from_landmarks(_pose(side, angles), side)
    assert got[3] == pytest.approx(90.0, abs=1e-9)
    np.testing.assert_allclose(np.delete(got, 3), 0.0, atol=1e-9)


def test_a_bent_index_by_hand_reads_its_angle() -> None:
    # Analytic: index straight along its rest direction, then the proximal phalanx turned 90 deg palmar (+z).
    points = _pose(Side.RIGHT, np.zeros(11))
    mcp = points[5]
    points[6:9] = mcp + np.outer([1.0, 2.0, 3.0], [0.0, 0.0, 0.02])
    assert hand_angles_from_landmarks(points, Side.RIGHT)[3:5] == pytest.approx([90.0, 0.0], abs=1e-9)


@pytest.mark.parametrize("side", list(Side))
def test_skeleton_angles_read_back(side: Side) -> None:
    rng = np.random.default_rng(5)
    angles = rng.uniform(-10.0, 95.0, (20, 11))
    poses = np.stack([_pose(side, a) for a in angles])
    np.testing.assert_allclose(hand_angles_from_landmarks(poses, side), angles, atol=1e-8)
    np.testing.assert_allclose(hand_angles_from_landmarks(poses), angles, atol=1e-8)  # side from geometry


@pytest.mark.parametrize("side", list(Side))
def test_chirality_and_wrist_frame_of_a_posed_hand(side: Side) -> None:
    points = _pose(side, np.full(11, 20.0))
    assert np.sign(chirality(points)) == (1.0 if side is Side.RIGHT else -1.0)
    np.testing.assert_allclose(wrist_rotation(points, side), np.eye(3), atol=1e-12)


vectors = st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3)


@settings(max_examples=40, deadline=None)
@given(omega=vectors, shift=vectors, seed=st.integers(0, 1000), left=st.booleans())
def test_angles_are_invariant_under_a_rigid_motion(omega, shift, seed, left) -> None:
    side = Side.LEFT if left else Side.RIGHT
    angles = np.random.default_rng(seed).uniform(0.0, 90.0, 11)
    points = _pose(side, angles)
    moved = points @ SO3.exp(omega).as_matrix().T + np.asarray(shift)
    np.testing.assert_allclose(
        hand_angles_from_landmarks(moved, side), hand_angles_from_landmarks(points, side), atol=1e-7
    )
    np.testing.assert_allclose(hand_angles_from_landmarks(moved), angles, atol=1e-7)

from __future__ import annotations

import numpy as np
import pytest

from praxis_cli.perception.hands import skeleton, skeleton_batch
from praxis_cli.synth import hand_skeleton as synth_skeleton


@pytest.mark.parametrize("left", [False, True])
@pytest.mark.parametrize("hand_length_m", [0.16, 0.185, 0.21])
def test_numpy_skeleton_matches_the_synthetic_generator(left: bool, hand_length_m: float) -> None:
    rng = np.random.default_rng(3)
    model = synth_skeleton.HandModel(hand_length_m)
    for angles in rng.uniform(-10.0, 90.0, (5, 11)):
        expected = synth_skeleton.landmarks_in_hand(model, angles, left=left)
        got = skeleton.landmarks_in_hand(skeleton.bone_lengths(hand_length_m), angles, left=left)
        np.testing.assert_allclose(got, expected, atol=1e-12)


def test_bone_lengths_are_the_distances_between_bone_ends() -> None:
    bones = skeleton.bone_lengths(0.18)
    points = skeleton.landmarks_in_hand(bones, np.full(11, 30.0), left=False)
    measured = [np.linalg.norm(points[c] - points[p]) for p, c in skeleton.BONES]
    np.testing.assert_allclose(measured, bones, atol=1e-12)


@pytest.mark.parametrize("left", [False, True])
def test_batched_forward_kinematics_matches_the_per_frame_skeleton(left: bool) -> None:
    rng = np.random.default_rng(4)
    angles = rng.uniform(-20.0, 100.0, (7, 11))
    bones = skeleton.bone_lengths(0.19) * rng.uniform(0.9, 1.1, 20)
    directions, _ = skeleton_batch.bone_directions(np.deg2rad(angles), left=left)
    expected = np.stack([skeleton.landmarks_in_hand(bones, a, left=left) for a in angles])
    np.testing.assert_allclose(skeleton_batch.landmarks_in_hand(bones, directions), expected, atol=1e-12)


@pytest.mark.parametrize("left", [False, True])
def test_bone_direction_derivatives_match_finite_differences(left: bool) -> None:
    angles = np.deg2rad(np.random.default_rng(5).uniform(-20.0, 100.0, (6, 11)))
    _, derivative = skeleton_batch.bone_directions(angles, left=left)
    step = 1e-6
    for k in range(11):
        e = np.zeros(11)
        e[k] = step
        plus, _ = skeleton_batch.bone_directions(angles + e, left=left, derivative=False)
        minus, _ = skeleton_batch.bone_directions(angles - e, left=left, derivative=False)
        np.testing.assert_allclose(derivative[..., k], (plus - minus) / (2 * step), atol=1e-8)


def test_rotation_exp_matches_rodrigues() -> None:
    from praxis_cli.geometry import SO3

    omega = np.array([[0.0, 0.0, 0.0], [0.3, -0.2, 0.1], [1e-7, 0.0, 0.0], [2.0, 1.0, -0.5]])
    got = skeleton_batch.rotation_exp(omega)
    np.testing.assert_allclose(got, [SO3.exp(w).as_matrix() for w in omega], atol=1e-12)

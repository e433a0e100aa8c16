from __future__ import annotations

import numpy as np
import pytest
import torch

from praxis_cli.perception.hands import skeleton, skeleton_torch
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
def test_torch_forward_kinematics_matches_numpy(left: bool) -> None:
    rng = np.random.default_rng(4)
    angles = rng.uniform(-20.0, 100.0, (7, 11))
    bones = skeleton.bone_lengths(0.19) * rng.uniform(0.9, 1.1, 20)
    got = skeleton_torch.landmarks_in_hand(torch.tensor(bones), torch.tensor(np.deg2rad(angles)), left=left)
    expected = np.stack([skeleton.landmarks_in_hand(bones, a, left=left) for a in angles])
    np.testing.assert_allclose(got.numpy(), expected, atol=1e-12)


def test_torch_axis_angle_matches_rodrigues() -> None:
    from praxis_cli.geometry import SO3

    omega = np.array([[0.0, 0.0, 0.0], [0.3, -0.2, 0.1], [1e-7, 0.0, 0.0], [2.0, 1.0, -0.5]])
    got = skeleton_torch.rotation_from_axis_angle(torch.tensor(omega)).numpy()
    np.testing.assert_allclose(got, [SO3.exp(w).as_matrix() for w in omega], atol=1e-9)

"""Revo2 hand constraints: command range, rate limits, mimic consistency, angle/command maps."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from praxis_cli.kinematics import angles_from_motors, check_hand_command, mimic_consistent, motors_from_angles


def test_valid_command_passes() -> None:
    assert check_hand_command([400, 400, 1000, 1000, 1000, 1000]).ok


def test_out_of_range_and_fractional_commands_are_reported() -> None:
    check = check_hand_command([-1, 0, 1001, 10.5, 0, 0])
    assert not check.ok and len(check.reasons) == 3


def test_wrong_length_is_reported() -> None:
    assert not check_hand_command([0] * 5).ok


def test_rate_limit_between_keyframes() -> None:
    assert check_hand_command([0] * 6, previous=[100] * 6, max_step=100).ok
    check = check_hand_command([0, 0, 0, 0, 0, 500], previous=[0] * 6, max_step=400)
    assert not check.ok and "pinky_proximal" in check.reasons[0]


def test_mimic_consistency() -> None:
    angles = angles_from_motors([500] * 6)
    assert mimic_consistent(angles)
    angles[4] += 5.0  # index_distal
    assert not mimic_consistent(angles)


@given(st.lists(st.integers(0, 1000), min_size=6, max_size=6))
def test_motor_angle_round_trip(motors: list[int]) -> None:
    np.testing.assert_array_equal(motors_from_angles(angles_from_motors(motors)), motors)

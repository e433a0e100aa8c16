"""Self-collision on primitives with the committed filter: nominal pose clear, hand-in-torso detected."""

from __future__ import annotations

import numpy as np
import pytest

from praxis_cli.kinematics import SelfCollisionChecker
from praxis_cli.kinematics.collision import zero_configuration
from praxis_cli.kinematics.filter_generation import generate_collision_filter
from praxis_cli.robots import FULL_JOINT_NAMES, load_collision_filter

IDX = {n: i for i, n in enumerate(FULL_JOINT_NAMES)}


def _pose(**angles: float) -> np.ndarray:
    q = zero_configuration()
    for side, sign in (("left", 1.0), ("right", -1.0)):
        for joint, v in (("shoulder_pitch", 0.2), ("shoulder_roll", 0.2 * sign), ("elbow", 1.28)):
            q[IDX[f"{side}_{joint}_joint"]] = v
    for name, v in angles.items():
        q[IDX[f"{name}_joint"]] = v
    return q


@pytest.fixture(scope="module")
def checker() -> SelfCollisionChecker:
    return SelfCollisionChecker()


def test_clearance_is_positive_at_the_nominal_pose(checker) -> None:
    report = checker.check(_pose())
    assert report.collision_free and report.colliding_pairs == ()
    assert report.min_clearance_m > 0.0


def test_hand_driven_into_the_torso_is_detected(checker) -> None:
    q = _pose(left_shoulder_roll=-0.6, left_shoulder_yaw=-0.5, left_elbow=1.5)
    report = checker.check(q)
    assert not report.collision_free and report.min_clearance_m < 0
    assert any("torso_link" in pair for pair in report.colliding_pairs)
    assert checker.in_collision(q)


def test_hand_hand_contact_is_detected(checker) -> None:
    from praxis_cli.geometry import SE3
    from praxis_cli.kinematics import ArmKinematics
    from praxis_cli.kinematics.verify import set_arm

    kin, q = ArmKinematics(), _pose()
    for side, y in (("left", 0.01), ("right", -0.01)):
        nominal = kin.forward(kin.nominal(side), side)
        target = SE3.from_rotation_translation(nominal.rotation, (0.30, y, 0.12))
        set_arm(q, kin, side, kin.solve_ik(target, side).q)
    report = checker.check(q)
    assert not report.collision_free
    assert any(a.startswith("left") and b.startswith("right") for a, b in report.colliding_pairs)


def test_committed_filter_equals_a_fresh_regeneration() -> None:
    committed = load_collision_filter()
    fresh = generate_collision_filter(committed.samples, committed.seed)
    assert fresh == committed
    assert committed.samples >= 1000


def test_filter_contains_adjacent_and_hand_pairs_only_by_rule() -> None:
    filt = load_collision_filter()
    reasons = dict(zip(filt.pairs, filt.reasons, strict=True))
    assert reasons[("left_hand_base_link", "left_wrist_yaw_link")] == "adjacent"
    assert reasons[("left_index_distal_link", "left_thumb_distal_link")] == "same_hand"
    assert ("left_hand_base_link", "right_hand_base_link") not in reasons
    assert not any(a.startswith("left_") and b.startswith("right_") for a, b in filt.pairs)
    assert ("pelvis", "torso_link") in reasons

"""verify_pose and check_path records."""

from __future__ import annotations

import numpy as np
import pytest

from praxis_cli.geometry import SE3
from praxis_cli.kinematics import ArmKinematics, SelfCollisionChecker, check_path, verify_pose
from praxis_cli.kinematics.verify import set_arm


@pytest.fixture(scope="module")
def tools() -> tuple[ArmKinematics, SelfCollisionChecker]:
    return ArmKinematics(), SelfCollisionChecker()


def test_reachable_bimanual_keyframe_passes(tools) -> None:
    kin, checker = tools
    targets = {s: kin.forward(kin.nominal(s), s) for s in ("left", "right")}
    record = verify_pose(targets, kin, checker, hand_angles_deg={"left": np.zeros(11)})
    assert record.ok and record.reached and record.collision_free and record.within_limits
    assert record.min_clearance_m > 0 and record.q_full.shape == (51,)


def test_unreachable_target_is_reported_not_raised(tools) -> None:
    kin, checker = tools
    far = SE3.from_translation((1.5, 0.2, 0.0))
    record = verify_pose({"left": far}, kin, checker)
    assert not record.reached and any("not reached" in r for r in record.reasons)


def test_bad_hand_angles_are_reported(tools) -> None:
    kin, checker = tools
    angles = np.zeros(11)
    angles[3] = 120.0  # index_proximal beyond its limit, distal not following
    record = verify_pose(
        {"left": kin.forward(kin.nominal("left"), "left")}, kin, checker, hand_angles_deg={"left": angles}
    )
    assert not record.within_limits and len(record.reasons) >= 2


def test_path_through_the_torso_is_detected(tools) -> None:
    kin, checker = tools
    q_a, q_b = np.zeros(51), np.zeros(51)
    set_arm(q_a, kin, "left", kin.nominal("left"))
    set_arm(q_b, kin, "left", np.array([0.0, -0.6, -0.5, 1.5, 0.0, 0.0, 0.0]))
    assert check_path(checker, q_a, q_a).collision_free
    path = check_path(checker, q_a, q_b)
    assert not path.collision_free and path.colliding_at[-1] == 1.0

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


def test_collision_free_ik_finds_another_arm_branch_when_the_first_hits_the_torso() -> None:
    from praxis_cli.geometry import SO3
    from praxis_cli.kinematics.collision import SelfCollisionChecker, zero_configuration
    from praxis_cli.kinematics.ik import ArmKinematics
    from praxis_cli.kinematics.verify import set_arm, solve_ik_collision_free

    kin, checker = ArmKinematics(), SelfCollisionChecker()
    rng = np.random.default_rng(0)
    base = zero_configuration()
    tried = 0
    for _ in range(400):
        target = SE3(SO3.from_rpy(rng.uniform(-1, 1) + np.pi / 2, rng.uniform(-0.5, 0.5), rng.uniform(-1, 1)),
                     np.array([rng.uniform(0.25, 0.45), rng.uniform(-0.1, 0.25), rng.uniform(-0.1, 0.2)]))
        first = kin.solve_ik(target, "left")
        q = base.copy()
        set_arm(q, kin, "left", first.q)
        if not first.success or not checker.in_collision(q):
            continue
        tried += 1
        result, free = solve_ik_collision_free(kin, checker, target, "left", None, base)
        if free:
            set_arm(q, kin, "left", result.q)
            assert result.success and not checker.in_collision(q)
            assert kin.forward(result.q, "left").distance_to(target)[0] < 1e-4
            return
    raise AssertionError(f"no colliding-then-repaired target among {tried} colliding ones")

"""IK clear of the body (runtime/branches.py) and re-grounding on an object the other hand carries."""

import numpy as np
import pytest

from praxis_cli.geometry import SE3, Side
from praxis_cli.kinematics import ArmKinematics
from praxis_cli.runtime.branches import ClearArmIK
from praxis_cli.runtime.config import RunConfig
from praxis_cli.runtime.held_targets import implied_anchor
from praxis_cli.runtime.regrounding import anchors, relative_pose
from praxis_cli.schema import Keyframe, Pose

Q_INTO_TORSO = np.array([-0.27, 0.59, 0.06, -0.15, -0.57, 0.36, -0.1])
"""The right arm at a Hand Over meeting point as the warm-started IK solved it (simulator trace): its
shoulder-yaw link 7 cm deep in the torso."""


@pytest.fixture(scope="module")
def ik() -> ClearArmIK:
    return ClearArmIK(ArmKinematics(), RunConfig().ik)


def test_a_solution_into_the_torso_gives_way_to_a_clear_branch_at_the_same_pose(ik):
    T = ik.kin.forward(Q_INTO_TORSO, "right")
    assert ik.collides(Side.RIGHT, Q_INTO_TORSO)
    result, other_branch, clear = ik.solve(T, Side.RIGHT, Q_INTO_TORSO)
    assert other_branch and clear and result.success and not ik.collides(Side.RIGHT, result.q)
    moved_m, turned_rad = ik.kin.forward(result.q, "right").distance_to(T)
    assert moved_m <= ik.options.position_tolerance_m and turned_rad <= ik.options.rotation_tolerance_rad


def test_clear_solutions_are_the_plain_ik_ones(ik):
    """Over seeded reachable poses: a branch is only changed when the plain solution collides, and then for a
    clear one that reaches the pose."""
    rng = np.random.default_rng(3)
    lo, hi = ik.kin.limits("left")
    changed = 0
    for _ in range(25):
        q = rng.uniform(lo, hi)
        T = ik.kin.forward(q, "left")
        warm = ik.kin.nominal("left")
        plain = ik.kin.solve_ik(T, "left", warm, ik.options)
        result, other_branch, clear = ik.solve(T, Side.LEFT, warm)
        if not plain.success or not ik.collides(Side.LEFT, plain.q):
            assert not other_branch and np.array_equal(result.q, plain.q)
            assert clear == plain.success
        elif other_branch:
            changed += 1
            assert clear and result.success and not ik.collides(Side.LEFT, result.q)
        else:
            assert not clear and np.array_equal(result.q, plain.q)
    assert changed >= 1


def test_a_path_is_judged_after_its_start(ik):
    free = ik.kin.nominal("right")
    assert not ik.collides(Side.RIGHT, free)
    assert not ik.path_collides(Side.RIGHT, np.array([Q_INTO_TORSO, free]))
    assert ik.path_collides(Side.RIGHT, np.array([free, Q_INTO_TORSO]))


def _kf(t: float, T_ee: SE3, T_cup: SE3) -> Keyframe:
    return Keyframe(t_s=t, frame_index=int(t * 15), step="hand over", interaction="motion",
                    T_robot_ee=Pose.from_se3(T_ee), reference_object="cup",
                    T_object_ee=Pose.from_se3(relative_pose(T_cup, T_ee)), object_poses={"cup": Pose.from_se3(T_cup)},
                    hand_angles_deg=[0.0] * 11, motor_commands=[0] * 6, ik=None, verification=None)


def test_a_keyframe_on_an_object_the_other_hand_carries_follows_the_carried_pose():
    """The receiving hand's keyframes are anchored where the cup last rested; re-grounded on where the other hand
    carries it, the target is the demonstrated relation to the carried cup, not the carry added once more."""
    T_rest = SE3.from_translation((0.40, -0.16, -0.05))
    T_meet = SE3.from_rpy_xyz((0.0, 0.0, 0.3), (0.36, -0.02, 0.09))
    T_wait, T_take = SE3.from_translation((0.24, 0.26, 0.04)), T_meet @ SE3.from_translation((0.0, 0.06, 0.12))
    kfs = [_kf(0.0, T_wait, T_rest), _kf(5.0, T_take, T_meet)]
    anchor = anchors(kfs)[1]
    assert anchor.anchor_index == 0  # the cup moved between the two keyframes
    for T_carried in (T_meet, SE3.from_rpy_xyz((0.1, -0.05, 0.5), (0.33, 0.01, 0.12))):
        target = implied_anchor(T_carried, kfs, "cup", anchor.anchor_index, 1) @ anchor.T_object_ee
        expected = T_carried @ relative_pose(T_meet, T_take)
        moved_m, turned_rad = target.distance_to(expected)
        assert moved_m < 1e-9 and turned_rad < 1e-9

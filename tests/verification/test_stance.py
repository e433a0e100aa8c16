"""The stance a skill is verified at: raising anchored poses by the pelvis drop, and checking there."""

import numpy as np
import pytest

from praxis_cli.geometry import SE3
from praxis_cli.kinematics.ik import ArmKinematics, IKOptions
from praxis_cli.kinematics.stance import lowest_reaching_drop
from praxis_cli.verification import check_skill
from praxis_cli.verification.stance import at_stance, choose_drop, from_stance, raised_keyframe
from tests.skill_builder import build_skill


@pytest.fixture(scope="module")
def kin() -> ArmKinematics:
    return ArmKinematics()


def _lowered(skill, drop_m: float):
    """The skill's anchored poses lowered by ``drop_m``, recorded as verified at that drop (IK kept)."""
    arms = {s: [raised_keyframe(kf, -drop_m) for kf in getattr(skill.arms, s)] for s in ("left", "right")}
    return skill.model_copy(update={"arms": skill.arms.model_copy(update=arms),
                                    "robot": skill.robot.model_copy(update={"pelvis_drop_m": drop_m})})


def _positions(skill) -> np.ndarray:
    return np.array([kf.T_robot_ee.to_se3().translation for s in ("left", "right") for kf in getattr(skill.arms, s)])


def test_at_stance_and_from_stance_are_inverse_and_keep_the_relations() -> None:
    skill = _lowered(build_skill(n_per_arm=4, seed=1), 0.08)
    there = at_stance(skill)
    assert there.robot.pelvis_drop_m == 0.0
    assert np.allclose(_positions(there) - _positions(skill), [0.0, 0.0, 0.08], atol=1e-12)
    back = from_stance(there, 0.08)
    assert back.robot.pelvis_drop_m == 0.08
    assert np.allclose(_positions(back), _positions(skill), atol=1e-12)
    for a, b in zip(skill.arms.left, there.arms.left, strict=True):  # the object moves with the hand
        rel_a = a.object_poses["cup"].to_se3().inverse() @ a.T_robot_ee.to_se3()
        rel_b = b.object_poses["cup"].to_se3().inverse() @ b.T_robot_ee.to_se3()
        assert np.allclose(rel_a.as_matrix(), rel_b.as_matrix(), atol=1e-12)


def test_a_keyframe_without_reference_object_stays_in_the_robot_frame() -> None:
    kf = build_skill(n_per_arm=2, seed=0).arms.left[0]
    kf = kf.model_copy(update={"reference_object": None, "T_object_ee": None})
    up = raised_keyframe(kf, 0.1)
    assert up.T_robot_ee == kf.T_robot_ee
    assert np.isclose(up.object_poses["cup"].to_se3().translation[2] - kf.object_poses["cup"].to_se3().translation[2],
                      0.1)


def test_a_skill_is_checked_at_its_recorded_stance(kin) -> None:
    lowered = _lowered(build_skill(n_per_arm=4, seed=2), 0.10)
    assert check_skill(lowered, kin=kin).valid
    standing = lowered.model_copy(update={"robot": lowered.robot.model_copy(update={"pelvis_drop_m": 0.0})})
    report = check_skill(standing, kin=kin)
    assert not report.valid  # the stored IK solutions are for the raised poses
    assert any("stored IK solution misses" in r for k in report.keyframes for r in k.reasons)


def test_the_chosen_drop_brings_lowered_targets_back_into_reach(kin) -> None:
    skill = build_skill(n_per_arm=4, seed=4)
    drop = 0.12
    lowered = _lowered(skill, drop).model_copy(update={"robot": skill.robot})
    search = choose_drop(lowered, kin, IKOptions())
    assert search.reached == search.total == 8
    assert 0.0 < search.drop_m <= drop + 1e-9
    assert search.reached_at_zero < search.total


def test_where_no_drop_reaches_more_the_robot_stays_standing(kin) -> None:
    lowered = _lowered(build_skill(n_per_arm=4, seed=4), 0.30)
    search = choose_drop(lowered, kin, IKOptions())
    assert (search.drop_m, search.reached) == (0.0, 0)


def test_targets_within_reach_need_no_drop(kin) -> None:
    skill = build_skill(n_per_arm=3, seed=5)
    targets = [(s, kf.T_robot_ee.to_se3()) for s in ("left", "right") for kf in getattr(skill.arms, s)]
    search = lowest_reaching_drop(kin, targets, IKOptions())
    assert (search.drop_m, search.reached, search.reached_at_zero) == (0.0, 6, 6)


def test_a_target_far_out_of_reach_is_counted_unreached(kin) -> None:
    far = [("left", SE3.from_translation((1.5, 0.3, 0.0)))]
    search = lowest_reaching_drop(kin, far, IKOptions(max_restarts=0))
    assert (search.reached, search.total, search.drop_m) == (0, 1, 0.0)

import numpy as np
import pytest

from praxis_cli.geometry import SE3
from praxis_cli.kinematics.collision import SelfCollisionChecker
from praxis_cli.kinematics.ik import ArmKinematics
from praxis_cli.robots.assembly import g1_revo2_model
from praxis_cli.robots.frames import link_transform
from praxis_cli.schema import IKSolution, Pose, SkillV1
from praxis_cli.verification import check_skill
from praxis_cli.verification.skill_check import _full_configuration, _Solved
from tests.skill_builder import build_skill


@pytest.fixture(scope="module")
def kin() -> ArmKinematics:
    return ArmKinematics()


@pytest.fixture(scope="module")
def checker() -> SelfCollisionChecker:
    return SelfCollisionChecker()


@pytest.fixture(scope="module")
def skill() -> SkillV1:
    return build_skill(n_per_arm=8, seed=3)


def _replace_keyframe(skill: SkillV1, side: str, k: int, **changes) -> SkillV1:
    keyframes = list(getattr(skill.arms, side))
    keyframes[k] = keyframes[k].model_copy(update=changes)
    return skill.model_copy(update={"arms": skill.arms.model_copy(update={side: keyframes})})


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_skills_built_from_forward_kinematics_are_valid(seed: int, kin, checker) -> None:
    report = check_skill(build_skill(n_per_arm=6, seed=seed), kin=kin, checker=checker)
    assert report.valid, report.failures
    assert len(report.keyframes) == 12
    assert all(r.position_error_m < 1e-4 for r in report.keyframes)
    assert report.min_clearance_m > 0.0


def test_validation_without_stored_ik_solves_it(skill, kin, checker) -> None:
    stripped = _replace_keyframe(skill, "right", 4, ik=None)
    report = check_skill(stripped, kin=kin, checker=checker)
    assert report.valid, report.failures


def _out_of_reach_target(kin: ArmKinematics, side: str, margin_m: float) -> SE3:
    """A pose ``margin_m`` beyond the arm's reach: farther from the shoulder than any sampled EE position."""
    shoulder = link_transform(g1_revo2_model(), f"{side}_shoulder_pitch_link", {})[:3, 3]
    rng = np.random.default_rng(0)
    lo, hi = kin.limits(side)
    samples = [np.zeros(7)] + [rng.uniform(lo, hi) for _ in range(3000)]
    reach = max(np.linalg.norm(kin.forward(q, side).translation - shoulder) for q in samples)
    forward = np.array([1.0, 0.0, -0.2]) / np.linalg.norm([1.0, 0.0, -0.2])
    return SE3.from_translation(shoulder + (reach + margin_m) * forward)


def test_target_five_centimetres_out_of_reach_is_rejected(skill, kin, checker) -> None:
    target = _out_of_reach_target(kin, "left", 0.05)
    bad = _replace_keyframe(skill, "left", 3, T_robot_ee=Pose.from_se3(target), ik=None)
    report = check_skill(bad, kin=kin, checker=checker)
    assert not report.valid
    (failure,) = [f for f in report.failures if "IK did not reach" in f]
    assert failure.startswith("left arm keyframe 3 ")
    error_mm = float(failure.split("position error ")[1].split(" mm")[0])
    assert 45.0 < error_mm < 100.0  # beyond the reach bound: the first attempt's best iterate, no restarts
    assert not report.keyframes[3].reached


def test_joint_limit_violation_in_the_stored_solution_is_rejected(skill, kin, checker) -> None:
    q = np.array(skill.arms.right[2].ik.positions_rad)
    q[3] = 2.4  # elbow beyond its 2.0944 rad limit
    bad = _replace_keyframe(
        skill,
        "right",
        2,
        T_robot_ee=Pose.from_se3(kin.forward(q, "right")),
        ik=IKSolution(joint_names=list(kin.joint_names("right")), positions_rad=list(q)),
    )
    report = check_skill(bad, kin=kin, checker=checker)
    assert not report.valid
    assert any(
        "right arm keyframe 2" in f and "right_elbow_joint is 2.4000 rad" in f for f in report.failures
    )
    assert not report.keyframes[len(skill.arms.left) + 2].within_limits


def _colliding_configuration(kin: ArmKinematics, checker: SelfCollisionChecker) -> np.ndarray:
    rng = np.random.default_rng(7)
    lo, hi = kin.limits("right")
    rest = {"left": [], "right": []}
    for _ in range(2000):
        q = rng.uniform(lo, hi)
        solved = {"left": [], "right": [_Solved(0.0, q, np.zeros(11))]}
        report = checker.check(_full_configuration(0.0, kin, solved))
        if not report.collision_free and any(
            "torso" in a + b or "pelvis" in a + b for a, b in report.colliding_pairs
        ):
            return q
    raise AssertionError(f"no colliding configuration found {rest}")


def test_self_colliding_pose_is_rejected(skill, kin, checker) -> None:
    q = _colliding_configuration(kin, checker)
    bad = _replace_keyframe(
        skill,
        "right",
        5,
        T_robot_ee=Pose.from_se3(kin.forward(q, "right")),
        ik=IKSolution(joint_names=list(kin.joint_names("right")), positions_rad=list(q)),
    )
    report = check_skill(bad, kin=kin, checker=checker)
    assert any("right arm keyframe 5" in f and "self-collision between" in f for f in report.failures)
    assert any(f.startswith("path ") for f in report.failures), "the path into the collision collides too"


def test_one_arm_touching_the_body_does_not_fail_the_other_arms_keyframes(skill, kin, checker) -> None:
    q = _colliding_configuration(kin, checker)
    bad = _replace_keyframe(
        skill,
        "right",
        5,
        T_robot_ee=Pose.from_se3(kin.forward(q, "right")),
        ik=IKSolution(joint_names=list(kin.joint_names("right")), positions_rad=list(q)),
    )
    report = check_skill(bad, kin=kin, checker=checker)
    t = bad.arms.right[5].t_s
    left_then = [r for r in report.keyframes if r.side == "left" and abs(r.t_s - t) < 1e-9]
    assert left_then, "the built skill has a left keyframe at the same instant"
    assert all(r.collision_free for r in left_then), [r.reasons for r in left_then]
    assert not check_skill(skill, kin=kin, checker=checker).failures


def test_motor_command_inconsistent_with_the_hand_angles_is_rejected(skill, kin, checker) -> None:
    motors = list(skill.arms.left[1].motor_commands)
    motors[2] = min(1000, motors[2] + 200)
    report = check_skill(_replace_keyframe(skill, "left", 1, motor_commands=motors), kin=kin, checker=checker)
    assert any("left arm keyframe 1" in f and "motor command 2" in f for f in report.failures)
    assert not report.keyframes[1].hand_ok


def test_hand_breaking_its_mimic_relation_is_rejected(skill, kin, checker) -> None:
    angles = list(skill.arms.left[0].hand_angles_deg)
    angles[4] += 15.0  # index distal no longer 1.155 x proximal
    report = check_skill(
        _replace_keyframe(skill, "left", 0, hand_angles_deg=angles), kin=kin, checker=checker
    )
    assert any("index_distal" in f for f in report.failures)

import numpy as np
import pytest

from praxis_cli.compile.repair import RepairOptions, verify_and_repair
from praxis_cli.geometry import SE3
from praxis_cli.kinematics import ArmKinematics
from praxis_cli.kinematics.verify import set_arm
from praxis_cli.robots.assembly import FULL_JOINT_NAMES, g1_revo2_model
from praxis_cli.robots.frames import link_transform
from praxis_cli.schema import Pose
from tests.skill_builder import build_skill

STRETCHED = np.array([-1.2, -0.3, 0.0, 0.0, 0.0, 0.0, 0.0])


def _skill_with_target_pushed(distance_m: float):
    skill = build_skill(n_per_arm=3, seed=1, sides=("right",))
    kin = ArmKinematics()
    T = kin.forward(STRETCHED, "right")
    shoulder = link_transform(g1_revo2_model(), "right_shoulder_pitch_link", {})[:3, 3]
    away = (T.translation - shoulder) / np.linalg.norm(T.translation - shoulder)
    target = SE3.from_rotation_translation(T.rotation, T.translation + distance_m * away)
    kfs = list(skill.arms.right)
    kfs[1] = kfs[1].model_copy(update={"T_robot_ee": Pose.from_se3(target), "ik": None,
                                       "reference_object": None, "T_object_ee": None})
    return skill.model_copy(update={"arms": skill.arms.model_copy(update={"right": kfs})})


def test_out_of_reach_keyframe_is_pulled_in_within_tolerance_and_recorded() -> None:
    out = verify_and_repair(_skill_with_target_pushed(0.11), RepairOptions(max_position_m=0.05))
    kf = out.skill.arms.right[1]
    assert out.repaired >= 1 and not out.dropped
    assert kf.verification.repaired and kf.verification.reached
    assert 0.005 < kf.verification.repair_position_m <= 0.05
    assert any("repaired" in r for r in kf.verification.reasons)


def test_keyframe_beyond_tolerance_is_dropped_with_its_reason() -> None:
    out = verify_and_repair(_skill_with_target_pushed(0.25), RepairOptions(max_position_m=0.03))
    assert len(out.skill.arms.right) == 2
    assert len(out.dropped) == 1 and "IK did not reach" in out.dropped[0].reasons[0]
    assert out.dropped[0].reasons[-1].startswith("repair: ")


def _feasible_pose(kf, side: str) -> bool:
    """The keyframe's stored IK solution reaches its pose, within limits and free of self-collision."""
    from praxis_cli.kinematics import SelfCollisionChecker

    kin, q = ArmKinematics(), np.asarray(kf.ik.positions_rad)
    result = kin.solve_ik(kf.T_robot_ee.to_se3(), side, q)
    q_full = np.zeros(len(FULL_JOINT_NAMES))
    set_arm(q_full, kin, side, result.q)
    return result.success and kin.within_limits(result.q, side) and not SelfCollisionChecker().in_collision(q_full)


def test_repaired_pose_is_feasible_and_within_tolerance() -> None:
    draft = _skill_with_target_pushed(0.11)
    options = RepairOptions()
    out = verify_and_repair(draft, options)
    kf = out.skill.arms.right[1]
    assert kf.verification.repaired and _feasible_pose(kf, "right")
    pos, rot = draft.arms.right[1].T_robot_ee.to_se3().distance_to(kf.T_robot_ee.to_se3())
    assert pos <= options.max_position_m and rot <= options.max_rotation_rad
    assert (pos, rot) == pytest.approx((kf.verification.repair_position_m, kf.verification.repair_rotation_rad))


def test_verification_is_deterministic() -> None:
    draft = _skill_with_target_pushed(0.11)
    assert verify_and_repair(draft).skill.model_dump_json() == verify_and_repair(draft).skill.model_dump_json()


def test_keyframe_provably_out_of_reach_is_dropped_without_a_search(monkeypatch) -> None:
    def no_search(*args, **kwargs):
        raise AssertionError("searched a pose the reach bound rules out")

    monkeypatch.setattr(ArmKinematics, "nearest_reachable", no_search)
    out = verify_and_repair(_skill_with_target_pushed(0.3))
    assert len(out.dropped) == 1 and "beyond the arm's reach" in out.dropped[0].reasons[-1]


def _repair_refusing(monkeypatch, refused: int):
    """Repair of the pushed keyframe where the first ``refused`` candidates count as colliding."""
    import praxis_cli.compile.repair as repair
    from praxis_cli.kinematics import SelfCollisionChecker

    tried = []
    original = repair._collision_free

    def refuse(T, q, *args):
        tried.append(T)
        return None if len(tried) <= refused else original(T, q, *args)

    monkeypatch.setattr(repair, "_collision_free", refuse)
    kf = _skill_with_target_pushed(0.03).arms.right[1]
    fix, why = repair.repair_keyframe(kf, "right", np.zeros(len(FULL_JOINT_NAMES)), ArmKinematics(),
                                      SelfCollisionChecker(), RepairOptions())
    return fix, why, tried


def test_repair_returns_the_first_feasible_candidate_of_its_search_set(monkeypatch) -> None:
    fix, _, tried = _repair_refusing(monkeypatch, 0)
    first_pos = fix[1]
    fix, _, tried = _repair_refusing(monkeypatch, 2)
    assert len(tried) == 3 and fix[0].distance_to(tried[2]) == (0.0, 0.0)
    assert fix[1] >= first_pos - 1e-9  # the first candidate is the nearest reachable pose


def test_no_feasible_candidate_gives_the_reason(monkeypatch) -> None:
    fix, why, tried = _repair_refusing(monkeypatch, 10**6)
    assert fix is None and "no collision-free pose within tolerance" in why and len(tried) >= 1

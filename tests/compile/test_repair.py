import numpy as np

from praxis_cli.compile.repair import RepairOptions, verify_and_repair
from praxis_cli.geometry import SE3
from praxis_cli.kinematics import ArmKinematics
from praxis_cli.robots.assembly import g1_revo2_model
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

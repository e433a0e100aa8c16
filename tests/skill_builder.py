"""Build skills programmatically from forward kinematics of random reachable configurations (test helper)."""

from __future__ import annotations

import hashlib

import numpy as np

from praxis_cli.geometry import SE3
from praxis_cli.kinematics.collision import SelfCollisionChecker
from praxis_cli.kinematics.hand import motors_from_angles
from praxis_cli.kinematics.ik import ArmKinematics
from praxis_cli.robots.revo2 import REVO2_JOINT_NAMES, REVO2_MIMIC, Revo2LimitSet
from praxis_cli.schema import (
    Arms,
    ArucoPerception,
    Camera,
    IKSolution,
    Intrinsics,
    Keyframe,
    Marker,
    Pose,
    Provenance,
    Robot,
    SkillObject,
    SkillV1,
    Step,
)
from praxis_cli.verification import rest_arm_posture
from praxis_cli.verification.skill_check import _full_configuration, _Solved


def hand_angles(closure: float) -> list[float]:
    """Mimic-consistent hand angles [deg] for a closure in [0, 1]."""
    proximal = {
        "thumb_metacarpal": 60.0,
        "thumb_proximal": 40.0,
        "index_proximal": 70.0,
        "middle_proximal": 70.0,
        "ring_proximal": 70.0,
        "pinky_proximal": 70.0,
    }
    a = {name: closure * proximal.get(name, 0.0) for name in REVO2_JOINT_NAMES}
    for distal, (source, ratio) in REVO2_MIMIC.items():
        a[distal] = ratio * a[source]
    return [a[n] for n in REVO2_JOINT_NAMES]


def _keyframe(kin: ArmKinematics, side: str, q: np.ndarray, t: float, closure: float, step: str) -> Keyframe:
    T_robot_ee = kin.forward(q, side)
    T_robot_cup = SE3.from_translation([0.4, 0.0, -0.05])
    angles = hand_angles(closure)
    return Keyframe(
        t_s=t,
        frame_index=int(round(t * 15)),
        step=step,
        interaction="motion",
        T_robot_ee=Pose.from_se3(T_robot_ee),
        reference_object="cup",
        T_object_ee=Pose.from_se3(T_robot_cup.inverse() @ T_robot_ee),
        object_poses={"cup": Pose.from_se3(T_robot_cup)},
        hand_angles_deg=angles,
        motor_commands=[int(v) for v in motors_from_angles(angles, Revo2LimitSet.DESCRIPTION)],
        ik=IKSolution(joint_names=list(kin.joint_names(side)), positions_rad=[float(v) for v in q]),
        verification=None,
    )


def random_arm_path(
    kin: ArmKinematics, side: str, n: int, rng: np.random.Generator, step_rad: float = 0.12
) -> list[np.ndarray]:
    """A smooth random walk of ``n`` arm configurations from the nominal posture, inside the limits."""
    lo, hi = kin.limits(side)
    q, out = kin.nominal(side), []
    for _ in range(n):
        q = np.clip(q + rng.uniform(-step_rad, step_rad, q.shape), lo + 0.05, hi - 0.05)
        out.append(q)
    return out


def build_skill(n_per_arm: int = 20, seed: int = 0, sides: tuple[str, ...] = ("left", "right")) -> SkillV1:
    """A valid bimanual skill: collision-free random walks near the nominal posture, FK targets, IK stored."""
    kin, checker = ArmKinematics(), SelfCollisionChecker()
    rng = np.random.default_rng(seed)
    while True:
        paths = {side: random_arm_path(kin, side, n_per_arm, rng) for side in sides}
        times = [0.5 * k for k in range(n_per_arm)]
        solved = {
            s: [_Solved(t, q, np.array(hand_angles(0.3))) for t, q in zip(times, paths.get(s, []), strict=False)]
            for s in ("left", "right")
        }
        dense = np.linspace(0.0, times[-1], 8 * n_per_arm)
        if all(checker.check(_full_configuration(t, kin, solved)).min_clearance_m > 0.01 for t in dense):
            break
    arms = {
        side: [_keyframe(kin, side, q, t, 0.3, "reach") for t, q in zip(times, paths[side], strict=True)]
        for side in sides
    }
    return SkillV1(
        task="test_reach",
        steps=[Step(name="reach", arm="both")],
        provenance=Provenance(
            recording="synthetic",
            recording_sha256=hashlib.sha256(b"synthetic").hexdigest(),
            praxis_version="test",
            settings={"seed": seed},
        ),
        robot=Robot(model="unitree_g1_29dof_rev_1_0+revo2", hand_limits="description"),
        camera=Camera(
            frame_id="camera_color_optical_frame",
            intrinsics=Intrinsics(width=640, height=480, fx=605.0, fy=605.0, cx=320.0, cy=240.0),
            T_robot_camera=Pose.from_se3(SE3.identity()),
        ),
        objects=[
            SkillObject(
                name="cup",
                perception=ArucoPerception(
                    markers=[
                        Marker(
                            dictionary="DICT_4X4_50",
                            marker_id=1,
                            size_m=0.03,
                            T_object_marker=Pose.from_se3(SE3.identity()),
                        )
                    ]
                ),
            )
        ],
        arms=Arms(**arms),
    )


__all__ = ["build_skill", "hand_angles", "random_arm_path", "rest_arm_posture"]

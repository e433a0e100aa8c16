"""Kinematic verification on pinocchio + coal: per-arm IK, self-collision, hand constraints, pose checks."""

from praxis_cli.kinematics.collision import CollisionReport, SelfCollisionChecker
from praxis_cli.kinematics.hand import (
    HandCheck,
    angles_from_motors,
    check_hand_command,
    mimic_consistent,
    motors_from_angles,
)
from praxis_cli.kinematics.ik import ArmKinematics, IKOptions, IKResult
from praxis_cli.kinematics.verify import PathCheck, PoseVerification, check_path, verify_pose

__all__ = [
    "ArmKinematics",
    "CollisionReport",
    "HandCheck",
    "IKOptions",
    "IKResult",
    "PathCheck",
    "PoseVerification",
    "SelfCollisionChecker",
    "angles_from_motors",
    "check_hand_command",
    "check_path",
    "mimic_consistent",
    "motors_from_angles",
    "verify_pose",
]

"""Robot models: the G1 29-DoF with two Revo2 hands, as Python data, with URDF and MJCF generators.

Importing this package is cheap (numpy only); the physics libraries live in ``praxis_cli.kinematics``.
"""

from praxis_cli.robots.assembly import (
    EE_RPY,
    EE_XYZ,
    FULL_JOINT_NAMES,
    REQUIRED_FRAMES,
    SIDES,
    arm_joint_names,
    ee_frame_name,
    g1_revo2_model,
    hand_joint_names,
)
from praxis_cli.robots.collision_filter import CollisionFilter, load_collision_filter
from praxis_cli.robots.files import shipped_mjcf_path, shipped_urdf_path
from praxis_cli.robots.frames import T_robot_camera, frame_transform
from praxis_cli.robots.g1 import (
    G1_JOINT_NAMES,
    LEFT_ARM_JOINT_NAMES,
    NOMINAL_PELVIS_HEIGHT_M,
    RIGHT_ARM_JOINT_NAMES,
    WAIST_JOINT_NAMES,
)
from praxis_cli.robots.loader import RobotFile, load_robot_file
from praxis_cli.robots.mjcf import mjcf_text
from praxis_cli.robots.model import RobotModel
from praxis_cli.robots.revo2 import (
    REVO2_JOINT_NAMES,
    REVO2_MIMIC,
    REVO2_MOTOR_JOINTS,
    Revo2LimitSet,
    revo2_limits,
)
from praxis_cli.robots.urdf import urdf_text

__all__ = [
    "EE_RPY",
    "EE_XYZ",
    "FULL_JOINT_NAMES",
    "G1_JOINT_NAMES",
    "LEFT_ARM_JOINT_NAMES",
    "NOMINAL_PELVIS_HEIGHT_M",
    "REQUIRED_FRAMES",
    "REVO2_JOINT_NAMES",
    "REVO2_MIMIC",
    "REVO2_MOTOR_JOINTS",
    "RIGHT_ARM_JOINT_NAMES",
    "SIDES",
    "WAIST_JOINT_NAMES",
    "CollisionFilter",
    "Revo2LimitSet",
    "RobotFile",
    "RobotModel",
    "T_robot_camera",
    "arm_joint_names",
    "ee_frame_name",
    "frame_transform",
    "g1_revo2_model",
    "hand_joint_names",
    "load_collision_filter",
    "load_robot_file",
    "mjcf_text",
    "revo2_limits",
    "shipped_mjcf_path",
    "shipped_urdf_path",
    "urdf_text",
]

"""The praxis robot: G1 29-DoF with a Revo2 hand on each wrist, its end-effector frames and joint orders.

The end-effector frame ``{side}_ee`` is what a human wrist pose maps to (docs/ROBOT_MODEL.md): origin at
the Revo2 hand base (the mount point, 0.0591 m along ``{side}_wrist_yaw_link`` x), x toward the fingers,
z out of the palm (the side the fingers close toward), y = z x x. From BrainCo's mount rotation this is
``T_wrist_ee = (0.0591, 0, 0), rpy(+pi/2, 0, 0)`` on the left and ``rpy(-pi/2, 0, 0)`` on the right.
"""

from __future__ import annotations

import functools
import math

from praxis_cli.robots.g1 import (
    G1_JOINT_NAMES,
    LEFT_ARM_JOINT_NAMES,
    NOMINAL_PELVIS_HEIGHT_M,
    RIGHT_ARM_JOINT_NAMES,
    g1_frames,
    g1_joints,
    g1_links,
)
from praxis_cli.robots.model import Frame, RobotModel, Vec3
from praxis_cli.robots.revo2 import (
    HAND_MOUNT_XYZ,
    REVO2_JOINT_NAMES,
    Revo2LimitSet,
    hand_joint_name,
    revo2_frames,
    revo2_joints,
    revo2_links,
)

SIDES: tuple[str, str] = ("left", "right")

EE_XYZ: Vec3 = HAND_MOUNT_XYZ
"""Translation of ``{side}_ee`` in ``{side}_wrist_yaw_link`` [m]."""
EE_RPY: dict[str, Vec3] = {"left": (math.pi / 2, 0.0, 0.0), "right": (-math.pi / 2, 0.0, 0.0)}
"""Rotation (URDF rpy) of ``{side}_ee`` in ``{side}_wrist_yaw_link`` [rad]."""

REQUIRED_FRAMES: tuple[str, ...] = (
    "pelvis",
    "torso_link",
    "d435_link",
    "d435_optical_frame",
    "left_ee",
    "right_ee",
    "left_wrist_yaw_link",
    "right_wrist_yaw_link",
)
"""Frames every robot model praxis loads must have (the user-model loader checks them)."""


def arm_joint_names(side: str) -> tuple[str, ...]:
    """The 7 arm joints of ``side`` (shoulder pitch, roll, yaw, elbow, wrist roll, pitch, yaw)."""
    return LEFT_ARM_JOINT_NAMES if side == "left" else RIGHT_ARM_JOINT_NAMES


def hand_joint_names(side: str) -> tuple[str, ...]:
    """URDF names of the 11 hand joints of ``side``, in REVO2_JOINT_NAMES order."""
    return tuple(hand_joint_name(side, j) for j in REVO2_JOINT_NAMES)


FULL_JOINT_NAMES: tuple[str, ...] = G1_JOINT_NAMES + hand_joint_names("left") + hand_joint_names("right")
"""Order of a praxis full configuration ``q_full`` (51,): 29 body joints (DDS order), left, right hand."""


def ee_frame_name(side: str) -> str:
    """Name of the end-effector frame of ``side``."""
    return f"{side}_ee"


def _ee_frames() -> tuple[Frame, ...]:
    return tuple(Frame(ee_frame_name(s), f"{s}_wrist_yaw_link", EE_XYZ, EE_RPY[s]) for s in SIDES)


@functools.lru_cache(maxsize=4)
def g1_revo2_model(limit_set: Revo2LimitSet = Revo2LimitSet.DESCRIPTION) -> RobotModel:
    """The praxis robot description (built once per limit set; the result is immutable).

    Args:
        limit_set: Which published Revo2 joint-limit set the hand joints carry.

    Returns:
        The model rooted at ``pelvis`` (the praxis ``robot`` frame).
    """
    links = g1_links() + revo2_links("left") + revo2_links("right")
    joints = g1_joints()
    for side in SIDES:
        joints += revo2_joints(side, f"{side}_wrist_yaw_link", limit_set)
    frames = g1_frames() + _ee_frames() + revo2_frames("left") + revo2_frames("right")
    return RobotModel("g1_29dof_rev_1_0_revo2", links, joints, frames, NOMINAL_PELVIS_HEIGHT_M)

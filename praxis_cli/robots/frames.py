"""Fixed-frame transforms the recording and synthesis code need, computed from the robot description."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from praxis_cli.geometry import SE3
from praxis_cli.robots.assembly import g1_revo2_model
from praxis_cli.robots.g1 import WAIST_JOINT_NAMES
from praxis_cli.robots.mjcf import resolve_frame
from praxis_cli.robots.model import RobotModel, axis_angle_matrix, origin_matrix


def link_transform(model: RobotModel, link: str, q: dict[str, float]) -> np.ndarray:
    """``T_root_link`` (4, 4) by walking the joint chain; joints absent from ``q`` are at zero [rad]."""
    by_child = {j.child: j for j in model.joints}
    T = np.eye(4)
    while link != model.root:
        joint = by_child[link]
        T_joint = origin_matrix(joint.xyz, joint.rpy)
        T_joint[:3, :3] = T_joint[:3, :3] @ axis_angle_matrix(joint.axis, q.get(joint.name, 0.0))
        T = T_joint @ T
        link = joint.parent
    return T


def frame_transform(model: RobotModel, frame: str, q: dict[str, float]) -> np.ndarray:
    """``T_root_frame`` (4, 4) of an extra frame or a link, for the joint angles ``q`` [rad]."""
    if frame in {f.name for f in model.frames}:
        link, T_link_frame = resolve_frame(model, frame)
        return link_transform(model, link, q) @ T_link_frame
    return link_transform(model, frame, q)


def T_robot_camera(waist_q: Sequence[float] = (0.0, 0.0, 0.0), model: RobotModel | None = None) -> SE3:
    """Pose of the head camera's optical frame (x right, y down, z forward) in the ``robot`` (pelvis) frame.

    Args:
        waist_q: (3,) waist yaw, roll, pitch [rad]; zero by default.
        model: Robot description; the praxis G1 + Revo2 model by default.

    Returns:
        ``T_robot_camera``, mapping points in the camera optical frame to the robot frame.
    """
    model = model or g1_revo2_model()
    q = dict(zip(WAIST_JOINT_NAMES, (float(v) for v in waist_q), strict=True))
    return SE3.from_matrix(frame_transform(model, "d435_optical_frame", q))

"""The head camera the task layouts are designed for: pose, intrinsics, projection and marker visibility.

The pose is the G1 head D435i optical frame at zero waist, from the robot model (``praxis_cli.robots``):
``d435_link`` at about (0.0537, 0.0175, 0.4739) m in the pelvis frame, pitched 47.6 deg down, and the
optical frame = d435_link o rpy(-pi/2, 0, -pi/2). Intrinsics: 640x480, fx = fy = 605, centre (320, 240).
"""

from __future__ import annotations

import numpy as np

from praxis_cli.geometry import SE3
from praxis_cli.geometry.camera import Intrinsics
from praxis_cli.robots import T_robot_camera

T_ROBOT_CAMERA = T_robot_camera()
"""Default head-camera optical frame (x right, y down, z forward) in the robot frame."""

MAX_MARKER_VIEW_ANGLE_RAD = np.deg2rad(60.0)
"""Largest angle between a marker's normal and its line of sight for reliable ArUco detection."""


DEFAULT_INTRINSICS = Intrinsics(width=640, height=480, fx=605.0, fy=605.0, cx=320.0, cy=240.0)


def project(
    points_robot: np.ndarray,
    *,
    T_robot_camera: SE3 = T_ROBOT_CAMERA,
    intrinsics: Intrinsics = DEFAULT_INTRINSICS,
) -> tuple[np.ndarray, np.ndarray]:
    """Pixel coordinates (N, 2) [px] and depths (N,) [m] of robot-frame points (N, 3) [m]."""
    return intrinsics.project(T_robot_camera.inverse() @ np.atleast_2d(points_robot))


def in_view(
    points_robot: np.ndarray,
    *,
    margin_px: float = 10.0,
    T_robot_camera: SE3 = T_ROBOT_CAMERA,
    intrinsics: Intrinsics = DEFAULT_INTRINSICS,
) -> np.ndarray:
    """Whether each point (N, 3) [m] projects inside the image, ``margin_px`` [px] from the border."""
    uv, z = project(points_robot, T_robot_camera=T_robot_camera, intrinsics=intrinsics)
    with np.errstate(invalid="ignore"):
        inside_u = (uv[:, 0] >= margin_px) & (uv[:, 0] <= intrinsics.width - margin_px)
        inside_v = (uv[:, 1] >= margin_px) & (uv[:, 1] <= intrinsics.height - margin_px)
    return (z > 0.05) & inside_u & inside_v


def marker_view_angle(T_robot_marker: SE3, *, T_robot_camera: SE3 = T_ROBOT_CAMERA) -> float:
    """Angle [rad] between a marker's face normal and the direction from the marker to the camera."""
    normal = T_robot_marker.rotation.as_matrix()[:, 2]
    to_camera = T_robot_camera.translation - T_robot_marker.translation
    cos = float(normal @ to_camera / np.linalg.norm(to_camera))
    return float(np.arccos(np.clip(cos, -1.0, 1.0)))


def marker_corners(T_robot_marker: SE3, size_m: float) -> np.ndarray:
    """The four corners (4, 3) [m] of a marker's black square in ArUco order (TL, TR, BR, BL)."""
    h = size_m / 2.0
    local = np.array([[-h, h, 0.0], [h, h, 0.0], [h, -h, 0.0], [-h, -h, 0.0]])
    return T_robot_marker @ local

"""Topic and frame names: realsense2_camera 4.x, ``camera_namespace:=camera camera_name:=camera``."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

COLOR_OPTICAL_FRAME = "camera_color_optical_frame"
COLOR_FRAME = "camera_color_frame"
CAMERA_LINK = "camera_link"
ROBOT_ROOT_FRAME = "pelvis"


@dataclass(frozen=True)
class TopicNames:
    """Topic names a recording uses (defaults: realsense2_camera's, as recorded by rosbag2)."""

    color_raw: str = "/camera/camera/color/image_raw"
    color_compressed: str = "/camera/camera/color/image_raw/compressed"
    color_info: str = "/camera/camera/color/camera_info"
    depth_raw: str = "/camera/camera/aligned_depth_to_color/image_raw"
    depth_compressed: str = "/camera/camera/aligned_depth_to_color/image_raw/compressedDepth"
    depth_info: str = "/camera/camera/aligned_depth_to_color/camera_info"
    tf_static: str = "/tf_static"


def _rotation_optical_from_body() -> np.ndarray:
    """R_body_optical for rpy(-pi/2, 0, -pi/2): optical x right, y down, z forward in a body x fwd, z up."""
    return np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


def realsense_chain() -> list[tuple[str, str, np.ndarray]]:
    """realsense2_camera's static edges ``camera_link -> camera_color_frame -> camera_color_optical_frame``.

    The color imager sits about 15 mm to the left (+y) of ``camera_link`` (the left IR imager) on a D435i;
    the per-unit value comes from the device's extrinsics, this is the nominal one.

    Returns:
        (parent, child, (4, 4) T_parent_child) tuples.
    """
    T_link_color = np.eye(4)
    T_link_color[1, 3] = 0.015
    T_color_optical = np.eye(4)
    T_color_optical[:3, :3] = _rotation_optical_from_body()
    return [(CAMERA_LINK, COLOR_FRAME, T_link_color), (COLOR_FRAME, COLOR_OPTICAL_FRAME, T_color_optical)]


def T_optical_camera_link() -> np.ndarray:
    """(4, 4) ``T_optical_camera_link``: maps camera_link points into the optical frame (realsense_chain)."""
    (_, _, T_link_color), (_, _, T_color_optical) = realsense_chain()
    return np.linalg.inv(T_link_color @ T_color_optical)

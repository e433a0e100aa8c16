"""The G1 head camera as seen by the generator: pose in the robot frame, intrinsics, MuJoCo camera.

The pose is the one the task layouts are designed for (``praxis_cli.tasks.T_ROBOT_CAMERA``: the G1 head
D435i, pitched about 47.6 deg down). The pelvis (robot frame) is at world (0, 0, 0.793) with identity
orientation in every demo.
"""

from __future__ import annotations

import math

import numpy as np

from praxis_cli.errors import InvalidInputError
from praxis_cli.recording.types import Intrinsics

ROBOT_IN_WORLD_XYZ = (0.0, 0.0, 0.793)
# D435i colour stream at 640x480: fx = fy = 605 px (69 deg horizontal field of view).
_FX_AT_640 = 605.0
MAX_WIDTH, MAX_HEIGHT, MAX_FPS = 1280, 720, 30.0


def _rpy_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch),
                              math.cos(yaw), math.sin(yaw))
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return rz @ ry @ rx


def T_robot_camera() -> np.ndarray:  # noqa: N802 - pose names carry frames
    """(4, 4) pose of the colour optical frame in the robot (pelvis) frame [m] (``tasks.T_ROBOT_CAMERA``)."""
    from praxis_cli.tasks import T_ROBOT_CAMERA

    return T_ROBOT_CAMERA.as_matrix()


def T_world_robot() -> np.ndarray:  # noqa: N802
    """(4, 4) pose of the robot frame in the MuJoCo world [m]."""
    T = np.eye(4)
    T[:3, 3] = ROBOT_IN_WORLD_XYZ
    return T


def head_intrinsics(width: int = 640, height: int = 480, *, fov_scale: float = 1.0) -> Intrinsics:
    """D435i-like colour intrinsics at a resolution, principal point at the image centre.

    Args:
        width: Image width [px], at most 1280.
        height: Image height [px], at most 720.
        fov_scale: Focal length multiplier (1.0 = the D435i's 605 px at 640 wide; > 1 narrows the view).

    Raises:
        InvalidInputError: A size or scale outside the supported range.
    """
    if not (16 <= width <= MAX_WIDTH and 16 <= height <= MAX_HEIGHT):
        raise InvalidInputError(f"image size {width}x{height}, expected 16x16..{MAX_WIDTH}x{MAX_HEIGHT}")
    if not 0.5 <= fov_scale <= 2.0:
        raise InvalidInputError(f"focal scale {fov_scale}, expected 0.5..2.0")
    f = _FX_AT_640 * width / 640.0 * fov_scale
    return Intrinsics(width=width, height=height, fx=f, fy=f, cx=width / 2.0, cy=height / 2.0)


def add_camera(spec, name: str, T_world_camera: np.ndarray, intrinsics: Intrinsics) -> None:
    """Add a MuJoCo camera matching an optical frame and pinhole intrinsics.

    MuJoCo cameras look along their -z with +y up; the optical frame looks along +z with +y down, so the
    MuJoCo camera is the optical frame turned by pi about its x axis. ``fovy`` comes from fy and the image
    height; the principal point must be the image centre and fx = fy.

    Args:
        spec: ``mujoco.MjSpec`` to extend.
        name: Camera name.
        T_world_camera: (4, 4) optical-frame pose in the world [m].
        intrinsics: Pinhole intrinsics.
    """
    if abs(intrinsics.fx - intrinsics.fy) > 1e-6 or abs(intrinsics.cx - intrinsics.width / 2) > 1e-6 or abs(
        intrinsics.cy - intrinsics.height / 2
    ) > 1e-6:
        raise InvalidInputError(f"intrinsics {intrinsics.K.tolist()}, expected fx = fy and a centred principal point")
    from praxis_cli.synth.hand_bodies import quat_wxyz_from_matrix

    R_world_mjcam = T_world_camera[:3, :3] @ np.diag([1.0, -1.0, -1.0])
    camera = spec.worldbody.add_camera(name=name, pos=T_world_camera[:3, 3].tolist())
    camera.quat = quat_wxyz_from_matrix(R_world_mjcam).tolist()
    camera.fovy = math.degrees(2.0 * math.atan(intrinsics.height / (2.0 * intrinsics.fy)))


def project(points_camera: np.ndarray, intrinsics: Intrinsics) -> np.ndarray:
    """Pixel coordinates (N, 2) [px] of (N, 3) points in the optical frame [m] (pinhole, no distortion)."""
    z = points_camera[:, 2:3]
    return np.hstack([intrinsics.fx * points_camera[:, :1] / z + intrinsics.cx,
                      intrinsics.fy * points_camera[:, 1:2] / z + intrinsics.cy])


def lens_blur(rgb: np.ndarray, sigma_per_320_px: float) -> np.ndarray:
    """The colour image through a Gaussian lens PSF (a real camera's softness; rendered edges are sharp).

    Args:
        rgb: (H, W, 3) uint8 image.
        sigma_per_320_px: PSF sigma [px] per 320 px of image width; 0 returns ``rgb`` unchanged.

    Returns:
        (H, W, 3) uint8 blurred image (deterministic).
    """
    if sigma_per_320_px <= 0.0:
        return rgb
    import cv2

    sigma = sigma_per_320_px * rgb.shape[1] / 320.0
    return cv2.GaussianBlur(rgb, (0, 0), sigmaX=sigma, sigmaY=sigma, borderType=cv2.BORDER_REFLECT)

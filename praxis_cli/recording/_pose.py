"""The one boundary between the (4, 4) matrices used inside this package and ``praxis_cli.geometry``.

Inside ``praxis_cli.recording`` rigid transforms are (4, 4) float64 numpy matrices (cheap to compose and
invert along a tf path); at the public API they are :class:`~praxis_cli.geometry.SE3` values. Quaternions
are (w, x, y, z) here; ROS and Foxglove messages store x, y, z, w fields, read and written by name.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from praxis_cli.geometry import SE3, SO3


def matrix_from_pose(pose: Any) -> np.ndarray:
    """A (4, 4) float64 copy of ``pose``: an ``SE3`` or a (4, 4) array."""
    matrix = np.array(pose.as_matrix() if isinstance(pose, SE3) else pose, dtype=np.float64)
    if matrix.shape != (4, 4):
        raise ValueError(f"a pose must be an SE3 or a (4, 4) matrix, got shape {matrix.shape}")
    return matrix


def pose_from_matrix(matrix: np.ndarray) -> SE3:
    """The ``SE3`` of a (4, 4) homogeneous matrix."""
    return SE3.from_matrix(np.asarray(matrix, dtype=np.float64))


def quat_wxyz_from_rotation(rotation: np.ndarray) -> np.ndarray:
    """The unit quaternion (w, x, y, z), w >= 0, of a (3, 3) rotation matrix."""
    return SO3.from_matrix(rotation, tol=1e-6).as_quat_wxyz()


def matrix_from_quat_translation(q_wxyz: np.ndarray, translation_m: np.ndarray) -> np.ndarray:
    """The (4, 4) transform with rotation ``q_wxyz`` (w, x, y, z; normalised) and translation [m]."""
    matrix = np.eye(4)
    matrix[:3, :3] = SO3.from_quat_wxyz(q_wxyz).as_matrix()
    matrix[:3, 3] = np.asarray(translation_m, dtype=np.float64)
    return matrix

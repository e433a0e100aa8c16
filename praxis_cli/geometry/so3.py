"""Rotations: the immutable :class:`SO3` value type and quaternion conversions.

Quaternions are Hamilton, scalar first (``wxyz``), as in docs/CONVENTIONS.md. Pinocchio coefficients, ROS 2
and Foxglove are ``xyzw``: convert with :func:`quat_xyzw_from_wxyz` / :func:`quat_wxyz_from_xyzw`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import overload

import numpy as np
from numpy.typing import ArrayLike

from praxis_cli.errors import InvalidInputError
from praxis_cli.geometry._arrays import FloatArray, frozen, skew, vee

_SMALL_ANGLE = 1e-8
_NEAR_PI = 1e-3
_ORTHONORMAL_TOL = 1e-6


@dataclass(frozen=True, eq=False)
class SO3:
    """A 3D rotation, stored as a read-only rotation matrix.

    Attributes:
        matrix: (3, 3) orthonormal matrix with determinant +1. ``R_a_b`` maps vectors in frame b to frame a.
    """

    matrix: FloatArray

    def __post_init__(self) -> None:
        object.__setattr__(self, "matrix", frozen(self.matrix, (3, 3), "rotation matrix"))

    # -- constructors ------------------------------------------------------------------------------
    @staticmethod
    def identity() -> SO3:
        """The identity rotation."""
        return SO3(np.eye(3))

    @staticmethod
    def from_matrix(matrix: ArrayLike, *, tol: float = _ORTHONORMAL_TOL) -> SO3:
        """A rotation from a (3, 3) matrix, checked orthonormal within ``tol`` and re-orthonormalised.

        Raises:
            InvalidInputError: if the matrix is not a rotation within ``tol``.
        """
        m = frozen(matrix, (3, 3), "rotation matrix")
        err = float(np.max(np.abs(m.T @ m - np.eye(3))))
        if err > tol or np.linalg.det(m) <= 0.0:
            raise InvalidInputError(
                f"matrix is not a rotation (orthonormality error {err:.2e}, tol {tol:.0e})"
            )
        u, _, vt = np.linalg.svd(m)
        return SO3(u @ np.diag([1.0, 1.0, np.linalg.det(u @ vt)]) @ vt)

    @staticmethod
    def from_quat_wxyz(quat_wxyz: ArrayLike) -> SO3:
        """A rotation from a Hamilton quaternion (w, x, y, z); it is normalised first.

        Raises:
            InvalidInputError: if the quaternion has the wrong shape, a non-finite value or zero norm.
        """
        q = frozen(quat_wxyz, (4,), "quaternion wxyz")
        norm = float(np.linalg.norm(q))
        if norm < 1e-12:
            raise InvalidInputError("quaternion wxyz has zero norm, expected a unit quaternion")
        w, x, y, z = q / norm
        return SO3(
            np.array(
                [
                    [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                    [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                    [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
                ]
            )
        )

    @staticmethod
    def from_rpy(roll: float, pitch: float, yaw: float) -> SO3:
        """URDF roll-pitch-yaw [rad]: ``Rz(yaw) @ Ry(pitch) @ Rx(roll)`` (fixed axes X, then Y, then Z)."""
        return (
            SO3.exp(np.array([0.0, 0.0, yaw]))
            @ SO3.exp(np.array([0.0, pitch, 0.0]))
            @ SO3.exp(np.array([roll, 0.0, 0.0]))
        )

    @staticmethod
    def about_z(yaw: float) -> SO3:
        """The rotation by ``yaw`` [rad] about z: ``from_rpy(0, 0, yaw)``, to the last bit, at a fifth of the cost.

        It evaluates Rodrigues' formula of :meth:`exp` on ``(0, 0, yaw)`` entry by entry; a flat base's pose
        is built from it every physics step of a walk.
        """
        theta = abs(float(yaw))
        if theta < _SMALL_ANGLE:
            a, b = 1.0, 0.5
        else:
            a, b = float(np.sin(theta)) / theta, (1.0 - float(np.cos(theta))) / (theta * theta)
        diagonal = 1.0 + (-(b * yaw) * yaw)
        m = np.array([[diagonal, 0.0 + a * -yaw, 0.0], [0.0 + a * yaw, diagonal, 0.0], [0.0, 0.0, 1.0]])
        return _unchecked(m)

    @staticmethod
    def exp(omega: ArrayLike) -> SO3:
        """The exponential map of a rotation vector ``omega`` (3,) [rad] (Rodrigues' formula)."""
        w = frozen(omega, (3,), "rotation vector")
        theta = float(np.linalg.norm(w))
        k = skew(w)
        if theta < _SMALL_ANGLE:
            return SO3(np.eye(3) + k + 0.5 * k @ k)
        a = np.sin(theta) / theta
        b = (1.0 - np.cos(theta)) / (theta * theta)
        return SO3(np.eye(3) + a * k + b * k @ k)

    # -- conversions -------------------------------------------------------------------------------
    def log(self) -> FloatArray:
        """The rotation vector (3,) [rad] with norm in [0, pi]; stable near 0 and near pi."""
        r = self.matrix
        s = vee(r - r.T) / 2.0  # sin(theta) * axis
        cos_theta = (np.trace(r) - 1.0) / 2.0
        theta = float(np.arctan2(np.linalg.norm(s), cos_theta))
        if theta < _SMALL_ANGLE:
            return np.asarray(s, dtype=np.float64)
        if np.pi - theta > _NEAR_PI:
            return np.asarray(theta / np.sin(theta) * s, dtype=np.float64)
        sym = (r + r.T) / 2.0 - cos_theta * np.eye(3)  # (1 - cos) axis axis^T
        col = int(np.argmax(np.diag(sym)))
        axis = sym[:, col] / np.linalg.norm(sym[:, col])
        if float(axis @ s) < 0.0:
            axis = -axis
        return np.asarray(theta * axis, dtype=np.float64)

    def as_matrix(self) -> FloatArray:
        """The (3, 3) rotation matrix (read-only)."""
        return self.matrix

    def as_quat_wxyz(self) -> FloatArray:
        """The unit quaternion (w, x, y, z) with w >= 0 (Shepperd's method)."""
        r = self.matrix
        trace = float(np.trace(r))
        candidates = np.array([trace, r[0, 0], r[1, 1], r[2, 2]])
        i = int(np.argmax(candidates))
        if i == 0:
            w = np.sqrt(1.0 + trace) / 2.0
            q = np.array(
                [
                    w,
                    (r[2, 1] - r[1, 2]) / (4 * w),
                    (r[0, 2] - r[2, 0]) / (4 * w),
                    (r[1, 0] - r[0, 1]) / (4 * w),
                ]
            )
        else:
            j, k = (i % 3) + 1, ((i + 1) % 3) + 1
            a, b, c = i - 1, j - 1, k - 1
            v = np.sqrt(1.0 + r[a, a] - r[b, b] - r[c, c]) / 2.0
            q = np.empty(4)
            q[0] = (r[c, b] - r[b, c]) / (4 * v)
            q[i] = v
            q[j] = (r[b, a] + r[a, b]) / (4 * v)
            q[k] = (r[c, a] + r[a, c]) / (4 * v)
        q = np.asarray(q / np.linalg.norm(q), dtype=np.float64)
        return q if q[0] >= 0.0 else -q

    def as_rpy(self) -> FloatArray:
        """URDF roll, pitch, yaw (3,) [rad] with pitch in [-pi/2, pi/2]."""
        r = self.matrix
        cos_pitch = float(np.hypot(r[0, 0], r[1, 0]))
        pitch = float(np.arctan2(-r[2, 0], cos_pitch))
        if cos_pitch < 1e-10:  # gimbal lock: put everything in yaw (atan2 keeps the rest accurate above it)
            return np.array([0.0, pitch, float(np.arctan2(-r[0, 1], r[1, 1]))])
        return np.array([float(np.arctan2(r[2, 1], r[2, 2])), pitch, float(np.arctan2(r[1, 0], r[0, 0]))])

    # -- group operations --------------------------------------------------------------------------
    def inverse(self) -> SO3:
        """The inverse rotation (the transpose)."""
        return _unchecked(np.array(self.matrix.T))

    @overload
    def __matmul__(self, other: SO3) -> SO3: ...
    @overload
    def __matmul__(self, other: FloatArray) -> FloatArray: ...
    def __matmul__(self, other: SO3 | FloatArray) -> SO3 | FloatArray:
        """Compose with another rotation, or rotate points of shape (3,) or (N, 3)."""
        if isinstance(other, SO3):
            return _unchecked(self.matrix @ other.matrix)
        points = np.asarray(other, dtype=np.float64)
        return points @ self.matrix.T

    def angle_to(self, other: SO3) -> float:
        """The geodesic angle [rad] between this rotation and ``other``."""
        return float(np.linalg.norm((self.inverse() @ other).log()))

    def tilt_to(self, other: SO3) -> float:
        """The angle [rad] between this rotation's z axis and ``other``'s: a tilt, blind to a spin about z."""
        cos = self.matrix[:, 2] @ other.matrix[:, 2]
        return float(np.arccos(np.clip(cos, -1.0, 1.0)))

    def __repr__(self) -> str:
        return f"SO3(wxyz={np.round(self.as_quat_wxyz(), 5).tolist()})"


def chordal_mean(matrices: ArrayLike) -> FloatArray:
    """(3, 3) chordal L2 mean of (M, 3, 3) rotation matrices: the SVD projection of their average onto SO(3)."""
    U, _, Vt = np.linalg.svd(np.asarray(matrices, dtype=np.float64).mean(axis=0))
    return U @ np.diag([1.0, 1.0, np.sign(np.linalg.det(U @ Vt))]) @ Vt


def quat_xyzw_from_wxyz(quat_wxyz: ArrayLike) -> FloatArray:
    """Reorder a quaternion from praxis's (w, x, y, z) to (x, y, z, w) (pinocchio coeffs, ROS, Foxglove)."""
    q = np.asarray(quat_wxyz, dtype=np.float64)
    if q.shape != (4,):
        raise InvalidInputError(f"quaternion has shape {q.shape}, expected (4,)")
    return np.array([q[1], q[2], q[3], q[0]])


def quat_wxyz_from_xyzw(quat_xyzw: ArrayLike) -> FloatArray:
    """Reorder a quaternion from (x, y, z, w) (pinocchio coeffs, ROS, Foxglove) to praxis's (w, x, y, z)."""
    q = np.asarray(quat_xyzw, dtype=np.float64)
    if q.shape != (4,):
        raise InvalidInputError(f"quaternion has shape {q.shape}, expected (4,)")
    return np.array([q[3], q[0], q[1], q[2]])


def _unchecked(matrix: FloatArray) -> SO3:
    """An :class:`SO3` around a new rotation matrix built from checked ones (no copy, no finiteness check).

    Composing and inverting rotations are the hot path of the runtime's geometry; their results are finite
    rotations whenever their operands are.
    """
    matrix.setflags(write=False)
    rotation = object.__new__(SO3)
    object.__setattr__(rotation, "matrix", matrix)
    return rotation

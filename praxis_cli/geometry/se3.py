"""Rigid transforms: the immutable :class:`SE3` value type with exp/log.

``T_a_b`` maps points in frame b to frame a (``p_a = T_a_b @ p_b``) and composes as
``T_a_b @ T_b_c == T_a_c``. Twists are ordered ``(v, w)``: linear [m] first, angular [rad] second.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import overload

import numpy as np
from numpy.typing import ArrayLike

from praxis_cli.errors import InvalidInputError
from praxis_cli.geometry._arrays import FloatArray, frozen, skew
from praxis_cli.geometry.so3 import SO3

_SMALL_ANGLE = 1e-6


def _left_jacobian(omega: FloatArray) -> FloatArray:
    """The SO(3) left Jacobian V(omega) (3, 3), so that ``t = V @ v`` in the SE(3) exponential."""
    theta = float(np.linalg.norm(omega))
    k = skew(omega)
    if theta < _SMALL_ANGLE:
        return np.asarray(np.eye(3) + 0.5 * k + k @ k / 6.0, dtype=np.float64)
    a, b = (1.0 - np.cos(theta)) / theta**2, (theta - np.sin(theta)) / theta**3
    return np.asarray(np.eye(3) + a * k + b * k @ k, dtype=np.float64)


def _left_jacobian_inverse(omega: FloatArray) -> FloatArray:
    """The inverse of :func:`_left_jacobian` (3, 3), closed form; regular for |omega| < 2 pi."""
    theta = float(np.linalg.norm(omega))
    k = skew(omega)
    if theta < _SMALL_ANGLE:
        coeff = 1.0 / 12.0 + theta**2 / 720.0
    else:
        half = theta / 2.0
        coeff = (1.0 - half * np.cos(half) / np.sin(half)) / theta**2
    return np.eye(3) - 0.5 * k + coeff * k @ k


@dataclass(frozen=True, eq=False)
class SE3:
    """A rigid transform: rotation plus translation, both read-only.

    Attributes:
        rotation: the rotation part ``R_a_b``.
        translation: (3,) position of frame b's origin in frame a [m].
    """

    rotation: SO3
    translation: FloatArray

    def __post_init__(self) -> None:
        if not isinstance(self.rotation, SO3):
            raise InvalidInputError(f"SE3 rotation is {type(self.rotation).__name__}, expected SO3")
        object.__setattr__(self, "translation", frozen(self.translation, (3,), "translation"))

    # -- constructors ------------------------------------------------------------------------------
    @staticmethod
    def identity() -> SE3:
        """The identity transform."""
        return SE3(SO3.identity(), np.zeros(3))

    @staticmethod
    def from_rotation_translation(rotation: SO3, translation: ArrayLike) -> SE3:
        """A transform from its rotation and translation (3,) [m]."""
        return SE3(rotation, np.asarray(translation, dtype=np.float64))

    @staticmethod
    def from_translation(translation: ArrayLike) -> SE3:
        """A pure translation (3,) [m]."""
        return SE3(SO3.identity(), np.asarray(translation, dtype=np.float64))

    @staticmethod
    def from_matrix(matrix: ArrayLike) -> SE3:
        """A transform from a (4, 4) homogeneous matrix.

        Raises:
            InvalidInputError: if the matrix is not a rigid transform.
        """
        m = frozen(matrix, (4, 4), "homogeneous matrix")
        if not np.allclose(m[3], [0.0, 0.0, 0.0, 1.0], atol=1e-9):
            raise InvalidInputError(
                f"last row of homogeneous matrix is {m[3].tolist()}, expected [0, 0, 0, 1]"
            )
        return SE3(SO3.from_matrix(m[:3, :3]), m[:3, 3])

    @staticmethod
    def from_rpy_xyz(rpy: ArrayLike, xyz: ArrayLike) -> SE3:
        """A transform from URDF-style roll-pitch-yaw [rad] and position [m] (a joint or link origin)."""
        r = frozen(rpy, (3,), "rpy")
        return SE3(SO3.from_rpy(float(r[0]), float(r[1]), float(r[2])), np.asarray(xyz, dtype=np.float64))

    @staticmethod
    def from_quat_wxyz_xyz(quat_wxyz: ArrayLike, xyz: ArrayLike) -> SE3:
        """A transform from a quaternion (w, x, y, z) and a position [m], the layout of skill files."""
        return SE3(SO3.from_quat_wxyz(quat_wxyz), np.asarray(xyz, dtype=np.float64))

    @staticmethod
    def exp(twist: ArrayLike) -> SE3:
        """The exponential map of a twist ``(v, w)`` (6,) [m, rad]."""
        xi = frozen(twist, (6,), "twist")
        v, w = xi[:3], xi[3:]
        return SE3(SO3.exp(w), _left_jacobian(w) @ v)

    # -- conversions -------------------------------------------------------------------------------
    def log(self) -> FloatArray:
        """The twist ``(v, w)`` (6,) with ``SE3.exp(T.log()) == T``; |w| in [0, pi]."""
        w = self.rotation.log()
        return np.concatenate([_left_jacobian_inverse(w) @ self.translation, w])

    def as_matrix(self) -> FloatArray:
        """The (4, 4) homogeneous matrix."""
        m = np.eye(4)
        m[:3, :3] = self.rotation.matrix
        m[:3, 3] = self.translation
        return m

    def as_quat_wxyz_xyz(self) -> tuple[FloatArray, FloatArray]:
        """The quaternion (w, x, y, z) with w >= 0 and the position (3,) [m]."""
        return self.rotation.as_quat_wxyz(), np.array(self.translation)

    def adjoint(self) -> FloatArray:
        """The (6, 6) adjoint for ``(v, w)`` twists: ``Ad_T @ xi_b`` expresses ``xi_b`` in frame a."""
        r = self.rotation.matrix
        ad = np.zeros((6, 6))
        ad[:3, :3] = r
        ad[:3, 3:] = skew(self.translation) @ r
        ad[3:, 3:] = r
        return ad

    # -- group operations --------------------------------------------------------------------------
    def inverse(self) -> SE3:
        """The inverse transform ``T_b_a``."""
        r_inv = self.rotation.inverse()
        return _unchecked(r_inv, -(r_inv.matrix @ self.translation))

    @overload
    def __matmul__(self, other: SE3) -> SE3: ...
    @overload
    def __matmul__(self, other: FloatArray) -> FloatArray: ...
    def __matmul__(self, other: SE3 | FloatArray) -> SE3 | FloatArray:
        """Compose with another transform, or transform points of shape (3,) or (N, 3)."""
        if isinstance(other, SE3):
            return _unchecked(
                self.rotation @ other.rotation, self.rotation.matrix @ other.translation + self.translation
            )
        points = np.asarray(other, dtype=np.float64)
        return points @ self.rotation.matrix.T + self.translation

    def distance_to(self, other: SE3) -> tuple[float, float]:
        """Position distance [m] and rotation angle [rad] between this transform and ``other``."""
        return float(np.linalg.norm(self.translation - other.translation)), self.rotation.angle_to(
            other.rotation
        )

    def __repr__(self) -> str:
        q, t = self.as_quat_wxyz_xyz()
        return f"SE3(wxyz={np.round(q, 5).tolist()}, xyz={np.round(t, 5).tolist()})"


def _unchecked(rotation: SO3, translation: FloatArray) -> SE3:
    """An :class:`SE3` of a new translation (3,) computed from checked transforms (no copy, no check)."""
    translation.setflags(write=False)
    transform = object.__new__(SE3)
    object.__setattr__(transform, "rotation", rotation)
    object.__setattr__(transform, "translation", translation)
    return transform

"""Forward kinematics of the articulated hand (:mod:`.skeleton`) batched over frames, with its Jacobians.

Every landmark is the wrist plus a sum of bone vectors ``length_b * direction_b`` along its chain, and the
directions depend on the 11 angles only. So the landmarks are linear in the bone lengths
(``PATH @ (lengths * directions)``), and their derivative in an angle is the same sum over the derivatives
of the directions, which are closed form: a flexion turns a phalanx in its curl plane, the thumb's CMC
angle swings the whole thumb about the wrist x axis. numpy only, float64; used by the Gauss-Newton fit.
"""

from __future__ import annotations

import numpy as np

from praxis_cli.perception.hands.skeleton import (
    BASE_DIRECTIONS,
    BONES,
    DIP_PER_PIP,
    FINGERS,
    N_ANGLES,
    N_BONES,
    N_LANDMARKS,
    finger_direction,
    thumb_rest_basis,
)


def _path() -> np.ndarray:
    path = np.zeros((N_LANDMARKS, N_BONES))
    for b, (parent, child) in enumerate(BONES):
        path[child] = path[parent]
        path[child, b] = 1.0
    path.setflags(write=False)
    return path


PATH = _path()
"""(21, 20) 1 where bone b lies on the chain from the wrist to landmark n: landmarks = PATH @ bone vectors."""
_MIRROR = np.array([1.0, -1.0, 1.0])
_FINGER_DIRECTIONS = np.stack([finger_direction(f) for f in FINGERS])  # (4, 3)
# d(cumulative flexion of phalanx k) / d(proximal, distal angle), fingers and thumb.
_FINGER_CURL = np.array([[1.0, 1.0, 1.0], [0.0, 1.0, 1.0 + DIP_PER_PIP]])  # (2, 3)
_THUMB_CURL = np.array([[0.0, 1.0, 1.0], [0.0, 0.0, 1.0]])  # (2, 3)


def _rotate_about_x(v: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """(T, 3) = fixed (3,) vector turned about +x by (T,) angles [rad]."""
    c, s = np.cos(angle), np.sin(angle)
    return np.stack([np.full_like(angle, v[0]), c * v[1] - s * v[2], s * v[1] + c * v[2]], axis=-1)


def _curl(direction, normal, cumulative) -> tuple[np.ndarray, np.ndarray]:
    """Unit phalanx directions and their derivatives in the flexion, both (..., 3 phalanges, 3).

    Shapes: direction/normal (..., 3) or broadcastable, cumulative flexions (..., 3) [rad].
    """
    c, s = np.cos(cumulative)[..., None], np.sin(cumulative)[..., None]
    d, n = direction[..., None, :], normal[..., None, :]
    return c * d + s * n, c * n - s * d


def bone_directions(
    angles_rad: np.ndarray, *, left: bool, derivative: bool = True
) -> tuple[np.ndarray, np.ndarray | None]:
    """Unit bone directions in the wrist frame and their derivatives in the angles.

    Args:
        angles_rad: (T, 11) angles in CONVENTIONS order [rad].
        left: True for a left hand (mirror image across the wrist x-z plane).
        derivative: Also return the derivatives.

    Returns:
        directions (T, 20, 3) in ``skeleton.BONES`` order, and d directions / d angles (T, 20, 3, 11) (None
        unless ``derivative``).
    """
    a = np.asarray(angles_rad, dtype=np.float64)
    n = len(a)
    directions = np.zeros((n, 5, 4, 3))
    directions[:, :, 0] = BASE_DIRECTIONS
    thumb_d, thumb_n = (_rotate_about_x(v, -a[:, 0]) for v in thumb_rest_basis())
    thumb_flexion = np.stack([np.zeros(n), a[:, 1], a[:, 1] + a[:, 2]], axis=-1)
    directions[:, 0, 1:], thumb_turn = _curl(thumb_d, thumb_n, thumb_flexion)
    proximal, distal = a[:, 3::2], a[:, 4::2]  # (T, 4)
    cumulative = proximal[..., None] * _FINGER_CURL[0] + distal[..., None] * _FINGER_CURL[1]  # (T, 4, 3)
    directions[:, 1:, 1:], finger_turn = _curl(_FINGER_DIRECTIONS, np.array([0.0, 0.0, 1.0]), cumulative)
    mirror = _MIRROR if left else np.ones(3)
    if not derivative:
        return directions.reshape(n, N_BONES, 3) * mirror, None
    out = np.zeros((n, 5, 4, 3, N_ANGLES))
    out[:, 0, 1:, :, 1:3] = thumb_turn[..., None] * _THUMB_CURL.T[None, :, None, :]
    swing = directions[:, 0, 1:]  # d/d a0 of Rx(-a0) v is -(e_x x v) = (0, v_z, -v_y)
    out[:, 0, 1:, :, 0] = np.stack([np.zeros_like(swing[..., 0]), swing[..., 2], -swing[..., 1]], -1)
    for f in range(4):
        out[:, 1 + f, 1:, :, 3 + 2 * f : 5 + 2 * f] = finger_turn[:, f, :, :, None] * _FINGER_CURL.T[:, None, :]
    return directions.reshape(n, N_BONES, 3) * mirror, out.reshape(n, N_BONES, 3, N_ANGLES) * mirror[:, None]


def landmarks_in_hand(bones_m: np.ndarray, directions: np.ndarray) -> np.ndarray:
    """(T, 21, 3) landmarks [m] in the wrist frame from (20,) bone lengths [m] and (T, 20, 3) directions."""
    return PATH @ (np.asarray(bones_m)[:, None] * directions)


def rotation_exp(omega: np.ndarray) -> np.ndarray:
    """(T, 3, 3) rotation matrices of (T, 3) axis-angle vectors [rad] (Rodrigues, smooth at 0)."""
    theta2 = np.sum(omega * omega, axis=-1)[:, None, None]
    theta = np.sqrt(theta2)
    small = theta2 < 1e-12
    a = np.where(small, 1.0 - theta2 / 6.0, np.sin(theta) / np.where(small, 1.0, theta))
    b = np.where(small, 0.5 - theta2 / 24.0, (1.0 - np.cos(theta)) / np.where(small, 1.0, theta2))
    k = skew(omega)
    return np.eye(3) + a * k + b * (k @ k)


def skew(v: np.ndarray) -> np.ndarray:
    """Cross-product matrices (..., 3, 3) of (..., 3) vectors: ``skew(v) @ u = v x u``."""
    zero = np.zeros_like(v[..., 0])
    return np.stack(
        [
            np.stack([zero, -v[..., 2], v[..., 1]], axis=-1),
            np.stack([v[..., 2], zero, -v[..., 0]], axis=-1),
            np.stack([-v[..., 1], v[..., 0], zero], axis=-1),
        ],
        axis=-2,
    )

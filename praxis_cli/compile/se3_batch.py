"""Vectorised SE(3) helpers over trajectories of (N, 4, 4) matrices (the per-frame hot path of compile).

They agree with :mod:`praxis_cli.geometry` (``SE3.log``, ``body_twist``, ``interpolate``) to 1e-9; the
tests pin that. Arrays, not value types, because compile handles thousands of poses per recording.
"""

from __future__ import annotations

import numpy as np

_SMALL = 1e-8


def inverse(T: np.ndarray) -> np.ndarray:
    """Inverse transforms (N, 4, 4)."""
    R = T[..., :3, :3]
    out = np.zeros_like(T)
    Rt = np.swapaxes(R, -1, -2)
    out[..., :3, :3] = Rt
    out[..., :3, 3] = -np.einsum("...ij,...j->...i", Rt, T[..., :3, 3])
    out[..., 3, 3] = 1.0
    return out


def so3_log(R: np.ndarray) -> np.ndarray:
    """Rotation vectors (N, 3) [rad] of rotations (N, 3, 3), angle in [0, pi]."""
    cos = np.clip((np.trace(R, axis1=-2, axis2=-1) - 1.0) / 2.0, -1.0, 1.0)
    theta = np.arccos(cos)
    axis_sin = np.stack([R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]], -1)
    sin = np.sin(theta)
    scale = np.where(sin > 1e-6, theta / (2.0 * np.where(sin > 1e-6, sin, 1.0)), 0.5 + theta**2 / 12.0)
    w = axis_sin * scale[..., None]
    near_pi = theta > np.pi - 1e-4
    if np.any(near_pi):
        w[near_pi] = _log_near_pi(R[near_pi], theta[near_pi])
    return w


def _log_near_pi(R: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """Rotation vectors for angles close to pi, from the symmetric part of R."""
    out = np.zeros((len(R), 3))
    for i, (r, th) in enumerate(zip(R, theta, strict=True)):
        B = (r + r.T) / 2.0 - np.cos(th) * np.eye(3)
        k = int(np.argmax(np.diag(B)))
        axis = B[:, k] / np.sqrt(max(B[k, k], _SMALL))
        axis *= np.sign(axis @ np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]]) or 1.0)
        out[i] = th * axis / np.linalg.norm(axis)
    return out


def _skew(w: np.ndarray) -> np.ndarray:
    z = np.zeros(w.shape[:-1])
    return np.stack([
        np.stack([z, -w[..., 2], w[..., 1]], -1),
        np.stack([w[..., 2], z, -w[..., 0]], -1),
        np.stack([-w[..., 1], w[..., 0], z], -1),
    ], -2)  # fmt: skip


def se3_log(T: np.ndarray) -> np.ndarray:
    """Twists (N, 6) ``(v, w)`` [m, rad] of transforms (N, 4, 4)."""
    w = so3_log(T[..., :3, :3])
    theta = np.linalg.norm(w, axis=-1)
    W = _skew(w)
    safe = np.where(theta > 1e-6, theta, 1.0)
    half = theta / 2.0
    coef = np.where(theta > 1e-6, (1.0 - half * np.cos(half) / np.where(theta > 1e-6, np.sin(half), 1.0)) / safe**2,
                    1.0 / 12.0)
    V_inv = np.eye(3) - 0.5 * W + coef[..., None, None] * (W @ W)
    v = np.einsum("...ij,...j->...i", V_inv, T[..., :3, 3])
    return np.concatenate([v, w], axis=-1)


def body_twists(T: np.ndarray, t_s: np.ndarray) -> np.ndarray:
    """Body twists (N-1, 6) ``log(T_{t-1}^-1 T_t) / dt`` [m/s, rad/s], in the EE frame at t-1."""
    rel = inverse(T[:-1]) @ T[1:]
    dt = np.diff(np.asarray(t_s, dtype=float))
    return se3_log(rel) / dt[:, None]


def rotation_angle(Ra: np.ndarray, Rb: np.ndarray) -> np.ndarray:
    """Angles (N,) [rad] between rotations Ra and Rb (N, 3, 3)."""
    rel = np.swapaxes(Ra, -1, -2) @ Rb
    return np.arccos(np.clip((np.trace(rel, axis1=-2, axis2=-1) - 1.0) / 2.0, -1.0, 1.0))


def so3_exp(w: np.ndarray) -> np.ndarray:
    """Rotations (N, 3, 3) of rotation vectors (N, 3) [rad] (Rodrigues)."""
    theta = np.linalg.norm(w, axis=-1)
    safe = np.where(theta > 1e-9, theta, 1.0)
    K = _skew(w / safe[..., None])
    s, c = np.sin(theta)[..., None, None], np.cos(theta)[..., None, None]
    return np.eye(3) + s * K + (1.0 - c) * (K @ K)


def interpolate(Ta: np.ndarray, Tb: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Decoupled geodesic interpolation (N, 4, 4) between Ta and Tb (N, 4, 4) at fractions s (N,)."""
    s = np.asarray(s, dtype=float)
    Ra, Rb = Ta[..., :3, :3], Tb[..., :3, :3]
    w = so3_log(np.swapaxes(Ra, -1, -2) @ Rb)
    out = np.zeros(np.broadcast_shapes(Ta.shape, Tb.shape))
    out[..., :3, :3] = Ra @ so3_exp(w * s[..., None])
    out[..., :3, 3] = (1.0 - s[..., None]) * Ta[..., :3, 3] + s[..., None] * Tb[..., :3, 3]
    out[..., 3, 3] = 1.0
    return out

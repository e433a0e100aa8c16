"""Forward kinematics of the articulated 21-joint hand (:mod:`.skeleton`) in torch, batched over frames.

Differentiable in the bone lengths, the finger angles and the wrist pose, for the temporal fit (:mod:`.fit`).
Import this module only where torch is wanted (it imports torch at module level).
"""

from __future__ import annotations

import numpy as np
import torch

from praxis_cli.perception.hands.skeleton import (
    BASE_DIRECTIONS,
    CHAINS,
    DIP_PER_PIP,
    finger_direction,
    thumb_rest_basis,
)


def _constants(dtype: torch.dtype) -> dict[str, torch.Tensor]:
    thumb_direction, thumb_normal = thumb_rest_basis()
    fingers = np.stack([finger_direction(f) for f in CHAINS[1:]])
    return {
        "base": torch.tensor(np.array(BASE_DIRECTIONS), dtype=dtype),  # (5, 3)
        "thumb": torch.tensor(np.stack([thumb_direction, thumb_normal]), dtype=dtype),  # (2, 3)
        "fingers": torch.tensor(fingers, dtype=dtype),  # (4, 3)
    }


def _rotate_about_x(v: torch.Tensor, angle: torch.Tensor) -> torch.Tensor:
    """(T, 3) = rotation of a fixed (3,) vector about +x by (T,) angles [rad]."""
    c, s = torch.cos(angle), torch.sin(angle)
    return torch.stack([v[0].expand_as(angle), c * v[1] - s * v[2], s * v[1] + c * v[2]], dim=-1)


def _curl(base, direction, normal, lengths, cumulative):
    """Joints after ``base`` of planar chains.

    Shapes: base (..., 3), direction/normal (..., 3) or broadcastable, lengths (..., 3), cumulative
    flexions (..., 3) [rad] -> (..., 3 joints, 3).
    """
    steps = (
        torch.cos(cumulative)[..., None] * direction[..., None, :]
        + torch.sin(cumulative)[..., None] * normal[..., None, :]
    )
    return base[..., None, :] + torch.cumsum(lengths[..., None] * steps, dim=-2)


def landmarks_in_hand(bones_m: torch.Tensor, angles_rad: torch.Tensor, *, left: bool) -> torch.Tensor:
    """The 21 landmarks of the posed skeleton in its wrist frame.

    Args:
        bones_m: (20,) bone lengths [m] in ``skeleton.BONES`` order.
        angles_rad: (T, 11) angles in CONVENTIONS order [rad].
        left: True for a left hand.

    Returns:
        (T, 21, 3) landmarks in the ``hand`` frame [m].
    """
    const = _constants(angles_rad.dtype)
    bones = bones_m.reshape(5, 4)
    n = angles_rad.shape[0]
    bases = const["base"] * bones[:, :1]  # (5, 3): thumb CMC and the four MCPs
    swing = -angles_rad[:, 0]
    thumb = _curl(
        bases[0].expand(n, 3),
        _rotate_about_x(const["thumb"][0], swing),
        _rotate_about_x(const["thumb"][1], swing),
        bones[0, 1:],
        torch.cumsum(torch.stack([torch.zeros_like(swing), angles_rad[:, 1], angles_rad[:, 2]], -1), -1),
    )
    mcp, pip = angles_rad[:, 3::2], angles_rad[:, 4::2]  # (T, 4)
    cumulative = torch.cumsum(torch.stack([mcp, pip, DIP_PER_PIP * pip], dim=-1), dim=-1)  # (T, 4, 3)
    z_axis = torch.tensor([0.0, 0.0, 1.0], dtype=angles_rad.dtype)
    fingers = _curl(
        bases[1:].expand(n, 4, 3), const["fingers"], z_axis.expand(4, 3), bones[1:, 1:], cumulative
    )
    fingers = torch.cat([bases[1:].expand(n, 4, 3)[:, :, None, :], fingers], dim=2).reshape(n, 16, 3)
    wrist = torch.zeros(n, 1, 3, dtype=angles_rad.dtype)
    stacked = torch.cat([wrist, bases[0].expand(n, 1, 3), thumb, fingers], dim=1)
    if left:
        stacked = stacked * torch.tensor([1.0, -1.0, 1.0], dtype=stacked.dtype)
    return stacked


def rotation_from_axis_angle(omega: torch.Tensor) -> torch.Tensor:
    """(T, 3, 3) rotation matrices from (T, 3) axis-angle vectors [rad] (Rodrigues, smooth at 0)."""
    theta2 = torch.sum(omega * omega, dim=-1, keepdim=True)[..., None]
    theta = torch.sqrt(theta2 + 1e-12)
    k = torch.zeros(omega.shape[0], 3, 3, dtype=omega.dtype)
    k = torch.stack(
        [
            torch.stack([k[:, 0, 0], -omega[:, 2], omega[:, 1]], dim=-1),
            torch.stack([omega[:, 2], k[:, 1, 1], -omega[:, 0]], dim=-1),
            torch.stack([-omega[:, 1], omega[:, 0], k[:, 2, 2]], dim=-1),
        ],
        dim=1,
    )
    small = theta2 < 1e-8
    a = torch.where(small, 1.0 - theta2 / 6.0, torch.sin(theta) / theta)
    b = torch.where(small, 0.5 - theta2 / 24.0, (1.0 - torch.cos(theta)) / (theta2 + 1e-12))
    eye = torch.eye(3, dtype=omega.dtype).expand_as(k)
    return eye + a * k + b * (k @ k)


def landmarks_in_camera(
    R_camera_hand: torch.Tensor,
    t_camera_hand: torch.Tensor,
    bones_m: torch.Tensor,
    angles_rad: torch.Tensor,
    *,
    left: bool,
) -> torch.Tensor:
    """(T, 21, 3) landmarks [m] in the camera frame from wrist rotations (T, 3, 3), positions (T, 3) [m]."""
    local = landmarks_in_hand(bones_m, angles_rad, left=left)
    return torch.einsum("tij,tnj->tni", R_camera_hand, local) + t_camera_hand[:, None, :]


def project(points_camera: torch.Tensor, fx: float, fy: float, cx: float, cy: float) -> torch.Tensor:
    """(..., 2) pixel coordinates of (..., 3) camera-frame points (pinhole; depth clamped at 1 cm)."""
    z = torch.clamp(points_camera[..., 2], min=0.01)
    return torch.stack([fx * points_camera[..., 0] / z + cx, fy * points_camera[..., 1] / z + cy], dim=-1)

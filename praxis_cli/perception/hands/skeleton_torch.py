"""Forward kinematics of the articulated hand (:mod:`.skeleton`) in torch, differentiable, any batch shape.

The same geometry as :func:`.skeleton_batch.bone_directions` (pinned by ``tests/perception/hands``), written
with out-of-place tensor ops only so that ``torch.func`` (``vmap``, ``jacfwd``) can differentiate it: the
torch fit (:mod:`.fit_torch`) takes its Jacobians from autograd instead of closed-form derivatives.
float64 throughout. Imported only by the torch fit (torch is loaded lazily, on the first fit).
"""

from __future__ import annotations

import numpy as np
import torch

from praxis_cli.perception.hands.skeleton import (
    BASE_DIRECTIONS,
    DIP_PER_PIP,
    FINGERS,
    N_BONES,
    finger_direction,
    thumb_rest_basis,
)

DTYPE = torch.float64


def _tensor(values: np.ndarray) -> torch.Tensor:
    return torch.as_tensor(np.array(values, dtype=np.float64))


def _phalanx_tables() -> tuple[np.ndarray, np.ndarray]:
    """Constant tables of the 15 phalanges (thumb's 3, then each finger's 3), right hand.

    Returns:
        flexion (11, 15): cumulative flexion of each phalanx = angles @ flexion (thumb: 0, MCP, MCP + IP;
        fingers: MCP, MCP + PIP, MCP + PIP + DIP with DIP = 2/3 PIP); basis (2, 3, 15, 3): the curl plane's
        direction (row 0) and normal (row 1) of each phalanx as ``fixed + cos(a0) c + sin(a0) s`` (rows of
        axis 1): the thumb's plane swings about the wrist x axis by -a0, the fingers' planes are fixed.
    """
    flexion = np.zeros((11, 15))
    flexion[1, 1:3], flexion[2, 2] = 1.0, 1.0
    for f in range(4):
        flexion[3 + 2 * f, 3 + 3 * f : 6 + 3 * f] = 1.0
        flexion[4 + 2 * f, 3 + 3 * f : 6 + 3 * f] = (0.0, 1.0, 1.0 + DIP_PER_PIP)
    basis = np.zeros((2, 3, 15, 3))
    for row, v in enumerate(thumb_rest_basis()):  # Rx(-a0) v = (v0, 0, 0) + cos a0 (0, v1, v2) + sin a0 (0, v2, -v1)
        basis[row, :, 0:3] = np.array([(v[0], 0.0, 0.0), (0.0, v[1], v[2]), (0.0, v[2], -v[1])])[:, None, :]
    for f, finger in enumerate(FINGERS):
        basis[0, 0, 3 + 3 * f : 6 + 3 * f] = finger_direction(finger)
        basis[1, 0, 3 + 3 * f : 6 + 3 * f] = (0.0, 0.0, 1.0)
    return flexion, basis


def bone_directions(angles_rad: torch.Tensor, *, left: bool) -> torch.Tensor:
    """Unit bone directions in the wrist frame, (..., 20, 3) in ``skeleton.BONES`` order.

    Every phalanx is ``cos(flexion) direction + sin(flexion) normal`` in its curl plane (all 15 in one
    batched formula, :func:`_phalanx_tables`); the palm bones are fixed.

    Args:
        angles_rad: (..., 11) angles in CONVENTIONS order [rad].
        left: True for a left hand (mirror image across the wrist x-z plane).
    """
    flexion, basis = (_tensor(v) for v in _phalanx_tables())
    swing = torch.stack(
        [torch.ones_like(angles_rad[..., 0]), torch.cos(angles_rad[..., 0]), torch.sin(angles_rad[..., 0])], -1
    )
    plane = torch.einsum("...k,rkpj->...rpj", swing, basis)  # (..., 2, 15, 3) directions and normals
    cumulative = angles_rad @ flexion  # (..., 15)
    phalanges = (
        torch.cos(cumulative)[..., None] * plane[..., 0, :, :] + torch.sin(cumulative)[..., None] * plane[..., 1, :, :]
    )
    batch = angles_rad.shape[:-1]
    palm = _tensor(BASE_DIRECTIONS)[:, None, :].expand(*batch, 5, 1, 3)
    directions = torch.cat([palm, phalanges.reshape(*batch, 5, 3, 3)], dim=-2).reshape(*batch, N_BONES, 3)
    return directions * _tensor([1.0, -1.0, 1.0]) if left else directions


def skew(v: torch.Tensor) -> torch.Tensor:
    """Cross-product matrices (..., 3, 3) of (..., 3) vectors: ``skew(v) @ u = v x u``."""
    zero = torch.zeros_like(v[..., 0])
    rows = (
        torch.stack([zero, -v[..., 2], v[..., 1]], dim=-1),
        torch.stack([v[..., 2], zero, -v[..., 0]], dim=-1),
        torch.stack([-v[..., 1], v[..., 0], zero], dim=-1),
    )
    return torch.stack(rows, dim=-2)


def rotation_exp(omega: torch.Tensor) -> torch.Tensor:
    """(..., 3, 3) rotation matrices of (..., 3) axis-angle vectors [rad] (Rodrigues, series near 0).

    Not for differentiating at 0 (the square root); the fit linearises with ``I + skew(omega)`` instead.
    """
    theta2 = torch.sum(omega * omega, dim=-1)[..., None, None]
    small = theta2 < 1e-12
    theta = torch.sqrt(torch.where(small, torch.ones_like(theta2), theta2))
    a = torch.where(small, 1.0 - theta2 / 6.0, torch.sin(theta) / theta)
    b = torch.where(small, 0.5 - theta2 / 24.0, (1.0 - torch.cos(theta)) / (theta * theta))
    k = skew(omega)
    return torch.eye(3, dtype=omega.dtype) + a * k + b * (k @ k)

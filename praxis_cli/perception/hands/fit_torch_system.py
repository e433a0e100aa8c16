"""The Gauss-Newton normal equations of the torch fit (:mod:`.fit_torch`), with Jacobians from autograd.

Every residual of frame t depends on frame t's 17 unknowns (and the 20 shared bones) only, so one
forward-mode pass per unknown, with that unknown's tangent set in every frame at once, gives the Jacobians
of all frames (:func:`frame_jacobian`: ``torch.func.vmap`` over ``jvp``). The data terms are linearised by
the chain rule through the camera points (as the numpy solver does): autograd gives d points / d unknowns
(rigid motion, angles through the skeleton, bones) and, per keypoint, d residuals / d point; each keypoint's
terms become a 3 x 3 precision in its point. The smoothness terms take the Jacobian of the smoothed
quantities (position, angles, rotation matrix); the second differences couple each frame with the two
before and after it, so pairs of frames make the matrix block-tridiagonal (:mod:`.block_solve`), bordered
by the bones. Robust (Huber) and occlusion weights are held fixed within a linearisation.
"""

from __future__ import annotations

from collections.abc import Sequence

import torch
from torch.func import jvp, vmap

from praxis_cli.perception.hands.block_solve import BlockTridiagonal
from praxis_cli.perception.hands.fit_torch_model import (
    N_FRAME,
    TorchProblem,
    TorchState,
    assemble,
    data_weights,
    limit_residuals,
    linearised_pose,
    local_keypoints,
    normalised,
    prior_residuals,
    smoothed,
)
from praxis_cli.perception.hands.skeleton_torch import DTYPE, bone_directions


def frame_jacobian(f, x: torch.Tensor, groups: Sequence[int] | None = None) -> torch.Tensor:
    """(T, ..., k) Jacobian of ``f`` at x (T, k), where f(x)[t] depends on x[t] only (forward mode).

    One tangent per unknown, set in every frame at once. With ``groups`` (k,), one tangent per group moves
    all of its unknowns together (column compression): column j is then the derivative along j's group,
    which the caller masks to the outputs that j can move (no two unknowns of a group may move one output).
    """
    return _jacobian(f, x, groups, frames=len(x))


def shared_jacobian(f, b: torch.Tensor, groups: Sequence[int] | None = None) -> torch.Tensor:
    """(..., k) Jacobian of ``f`` at b (k,) (forward mode; ``groups`` as :func:`frame_jacobian`)."""
    return _jacobian(f, b, groups, frames=None)


def _jacobian(f, x: torch.Tensor, groups: Sequence[int] | None, frames: int | None) -> torch.Tensor:
    k = x.shape[-1]
    index = torch.arange(k) if groups is None else torch.as_tensor(groups)
    tangents = (index[None, :] == torch.arange(int(index.max()) + 1)[:, None]).to(DTYPE)  # (groups, k)
    if frames is not None:
        tangents = tangents[:, None, :].expand(-1, frames, -1)
    columns = vmap(lambda v: jvp(f, (x,), (v,))[1])(tangents)
    return torch.movedim(columns, 0, -1)[..., index]


def _chain_masks() -> tuple[torch.Tensor, torch.Tensor]:
    """(21, 1, 11) and (21, 1, 20): 1 where an angle / a bone moves a keypoint (same chain, wrist: none)."""
    keypoint_chain = torch.tensor([-1] + [c for c in range(5) for _ in range(4)])
    angle_chain = torch.tensor([0, 0, 0] + [1 + f for f in range(4) for _ in range(2)])
    bone_chain = torch.tensor([c for c in range(5) for _ in range(4)])
    masks = (keypoint_chain[:, None] == angle_chain, keypoint_chain[:, None] == bone_chain)
    return tuple(m[:, None, :].to(DTYPE) for m in masks)


# An angle's (a bone's) place in its chain: the chains move disjoint keypoints, so one tangent per place
# serves all five chains (column compression: 3 tangents for the 11 angles, 4 for the 20 bones).
_ANGLE_GROUPS = (0, 1, 2) + (0, 1) * 4
_BONE_GROUPS = (0, 1, 2, 3) * 5


def point_jacobian(tp: TorchProblem, state: TorchState) -> tuple[torch.Tensor, torch.Tensor]:
    """Camera-frame keypoints (T, 21, 3) [m] and their Jacobian (T, 21, 3, 37).

    Columns: the frame's rotation increment (3), position (3) and angles (11), then the 20 log bones.
    """
    local = local_keypoints(tp, state.angles, state.log_bones)
    directions = bone_directions(state.angles, left=tp.source.left)
    angle_mask, bone_mask = _chain_masks()
    d_angles = frame_jacobian(lambda a: local_keypoints(tp, a, state.log_bones), state.angles, _ANGLE_GROUPS)
    d_bones = shared_jacobian(lambda b: assemble(tp, directions, b), state.log_bones, _BONE_GROUPS)

    def rigid(x: torch.Tensor) -> torch.Tensor:
        rotation, position, _ = linearised_pose(state, torch.cat([x, torch.zeros_like(state.angles)], dim=1))
        return local @ rotation.mT + position[:, None]

    zero = torch.zeros(len(state.t), 6, dtype=DTYPE)
    in_hand = torch.cat([d_angles * angle_mask, d_bones * bone_mask], dim=-1)
    return rigid(zero), torch.cat([frame_jacobian(rigid, zero), _rotated(state.R, in_hand)], dim=-1)


def _rotated(R: torch.Tensor, derivatives: torch.Tensor) -> torch.Tensor:
    """Wrist-frame derivatives (T, 21, 3, k) turned into the camera frame by R (T, 3, 3)."""
    return torch.sum(R[:, None, :, :, None] * derivatives[:, :, None, :, :], dim=3)


def point_terms(tp: TorchProblem, points: torch.Tensor, w2d: torch.Tensor, w3d: torch.Tensor):
    """Per keypoint its data terms as a quadratic in its camera point.

    ``w2d``/``w3d`` (T, 21) are the square-root weights of :func:`.fit_torch_model.data_weights`. Returns the
    precision (T, 21, 3, 3) and gradient (T, 21, 3).
    """
    n = len(points)

    def weighted(flat: torch.Tensor) -> torch.Tensor:  # (21 T, 3) points -> (21 T, 5) residuals
        r2d, r3d = normalised(tp, flat.reshape(n, -1, 3))
        return torch.cat([r2d * w2d[..., None], r3d * w3d[..., None]], dim=-1).reshape(-1, 5)

    flat = points.reshape(-1, 3)
    jac, residual = frame_jacobian(weighted, flat), weighted(flat)  # (21 T, 5, 3), (21 T, 5)
    precision, gradient = jac.mT @ jac, (jac.mT @ residual[..., None])[..., 0]
    return precision.reshape(n, -1, 3, 3), gradient.reshape(n, -1, 3)


def _data_and_limits(tp: TorchProblem, state: TorchState):
    """Data and joint-limit terms: per-frame (T, 37, 37) blocks and (T, 37) gradients (frame, then bones)."""
    points, jac = point_jacobian(tp, state)
    w2d, w3d, _ = data_weights(tp, points)
    precision, gradient = point_terms(tp, points, w2d, w3d)
    n = len(points)
    rows = jac.reshape(n, -1, jac.shape[-1]).mT  # (T, 37, 63)
    blocks = rows @ (precision @ jac).reshape(n, -1, jac.shape[-1])
    gradients = rows @ gradient.reshape(n, -1, 1)
    x = torch.zeros(n, N_FRAME, dtype=DTYPE)
    limits = limit_residuals(tp, state.angles)
    limit_jac = frame_jacobian(lambda x: limit_residuals(tp, linearised_pose(state, x)[2]), x)  # (T, 11, 17)
    blocks[:, :N_FRAME, :N_FRAME] += limit_jac.mT @ limit_jac
    gradients[:, :N_FRAME] += limit_jac.mT @ limits[..., None]
    return blocks, gradients[..., 0]


def _smoothness(tp: TorchProblem, state: TorchState):
    """Second-difference terms of the smoothness prior.

    Returns per-frame blocks (T, 17, 17), couplings to frames +1 (T - 1, 17, 17) and +2 (T - 2, 17, 17),
    and the gradient (T, 17).
    """
    x = torch.zeros(len(state.t), N_FRAME, dtype=DTYPE)
    y = smoothed(tp, *linearised_pose(state, x)[:3])
    G = frame_jacobian(lambda x: smoothed(tp, *linearised_pose(state, x)), x)  # (T, 23, 17)
    d2 = y[2:] - 2.0 * y[1:-1] + y[:-2]  # centred on frames 1 .. T - 2
    zero = torch.zeros(2, y.shape[1], dtype=DTYPE)
    s = torch.cat([d2, zero]) - 2.0 * torch.cat([zero[:1], d2, zero[:1]]) + torch.cat([zero, d2])  # d cost / d y
    s = s if len(y) > 2 else torch.zeros_like(y)
    centre = torch.zeros(len(y) + 2, dtype=DTYPE)
    centre[2:-2] = 1.0  # centre[f + 1]: frame f is the centre of a second difference
    w0 = centre[2:] + 4.0 * centre[1:-1] + centre[:-2]
    w1, w2 = -2.0 * (centre[2:-1] + centre[1:-2]), centre[2:-2]
    Gt = G.mT
    blocks = (
        w0[:, None, None] * (Gt @ G),
        w1[:, None, None] * (Gt[:-1] @ G[1:]),
        w2[:, None, None] * (Gt[:-2] @ G[2:]),
    )
    return (*blocks, (Gt @ s[..., None])[..., 0])


def linearise(tp: TorchProblem, state: TorchState) -> tuple[BlockTridiagonal, torch.Tensor, torch.Tensor]:
    """The Gauss-Newton normal equations at ``state``, frames paired (:func:`paired`).

    Returns:
        The matrix, the gradient in the frames (ceil(T / 2), 34) and in the bones (20,).
    """
    blocks, gradients = _data_and_limits(tp, state)
    diagonal, next1, next2, smooth_gradient = _smoothness(tp, state)
    prior = prior_residuals(tp, state.log_bones)
    prior_jac = shared_jacobian(lambda b: prior_residuals(tp, b), state.log_bones)  # (21, 20)
    frame, bones = slice(0, N_FRAME), slice(N_FRAME, None)
    corner = torch.sum(blocks[:, bones, bones], dim=0) + prior_jac.mT @ prior_jac
    bones_gradient = torch.sum(gradients[:, bones], dim=0) + prior_jac.mT @ prior
    frame_gradient = gradients[:, frame] + smooth_gradient
    matrix, paired_gradient = paired(diagonal + blocks[:, frame, frame], next1, next2, frame_gradient)
    border = _padded(blocks[:, frame, bones], 2 * len(paired_gradient), 0.0).reshape(
        len(paired_gradient), 2 * N_FRAME, -1
    )
    return BlockTridiagonal(*matrix, border, corner), paired_gradient, bones_gradient


def _padded(blocks: torch.Tensor, length: int, diagonal: float) -> torch.Tensor:
    """``blocks`` (n, ...) followed by ``length - n`` blocks of zeros (``diagonal`` on a square's diagonal)."""
    fill = torch.zeros(length - len(blocks), *blocks.shape[1:], dtype=DTYPE)
    if diagonal and blocks.ndim == 3:
        fill = fill + diagonal * torch.eye(blocks.shape[1], dtype=DTYPE)
    return torch.cat([blocks, fill])


def paired(diagonal, next1, next2, gradient) -> tuple[tuple[torch.Tensor, torch.Tensor], torch.Tensor]:
    """Frames 2j and 2j + 1 as block j of 34 unknowns (an odd last frame padded with a unit block).

    The second differences couple frame f with f + 1 and f + 2 only, so the pairs are tridiagonal.
    Shapes: diagonal (T, 17, 17), next1 (T - 1, 17, 17), next2 (T - 2, 17, 17), gradient (T, 17). Returns
    the diagonal (M, 34, 34) and upper (M - 1, 34, 34) blocks and the gradient (M, 34).
    """
    total = len(diagonal) + len(diagonal) % 2
    D, E1, E2 = _padded(diagonal, total, 1.0), _padded(next1, total, 0.0), _padded(next2, total, 0.0)
    top, bottom = torch.cat([D[0::2], E1[0::2]], -1), torch.cat([E1[0::2].mT, D[1::2]], -1)
    m = total // 2 - 1
    upper_top = torch.cat([E2[0::2][:m], torch.zeros(m, N_FRAME, N_FRAME, dtype=DTYPE)], -1)
    upper_bottom = torch.cat([E1[1::2][:m], E2[1::2][:m]], -1)
    blocks = (torch.cat([top, bottom], -2), torch.cat([upper_top, upper_bottom], -2))
    return blocks, _padded(gradient, total, 0.0).reshape(total // 2, 2 * N_FRAME)

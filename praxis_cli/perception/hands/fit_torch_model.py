"""The torch fit's model and cost (:mod:`.fit_torch`): the problem as tensors, the keypoints, the residuals.

The same terms as the numpy solver (:mod:`.fit_solver`; see :mod:`.fit` for the loss): per keypoint the 2D
reprojection and the 3D point (Huber, weighted by score and trust, gated by occlusion), per frame the soft
joint limits and the smoothed quantities whose second differences are penalised, and the bone-shape and
hand-size priors. All functions take every frame at once ((T, ...) tensors, float64).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from praxis_cli.perception.hands.fit_solver import Problem, State
from praxis_cli.perception.hands.skeleton_batch import PATH
from praxis_cli.perception.hands.skeleton_torch import DTYPE, bone_directions, skew

N_FRAME = 17
"""Unknowns per frame: rotation increment (3, right-multiplied), wrist position (3), angles (11)."""


@dataclass(frozen=True)
class TorchProblem:
    """:class:`.fit_solver.Problem` as float64 tensors (same names; T frames), plus the numpy original."""

    source: Problem
    px: torch.Tensor
    pixel_weight: torch.Tensor
    points: torch.Tensor
    point_weight: torch.Tensor
    bones0: torch.Tensor
    limits: torch.Tensor
    detector_offset: torch.Tensor
    path: torch.Tensor

    @staticmethod
    def of(problem: Problem) -> TorchProblem:
        """The tensors of ``problem``."""
        t = _tensor
        return TorchProblem(
            problem, t(problem.px), t(problem.pixel_weight), t(problem.points), t(problem.point_weight),
            t(problem.bones0), t(problem.limits_rad), t(problem.detector_offset), t(PATH),
        )  # fmt: skip


@dataclass(frozen=True)
class TorchState:
    """Rotations R (T, 3, 3), positions t (T, 3) [m], angles (T, 11) [rad], log bone deviations (20,)."""

    R: torch.Tensor
    t: torch.Tensor
    angles: torch.Tensor
    log_bones: torch.Tensor

    @staticmethod
    def of(state: State) -> TorchState:
        """The tensors of a numpy ``state``."""
        return TorchState(_tensor(state.R), _tensor(state.t), _tensor(state.angles), _tensor(state.log_bones))

    def numpy(self) -> State:
        """The numpy :class:`.fit_solver.State`."""
        return State(self.R.numpy(), self.t.numpy(), self.angles.numpy(), self.log_bones.numpy())


def _tensor(values) -> torch.Tensor:
    return torch.as_tensor(np.array(values, dtype=np.float64))


# -- the model and the cost ---------------------------------------------------------------------------------
def assemble(tp: TorchProblem, directions: torch.Tensor, log_bones: torch.Tensor) -> torch.Tensor:
    """(..., 21, 3) keypoints in the wrist frame [m] from bone directions (..., 20, 3) and log bones (20,).

    The joints (sums of bone vectors along each chain) plus the detector's offsets.
    """
    vectors = (tp.bones0 * torch.exp(log_bones))[:, None] * directions
    return torch.einsum("nb,...bk->...nk", tp.path, vectors) + tp.detector_offset  # one matrix product


def local_keypoints(tp: TorchProblem, angles: torch.Tensor, log_bones: torch.Tensor) -> torch.Tensor:
    """(..., 21, 3) keypoints as the detector sees them (joints + detector offset), wrist frame [m]."""
    return assemble(tp, bone_directions(angles, left=tp.source.left), log_bones)


def linearised_pose(state: TorchState, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """Rotations ``R (I + skew(x[:, :3]))``, positions and angles moved by increments x (T, 17).

    Exact to first order in x (all a Jacobian at x = 0 needs; the steps themselves use the exponential).
    """
    rotation = state.R @ (torch.eye(3, dtype=DTYPE) + skew(x[:, :3]))
    return rotation, state.t + x[:, 3:6], state.angles + x[:, 6:]


def keypoints(tp: TorchProblem, state: TorchState) -> torch.Tensor:
    """(T, 21, 3) camera-frame keypoints [m]."""
    return local_keypoints(tp, state.angles, state.log_bones) @ state.R.mT + state.t[:, None]


def normalised(tp: TorchProblem, points: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Normalised 2D (T, 21, 2) and 3D (T, 21, 3) residuals of the camera points (T, 21, 3) [m]."""
    fx, fy, cx, cy = tp.source.intrinsics
    z = torch.clamp(points[..., 2], min=0.01)
    proj = torch.stack([fx * points[..., 0] / z + cx, fy * points[..., 1] / z + cy], dim=-1)
    return (proj - tp.px) / tp.source.pixel_sigma_px, (points - tp.points) / tp.source.depth_sigma_m


def _huber(e2: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Huber cost and IRLS weight of squared normalised residual norms."""
    e = torch.sqrt(e2)
    return torch.where(e < 1.0, 0.5 * e2, e - 0.5), torch.where(e < 1.0, 1.0, 1.0 / torch.clamp(e, min=1e-12))


def data_weights(tp: TorchProblem, points: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, float]:
    """Square-root weights (T, 21) of the 2D and 3D residuals (score, trust, gate, Huber) and the data cost."""
    p = tp.source
    behind = (points[..., 2] - tp.points[..., 2] - p.occlusion_margin_m) * (tp.point_weight > 0)
    seen = 1.0 / (1.0 + (torch.clamp(behind, min=0.0) / p.occlusion_scale_m) ** 2)
    r2d, r3d = normalised(tp, points)
    (cost2d, irls2d), (cost3d, irls3d) = _huber(torch.sum(r2d * r2d, -1)), _huber(torch.sum(r3d * r3d, -1))
    w2d, w3d = tp.pixel_weight * (0.2 + 0.8 * seen), tp.point_weight * seen
    cost = float(torch.sum(w2d * cost2d) + torch.sum(w3d * cost3d))
    return torch.sqrt(w2d * irls2d), torch.sqrt(w3d * irls3d), cost


def smoothed(tp: TorchProblem, R: torch.Tensor, t: torch.Tensor, angles: torch.Tensor) -> torch.Tensor:
    """(..., 23) the second-differenced quantities over their sigmas: position, angles, rotation matrix."""
    s_pos, s_rot, s_ang = tp.source.smooth_sigma
    return torch.cat([t / s_pos, angles / s_ang, R.flatten(-2) / s_rot], dim=-1)


def limit_residuals(tp: TorchProblem, angles: torch.Tensor) -> torch.Tensor:
    """(..., 11) how far the angles lie outside the soft limits, over the limits' scale."""
    excess = torch.clamp(angles - tp.limits[:, 1], min=0.0) - torch.clamp(tp.limits[:, 0] - angles, min=0.0)
    return excess / tp.source.limit_sigma_rad


def prior_residuals(tp: TorchProblem, log_bones: torch.Tensor) -> torch.Tensor:
    """(21,) bone-shape (20) and hand-size (1) prior residuals, counted over the detected frames."""
    p = tp.source
    mean = torch.mean(log_bones)
    shape, size = (log_bones - mean) / p.bone_sigma, (p.log_size0 + mean)[None] / p.size_sigma
    return np.sqrt(p.prior_frames) * torch.cat([shape, size])


def cost(tp: TorchProblem, state: TorchState) -> float:
    """The total cost of ``state`` (data + smoothness + priors)."""
    _, _, data = data_weights(tp, keypoints(tp, state))
    y = smoothed(tp, state.R, state.t, state.angles)
    d2 = y[2:] - 2.0 * y[1:-1] + y[:-2]
    limits, prior = limit_residuals(tp, state.angles), prior_residuals(tp, state.log_bones)
    return data + 0.5 * float(torch.sum(d2 * d2) + torch.sum(limits * limits) + torch.sum(prior * prior))

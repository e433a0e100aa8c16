"""The temporal hand-model fit over a whole clip at once (batched, CPU).

One person's bone lengths plus per-frame wrist SE(3) and finger angles of the articulated 21-joint hand
(:mod:`.skeleton_torch`).

Loss (all terms robust or quadratic, summed over the clip):
- 2D reprojection of the 21 keypoints (Huber, scale ``pixel_sigma_px``), weighted by detection score;
- the lifted 3D points (Huber, scale ``depth_sigma_m``), weighted by the lift's trust in each point;
- temporal smoothness: second differences of wrist position, rotation matrix and finger angles;
- priors: bone lengths near the reference proportions times one free scale; soft human joint limits.

Variables: log bone-length deviations (20,) and a log scale, per frame a rotation increment (axis-angle) on
a closed-form initial wrist rotation, the wrist position and the 11 angles. Adam, a fixed number of
iterations, deterministic (seeded, deterministic algorithms, fixed thread count); float32 (twice as fast,
same accuracy at these scales).
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np

from praxis_cli.geometry import Side
from praxis_cli.perception.hands.retarget import hand_angles_from_landmarks
from praxis_cli.perception.hands.skeleton import (
    N_ANGLES,
    N_LANDMARKS,
    REFERENCE_BONES_M,
    REFERENCE_HAND_LENGTH_M,
    bone_lengths,
    landmarks_in_hand,
)
from praxis_cli.perception.hands.track import FitOptions, HandObservation
from praxis_cli.recording import Intrinsics

ANGLE_LIMITS_DEG = np.array(
    [(-10, 100), (-15, 80), (-15, 90)] + [(-25, 100), (-5, 115)] * 4, dtype=np.float64
)
"""(11, 2) soft human limits [deg] of the fitted angles, CONVENTIONS order."""
PIXEL_WEIGHT = np.array([0.3, 0.3] + [1.0] * 19)
"""(21,) trust in the detector's pixel of each landmark: its wrist and thumb CMC are not joint centres."""
PRIOR_HAND_LENGTH_M = 0.18
"""Adult wrist-to-fingertip length: ANSUR II means 0.189 m (men) and 0.172 m (women)."""
HAND_SIZE_LOG_SIGMA = 0.06
"""Spread of adult hand length (about 6 %), as strong per frame as the data: MediaPipe's keypoints of a
hand seen edge-on crowd together and would shrink the hand."""
OCCLUSION_MARGIN_M = 0.012
OCCLUSION_SCALE_M = 0.010
LEARNING_RATE = 1.0
_PALM = (0, 1, 5, 9, 13, 17)
_DEFAULT_ANGLE_DEG = 15.0
_HAND_LENGTH_RANGE_M = (0.14, 0.23)
_INIT_INLIER_M = 0.015
_INIT_MAX_JUMP_DEG = 30.0
_STEP = {"t": 0.003, "omega": 0.03, "angles": 0.05, "bones": 0.02}  # [m], [rad], [rad], log


@dataclass(frozen=True)
class ClipObservations:
    """One side's observations stacked over the T frames of a clip (zero weight where not seen).

    Attributes:
        landmarks_px: (T, 21, 2) [px].
        pixel_weight: (T, 21) 0..1.
        points_camera: (T, 21, 3) lifted points [m] (0 where unknown).
        point_weight: (T, 21) 0..1.
        score: (T,) detection score (0 where not detected).
        depth_agreement: (T,) 0..1.
        detected: (T,) bool.
    """

    landmarks_px: np.ndarray
    pixel_weight: np.ndarray
    points_camera: np.ndarray
    point_weight: np.ndarray
    score: np.ndarray
    depth_agreement: np.ndarray
    detected: np.ndarray

    @staticmethod
    def stack(observations: Sequence[HandObservation | None]) -> ClipObservations:
        """Stack per-frame observations (None = not seen)."""
        n = len(observations)
        px, wpx = np.zeros((n, N_LANDMARKS, 2)), np.zeros((n, N_LANDMARKS))
        pts, wpts = np.zeros((n, N_LANDMARKS, 3)), np.zeros((n, N_LANDMARKS))
        score, agreement = np.zeros(n), np.zeros(n)
        for i, o in enumerate(observations):
            if o is None:
                continue
            px[i], wpx[i], score[i], agreement[i] = o.landmarks_px, o.score, o.score, o.depth_agreement
            finite = np.all(np.isfinite(o.points_camera), axis=1)
            pts[i][finite] = o.points_camera[finite]
            wpts[i] = np.where(finite, o.point_weight, 0.0)
        return ClipObservations(px, wpx, pts, wpts, score, agreement, score > 0)


@dataclass(frozen=True)
class FitResult:
    """The fitted hand over the clip.

    Attributes:
        T_camera_wrist: (T, 4, 4) wrist poses in the camera optical frame [m].
        landmarks_camera: (T, 21, 3) model landmarks [m].
        angles_deg: (T, 11) [deg].
        bone_lengths_m: (20,) [m].
        pixel_residual_px: (T,) mean 2D keypoint residual [px] (NaN where not detected).
    """

    T_camera_wrist: np.ndarray
    landmarks_camera: np.ndarray
    angles_deg: np.ndarray
    bone_lengths_m: np.ndarray
    pixel_residual_px: np.ndarray


# -- initialisation (numpy) ---------------------------------------------------------------------------------
def _initial_hand_length(obs: ClipObservations) -> float:
    both = (obs.point_weight[:, 0] >= 1.0) & (obs.point_weight[:, 9] >= 1.0)
    if not np.any(both):
        return 0.185
    palm = np.median(np.linalg.norm(obs.points_camera[both, 9] - obs.points_camera[both, 0], axis=1))
    length = palm / REFERENCE_BONES_M[8] * REFERENCE_HAND_LENGTH_M
    return float(np.clip(length, *_HAND_LENGTH_RANGE_M))


def _kabsch(model: np.ndarray, target: np.ndarray, weight: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Batched weighted rigid fit: R (T, 3, 3), t (T, 3) with R model + t ~ target.

    Shapes: model (N, 3), target (T, N, 3), weight (T, N).
    """
    w = weight / np.maximum(weight.sum(axis=1, keepdims=True), 1e-12)
    mu_m, mu_t = w @ model, np.einsum("tn,tnk->tk", w, target)
    cov = np.einsum("tn,tni,tnj->tij", w, target - mu_t[:, None], model[None] - mu_m[:, None])
    return _proper(cov), mu_t - np.einsum("tij,tj->ti", _proper(cov), mu_m)


def _proper(matrices: np.ndarray) -> np.ndarray:
    """(T, 3, 3) nearest rotations (SVD projection onto SO(3)) of (T, 3, 3) matrices."""
    u, _, vt = np.linalg.svd(matrices)
    d = np.ones((len(matrices), 3))
    d[:, 2] = np.sign(np.linalg.det(u @ vt))
    return (u * d[:, None, :]) @ vt


def _fill(values: np.ndarray, known: np.ndarray, *, nearest: bool = False) -> np.ndarray:
    """Fill unknown frames of (T, ...) values: linear interpolation (or nearest known frame), held at ends."""
    if np.all(known) or not np.any(known):
        return values
    frames, idx = np.arange(len(values)), np.flatnonzero(known)
    if nearest:
        pick = idx[np.clip(np.searchsorted(idx, frames), 0, len(idx) - 1)]
        left = idx[np.clip(np.searchsorted(idx, frames) - 1, 0, len(idx) - 1)]
        pick = np.where(np.abs(frames - left) < np.abs(frames - pick), left, pick)
        return values[pick]
    flat = values.reshape(len(values), -1)
    filled = np.stack([np.interp(frames, idx, flat[idx, k]) for k in range(flat.shape[1])], axis=1)
    return filled.reshape(values.shape)


def _robust_kabsch(model: np.ndarray, target: np.ndarray, weight: np.ndarray) -> tuple[np.ndarray, ...]:
    """:func:`_kabsch` refitted without points off by more than ``_INIT_INLIER_M``; plus RMS residuals [m]."""
    keep = weight
    for _ in range(3):
        rotation, translation = _kabsch(model, target, keep)
        residual = np.linalg.norm(
            np.einsum("tij,nj->tni", rotation, model) + translation[:, None] - target, axis=2
        )
        residual = np.where(weight > 0, residual, np.inf)
        fourth = np.sort(residual, axis=1)[:, 3:4]
        keep = np.where((residual < _INIT_INLIER_M) | (residual <= fourth), weight, 0.0)
    used = keep > 0
    rms = np.sqrt(np.sum(np.where(used, residual, 0.0) ** 2, axis=1) / np.maximum(used.sum(axis=1), 1))
    return rotation, translation, rms


def _windowed(values: np.ndarray, known: np.ndarray, reduce, half_window: int) -> np.ndarray:
    """``reduce`` (over axis 1) of each known frame's +-``half_window`` known neighbours, (T, ...)."""
    idx = np.flatnonzero(known)
    out = values.copy()
    if len(idx) == 0:
        return out
    padded = np.pad(values[idx], [(half_window, half_window)] + [(0, 0)] * (values.ndim - 1), mode="edge")
    windows = np.lib.stride_tricks.sliding_window_view(padded, 2 * half_window + 1, axis=0)
    out[idx] = reduce(np.moveaxis(windows, -1, 1), axis=1)
    return out


def _consistent_rotations(rotations: np.ndarray, known: np.ndarray) -> np.ndarray:
    """Known frames whose rotation is within ``_INIT_MAX_JUMP_DEG`` of their neighbours' chordal mean."""
    mean = _windowed(rotations, known, np.mean, 3)
    mean[known] = _proper(mean[known])
    cos = (np.trace(np.swapaxes(mean, 1, 2) @ rotations, axis1=1, axis2=2) - 1.0) / 2.0
    return known & (cos > np.cos(np.deg2rad(_INIT_MAX_JUMP_DEG)))


def initial_state(obs: ClipObservations, side: Side, bones: np.ndarray) -> tuple[np.ndarray, ...]:
    """Closed-form per-frame start: wrist rotations (T, 3, 3), positions (T, 3) [m], angles (T, 11) [deg]."""
    n, palm = len(obs.score), list(_PALM)
    model_palm = landmarks_in_hand(bones, np.zeros(N_ANGLES), left=side is Side.LEFT)[palm]
    rotations, positions = np.tile(np.eye(3), (n, 1, 1)), np.tile([0.0, 0.0, 0.5], (n, 1))
    known = np.sum(obs.point_weight[:, palm] > 0, axis=1) >= 4
    if np.any(known):
        R, t, rms = _robust_kabsch(
            model_palm, obs.points_camera[known][:, palm], obs.point_weight[known][:, palm]
        )
        rotations[known], positions[known] = R, t
        known[known] = rms < _INIT_INLIER_M
    known = _consistent_rotations(rotations, known)
    angles = np.full((n, N_ANGLES), _DEFAULT_ANGLE_DEG)
    full = known & np.all(obs.point_weight > 0, axis=1)
    if np.any(full):
        angles[full] = hand_angles_from_landmarks(obs.points_camera[full], side)
    angles = np.clip(
        _fill(_windowed(angles, full, np.median, 2), full), ANGLE_LIMITS_DEG[:, 0], ANGLE_LIMITS_DEG[:, 1]
    )
    positions = _fill(_windowed(positions, known, np.median, 2), known)
    return _fill(rotations, known, nearest=True), positions, angles


# -- the fit (torch) ----------------------------------------------------------------------------------------
@contextlib.contextmanager
def _torch_settings(threads: int, seed: int) -> Iterator[None]:
    import torch

    previous = (torch.get_num_threads(), torch.are_deterministic_algorithms_enabled())
    torch.set_num_threads(threads)
    torch.use_deterministic_algorithms(True)
    torch.manual_seed(seed)
    try:
        yield
    finally:
        torch.set_num_threads(previous[0])
        torch.use_deterministic_algorithms(previous[1])


def _huber(r2):
    import torch

    r = torch.sqrt(r2 + 1e-12)
    return torch.where(r < 1.0, 0.5 * r2, r - 0.5)


def _second_difference_cost(x, sigma: float):
    import torch

    if x.shape[0] < 3:
        return torch.zeros((), dtype=x.dtype)
    d2 = x[2:] - 2.0 * x[1:-1] + x[:-2]
    return 0.5 * torch.sum(d2 * d2) / sigma**2


class _Problem:
    """Tensors and the loss of one fit; ``variables`` are what Adam moves."""

    def __init__(
        self, obs: ClipObservations, intrinsics: Intrinsics, side: Side, options: FitOptions, dt_s: float
    ) -> None:
        import torch

        self.torch, self.side, self.options, self.intrinsics = torch, side, options, intrinsics
        dtype = torch.float32
        self.px = torch.tensor(obs.landmarks_px, dtype=dtype)
        self.wpx = torch.tensor(obs.pixel_weight, dtype=dtype)
        self.pts = torch.tensor(obs.points_camera, dtype=dtype)
        self.wpts = torch.tensor(obs.point_weight, dtype=dtype)
        self.time_scale = (dt_s * 30.0) ** 2  # smoothness sigmas are per frame at 30 fps
        self.limits = torch.tensor(np.deg2rad(ANGLE_LIMITS_DEG), dtype=dtype)
        self.landmark_weight = torch.tensor(PIXEL_WEIGHT, dtype=dtype)
        self.detected_frames = float(np.sum(obs.detected))

    def start(self, bones0: np.ndarray, R0: np.ndarray, t0: np.ndarray, angles0_deg: np.ndarray) -> None:
        torch = self.torch
        dtype = torch.float32
        self.bones0, self.R0 = torch.tensor(bones0, dtype=dtype), torch.tensor(R0, dtype=dtype)
        self.log_size0 = float(np.log(bones0[8] / REFERENCE_BONES_M[8] * REFERENCE_HAND_LENGTH_M / PRIOR_HAND_LENGTH_M))
        # Optimised variables are scaled so that a unit step moves the landmarks by about one noise sigma.
        self.t0, self.angles0 = (
            torch.tensor(t0, dtype=dtype),
            torch.tensor(np.deg2rad(angles0_deg), dtype=dtype),
        )
        self.x_scale = torch.zeros(1, dtype=dtype, requires_grad=True)
        self.x_bones = torch.zeros(len(bones0), dtype=dtype, requires_grad=True)
        self.x_omega = torch.zeros(len(t0), 3, dtype=dtype, requires_grad=True)
        self.x_t = torch.zeros(len(t0), 3, dtype=dtype, requires_grad=True)
        self.x_angles = torch.zeros(len(t0), N_ANGLES, dtype=dtype, requires_grad=True)

    def state(self):
        from praxis_cli.perception.hands.skeleton_torch import landmarks_in_camera, rotation_from_axis_angle

        log_bones = _STEP["bones"] * (self.x_bones - self.x_bones.mean())  # the size is x_scale's alone
        bones = self.bones0 * self.torch.exp(_STEP["bones"] * self.x_scale + log_bones)
        R = self.R0 @ rotation_from_axis_angle(_STEP["omega"] * self.x_omega)
        t = self.t0 + _STEP["t"] * self.x_t
        angles = self.angles0 + _STEP["angles"] * self.x_angles
        points = landmarks_in_camera(R, t, bones, angles, left=self.side is Side.LEFT)
        return log_bones, R, t, angles, points

    def loss(self):
        from praxis_cli.perception.hands.skeleton_torch import project

        torch, o, k = self.torch, self.options, self.intrinsics
        log_bones, R, t, angles, points = self.state()
        e2d = (
            torch.sum((project(points, k.fx, k.fy, k.cx, k.cy) - self.px) ** 2, dim=-1) / o.pixel_sigma_px**2
        )
        e3d = torch.sum((points - self.pts) ** 2, dim=-1) / o.depth_sigma_m**2
        visible = self._visibility(points)
        data = torch.sum(self.wpx * self.landmark_weight * (0.2 + 0.8 * visible) * _huber(e2d))
        data = data + torch.sum(self.wpts * self.landmark_weight * visible * _huber(e3d))
        s = self.time_scale
        smooth = (
            _second_difference_cost(t, o.accel_sigma_m * s)
            + _second_difference_cost(R.reshape(-1, 9), o.rotation_sigma * s)
            + _second_difference_cost(angles, o.angle_sigma_rad * s)
        )
        prior = 0.5 * self.detected_frames * torch.sum(log_bones**2) / o.bone_sigma**2
        log_size = self.log_size0 + _STEP["bones"] * self.x_scale
        prior = prior + 0.5 * self.detected_frames * torch.sum(log_size**2) / HAND_SIZE_LOG_SIGMA**2
        over = torch.relu(angles - self.limits[:, 1]) + torch.relu(self.limits[:, 0] - angles)
        limits = 0.5 * torch.sum(over**2) / (0.2 * o.angle_sigma_rad) ** 2
        return data + smooth + prior + limits

    def _visibility(self, points):
        """(T, 21) 0..1, detached: ~0 where the model joint lies far behind the measured surface.

        Such a landmark is hidden behind something nearer (another finger, an object): its depth belongs to
        the occluder and the detector's pixel is a guess, so both terms are gated down.
        """
        behind = (points.detach()[..., 2] - self.pts[..., 2] - OCCLUSION_MARGIN_M) * (self.wpts > 0)
        return 1.0 / (1.0 + (self.torch.relu(behind) / OCCLUSION_SCALE_M) ** 2)

    def optimise(self) -> None:
        adam = self.torch.optim.Adam(
            [self.x_t, self.x_omega, self.x_angles, self.x_scale, self.x_bones], lr=LEARNING_RATE
        )
        schedule = self.torch.optim.lr_scheduler.CosineAnnealingLR(
            adam, T_max=max(self.options.iterations, 1)
        )
        for _ in range(self.options.iterations):
            adam.zero_grad(set_to_none=True)
            self.loss().backward()
            adam.step()
            schedule.step()


def fit_hand(
    obs: ClipObservations,
    intrinsics: Intrinsics,
    side: Side,
    options: FitOptions,
    *,
    dt_s: float,
    seed: int = 0,
) -> FitResult:
    """Fit the articulated hand to one side's observations over a clip.

    Args:
        obs: The side's stacked observations (T frames).
        intrinsics: Color intrinsics (pinhole; distortion ignored).
        side: Which hand (fixes the mirror image).
        options: Fit settings.
        dt_s: Mean frame period [s] (scales the smoothness prior).
        seed: Torch seed.

    Returns:
        The fitted poses, landmarks, angles, bone lengths and per-frame 2D residuals.
    """
    import torch

    with _torch_settings(options.threads, seed):
        bones0 = bone_lengths(_initial_hand_length(obs))
        R0, t0, angles0 = initial_state(obs, side, bones0)
        problem = _Problem(obs, intrinsics, side, options, dt_s)
        problem.start(bones0, R0, t0, angles0)
        problem.optimise()
        with torch.no_grad():
            log_bones, R, t, angles, points = problem.state()
            bones = problem.bones0 * torch.exp(_STEP["bones"] * problem.x_scale + log_bones)
    return _result(
        obs, intrinsics, bones.numpy(), R.numpy(), t.numpy(), points.numpy(), np.rad2deg(angles.numpy())
    )


def _result(obs, intrinsics, bones, R, t, points, angles) -> FitResult:
    poses = np.tile(np.eye(4), (len(t), 1, 1))
    poses[:, :3, :3], poses[:, :3, 3] = R, t
    z = np.maximum(points[..., 2], 0.01)
    proj = np.stack(
        [
            intrinsics.fx * points[..., 0] / z + intrinsics.cx,
            intrinsics.fy * points[..., 1] / z + intrinsics.cy,
        ],
        axis=-1,
    )
    residual = np.linalg.norm(proj - obs.landmarks_px, axis=-1)
    per_frame = np.where(
        obs.detected,
        np.sum(residual * obs.pixel_weight, axis=1) / np.maximum(np.sum(obs.pixel_weight, axis=1), 1e-9),
        np.nan,
    )
    return FitResult(poses, points, angles, bones, per_frame)

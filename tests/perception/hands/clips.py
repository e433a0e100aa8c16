"""Synthetic hand clips generated from the skeleton (no rendering): truth plus noisy 2D and lifted 3D."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from praxis_cli.geometry import SO3, Side
from praxis_cli.perception.hands import fit, fit_solver
from praxis_cli.perception.hands.skeleton import bone_lengths, landmarks_in_frame
from praxis_cli.perception.hands.track import FitOptions, HandObservation
from praxis_cli.recording import Intrinsics

INTRINSICS = Intrinsics(640, 480, 605.0, 605.0, 320.0, 240.0)


@dataclass(frozen=True)
class Clip:
    side: Side
    dt_s: float
    T_camera_wrist: np.ndarray  # (T, 4, 4)
    angles_deg: np.ndarray  # (T, 11)
    bones_m: np.ndarray  # (20,)
    landmarks_camera: np.ndarray  # (T, 21, 3)
    observations: list[HandObservation | None]


def project(points: np.ndarray, k: Intrinsics = INTRINSICS) -> np.ndarray:
    return np.stack(
        [k.fx * points[..., 0] / points[..., 2] + k.cx, k.fy * points[..., 1] / points[..., 2] + k.cy], -1
    )


EDGE_ON_RPY = (np.pi / 2, 0.0, -np.pi / 2)  # fingers up, the across-palm axis along the view ray
FACE_ON_RPY = (0.0, 0.0, -np.pi / 2)  # fingers up, the back of the hand toward the camera


def trajectory(
    n: int, side: Side, seed: int, dt_s: float = 1 / 30, view_rpy: tuple[float, float, float] = EDGE_ON_RPY
) -> tuple[np.ndarray, np.ndarray]:
    """Smooth wrist poses (n, 4, 4) in the camera frame and angles (n, 11) [deg], about ``view_rpy``."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) * dt_s
    x0 = np.array([0.08 if side is Side.RIGHT else -0.08, 0.08, 0.48])
    base = SO3.from_rpy(*rng.uniform(-0.4, 0.4, 3)) @ SO3.from_rpy(*view_rpy)
    poses = np.tile(np.eye(4), (n, 1, 1))
    freq, phase = rng.uniform(0.2, 0.6, (2, 3)), rng.uniform(0, 2 * np.pi, (2, 3))
    for i, ti in enumerate(t):
        wobble = SO3.exp(0.4 * np.sin(2 * np.pi * freq[0] * ti + phase[0]))
        poses[i, :3, :3] = (base @ wobble).as_matrix()
        poses[i, :3, 3] = x0 + 0.07 * np.sin(2 * np.pi * freq[1] * ti + phase[1])
    f, p = rng.uniform(0.2, 0.7, 11), rng.uniform(0, 2 * np.pi, 11)
    angles = 35.0 + 30.0 * np.sin(2 * np.pi * f * t[:, None] + p)
    return poses, angles


def make_clip(
    n: int = 90,
    side: Side = Side.RIGHT,
    seed: int = 0,
    *,
    pixel_noise_px: float = 1.5,
    depth_noise_m: float = 0.004,
    outlier_rate: float = 0.05,
    missing_rate: float = 0.05,
    gap: tuple[int, int] | None = None,
    hand_length_m: float = 0.175,
    view_rpy: tuple[float, float, float] = EDGE_ON_RPY,
) -> Clip:
    rng = np.random.default_rng(seed + 100)
    poses, angles = trajectory(n, side, seed, view_rpy=view_rpy)
    bones = bone_lengths(hand_length_m)
    left = side is Side.LEFT
    truth = np.stack([landmarks_in_frame(T, bones, a, left=left) for T, a in zip(poses, angles, strict=True)])
    px = project(truth) + rng.normal(0.0, pixel_noise_px, (n, 21, 2))
    points = truth + rng.normal(0.0, depth_noise_m, (n, 21, 1)) * truth / truth[..., 2:3]
    outliers = rng.random((n, 21)) < outlier_rate
    points[outliers] += (
        rng.choice([-1, 1], (outliers.sum(), 1))
        * rng.uniform(0.03, 0.1, (outliers.sum(), 1))
        * truth[outliers]
        / truth[outliers][:, 2:3]
    )
    weight = (rng.random((n, 21)) >= missing_rate).astype(float)
    points[weight == 0] = np.nan
    observations: list[HandObservation | None] = []
    for i in range(n):
        if gap is not None and gap[0] <= i < gap[1]:
            observations.append(None)
            continue
        observations.append(HandObservation(i, side, 0.95, px[i], points[i], weight[i], 0.95))
    return Clip(side, 1 / 30, poses, angles, bones, truth, observations)


def rotation_error_deg(R_a: np.ndarray, R_b: np.ndarray) -> np.ndarray:
    """(T,) geodesic angle [deg] between (T, 3, 3) rotations."""
    cos = (np.trace(np.swapaxes(R_a, -1, -2) @ R_b, axis1=-2, axis2=-1) - 1.0) / 2.0
    return np.rad2deg(np.arccos(np.clip(cos, -1.0, 1.0)))


def problem_and_state(n: int, side: Side = Side.LEFT, *, occlusion: bool = False):
    """A fit problem on an ``n``-frame synthetic clip and a perturbed start state (seeded), for solver tests."""
    clip = make_clip(n, side, seed=2, outlier_rate=0.0)
    obs = fit.ClipObservations.stack(clip.observations)
    bones0 = bone_lengths(0.18)
    problem = fit.build_problem(obs, INTRINSICS, side, FitOptions(detector_offsets=True), bones0, 1 / 30)
    if not occlusion:  # the gate is held fixed in a linearisation: switch it off to compare derivatives
        problem = dataclasses.replace(problem, occlusion_margin_m=10.0)
    R0, t0, a0 = fit.initial_state(obs, side, bones0)
    rng = np.random.default_rng(0)
    state = fit_solver.State(
        R0, t0 + 0.003 * rng.normal(size=t0.shape), np.deg2rad(a0) + 0.05 * rng.normal(size=a0.shape),
        0.02 * rng.normal(size=20),
    )  # fmt: skip
    return problem, state, rng

"""Lift 2D hand landmarks to 3D with the aligned depth image (numpy only).

Per landmark: the median of the valid depths in a small patch around its pixel, pushed back by the typical
half-thickness of the hand there (depth sees the skin, the landmark is the joint centre), back-projected
through the pinhole. Depths that disagree with the hand's shape are rejected: MediaPipe's world landmarks give
the hand's relative 3D shape, a robust similarity fit aligns it to the lifted points, and points far from it
are outliers. Rejected or missing depths (holes, fingertips over the background) are bridged with the
aligned shape's depth at the landmark's pixel, at a lower weight.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from praxis_cli.recording import Intrinsics

# Joint centre behind the visible skin [m], by landmark: wrist, thumb CMC..tip, then MCP/PIP/DIP/tip x 4.
# About half the thickness there (wrist about 40 mm, fingers 17-22 mm), plus a few mm because the hand is
# mostly seen at a slant (the ray meets the skin before the joint's nearest surface point) and the patch
# median reads the nearer skin. Checked on rendered demos (median of truth minus depth at the true pixel).
SURFACE_OFFSET_M = np.array(
    [0.020, 0.013, 0.013, 0.013, 0.013] + [0.013, 0.013, 0.012, 0.011] * 4, dtype=np.float64
)
INLIER_TOLERANCE_M = 0.02
BRIDGED_WEIGHT = 0.5
MIN_SHAPE_POINTS = 6
_HAND_DEPTH_SPAN_M = 0.12  # a hand's landmarks lie within this of their median depth


@dataclass(frozen=True)
class LiftResult:
    """Lifted landmarks of one hand in one frame.

    Attributes:
        points_camera: (21, 3) camera optical frame points [m]; NaN where nothing could be estimated.
        weight: (21,) 1 = measured and consistent, ``BRIDGED_WEIGHT`` = bridged from the shape, 0 = unknown.
        agreement: Share of the 21 landmarks whose measured depth agreed with the shape, 0..1.
    """

    points_camera: np.ndarray
    weight: np.ndarray
    agreement: float


def back_project(pixels: np.ndarray, depth_m: np.ndarray, intrinsics: Intrinsics) -> np.ndarray:
    """(..., 3) camera-frame points [m] of (..., 2) pixels [px] at optical-axis depths (...,) [m]."""
    u, v = pixels[..., 0], pixels[..., 1]
    return np.stack(
        [
            (u - intrinsics.cx) / intrinsics.fx * depth_m,
            (v - intrinsics.cy) / intrinsics.fy * depth_m,
            depth_m,
        ],
        axis=-1,
    )


def patch_depths(depth_mm: np.ndarray, pixels: np.ndarray, radius: int) -> np.ndarray:
    """(N,) median valid depth [m] in the (2 r + 1)^2 patch around each of (N, 2) pixels; NaN if < 3 valid."""
    height, width = depth_mm.shape
    offsets = np.arange(-radius, radius + 1)
    centre = np.rint(pixels).astype(np.int64)
    us = np.clip(centre[:, 0, None, None] + offsets[None, None, :], 0, width - 1)
    vs = np.clip(centre[:, 1, None, None] + offsets[None, :, None], 0, height - 1)
    values = depth_mm[vs, us].reshape(len(pixels), -1).astype(np.float64)
    inside = (centre[:, 0] >= 0) & (centre[:, 0] < width) & (centre[:, 1] >= 0) & (centre[:, 1] < height)
    values[values <= 0] = np.nan
    enough = (np.sum(np.isfinite(values), axis=1) >= 3) & inside
    out = np.full(len(pixels), np.nan)
    if np.any(enough):
        out[enough] = np.nanmedian(values[enough], axis=1) * 1e-3
    return out


def similarity_fit(src: np.ndarray, dst: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """Scale s, rotation R (3, 3) and translation t (3,) minimising |s R src + t - dst| (Umeyama 1991)."""
    mu_s, mu_t = src.mean(axis=0), dst.mean(axis=0)
    a, b = src - mu_s, dst - mu_t
    u, sing, vt = np.linalg.svd(b.T @ a)
    d = np.diag([1.0, 1.0, np.sign(np.linalg.det(u @ vt))])
    rotation = u @ d @ vt
    scale = float(np.clip(np.trace(np.diag(sing) @ d) / max(np.sum(a * a), 1e-12), 0.7, 1.4))
    return scale, rotation, mu_t - scale * rotation @ mu_s


def _shape_inliers(
    points: np.ndarray, shape: np.ndarray, usable: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Inlier mask (21,) and the aligned shape (21, 3), refitting on the inliers a few times."""
    inliers, aligned = usable.copy(), np.full_like(points, np.nan)
    for _ in range(3):
        if np.sum(inliers) < MIN_SHAPE_POINTS:
            return np.zeros_like(usable), aligned
        scale, rotation, translation = similarity_fit(shape[inliers], points[inliers])
        aligned = scale * shape @ rotation.T + translation
        residual = np.linalg.norm(points - aligned, axis=1)
        tolerance = max(INLIER_TOLERANCE_M, 2.5 * float(np.median(residual[inliers])))
        inliers = usable & (residual < tolerance)
    return inliers, aligned


def lift_landmarks(
    landmarks_px: np.ndarray,
    depth_mm: np.ndarray,
    intrinsics: Intrinsics,
    world_landmarks_m: np.ndarray | None = None,
    patch_radius_px: int = 2,
) -> LiftResult:
    """Lift one hand's 21 landmarks with the aligned depth image.

    Args:
        landmarks_px: (21, 2) landmark pixels [px].
        depth_mm: (H, W) uint16 depth aligned to color [mm] (0 = no measurement).
        intrinsics: Color intrinsics.
        world_landmarks_m: (21, 3) MediaPipe world landmarks (the hand's metric shape, any frame) [m], or
            None: then only depths far from the hand's median depth are rejected and nothing is bridged.
        patch_radius_px: Patch half size [px].

    Returns:
        The lifted points, their weights and the depth agreement.
    """
    pixels = np.asarray(landmarks_px, dtype=np.float64)
    depth = patch_depths(np.asarray(depth_mm), pixels, patch_radius_px) + SURFACE_OFFSET_M
    points = back_project(pixels, depth, intrinsics)
    usable = np.isfinite(depth)
    if np.any(usable):
        usable &= np.abs(depth - np.nanmedian(depth)) < _HAND_DEPTH_SPAN_M
    if world_landmarks_m is None:
        return _without_shape(points, usable)
    inliers, aligned = _shape_inliers(points, np.asarray(world_landmarks_m, dtype=np.float64), usable)
    if not np.any(inliers):
        return _without_shape(points, usable)
    bridged = ~inliers & np.all(np.isfinite(aligned), axis=1)
    points[bridged] = back_project(pixels[bridged], aligned[bridged, 2], intrinsics)
    points[~inliers & ~bridged] = np.nan
    weight = np.where(inliers, 1.0, np.where(bridged, BRIDGED_WEIGHT, 0.0))
    return LiftResult(points, weight, float(np.mean(inliers)))


def _without_shape(points: np.ndarray, usable: np.ndarray) -> LiftResult:
    points = points.copy()
    points[~usable] = np.nan
    return LiftResult(points, usable.astype(np.float64), float(np.mean(usable)))

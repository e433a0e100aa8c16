"""Metric depth to a D435-like 16UC1 image, with an optional D435-like noise model (numpy only).

Noise model (``d435_noise``): the D435's depth RMS error grows with the square of the range; Intel's
datasheet gives <= 2 % RMS at 2 m (Intel RealSense D400 Series Product Family Datasheet, rev. 0.x,
"Depth RMS error"), so sigma(z) = 0.01 [1/m] * z^2 (2 mm at 0.45 m, 40 mm at 2 m). Stereo matching also
fails at depth discontinuities: pixels whose 4-neighbourhood spans more than 4 % of their range become
holes with probability 0.6, and 0.2 % of all pixels drop out. Below the minimum range (0.17 m at 640x480)
and beyond 6 m there is no data (0). Every random draw comes from the caller's seeded Generator.
"""

from __future__ import annotations

import numpy as np

MIN_RANGE_M = 0.17
MAX_RANGE_M = 6.0
RMS_PER_M2 = 0.01  # sigma(z) = RMS_PER_M2 * z^2 [m]
EDGE_RELATIVE_JUMP = 0.04
EDGE_HOLE_PROBABILITY = 0.6
DROPOUT_PROBABILITY = 0.002


def depth_to_mm(depth_m: np.ndarray) -> np.ndarray:
    """(H, W) uint16 depth [mm] from (H, W) float depth along the optical axis [m]; 0 = no data."""
    depth = np.asarray(depth_m, dtype=np.float64)
    valid = np.isfinite(depth) & (depth >= MIN_RANGE_M) & (depth <= MAX_RANGE_M)
    return np.where(valid, np.rint(depth * 1000.0), 0.0).astype(np.uint16)


def edge_mask(depth_m: np.ndarray) -> np.ndarray:
    """(H, W) bool: pixels next to a depth discontinuity larger than ``EDGE_RELATIVE_JUMP`` of their range."""
    d = np.asarray(depth_m, dtype=np.float64)
    padded = np.pad(d, 1, mode="edge")
    neighbours = np.stack([padded[:-2, 1:-1], padded[2:, 1:-1], padded[1:-1, :-2], padded[1:-1, 2:]])
    jump = np.max(np.abs(neighbours - d), axis=0)
    return jump > EDGE_RELATIVE_JUMP * np.maximum(d, 1e-6)


def d435_noise(depth_m: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Depth [m] with range-dependent Gaussian error, edge holes and dropouts (NaN = hole), same shape."""
    d = np.asarray(depth_m, dtype=np.float64)
    noisy = d + rng.standard_normal(d.shape) * RMS_PER_M2 * d**2
    holes = (edge_mask(d) & (rng.random(d.shape) < EDGE_HOLE_PROBABILITY)) | (rng.random(d.shape) < DROPOUT_PROBABILITY)
    return np.where(holes, np.nan, noisy)

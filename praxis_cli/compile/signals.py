"""1-D signal tools for keyframe selection: Gaussian smoothing in time, local extrema with prominence.

Pure numpy over arrays sampled at the recording's frame times.
"""

from __future__ import annotations

import numpy as np


def gaussian_smooth(x: np.ndarray, t_s: np.ndarray, sigma_s: float) -> np.ndarray:
    """``x`` (N,) convolved with a Gaussian of ``sigma_s`` [s] (in frames at the median frame period).

    The ends are padded with their edge values, so a constant signal stays constant.
    """
    x = np.asarray(x, dtype=float)
    if len(x) < 3 or sigma_s <= 0.0:
        return x.copy()
    dt = float(np.median(np.diff(t_s)))
    sigma = sigma_s / dt
    half = max(1, int(np.ceil(3.0 * sigma)))
    k = np.exp(-0.5 * (np.arange(-half, half + 1) / sigma) ** 2)
    k /= k.sum()
    padded = np.pad(x, half, mode="edge")
    return np.convolve(padded, k, mode="valid")


def _plateau_peaks(x: np.ndarray) -> np.ndarray:
    """Indices of local maxima (the middle of a flat top), ends excluded."""
    d = np.diff(x)
    out = []
    i, n = 1, len(x)
    while i < n - 1:
        if d[i - 1] > 0:
            j = i
            while j < n - 1 and d[j] == 0:
                j += 1
            if j < n - 1 and d[j] < 0:
                out.append((i + j) // 2)
            i = j + 1
        else:
            i += 1
    return np.array(out, dtype=int)


def _prominence(x: np.ndarray, i: int) -> float:
    """Topographic prominence of the peak at ``i``: height above the higher of its two bases."""
    left = x[: i + 1][::-1]
    higher = np.nonzero(left > x[i])[0]
    left_base = left[: higher[0]].min() if len(higher) else left.min()
    right = x[i:]
    higher = np.nonzero(right > x[i])[0]
    right_base = right[: higher[0]].min() if len(higher) else right.min()
    return float(x[i] - max(left_base, right_base))


def find_peaks(x: np.ndarray, prominence: float) -> np.ndarray:
    """Indices of the local maxima of ``x`` (N,) whose prominence is at least ``prominence``."""
    x = np.asarray(x, dtype=float)
    peaks = _plateau_peaks(x)
    return np.array([i for i in peaks if _prominence(x, int(i)) >= prominence], dtype=int)


def local_extrema(x: np.ndarray, prominence: float) -> tuple[np.ndarray, np.ndarray]:
    """(maxima, minima) indices of ``x`` (N,) with at least ``prominence`` (same units as x)."""
    return find_peaks(x, prominence), find_peaks(-np.asarray(x, dtype=float), prominence)


def threshold_crossings(x: np.ndarray, threshold: float) -> tuple[np.ndarray, np.ndarray]:
    """(rising, falling) indices: first sample at or above ``threshold`` after one below, and vice versa."""
    above = np.asarray(x) >= threshold
    change = np.nonzero(above[1:] != above[:-1])[0] + 1
    return change[above[change]], change[~above[change]]

"""Small helpers for validated, read-only numpy arrays (internal)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from praxis_cli.errors import InvalidInputError

FloatArray = NDArray[np.float64]


def frozen(values: ArrayLike, shape: tuple[int, ...], name: str) -> FloatArray:
    """Copy ``values`` into a finite, read-only float64 array of ``shape``.

    Raises:
        InvalidInputError: if the shape differs or a value is not finite.
    """
    array = np.array(values, dtype=np.float64, copy=True)
    if array.shape != shape:
        raise InvalidInputError(f"{name} has shape {array.shape}, expected {shape}")
    if not np.all(np.isfinite(array)):
        raise InvalidInputError(f"{name} contains a non-finite value, expected finite numbers")
    array.setflags(write=False)
    return array


def skew(w: FloatArray) -> FloatArray:
    """The skew-symmetric matrix ``[w]x`` (3, 3) with ``[w]x @ p == cross(w, p)``."""
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def vee(m: FloatArray) -> FloatArray:
    """The 3-vector of a skew-symmetric matrix (the inverse of :func:`skew`)."""
    return np.array([m[2, 1], m[0, 2], m[1, 0]])

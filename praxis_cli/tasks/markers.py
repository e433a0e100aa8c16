"""ArUco marker images for scene textures, generated in memory with ``cv2.aruco``."""

from __future__ import annotations

import numpy as np

from praxis_cli.errors import UnknownNameError

QUIET_ZONE_CELLS = 1
"""White margin around the black border, in marker cells."""


def aruco_dictionary(name: str):  # noqa: ANN201 - cv2 type
    """The OpenCV predefined ArUco dictionary of that name, e.g. "DICT_4X4_50".

    Raises:
        UnknownNameError: if OpenCV has no such dictionary.
    """
    import cv2

    valid = [n for n in dir(cv2.aruco) if n.startswith("DICT_")]
    if name not in valid:
        raise UnknownNameError("ArUco dictionary", name, valid)
    return cv2.aruco.getPredefinedDictionary(getattr(cv2.aruco, name))


def cells_across(dictionary: str) -> int:
    """Cells across the printed patch: data bits + black border (1 each side) + quiet zone."""
    return aruco_dictionary(dictionary).markerSize + 2 + 2 * QUIET_ZONE_CELLS


def patch_side_m(dictionary: str, size_m: float) -> float:
    """Side [m] of the printed patch (quiet zone included) for a black square of ``size_m`` [m]."""
    bits = aruco_dictionary(dictionary).markerSize
    return size_m * cells_across(dictionary) / (bits + 2)


def marker_image(dictionary: str, marker_id: int, *, cell_px: int = 12) -> np.ndarray:
    """The marker with its white quiet zone as an RGB image (H, W, 3) uint8, top row first.

    Raises:
        UnknownNameError: if the dictionary is unknown.
    """
    import cv2

    d = aruco_dictionary(dictionary)
    inner = cv2.aruco.generateImageMarker(d, marker_id, (d.markerSize + 2) * cell_px, borderBits=1)
    pad = QUIET_ZONE_CELLS * cell_px
    gray = np.pad(inner, pad, constant_values=255)
    return np.repeat(gray[:, :, None], 3, axis=2)

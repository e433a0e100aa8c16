"""The human wrist frame and the hand's chirality, read from 21 landmarks (numpy, batched over leading axes).

The wrist frame is that of docs/CONVENTIONS.md: origin at landmark 0, x toward the middle-finger MCP, z the
palmar normal, y = z x x. The palm points alone fix x and the palm plane; which side of that plane is palmar
is what tells a right hand from a left one (they are mirror images). Fingers curl, and the thumb stands,
toward the palmar side, so the signed offset of the distal landmarks from the palm plane gives the side.
"""

from __future__ import annotations

import numpy as np

from praxis_cli.geometry import Side

WRIST, INDEX_MCP, MIDDLE_MCP, PINKY_MCP = 0, 5, 9, 17
# Distal landmarks that leave the palm plane toward the palm: thumb IP and tip, finger PIP/DIP/tips.
_CURL_POINTS = (3, 4, 6, 7, 8, 10, 11, 12, 14, 15, 16, 18, 19, 20)
EDGE_ON = (0.6, 0.95)  # |cos| between the across-palm axis and the view ray: full trust .. no trust


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.maximum(np.linalg.norm(v, axis=-1, keepdims=True), 1e-12)


def palm_axes(landmarks: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit x (wrist to middle MCP) and unit pinky-side in-palm axis u, both (..., 3), frame of the input."""
    p = np.asarray(landmarks, dtype=np.float64)
    x = _unit(p[..., MIDDLE_MCP, :] - p[..., WRIST, :])
    across = p[..., PINKY_MCP, :] - p[..., INDEX_MCP, :]
    u = _unit(across - np.sum(across * x, axis=-1, keepdims=True) * x)
    return x, u


def chirality(landmarks: np.ndarray) -> np.ndarray:
    """Signed side evidence (...,): > 0 looks like a right hand, < 0 a left one, near 0 undecided.

    It is the mean offset of the distal landmarks from the palm plane along ``x × u`` (the palmar normal
    of a right hand), in units of the wrist-to-middle-MCP distance (about 0.2 for a relaxed hand).

    Args:
        landmarks: (..., 21, 3) landmarks in any right-handed metric frame [m].
    """
    p = np.asarray(landmarks, dtype=np.float64)
    x, u = palm_axes(p)
    normal = np.cross(x, u)
    offsets = p[..., _CURL_POINTS, :] - p[..., WRIST : WRIST + 1, :]
    scale = np.linalg.norm(p[..., MIDDLE_MCP, :] - p[..., WRIST, :], axis=-1)
    return np.mean(np.sum(offsets * normal[..., None, :], axis=-1), axis=-1) / np.maximum(scale, 1e-9)


def edge_on_confidence(points_camera: np.ndarray) -> np.ndarray:
    """(...,) 0..1 trust in the palm plane of (..., 21, 3) lifted points: low for a palm seen edge-on.

    With the across-palm axis (index to pinky MCP) along the view ray, which side of the palm plane is
    palmar rests on the depths of knuckles hidden behind the index finger, and those are the occluder's:
    on the rendered pipette demo this flipped the chirality in 80 % of the frames, all of them with the
    axis within 35 deg of the ray (|cos| 0.83-0.93; correctly decided frames 0.37-0.79). NaN points give NaN.

    Args:
        points_camera: (..., 21, 3) points in the camera optical frame [m].
    """
    with np.errstate(invalid="ignore", divide="ignore"):
        _, across = palm_axes(points_camera)
        ray = points_camera[..., 0, :] / np.linalg.norm(points_camera[..., 0, :], axis=-1, keepdims=True)
        edge_on = np.abs(np.sum(across * ray, axis=-1))
    return np.clip((EDGE_ON[1] - edge_on) / (EDGE_ON[1] - EDGE_ON[0]), 0.0, 1.0)


def side_sign(side: Side) -> float:
    """+1 for a right hand, -1 for a left one (the sign of its palmar normal along ``x × u``)."""
    return 1.0 if Side(side) is Side.RIGHT else -1.0


def wrist_rotation(landmarks: np.ndarray, side: Side) -> np.ndarray:
    """(..., 3, 3) rotation ``R_frame_hand`` of the wrist frame (columns x, y, z) of a hand of known side."""
    x, u = palm_axes(landmarks)
    y = u * side_sign(side)
    return np.stack([x, y, np.cross(x, y)], axis=-1)


def canonical_landmarks(landmarks: np.ndarray, side: Side) -> np.ndarray:
    """(..., 21, 3) landmarks in the wrist frame, mirrored to a right hand for a left one [m]."""
    p = np.asarray(landmarks, dtype=np.float64)
    R = wrist_rotation(p, side)
    local = np.einsum("...ij,...ni->...nj", R, p - p[..., WRIST : WRIST + 1, :])
    if Side(side) is Side.LEFT:
        local = local * np.array([1.0, -1.0, 1.0])
    return local

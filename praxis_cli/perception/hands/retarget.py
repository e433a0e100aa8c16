"""Dexterous retargeting geometry: the 11 Revo2-equivalent angles [deg] from 21 hand landmarks.

The angles are those of docs/CONVENTIONS.md and of the articulated skeleton (:mod:`.skeleton`), read back
from the landmarks in the wrist frame (mirrored to a right hand for a left one):

- ``{finger}_proximal`` (MCP flexion): the proximal phalanx's angle from its rest direction (in the palm
  plane, splayed as in the skeleton) toward the palmar normal, measured in the finger's flexion plane;
- ``{finger}_distal`` (PIP flexion): the middle phalanx's angle in that plane minus the proximal one;
- ``thumb_metacarpal`` (CMC rotation toward the palm): the swing of the metacarpal about the wrist x axis
  from its rest direction; ``thumb_proximal``/``thumb_distal``: MCP and IP flexion in the thumb's curl plane.

On landmarks posed by the skeleton these are its angles exactly; 0 = straight/open; signed (hyperextension
is negative; limits are the caller's).
"""

from __future__ import annotations

import numpy as np

from praxis_cli.geometry import Side
from praxis_cli.perception.hands.hand_frame import canonical_landmarks, chirality
from praxis_cli.perception.hands.skeleton import (
    CHAIN_START,
    FINGERS,
    finger_direction,
    rotate_about_x,
    thumb_rest_basis,
)


def _wrap(angle: np.ndarray) -> np.ndarray:
    return (angle + np.pi) % (2.0 * np.pi) - np.pi


def _in_plane(bone: np.ndarray, direction: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """Angle [rad] of a (..., 3) bone from ``direction`` toward ``normal``, in their plane."""
    return np.arctan2(np.sum(bone * normal, axis=-1), np.sum(bone * direction, axis=-1))


def _two_joints(q: np.ndarray, start: int, direction: np.ndarray, normal: np.ndarray) -> list[np.ndarray]:
    first = _in_plane(q[..., start + 1, :] - q[..., start, :], direction, normal)
    second = _in_plane(q[..., start + 2, :] - q[..., start + 1, :], direction, normal)
    return [first, _wrap(second - first)]


def _thumb(q: np.ndarray) -> list[np.ndarray]:
    rest_direction, rest_normal = thumb_rest_basis()
    metacarpal = q[..., 2, :] - q[..., 1, :]
    swing = _wrap(
        np.arctan2(rest_direction[2], rest_direction[1]) - np.arctan2(metacarpal[..., 2], metacarpal[..., 1])
    )
    direction = rotate_about_x(rest_direction, -swing)
    normal = rotate_about_x(rest_normal, -swing)
    return [swing, *_two_joints(q, 2, direction, normal)]


def hand_angles_from_landmarks(landmarks: np.ndarray, side: Side | None = None) -> np.ndarray:
    """The 11 Revo2-equivalent hand angles of one hand (or a batch).

    Args:
        landmarks: (..., 21, 3) landmarks in MediaPipe order, any right-handed metric frame (camera) [m].
        side: The hand's side; None decides it from the hand's geometry (:func:`.hand_frame.chirality`).

    Returns:
        (..., 11) angles [deg] in CONVENTIONS order (mimic relations not applied).
    """
    p = np.asarray(landmarks, dtype=np.float64)
    if side is None:
        right = chirality(p) >= 0.0
        q = np.where(
            right[..., None, None], canonical_landmarks(p, Side.RIGHT), canonical_landmarks(p, Side.LEFT)
        )
    else:
        q = canonical_landmarks(p, side)
    z = np.array([0.0, 0.0, 1.0])
    angles = _thumb(q)
    for finger in FINGERS:
        angles += _two_joints(q, CHAIN_START[finger], finger_direction(finger), z)
    return np.rad2deg(np.stack(angles, axis=-1))

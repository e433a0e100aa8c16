"""The 21-joint articulated hand in MediaPipe's topology (numpy only): the one source of its geometry.

Same skeleton as the synthetic-demo generator's (``praxis_cli/synth/hand_skeleton.py``, which renders the
demos and writes their ground truth; ``tests/perception/hands/test_skeleton.py`` pins the two together),
written here so that perception needs nothing from synth. It is driven by the 11 Revo2-equivalent angles
of docs/CONVENTIONS.md (0 = open) and 20 bone lengths:

- thumb: CMC rotation toward the palm (``thumb_metacarpal``, a swing about the wrist x axis), MCP and IP
  flexion in the thumb's curl plane;
- fingers: MCP and PIP flexion toward the palmar normal, DIP following PIP at 2/3; fixed in-palm splay.

Frames: the human wrist frame ``hand`` has its origin at landmark 0, x toward the middle-finger MCP, z the
palmar normal and y = z x x. A right hand has its thumb on -y; a left hand is its mirror image across the
x-z plane. Proportions: see ``praxis_cli/synth/hand_skeleton.py`` (Buryanov & Kotiuk 2010 phalanges,
textbook metacarpals, scaled to the wrist-to-middle-fingertip length).
"""

from __future__ import annotations

import numpy as np

N_LANDMARKS = 21
N_ANGLES = 11
N_BONES = 20
DIP_PER_PIP = 2.0 / 3.0
FINGERS = ("index", "middle", "ring", "pinky")
CHAINS = ("thumb", *FINGERS)
CHAIN_START = {"thumb": 1, "index": 5, "middle": 9, "ring": 13, "pinky": 17}
BONES: tuple[tuple[int, int], ...] = tuple(
    (start + k - 1 if k else 0, start + k) for start in (1, 5, 9, 13, 17) for k in range(4)
)
"""(parent, child) landmark pairs; bone ``4 c + k`` is bone k of chain c (k = 0: wrist to CMC/MCP)."""

ANGLE_NAMES = (
    "thumb_metacarpal", "thumb_proximal", "thumb_distal",
    "index_proximal", "index_distal", "middle_proximal", "middle_distal",
    "ring_proximal", "ring_distal", "pinky_proximal", "pinky_distal",
)  # fmt: skip

# Reference lengths [mm] of a 0.1843 m (wrist to middle fingertip) hand.
_PHALANGES_MM = {
    "thumb": (46.0, 30.9, 21.7 + 4.0),  # metacarpal, proximal, distal + fingertip pad
    "index": (39.8, 22.4, 15.8 + 4.0),
    "middle": (44.6, 26.3, 17.4 + 4.0),
    "ring": (41.4, 25.7, 17.3 + 4.0),
    "pinky": (32.7, 18.1, 16.0 + 4.0),
}
_WRIST_TO_MIDDLE_MCP_MM = 92.0
# Right-hand wrist-frame (x, y) of the thumb CMC and the MCPs, as fractions of wrist-to-middle-MCP.
_BASE_XY = {
    "thumb": (0.24, -0.22),
    "index": (0.985, -0.235),
    "middle": (1.0, 0.0),
    "ring": (0.945, 0.215),
    "pinky": (0.86, 0.405),
}
SPLAY_DEG = {"index": -5.0, "middle": 0.0, "ring": 5.0, "pinky": 11.0}
"""Fixed in-palm splay of each finger [deg], positive toward the pinky side."""
_THUMB_REST_DEG = (36.0, 18.0)  # metacarpal yaw from +x toward -y, elevation toward the palm [deg]
_THUMB_TOWARD_PALM = (0.35, 0.55, 0.76)
REFERENCE_HAND_LENGTH_M = (_WRIST_TO_MIDDLE_MCP_MM + sum(_PHALANGES_MM["middle"])) * 1e-3


def _frozen(values: object) -> np.ndarray:
    array = np.array(values, dtype=np.float64)
    array.setflags(write=False)
    return array


def _palm_bone(chain: str) -> tuple[np.ndarray, float]:
    x, y = _BASE_XY[chain]
    v = np.array([x, y, 0.0]) * _WRIST_TO_MIDDLE_MCP_MM * 1e-3
    return v / np.linalg.norm(v), float(np.linalg.norm(v))


BASE_DIRECTIONS = _frozen([_palm_bone(c)[0] for c in CHAINS])
"""(5, 3) right-hand wrist-frame unit directions from the wrist to the thumb CMC and the four MCPs."""
REFERENCE_BONES_M = _frozen(
    [length for c in CHAINS for length in (_palm_bone(c)[1], *(v * 1e-3 for v in _PHALANGES_MM[c]))]
)
"""(20,) bone lengths [m] of the reference hand, in :data:`BONES` order."""


def bone_lengths(hand_length_m: float) -> np.ndarray:
    """(20,) bone lengths [m] of a reference-proportioned hand with this wrist-to-fingertip length [m]."""
    return REFERENCE_BONES_M * (hand_length_m / REFERENCE_HAND_LENGTH_M)


def finger_direction(finger: str) -> np.ndarray:
    """(3,) right-hand wrist-frame rest direction of a finger's proximal phalanx (palm plane, splayed)."""
    splay = np.deg2rad(SPLAY_DEG[finger])
    return np.array([np.cos(splay), np.sin(splay), 0.0])


def thumb_rest_basis() -> tuple[np.ndarray, np.ndarray]:
    """Right-hand wrist-frame unit metacarpal direction and curl normal of the thumb at zero CMC rotation."""
    yaw, elevation = np.deg2rad(_THUMB_REST_DEG)
    direction = np.array(
        [np.cos(elevation) * np.cos(yaw), -np.cos(elevation) * np.sin(yaw), np.sin(elevation)]
    )
    toward_palm = np.array(_THUMB_TOWARD_PALM)
    normal = toward_palm - direction * (toward_palm @ direction)
    return direction, normal / np.linalg.norm(normal)


def rotate_about_x(vectors: np.ndarray, angle_rad: float | np.ndarray) -> np.ndarray:
    """Rotate (..., 3) vectors about +x by ``angle_rad`` [rad] (broadcast over leading axes)."""
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    x, y, z = vectors[..., 0], vectors[..., 1], vectors[..., 2]
    return np.stack(np.broadcast_arrays(x, c * y - s * z, s * y + c * z), axis=-1)


def _chain(base, direction, normal, lengths, flexions) -> list[np.ndarray]:
    points, p, total = [], base, 0.0
    for length, flexion in zip(lengths, flexions, strict=True):
        total += flexion
        p = p + length * (np.cos(total) * direction + np.sin(total) * normal)
        points.append(p)
    return points


def landmarks_in_hand(bones_m: np.ndarray, angles_deg: np.ndarray, *, left: bool) -> np.ndarray:
    """The 21 landmarks of the posed skeleton in its wrist frame.

    Args:
        bones_m: (20,) bone lengths [m] in :data:`BONES` order.
        angles_deg: (11,) Revo2-equivalent angles in CONVENTIONS order [deg].
        left: True for a left hand (mirror image across the wrist x-z plane).

    Returns:
        (21, 3) landmark positions in the ``hand`` frame [m].
    """
    a = np.deg2rad(np.asarray(angles_deg, dtype=np.float64).reshape(N_ANGLES))
    bones = np.asarray(bones_m, dtype=np.float64).reshape(5, 4)
    points = np.zeros((N_LANDMARKS, 3))
    for c, chain in enumerate(CHAINS):
        start = CHAIN_START[chain]
        points[start] = BASE_DIRECTIONS[c] * bones[c, 0]
        if chain == "thumb":
            direction, normal = (rotate_about_x(v, -a[0]) for v in thumb_rest_basis())
            flexions = (0.0, a[1], a[2])
        else:
            direction, normal = finger_direction(chain), np.array([0.0, 0.0, 1.0])
            flexions = (a[2 * c + 1], a[2 * c + 2], DIP_PER_PIP * a[2 * c + 2])
        points[start + 1 : start + 4] = _chain(points[start], direction, normal, bones[c, 1:], flexions)
    if left:
        points[:, 1] *= -1.0
    return points


def landmarks_in_frame(
    T_frame_hand: np.ndarray, bones_m: np.ndarray, angles_deg: np.ndarray, *, left: bool
) -> np.ndarray:
    """(21, 3) landmarks [m] of the posed skeleton in another frame, given the (4, 4) ``T_frame_hand``."""
    points = landmarks_in_hand(bones_m, angles_deg, left=left)
    return points @ np.asarray(T_frame_hand)[:3, :3].T + np.asarray(T_frame_hand)[:3, 3]

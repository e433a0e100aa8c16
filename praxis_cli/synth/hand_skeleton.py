"""A 21-joint human hand skeleton in MediaPipe's landmark topology (numpy only).

The skeleton is driven by the 11 Revo2-equivalent angles of docs/CONVENTIONS.md (degrees, 0 = open):
thumb CMC rotation toward the palm, thumb MCP and IP flexion, then MCP and PIP flexion of the four
fingers. Each finger's DIP follows its PIP at 2/3 (the human coupling, not the Revo2 mimic ratio).
Abduction is fixed per finger.

Frames: the human wrist frame ``hand`` has its origin at landmark 0, x toward the middle-finger MCP
(landmark 9), z along the palmar normal (out of the palm) and y = z × x. A right hand then has its thumb on
-y and a left hand, its mirror image, on +y.

Proportions. Phalanx lengths follow the mean adult proportions of Buryanov & Kotiuk, "Proportions of hand
segments", Int. J. Morphol. 28(3):755-758, 2010 (proximal/middle/distal phalanges, mm: index 39.8/22.4/
15.8, middle 44.6/26.3/17.4, ring 41.4/25.7/17.3, little 32.7/18.1/16.0, thumb proximal 30.9, distal 21.7);
metacarpal lengths (thumb 46, index 68, middle 64, ring 58, little 53 mm) are the usual adult textbook
values. A fingertip pad of 4 mm is added beyond each distal phalanx (landmark TIP is the fingertip, not the
bone end). All lengths are then scaled so that wrist-to-middle-fingertip equals ``hand_length_m`` (adult
means: about 0.189 m for men and 0.172 m for women, ANSUR II).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

N_LANDMARKS = 21
N_ANGLES = 11
DIP_PER_PIP = 2.0 / 3.0
FINGERS = ("index", "middle", "ring", "pinky")
# Landmark index of each chain's first joint: thumb CMC, then the four MCPs (MediaPipe topology).
CHAIN_START = {"thumb": 1, "index": 5, "middle": 9, "ring": 13, "pinky": 17}
# Bones as (parent landmark, child landmark), MediaPipe's connection list without the palm edges.
BONES = tuple(
    (start + k - 1 if k else 0, start + k) for start in (1, 5, 9, 13, 17) for k in range(4)
)

# Reference lengths [mm] (see the module docstring).
_PHALANGES_MM = {
    "thumb": (30.9, 21.7 + 4.0),
    "index": (39.8, 22.4, 15.8 + 4.0),
    "middle": (44.6, 26.3, 17.4 + 4.0),
    "ring": (41.4, 25.7, 17.3 + 4.0),
    "pinky": (32.7, 18.1, 16.0 + 4.0),
}
_THUMB_METACARPAL_MM = 46.0
# Wrist-frame MCP positions of a right hand as fractions of the wrist-to-middle-MCP distance (x, y):
# middle MCP defines +x; knuckle spacing about 20 mm at a 92 mm wrist-to-MCP distance.
_MCP_XY = {"index": (0.985, -0.235), "middle": (1.0, 0.0), "ring": (0.945, 0.215), "pinky": (0.86, 0.405)}
_WRIST_TO_MIDDLE_MCP_MM = 92.0
_THUMB_CMC_XY = (0.24, -0.22)
# Fixed in-palm splay of each finger [deg] (positive toward +y of a right hand, i.e. toward the pinky).
_SPLAY_DEG = {"index": -5.0, "middle": 0.0, "ring": 5.0, "pinky": 11.0}
# Thumb metacarpal at rest: angle from +x toward -y [deg] and elevation toward the palmar side [deg].
_THUMB_REST_DEG = (36.0, 18.0)


@dataclass(frozen=True)
class HandModel:
    """Bone lengths of one adult hand, scaled from the reference proportions.

    Attributes:
        hand_length_m: Wrist (landmark 0) to middle fingertip with the hand open and straight [m].
        mcp_in_hand: Per finger, (3,) MCP position in the right-hand wrist frame [m].
        cmc_in_hand: (3,) thumb CMC position in the right-hand wrist frame [m].
        lengths: Per chain, the bone lengths from its first joint outward [m] (thumb: metacarpal,
            proximal, distal; fingers: proximal, middle, distal incl. the fingertip pad).
    """

    hand_length_m: float = 0.185
    mcp_in_hand: dict[str, np.ndarray] = field(init=False, repr=False)
    cmc_in_hand: np.ndarray = field(init=False, repr=False)
    lengths: dict[str, tuple[float, ...]] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not 0.12 <= float(self.hand_length_m) <= 0.25:
            from praxis_cli.errors import InvalidInputError

            raise InvalidInputError(f"hand length {self.hand_length_m} m, expected 0.12..0.25 m (adult hands)")
        reference_mm = _WRIST_TO_MIDDLE_MCP_MM + sum(_PHALANGES_MM["middle"])
        s = self.hand_length_m / (reference_mm * 1e-3) * 1e-3  # [m] per reference [mm]
        d = _WRIST_TO_MIDDLE_MCP_MM * s
        mcp = {f: _frozen([x * d, y * d, 0.0]) for f, (x, y) in _MCP_XY.items()}
        lengths = {c: tuple(v * s for v in mm) for c, mm in _PHALANGES_MM.items()}
        lengths["thumb"] = (_THUMB_METACARPAL_MM * s, *lengths["thumb"])
        object.__setattr__(self, "mcp_in_hand", mcp)
        object.__setattr__(self, "cmc_in_hand", _frozen([_THUMB_CMC_XY[0] * d, _THUMB_CMC_XY[1] * d, 0.0]))
        object.__setattr__(self, "lengths", lengths)


def _frozen(values: object) -> np.ndarray:
    array = np.array(values, dtype=np.float64)
    array.setflags(write=False)
    return array


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _rot_x(angle_rad: float) -> np.ndarray:
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _chain(base, direction, normal, lengths, flexions) -> tuple[list, list]:
    """Joint positions and bone dorsal directions of a planar chain curling toward ``normal``.

    Args:
        base: (3,) first joint [m].
        direction: (3,) unit direction of the first bone with zero flexion.
        normal: (3,) unit vector perpendicular to ``direction``, the side the chain curls toward.
        lengths: Bone lengths [m].
        flexions: Flexion at each joint [rad], one per bone.

    Returns:
        The positions of the joints after ``base`` and each bone's dorsal unit vector (the side away
        from the curl, where the nail is), one per bone.
    """
    points, dorsals, p, total = [], [], base, 0.0
    for length, flexion in zip(lengths, flexions, strict=True):
        total += flexion
        p = p + length * (np.cos(total) * direction + np.sin(total) * normal)
        points.append(p)
        dorsals.append(np.sin(total) * direction - np.cos(total) * normal)
    return points, dorsals


def _finger_basis(finger: str) -> tuple[np.ndarray, np.ndarray]:
    splay = np.deg2rad(_SPLAY_DEG[finger])
    return np.array([np.cos(splay), np.sin(splay), 0.0]), np.array([0.0, 0.0, 1.0])


def thumb_basis(cmc_rotation_rad: float) -> tuple[np.ndarray, np.ndarray]:
    """Rest direction and curl normal of a right thumb's metacarpal after CMC rotation.

    Args:
        cmc_rotation_rad: Rotation of the thumb toward the palm (thumb_metacarpal) [rad].

    Returns:
        (3,) unit metacarpal direction and (3,) unit curl normal, in the right-hand wrist frame.
    """
    yaw, elevation = np.deg2rad(_THUMB_REST_DEG)
    direction = np.array([np.cos(elevation) * np.cos(yaw), -np.cos(elevation) * np.sin(yaw), np.sin(elevation)])
    toward_palm = np.array([0.35, 0.55, 0.76])
    normal = _unit(toward_palm - direction * (toward_palm @ direction))
    # Opposition swings the thumb about the wrist x axis, its tip moving from -y toward +z.
    rotation = _rot_x(-cmc_rotation_rad)
    return rotation @ direction, rotation @ normal


def skeleton_in_hand(model: HandModel, angles_deg, *, left: bool) -> tuple[np.ndarray, np.ndarray]:
    """The 21 landmarks and the dorsal direction of every bone, in the wrist frame of the given hand.

    Args:
        model: Bone lengths.
        angles_deg: (11,) Revo2-equivalent angles in CONVENTIONS order [deg].
        left: True for a left hand (the mirror image of the right one across the wrist x-z plane).

    Returns:
        (21, 3) landmark positions in the ``hand`` frame [m], and (21, 3) unit vectors: row i is the
        dorsal direction of the bone ending at landmark i (row 0, the wrist, is -z).
    """
    a = np.deg2rad(np.asarray(angles_deg, dtype=np.float64).reshape(N_ANGLES))
    points, dorsal = np.zeros((N_LANDMARKS, 3)), np.zeros((N_LANDMARKS, 3))
    dorsal[0] = (0.0, 0.0, -1.0)
    points[1] = model.cmc_in_hand
    direction, normal = thumb_basis(a[0])
    chain = _chain(model.cmc_in_hand, direction, normal, model.lengths["thumb"], (0.0, a[1], a[2]))
    points[2:5], dorsal[2:5] = chain
    dorsal[1] = dorsal[2]
    for k, finger in enumerate(FINGERS):
        start = CHAIN_START[finger]
        points[start] = model.mcp_in_hand[finger]
        direction, normal = _finger_basis(finger)
        pip_flexion = a[4 + 2 * k]
        flexions = (a[3 + 2 * k], pip_flexion, DIP_PER_PIP * pip_flexion)
        chain = _chain(points[start], direction, normal, model.lengths[finger], flexions)
        points[start + 1 : start + 4], dorsal[start + 1 : start + 4] = chain
        dorsal[start] = (0.0, 0.0, -1.0)
    if left:
        points[:, 1] *= -1.0
        dorsal[:, 1] *= -1.0
    return points, dorsal


def landmarks_in_hand(model: HandModel, angles_deg, *, left: bool) -> np.ndarray:
    """The 21 landmarks in the wrist frame (see :func:`skeleton_in_hand`), (21, 3) [m]."""
    return skeleton_in_hand(model, angles_deg, left=left)[0]


def pose_hand(model: HandModel, side, T_robot_wrist, angles_deg) -> np.ndarray:
    """The 21 MediaPipe-topology landmarks of a posed hand in the robot frame.

    Args:
        model: Bone lengths.
        side: ``Side.LEFT`` or ``Side.RIGHT`` (or the strings ``"left"``/``"right"``).
        T_robot_wrist: Wrist pose ``T_robot_hand`` (an ``SE3`` or a (4, 4) matrix) [m].
        angles_deg: (11,) Revo2-equivalent angles in CONVENTIONS order [deg].

    Returns:
        (21, 3) landmark positions in the robot frame [m].
    """
    matrix = _as_matrix(T_robot_wrist)
    points = landmarks_in_hand(model, angles_deg, left=_is_left(side))
    return points @ matrix[:3, :3].T + matrix[:3, 3]


def _as_matrix(pose) -> np.ndarray:
    return np.asarray(pose.as_matrix() if hasattr(pose, "as_matrix") else pose, dtype=np.float64)


def _is_left(side) -> bool:
    value = getattr(side, "value", side)
    if value not in ("left", "right"):
        from praxis_cli.errors import UnknownNameError

        raise UnknownNameError("side", str(value), ("left", "right"))
    return value == "left"


# The demonstrator's arm, for the rendered forearm only: shoulder in the head-camera-holder's body
# (robot frame, y mirrored for the right arm) and adult segment lengths [m].
SHOULDER_IN_ROBOT = (-0.02, 0.19, 0.25)
UPPER_ARM_M, FOREARM_M = 0.30, 0.26


def elbow_position(shoulder: np.ndarray, wrist: np.ndarray, outward: np.ndarray) -> np.ndarray:
    """Elbow of a two-bone arm reaching ``wrist``, swung down and toward ``outward``.

    Args:
        shoulder: (3,) shoulder centre [m].
        wrist: (3,) wrist centre [m], same frame.
        outward: (3,) unit lateral direction away from the body, same frame (z is up).

    Returns:
        (3,) elbow position [m]; on the shoulder-wrist line, clamped, when the wrist is out of reach.
    """
    span = wrist - shoulder
    distance = float(np.clip(np.linalg.norm(span), 1e-6, UPPER_ARM_M + FOREARM_M - 1e-6))
    u = span / max(np.linalg.norm(span), 1e-9)
    along = (UPPER_ARM_M**2 - FOREARM_M**2 + distance**2) / (2.0 * distance)
    radius = np.sqrt(max(UPPER_ARM_M**2 - along**2, 0.0))
    preferred = np.array([0.0, 0.0, -1.0]) + 0.6 * np.asarray(outward, dtype=np.float64)
    n = preferred - u * (preferred @ u)
    n = n / np.linalg.norm(n) if np.linalg.norm(n) > 1e-9 else np.zeros(3)
    return shoulder + along * u + radius * n

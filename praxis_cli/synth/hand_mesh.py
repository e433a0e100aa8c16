"""Vertex clouds of the hand's rigid pieces (numpy only); MuJoCo renders each as its convex hull.

Every piece lives in a local frame: finger segments have z along the bone (origin at the proximal joint)
and x toward the dorsal side; the palm and forearm live in the right-hand wrist frame (mirrored for a left
hand by the caller). Sizes scale with the hand length; widths are typical adult values at a 0.185 m hand.
"""

from __future__ import annotations

import numpy as np

from praxis_cli.synth.hand_skeleton import FINGERS, HandModel

_REFERENCE_LENGTH_M = 0.185
# Per-chain width factor and the radii [m] at the joints of a reference hand, proximal to distal.
_WIDTH = {"thumb": 1.12, "index": 1.0, "middle": 1.03, "ring": 0.96, "pinky": 0.84}
_FINGER_RADII = (0.0092, 0.0085, 0.0078, 0.0070)
_THUMB_RADII = (0.0135, 0.0108, 0.0095, 0.0082)


def _sphere_directions(n_lat: int = 7, n_lon: int = 14) -> np.ndarray:
    lat = np.linspace(-np.pi / 2, np.pi / 2, n_lat)
    lon = np.linspace(0.0, 2 * np.pi, n_lon, endpoint=False)
    la, lo = np.meshgrid(lat, lon, indexing="ij")
    dirs = np.stack([np.cos(la) * np.cos(lo), np.cos(la) * np.sin(lo), np.sin(la)], axis=-1).reshape(-1, 3)
    return np.unique(np.round(dirs, 9), axis=0)


def ellipsoid_points(center, radii) -> np.ndarray:
    """(N, 3) points on an axis-aligned ellipsoid surface [m]."""
    return np.asarray(center) + _sphere_directions() * np.asarray(radii)


def scale_of(model: HandModel) -> float:
    """Width scale of a hand relative to the reference hand (unitless)."""
    return model.hand_length_m / _REFERENCE_LENGTH_M


def segment_radii(model: HandModel, chain: str, k: int) -> tuple[float, float]:
    """Radii [m] at the proximal and distal end of bone ``k`` (0-based) of a chain."""
    radii = _THUMB_RADII if chain == "thumb" else _FINGER_RADII
    s = scale_of(model) * _WIDTH[chain]
    return radii[k] * s, radii[k + 1] * s


def segment_points(length: float, r0: float, r1: float, *, is_tip: bool) -> np.ndarray:
    """Tapered, slightly flattened capsule from z = 0 to z = ``length`` (x dorsal), (N, 3) [m].

    A fingertip segment ends at ``length`` (the skin), so its distal sphere is pulled back by its radius.
    """
    flat = np.array([0.92, 1.06, 1.0])  # thinner dorsal-palmar than side to side
    z1 = length - r1 if is_tip else length
    pad_bulge = np.array([-0.12 * r1, 0.0, 0.0]) if is_tip else np.zeros(3)  # fingertip pad is palmar
    return np.vstack([ellipsoid_points((0, 0, 0), r0 * flat), ellipsoid_points(pad_bulge + (0, 0, z1), r1 * flat)])


def nail_geometry(length: float, r1: float) -> tuple[np.ndarray, np.ndarray]:
    """Centre (3,) and half-sizes (3,) of a nail ellipsoid on a fingertip segment, local frame [m]."""
    center = np.array([0.75 * r1, 0.0, length - 1.5 * r1])
    return center, np.array([0.32 * r1, 0.85 * r1, 1.45 * r1])


def palm_points(model: HandModel) -> np.ndarray:
    """Rounded palm slab of a right hand in the wrist frame, (N, 3) [m]."""
    s = scale_of(model)
    clouds = []
    for finger in FINGERS:
        r = _FINGER_RADII[0] * _WIDTH[finger] * s
        clouds.append(ellipsoid_points(model.mcp_in_hand[finger] + (0.0, 0.0, 0.003 * s), (r, r, 1.15 * r)))
    for center, radii in _PALM_BASE:
        clouds.append(ellipsoid_points(np.array(center) * s, np.array(radii) * s))
    return np.vstack(clouds)


# Wrist-frame ellipsoids [m] of the reference hand that round off the palm's proximal part: the heel of
# the hand (hypothenar on +y, thenar on -y) and the wrist itself.
_PALM_BASE = (
    ((0.015, 0.0, 0.002), (0.018, 0.027, 0.015)),
    ((0.045, 0.030, 0.004), (0.028, 0.016, 0.015)),
    ((0.040, -0.018, 0.006), (0.030, 0.016, 0.016)),
    ((0.065, 0.0, 0.003), (0.020, 0.030, 0.0145)),
)


def knuckle_spheres(model: HandModel) -> list[tuple[np.ndarray, float]]:
    """(centre (3,), radius) of each MCP knuckle bump on the back of a right hand [m]."""
    s = scale_of(model)
    out = []
    for finger in FINGERS:
        r = 0.0085 * _WIDTH[finger] * s
        out.append((model.mcp_in_hand[finger] + np.array([-0.003, 0.0, -0.005]) * s, r))
    return out


def thenar_geometry(model: HandModel) -> tuple[np.ndarray, np.ndarray]:
    """Centre and half-sizes of the thenar muscle ellipsoid on the thumb metacarpal segment [m]."""
    length = model.lengths["thumb"][0]
    s = scale_of(model)
    return np.array([-0.004 * s, 0.006 * s, 0.45 * length]), np.array([0.014, 0.015, 0.6 * length / s]) * s


def forearm_points(model: HandModel, length_m: float = 0.26) -> np.ndarray:
    """Forearm from the wrist back along -x of the forearm frame to the elbow, (N, 3) [m]."""
    s = scale_of(model)
    rings = []
    for x, ry, rz in ((0.0, 0.024, 0.014), (-0.035, 0.027, 0.018), (-length_m, 0.033, 0.029)):
        rings.append(ellipsoid_points((x * (s if x > -0.1 else 1.0), 0.0, 0.0), (0.004, ry * s, rz * s)))
    return np.vstack(rings)

"""Hand presets: 11 Revo2-equivalent angles [deg] in CONVENTIONS order.

Order: thumb_metacarpal (CMC rotation toward the palm), thumb_proximal (MCP), thumb_distal (IP),
index_proximal, index_distal, middle_proximal, middle_distal, ring_proximal, ring_distal,
pinky_proximal, pinky_distal ({finger}_proximal = MCP flexion, {finger}_distal = PIP flexion).
0 = straight/open. The values are chosen for a human hand of ~18 cm around the named object; the
distal angles follow Revo2's mimic ratio (1.155 x proximal for fingers, 1.0 for the thumb) where natural.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

HandAngles = tuple[float, ...]


def _fingers(
    thumb: tuple[float, float, float], index: float, middle: float, ring: float, pinky: float
) -> HandAngles:
    """Eleven angles from thumb (cmc, mcp, ip) and each finger's MCP flexion [deg] (PIP = 1.155 MCP)."""
    out = list(thumb)
    for mcp in (index, middle, ring, pinky):
        out += [mcp, round(1.155 * mcp, 1)]
    return tuple(float(a) for a in out)


OPEN: HandAngles = _fingers((5.0, 5.0, 5.0), 5.0, 5.0, 5.0, 5.0)
"""A relaxed open hand, before a grasp and after a release."""

PREGRASP: HandAngles = _fingers((30.0, 10.0, 10.0), 15.0, 15.0, 15.0, 15.0)
"""Fingers slightly curled, thumb half-rotated: the hand shape while approaching an object."""

POWER: HandAngles = _fingers((60.0, 30.0, 30.0), 55.0, 55.0, 55.0, 55.0)
"""A five-finger wrap around a ~7 cm cylinder (cup, bottle)."""

PINCH: HandAngles = _fingers((55.0, 35.0, 30.0), 45.0, 20.0, 15.0, 15.0)
"""Thumb against index (and middle): a small block, a toy, a lid's ribbon or a drawer handle."""

HOOK: HandAngles = _fingers((20.0, 10.0, 10.0), 60.0, 60.0, 60.0, 60.0)
"""Four fingers hooked behind a bar handle, thumb relaxed (pulling or pushing a drawer)."""

GRIP: HandAngles = (60.0, 10.0, 5.0, *_fingers((0.0, 0.0, 0.0), 65.0, 65.0, 65.0, 65.0)[3:])
"""Fist around a slim handle (~2.5 cm) with the thumb free above it: the pipette grip, button released."""

PRESS: HandAngles = (60.0, 40.0, 35.0, *GRIP[3:])
"""The pipette grip with the thumb flexed down on the plunger button."""

PRESETS: Mapping[str, HandAngles] = MappingProxyType(
    {
        "OPEN": OPEN,
        "PREGRASP": PREGRASP,
        "POWER": POWER,
        "PINCH": PINCH,
        "HOOK": HOOK,
        "GRIP": GRIP,
        "PRESS": PRESS,
    }
)
"""Every preset by name (read-only)."""

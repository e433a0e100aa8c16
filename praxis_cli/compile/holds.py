"""A hand holding an object stays closed until it lets go: dips of an estimated closure inside a hold are filled.

A person carrying a cup does not open the hand half way and close it again; an image-based estimate of the
fingers does, when the object hides them. On the Pour Water sample MediaPipe's left hand, holding the cup
from 2.1 s to 13.6 s, opens to motor sums of 2388-2629 (from 3450) four times, and its right hand on the
bottle to 1609-2229 three times; the recorded hand track holds at 3900 throughout. The runtime reads a drop
of more than 200 units between knots as the hand opening (``runtime/schedule.py``): it let go of the bottle
mid-carry, measured a new hold, and the hand then swept the bottle over.

A *hold* runs from a contact (the end of a closure onto an object) with the hand at least
``HOLD_MIN_CLOSURE`` closed, to the first sample where the closure falls below ``RELEASED_CLOSURE`` (the hand
has opened: every release of the sample demos, estimated or recorded, goes below 0.18, no dip below 0.26),
or the end of the arm's trajectory. Over the hold up to the start of its release, every hand angle is kept at
least at its median over the hold: dips are filled, while a finger that closes further (a thumb pressing a
pipette's plunger) keeps its motion.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from praxis_cli.compile.events import Event

HOLD_MIN_CLOSURE = 0.35
"""A contact starts a hold when the hand's mean closure there is at least this (0..1)."""
RELEASED_CLOSURE = 0.25
"""A hold ends where the mean closure first falls below this (0..1)."""


def hold_spans(closure: np.ndarray, stretches: Sequence[tuple[int, int, float]],
               events: Sequence[Event]) -> list[tuple[int, int]]:
    """(first, last) sample of each hold, up to the start of its release (see the module docstring).

    Args:
        closure: (N,) mean closure 0..1.
        stretches: (start, end, change) closure stretches (``events.closure_changes``).
        events: The arm's events; holds start at its ``contact`` events.
    """
    out: list[tuple[int, int]] = []
    for c in sorted(e.index for e in events if e.kind == "contact"):
        if closure[c] < HOLD_MIN_CLOSURE or (out and c <= out[-1][1]):
            continue
        opened = np.flatnonzero(closure[c:] < RELEASED_CLOSURE)
        if len(opened) == 0:
            out.append((c, len(closure) - 1))
            continue
        e = c + int(opened[0])
        start = min((a for a, b, change in stretches if change < 0 and a <= e <= b), default=e)
        out.append((c, max(c, start)))
    return out


def filled_holds(angles_deg: np.ndarray, spans: Sequence[tuple[int, int]]) -> np.ndarray:
    """(N, 11) hand angles [deg] kept at least at their median over each hold span."""
    out = np.array(angles_deg, dtype=float)
    for a, b in spans:
        out[a:b + 1] = np.maximum(out[a:b + 1], np.median(out[a:b + 1], axis=0))
    return out


__all__ = ["HOLD_MIN_CLOSURE", "RELEASED_CLOSURE", "filled_holds", "hold_spans"]

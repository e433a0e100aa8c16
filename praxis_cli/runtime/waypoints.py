"""The rows a synchronised move of both arms and hands passes through (``SkillRunner._move``).

A row is (26,): left arm (7) [rad], right arm (7) [rad], left hand (6), right hand (6) [motor units].
"""

from __future__ import annotations

import numpy as np

from praxis_cli.geometry import Side
from praxis_cli.runtime.approach import straight_samples


def arm_hand_rows(start: np.ndarray, end: np.ndarray, paths: dict[Side, np.ndarray]) -> np.ndarray:
    """(m, 26) rows from ``start`` to ``end``, linear except the arms given a joint path (resampled to m rows).

    The hand of an arm on a path is shaped by the pre-grasp (its command reaches ``end`` where a straight
    approach would begin): an opposed Revo2 thumb turned at the object pushes it away. A carrying hand's path
    gets the same schedule (its closed command barely changes; the regulator holds the fingers at contact).
    """
    m = max([2, *(len(p) for p in paths.values())])
    rows = start + np.linspace(0.0, 1.0, m)[:, None] * (end - start)
    for side, path in paths.items():
        u = np.linspace(0.0, len(path) - 1.0, m)
        cols = slice(0, 7) if side is Side.LEFT else slice(7, 14)
        rows[:, cols] = np.array([np.interp(u, np.arange(len(path)), path[:, j]) for j in range(7)]).T
        u_pre = max(1.0, len(path) - 1.0 - straight_samples())
        hand = slice(14, 20) if side is Side.LEFT else slice(20, 26)
        rows[:, hand] = start[hand] + np.minimum(1.0, u / u_pre)[:, None] * (end[hand] - start[hand])
    return rows


__all__ = ["arm_hand_rows"]

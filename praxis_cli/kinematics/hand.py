"""Revo2 hand constraints: motor command range, mimic consistency and per-keyframe rate limits.

Angles are in degrees in the 11-joint skill order (REVO2_JOINT_NAMES); motor commands are integers
0..1000 (0 open, 1000 closed) in the SDK's 6-motor order (REVO2_MOTOR_JOINTS). The angle <-> command map
is linear over each actuated joint's limit range: the exact per-joint firmware map is unverified
(robot-facts.md 2.3), so calibrate it on the hardware.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from praxis_cli.robots.revo2 import (
    REVO2_JOINT_NAMES,
    REVO2_MIMIC,
    REVO2_MOTOR_JOINTS,
    Revo2LimitSet,
    revo2_limits,
)

MOTOR_MIN, MOTOR_MAX = 0, 1000
DEFAULT_MAX_STEP = 400
"""Largest change of one motor command between consecutive keyframes [command units]."""


@dataclass(frozen=True)
class HandCheck:
    """Result of a hand check: ``ok`` and one-line ``reasons`` for each violation."""

    ok: bool
    reasons: tuple[str, ...] = field(default=())


def check_hand_command(
    motors: Sequence[float], previous: Sequence[float] | None = None, max_step: float = DEFAULT_MAX_STEP
) -> HandCheck:
    """Check a 6-motor command: integers in 0..1000 and, given ``previous``, steps within ``max_step``."""
    m = np.asarray(motors, dtype=float)
    if m.shape != (len(REVO2_MOTOR_JOINTS),):
        return HandCheck(False, (f"hand command has shape {m.shape}, expected (6,)",))
    reasons = []
    for name, v in zip(REVO2_MOTOR_JOINTS, m, strict=True):
        if not (MOTOR_MIN <= v <= MOTOR_MAX) or v != round(v):
            reasons.append(f"motor {name} command is {v:g}, expected an integer in {MOTOR_MIN}..{MOTOR_MAX}")
    if previous is not None:
        step = np.abs(m - np.asarray(previous, dtype=float))
        for name, s in zip(REVO2_MOTOR_JOINTS, step, strict=True):
            if s > max_step:
                reasons.append(
                    f"motor {name} changes by {s:g} in one keyframe, expected at most {max_step:g}"
                )
    return HandCheck(not reasons, tuple(reasons))


def mimic_consistent(angles_deg: Sequence[float], tol_deg: float = 1.0) -> bool:
    """Whether each distal angle equals its mimic ratio times its proximal angle (within ``tol_deg``)."""
    return not mimic_violations(angles_deg, tol_deg)


def mimic_violations(angles_deg: Sequence[float], tol_deg: float = 1.0) -> tuple[str, ...]:
    """One line per distal joint whose angle breaks its mimic relation by more than ``tol_deg`` [deg]."""
    a = dict(zip(REVO2_JOINT_NAMES, np.asarray(angles_deg, dtype=float), strict=True))
    out = []
    for distal, (source, ratio) in REVO2_MIMIC.items():
        expected = ratio * a[source]
        if abs(a[distal] - expected) > tol_deg:
            out.append(f"{distal} is {a[distal]:.2f} deg, expected {ratio:g} x {source} = {expected:.2f} deg")
    return tuple(out)


def angles_within_limits(
    angles_deg: Sequence[float], limit_set: Revo2LimitSet = Revo2LimitSet.DESCRIPTION, tol_deg: float = 0.5
) -> tuple[str, ...]:
    """One line per hand joint outside its limits (``tol_deg`` slack) [deg]."""
    out = []
    for name, v in zip(REVO2_JOINT_NAMES, np.asarray(angles_deg, dtype=float), strict=True):
        lim = revo2_limits(name, limit_set)
        lo, hi = np.degrees(lim.lower), np.degrees(lim.upper)
        if not (lo - tol_deg <= v <= hi + tol_deg):
            out.append(f"{name} is {v:.2f} deg, expected {lo:.2f}..{hi:.2f} deg")
    return tuple(out)


def motors_from_angles(
    angles_deg: Sequence[float], limit_set: Revo2LimitSet = Revo2LimitSet.DESCRIPTION
) -> np.ndarray:
    """The 6 motor commands (6,) int for 11 hand angles [deg] (linear over each joint's range, clipped)."""
    a = dict(zip(REVO2_JOINT_NAMES, np.asarray(angles_deg, dtype=float), strict=True))
    out = []
    for name in REVO2_MOTOR_JOINTS:
        upper_deg = np.degrees(revo2_limits(name, limit_set).upper)
        out.append(round(float(np.clip(a[name] / upper_deg, 0.0, 1.0)) * MOTOR_MAX))
    return np.array(out, dtype=int)


def angles_from_motors(
    motors: Sequence[float], limit_set: Revo2LimitSet = Revo2LimitSet.DESCRIPTION
) -> np.ndarray:
    """The 11 hand angles (11,) [deg] for 6 motor commands, distal joints from their mimic ratios."""
    a = {}
    for name, m in zip(REVO2_MOTOR_JOINTS, np.asarray(motors, dtype=float), strict=True):
        a[name] = (
            float(np.clip(m, MOTOR_MIN, MOTOR_MAX))
            / MOTOR_MAX
            * np.degrees(revo2_limits(name, limit_set).upper)
        )
    for distal, (source, ratio) in REVO2_MIMIC.items():
        a[distal] = ratio * a[source]
    return np.array([a[n] for n in REVO2_JOINT_NAMES])

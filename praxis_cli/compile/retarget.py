"""Dexterous retargeting to the Revo2 hand: mimic relations and the paper's motor-command formula.

The 11 angles [deg] come from the 21 hand landmarks (``praxis_cli.perception.hands``, per frame). The 5
distal joints follow their proximal joints (``REVO2_MIMIC``); the 6 controlled joints give the command

    a_m[j] = floor(1000 * clip(h[j] / h_max[j], 0, 1))      j in J6 (SDK motor order)

with ``h_max`` the upper limit of joint ``j`` in the Revo2 model (the paper's Dexterous Retargeting
formula; ``Revo2LimitSet`` picks which published limit set).
"""

from __future__ import annotations

import numpy as np

from praxis_cli.robots.revo2 import (
    REVO2_JOINT_NAMES,
    REVO2_MIMIC,
    REVO2_MOTOR_JOINTS,
    Revo2LimitSet,
    revo2_limits,
)

MOTOR_FULL_SCALE = 1000
_INDEX = {name: i for i, name in enumerate(REVO2_JOINT_NAMES)}


def h_max_deg(limit_set: Revo2LimitSet = Revo2LimitSet.DESCRIPTION) -> np.ndarray:
    """Upper limits (6,) [deg] of the controlled joints, in SDK motor order."""
    return np.array([np.degrees(revo2_limits(name, limit_set).upper) for name in REVO2_MOTOR_JOINTS])


def apply_mimic(angles_deg: np.ndarray) -> np.ndarray:
    """The angles (..., 11) [deg] with each distal joint set from its proximal joint (Revo2 mimic)."""
    out = np.array(angles_deg, dtype=float)
    for distal, (source, ratio) in REVO2_MIMIC.items():
        out[..., _INDEX[distal]] = ratio * out[..., _INDEX[source]]
    return out


def clip_to_limits(angles_deg: np.ndarray, limit_set: Revo2LimitSet = Revo2LimitSet.DESCRIPTION) -> np.ndarray:
    """The angles (..., 11) [deg] clipped to the Revo2 joint ranges."""
    upper = np.array([np.degrees(revo2_limits(n, limit_set).upper) for n in REVO2_JOINT_NAMES])
    return np.clip(np.asarray(angles_deg, dtype=float), 0.0, upper)


def retarget_angles(angles_deg: np.ndarray, limit_set: Revo2LimitSet = Revo2LimitSet.DESCRIPTION) -> np.ndarray:
    """Human-hand angles (..., 11) [deg] to Revo2 angles: proximal joints clipped, distal from mimic."""
    return apply_mimic(clip_to_limits(angles_deg, limit_set))


def motor_commands(angles_deg: np.ndarray, limit_set: Revo2LimitSet = Revo2LimitSet.DESCRIPTION) -> np.ndarray:
    """Motor commands (..., 6) int in 0..1000, SDK order, from angles (..., 11) [deg] (the paper's floor)."""
    a = np.asarray(angles_deg, dtype=float)
    controlled = a[..., [_INDEX[name] for name in REVO2_MOTOR_JOINTS]]
    ratio = np.clip(controlled / h_max_deg(limit_set), 0.0, 1.0)
    # A tiny epsilon keeps exact multiples (e.g. 0.5 * 1000) from flooring one below through rounding.
    return np.floor(MOTOR_FULL_SCALE * ratio + 1e-9).astype(int)

"""Leg postures that hold the feet flat under the pelvis at a commanded pelvis height.

The legs do not walk in the simulator (``backends/wbc.py``): they are held by stiff position actuators
in a standing posture. To lower the pelvis the knees bend by ``b`` with the hip pitch at ``-b/2`` and the
ankle pitch at ``-b/2`` (the pitch angles sum to zero, so the soles stay flat; thigh and shank are about
equally long, so the ankles stay roughly under the hips). The bend for a height comes from a table of
the model's forward kinematics.
"""

from __future__ import annotations

from functools import cache

import numpy as np

from praxis_cli.robots import NOMINAL_PELVIS_HEIGHT_M, g1_revo2_model
from praxis_cli.robots.frames import link_transform

_BENDS_RAD = np.linspace(0.0, 1.6, 81)


def _posture(bend_rad: float) -> dict[str, float]:
    out = {}
    for side in ("left", "right"):
        out[f"{side}_hip_pitch_joint"] = -bend_rad / 2.0
        out[f"{side}_knee_joint"] = bend_rad
        out[f"{side}_ankle_pitch_joint"] = -bend_rad / 2.0
    return out


@cache
def _height_table() -> np.ndarray:
    """Pelvis height [m] with the soles on the floor, for each bend of ``_BENDS_RAD``."""
    model = g1_revo2_model()
    z = np.array([link_transform(model, "left_ankle_roll_link", _posture(b))[2, 3] for b in _BENDS_RAD])
    return NOMINAL_PELVIS_HEIGHT_M + (z[0] - z)


def standing_leg_posture(height_m: float) -> dict[str, float]:
    """Leg joint targets [rad] (the 12 leg joints) for a pelvis ``height_m`` [m] above the floor.

    Heights at or above the nominal 0.793 m give straight legs; lower ones bend the knees (down to the
    lowest commandable height, 0.60 m).
    """
    heights = _height_table()
    bend = float(np.interp(height_m, heights[::-1], _BENDS_RAD[::-1]))
    posture = {
        f"{s}_{j}_joint": 0.0 for s in ("left", "right") for j in ("hip_roll", "hip_yaw", "ankle_roll")
    }
    posture.update(_posture(bend))
    return posture

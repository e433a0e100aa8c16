"""Wrist poses ``T_object_wrist`` of natural human grasps, in the object frame (z up, x away from the robot).

Distances are for an adult hand: the palm centre sits ~4.5 cm from the wrist along the fingers (x), and
the palm surface ~1.2 cm in front of the wrist frame's origin plane along the palm normal (z).
"""

from __future__ import annotations

import numpy as np

from praxis_cli.geometry import SE3, Side
from praxis_cli.tasks.shapes import wrist

WRIST_TO_PALM_M = 0.045
PALM_OFFSET_M = 0.012


def side_grasp(side: Side, radius_m: float, height_m: float, *, roll_deg: float = 50.0) -> SE3:
    """A wrap around an upright cylinder from the hand's own side, fingers forward, thumb over the top.

    The palm faces the axis and is turned ``roll_deg`` [deg] palm-down, so the back of the hand looks up
    toward the head camera.
    """
    s = 1.0 if side is Side.LEFT else -1.0
    r = np.deg2rad(roll_deg)
    outward = np.array([0.0, s * np.cos(r), np.sin(r)])
    palm = np.array([0.0, 0.0, height_m]) + (radius_m + PALM_OFFSET_M) * outward
    return wrist(tuple(palm - WRIST_TO_PALM_M * np.array([1.0, 0.0, 0.0])), (1.0, 0.0, 0.0), tuple(-outward))


def top_grasp(top_m: float, *, pitch_deg: float = 15.0, yaw_deg: float = 0.0, drop_m: float = 0.0) -> SE3:
    """A palm-down grasp from above, fingers forward and pitched ``pitch_deg`` [deg] down.

    ``top_m`` [m] is the height of the gripped feature; ``drop_m`` [m] lowers the palm beside it (a
    pinch around a block's sides rather than on its top).
    """
    p = np.deg2rad(pitch_deg)
    x_w = np.array([np.cos(p), 0.0, -np.sin(p)])
    z_w = np.array([-np.sin(p), 0.0, -np.cos(p)])
    palm = np.array([0.0, 0.0, top_m - drop_m]) - (PALM_OFFSET_M + 0.01) * z_w
    T = wrist(tuple(palm - WRIST_TO_PALM_M * x_w), tuple(x_w), tuple(z_w))
    return SE3.from_rpy_xyz((0.0, 0.0, np.deg2rad(yaw_deg)), (0.0, 0.0, 0.0)) @ T


def bar_grasp(bar_xyz: tuple[float, float, float], *, pitch_deg: float = 25.0) -> SE3:
    """An overhand hook of a horizontal bar handle (along y) facing the robot (-x).

    Palm down and pitched so the fingertips curl behind the bar; the wrist is above and in front of it.
    """
    p = np.deg2rad(pitch_deg)
    x_w = np.array([np.cos(p), 0.0, -np.sin(p)])
    z_w = np.array([-np.sin(p), 0.0, -np.cos(p)])
    palm = np.asarray(bar_xyz) - (PALM_OFFSET_M + 0.012) * z_w - 0.02 * x_w
    return wrist(tuple(palm - WRIST_TO_PALM_M * x_w), tuple(x_w), tuple(z_w))

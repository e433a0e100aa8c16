"""Grasps turned about the object's vertical so the head camera sees the hand from its thumb side.

A palm-down hand seen from above, fingers pointing away from the camera, shows MediaPipe only the back of
the hand, whose outline is the same as the other hand's palm: it is often labelled as the wrong side.
Turned about the vertical so the thumb side faces the camera, the thumb and the finger stack decide it.
"""

from __future__ import annotations

import numpy as np

from praxis_cli.geometry import SE3, Side
from praxis_cli.tasks.choreography import REACH_S, Choreography, back_off


def yawed(grasp: SE3, yaw_deg: float) -> SE3:
    """``grasp`` (``T_object_wrist``) turned ``yaw_deg`` [deg] about the object frame's z axis.

    Positive turns the fingers toward +y (the left): the right hand's thumb then faces the camera; a left
    hand needs a negative angle.
    """
    return SE3.from_rpy_xyz((0.0, 0.0, np.deg2rad(yaw_deg)), (0.0, 0.0, 0.0)) @ grasp


# Fingers loosely curled (thumb, then flexion/abduction pairs), the posture of a hand reaching for a cup.
RELAXED: tuple[float, ...] = (30.0, 10.0, 10.0, *[15.0, 17.3] * 4)


def relaxed_retreat(ch: Choreography, side: Side, obj: str, rest: SE3) -> None:
    """Like ``choreography.retreat``, but the fingers only loosen (``RELAXED``) instead of opening flat.

    A flat open hand seen from above by its back has the outline of the other hand's palm; loosely curled
    fingers show the finger stack.
    """
    ch.release(side, obj, RELAXED)
    ch.move(side, back_off(ch.hands[side].last.T_robot_wrist), 0.7)
    ch.move(side, rest, REACH_S)

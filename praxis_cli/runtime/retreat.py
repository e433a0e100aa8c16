"""Where a hand that has just let go of an object goes next: the demonstrated back-off, else straight away.

Once open, the Revo2 is not where the person's relation to the object puts it (it held the object deeper along
the fingers, turned), so the keyframes after a release start from where the hand opened
(:func:`release_relative`). Where that back-off is out of reach or runs into the torso, the hand moves
straight away from the object instead (:func:`retreats`).
"""

from __future__ import annotations

import numpy as np

from praxis_cli.geometry import SE3, Side
from praxis_cli.runtime.attempt import AttemptState, Release
from praxis_cli.runtime.regrounding import Anchor
from praxis_cli.schema import Keyframe

AWAY_M = 0.15
"""An open hand farther than this from its reference object is waiting, not interacting with it [m]."""


def release_relative(kf: Keyframe, released: Release) -> SE3:
    """Keyframe ``kf``'s EE target as the demonstrated motion from where the hand let go of the object.

    Re-grounded on the person's relation to the object, the opened right hand moved 6 cm sideways at a Hand
    Over meeting point and pulled the cup out of the left hand that had just taken it. The motion from the
    demonstrated pose where the hand had opened, ``W_open^-1 W_kf`` (EE frame), applied to the measured pose
    there, backs off as the person did.
    """
    return released.T_robot_ee @ released.T_robot_ee_demo.inverse() @ kf.T_robot_ee.to_se3()


def retreats(kf: Keyframe, released: Release) -> list[SE3]:
    """The opened hand moved straight away from the object it let go of.

    At the EE rotation of the release, level: first along the object's axis-to-EE direction, then along it
    without its part toward the body (robot -x; straight up where nothing of it is left); as far as the
    demonstration moved the hand since the opening.

    Where the hand let go nearer the body than the person did, the demonstrated back-off ran the arm into the
    torso: at a Hand Over meeting point the right arm found no solution clear of it, stayed with a finger on
    the cup and, taking another branch for its next keyframe, flung the cup out of the left hand. The wrist of
    a wrap lies behind the object, so the axis-to-EE direction can lead into the torso as well; the sideways
    retreat drags a cup still hooked in the fingers, so it comes second. (Going on until the open hand
    cleared the cup, up to 16 cm, tried together with per-object transit thresholds, completed 10 of the
    first 27 random Hand Over layouts where these retreats completed 20.)
    """
    distance = float(np.linalg.norm((released.T_robot_ee_demo.inverse() @ kf.T_robot_ee.to_se3()).translation))
    away = released.T_robot_ee.translation - released.T_robot_object.translation
    away[2] = 0.0
    level = away.copy()
    level[0] = max(level[0], 0.0)
    out = []
    for direction in (away, level):
        norm = float(np.linalg.norm(direction))
        step = distance * direction / norm if norm > 1e-6 else np.array([0.0, 0.0, distance])
        out.append(SE3(released.T_robot_ee.rotation, released.T_robot_ee.translation + step))
    return out


def released_from(attempt: AttemptState, side: Side, kf: Keyframe, anchor: Anchor) -> Release | None:
    """Where ``side``'s empty hand let go of keyframe ``kf``'s object in its step, if ``kf`` is near it, else None."""
    released = attempt.released.get(side)
    if (attempt.hold(side) is None and released is not None and released.object == anchor.object
            and released.step == kf.step and not away_from(anchor, True)):
        return released
    return None


def away_from(anchor: Anchor, empty_hand: bool) -> bool:
    """Whether a keyframe is a waiting pose: an empty hand more than ``AWAY_M`` from its reference object."""
    return (empty_hand and not anchor.carried and anchor.T_object_ee is not None
            and float(np.linalg.norm(anchor.T_object_ee.translation)) > AWAY_M)


__all__ = ["AWAY_M", "away_from", "released_from", "release_relative", "retreats"]

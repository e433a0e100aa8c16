"""Where an empty hand's thumb rotation (ThumbAux) may turn beside the objects (bounding cylinders, no physics).

ThumbAux turns the Revo2 thumb about the fingers' axis, from 9.7 cm out of the palm (1000) to beside it (0).
A hand that has let go of a cup lying across its palm still has the cup in that sweep: commanded out of
opposition there (the demonstrated release turns it out), the thumb stayed where it was against the cup
(measured 1.3-1.6 rad against a command of 0.1-0.2) and its torque pushed the cup along its axis out of the
hand that had taken it (Hand Over, layouts 13 and 30).
"""

from __future__ import annotations

from collections.abc import Mapping

from praxis_cli.geometry import SE3
from praxis_cli.runtime.clearance import ObjectBounds, hand_clearance, thumb_sweep_dip
from praxis_cli.runtime.vias import TRANSIT_CLEARANCE_M

THUMB_SWEEP_SLACK_M = 0.003
"""How much nearer to an object beside the hand the thumb may come turning out of opposition [m]."""

Objects = Mapping[str, tuple[SE3, ObjectBounds]]


def beside(T_robot_ee: SE3, objects: Objects, side: str, thumb_aux_units: float) -> dict[str, tuple[SE3, ObjectBounds]]:
    """The objects within ``TRANSIT_CLEARANCE_M`` of the open hand at ``T_robot_ee``, thumb at ``thumb_aux_units``."""
    return {n: o for n, o in objects.items()
            if hand_clearance(T_robot_ee, {n: o}, side, thumb_aux_units)[0] < TRANSIT_CLEARANCE_M}


def thumb_blocked(T_robot_ee: SE3, objects: Objects, side: str, measured_units: float, commanded_units: float) -> bool:
    """Whether turning the thumb out from ``measured_units`` to ``commanded_units`` sweeps it into an object beside.

    Into: more than ``THUMB_SWEEP_SLACK_M`` nearer than it starts (``clearance.thumb_sweep_dip``). A turn into
    opposition is never blocked here (a grasp approach shapes the hand away from the object).
    """
    if commanded_units >= measured_units:
        return False
    near = beside(T_robot_ee, objects, side, measured_units)
    return bool(near) and thumb_sweep_dip(T_robot_ee, near, side, measured_units, commanded_units) > THUMB_SWEEP_SLACK_M


def turns_out_giving(T_robot_ee: SE3, held_by_other: Objects, side: str, measured_units: float) -> bool:
    """Whether an empty hand, giving, turns its thumb out of opposition as it opens.

    Giving: within ``TRANSIT_CLEARANCE_M`` of an object the other hand holds (``held_by_other``). The opposed
    thumb, 9.7 cm out of the palm beside the cup, stayed within 3 mm of it backing out and pressed on it at
    2-13 N on the rise as the cup tilted out of the taking hand (Hand Over, layout 5). Not where the turn would
    sweep the thumb into the cup (:func:`thumb_blocked`).
    """
    given = beside(T_robot_ee, held_by_other, side, measured_units)
    return bool(given) and not thumb_blocked(T_robot_ee, given, side, measured_units, 0.0)


__all__ = ["THUMB_SWEEP_SLACK_M", "beside", "thumb_blocked", "turns_out_giving"]

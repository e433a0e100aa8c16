"""A carrying arm's forearm kept off the other objects: its target raised until the wrist clears them.

A person lowering a cup into a tray holds it high, wrist over the rim; the Revo2 holds the same cup upright
and lower (``grasp_mapping.unrolled``), with its fingers pitched up as the person's were, so the G1's wrist
links (3 cm capsules behind the palm) come down onto the tray's 3 cm wall as the cup reaches the tray floor.
In simulation Hand Over's left wrist lifted or pushed the tray at every failed placement of session 20
(layouts 2, 4, 7, 12, 28, 30: moved 23-86 mm, then the cup fell). A target whose forearm
(``clearance.forearm_clearance``, against the objects' collision geoms) cuts into an object the arm does not
hold is raised by the least of
``FOREARM_LIFTS_M`` that takes it ``FOREARM_CLEARANCE_M`` clear; the object is then let go that much higher.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import NamedTuple

import numpy as np

from praxis_cli.geometry import SE3, Side
from praxis_cli.kinematics import ArmKinematics
from praxis_cli.runtime.branches import BranchResult
from praxis_cli.runtime.clearance import ObjectBounds, forearm_clearance

FOREARM_CLEARANCE_M = 0.005
"""Least clearance [m] of a raised target's forearm from the objects."""
FOREARM_LIFTS_M = (0.01, 0.02, 0.03, 0.04)
"""Heights [m] by which a target whose forearm cuts into an object may be raised, in the order tried."""


class Lift(NamedTuple):
    """A raised target: its pose, IK result, the lift [m] and the forearm's clearance before and after [m]."""

    T_robot_ee: SE3
    result: BranchResult
    lift_m: float
    before_m: float
    after_m: float
    obstacle: str


def forearm_lift(kin: ArmKinematics, side: Side, T_robot_ee: SE3, q: np.ndarray,
                 objects: Mapping[str, tuple[SE3, ObjectBounds]],
                 solve: Callable[[SE3], BranchResult]) -> Lift | None:
    """The target ``T_robot_ee`` (solved at ``q`` (7,) [rad]) raised off ``objects``, or None.

    None where the forearm at ``q`` does not cut into any of ``objects`` (clearance >= 0), or no lift of
    ``FOREARM_LIFTS_M`` has a converged solution clear of the body that keeps ``FOREARM_CLEARANCE_M``.

    Args:
        kin: Arm kinematics.
        side: The arm.
        T_robot_ee: The chosen target.
        q: Its IK solution.
        objects: Object name -> (pose, bounds) of the objects the arm does not hold.
        solve: IK of a target (``branches.ClearArmIK.solve`` warm-started as the chosen one was).
    """
    before, name = forearm_clearance(kin, str(side), q, objects)
    if before >= 0.0:
        return None
    for lift in FOREARM_LIFTS_M:
        T = SE3.from_translation((0.0, 0.0, lift)) @ T_robot_ee
        result = solve(T)
        if not (result.ik.success and result.clear):
            continue
        after = forearm_clearance(kin, str(side), np.asarray(result.ik.q), objects)[0]
        if after >= FOREARM_CLEARANCE_M:
            return Lift(T, result, lift, before, after, name)
    return None


__all__ = ["FOREARM_CLEARANCE_M", "FOREARM_LIFTS_M", "Lift", "forearm_lift"]

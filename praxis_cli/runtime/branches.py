"""Arm IK clear of the robot's own body: the redundant arm's other branch when the first solution hits it.

Re-grounded keyframes are new targets that the skill's verification never saw. Near the midline the
warm-started solution can put an upper arm into the torso: at a Hand Over meeting point in simulation the
right shoulder-yaw link lay against the torso, the arm stopped 6 cm short of its target, the cup was not where
the left hand was sent, and the left closed on nothing. So a converged solution is checked for self-collision
(pinocchio + coal, ``kinematics/collision.py``) against the body, the other arm hanging at zero and the hands
open (the other arm's own contacts would otherwise veto every candidate); when it collides, seeded restarts
look for a collision-free one (``kinematics.verify.solve_ik_collision_free``). A solution whose only contacts
involve the hand or the wrist yaw link is kept: the EE pose fixes them, so no other branch can move them.
Contacts between the two arms are not checked.
"""

from __future__ import annotations

import functools
from typing import NamedTuple

import numpy as np

from praxis_cli.geometry import SE3, Side
from praxis_cli.kinematics import ArmKinematics, IKOptions, IKResult
from praxis_cli.kinematics.collision import SelfCollisionChecker, zero_configuration
from praxis_cli.kinematics.verify import set_arm, solve_ik_collision_free

BRANCH_ATTEMPTS = 8
"""Seeded restarts searched for a collision-free branch (compile's repair uses as many)."""


class BranchResult(NamedTuple):
    """An arm's IK result for one target.

    Attributes:
        ik: The IK result.
        other_branch: Whether it is another branch than the warm-started solution (which hit the body).
        clear: Whether a converged solution is clear of the body (False also when it did not converge).
    """

    ik: IKResult
    other_branch: bool
    clear: bool


class ClearArmIK:
    """IK for one arm that prefers a configuration clear of the rest of the robot (see the module docstring)."""

    def __init__(self, kin: ArmKinematics, options: IKOptions, checker: SelfCollisionChecker | None = None) -> None:
        self.kin, self.options = kin, options
        self._checker = checker

    @functools.cached_property
    def checker(self) -> SelfCollisionChecker:
        """The self-collision checker (built on first use: its coal geometry takes a while)."""
        return self._checker or SelfCollisionChecker(cache_size=0)

    def solve(self, target: SE3, side: Side, q0: np.ndarray) -> BranchResult:
        """The IK result for ``target``: the warm-started one, or another branch where that one hits the body.

        When no branch is clear, the warm-started solution comes back with ``clear`` False.

        Args:
            target: ``T_robot_ee`` of ``side``.
            side: The arm.
            q0: Warm start (7,) [rad].
        """
        first = self.kin.solve_ik(target, str(side), q0, self.options)
        if not first.success:
            return BranchResult(first, False, False)
        if not self.collides(side, first.q):
            return BranchResult(first, False, True)
        result, free = solve_ik_collision_free(self.kin, self.checker, target, str(side), q0, zero_configuration(),
                                               self.options, attempts=BRANCH_ATTEMPTS, candidates=1, first=first)
        return BranchResult(result, True, True) if free else BranchResult(first, False, False)

    def collides(self, side: Side, q: np.ndarray) -> bool:
        """Whether ``side``'s arm at ``q`` (7,) [rad] touches the body (the other arm hanging, hands open)."""
        q_full = zero_configuration()
        set_arm(q_full, self.kin, str(side), q)
        return self.checker.in_collision(q_full)

    def path_collides(self, side: Side, path: np.ndarray) -> bool:
        """Whether any row of a joint path (m, 7) [rad] after its start touches the body.

        A straight-line EE path is solved warm-started from its start, so it stays on the start's IK branch;
        that branch may run into the torso where the target's own solution took another (``solve``).
        """
        return any(self.collides(side, q) for q in path[1:])


__all__ = ["BRANCH_ATTEMPTS", "BranchResult", "ClearArmIK"]

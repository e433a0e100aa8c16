"""What each hand holds during a skill attempt: measured when it closes, kept up to date, let go of.

A hand that closes on an object holds it as ``T_ee_object`` measured from forward kinematics and the object's
estimate (``AttemptState.in_hand``); re-grounding and the verifier use that grasp, the Revo2's, rather than
the demonstrating person's. After every verified knot the hold is measured again; a hand that opens after a
knot lets go of it once that knot is verified (``AttemptState.releasing``, then ``put_down``).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from praxis_cli.geometry import SE3, Side
from praxis_cli.kinematics import ArmKinematics
from praxis_cli.runtime.attempt import AttemptState, Release
from praxis_cli.runtime.clearance import ObjectBounds, palm_distance
from praxis_cli.runtime.grounding import KeyframeTargets
from praxis_cli.runtime.loop import ControlLoop, arm_q
from praxis_cli.runtime.schedule import Schedule
from praxis_cli.schema import Keyframe

HOLD_REACH_M = 0.06
"""A closed hand whose palm centre is farther than this from an object's bounds does not hold it [m]."""
SEEN_S = 0.25
"""A hold is measured again only from an estimate of the object at most this old [s]: with camera perception
a bottle turned in the hand shows its marker's back, its last pose stays in the estimate, and re-measured
against it the hold put Pour Water's pour keyframe 193 mm out of reach."""


class HoldTracker:
    """Keeps ``AttemptState``'s holds for the skill runner (see the module docstring)."""

    def __init__(self, loop: ControlLoop, kin: ArmKinematics, grounding: KeyframeTargets,
                 obstacles: Mapping[str, ObjectBounds]) -> None:
        self.loop, self.kin, self.grounding, self.obstacles = loop, kin, grounding, obstacles

    def update(self, schedule: Schedule, k: int, attempt: AttemptState) -> None:
        """Measure what a hand that just closed holds (``T_ee_object`` now)."""
        for side in schedule.sides:
            if not schedule.hand_closed_after(side, k) or side in attempt.in_hand:
                continue
            kf = grasping_keyframe(schedule, side, k)
            name = None if kf is None else kf.reference_object
            estimate = self.loop.fresh_estimate(0.5)
            if kf is not None and name is not None and name in estimate.poses:
                T_ee, T_object = self._hand_and_object(side, name, kf, estimate.poses[name])
                bounds = self.obstacles.get(name)
                if bounds is not None and palm_distance(T_ee, T_object, bounds) > HOLD_REACH_M:
                    continue  # a hand curled away from the object (a person's relaxed hand) holds nothing
                attempt.in_hand[side] = (name, T_ee.inverse() @ T_object)
                attempt.released.pop(side, None)
                self.loop.log.event(self.loop.t_s, "manipulation", f"{side} hand holds {name}",
                                    {"T_ee_object_xyz": list(attempt.in_hand[side][1].translation)})

    def drop(self, schedule: Schedule, k: int, attempt: AttemptState) -> None:
        """Forget the hold of a hand that opens after knot ``k``, once that knot is verified.

        Until then the knot is checked through the grasp the Revo2 achieved: checked through the demonstrating
        person's (the Revo2 holds Pour Water's bottle 6 cm elsewhere), a bottle standing where it was put read
        as "left at its resting pose" and failed the place. The next knot, where the hand lets go, is still
        re-grounded through it (``AttemptState.releasing``): through the person's grasp, the opening hand moved
        5 cm and flung the cup it was putting down. Once it has opened, the hand's later keyframes near the
        object start from where it is (``AttemptState.released``).
        """
        for side, (name, T_ee_object) in attempt.releasing.items():  # let go of on the way into knot k
            T_ee = self.kin.forward(arm_q(self.loop.obs, side), str(side))
            attempt.put_down[name] = T_object = T_ee @ T_ee_object
            kf = grasping_keyframe(schedule, side, k)
            if kf is not None:
                attempt.released[side] = Release(name, T_ee, kf.T_robot_ee.to_se3(), kf.step, T_object)
        attempt.releasing = {}
        for side in schedule.sides:
            if not schedule.hand_closed_after(side, k) and side in attempt.in_hand:
                attempt.releasing[side] = attempt.in_hand.pop(side)

    def track(self, schedule: Schedule, k: int, attempt: AttemptState) -> None:
        """After a verified knot, measure again what each closed hand holds: the grasp as it is now.

        The next knot's targets put the held object where the demonstration had it through this grasp, and
        the verifier compares against it (a drop or a slip beyond its tolerance between two knots still
        fails). Closed 8.5 cm along the fingers, the Revo2 drew the bottle 4 cm toward the palm and turned it
        15 deg while lifting and pouring; replayed through the grasp measured at the closure, the bottle came
        down on the table early (held 1-2 cm deeper and about 10 deg over than measured), tilted, and jammed.
        """
        estimate = self.loop.fresh_estimate(0.5)
        for side, (name, T_ee_object) in list(attempt.in_hand.items()):
            kf = grasping_keyframe(schedule, side, k)
            if estimate.age(name, self.loop.t_s) > SEEN_S or kf is None:
                continue  # not seen just now: its last pose is from before the hand carried it on
            T_ee, T_object = self._hand_and_object(side, name, kf, estimate.poses[name])
            attempt.in_hand[side] = (name, T_ee.inverse() @ T_object)
            moved_m, turned_rad = attempt.in_hand[side][1].distance_to(T_ee_object)
            self.loop.log.event(self.loop.t_s, "manipulation", f"{side} hold of {name}: {1000 * moved_m:.0f} mm / "
                                f"{np.rad2deg(turned_rad):.0f} deg since it was last measured")

    def _hand_and_object(self, side: Side, name: str, kf: Keyframe, T_estimate: SE3) -> tuple[SE3, SE3]:
        """The measured EE pose of ``side`` and the object's estimate at the spin it had at ``kf`` (robot frame)."""
        T_ee = self.kin.forward(arm_q(self.loop.obs, side), str(side))
        return T_ee, self.grounding.unspun(name, T_estimate, kf)


def grasping_keyframe(schedule: Schedule, side: Side, k: int) -> Keyframe | None:
    """``side``'s latest keyframe at knot ``k``: its reference is the object a closure there takes."""
    times = [kf.t_s for kf in schedule.keyframes[side]]
    before = [i for i, t in enumerate(times) if t <= schedule.knots[k].t_s + 1e-9]
    return schedule.keyframes[side][before[-1]] if before else None



__all__ = ["HOLD_REACH_M", "SEEN_S", "HoldTracker", "grasping_keyframe"]

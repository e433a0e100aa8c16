"""Where the object a keyframe is re-grounded on is: perceived, implied by the other hand, or inferred unseen.

A keyframe re-grounds on its anchoring object's estimate, anchored on the object's last resting pose; where
the other hand carries the object, on the pose that hand's target implies. An object the camera has not seen
within the stale limit is inferred: where a hand holds it, where a hand let go of it, or, while the hand is
at it (and so likely what hides its marker), where it was last grounded.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from praxis_cli.geometry import SE3, Side
from praxis_cli.kinematics import ArmKinematics
from praxis_cli.runtime.attempt import AttemptState
from praxis_cli.runtime.clearance import ObjectBounds
from praxis_cli.runtime.config import RunConfig
from praxis_cli.runtime.held_targets import implied_anchor
from praxis_cli.runtime.loop import ControlLoop
from praxis_cli.runtime.regrounding import align_spin
from praxis_cli.runtime.safety import stale
from praxis_cli.runtime.schedule import Schedule
from praxis_cli.schema import Keyframe

OCCLUDER_M = 0.2
"""A hand whose EE is this close to an object's last grounded pose may be what hides its marker [m]."""


class ReferencePoses:
    """Object poses for re-grounding keyframes (see the module docstring)."""

    def __init__(self, loop: ControlLoop, config: RunConfig, kin: ArmKinematics,
                 obstacles: Mapping[str, ObjectBounds]) -> None:
        self.loop, self.config, self.kin, self.obstacles = loop, config, kin, obstacles

    def reference(self, side: Side, name: str, anchor_index: int, i: int, attempt: AttemptState,
                  store: bool, schedule: Schedule) -> SE3 | None:
        """The pose a keyframe is re-grounded on: the anchoring pose of ``name`` for keyframe ``i``.

        Where the other hand will carry ``name`` at this knot, the anchoring pose that its carried pose implies;
        else the perceived pose (anchored on its last resting pose).
        """
        other = side.other
        held = attempt.in_hand.get(other)
        if held is not None and held[0] == name and other in attempt.knot_ee:
            return implied_anchor(attempt.knot_ee[other] @ held[1], schedule.keyframes[side], name, anchor_index, i)
        return self.object_pose(side, name, anchor_index, i, attempt, store, schedule)

    def object_pose(self, side: Side, name: str, anchor_index: int, i: int, attempt: AttemptState,
                    store: bool, schedule: Schedule) -> SE3 | None:
        """The pose of ``name`` for ``side``'s keyframe ``i`` anchored at keyframe ``anchor_index``.

        Its grounded pose for a moving keyframe, else the fresh estimate (unspun), else inferred unseen; stored
        as grounded if ``store``.
        """
        if anchor_index != i and (side, anchor_index) in attempt.grounded:
            return attempt.grounded[(side, anchor_index)]
        estimate = self.loop.state.estimate
        limit = self.config.safety.stale_perception_s
        if stale([estimate.age(name, self.loop.t_s)], limit):
            estimate = self.loop.fresh_estimate(limit)
        if stale([estimate.age(name, self.loop.t_s)], limit):
            T = (self.held(side, name, attempt) or self.held(side.other, name, attempt)
                 or self.put_down(name, attempt) or self.occluded(side, name, i, attempt, schedule))
        else:
            T = self.unspun(name, estimate.poses[name], schedule.keyframes[side][anchor_index])
        if T is not None and store and anchor_index == i:
            attempt.grounded[(side, i)] = T
        return T

    def held(self, side: Side, name: str, attempt: AttemptState) -> SE3 | None:
        """Where ``side``'s hand holds ``name`` now (measured EE @ last hold), if it holds or is letting go of it.

        A bottle turned in the hand faces its marker away from the head camera for longer than the stale limit
        (Pour Water with camera perception stopped so at "place bottle"); the hand that carries the object
        knows where it is, to within the slip since the hold was last measured. Asked for the other hand too:
        at a hand-over the two hands hide the cup's marker (Hand Over with camera perception stopped so as the
        left closed on it). None when it holds nothing.
        """
        held = attempt.hold(side)
        if held is None or held[0] != name:
            return None
        self.loop.log.event(self.loop.t_s, "manipulation", f"{name} not seen: where {side}'s hold puts it")
        return self.kin.forward(self.loop.state.arm[side], str(side)) @ held[1]

    def put_down(self, name: str, attempt: AttemptState) -> SE3 | None:
        """Where a hand let go of ``name`` (``AttemptState.put_down``), or None.

        A bottle put down with its marker turned away stays unseen after the hand has backed off (Pour Water's
        camera run stopped at the retreat 31 cm from it); what a hand let go of stays where it was left.
        """
        T = attempt.put_down.get(name)
        if T is not None:
            self.loop.log.event(self.loop.t_s, "manipulation", f"{name} not seen: where it was let go of")
        return T

    def occluded(self, side: Side, name: str, i: int, attempt: AttemptState, schedule: Schedule) -> SE3 | None:
        """Where ``name`` was last grounded for ``side``'s earlier keyframes, while that hand is at it.

        The hand closing on an object hides its marker from the head camera (Pour Water's cup went unseen for
        over a second in every camera run, which stopped the run as stale perception). Within ``OCCLUDER_M``
        of the object's last grounded pose the hand is taken to be what hides it and that pose stands; the
        verifier still checks the object afterwards. None (stale) otherwise.
        """
        earlier = [j for (s_, j) in attempt.grounded if s_ is side and j < i
                   and schedule.keyframes[side][j].reference_object == name]
        if not earlier:
            return None
        T = attempt.grounded[(side, max(earlier))]
        T_ee = self.kin.forward(self.loop.state.arm[side], str(side))
        near = float(np.linalg.norm(T_ee.translation - T.translation)) <= OCCLUDER_M
        return T if near else None

    def unspun(self, name: str, T_robot_object: SE3, kf: Keyframe) -> SE3:
        """A round object's estimate turned to the spin it had at keyframe ``kf`` (``regrounding.align_spin``)."""
        bounds, demo = self.obstacles.get(name), kf.object_poses.get(name)
        if bounds is None or not bounds.round_about_z or demo is None:
            return T_robot_object
        return align_spin(T_robot_object, demo.to_se3())


__all__ = ["OCCLUDER_M", "ReferencePoses"]

"""What the verifier checks at a knot, from the schedule and the attempt.

Each arm's object and where it should be; how every object no hand holds, and every one held upright, should
stand.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from praxis_cli.geometry import SE3, Side
from praxis_cli.perception.objects.base import ObjectEstimate
from praxis_cli.runtime.attempt import AttemptState
from praxis_cli.runtime.regrounding import relative_pose
from praxis_cli.runtime.schedule import Schedule
from praxis_cli.runtime.verifier import Expectation


def knot_expectations(schedule: Schedule, k: int, attempt: AttemptState,
                      estimate: ObjectEstimate) -> tuple[Expectation, ...]:
    """One ``Expectation`` per arm with a keyframe at knot ``k`` whose object it can check.

    A held object is expected where the grasp the robot achieved puts it (not the person's); an object at rest
    where it was grounded; an object the other hand carries is not this arm's to check.
    """
    out = []
    for side, i in schedule.knots[k].keyframes.items():
        kf, anchor = schedule.keyframes[side][i], schedule.anchors[side][i]
        if anchor.object is None or kf.T_object_ee is None:
            continue
        T_demo_object = kf.object_poses.get(anchor.object)
        T_ee_object = (relative_pose(T_demo_object.to_se3(), kf.T_robot_ee.to_se3()).inverse()
                       if T_demo_object is not None else kf.T_object_ee.to_se3().inverse())
        # A hand that has begun to open still holds what it carried: a compiled release opens over
        # several keyframes, and its partly open one was checked through the person's grasp (46 mm off).
        held = attempt.in_hand.get(side) or (attempt.releasing.get(side) if anchor.held else None)
        holds_it = held is not None and held[0] == anchor.object
        if holds_it:
            T_ee_object = held[1]
        rest = attempt.grounded.get((side, anchor.anchor_index), estimate.poses.get(anchor.object))
        moving = anchor.anchor_index != i
        if rest is None or (moving and not (anchor.held or holds_it)):
            continue
        up = None if T_demo_object is None else T_demo_object.to_se3().rotation.as_matrix()[:, 2]
        out.append(Expectation(side, anchor.object, moving, T_ee_object, rest, up))
    return tuple(out)


UPRIGHT_RAD = float(np.deg2rad(30.0))
"""A held object whose demonstrated z axis lies within this of vertical is carried upright (a cup) [rad]."""


def standing_attitudes(schedule: Schedule, k: int, attempt: AttemptState) -> dict[str, np.ndarray]:
    """Object -> its z axis (3,) in the robot frame where the demonstration last had it by knot ``k``.

    For every object of the skill that no hand holds or is letting go of now, and every held one the
    demonstration carries upright then (within ``UPRIGHT_RAD`` of vertical; a pouring bottle is not); the
    demonstrated pose is the one at the latest keyframe (either arm) at or before the knot's time that saw the
    object, else its first.
    """
    held = {h[0] for h in (*attempt.in_hand.values(), *attempt.releasing.values())}
    t_s = schedule.knots[k].t_s
    keyframes = sorted((kf for side in schedule.sides for kf in schedule.keyframes[side]), key=lambda kf: kf.t_s)
    out: dict[str, np.ndarray] = {}
    for kf in keyframes:
        for name, pose in kf.object_poses.items():
            if name not in out or kf.t_s <= t_s:
                out[name] = pose.to_se3().rotation.as_matrix()[:, 2]
    return {n: z for n, z in out.items() if n not in held or z[2] >= np.cos(UPRIGHT_RAD)}


def held_poses(attempt: AttemptState, T_robot_ee: Mapping[Side, SE3]) -> dict[str, SE3]:
    """Object -> where its hand's hold puts it now (``T_robot_ee @ T_ee_object``), for every object in a hand."""
    return {name: T_robot_ee[side] @ T_ee_object for side, (name, T_ee_object) in attempt.in_hand.items()}


__all__ = ["UPRIGHT_RAD", "held_poses", "knot_expectations", "standing_attitudes"]

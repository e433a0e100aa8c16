"""Choosing the manipulation height: the pelvis drop at which the skill's keyframes are reachable.

A demonstration is recorded at a person's height; the G1's arms are shorter and its pelvis stands at
0.793 m, so keyframes near a table top can lie out of reach at the demonstrated height (praxis's human
grasps at 0.74 m tables miss by 3-5 cm). Posture calibration can lower the pelvis (HOMIE's height command):
every keyframe re-grounded on an object then rises in the robot frame by the drop. :func:`reach_drop` tries
drops in ``step_m`` increments and returns the smallest one at which every object-anchored keyframe solves
its IK (or the one with the most solved, ties to the smaller drop), plus a margin. Keyframes without a
reference object are robot-frame poses and do not move. The objects are also shifted in x, y to where
calibration will put them (the feature at (x_ref, y_ref)), so the check sees the geometry the robot will have.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from praxis_cli.geometry import SE3, Side
from praxis_cli.kinematics import ArmKinematics, IKOptions
from praxis_cli.kinematics.stance import DROP_STEP_M, MAX_PELVIS_DROP_M, lowest_reaching_drop, reached_count
from praxis_cli.runtime.clearance import ObjectBounds
from praxis_cli.runtime.grasp_mapping import mapped_target
from praxis_cli.schema import Skill


@dataclass(frozen=True)
class ReachChoice:
    """The chosen drop and how many anchored keyframes it reaches.

    Attributes:
        drop_m: How far to lower the pelvis below the demonstrated height [m] (>= 0).
        reached: Anchored keyframes whose IK converges at that drop.
        total: Anchored keyframes checked.
        reached_at_zero: ... at no drop.
    """

    drop_m: float
    reached: int
    total: int
    reached_at_zero: int


def _anchored(skill: Skill, wrap_shift_m: float, wrap_clearance_m: float,
              objects: Mapping[str, ObjectBounds]) -> list[tuple[Side, SE3]]:
    """Each object-anchored keyframe's EE target as the runner will solve it (wrap grasps mapped)."""
    out = []
    for side, kfs in ((Side.LEFT, list(skill.arms.left)), (Side.RIGHT, list(skill.arms.right))):
        for i, kf in enumerate(kfs):
            name = kf.reference_object
            if name is None or kf.T_object_ee is None:
                continue
            T_object = kf.T_robot_ee.to_se3() @ kf.T_object_ee.to_se3().inverse()
            round_object = (T_object, objects[name]) if name in objects else None
            T = mapped_target(kf.T_robot_ee.to_se3(), kfs, i, wrap_shift_m, wrap_clearance_m, round_object)
            out.append((side, T))
    return out


def reach_drop(
    skill: Skill,
    kin: ArmKinematics,
    options: IKOptions,
    planar_shift_m: Sequence[float] | Callable[[float], Sequence[float]] = (0.0, 0.0),
    max_drop_m: float = MAX_PELVIS_DROP_M,
    step_m: float = DROP_STEP_M,
    margin_m: float = 0.04,
    wrap_shift_m: float = 0.0,
    wrap_clearance_m: float = 0.0,
    objects: Mapping[str, ObjectBounds] | None = None,
) -> ReachChoice:
    """The smallest pelvis drop at which every object-anchored keyframe is reachable (see the module docstring).

    Args:
        skill: The skill.
        kin: Arm kinematics.
        options: IK settings (the run's own, so that the check and the execution agree).
        planar_shift_m: (dx, dy) the calibration will move the objects by in the robot frame [m], or a
            function of the drop that gives it (the standoff from the table depends on the drop, ``standoff.py``).
        max_drop_m: Largest drop allowed (0.793 m standing down to HOMIE's 0.60 m) [m].
        step_m: Spacing of the candidate drops [m].
        margin_m: Extra drop beyond the smallest reaching one (within ``max_drop_m``), so that no keyframe sits
            at the edge of the workspace where the wrist runs into its limits [m].
        wrap_shift_m: The run's grasp mapping along the EE x (``grasp_mapping.mapped_target``) [m].
        wrap_clearance_m: ... and along its z [m].
        objects: Object name -> bounds, for the runner's unrolling of wraps of round objects.
    """
    keyframes = [(str(side), T) for side, T in _anchored(skill, wrap_shift_m, wrap_clearance_m, objects or {})]

    def shift(drop: float) -> np.ndarray:
        planar = planar_shift_m(drop) if callable(planar_shift_m) else planar_shift_m
        return np.array([*(float(v) for v in planar), drop])

    best = lowest_reaching_drop(kin, keyframes, options, shift, max_drop_m, step_m)
    all_reached = best.reached == len(keyframes)
    drop = min(best.drop_m + margin_m, max_drop_m) if all_reached else best.drop_m
    reached = reached_count(kin, keyframes, shift(drop), options) if drop != best.drop_m else best.reached
    if reached < best.reached:
        drop, reached = best.drop_m, best.reached
    at_zero = best.reached_at_zero
    return ReachChoice(drop, reached, len(keyframes), at_zero)


__all__ = ["ReachChoice", "reach_drop"]

"""The manipulation stance: how far the pelvis is lowered below its standing height so that targets are reachable.

A person demonstrates at a human height; the G1's arms are shorter and its pelvis stands at 0.793 m, so
table-top grasps can lie out of reach at the standing height. HOMIE's height command lowers the pelvis:
in the robot (pelvis) frame every target on an object then rises by the drop. :func:`lowest_reaching_drop`
tries drops in steps and returns the smallest one at which the most targets converge. Compile uses it to
choose the stance a skill is verified at (``Robot.pelvis_drop_m``), the runtime to choose the height
posture calibration goes to (``runtime/reach.py``, which also shifts the targets where calibration will put
the objects).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from praxis_cli.geometry import SE3
from praxis_cli.kinematics.ik import ArmKinematics, IKOptions

MAX_PELVIS_DROP_M = 0.19
"""Largest pelvis drop praxis asks for [m]: 0.793 m standing down to 0.60 m, inside HOMIE's trained height
range of 0.24-0.74 m below its 0.74 m target (robot-facts.md 5)."""
DROP_STEP_M = 0.02
"""Spacing of the candidate drops [m]."""


@dataclass(frozen=True)
class DropSearch:
    """The outcome of :func:`lowest_reaching_drop`.

    Attributes:
        drop_m: The smallest drop with the most converged targets [m] (>= 0).
        reached: Targets that converge at that drop.
        total: Targets checked.
        reached_at_zero: ... at no drop.
    """

    drop_m: float
    reached: int
    total: int
    reached_at_zero: int


def reached_count(kin: ArmKinematics, targets: Sequence[tuple[str, SE3]], shift: np.ndarray,
                  options: IKOptions) -> int:
    """How many ``(side, T_robot_ee)`` targets converge when moved by ``shift`` (3,) [m], warm-started per arm."""
    count, warm = 0, {}
    for side, T in targets:
        target = SE3.from_rotation_translation(T.rotation, T.translation + shift)
        result = kin.solve_ik(target, side, warm.get(side), options)
        if result.success:
            warm[side] = np.array(result.q)
            count += 1
    return count


def lowest_reaching_drop(
    kin: ArmKinematics,
    targets: Sequence[tuple[str, SE3]],
    options: IKOptions,
    shift_at: Callable[[float], np.ndarray] | None = None,
    max_drop_m: float = MAX_PELVIS_DROP_M,
    step_m: float = DROP_STEP_M,
) -> DropSearch:
    """The smallest pelvis drop at which every target (or the most of them) converges.

    Args:
        kin: Arm kinematics.
        targets: ``(side, T_robot_ee)`` at the standing height, in order per arm (each solve is warm-started
            from the arm's previous converged one).
        options: IK settings.
        shift_at: Drop [m] -> the (3,) shift of every target [m]; default ``(0, 0, drop)``.
        max_drop_m: Largest drop tried [m].
        step_m: Spacing of the drops tried [m].
    """
    shift_at = shift_at or (lambda drop: np.array([0.0, 0.0, drop]))
    best: tuple[int, float] | None = None
    at_zero = 0
    for drop in np.arange(0.0, max_drop_m + 1e-9, step_m):
        n = reached_count(kin, targets, shift_at(float(drop)), options)
        at_zero = n if drop == 0.0 else at_zero
        if best is None or n > best[0]:
            best = (n, float(drop))
        if n == len(targets):
            break
    assert best is not None
    return DropSearch(best[1], best[0], len(targets), at_zero)


__all__ = ["DROP_STEP_M", "MAX_PELVIS_DROP_M", "DropSearch", "lowest_reaching_drop", "reached_count"]

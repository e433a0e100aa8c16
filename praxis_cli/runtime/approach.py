"""The straight final approach into a grasp: the last centimetres along the palm normal, in Cartesian space.

A joint-space segment from the demonstrated pre-grasp to the grasp pose sweeps the hand on an arc, and a
demonstrated pre-grasp can be anywhere (behind and above the object). Before a keyframe where the hand
then closes, the runtime instead moves to a pre-grasp ``APPROACH_M`` back along the grasp's palm normal
(``{side}_ee`` z) and from there straight in: a polyline of IK solutions ``STEP_M`` apart, played as one
trapezoidal path (:func:`praxis_cli.runtime.trajectory.plan_path`).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from praxis_cli.geometry import SE3, interpolate
from praxis_cli.kinematics import ArmKinematics, IKOptions
from praxis_cli.runtime.regrounding import closed_flags
from praxis_cli.schema import Keyframe

APPROACH_M = 0.10
"""Length of the straight approach along the palm normal before a grasp [m]: the opposed Revo2 thumb stands
9.7 cm out of the palm, and it is turned at the pre-grasp (``waypoints.arm_hand_rows``)."""
STEP_M = 0.01
"""Spacing of the IK samples along the approach [m]."""
SAME_POSE_M = 0.015
"""Keyframes closer than this are the same hand pose (waiting or closing in place) [m]. A person's wrist
creeps while the hand closes: 6 mm between arriving at the Hand Over cup and the closed grasp (sample demo,
ground-truth hands), and a scripted demonstration has no two distinct keyframes within 2 cm."""
LINE_TOLERANCE_M = 3e-4
"""IK position tolerance of the approach samples [m]."""
LINE_TOLERANCE_RAD = 3e-3
"""IK rotation tolerance of the approach samples [rad]."""
MAX_PATH_STEP_RAD = 0.3
"""Largest joint change between consecutive path samples [rad]: beyond it the IK jumped to another branch
(a Pour Water carry path had a 1.73 rad step and its move took 65 s); healthy samples move 0.04-0.07 rad."""


def is_grasp_approach(keyframes: list[Keyframe], i: int) -> bool:
    """Whether keyframe ``i`` is where the open hand arrives to grasp.

    Its hand is open (:func:`praxis_cli.runtime.regrounding.closed_flags`), a later keyframe at the same pose
    (the hand waits and closes in place) is closed, and the previous keyframe is elsewhere (farther than
    ``SAME_POSE_M``): the hand arrives there. (This was "more than half the approach away", 2 cm when the
    approach was 4 cm; at 10 cm it missed Hand Over's left hand taking the cup, which MediaPipe sees arrive
    from 3-4 cm, after losing it for 0.8 s.)
    """
    closed = closed_flags(keyframes)
    if i == 0 or closed[i]:
        return False
    T_i = keyframes[i].T_robot_ee.to_se3()
    if _distance(keyframes[i - 1].T_robot_ee.to_se3(), T_i) <= SAME_POSE_M:
        return False
    for j in range(i + 1, len(keyframes)):
        if _distance(keyframes[j].T_robot_ee.to_se3(), T_i) > SAME_POSE_M:
            return False
        if closed[j]:
            return True
    return False


def approach_poses(T_from: SE3, T_grasp: SE3, approach_m: float = APPROACH_M, step_m: float = STEP_M) -> list[SE3]:
    """EE poses from ``T_from`` (excluded) to the pre-grasp, then straight along the palm normal to ``T_grasp``."""
    T_pre = T_grasp @ SE3.from_translation((0.0, 0.0, -approach_m))
    n_pre = max(1, math.ceil(_distance(T_from, T_pre) / (2.0 * step_m)))
    n_in = straight_samples(approach_m, step_m)
    out = [interpolate(T_from, T_pre, j / n_pre) for j in range(1, n_pre + 1)]
    out += [T_grasp @ SE3.from_translation((0.0, 0.0, -approach_m * (1.0 - j / n_in))) for j in range(1, n_in + 1)]
    return out


CARRY_STEP_M = 0.02
"""Spacing of the IK samples of a carrying hand's move [m]."""
CARRY_STEP_RAD = 0.1
"""... and their largest turn [rad]."""


def carry_poses(T_from: SE3, T_to: SE3, step_m: float = CARRY_STEP_M, step_rad: float = CARRY_STEP_RAD) -> list[SE3]:
    """EE poses from ``T_from`` (excluded) to ``T_to`` on the straight line, the rotation slerped.

    A joint-space segment between two IK solutions of an upright held bottle passes through other hand
    orientations (the redundant arm's wrist turned 1 rad on the way): the bottle tipped 14 deg and fell out.
    """
    shift, turn = T_from.distance_to(T_to)
    n = max(1, math.ceil(shift / step_m), math.ceil(turn / step_rad))
    return [interpolate(T_from, T_to, j / n) for j in range(1, n + 1)]


def straight_samples(approach_m: float = APPROACH_M, step_m: float = STEP_M) -> int:
    """How many of :func:`approach_poses`' poses lie on the straight part (the last ones)."""
    return max(1, math.ceil(approach_m / step_m))


def joint_path(kin: ArmKinematics, side: str, q_start: np.ndarray, poses: list[SE3],
               options: IKOptions) -> np.ndarray | None:
    """(m + 1, 7) joint waypoints from ``q_start`` through the IK of ``poses`` (warm-started in order).

    Each sample is solved to ``LINE_TOLERANCE_M`` / ``LINE_TOLERANCE_RAD`` (the run's keyframe tolerance,
    2 mm, would let the line wobble by that much), falling back to ``options`` where that does not converge.
    None when one of them does not converge at all, or when the IK jumps to another branch between two of the
    poses (a joint moves more than ``MAX_PATH_STEP_RAD``; the move onto the first pose may be any length, a
    robot pre-grasp is one such move): the caller keeps the joint-space segment.
    """
    tight = replace(options, position_tolerance_m=min(options.position_tolerance_m, LINE_TOLERANCE_M),
                    rotation_tolerance_rad=min(options.rotation_tolerance_rad, LINE_TOLERANCE_RAD), max_restarts=0)
    q, out = np.asarray(q_start, float), [np.asarray(q_start, float)]
    for k, T in enumerate(poses):
        result = kin.solve_ik(T, side, q, tight)
        if not result.success:
            result = kin.solve_ik(T, side, q, options)
        if not result.success or (k > 0 and np.abs(np.asarray(result.q) - q).max() > MAX_PATH_STEP_RAD):
            return None
        q = np.array(result.q)
        out.append(q)
    return np.array(out)


def _distance(a: SE3, b: SE3) -> float:
    return float(np.linalg.norm(a.translation - b.translation))


__all__ = ["APPROACH_M", "LINE_TOLERANCE_M", "LINE_TOLERANCE_RAD", "MAX_PATH_STEP_RAD", "SAME_POSE_M", "STEP_M",
           "approach_poses", "is_grasp_approach", "joint_path", "straight_samples"]

"""Keep the hand's rate limit after verification drops arm keyframes.

Keyframe selection splits every motor-command change into steps of at most ``CompileOptions.max_motor_step``
(350); when verification drops an unreachable keyframe in the middle of a grasp, its neighbours may differ by
more than the check's limit (400, ``praxis_cli.kinematics.hand.DEFAULT_MAX_STEP``). A dropped keyframe is
then restored as a hand-only keyframe: its time, frame, step, interaction, object poses and hand command are
kept, its arm pose is replaced by the pose on the segment between its verified neighbours at its time (where
the arm goes anyway between them), and the replacement is recorded as a repair.
"""

from __future__ import annotations

import numpy as np

from praxis_cli.geometry import interpolate
from praxis_cli.schema import Keyframe, Pose, SkillV1, Verification


def _step(a: Keyframe, b: Keyframe) -> float:
    return float(np.max(np.abs(np.subtract(a.motor_commands, b.motor_commands))))


def _hand_only(kf: Keyframe, before: Keyframe, after: Keyframe) -> Keyframe:
    """``kf`` with its arm pose on the segment between ``before`` and ``after`` at its time."""
    s = (kf.t_s - before.t_s) / max(after.t_s - before.t_s, 1e-9)
    T = interpolate(before.T_robot_ee.to_se3(), after.T_robot_ee.to_se3(), float(s))
    pos, rot = kf.T_robot_ee.to_se3().distance_to(T)
    T_object_ee = None
    if kf.reference_object is not None and kf.reference_object in kf.object_poses:
        T_object_ee = Pose.from_se3(kf.object_poses[kf.reference_object].to_se3().inverse() @ T)
    note = (f"restored for the hand's rate limit: arm pose on the segment between its neighbours, "
            f"{pos * 1e3:.1f} mm / {np.degrees(rot):.1f} deg from the demonstrated one")
    verification = Verification(reached=False, position_error_m=0.0, rotation_error_rad=0.0, within_limits=False,
                                collision_free=False, min_clearance_m=0.0, hand_ok=True, repaired=True,
                                repair_position_m=pos, repair_rotation_rad=rot, reasons=[note])
    return kf.model_copy(update={"T_robot_ee": Pose.from_se3(T), "T_object_ee": T_object_ee, "ik": None,
                                 "verification": verification})


def _best_split(before: Keyframe, after: Keyframe, dropped: list[Keyframe]) -> Keyframe | None:
    """The dropped keyframe between the two whose hand command splits their change most evenly."""
    inside = [k for k in dropped if before.t_s < k.t_s < after.t_s]
    if not inside:
        return None
    return min(inside, key=lambda k: (max(_step(before, k), _step(k, after)), k.t_s))


def restore_hand_steps(keyframes: list[Keyframe], dropped: list[Keyframe], max_step: float) -> list[Keyframe]:
    """One arm's keyframes (time order) with dropped ones restored where the hand would step > ``max_step``."""
    out, pool = list(keyframes), sorted(dropped, key=lambda k: k.t_s)
    k = 0
    while k < len(out) - 1:
        pick = _best_split(out[k], out[k + 1], pool) if _step(out[k], out[k + 1]) > max_step else None
        if pick is None:
            k += 1
            continue
        pool.remove(pick)
        out.insert(k + 1, _hand_only(pick, out[k], out[k + 1]))
    return out


def restore_skill_hand_steps(skill: SkillV1, dropped: dict[str, list[Keyframe]], max_step: float) -> SkillV1:
    """The skill with :func:`restore_hand_steps` applied to both arms."""
    arms = {side: restore_hand_steps(getattr(skill.arms, side), dropped.get(side, []), max_step)
            for side in ("left", "right")}
    return skill.model_copy(update={"arms": skill.arms.model_copy(update=arms)})


__all__ = ["restore_hand_steps", "restore_skill_hand_steps"]

"""The last verification pass of compile: hand commands within the step limit, paths free of self-collision.

Keyframe repair (``repair.py``) makes every keyframe feasible on its own; two checks of ``praxis validate`` look
between keyframes. With both arms seen in a demonstration (a hand-over: the hands a few centimetres apart)
the joint-space path between two feasible instants can still collide, and a closure seen between two
keyframes can exceed the motor-step limit. Here:

- a motor command that changes by more than ``max_motor_step`` from the previous keyframe is limited to that
  step (the rest of the closure follows at the next keyframe), the hand's rate limit the check enforces; the
  keyframe's hand angles become the ones of the limited command;
- a colliding path drops the keyframe that ends it (of the arm with a keyframe at that instant; never an arm's
  first or last keyframe), up to ``max_drops`` times, each recorded as a drop with the path's reason.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from praxis_cli.kinematics.hand import angles_from_motors
from praxis_cli.schema import Keyframe, SkillV1
from praxis_cli.verification import CheckOptions, SkillReport, check_skill


def limit_motor_steps(skill: SkillV1, max_step: float) -> SkillV1:
    """``skill`` with each hand command moved at most ``max_step`` units from the previous keyframe's."""
    arms = {side: _limited(list(getattr(skill.arms, side)), max_step) for side in ("left", "right")}
    return skill.model_copy(update={"arms": skill.arms.model_copy(update=arms)})


def _limited(keyframes: list[Keyframe], max_step: float) -> list[Keyframe]:
    out: list[Keyframe] = []
    for kf in keyframes:
        if out:
            prev = np.asarray(out[-1].motor_commands, dtype=float)
            step = np.clip(np.asarray(kf.motor_commands, dtype=float) - prev, -max_step, max_step)
            motors = [int(v) for v in np.rint(prev + step)]
            if motors != list(kf.motor_commands):
                angles = [round(float(a), 4) for a in angles_from_motors(motors)]
                kf = kf.model_copy(update={"motor_commands": motors, "hand_angles_deg": angles})
        out.append(kf)
    return out


def _ending_keyframe(skill: SkillV1, t_end: float) -> tuple[str, int] | None:
    """The (side, index) of a keyframe at ``t_end`` that may be dropped: not its arm's first or last."""
    for side in ("left", "right"):
        kfs = getattr(skill.arms, side)
        for i, kf in enumerate(kfs):
            if abs(kf.t_s - t_end) < 1e-9 and 0 < i < len(kfs) - 1:
                return side, i
    return None


def drop_colliding_paths(skill: SkillV1, report: SkillReport, check: CheckOptions, kin: Any, checker: Any,
                         max_drops: int = 12) -> tuple[SkillV1, SkillReport, list[tuple[str, Keyframe, str]]]:
    """Drop the keyframes ending colliding paths until every path is free (or ``max_drops``).

    Returns:
        The skill, its report, and (side, dropped keyframe, reason) per drop.
    """
    dropped: list[tuple[str, Keyframe, str]] = []
    for _ in range(max_drops):
        found = next(((p, t) for p in report.paths if not p.collision_free
                      for t in [_ending_keyframe(skill, p.t_end_s)] if t is not None), None)
        if found is None:
            break
        bad, (side, i) = found
        kfs = list(getattr(skill.arms, side))
        reason = f"path {bad.t_start_s:.2f}-{bad.t_end_s:.2f} s: " + "; ".join(bad.reasons)
        dropped.append((side, kfs.pop(i), reason))
        skill = skill.model_copy(update={"arms": skill.arms.model_copy(update={side: kfs})})
        report = check_skill(skill, options=check, kin=kin, checker=checker)
    return skill, report, dropped


__all__ = ["drop_colliding_paths", "limit_motor_steps"]

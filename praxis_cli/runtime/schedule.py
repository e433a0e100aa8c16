"""A skill as one time-ordered schedule of knots that both arms reach together.

The knots are the union of the two arms' keyframe times. At a knot where an arm has no keyframe its joint
target is interpolated (by time) between its neighbouring keyframes' targets; before its first keyframe it
holds its starting posture, after its last one its last target. Hand motor commands are interpolated the
same way. Each knot belongs to the task step of its keyframe(s).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from praxis_cli.geometry import Side
from praxis_cli.runtime.approach import is_grasp_approach
from praxis_cli.runtime.regrounding import CLOSED_SUM, Anchor, anchors, closed_sum, hold_closure, hysteresis
from praxis_cli.schema import Keyframe, Skill

_SAME_TIME_S = 1e-6
OPENING_UNITS = 200
"""A drop of the motor sum larger than this between knots is an opening (release) [units]."""


@dataclass(frozen=True)
class Knot:
    """One synchronised target of the schedule.

    Attributes:
        t_s: Demonstration time [s].
        step: Task step name.
        keyframes: Side -> index into that arm's keyframe list, for arms with a keyframe here.
    """

    t_s: float
    step: str
    keyframes: dict[Side, int]


@dataclass(frozen=True)
class Schedule:
    """The knots of a skill and per arm its keyframes, re-grounding anchors and closure levels.

    ``closed_units``: the motor sum at which the arm's hand closes (``regrounding.closed_sum``; it opens below
    ``CLOSED_SUM``, :meth:`closed_at`); ``hold_units``: its hold closure (``regrounding.hold_closure``) [units].
    """

    knots: tuple[Knot, ...]
    keyframes: dict[Side, list[Keyframe]]
    anchors: dict[Side, list[Anchor]]
    closed_units: dict[Side, float]
    hold_units: dict[Side, float]

    @property
    def sides(self) -> tuple[Side, ...]:
        """Arms with at least one keyframe."""
        return tuple(s for s in Side if self.keyframes[s])

    def steps(self) -> list[str]:
        """Step names in schedule order (each once)."""
        out: list[str] = []
        for k in self.knots:
            if k.step not in out:
                out.append(k.step)
        return out

    def motors(self, side: Side, k: int) -> np.ndarray:
        """(6,) feed-forward motor command of ``side`` at knot ``k`` (interpolated in time)."""
        kfs = self.keyframes[side]
        if not kfs:
            return np.zeros(6)
        times = np.array([kf.t_s for kf in kfs])
        values = np.array([kf.motor_commands for kf in kfs], dtype=float)
        t = self.knots[k].t_s
        return np.array([np.interp(t, times, values[:, j]) for j in range(6)])

    @functools.cached_property
    def _closed(self) -> dict[Side, list[bool]]:
        sums = {s: [float(self.motors(s, k).sum()) for k in range(len(self.knots))] for s in Side}
        return {s: hysteresis(sums[s], self.closed_units[s]) for s in Side}

    def closed_at(self, side: Side, k: int) -> bool:
        """Whether ``side``'s interpolated hand command at knot ``k`` is closed (``regrounding.hysteresis``)."""
        return self._closed[side][k]

    def hand_closed_after(self, side: Side, k: int) -> bool:
        """Whether the demonstrated closure is complete at knot ``k`` and the next segment does not open.

        It opens when it falls more than ``OPENING_UNITS`` below the lesser of the command at ``k`` and the
        arm's hold closure: a grip estimated firmer than the arm's hold for a moment (MediaPipe's right hand on
        Pour Water's bottle, 5149 units against 3895, back to 3895 over 1 s) relaxes without letting go.
        """
        now = float(self.motors(side, k).sum())
        nxt = float(self.motors(side, k + 1).sum()) if k + 1 < len(self.knots) else now
        return self.closed_at(side, k) and nxt >= min(now, self.hold_units[side]) - OPENING_UNITS


def build_schedule(skill: Skill) -> Schedule:
    """The schedule of a skill (see the module docstring)."""
    keyframes = {Side.LEFT: list(skill.arms.left), Side.RIGHT: list(skill.arms.right)}
    entries = sorted((kf.t_s, side, i) for side in Side for i, kf in enumerate(keyframes[side]))
    knots: list[Knot] = []
    for t, side, i in entries:
        if knots and t - knots[-1].t_s <= _SAME_TIME_S and side not in knots[-1].keyframes:
            knots[-1].keyframes[side] = i
            continue
        knots.append(Knot(t, keyframes[side][i].step, {side: i}))
    return Schedule(tuple(knots), keyframes, {s: anchors(keyframes[s]) for s in Side},
                    {s: closed_sum(keyframes[s]) for s in Side}, {s: hold_closure(keyframes[s]) for s in Side})


def interpolate_targets(
    schedule: Schedule, side: Side, solved: dict[int, np.ndarray], start: np.ndarray, k: int
) -> np.ndarray:
    """Joint target (7,) of ``side`` at knot ``k`` from the solved targets of its keyframes (index -> q).

    Keyframes not yet solved are ignored; before the first solved one the arm holds ``start``. Before a
    grasp approach (``approach.is_grasp_approach``) the arm waits at the pre-grasp: its straight approach
    starts from there at the approach's own knot. Interpolated toward the grasp at the other arm's knots, a
    Pour Water hand compiled from the demonstration swung its turned thumb into the bottle and tipped it.
    """
    t = schedule.knots[k].t_s
    kfs = schedule.keyframes[side]
    known = sorted((kfs[i].t_s, i, q) for i, q in solved.items())
    if not known:
        return np.asarray(start, float)
    if t <= known[0][0]:
        first_t = kfs[0].t_s
        return np.asarray(start if t < first_t else known[0][2], float)
    for (t0, _, q0), (t1, i1, q1) in zip(known, known[1:], strict=False):
        if t0 <= t <= t1:
            hold = t1 - t0 <= _SAME_TIME_S or (t < t1 and is_grasp_approach(kfs, i1))
            s = 0.0 if hold else (t - t0) / (t1 - t0)
            return (1.0 - s) * q0 + s * q1
    return np.asarray(known[-1][2], float)


def neighbours(schedule: Schedule, side: Side, k: int) -> list[int | None]:
    """Indices of ``side``'s keyframes just before and just after knot ``k`` (None when absent)."""
    t = schedule.knots[k].t_s
    times = [kf.t_s for kf in schedule.keyframes[side]]
    before = [i for i, tk in enumerate(times) if tk <= t]
    after = [i for i, tk in enumerate(times) if tk > t]
    return [before[-1] if before else None, after[0] if after else None]


def held_over(schedule: Schedule, side: Side, j: int) -> bool:
    """Whether another arm's knot comes between ``side``'s keyframe ``j`` and its next: the arm waits over it.

    Where it does, the approach from a robot pre-grasp (``AttemptState.waits``) starts its IK from the wait,
    where the arm is; without one, from keyframe ``j``'s own solution, so the scripted skills' targets are as
    before the waits (stored as the solution, the wait moved them and scripted Hand Over went 31 -> 29 of 33).
    """
    kfs = schedule.keyframes[side]
    if j + 1 >= len(kfs):
        return False
    t0, t1 = kfs[j].t_s, kfs[j + 1].t_s
    return any(t0 < knot.t_s < t1 and side not in knot.keyframes for knot in schedule.knots)


__all__ = ["CLOSED_SUM", "Knot", "OPENING_UNITS", "Schedule", "build_schedule", "held_over", "interpolate_targets",
           "neighbours"]

"""What one pass over a skill's schedule knows, and where a recovery restarts it.

The paper's recovery restarts a failed skill from its first keyframe. Restarted that way, a hand still
holding what an earlier step picked opens at the first knot and drops it (Pour Water's cup fell each time the
bottle grasp failed). With ``RunConfig.retry_from == "step"`` the restart goes back to the first knot of the
failed step instead, provided every hand closed going into that step still holds its object; otherwise to the
skill's first knot, as the paper does.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from praxis_cli.geometry import SE3, Side
from praxis_cli.runtime.schedule import Schedule
from praxis_cli.runtime.verifier import FALLEN_RAD

HOLD_TOLERANCE_M = 0.05
"""A held object farther than this from where its measured grasp puts it is no longer held [m]."""
HOLD_TILT_RAD = float(np.deg2rad(30.0))
"""... or with its z axis turned more than this from there (the verifier's failure bound on a carry) [rad]."""


@dataclass(frozen=True)
class AttemptOutcome:
    """How one pass over a schedule ended.

    Attributes:
        completed_knots: Knots reached and accepted (counted from the schedule's first knot).
        failed_knot: Index of the knot that failed, or None when every knot passed.
        reason: Why it failed (or "").
        abort: True when the failure must stop the run (stale perception), not trigger a retry.
        ends_unverified: Every knot passed, the last only because its checks stayed uncertain.
    """

    completed_knots: int
    failed_knot: int | None
    reason: str = ""
    abort: bool = False
    ends_unverified: bool = False


class Release(NamedTuple):
    """Where a hand opened to let go of an object.

    Attributes:
        object: The object let go of.
        T_robot_ee: The measured EE pose once the hand had opened.
        T_robot_ee_demo: The demonstrated EE pose of that knot's keyframe.
        step: That keyframe's step.
        T_robot_object: Where the object was when the hand let go of it.
    """

    object: str
    T_robot_ee: SE3
    T_robot_ee_demo: SE3
    step: str
    T_robot_object: SE3


@dataclass
class AttemptState:
    """Targets and holds of the pass under way.

    Attributes:
        grounded: (side, keyframe index) -> the object pose that keyframe was re-grounded on.
        solved: Side -> keyframe index -> its IK solution (7,) [rad].
        waits: Side -> keyframe index -> the posture (7,) [rad] that replaced that keyframe's target: the
            robot's pre-grasp (``SkillRunner._use_robot_pregrasps``; the arm waits there until its approach, warm
            starts: ``schedule.held_over``), or where a hand done with the objects waits clear of them
            (``ViaPlanner.waiting``).
        in_hand: Side -> (object, measured ``T_ee_object``) of what that hand holds now (set after its closure).
        releasing: Side -> the last hold of a hand that opens on its way to the next knot: that knot's target
            keeps the object where the grasp holds it (the hand lets go in place, as demonstrated).
        put_down: Object -> where the hand that let go of it last held it (robot frame), for when its marker
            stays hidden afterwards.
        released: Side -> where a hand that let go of an object opened (``Release``), until it closes again: its
            keyframes of that step near the object follow the demonstrated motion from there
            (``retreat.release_relative``).
        knot_ee: Side -> EE target of the knot being planned (for objects the other hand carries).
        spins: (side, round object) -> the turn about the object's axis [rad] that side's keyframes on it are
            re-grounded with (``grounding.KeyframeTargets._spins``).
        put_down_shifts: (side, held object, object it is put down on) -> how far (3,) [m], level, the hand
            put the held object nearer the arm than demonstrated (``held_targets.put_down_offset``); its later
            keyframes of that put-down keep the object there.
    """

    grounded: dict[tuple[Side, int], SE3] = field(default_factory=dict)
    solved: dict[Side, dict[int, np.ndarray]] = field(default_factory=lambda: {s: {} for s in Side})
    waits: dict[Side, dict[int, np.ndarray]] = field(default_factory=lambda: {s: {} for s in Side})
    in_hand: dict[Side, tuple[str, SE3]] = field(default_factory=dict)
    releasing: dict[Side, tuple[str, SE3]] = field(default_factory=dict)
    put_down: dict[str, SE3] = field(default_factory=dict)
    released: dict[Side, Release] = field(default_factory=dict)
    knot_ee: dict[Side, SE3] = field(default_factory=dict)
    spins: dict[tuple[Side, str], float] = field(default_factory=dict)
    put_down_shifts: dict[tuple[Side, str, str], np.ndarray] = field(default_factory=dict)

    def hold(self, side: Side) -> tuple[str, SE3] | None:
        """What ``side``'s hand holds, or is letting go of on the way to the next knot (else None)."""
        return self.in_hand.get(side) or self.releasing.get(side)

    def resumed(self, schedule: Schedule, knot: int) -> AttemptState:
        """The state to restart at ``knot`` with: holds of hands closed going into it, targets from before it."""
        t = schedule.knots[knot].t_s
        before = {s: {i for i, kf in enumerate(schedule.keyframes[s]) if kf.t_s < t} for s in Side}
        holding = {s for s in Side if knot > 0 and schedule.hand_closed_after(s, knot - 1)}
        return AttemptState(
            grounded={key: T for key, T in self.grounded.items() if key[1] in before[key[0]]},
            solved={s: {i: q for i, q in self.solved[s].items() if i in before[s]} for s in Side},
            waits={s: {i: q for i, q in self.waits[s].items() if i in before[s]} for s in Side},
            in_hand={s: h for s, h in self.in_hand.items() if s in holding},
            spins={key: a for key, a in self.spins.items() if key[0] in holding},
        )


def step_start(schedule: Schedule, knot: int) -> int:
    """The first knot of the step that ``knot`` belongs to."""
    step = schedule.knots[knot].step
    j = knot
    while j > 0 and schedule.knots[j - 1].step == step:
        j -= 1
    return j


def holds_intact(state: AttemptState, schedule: Schedule, knot: int, T_robot_ee: dict[Side, SE3],
                 estimate: dict[str, SE3]) -> bool:
    """Whether every hand closed going into ``knot`` still holds its object where its grasp put it, upright."""
    for side in Side:
        if knot == 0 or not schedule.hand_closed_after(side, knot - 1):
            continue
        held = state.in_hand.get(side)
        if held is None or held[0] not in estimate:
            return False
        expected, now = T_robot_ee[side] @ held[1], estimate[held[0]]
        if float(np.linalg.norm(now.translation - expected.translation)) > HOLD_TOLERANCE_M:
            return False
        if expected.rotation.tilt_to(now.rotation) > HOLD_TILT_RAD:
            return False
    return True


def fallen_objects(first_seen: dict[str, SE3], estimate: dict[str, SE3]) -> dict[str, float]:
    """Name -> tilt [rad] of each perceived object lying more than ``FALLEN_RAD`` from its demonstrated attitude.

    ``first_seen``: each object's robot-frame pose where the demonstration first saw it; ``estimate``: the
    perceived poses now. A skill restarted from its first keyframe re-grounds its grasps on objects standing as
    demonstrated; it has no step that stands a fallen one up (Hand Over's cup, dropped on its side in a failed
    hand-over, lay 13-24 cm out of reach of every grasp, and the three retries ended in 20 ms).
    """
    tilts = {n: first_seen[n].rotation.tilt_to(T.rotation) for n, T in estimate.items() if n in first_seen}
    return {n: float(a) for n, a in tilts.items() if a > FALLEN_RAD}


__all__ = ["FALLEN_RAD", "HOLD_TILT_RAD", "HOLD_TOLERANCE_M", "AttemptOutcome", "AttemptState", "fallen_objects",
           "holds_intact", "step_start"]

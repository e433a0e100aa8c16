"""Check a whole skill offline: every keyframe through the kinematic and hand checks, and the paths between.

For each arm, keyframes are solved in order with IK warm-started from the stored solution (or the previous
keyframe's). Self-collision is checked for the whole robot at every keyframe instant, with the other arm and
hand where the skill has them at that time (joint-space interpolation between their keyframes, or the rest
posture), and sampled along the joint-space path between consecutive instants.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from praxis_cli.kinematics.collision import SelfCollisionChecker, without_hand_contacts
from praxis_cli.kinematics.hand import (
    DEFAULT_MAX_STEP,
    angles_within_limits,
    check_hand_command,
    mimic_violations,
    motors_from_angles,
)
from praxis_cli.kinematics.ik import ArmKinematics, IKOptions
from praxis_cli.kinematics.verify import check_path, set_arm, set_hand, solve_ik_collision_free
from praxis_cli.robots.assembly import FULL_JOINT_NAMES, SIDES
from praxis_cli.robots.revo2 import Revo2LimitSet
from praxis_cli.schema import Keyframe, Skill
from praxis_cli.verification.report import KeyframeResult, PathResult, SkillReport
from praxis_cli.verification.stance import at_stance


@dataclass(frozen=True)
class CheckOptions:
    """Settings of :func:`check_skill`.

    Attributes:
        ik: IK tolerances and restarts.
        motor_tolerance: Allowed difference between a stored motor command and the one the hand angles give.
        max_motor_step: Largest motor-command change between consecutive keyframes of one hand.
        path_step_rad: Largest joint motion between two path samples [rad].
        min_clearance_m: Clearance below which a configuration counts as colliding [m].
        with_waist: Solve IK with the waist joints too.
    """

    ik: IKOptions = IKOptions()
    motor_tolerance: int = 1
    max_motor_step: float = DEFAULT_MAX_STEP
    path_step_rad: float = 0.05
    min_clearance_m: float = 0.0
    with_waist: bool = False


@dataclass(frozen=True)
class _Solved:
    t_s: float
    q_arm: np.ndarray
    hand_deg: np.ndarray


def _hand_limit_set(skill: Skill) -> Revo2LimitSet:
    try:
        return Revo2LimitSet(skill.robot.hand_limits)
    except ValueError:
        return Revo2LimitSet.DESCRIPTION


def _hand_reasons(
    kf: Keyframe, previous: Keyframe | None, limit_set: Revo2LimitSet, options: CheckOptions
) -> list[str]:
    """Hand checks of one keyframe: angle limits, mimic relations, motor range, rate and angle consistency."""
    angles = np.asarray(kf.hand_angles_deg)
    reasons = [f"hand {r}" for r in angles_within_limits(angles, limit_set)] + list(mimic_violations(angles))
    prev_motors = None if previous is None else previous.motor_commands
    reasons += check_hand_command(kf.motor_commands, prev_motors, options.max_motor_step).reasons
    expected = motors_from_angles(angles, limit_set)
    off = np.abs(np.asarray(kf.motor_commands) - expected)
    if float(off.max()) > options.motor_tolerance:
        j = int(np.argmax(off))
        reasons.append(
            f"motor command {j} is {kf.motor_commands[j]}, the hand angles give {int(expected[j])}"
        )
    return reasons


def _solve_arm(
    kin: ArmKinematics,
    checker: SelfCollisionChecker,
    side: str,
    kf: Keyframe,
    warm: np.ndarray | None,
    options: CheckOptions,
):
    """Solve one keyframe: from its stored solution if it has one, else collision-aware from ``warm``."""
    stored = None
    if kf.ik is not None and tuple(kf.ik.joint_names) == kin.joint_names(side):
        stored = np.asarray(kf.ik.positions_rad)
    target = kf.T_robot_ee.to_se3()
    if stored is not None:
        result = kin.solve_ik(target, side, stored, options.ik)
    else:  # pick an arm configuration that keeps clear of the torso (the other arm at rest)
        alone = {s: [] for s in SIDES}
        alone[side] = [_Solved(kf.t_s, np.zeros(len(kin.joint_names(side))), np.asarray(kf.hand_angles_deg))]
        base = _full_configuration(kf.t_s, kin, alone)
        result, _ = solve_ik_collision_free(kin, checker, target, side, warm, base, options.ik)
    reasons = []
    if not result.success:
        reasons.append(
            f"IK did not reach the EE pose (position error {result.position_error_m * 1e3:.1f} mm, "
            f"rotation error {np.degrees(result.rotation_error_rad):.2f} deg)"
        )
    if kf.ik is not None and stored is None:
        reasons.append(
            f"stored IK joints {list(kf.ik.joint_names)} are not this arm's {list(kin.joint_names(side))}"
        )
    if stored is not None:
        if not kin.within_limits(stored, side):
            reasons.append(f"stored IK solution violates joint limits: {_limit_violation(kin, side, stored)}")
        miss = kin.forward(stored, side).distance_to(kf.T_robot_ee.to_se3())
        if miss[0] > 10 * options.ik.position_tolerance_m or miss[1] > 10 * options.ik.rotation_tolerance_rad:
            reasons.append(
                f"stored IK solution misses the EE pose by {miss[0] * 1e3:.1f} mm / {np.degrees(miss[1]):.2f} deg"
            )
    return result, reasons


def _limit_violation(kin: ArmKinematics, side: str, q: np.ndarray) -> str:
    lo, hi = kin.limits(side)
    j = int(np.argmax(np.maximum(lo - q, q - hi)))
    return f"{kin.joint_names(side)[j]} is {q[j]:.4f} rad, limits [{lo[j]:.4f}, {hi[j]:.4f}]"


def rest_arm_posture(kin: ArmKinematics, side: str) -> np.ndarray:
    """The posture an arm without keyframes holds (n,) [rad]: hanging beside the body, elbow a little bent."""
    roll = 0.25 if side == "left" else -0.25
    arm = np.array([0.0, roll, 0.0, 0.3, 0.0, 0.0, 0.0])
    return np.concatenate([np.zeros(3), arm]) if kin.with_waist else arm


def _state_at(t: float, solved: list[_Solved], rest: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Arm joints and hand angles of one side at time ``t``: interpolated between its keyframes, held outside."""
    if not solved:
        return rest, np.zeros(11)
    times = np.array([s.t_s for s in solved])
    q = np.stack([s.q_arm for s in solved])
    h = np.stack([s.hand_deg for s in solved])
    interp = lambda values: np.array([np.interp(t, times, values[:, j]) for j in range(values.shape[1])])  # noqa: E731
    return interp(q), interp(h)


def _full_configuration(t: float, kin: ArmKinematics, solved: dict[str, list[_Solved]]) -> np.ndarray:
    q_full = np.zeros(len(FULL_JOINT_NAMES))
    for side in SIDES:
        q_arm, hand = _state_at(t, solved[side], rest_arm_posture(kin, side))
        set_arm(q_full, kin, side, q_arm)
        set_hand(q_full, side, hand)
    return q_full


_LEG_LINKS = ("hip", "knee", "ankle")


def moves_with_arm(link: str, side: str) -> bool:
    """Whether a link is on ``side``'s arm or hand (shoulder to fingertips; not the legs, which stand still)."""
    return link.startswith(f"{side}_") and not any(part in link for part in _LEG_LINKS)


def _collision_reason(report, options: CheckOptions, side: str | None = None) -> str | None:
    """Why a configuration fails the collision check, or None; with ``side``, only pairs involving that arm.

    A keyframe of one arm is not failed by the other arm alone touching the body: that arm's own keyframes
    (or the path between them) carry that failure.
    """
    colliding = [(a, b) for a, b in report.colliding_pairs
                 if side is None or moves_with_arm(a, side) or moves_with_arm(b, side)]
    if colliding:
        pairs = ", ".join(f"{a}/{b}" for a, b in colliding)
        return f"self-collision between {pairs} (clearance {report.min_clearance_m * 1e3:.1f} mm)"
    involved = side is None or any(moves_with_arm(link, side) for link in report.closest_pair)
    if report.collision_free and report.min_clearance_m < options.min_clearance_m and involved:
        a, b = report.closest_pair
        return (
            f"clearance {report.min_clearance_m * 1e3:.1f} mm between {a}/{b}, "
            f"expected at least {options.min_clearance_m * 1e3:.1f} mm"
        )
    return None


def skill_checker() -> SelfCollisionChecker:
    """The self-collision checker of skill checks: every pair but those between the two hands.

    Contacts between the hands are the demonstration's (``collision.without_hand_contacts``); every other
    pair (an arm link with the body or with the other arm, a hand with the body) counts.
    """
    return SelfCollisionChecker(without_hand_contacts())


def check_skill(
    skill: Skill,
    source: str = "<skill>",
    options: CheckOptions = CheckOptions(),
    kin: ArmKinematics | None = None,
    checker: SelfCollisionChecker | None = None,
) -> SkillReport:
    """Check every keyframe of ``skill`` and the paths between them; see the module docstring.

    Contacts between the two hands are not counted (:func:`skill_checker`). A skill verified at a lowered
    stance (``robot.pelvis_drop_m``) is checked there (``stance.at_stance``).

    Returns:
        The report; it never raises for an infeasible skill (``report.valid`` is False instead).
    """
    skill = at_stance(skill)
    kin = kin or ArmKinematics(with_waist=options.with_waist)
    checker = checker or skill_checker()
    limit_set = _hand_limit_set(skill)
    solved: dict[str, list[_Solved]] = {side: [] for side in SIDES}
    partial: list[tuple[str, int, Keyframe, object, list[str], list[str]]] = []
    for side in SIDES:
        keyframes = getattr(skill.arms, side)
        warm = None
        for k, kf in enumerate(keyframes):
            result, arm_reasons = _solve_arm(kin, checker, side, kf, warm, options)
            hand_reasons = _hand_reasons(kf, keyframes[k - 1] if k else None, limit_set, options)
            warm = result.q
            solved[side].append(_Solved(kf.t_s, np.asarray(result.q), np.asarray(kf.hand_angles_deg)))
            partial.append((side, k, kf, result, arm_reasons, hand_reasons))
    results = tuple(_keyframe_result(kin, checker, solved, options, *item) for item in partial)
    paths = _check_paths(kin, checker, solved, options)
    clearances = [r.min_clearance_m for r in results] + [p.min_clearance_m for p in paths]
    failures = tuple(
        f"{r.side} arm keyframe {r.index} (t={r.t_s:.2f} s, step {r.step!r}): {reason}"
        for r in results
        for reason in r.reasons
    )
    failures += tuple(
        f"path {p.t_start_s:.2f}-{p.t_end_s:.2f} s: {reason}" for p in paths for reason in p.reasons
    )
    return SkillReport(source, skill.task, results, paths, float(min(clearances, default=np.inf)), failures)


def _keyframe_result(
    kin, checker, solved, options, side, k, kf, result, arm_reasons, hand_reasons
) -> KeyframeResult:
    report = checker.check(_full_configuration(kf.t_s, kin, solved))
    collision = _collision_reason(report, options, side)
    reasons = arm_reasons + hand_reasons + ([collision] if collision else [])
    limits_ok = kin.within_limits(result.q, side) and not any(
        "limit" in r for r in arm_reasons + hand_reasons
    )
    hand_ok = not hand_reasons
    return KeyframeResult(
        side=side,
        index=k,
        t_s=kf.t_s,
        step=kf.step,
        reached=result.success,
        position_error_m=result.position_error_m,
        rotation_error_rad=result.rotation_error_rad,
        within_limits=limits_ok,
        collision_free=collision is None,
        min_clearance_m=report.min_clearance_m,
        hand_ok=hand_ok,
        q_arm=tuple(float(v) for v in result.q),
        joint_names=kin.joint_names(side),
        reasons=tuple(reasons),
    )


def _check_paths(kin, checker, solved, options) -> tuple[PathResult, ...]:
    times = sorted({s.t_s for side in SIDES for s in solved[side]})
    out = []
    for t0, t1 in zip(times[:-1], times[1:], strict=True):
        q0, q1 = _full_configuration(t0, kin, solved), _full_configuration(t1, kin, solved)
        path = check_path(checker, q0, q1, options.path_step_rad)
        n = max(1, int(np.ceil(np.max(np.abs(q1 - q0)) / options.path_step_rad))) + 1
        reasons = (
            ()
            if path.collision_free
            else (
                f"self-collision at {len(path.colliding_at)} of {n} samples "
                f"(clearance {path.min_clearance_m * 1e3:.1f} mm)",
            )
        )
        out.append(PathResult(t0, t1, path.collision_free, path.min_clearance_m, n, reasons))
    return tuple(out)

"""Compile-time verification and repair of keyframes, on top of ``praxis_cli.verification.check_skill``.

Every keyframe goes through the foundation's checks (IK reach, joint limits, self-collision, hand). A
keyframe whose arm fails (unreachable, out of limits, colliding) is repaired when a feasible pose exists within
``max_position_m`` and ``max_rotation_rad`` of the demonstrated one. "The repaired pose" is defined by
:func:`repair_keyframe`: the first feasible pose of a fixed, ordered search set, whose first member is the
reachable pose nearest to the demonstrated one under ``|dp|^2 + (max_position_m / max_rotation_rad * angle)^2``
(a Levenberg-Marquardt minimum from the check's solution, the nominal posture and two seeded starts; it
settles, so it does not depend on where a failing IK run happened to stop). The deviation is recorded
(``Verification.repaired``, ``repair_position_m``, ``repair_rotation_rad``, ``reasons``). A keyframe with no
such pose is dropped with the check's reasons plus the repair's (``repair: ...``); the reach bound drops a
provably unreachable one without a search. The whole skill is then checked again (the other arm's context
changed) until stable.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from praxis_cli.compile.hand_steps import restore_skill_hand_steps
from praxis_cli.compile.path_repair import drop_colliding_paths, limit_motor_steps
from praxis_cli.geometry import SE3
from praxis_cli.kinematics.collision import SelfCollisionChecker
from praxis_cli.kinematics.ik import ArmKinematics, IKOptions
from praxis_cli.kinematics.verify import set_arm, set_hand, solve_ik_collision_free
from praxis_cli.robots.assembly import FULL_JOINT_NAMES, g1_revo2_model
from praxis_cli.robots.frames import link_transform
from praxis_cli.schema import IKSolution, Keyframe, Pose, SkillV1, Verification
from praxis_cli.verification import (
    CheckOptions,
    KeyframeResult,
    SkillReport,
    check_skill,
    rest_arm_posture,
    skill_checker,
)
from praxis_cli.verification.stance import at_stance, from_stance, raised_keyframe

RepairFn = Callable[[Keyframe], Keyframe]
_REPAIR_IK = IKOptions(max_restarts=2)
"""Candidates are many and close together: warm starts plus two restarts (the collision search adds more)."""


@dataclass(frozen=True)
class RepairOptions:
    """Tolerances of keyframe repair.

    Attributes:
        max_position_m: Largest position change of a repaired pose [m].
        max_rotation_rad: Largest rotation change of a repaired pose [rad].
        step_m: Spacing of the translated candidates [m].
        max_rounds: Check-repair rounds before giving up on convergence.
        random_starts: Seeded random starts of the nearest-pose search (after the warm and nominal ones).
        seed: Seed of those starts.
    """

    max_position_m: float = 0.05
    max_rotation_rad: float = 0.35
    step_m: float = 0.01
    max_rounds: int = 3
    random_starts: int = 2
    seed: int = 0


@dataclass(frozen=True)
class Dropped:
    """A keyframe removed by verification: arm, time [s], frame index, step, why, and the keyframe itself."""

    side: str
    t_s: float
    frame_index: int
    step: str
    reasons: tuple[str, ...]
    keyframe: Keyframe | None = None


@dataclass(frozen=True)
class VerifiedSkill:
    """The outcome of :func:`verify_and_repair`: the final skill, its check report, what was dropped."""

    skill: SkillV1
    report: SkillReport
    dropped: tuple[Dropped, ...]
    repaired: int


def _shoulder(side: str) -> np.ndarray:
    """Shoulder pitch joint position (3,) in the robot frame [m] at zero waist."""
    return link_transform(g1_revo2_model(), f"{side}_shoulder_pitch_link", {})[:3, 3]


def _unit(v: np.ndarray) -> np.ndarray:
    return v / max(float(np.linalg.norm(v)), 1e-9)


def _directions(side: str, position: np.ndarray, away: np.ndarray | None = None) -> list[np.ndarray]:
    """Repair directions: away from the other hand (when given), toward the shoulder, up, outward, forward."""
    outward = np.array([0.0, 1.0 if side == "left" else -1.0, 0.0])
    units = [_unit(_shoulder(side) - position), np.array([0.0, 0.0, 1.0]), outward, np.array([1.0, 0.0, 0.0])]
    return ([_unit(away)] if away is not None else []) + units


def moved_targets(target: SE3, side: str, options: RepairOptions, away: np.ndarray | None = None) -> list[SE3]:
    """The target moved in ``step_m`` steps along :func:`_directions`, nearest first."""
    steps = np.arange(options.step_m, options.max_position_m + 1e-9, options.step_m)
    units = _directions(side, np.asarray(target.translation), away)
    return [SE3.from_rotation_translation(target.rotation, target.translation + d * u) for d in steps for u in units]


def _within(a: SE3, b: SE3, options: RepairOptions) -> bool:
    pos, rot = a.distance_to(b)
    return pos <= options.max_position_m + 1e-9 and rot <= options.max_rotation_rad + 1e-9


def _context(skill: SkillV1, report: SkillReport, side: str, t_s: float, kin: ArmKinematics) -> np.ndarray:
    """(51,) configuration of the other arm and both hands at ``t_s``, from the checked solutions."""
    q = np.zeros(len(FULL_JOINT_NAMES))
    other = "right" if side == "left" else "left"
    results = [r for r in report.keyframes if r.side == other]
    keyframes = getattr(skill.arms, other)
    if results:
        times = np.array([r.t_s for r in results])
        q_arm = np.array([np.interp(t_s, times, np.array([r.q_arm for r in results])[:, j])
                          for j in range(len(results[0].q_arm))])
        hand = np.array([np.interp(t_s, times, np.array([k.hand_angles_deg for k in keyframes])[:, j])
                         for j in range(11)])
    else:
        q_arm, hand = rest_arm_posture(kin, other), np.zeros(11)
    set_arm(q, kin, other, q_arm)
    set_hand(q, other, hand)
    return q


def _starts(kin: ArmKinematics, side: str, q_warm: np.ndarray | None, options: RepairOptions) -> list[np.ndarray]:
    """Starts (n,) [rad] of the nearest-pose search: the warm solution, the nominal posture, seeded draws."""
    lo, hi = kin.limits(side)
    rng = np.random.default_rng(options.seed)
    draws = [rng.uniform(lo, hi) for _ in range(options.random_starts)]
    return ([] if q_warm is None else [np.asarray(q_warm, dtype=float)]) + [kin.nominal(side), *draws]


def _beyond_reach(target: SE3, side: str, kin: ArmKinematics, options: RepairOptions) -> str | None:
    """Why no pose within tolerance can be reached, when the reach bound proves it; else None.

    A pose within ``max_position_m`` / ``max_rotation_rad`` moves the wrist point by at most
    ``max_position_m + 2 sin(max_rotation_rad / 2) * wrist offset``.
    """
    slack = options.max_position_m + 2 * np.sin(options.max_rotation_rad / 2) * kin.wrist_offset_m(side)
    margin = kin.reach_margin(target, side)
    if margin >= -slack:
        return None
    return (f"repair: the wrist is {-margin * 1e3:.0f} mm beyond the arm's reach "
            f"(a repair moves it <= {slack * 1e3:.0f} mm)")


def _collision_free(T: SE3, q: np.ndarray, side: str, base_q: np.ndarray, kin: ArmKinematics,
                    checker: SelfCollisionChecker) -> np.ndarray | None:
    """Arm joints (n,) [rad] reaching ``T`` (warm from ``q``) within limits and free of self-collision, or None."""
    result, free = solve_ik_collision_free(kin, checker, T, side, q, base_q, _REPAIR_IK, attempts=8, candidates=1)
    ok = result.success and free and kin.within_limits(result.q, side)
    return np.asarray(result.q) if ok else None


def repair_keyframe(
    kf: Keyframe, side: str, base_q: np.ndarray, kin: ArmKinematics, checker: SelfCollisionChecker,
    options: RepairOptions, q_warm: np.ndarray | None = None,
) -> tuple[tuple[SE3, float, float, np.ndarray] | None, str]:
    """A feasible pose near a failing keyframe's: ((pose, deviation [m], [rad], arm joints (n,) [rad]), note).

    The search set, in order: the reachable pose nearest to the demonstrated one (distance
    ``|dp|^2 + (max_position_m / max_rotation_rad * angle)^2``, :meth:`ArmKinematics.nearest_reachable` from
    :func:`_starts`), then the nearest reachable poses to the demonstrated pose moved by
    :func:`moved_targets` (warm from the first). The first one within tolerance that has a collision-free,
    in-limits arm configuration wins. Nothing is searched when the reach bound rules every pose within
    tolerance out, nor past the first when that (nearest) one is beyond tolerance. ``None`` and the reason
    when nothing qualifies.
    """
    target = kf.T_robot_ee.to_se3()
    beyond = _beyond_reach(target, side, kin, options)
    if beyond is not None:
        return None, beyond
    base = np.array(base_q, dtype=float)
    set_hand(base, side, np.asarray(kf.hand_angles_deg))
    other = "right" if side == "left" else "left"
    other_ee = kin.forward(base[[FULL_JOINT_NAMES.index(n) for n in kin.joint_names(other)]], other).translation
    metric = options.max_position_m / options.max_rotation_rad
    first = kin.nearest_reachable(target, side, _starts(kin, side, q_warm, options), metric, _REPAIR_IK)
    if not _within(target, first.T_robot_ee, options):
        return None, (f"repair: the nearest reachable pose found is {first.position_m * 1e3:.0f} mm / "
                      f"{np.degrees(first.rotation_rad):.0f} deg away, beyond the tolerance")
    moved = moved_targets(target, side, options, np.asarray(target.translation) - other_ee)
    for k in range(len(moved) + 1):
        near = first if k == 0 else kin.nearest_reachable(moved[k - 1], side, [first.q], metric, _REPAIR_IK)
        q = _collision_free(near.T_robot_ee, near.q, side, base, kin, checker) if _within(
            target, near.T_robot_ee, options) else None
        if q is not None:
            pos, rot = target.distance_to(near.T_robot_ee)
            return (near.T_robot_ee, pos, rot, q), ""
    return None, f"repair: no collision-free pose within tolerance among {len(moved) + 1} candidates"


def _arm_failed(result: KeyframeResult) -> bool:
    return not (result.reached and result.within_limits and result.collision_free)


def _moved(kf: Keyframe, T: SE3, pos: float, rot: float, q: np.ndarray, names: tuple[str, ...],
           reasons: tuple[str, ...]) -> Keyframe:
    T_object_ee = None
    if kf.reference_object is not None:
        T_object_ee = Pose.from_se3(kf.object_poses[kf.reference_object].to_se3().inverse() @ T)
    note = f"repaired: moved {pos * 1e3:.1f} mm / {np.degrees(rot):.1f} deg to a feasible pose"
    verification = Verification(reached=False, position_error_m=0.0, rotation_error_rad=0.0, within_limits=False,
                                collision_free=False, min_clearance_m=0.0, hand_ok=True, repaired=True,
                                repair_position_m=pos, repair_rotation_rad=rot, reasons=[*reasons, note])
    return kf.model_copy(update={"T_robot_ee": Pose.from_se3(T), "T_object_ee": T_object_ee,
                                 "verification": verification,
                                 "ik": IKSolution(joint_names=list(names), positions_rad=[float(v) for v in q])})


def _repair_round(skill: SkillV1, report: SkillReport, kin, checker, options) -> tuple[SkillV1, list[Dropped], int]:
    arms, dropped, repaired = {"left": [], "right": []}, [], 0
    results = {(r.side, r.index): r for r in report.keyframes}
    for side in ("left", "right"):
        for k, kf in enumerate(getattr(skill.arms, side)):
            r = results[(side, k)]
            if r.ok or not _arm_failed(r):
                arms[side].append(kf)
                continue
            base = _context(skill, report, side, kf.t_s, kin)
            fix, why = repair_keyframe(kf, side, base, kin, checker, options, np.asarray(r.q_arm))
            if fix is None:
                dropped.append(Dropped(side, kf.t_s, kf.frame_index, kf.step, (*r.reasons, why), kf))
            else:
                arms[side].append(_moved(kf, *fix, kin.joint_names(side), r.reasons))
                repaired += 1
    return skill.model_copy(update={"arms": skill.arms.model_copy(update=arms)}), dropped, repaired


def _record(kf: Keyframe, r: KeyframeResult) -> Keyframe:
    """The keyframe with its verification record and IK solution from the final check."""
    prior = kf.verification
    reasons = list(prior.reasons) if prior is not None and prior.repaired else []
    verification = Verification(
        reached=r.reached, position_error_m=r.position_error_m, rotation_error_rad=r.rotation_error_rad,
        within_limits=r.within_limits, collision_free=r.collision_free,
        min_clearance_m=float(min(r.min_clearance_m, 10.0)), hand_ok=r.hand_ok,
        repaired=bool(prior is not None and prior.repaired),
        repair_position_m=prior.repair_position_m if prior is not None else 0.0,
        repair_rotation_rad=prior.repair_rotation_rad if prior is not None else 0.0,
        reasons=reasons + list(r.reasons))
    ik = IKSolution(joint_names=list(r.joint_names), positions_rad=[float(v) for v in r.q_arm])
    return kf.model_copy(update={"verification": verification, "ik": ik})


def _drop_failing(skill: SkillV1, report: SkillReport) -> tuple[SkillV1, list[Dropped]]:
    arms, dropped = {"left": [], "right": []}, []
    results = {(r.side, r.index): r for r in report.keyframes}
    for side in ("left", "right"):
        for k, kf in enumerate(getattr(skill.arms, side)):
            r = results[(side, k)]
            if _arm_failed(r):
                dropped.append(Dropped(side, kf.t_s, kf.frame_index, kf.step, r.reasons, kf))
            else:
                arms[side].append(kf)
    return skill.model_copy(update={"arms": skill.arms.model_copy(update=arms)}), dropped


def _restore_hand_steps(skill: SkillV1, report: SkillReport, dropped: list[Dropped], check: CheckOptions,
                        kin, checker) -> tuple[SkillV1, SkillReport, list[Dropped]]:
    """Dropped keyframes back as hand-only keyframes where the hand would step too far (compile/hand_steps.py).

    A restored keyframe that fails its arm checks (e.g. a collision with the other arm) is dropped again.
    """
    pool = {side: [d.keyframe for d in dropped if d.side == side and d.keyframe is not None]
            for side in ("left", "right")}
    restored = restore_skill_hand_steps(skill, pool, check.max_motor_step)
    if restored == skill:
        return skill, report, dropped
    report = check_skill(restored, options=check, kin=kin, checker=checker)
    restored, again = _drop_failing(restored, report)
    if again:
        report = check_skill(restored, options=check, kin=kin, checker=checker)
    kept = {(side, kf.t_s) for side in ("left", "right") for kf in getattr(restored.arms, side)}
    out: dict[tuple[str, float], Dropped] = {}
    for d in [*dropped, *again]:
        if (d.side, d.t_s) not in kept:
            out.setdefault((d.side, d.t_s), d)
    return restored, report, sorted(out.values(), key=lambda d: (d.side, d.t_s))


def _between_keyframes(skill: SkillV1, report: SkillReport, dropped: list[Dropped], check: CheckOptions,
                       kin, checker) -> tuple[SkillV1, SkillReport, list[Dropped]]:  # noqa: ANN001
    """Colliding paths' end keyframes dropped, then motor steps limited, twice (``path_repair.py``)."""
    for _ in range(2):
        skill, report, more = drop_colliding_paths(skill, report, check, kin, checker)
        dropped = dropped + [Dropped(side, kf.t_s, kf.frame_index, kf.step, (why,), kf) for side, kf, why in more]
        limited = limit_motor_steps(skill, check.max_motor_step)
        if limited != skill:
            skill, report = limited, check_skill(limited, options=check, kin=kin, checker=checker)
    return skill, report, sorted(dropped, key=lambda d: (d.side, d.t_s))


def verify_and_repair(skill: SkillV1, options: RepairOptions = RepairOptions(),
                      check: CheckOptions | None = None, kin: ArmKinematics | None = None,
                      checker: SelfCollisionChecker | None = None) -> VerifiedSkill:
    """Check every keyframe, repair or drop the failing ones, and record the final verification.

    Repair runs in rounds: a repair changes the other arm's context (hand-over, bimanual holds), so the
    skill is checked again and what fails then is repaired again, up to ``options.max_rounds``; anything
    still failing after the last round is dropped.
    """
    kin, checker = kin or ArmKinematics(), checker or skill_checker()
    check = check or CheckOptions()
    drop = skill.robot.pelvis_drop_m
    skill = at_stance(skill)
    dropped: list[Dropped] = []
    repaired = 0
    for _ in range(options.max_rounds):
        report = check_skill(skill, options=check, kin=kin, checker=checker)
        if not any(_arm_failed(r) for r in report.keyframes):
            break
        skill, more, fixed = _repair_round(skill, report, kin, checker, options)
        dropped += more
        repaired += fixed
    else:
        report = check_skill(skill, options=check, kin=kin, checker=checker)
        skill, more = _drop_failing(skill, report)
        dropped += more
        report = check_skill(skill, options=check, kin=kin, checker=checker)
    skill, report, dropped = _restore_hand_steps(skill, report, dropped, check, kin, checker)
    skill, report, dropped = _between_keyframes(skill, report, dropped, check, kin, checker)
    arms = {side: [_record(kf, r) for kf, r in zip(getattr(skill.arms, side),
                                                   [r for r in report.keyframes if r.side == side], strict=True)]
            for side in ("left", "right")}
    final = from_stance(skill.model_copy(update={"arms": skill.arms.model_copy(update=arms)}), drop)
    if drop:
        dropped = [replace(d, keyframe=d.keyframe and raised_keyframe(d.keyframe, -drop)) for d in dropped]
    return VerifiedSkill(final, report, tuple(dropped), repaired)

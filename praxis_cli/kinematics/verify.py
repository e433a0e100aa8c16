"""Verify robot poses: IK reachability, joint limits, hand constraints and self-collision, as plain records.

``verify_pose`` checks one keyframe (one or both arms); ``check_path`` samples self-collision along the
joint-space interpolation between two consecutive solutions. The lead maps these records into the skill
schema.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from praxis_cli.geometry import SE3
from praxis_cli.kinematics.collision import SelfCollisionChecker, ee_fixed_links
from praxis_cli.kinematics.hand import angles_within_limits, mimic_violations
from praxis_cli.kinematics.ik import ArmKinematics, IKOptions, IKResult
from praxis_cli.robots.assembly import FULL_JOINT_NAMES, hand_joint_names

_INDEX = {n: i for i, n in enumerate(FULL_JOINT_NAMES)}
_DEFAULT_OPTIONS = IKOptions()


@dataclass(frozen=True)
class PoseVerification:
    """Verification record of one keyframe.

    Attributes:
        reached: Every requested arm's IK converged.
        position_error_m: Largest position residual over the arms [m].
        rotation_error_rad: Largest rotation residual over the arms [rad].
        within_limits: Arm and hand joints are within their limits.
        collision_free: No self-collision at the solved configuration.
        min_clearance_m: Minimum self-collision clearance [m] (negative: penetration).
        q_full: (51,) solved configuration [rad] (FULL_JOINT_NAMES order), read-only.
        reasons: One line per failed check (empty when everything passed).
    """

    reached: bool
    position_error_m: float
    rotation_error_rad: float
    within_limits: bool
    collision_free: bool
    min_clearance_m: float
    q_full: np.ndarray
    reasons: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        """All checks passed."""
        return not self.reasons


@dataclass(frozen=True)
class PathCheck:
    """Self-collision along an interpolated joint path.

    Attributes:
        collision_free: No sample is in contact.
        min_clearance_m: Worst clearance among colliding samples, else the smaller endpoint clearance [m].
        colliding_at: Interpolation parameters in [0, 1] at which contact was found.
    """

    collision_free: bool
    min_clearance_m: float
    colliding_at: tuple[float, ...]


def set_arm(q_full: np.ndarray, kin: ArmKinematics, side: str, q_arm: np.ndarray) -> None:
    """Write ``side``'s solved joints (7 or 10 with the waist) into ``q_full`` (51,) in place."""
    for name, v in zip(kin.joint_names(side), q_arm, strict=True):
        q_full[_INDEX[name]] = v


def set_hand(q_full: np.ndarray, side: str, angles_deg: np.ndarray) -> None:
    """Write ``side``'s 11 hand angles [deg] into ``q_full`` (51,) [rad] in place."""
    for name, v in zip(hand_joint_names(side), np.radians(angles_deg), strict=True):
        q_full[_INDEX[name]] = v


def verify_pose(
    targets: Mapping[str, SE3],
    kin: ArmKinematics,
    checker: SelfCollisionChecker,
    q_init: Mapping[str, np.ndarray] | None = None,
    hand_angles_deg: Mapping[str, np.ndarray] | None = None,
    base_q_full: np.ndarray | None = None,
    options: IKOptions = _DEFAULT_OPTIONS,
) -> PoseVerification:
    """Solve and check one keyframe.

    Args:
        targets: side -> ``T_robot_ee`` target for each arm in the keyframe.
        kin: Arm kinematics (with or without the waist).
        checker: Self-collision checker.
        q_init: side -> warm-start arm configuration [rad] (e.g. the previous keyframe's solution).
        hand_angles_deg: side -> (11,) hand angles [deg]; hands open when absent.
        base_q_full: (51,) configuration for the joints not solved here (zero by default).
        options: IK settings.

    Returns:
        The verification record (never raises for an unreachable or colliding pose).
    """
    q_full = np.zeros(len(FULL_JOINT_NAMES)) if base_q_full is None else np.array(base_q_full, dtype=float)
    reasons: list[str] = []
    pos_err = rot_err = 0.0
    limits_ok = True
    for side, target in targets.items():
        result = kin.solve_ik(target, side, (q_init or {}).get(side), options)
        pos_err, rot_err = max(pos_err, result.position_error_m), max(rot_err, result.rotation_error_rad)
        if not result.success:
            reasons.append(
                f"{side} arm: target not reached (position error {result.position_error_m * 1e3:.1f} mm, "
                f"rotation error {np.degrees(result.rotation_error_rad):.1f} deg)"
            )
        if not kin.within_limits(result.q, side):
            limits_ok = False
            reasons.append(f"{side} arm: joint limits violated")
        set_arm(q_full, kin, side, result.q)
    for side, angles in (hand_angles_deg or {}).items():
        hand_reasons = angles_within_limits(angles) + mimic_violations(angles)
        limits_ok = limits_ok and not angles_within_limits(angles)
        reasons += [f"{side} hand: {r}" for r in hand_reasons]
        set_hand(q_full, side, np.asarray(angles, dtype=float))
    report = checker.check(q_full)
    if not report.collision_free:
        pairs = ", ".join(f"{a}/{b}" for a, b in report.colliding_pairs)
        reasons.append(f"self-collision: {pairs}")
    q_full.setflags(write=False)
    reached = not any("not reached" in r for r in reasons)
    return PoseVerification(
        reached, pos_err, rot_err, limits_ok, report.collision_free, report.min_clearance_m, q_full, reasons
    )


def check_path(
    checker: SelfCollisionChecker, q_a: np.ndarray, q_b: np.ndarray, max_step_rad: float = 0.05
) -> PathCheck:
    """Self-collision at samples of the straight joint-space path from ``q_a`` to ``q_b`` (51,) [rad].

    Samples are spaced so no joint moves more than ``max_step_rad`` between them (end points included).
    """
    q_a, q_b = np.asarray(q_a, dtype=float), np.asarray(q_b, dtype=float)
    n = max(1, int(np.ceil(np.max(np.abs(q_b - q_a)) / max_step_rad)))
    hits, worst = [], np.inf
    for s in np.linspace(0.0, 1.0, n + 1):
        q = q_a + s * (q_b - q_a)
        if checker.in_collision(q):
            hits.append(float(s))
            worst = min(worst, checker.check(q).min_clearance_m)
    if not hits:
        worst = min(checker.check(q_a).min_clearance_m, checker.check(q_b).min_clearance_m)
    return PathCheck(not hits, float(worst), tuple(hits))


def _fixed_by_ee(side: str, link: str) -> bool:
    """Links whose pose the EE pose alone determines: the wrist yaw link and the hand's links."""
    return link in ee_fixed_links(side)


def solve_ik_collision_free(
    kin: ArmKinematics,
    checker: SelfCollisionChecker,
    target: SE3,
    side: str,
    q_init: np.ndarray | None,
    base_q_full: np.ndarray,
    options: IKOptions = IKOptions(),  # noqa: B008 - frozen, never mutated
    attempts: int = 32,
    candidates: int = 3,
    first: IKResult | None = None,
) -> tuple[IKResult, bool]:
    """IK for ``side`` whose solution does not collide with the rest of the robot at ``base_q_full``.

    The 7-DoF arm is redundant: an EE pose usually has other arm configurations (elbow up/out instead of
    into the torso). The warm-started solution is kept when it is free; otherwise seeded restarts look for
    up to ``candidates`` collision-free solutions and the one closest to ``q_init`` wins (continuity).
    When every colliding pair involves a link that the EE pose fixes (the wrist yaw link and the hand),
    no other branch can help and the search is skipped. ``first``: the warm-started result, where the caller
    has already solved it (``kin.solve_ik(target, side, q_init, options)``), so it is not solved again.

    Returns:
        The chosen result and whether it is collision-free (False: the warm solution, still colliding).
    """
    q_full = np.array(base_q_full, dtype=float)

    def free(q: np.ndarray) -> bool:
        set_arm(q_full, kin, side, q)
        return not checker.in_collision(q_full)

    first = first or kin.solve_ik(target, side, q_init, options)
    if not first.success or free(first.q):
        return first, first.success
    if all(_fixed_by_ee(side, a) or _fixed_by_ee(side, b) for a, b in checker.check(q_full).colliding_pairs):
        return first, False
    reference = first.q if q_init is None else np.asarray(q_init, dtype=float)
    single = IKOptions(options.position_tolerance_m, options.rotation_tolerance_rad, options.max_iterations,
                       options.damping, 0, options.seed)
    lo, hi = kin.limits(side)
    rng = np.random.default_rng(options.seed)
    found: list[IKResult] = []
    for _ in range(attempts):
        result = kin.solve_ik(target, side, rng.uniform(lo, hi), single)
        if result.success and free(result.q):
            found.append(result)
            if len(found) >= candidates:
                break
    if not found:
        return first, False
    return min(found, key=lambda r: float(np.linalg.norm(r.q - reference))), True

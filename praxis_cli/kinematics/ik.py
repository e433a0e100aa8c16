"""Per-arm inverse kinematics to the ``{side}_ee`` frame: damped least squares with joint limits and restarts.

The solver is the classic closed-loop IK on SE(3): the error is ``log(T_ee^-1 T_target)`` in the EE frame,
the step ``dq = J^T (J J^T + lambda I)^-1 e`` with the log-Jacobian, clipped to the joint limits. A solve
starts from ``q_init`` (warm start); if that does not converge it restarts from seeded random
configurations. Success means both residuals are under tolerance at the returned ``q``; nothing else.

Failing is made cheap where it is provably or measurably futile, without changing any successful solve:
an attempt stops once its error ``pos + 0.1 m/rad * rot`` has not improved for ``stall_iterations`` and
returns its best iterate (a converging attempt never went more than 16 iterations without a new best on
the sample demos' 1,432 successful solves); and a target whose wrist point is beyond the chain's reach
(:meth:`ArmKinematics.reach_margin`) gets no restarts after its first attempt.
:meth:`ArmKinematics.nearest_reachable` answers the compile-time repair's question: the reachable pose
nearest to a target.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from eigenpy import LLT

from praxis_cli.errors import InvalidInputError
from praxis_cli.geometry import SE3, SO3
from praxis_cli.kinematics.pin_model import arm_model
from praxis_cli.robots.assembly import SIDES, ee_frame_name

# Nominal arm posture [rad] (shoulder pitch, roll, yaw, elbow, wrist roll, pitch, yaw): upper arm down,
# forearm forward and slightly lowered, hands in front of the body. Roll sign flips on the right arm.
_NOMINAL_ARM = {"left": (0.0, 0.15, 0.0, 0.3, 0.0, 0.0, 0.0), "right": (0.0, -0.15, 0.0, 0.3, 0.0, 0.0, 0.0)}


_MAX_STEP_RAD = 0.5
_EYE6 = np.eye(6)
_EYE6.setflags(write=False)
"""Largest joint change in one iteration [rad] (a trust region that keeps far targets from overshooting)."""


class IKResult(NamedTuple):
    """Outcome of one IK solve.

    Attributes:
        success: Both residuals are within tolerance at ``q``.
        q: (7,) arm joint angles [rad] (10 with the waist first), read-only; the best found if unsuccessful.
        position_error_m: Position residual at ``q`` [m].
        rotation_error_rad: Rotation residual at ``q`` [rad].
        iterations: Iterations over all attempts.
        restarts: Random restarts used (0 when the first attempt converged).
    """

    success: bool
    q: np.ndarray
    position_error_m: float
    rotation_error_rad: float
    iterations: int
    restarts: int


@dataclass(frozen=True)
class IKOptions:
    """Solver settings.

    Attributes:
        position_tolerance_m: Success threshold on the position residual [m].
        rotation_tolerance_rad: Success threshold on the rotation residual [rad].
        max_iterations: Iterations per attempt.
        damping: Levenberg-Marquardt damping lambda [m^2] (scaled up with the error).
        max_restarts: Random restarts after a failed first attempt.
        seed: Seed of the restart sampler (deterministic results).
        stall_iterations: An attempt stops after this many iterations without a new best error
            (``pos + 0.1 m/rad * rot``) and returns its best iterate; 0 never stops early.
    """

    position_tolerance_m: float = 1e-4
    rotation_tolerance_rad: float = 1e-3
    max_iterations: int = 60
    damping: float = 1e-6
    max_restarts: int = 20
    seed: int = 0
    stall_iterations: int = 20


class NearestPose(NamedTuple):
    """The reachable pose nearest to a target (:meth:`ArmKinematics.nearest_reachable`).

    Attributes:
        q: (n,) arm joint angles [rad] within the limits, read-only.
        T_robot_ee: The pose ``forward(q)``; the target itself when ``reached``.
        position_m: |p - p_target| [m].
        rotation_rad: Rotation angle between the pose and the target [rad].
        reached: The target itself is reached within the IK tolerances.
    """

    q: np.ndarray
    T_robot_ee: SE3
    position_m: float
    rotation_rad: float
    reached: bool


class _Reach(NamedTuple):
    """Reach of a serial revolute chain: the EE's parent-joint origin stays within ``bound`` of ``anchor``.

    ``anchor`` (3,) [m] is the first joint's origin in the robot frame, ``offset`` (3,) [m] the parent-joint
    origin in the EE frame, ``bound`` [m] the sum of the joint-origin offsets along the chain (triangle
    inequality: a revolute joint turns about an axis through its own origin).
    """

    anchor: np.ndarray
    bound: float
    offset: np.ndarray


class _Arm(NamedTuple):
    """One arm's reduced model, its data, the EE frame id, joint names, cached limits (n,) [rad], reach."""

    model: pin.Model
    data: pin.Data
    fid: int
    names: tuple[str, ...]
    lo: np.ndarray
    hi: np.ndarray
    reach: _Reach | None


def _chain_reach(model: pin.Model, fid: int) -> _Reach | None:
    """The :class:`_Reach` of the chain carrying frame ``fid``; None unless every joint is revolute."""
    chain, joint = [], model.frames[fid].parentJoint
    while joint > 0:
        chain.insert(0, joint)
        joint = model.parents[joint]
    if not chain or not all(model.joints[j].shortname().startswith("JointModelR") for j in chain):
        return None
    data = model.createData()
    pin.forwardKinematics(model, data, pin.neutral(model))
    bound = sum(float(np.linalg.norm(model.jointPlacements[j].translation)) for j in chain[1:])
    offset = model.frames[fid].placement.inverse().translation.copy()
    return _Reach(data.oMi[chain[0]].translation.copy(), bound, offset)


class ArmKinematics:
    """Forward and inverse kinematics of both G1 arms to their ``{side}_ee`` frames.

    Models are built lazily per side on first use and cached (the builders are pure and memoised).

    Args:
        with_waist: Also move the 3 waist joints (q is then (10,): waist yaw, roll, pitch, then the arm).
        robot_file: A user URDF/MJCF instead of the built-in model (see praxis_cli.robots.loader).
    """

    def __init__(self, with_waist: bool = False, robot_file: Path | None = None) -> None:
        self.with_waist = with_waist
        self.robot_file = robot_file
        self._arms: dict[str, _Arm] = {}

    def _arm(self, side: str) -> _Arm:
        side = str(side)
        if side not in self._arms:
            if side not in SIDES:
                raise InvalidInputError(f"side is {side!r}, expected one of {', '.join(SIDES)}")
            model, names = arm_model(side, self.with_waist, self.robot_file)
            lo, hi = model.lowerPositionLimit.copy(), model.upperPositionLimit.copy()
            lo.setflags(write=False)
            hi.setflags(write=False)
            fid = model.getFrameId(ee_frame_name(side))
            self._arms[side] = _Arm(model, model.createData(), fid, names, lo, hi, _chain_reach(model, fid))
        return self._arms[side]

    def joint_names(self, side: str) -> tuple[str, ...]:
        """Names of the joints in ``q`` for ``side``."""
        return self._arm(side)[3]

    def limits(self, side: str) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper position limits (n,) [rad] of ``side``'s joints."""
        arm = self._arm(side)
        return arm.lo.copy(), arm.hi.copy()

    def nominal(self, side: str) -> np.ndarray:
        """The nominal posture (n,) [rad]: waist zero, elbow bent, hand in front."""
        waist = (0.0, 0.0, 0.0) if self.with_waist else ()
        return np.array(waist + _NOMINAL_ARM[str(side)])

    def within_limits(self, q: np.ndarray, side: str, tol: float = 1e-9) -> bool:
        """Whether ``q`` (n,) lies inside ``side``'s joint limits (with ``tol`` [rad] slack)."""
        lo, hi = self.limits(side)
        return bool(np.all(q >= lo - tol) and np.all(q <= hi + tol))

    def forward(self, q: np.ndarray, side: str) -> SE3:
        """``T_robot_ee`` of ``side`` at the arm configuration ``q`` (n,) [rad]."""
        model, data, fid = self._arm(side)[:3]
        pin.framesForwardKinematics(model, data, np.asarray(q, dtype=float))
        placement = data.oMf[fid]
        return SE3(SO3(placement.rotation), placement.translation)  # pinocchio keeps R orthonormal

    def link_poses(self, q: np.ndarray, side: str, links: Sequence[str]) -> list[SE3]:
        """``T_robot_link`` of each of ``links`` (link names of the description) at ``side``'s ``q`` (n,) [rad]."""
        model, data = self._arm(side)[:2]
        pin.framesForwardKinematics(model, data, np.asarray(q, dtype=float))
        out = []
        for name in links:
            placement = data.oMf[model.getFrameId(name, pin.FrameType.BODY)]
            out.append(SE3(SO3(placement.rotation), placement.translation))
        return out

    def reach_margin(self, target_T_robot_ee: SE3, side: str) -> float:
        """How far [m] the target's wrist point lies inside the chain's reach (negative: provably unreachable).

        The wrist point is the EE's parent-joint origin (the wrist yaw joint on the G1), which the EE pose
        alone fixes; it can never be farther than the summed joint-origin offsets from the first joint's
        origin. +inf when the chain has a non-revolute joint (no bound).
        """
        reach = self._arm(side).reach
        if reach is None:
            return math.inf
        wrist = target_T_robot_ee.translation + target_T_robot_ee.rotation.matrix @ reach.offset
        return reach.bound - float(np.linalg.norm(wrist - reach.anchor))

    def wrist_offset_m(self, side: str) -> float:
        """Distance [m] from the EE frame to the wrist point of :meth:`reach_margin` (0 without a bound)."""
        reach = self._arm(side).reach
        return 0.0 if reach is None else float(np.linalg.norm(reach.offset))

    def _futile(self, target: SE3, side: str, options: IKOptions) -> bool:
        """The target is beyond reach by more than a pose within the IK tolerances could make up."""
        slack = options.position_tolerance_m + self.wrist_offset_m(side) * options.rotation_tolerance_rad
        return self.reach_margin(target, side) < -slack

    def nearest_reachable(self, target_T_robot_ee: SE3, side: str, starts: Sequence[np.ndarray],
                          metric_m_per_rad: float, options: IKOptions = IKOptions()) -> NearestPose:  # noqa: B008
        """The reachable pose nearest to a target: a Levenberg-Marquardt minimum from each start, the best one.

        Distance is ``d^2 = |p - p_target|^2 + (metric_m_per_rad * angle(R, R_target))^2`` [m^2]; each descent
        accepts only steps that lower it (so it settles, and its last iterate is its best), within the joint
        limits, for at most ``options.max_iterations`` steps, and stops early once the target is reached within
        the IK tolerances. Deterministic: the same starts give the same pose.

        Args:
            target_T_robot_ee: Target pose of ``{side}_ee`` in the robot frame.
            side: ``left`` or ``right``.
            starts: (n,) start configurations [rad], tried in order (ties keep the earlier).
            metric_m_per_rad: Weight of rotation against position [m/rad].
            options: Tolerances (what counts as reached) and the iteration budget per start.
        """
        model, data, fid, _, lo, hi, _ = self._arm(side)
        target = pin.SE3(target_T_robot_ee.rotation.matrix, target_T_robot_ee.translation)
        best = None
        for start in starts:
            q = np.minimum(np.maximum(np.asarray(start, float), lo), hi)
            found = _lm(model, data, fid, target, q, lo, hi, metric_m_per_rad, options)
            if best is None or found[1] < best[1]:
                best = found
            if _within(*best[2:], options):
                break
        q, _, pos, rot = best
        q.setflags(write=False)
        reached = _within(pos, rot, options)
        return NearestPose(q, target_T_robot_ee if reached else self.forward(q, side), pos, rot, reached)

    def solve_ik(
        self,
        target_T_robot_ee: SE3,
        side: str,
        q_init: np.ndarray | None = None,
        options: IKOptions = IKOptions(),
    ) -> IKResult:
        """Arm angles putting ``side``'s EE frame at ``target_T_robot_ee``.

        Args:
            target_T_robot_ee: Target pose of ``{side}_ee`` in the robot (pelvis) frame.
            side: ``left`` or ``right``.
            q_init: (n,) warm start [rad]; the nominal posture when None.
            options: Tolerances, iteration budget, restarts and seed.

        Returns:
            The result; ``success`` is False whenever a residual exceeds its tolerance.
        """
        model, data, fid, _, lo, hi, _ = self._arm(side)
        target = pin.SE3(target_T_robot_ee.rotation.matrix, target_T_robot_ee.translation)
        if q_init is None:
            q0 = self.nominal(side)
        else:
            q0 = np.maximum(np.asarray(q_init, float), lo)  # a fresh array, then clipped in place
            np.minimum(q0, hi, out=q0)
        q, pos, rot, total = _dls(model, data, fid, target, q0, lo, hi, options)
        if _within(pos, rot, options) or self._futile(target_T_robot_ee, side, options):
            q.setflags(write=False)  # the common, warm-started case; or no restart can reach the target
            return IKResult(_within(pos, rot, options), q, pos, rot, total, 0)
        attempt, rng, best = 0, None, (q, pos, rot)
        while not _within(pos, rot, options) and attempt < options.max_restarts:
            attempt += 1
            rng = rng or np.random.default_rng(options.seed)  # seeded per solve: deterministic results
            q, pos, rot, iters = _dls(model, data, fid, target, rng.uniform(lo, hi), lo, hi, options)
            total += iters
            if pos + 0.1 * rot < best[1] + 0.1 * best[2]:
                best = (q, pos, rot)
        q, pos, rot = best
        q.setflags(write=False)
        return IKResult(_within(pos, rot, options), q, pos, rot, total, attempt)


def _within(pos: float, rot: float, options: IKOptions) -> bool:
    """Both residuals within tolerance: position [m] and rotation angle [rad]."""
    return pos <= options.position_tolerance_m and rot <= options.rotation_tolerance_rad


def _dls(
    model: pin.Model, data: pin.Data, fid: int, target: pin.SE3, q: np.ndarray, lo: np.ndarray, hi: np.ndarray,
    options: IKOptions,
) -> tuple[np.ndarray, float, float, int]:
    """One damped-least-squares descent from ``q`` (updated in place).

    Returns (q, position error [m], rotation error [rad], iterations).

    The loop is written for small per-call overhead (it runs once per keyframe, and in the 50 Hz loop):
    squared residuals, the damping added in place and Eigen's Cholesky (``eigenpy.LLT``, already loaded
    with pinocchio) on the 6x6 system. The step is ``dq = A^T (A A^T + lambda I)^-1 e`` with
    ``A = Jlog6(iMd^-1) J_local``.
    """
    pos_tol2, rot_tol2 = options.position_tolerance_m**2, options.rotation_tolerance_rad**2
    kinematics, jacobians, placement, log6, jlog6, frame_jacobian = (
        pin.forwardKinematics, pin.computeJointJacobians, pin.updateFramePlacement, pin.log6, pin.Jlog6,
        pin.getFrameJacobian,
    )
    local, dot, largest, absolute = pin.LOCAL, np.dot, np.maximum.reduce, np.absolute
    oMf = data.oMf[fid]  # a live reference: it follows every kinematics update of ``data``
    kinematics(model, data, q)
    placement(model, data, fid)
    iters, stall, sqrt = 0, options.stall_iterations or options.max_iterations + 1, math.sqrt
    best = (math.inf, 0, q, 0.0, 0.0)  # (pos + 0.1 rot, iteration, q, pos2, rot2) of the best iterate
    while True:
        iMd = oMf.actInv(target)
        err = log6(iMd).vector  # (6,) (v, w) in the EE frame
        t, w = iMd.translation, err[3:]
        pos2, rot2 = dot(t, t), dot(w, w)
        if (pos2 <= pos_tol2 and rot2 <= rot_tol2) or iters == options.max_iterations:
            break
        score = sqrt(pos2) + 0.1 * sqrt(rot2)
        if score < best[0]:
            best = (score, iters, q.copy(), pos2, rot2)
        elif iters - best[1] >= stall:  # stopped improving: return the best iterate
            return best[2], sqrt(best[3]), sqrt(best[4]), iters
        jacobians(model, data)  # from the placements just computed
        a = jlog6(iMd.inverse()) @ frame_jacobian(model, data, fid, local)  # (6, n)
        m = a @ a.T
        m += (options.damping + 1e-3 * (pos2 + rot2)) * _EYE6
        dq = a.T @ LLT(m).solve(err)
        step = largest(absolute(dq))
        if step > _MAX_STEP_RAD:
            dq *= _MAX_STEP_RAD / step
        q += dq
        np.maximum(q, lo, out=q)
        np.minimum(q, hi, out=q)
        iters += 1
        kinematics(model, data, q)
        placement(model, data, fid)
    if not (pos2 <= pos_tol2 and rot2 <= rot_tol2) and best[0] < sqrt(pos2) + 0.1 * sqrt(rot2):
        return best[2], sqrt(best[3]), sqrt(best[4]), iters
    return q, sqrt(pos2), sqrt(rot2), iters


def _residual(model: pin.Model, data: pin.Data, fid: int, target: pin.SE3, q: np.ndarray,
              scale: float) -> tuple[np.ndarray, float, float]:
    """(6,) residual ``(p_target - p [m], scale * log3(R^T R_target))`` at ``q``, position [m] and angle [rad]."""
    pin.framesForwardKinematics(model, data, q)
    placement = data.oMf[fid]
    dp = target.translation - placement.translation
    w = pin.log3(placement.rotation.T @ target.rotation)
    return np.concatenate([dp, scale * w]), float(np.linalg.norm(dp)), float(np.linalg.norm(w))


def _lm(model: pin.Model, data: pin.Data, fid: int, target: pin.SE3, q: np.ndarray, lo: np.ndarray,
        hi: np.ndarray, scale: float, options: IKOptions) -> tuple[np.ndarray, float, float, float]:
    """Levenberg-Marquardt descent of ``|r|^2`` (:func:`_residual`) from ``q`` (n,) [rad], limits clipped.

    Only steps that lower the cost are taken; the damping [m^2] shrinks after one and grows after a refusal.
    Stops when reached (IK tolerances), when a step gains < 1e-9 of the cost, when the damping passes 1e2
    or after ``options.max_iterations`` trial steps. Returns (q, cost [m^2], position [m], angle [rad]).
    """
    r, pos, rot = _residual(model, data, fid, target, q, scale)
    cost, lam, a = float(r @ r), 1e-4, _lm_jacobian(model, data, fid, target, q, scale)
    for _ in range(options.max_iterations):
        if _within(pos, rot, options) or lam > 1e2:
            break
        dq = a.T @ LLT(a @ a.T + lam * _EYE6).solve(r)
        dq *= min(1.0, _MAX_STEP_RAD / max(float(np.max(np.abs(dq))), 1e-300))
        q_new = np.minimum(np.maximum(q + dq, lo), hi)
        r_new, pos_new, rot_new = _residual(model, data, fid, target, q_new, scale)
        cost_new = float(r_new @ r_new)
        if cost_new >= cost:
            lam *= 10.0
            continue
        gain, lam = cost - cost_new, max(lam / 4.0, 1e-12)
        q, r, cost, pos, rot = q_new, r_new, cost_new, pos_new, rot_new
        if gain < 1e-9 * cost:
            break
        a = _lm_jacobian(model, data, fid, target, q, scale)
    return q, cost, pos, rot


def _lm_jacobian(model: pin.Model, data: pin.Data, fid: int, target: pin.SE3, q: np.ndarray,
                 scale: float) -> np.ndarray:
    """(6, n) Jacobian of minus :func:`_residual` at ``q``: world position rows, scaled log3 rows."""
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacement(model, data, fid)
    jac = pin.getFrameJacobian(model, data, fid, pin.LOCAL)  # (6, n), the EE twist in the EE frame
    rotation = data.oMf[fid].rotation
    return np.vstack([rotation @ jac[:3], scale * pin.Jlog3(target.rotation.T @ rotation) @ jac[3:]])

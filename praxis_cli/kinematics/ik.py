"""Per-arm inverse kinematics to the ``{side}_ee`` frame: damped least squares with joint limits and restarts.

The solver is the classic closed-loop IK on SE(3): the error is ``log(T_ee^-1 T_target)`` in the EE frame,
the step ``dq = J^T (J J^T + lambda I)^-1 e`` with the log-Jacobian, clipped to the joint limits. A solve
starts from ``q_init`` (warm start); if that does not converge it restarts from seeded random
configurations. Success means both residuals are under tolerance at the returned ``q``; nothing else.
"""

from __future__ import annotations

import math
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
    """

    position_tolerance_m: float = 1e-4
    rotation_tolerance_rad: float = 1e-3
    max_iterations: int = 60
    damping: float = 1e-6
    max_restarts: int = 20
    seed: int = 0


class _Arm(NamedTuple):
    """One arm's reduced model, its data, the EE frame id, joint names and cached limits (n,) [rad]."""

    model: pin.Model
    data: pin.Data
    fid: int
    names: tuple[str, ...]
    lo: np.ndarray
    hi: np.ndarray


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
            self._arms[side] = _Arm(model, model.createData(), model.getFrameId(ee_frame_name(side)), names, lo, hi)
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
        model, data, fid, _, lo, hi = self._arm(side)
        target = pin.SE3(target_T_robot_ee.rotation.matrix, target_T_robot_ee.translation)
        if q_init is None:
            q0 = self.nominal(side)
        else:
            q0 = np.maximum(np.asarray(q_init, float), lo)  # a fresh array, then clipped in place
            np.minimum(q0, hi, out=q0)
        q, pos, rot, total = _dls(model, data, fid, target, q0, lo, hi, options)
        if _within(pos, rot, options):  # the common, warm-started case
            q.setflags(write=False)
            return IKResult(True, q, pos, rot, total, 0)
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
    iters = 0
    while True:
        iMd = oMf.actInv(target)
        err = log6(iMd).vector  # (6,) (v, w) in the EE frame
        t, w = iMd.translation, err[3:]
        pos2, rot2 = dot(t, t), dot(w, w)
        if (pos2 <= pos_tol2 and rot2 <= rot_tol2) or iters == options.max_iterations:
            break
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
    return q, math.sqrt(pos2), math.sqrt(rot2), iters

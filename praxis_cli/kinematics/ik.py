"""Per-arm inverse kinematics to the ``{side}_ee`` frame: damped least squares with joint limits and restarts.

The solver is the classic closed-loop IK on SE(3): the error is ``log(T_ee^-1 T_target)`` in the EE frame,
the step ``dq = J^T (J J^T + lambda I)^-1 e`` with the log-Jacobian, clipped to the joint limits. A solve
starts from ``q_init`` (warm start); if that does not converge it restarts from seeded random
configurations. Success means both residuals are under tolerance at the returned ``q``; nothing else.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from praxis_cli.errors import InvalidInputError
from praxis_cli.geometry import SE3, SO3
from praxis_cli.kinematics.pin_model import arm_model
from praxis_cli.robots.assembly import SIDES, ee_frame_name

# Nominal arm posture [rad] (shoulder pitch, roll, yaw, elbow, wrist roll, pitch, yaw): upper arm down,
# forearm forward and slightly lowered, hands in front of the body. Roll sign flips on the right arm.
_NOMINAL_ARM = {"left": (0.0, 0.15, 0.0, 0.3, 0.0, 0.0, 0.0), "right": (0.0, -0.15, 0.0, 0.3, 0.0, 0.0, 0.0)}


_MAX_STEP_RAD = 0.5
"""Largest joint change in one iteration [rad] (a trust region that keeps far targets from overshooting)."""


@dataclass(frozen=True)
class IKResult:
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
        self._arms: dict[str, tuple[pin.Model, pin.Data, int, tuple[str, ...]]] = {}

    def _arm(self, side: str) -> tuple[pin.Model, pin.Data, int, tuple[str, ...]]:
        side = str(side)
        if side not in self._arms:
            if side not in SIDES:
                raise InvalidInputError(f"side is {side!r}, expected one of {', '.join(SIDES)}")
            model, names = arm_model(side, self.with_waist, self.robot_file)
            self._arms[side] = (model, model.createData(), model.getFrameId(ee_frame_name(side)), names)
        return self._arms[side]

    def joint_names(self, side: str) -> tuple[str, ...]:
        """Names of the joints in ``q`` for ``side``."""
        return self._arm(side)[3]

    def limits(self, side: str) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper position limits (n,) [rad] of ``side``'s joints."""
        model = self._arm(side)[0]
        return model.lowerPositionLimit.copy(), model.upperPositionLimit.copy()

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
        model, data, fid, _ = self._arm(side)
        pin.framesForwardKinematics(model, data, np.asarray(q, dtype=float))
        placement = data.oMf[fid]
        return SE3.from_rotation_translation(SO3.from_matrix(placement.rotation), placement.translation)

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
        model, data, fid, _ = self._arm(side)
        target = pin.SE3(
            np.array(target_T_robot_ee.rotation.as_matrix()), np.array(target_T_robot_ee.translation)
        )
        q0 = (
            self.nominal(side)
            if q_init is None
            else np.clip(np.asarray(q_init, float), model.lowerPositionLimit, model.upperPositionLimit)
        )
        best, total = None, 0
        rng = None
        for attempt in range(options.max_restarts + 1):
            if attempt:
                rng = rng or np.random.default_rng(options.seed)
                q0 = rng.uniform(model.lowerPositionLimit, model.upperPositionLimit)
            q, pos, rot, iters = _dls(model, data, fid, target, q0, options)
            total += iters
            if best is None or pos + 0.1 * rot < best[1] + 0.1 * best[2]:
                best = (q, pos, rot)
            if pos <= options.position_tolerance_m and rot <= options.rotation_tolerance_rad:
                break
        q, pos, rot = best
        q.setflags(write=False)
        ok = pos <= options.position_tolerance_m and rot <= options.rotation_tolerance_rad
        return IKResult(bool(ok), q, float(pos), float(rot), total, attempt)


def _residual(
    model: pin.Model, data: pin.Data, fid: int, target: pin.SE3, q: np.ndarray
) -> tuple[pin.SE3, np.ndarray]:
    """Error at ``q``; also leaves the joint Jacobians of ``q`` in ``data`` (one kinematics pass)."""
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacement(model, data, fid)
    iMd = data.oMf[fid].actInv(target)
    return iMd, pin.log6(iMd).vector


def _converged(iMd: pin.SE3, err: np.ndarray, options: IKOptions) -> bool:
    """Both residuals within tolerance (position: EE origin to target origin; rotation: angle)."""
    pos = float(np.linalg.norm(iMd.translation))
    return (
        pos <= options.position_tolerance_m
        and float(np.linalg.norm(err[3:])) <= options.rotation_tolerance_rad
    )


def _dls(
    model: pin.Model, data: pin.Data, fid: int, target: pin.SE3, q: np.ndarray, options: IKOptions
) -> tuple[np.ndarray, float, float, int]:
    """One damped-least-squares descent from ``q``; returns (q, position err, rotation err, iterations)."""
    lo, hi = model.lowerPositionLimit, model.upperPositionLimit
    iMd, err = _residual(model, data, fid, target, q)
    iters = 0
    for iters in range(1, options.max_iterations + 1):
        if _converged(iMd, err, options):
            iters -= 1
            break
        J = pin.getFrameJacobian(model, data, fid, pin.LOCAL)
        J = -pin.Jlog6(iMd.inverse()) @ J  # (6, n)
        lam = options.damping + 1e-3 * float(err @ err)
        dq = -J.T @ np.linalg.solve(J @ J.T + lam * np.eye(6), err)
        step = float(np.max(np.abs(dq)))
        if step > _MAX_STEP_RAD:
            dq *= _MAX_STEP_RAD / step
        q = np.clip(q + dq, lo, hi)
        iMd, err = _residual(model, data, fid, target, q)
    # Errors in the target frame: position of the EE relative to the target, and the rotation angle.
    pos = float(np.linalg.norm(iMd.translation))
    rot = float(np.linalg.norm(pin.log3(iMd.rotation)))
    return q, pos, rot, iters

"""Stage 2: closed-loop posture calibration, as the paper's "Posture Calibration for Pre-Manipulation".

From the robot-frame positions of the task objects: x of the object with the largest |x|, y and z averaged
over the objects. The height is corrected first, toward the demonstration's mean object height z_ref; then
(x, y) is driven toward (x_ref, y_ref) = (0.4, 0) m by a bounded PI law with deadbands eps_x, eps_y and speed
clips v_max, issued at a fixed rate until both errors are inside their deadbands (manipulation-ready).

One addition to the paper's law, before it starts: the heading. Where the table the task stands at is perceived,
the robot first turns in place until it faces a side of the table squarely (:func:`heading_error`,
:func:`heading_rate`), as the demonstration's camera did. A turning approach stops with the target ahead but the
body up to 12 deg across the table, and the x/y law alone leaves it so (docs/RUNTIME.md, "Facing the table").
"""

from __future__ import annotations

import enum
import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass

import numpy as np

from praxis_cli.geometry import SE3


@dataclass(frozen=True)
class CalibrationConfig:
    """Parameters of the posture calibration (all recorded in the run log).

    Attributes:
        x_ref_m: Forward reference of the selected object [m] (paper: 0.4).
        y_ref_m: Lateral reference of the mean object position [m] (paper: 0).
        z_ref_m: Mean object height in the demonstration, robot frame [m]; None = no height correction.
        eps_x_m: Forward deadband [m].
        eps_y_m: Lateral deadband [m].
        eps_z_m: Height deadband [m].
        kp: Proportional gain on (x, y) [1/s].
        ki: Integral gain on (x, y) [1/s^2].
        integral_limit_m_s: Anti-windup bound on each accumulated error [m s].
        v_max_x_mps: Forward speed clip [m/s].
        v_max_y_mps: Lateral speed clip [m/s].
        height_rate_mps: Largest height change per second while correcting [m/s].
        height_limits_m: Allowed commanded pelvis heights [m].
        rate_hz: Rate at which commands are recomputed [Hz].
        settle_s: Time the errors must stay inside the deadbands [s].
        timeout_s: Give up after this long [s].
        capture_radius_m: Navigation success: every object within this distance of (x_ref, y_ref) in xy [m]
            (navigation stops up to 0.7 m short of the objects, ``navigation.StoppingRegion``).
        align_heading: Turn to face the perceived table squarely before the (x, y) law (not in the paper).
        eps_yaw_rad: Heading deadband [rad].
        k_yaw: Proportional gain on the heading [1/s].
        yaw_rate_max_radps: Turn-rate clip [rad/s].
    """

    x_ref_m: float = 0.4
    y_ref_m: float = 0.0
    z_ref_m: float | None = None
    eps_x_m: float = 0.02
    eps_y_m: float = 0.02
    eps_z_m: float = 0.01
    kp: float = 1.2
    ki: float = 0.15
    integral_limit_m_s: float = 0.2
    v_max_x_mps: float = 0.2
    v_max_y_mps: float = 0.15
    height_rate_mps: float = 0.1
    height_limits_m: tuple[float, float] = (0.6, 0.8)
    rate_hz: float = 10.0
    settle_s: float = 0.4
    timeout_s: float = 20.0
    capture_radius_m: float = 0.4
    align_heading: bool = True
    eps_yaw_rad: float = math.radians(1.0)
    k_yaw: float = 1.0
    yaw_rate_max_radps: float = 0.3

    def as_dict(self) -> dict[str, object]:
        """The parameters as a JSON-ready dict."""
        return asdict(self)

    def period_ticks(self, control_dt_s: float) -> int:
        """Control ticks of ``control_dt_s`` [s] between two updates at ``rate_hz`` (at least 1)."""
        return max(1, int(round(1.0 / (self.rate_hz * control_dt_s))))


class CalibrationPhase(enum.Enum):
    """Where the calibration is."""

    HEIGHT = "height"
    PLANAR = "planar"
    READY = "ready"


@dataclass(frozen=True)
class CalibrationFeature:
    """The paper's calibration feature: (x, y, z) from the object positions [m], robot frame."""

    x: float
    y: float
    z: float


def calibration_feature(positions_robot: Mapping[str, np.ndarray]) -> CalibrationFeature:
    """X of the object with the largest |x|; y and z averaged over all objects.

    Args:
        positions_robot: Object name -> (3,) position in the robot frame [m]; nonempty.
    """
    if not positions_robot:
        raise ValueError("no object positions, expected at least one task object")
    xyz = np.array([np.asarray(p, float)[:3] for p in positions_robot.values()])
    star = int(np.argmax(np.abs(xyz[:, 0])))
    return CalibrationFeature(float(xyz[star, 0]), float(xyz[:, 1].mean()), float(xyz[:, 2].mean()))


@dataclass(frozen=True)
class CalibrationCommand:
    """One calibration output.

    Attributes:
        vx: Forward velocity [m/s].
        vy: Lateral velocity [m/s].
        height_m: Commanded pelvis height [m].
        phase: Phase after this update.
        error: (3,) x - x_ref, y - y_ref, z_ref - z [m].
    """

    vx: float
    vy: float
    height_m: float
    phase: CalibrationPhase
    error: tuple[float, float, float]


class PostureCalibrator:
    """The paper's calibration law; call :meth:`update` at ``config.rate_hz``.

    State: the phase, the accumulated (x, y) error and the time inside the deadbands.
    """

    def __init__(self, config: CalibrationConfig, height_m: float) -> None:
        self.config = config
        self.height_cmd_m = float(height_m)
        self.integral = np.zeros(2)
        self.inside_s = 0.0
        self.phase = CalibrationPhase.HEIGHT if config.z_ref_m is not None else CalibrationPhase.PLANAR

    def update(self, feature: CalibrationFeature, dt: float) -> CalibrationCommand:
        """One update from the current feature; ``dt`` [s] is the time since the last update."""
        c = self.config
        ex, ey = feature.x - c.x_ref_m, feature.y - c.y_ref_m
        ez = 0.0 if c.z_ref_m is None else c.z_ref_m - feature.z
        if self.phase is CalibrationPhase.HEIGHT:
            return self._height_step(ez, dt, (ex, ey, ez))
        vx, vy = self._planar(np.array([ex, ey]), dt)
        inside = vx == 0.0 and vy == 0.0
        self.inside_s = self.inside_s + dt if inside else 0.0
        if self.inside_s >= c.settle_s:
            self.phase = CalibrationPhase.READY
        return CalibrationCommand(vx, vy, self.height_cmd_m, self.phase, (ex, ey, ez))

    def _height_step(self, ez: float, dt: float, error: tuple[float, float, float]) -> CalibrationCommand:
        """Move the commanded height so objects rise by ez (lower the pelvis by ez), rate limited."""
        c = self.config
        if abs(ez) <= c.eps_z_m:
            self.phase = CalibrationPhase.PLANAR
        else:
            step = float(np.clip(-ez, -c.height_rate_mps * dt, c.height_rate_mps * dt))
            self.height_cmd_m = float(np.clip(self.height_cmd_m + step, *c.height_limits_m))
            if self.height_cmd_m in c.height_limits_m:
                self.phase = CalibrationPhase.PLANAR
        return CalibrationCommand(0.0, 0.0, self.height_cmd_m, self.phase, error)

    def _planar(self, e: np.ndarray, dt: float) -> tuple[float, float]:
        """Bounded PI on (x, y) with deadbands; the integral only accumulates outside the deadband."""
        c = self.config
        eps = np.array([c.eps_x_m, c.eps_y_m])
        vmax = np.array([c.v_max_x_mps, c.v_max_y_mps])
        outside = np.abs(e) > eps
        self.integral = np.where(
            outside, np.clip(self.integral + e * dt, -c.integral_limit_m_s, c.integral_limit_m_s), 0.0
        )
        v = np.where(outside, np.clip(c.kp * e + c.ki * self.integral, -vmax, vmax), 0.0)
        return float(v[0]), float(v[1])


def heading_error(T_robot_fixture: SE3) -> float:
    """The turn [rad, counter-clockwise +] that makes the robot face a side of the fixture squarely.

    The fixture's yaw in the robot frame (its x axis about the robot's z), wrapped to the nearest quarter turn:
    in [-pi/4, pi/4). A rectangular table has four sides, any of which the robot may stand at; its frame's axes
    are the demonstration robot frame's (``tasks/fixtures.py``).
    """
    R = T_robot_fixture.rotation.as_matrix()
    yaw = math.atan2(float(R[1, 0]), float(R[0, 0]))
    return (yaw + math.pi / 4.0) % (math.pi / 2.0) - math.pi / 4.0


def heading_rate(error_rad: float, config: CalibrationConfig) -> float:
    """Yaw rate [rad/s] toward a zero heading error: proportional, clipped, 0 inside the deadband."""
    if abs(error_rad) <= config.eps_yaw_rad:
        return 0.0
    return float(np.clip(config.k_yaw * error_rad, -config.yaw_rate_max_radps, config.yaw_rate_max_radps))


def within_capture(positions_robot: Mapping[str, np.ndarray], config: CalibrationConfig) -> bool:
    """Navigation success: every object's xy within ``capture_radius_m`` of (x_ref, y_ref)."""
    ref = np.array([config.x_ref_m, config.y_ref_m])
    return bool(positions_robot) and all(
        float(np.linalg.norm(np.asarray(p, float)[:2] - ref)) <= config.capture_radius_m
        for p in positions_robot.values()
    )


__all__ = [
    "CalibrationCommand",
    "CalibrationConfig",
    "CalibrationFeature",
    "CalibrationPhase",
    "PostureCalibrator",
    "calibration_feature",
    "heading_error",
    "heading_rate",
    "within_capture",
]

"""The interface the runtime drives: observation and command value types and the ``Backend`` Protocol.

Backends (``praxis_cli.backends``: the MuJoCo simulator, the fake, later the robot) implement it; the
runtime never imports a backend. The contract is docs/briefs/RUNTIME_INTERFACE.md. Frames follow
docs/CONVENTIONS.md: ``robot`` is the current pelvis (x forward, y left, z up), ``world`` is fixed, z up.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from praxis_cli.geometry import SE3, Side
from praxis_cli.recording import Intrinsics

CONTROL_RATE_HZ = 50.0
"""Rate of the runtime's control loop and of HOMIE's lower-body command set [Hz]."""

CONTROL_DT_S = 1.0 / CONTROL_RATE_HZ
"""One control tick [s]."""

FINGER_NAMES = ("thumb", "index", "middle", "ring", "pinky")
"""Finger order of every per-finger array (tactile readings, regulated forces)."""


def _frozen(array: np.ndarray, dtype: type = float) -> np.ndarray:
    out = np.array(array, dtype=dtype, copy=True)
    out.setflags(write=False)
    return out


@dataclass(frozen=True)
class TactileReading:
    """Tactile forces of one hand, fingers in the order of :data:`FINGER_NAMES`.

    Attributes:
        normal_force_n: (5,) normal force per fingertip, >= 0 [N].
        tangential_force_n: (5, 2) tangential force per fingertip in its touch frame (x, y tangent axes) [N].
        indentation_m: (5,) normal penetration / pad compression per fingertip, >= 0 [m].
    """

    normal_force_n: np.ndarray
    tangential_force_n: np.ndarray
    indentation_m: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "normal_force_n", _frozen(self.normal_force_n).reshape(5))
        object.__setattr__(self, "tangential_force_n", _frozen(self.tangential_force_n).reshape(5, 2))
        object.__setattr__(self, "indentation_m", _frozen(self.indentation_m).reshape(5))

    @staticmethod
    def zero() -> TactileReading:
        """A reading without contact."""
        return TactileReading(np.zeros(5), np.zeros((5, 2)), np.zeros(5))


@dataclass(frozen=True)
class BaseState:
    """State of the floating base.

    Attributes:
        T_world_pelvis: Odometry pose of the pelvis in the world (sim: ground truth, drift-free); world z up.
        velocity: (3,) vx, vy [m/s] in the pelvis heading frame and yaw rate [rad/s].
        height_m: Pelvis height above the floor [m].
    """

    T_world_pelvis: SE3
    velocity: np.ndarray
    height_m: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "velocity", _frozen(self.velocity).reshape(3))


@dataclass(frozen=True)
class CameraFrame:
    """One head-camera frame (rendered in sim).

    Attributes:
        t_s: Backend time of the frame [s].
        color_rgb: (H, W, 3) uint8 colour image.
        depth_mm: (H, W) uint16 depth aligned to the colour image [mm], 0 = no depth.
        intrinsics: Pinhole intrinsics of the colour camera (optical frame).
        T_robot_camera: Pose of the colour optical frame in the robot (pelvis) frame at ``t_s``.
    """

    t_s: float
    color_rgb: np.ndarray
    depth_mm: np.ndarray
    intrinsics: Intrinsics
    T_robot_camera: SE3


@dataclass(frozen=True)
class Observation:
    """Everything the runtime reads from a backend at one control tick.

    Attributes:
        t_s: Backend time [s].
        q: Joint name -> position [rad] (the G1's 29 body joints and both hands' 11 joints each).
        dq: Joint name -> velocity [rad/s].
        hand_motors: Side -> (6,) measured motor positions 0..1000, SDK motor order.
        tactile: Side -> tactile reading of that hand.
        base: Floating-base state.
    """

    t_s: float
    q: dict[str, float]
    dq: dict[str, float]
    hand_motors: dict[Side, np.ndarray]
    tactile: dict[Side, TactileReading]
    base: BaseState


@dataclass(frozen=True)
class BaseCommand:
    """HOMIE's lower-body command set, sent at 50 Hz.

    Attributes:
        vx: Forward velocity in the pelvis heading frame [m/s].
        vy: Lateral velocity, left positive [m/s].
        yaw_rate: Yaw rate, counter-clockwise positive [rad/s].
        height_m: Commanded pelvis height above the floor [m].
    """

    vx: float
    vy: float
    yaw_rate: float
    height_m: float


@dataclass(frozen=True)
class Command:
    """One control-tick command to the whole robot.

    Attributes:
        arm_q: Side -> (7,) arm joint targets [rad], per-arm order of docs/CONVENTIONS.md; absent = hold.
        waist_q: (3,) waist yaw, roll, pitch targets [rad], or None to hold.
        hand_motors: Side -> (6,) integer motor targets 0..1000, SDK order; absent = hold.
        base: Lower-body command, or None to stand still at the current height.
    """

    arm_q: dict[Side, np.ndarray]
    waist_q: np.ndarray | None
    hand_motors: dict[Side, np.ndarray]
    base: BaseCommand | None


@runtime_checkable
class Backend(Protocol):
    """A simulator or robot the runtime drives at :data:`CONTROL_RATE_HZ`."""

    name: str

    def connect(self) -> None:
        """Start or reach the backend; idempotent. Raises ``BackendUnavailableError``."""

    def close(self) -> None:
        """Release the backend; idempotent."""

    def __enter__(self) -> Backend: ...

    def __exit__(self, *exc: object) -> None: ...

    def observe(self) -> Observation:
        """The state at the current tick."""
        ...

    def capture(self) -> CameraFrame:
        """A head-camera frame at the current tick, on demand."""
        ...

    def command(self, command: Command) -> Command:
        """Apply joint limits and queue ``command`` for the next tick; returns what was actually sent."""
        ...

    def tick(self) -> float:
        """Advance to the next control tick; returns the backend time [s]."""
        ...


@runtime_checkable
class GroundTruth(Protocol):
    """Simulator ground truth (oracle perception and evaluation); robots do not implement it."""

    def object_poses(self) -> dict[str, SE3]:
        """``T_robot_object`` for every task object, robot = the current pelvis."""
        ...


@dataclass(frozen=True)
class StartPose:
    """Where the robot starts, relative to the manipulation-ready pelvis pose the task layout is given in.

    The layout's object poses are ``T_robot_object`` for the robot standing at its manipulation-ready pose
    ("ready"). A backend places the pelvis at ``T_world_ready @ T_ready_start()`` (same height) at reset.

    Attributes:
        distance_m: How far back (along -x of the ready pose) the robot starts [m].
        lateral_m: Lateral offset, left positive [m].
        yaw_rad: Heading of the start pose relative to the ready pose, counter-clockwise [rad]
            (the "turn" approach: the target is off-axis by -yaw).
    """

    distance_m: float = 0.0
    lateral_m: float = 0.0
    yaw_rad: float = 0.0

    def T_ready_start(self) -> SE3:
        """The start pelvis pose in the ready pelvis frame."""
        return SE3.from_rpy_xyz((0.0, 0.0, self.yaw_rad), (-self.distance_m, self.lateral_m, 0.0))


@dataclass(frozen=True)
class BackendOptions:
    """What ``praxis_cli.backends.make_backend(name, task, layout, options)`` receives from the CLI.

    Attributes:
        seed: Seed of every random source of the backend.
        start: Start pose relative to the ready pose (navigation protocols).
        camera: Whether head-camera frames will be captured (a backend may skip renderer set-up if not).
        camera_size: (width, height) of captured frames [px].
    """

    seed: int = 0
    start: StartPose = StartPose()
    camera: bool = False
    camera_size: tuple[int, int] = (640, 480)


__all__ = [
    "CONTROL_DT_S",
    "CONTROL_RATE_HZ",
    "FINGER_NAMES",
    "Backend",
    "BackendOptions",
    "BaseCommand",
    "BaseState",
    "CameraFrame",
    "Command",
    "GroundTruth",
    "Observation",
    "StartPose",
    "TactileReading",
]

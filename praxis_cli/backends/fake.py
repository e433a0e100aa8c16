"""``FakeBackend``: a pure-numpy stand-in for a robot or simulator, for fast runtime tests.

Arm, waist and hand targets are tracked with first-order lag; the base follows a noiseless
:class:`~praxis_cli.backends.wbc.KinematicBaseController`; object poses and fingertip contacts are
scripted. No physics, no rendering: ``capture`` returns a flat grey image and a constant depth.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace

import numpy as np

from praxis_cli.backends.limits import (
    angles_from_motor_commands,
    body_targets,
    clip_command,
    hand_joints,
    motor_joint_names,
    motor_positions_from_angles,
)
from praxis_cli.backends.sim.options import D435I_COLOR_640x480
from praxis_cli.backends.wbc import KinematicBaseController, KinematicBaseOptions
from praxis_cli.errors import BackendUnavailableError
from praxis_cli.geometry import SE3, Side
from praxis_cli.recording import Intrinsics
from praxis_cli.robots import (
    FULL_JOINT_NAMES,
    NOMINAL_PELVIS_HEIGHT_M,
    REVO2_MIMIC,
    WAIST_JOINT_NAMES,
    T_robot_camera,
)
from praxis_cli.runtime.interface import (
    CONTROL_DT_S,
    CameraFrame,
    Command,
    Observation,
    StartPose,
    TactileReading,
)

ContactScript = Callable[[float, Mapping[Side, np.ndarray]], Mapping[Side, TactileReading]]
"""(time [s], side -> (6,) measured motor positions) -> side -> tactile reading (sides absent read zero)."""


def closing_contact(side: Side, contact_at: float = 600.0, stiffness_n: float = 0.02) -> ContactScript:
    """A scripted grasp of ``side``'s hand.

    Each finger touches an object once its motor passes ``contact_at`` and presses with ``stiffness_n``
    [N] per motor unit beyond it (thumb = motor 0, fingers = motors 2..5).
    """
    finger_motor = (0, 2, 3, 4, 5)

    def script(t_s: float, motors: Mapping[Side, np.ndarray]) -> Mapping[Side, TactileReading]:
        press = np.maximum(np.asarray(motors[side], float)[list(finger_motor)] - contact_at, 0.0)
        return {side: TactileReading(stiffness_n * press, np.zeros((5, 2)), 1e-5 * press)}

    return script


@dataclass(frozen=True)
class FakeOptions:
    """Fake backend behaviour.

    Attributes:
        time_constant_s: First-order lag of joint and motor tracking [s].
        object_poses: Object name -> ``T_robot_object`` at t = 0 (a task layout); objects never move.
        contacts: Tactile script; None = never any contact.
        intrinsics: Size and intrinsics of the (blank) camera frames.
        depth_mm: Constant depth of the blank frames [mm].
    """

    time_constant_s: float = 0.1
    object_poses: Mapping[str, SE3] = field(default_factory=dict)
    contacts: ContactScript | None = None
    intrinsics: Intrinsics = D435I_COLOR_640x480
    depth_mm: int = 1000


class FakeBackend:
    """Backend + GroundTruth without physics (see the module docstring)."""

    name = "fake"

    def __init__(self, options: FakeOptions | None = None) -> None:
        self.options = options or FakeOptions()
        self._connected = False
        self.start = StartPose()
        """Start pose relative to the ready pose (the layout's robot frame); set before ``connect``."""

    def connect(self) -> None:
        """Reset to t = 0, joints at zero, hands open, pelvis at the nominal height (idempotent)."""
        if self._connected:
            return
        self._t = 0.0
        self._q = dict.fromkeys(FULL_JOINT_NAMES, 0.0)
        self._dq = dict.fromkeys(FULL_JOINT_NAMES, 0.0)
        self._targets: dict[str, float] = {}
        self._base = KinematicBaseController(
            replace(KinematicBaseOptions(), noise_fraction=0.0, noise_floor=0.0)
        )
        self._T_world_robot0 = SE3.from_translation((0.0, 0.0, NOMINAL_PELVIS_HEIGHT_M))
        self._base.reset(self._T_world_robot0 @ self.start.T_ready_start())
        self._base_command = None
        self._connected = True

    def close(self) -> None:
        """Disconnect (idempotent)."""
        self._connected = False

    def __enter__(self) -> FakeBackend:
        self.connect()
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _require(self) -> None:
        if not self._connected:
            raise BackendUnavailableError("the fake backend is not connected, expected connect() first")

    def command(self, command: Command) -> Command:
        """Clip and queue ``command``; returns the clipped command."""
        self._require()
        sent = clip_command(command)
        self._targets.update(body_targets(sent))
        for side, motors in sent.hand_motors.items():
            self._targets.update(_hand_targets(side, motors))
        self._base_command = sent.base
        return sent

    def tick(self) -> float:
        """Advance 20 ms: joints move a first-order step toward their targets, the base integrates."""
        self._require()
        alpha = 1.0 - np.exp(-CONTROL_DT_S / self.options.time_constant_s)
        for name, target in self._targets.items():
            step = alpha * (target - self._q[name])
            self._q[name] += step
            self._dq[name] = step / CONTROL_DT_S
        self._base.update(self._base_command, CONTROL_DT_S)
        self._t = round(self._t + CONTROL_DT_S, 9)
        return self._t

    def _motors(self) -> dict[Side, np.ndarray]:
        out = {}
        for side in Side:
            m = motor_positions_from_angles(side, np.array([self._q[n] for n in motor_joint_names(side)]))
            m.setflags(write=False)
            out[side] = m
        return out

    def observe(self) -> Observation:
        """Tracked joint states, motor positions, scripted tactile and the integrated base."""
        self._require()
        motors = self._motors()
        scripted = self.options.contacts(self._t, motors) if self.options.contacts else {}
        tactile = {s: scripted.get(s, TactileReading.zero()) for s in Side}
        return Observation(self._t, dict(self._q), dict(self._dq), motors, tactile, self._base.state())

    def capture(self) -> CameraFrame:
        """A blank frame (grey colour, constant depth) with the head camera's pose at the current waist."""
        self._require()
        k = self.options.intrinsics
        rgb = np.full((k.height, k.width, 3), 128, np.uint8)
        depth = np.full((k.height, k.width), self.options.depth_mm, np.uint16)
        waist = [self._q[n] for n in WAIST_JOINT_NAMES]
        return CameraFrame(self._t, rgb, depth, k, T_robot_camera(waist))

    def object_poses(self) -> dict[str, SE3]:
        """``T_robot_object`` of the scripted objects, robot = the current pelvis."""
        self._require()
        T_robot_robot0 = self._base.state().T_world_pelvis.inverse() @ self._T_world_robot0
        return {name: T_robot_robot0 @ T for name, T in self.options.object_poses.items()}


def _hand_targets(side: Side, motors: np.ndarray) -> dict[str, float]:
    """All 11 hand joint targets [rad] of ``side`` for (6,) motor commands (distal joints by mimic)."""
    angles = dict(
        zip(motor_joint_names(side), angles_from_motor_commands(side, motors).tolist(), strict=True)
    )
    names = dict(
        zip(
            (n.removeprefix(f"{side.value}_").removesuffix("_joint") for n in hand_joints(side)),
            hand_joints(side),
            strict=True,
        )
    )
    for distal, (source, ratio) in REVO2_MIMIC.items():
        angles[names[distal]] = ratio * angles[names[source]]
    return angles

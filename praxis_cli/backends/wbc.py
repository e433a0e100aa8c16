"""Whole-body control behind HOMIE's command set [vx, vy, yaw_rate, pelvis height] at 50 Hz.

:class:`WholeBodyController` is what a backend drives with :class:`~praxis_cli.runtime.interface.BaseCommand`.
:class:`KinematicBaseController` is the simulator's (and the fake's) implementation: it is **not a learned
balance policy**. It moves the floating base like a well-behaved walking controller would look from above:
first-order tracking lag, acceleration limits, command noise, flat pelvis. The legs do not walk; the
simulator holds them in a standing posture. A learned policy (e.g. HOMIE's ONNX checkpoint, licensed
CC BY-NC-SA 4.0, so opt-in only) would implement the same Protocol with ``kinematic = False`` and drive
the leg actuators instead (docs/SIMULATOR.md, "Whole-body control").
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from praxis_cli.errors import InvalidInputError
from praxis_cli.geometry import SE3, SO3
from praxis_cli.runtime.interface import BaseCommand, BaseState


@runtime_checkable
class WholeBodyController(Protocol):
    """Lower-body controller following HOMIE commands.

    Attributes:
        kinematic: True when the controller moves the pelvis directly (the backend then writes
            :meth:`state` into the floating base every physics step); False for a policy that drives
            the legs and lets physics move the pelvis.
    """

    kinematic: bool

    def reset(self, T_world_pelvis: SE3) -> None:
        """Start at rest at ``T_world_pelvis`` (world z up; its z is the pelvis height [m])."""

    def update(self, command: BaseCommand | None, dt: float) -> None:
        """Advance by ``dt`` [s] toward ``command`` (None: stand still at the last commanded height)."""

    def state(self) -> BaseState:
        """The current base state."""
        ...


@dataclass(frozen=True)
class KinematicBaseOptions:
    """Response of :class:`KinematicBaseController`.

    Attributes:
        time_constant_s: First-order tracking lag of the velocities and height [s].
        max_linear_accel: Acceleration limit on vx, vy [m/s^2].
        max_yaw_accel: Acceleration limit on the yaw rate [rad/s^2].
        max_height_rate: Largest pelvis height rate [m/s].
        noise_fraction: Velocity noise standard deviation as a fraction of the commanded speed.
        noise_floor: Velocity noise standard deviation while moving, added to the fraction [m/s, rad/s].
        noise_time_s: Correlation time of the (Ornstein-Uhlenbeck) velocity noise [s].
        seed: Seed of the noise generator.
    """

    time_constant_s: float = 0.2
    max_linear_accel: float = 1.5
    max_yaw_accel: float = 3.0
    max_height_rate: float = 0.15
    noise_fraction: float = 0.05
    noise_floor: float = 0.005
    noise_time_s: float = 0.3
    seed: int = 0

    def __post_init__(self) -> None:
        positive = ("time_constant_s", "max_linear_accel", "max_yaw_accel", "max_height_rate", "noise_time_s")
        for name in positive:
            if not getattr(self, name) > 0:
                raise InvalidInputError(f"{name} is {getattr(self, name)}, expected > 0")
        if self.noise_fraction < 0 or self.noise_floor < 0:
            raise InvalidInputError("noise_fraction and noise_floor must be >= 0")


class KinematicBaseController:
    """Moves a flat pelvis (x, y, yaw, height) to follow HOMIE commands; not a balance policy.

    Velocities are in the pelvis heading frame (vx forward, vy left) and the yaw rate about world z.
    Noise is zero while the command is zero, so a standing robot does not drift.
    """

    kinematic = True

    def __init__(self, options: KinematicBaseOptions | None = None) -> None:
        self.options = options or KinematicBaseOptions()
        self.reset(SE3.identity())

    def reset(self, T_world_pelvis: SE3) -> None:
        """Start at rest at ``T_world_pelvis``; roll and pitch are dropped (the pelvis stays flat)."""
        R = T_world_pelvis.rotation.as_matrix()
        x, y, z = T_world_pelvis.translation
        self._pose = [float(x), float(y), float(np.arctan2(R[1, 0], R[0, 0]))]  # x [m], y [m], yaw [rad]
        self._height = float(z)
        self._height_target = float(z)
        self._velocity = [0.0, 0.0, 0.0]  # vx, vy [m/s], yaw rate [rad/s]
        self._noise = [0.0, 0.0, 0.0]
        self._normals = _NormalStream(self.options.seed)
        self._decay: tuple[float, float, float] | None = None  # dt, the noise's decay and kick scale over dt
        self._pose_key: tuple[float, float, float, float] | None = None
        self._T_world_pelvis = SE3.identity()

    def update(self, command: BaseCommand | None, dt: float) -> None:
        """Advance ``dt`` [s] toward ``command``.

        The velocity follows with lag and acceleration limits, noise is added, the pose and height integrate.
        Scalar arithmetic: the simulator calls this every 2 ms physics step.
        """
        o = self.options
        target = (0.0, 0.0, 0.0) if command is None else (command.vx, command.vy, command.yaw_rate)
        if command is not None:
            self._height_target = float(command.height_m)
        gain = min(dt / o.time_constant_s, 1.0)
        limits = (o.max_linear_accel * dt, o.max_linear_accel * dt, o.max_yaw_accel * dt)
        self._velocity = [v + _clip((t - v) * gain, lim) for v, t, lim in zip(self._velocity, target, limits,
                                                                              strict=True)]
        self._update_noise(target, dt)
        vx, vy, wz = self._noisy_velocity()
        c, s = float(np.cos(self._pose[2])), float(np.sin(self._pose[2]))
        x, y, yaw = self._pose
        self._pose = [x + dt * (c * vx - s * vy), y + dt * (s * vx + c * vy), yaw + dt * wz]
        self._height += _clip((self._height_target - self._height) * gain, o.max_height_rate * dt)

    def _update_noise(self, target: tuple[float, float, float], dt: float) -> None:
        """Ornstein-Uhlenbeck velocity noise, its size proportional to the commanded speed."""
        o = self.options
        if self._decay is None or self._decay[0] != dt:
            decay = np.exp(-dt / o.noise_time_s)
            self._decay = (dt, float(decay), float(np.sqrt(1.0 - decay**2)))
        _, decay, scale = self._decay
        moving = any(t != 0.0 for t in target)
        sigmas = [(o.noise_fraction * abs(t) + o.noise_floor) if moving else 0.0 for t in target]
        kicks = self._normals.take3()
        self._noise = [decay * n + sigma * scale * k for n, sigma, k in zip(self._noise, sigmas, kicks, strict=True)]

    def _noisy_velocity(self) -> list[float]:
        """vx, vy [m/s], yaw rate [rad/s] with the noise."""
        return [v + n for v, n in zip(self._velocity, self._noise, strict=True)]

    def state(self) -> BaseState:
        """Pose (flat, at the current height), velocity including noise, and height.

        The pose object is reused while x, y, yaw and height are unchanged (a standing robot's, every physics
        step of manipulation), so a backend can keep what it derived from it.
        """
        key = (self._pose[0], self._pose[1], self._pose[2], self._height)
        if key != self._pose_key:
            self._pose_key = key
            self._T_world_pelvis = SE3(SO3.about_z(key[2]), np.array([key[0], key[1], key[3]]))
        return BaseState(T_world_pelvis=self._T_world_pelvis, velocity=np.array(self._noisy_velocity()),
                         height_m=self._height)


def _clip(value: float, limit: float) -> float:
    """``value`` clipped to [-limit, limit] (``np.clip``'s result, on a float)."""
    return min(max(value, -limit), limit)


class _NormalStream:
    """Standard normal draws of one seeded generator, three at a time, drawn from it in blocks.

    A block of ``3 n`` draws holds the same numbers as ``n`` draws of three (numpy's ``Generator`` fills
    an array in order), so the noise is that of drawing three per step, at a fraction of the cost.
    """

    _BLOCK = 3 * 512

    def __init__(self, seed: int) -> None:
        self._rng = np.random.default_rng(seed)
        self._block: list[float] = []
        self._next = 0

    def take3(self) -> tuple[float, float, float]:
        """The next three draws."""
        if self._next == len(self._block):
            self._block = self._rng.standard_normal(self._BLOCK).tolist()
            self._next = 0
        i = self._next
        self._next += 3
        return self._block[i], self._block[i + 1], self._block[i + 2]

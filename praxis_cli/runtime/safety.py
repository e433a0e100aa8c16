"""Safety on every command: joint position, velocity and acceleration limits; stale-perception detection.

:class:`CommandLimiter` keeps the last command sent per channel and clamps each new one so that, tick to
tick, no joint leaves its range, moves faster than its velocity limit or changes speed faster than its
acceleration limit. The runtime routes every arm and hand command through it, whatever produced them.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from functools import cache

import numpy as np

from praxis_cli.geometry import Side
from praxis_cli.robots import arm_joint_names, g1_revo2_model


@dataclass(frozen=True)
class SafetyConfig:
    """Limits and watchdogs (recorded in the run log).

    Attributes:
        arm_velocity_radps: Arm joint speed limit [rad/s] (also capped by the model's limits).
        arm_acceleration_radps2: Arm joint acceleration limit [rad/s^2].
        hand_velocity_ups: Hand motor speed limit [units/s].
        hand_acceleration_ups2: Hand motor acceleration limit [units/s^2].
        position_margin_rad: Keep commands this far inside the joint ranges [rad].
        stale_perception_s: Stop safely when the objects a stage needs are older than this [s].
    """

    arm_velocity_radps: float = 1.5
    arm_acceleration_radps2: float = 6.0
    hand_velocity_ups: float = 2500.0
    hand_acceleration_ups2: float = 20000.0
    position_margin_rad: float = 0.01
    stale_perception_s: float = 1.0

    def as_dict(self) -> dict[str, object]:
        """The parameters as a JSON-ready dict."""
        return asdict(self)


@cache
def arm_ranges(side: Side) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Lower, upper [rad] and velocity [rad/s] limits (7,) of one arm, from the robot model."""
    limits = {j.name: j.limits for j in g1_revo2_model().joints if j.limits is not None}
    names = arm_joint_names(str(side))
    lo = np.array([limits[n].lower for n in names])
    hi = np.array([limits[n].upper for n in names])
    vel = np.array([limits[n].velocity for n in names])
    for a in (lo, hi, vel):
        a.setflags(write=False)
    return lo, hi, vel


class _Channel:
    """Rate and acceleration limiting of one vector channel (state: last value and last velocity)."""

    def __init__(self, lower: np.ndarray, upper: np.ndarray, velocity: np.ndarray, acceleration: np.ndarray) -> None:
        self.lower, self.upper, self.velocity, self.acceleration = lower, upper, velocity, acceleration
        self.value: np.ndarray | None = None
        self.speed = np.zeros_like(lower)

    def reset(self, value: np.ndarray) -> None:
        self.value = np.clip(np.asarray(value, float), self.lower, self.upper)
        self.speed = np.zeros_like(self.lower)

    def limit(self, target: np.ndarray, dt: float) -> np.ndarray:
        target = np.clip(np.asarray(target, float), self.lower, self.upper)
        if self.value is None:
            self.reset(target)
            return self.value.copy()
        wanted = (target - self.value) / dt
        dv = np.clip(wanted - self.speed, -self.acceleration * dt, self.acceleration * dt)
        speed = np.clip(self.speed + dv, -self.velocity, self.velocity)
        value = np.clip(self.value + speed * dt, self.lower, self.upper)
        self.speed = (value - self.value) / dt
        self.value = value
        return value.copy()


class CommandLimiter:
    """Per-arm and per-hand command limiting (see the module docstring)."""

    def __init__(self, config: SafetyConfig = SafetyConfig()) -> None:
        self.config = config
        self._arms: dict[Side, _Channel] = {}
        self._hands: dict[Side, _Channel] = {}
        for side in Side:
            lo, hi, vel = arm_ranges(side)
            m = config.position_margin_rad
            self._arms[side] = _Channel(lo + m, hi - m, np.minimum(vel, config.arm_velocity_radps),
                                        np.full(7, config.arm_acceleration_radps2))
            self._hands[side] = _Channel(np.zeros(6), np.full(6, 1000.0), np.full(6, config.hand_velocity_ups),
                                         np.full(6, config.hand_acceleration_ups2))

    def reset(self, arm_q: dict[Side, np.ndarray], hand_motors: dict[Side, np.ndarray]) -> None:
        """Start from the measured posture (at rest)."""
        for side, q in arm_q.items():
            self._arms[side].reset(q)
        for side, m in hand_motors.items():
            self._hands[side].reset(m)

    def arm(self, side: Side, q: np.ndarray, dt: float) -> np.ndarray:
        """The limited arm target (7,) [rad]."""
        return self._arms[side].limit(q, dt)

    def hand(self, side: Side, motors: np.ndarray, dt: float) -> np.ndarray:
        """The limited hand motor command (6,) int 0..1000."""
        return np.rint(self._hands[side].limit(motors, dt)).astype(int)


def stale(ages_s: list[float], limit_s: float) -> bool:
    """Whether any of the needed objects' poses is older than ``limit_s`` [s] (or was never seen)."""
    return any(age > limit_s for age in ages_s)


__all__ = ["CommandLimiter", "SafetyConfig", "arm_ranges", "stale"]

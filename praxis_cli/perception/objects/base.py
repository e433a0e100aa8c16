"""The object-pose estimator interface the runtime perceives task objects through.

Implementations: ``oracle`` (simulator ground truth with noise and dropouts, :mod:`.oracle`), ``camera``
(ArUco markers in head-camera frames, ``praxis_cli.runtime.camera_perception``); a model-based tracker such
as FoundationPose++ plugs in by implementing :class:`ObjectPoseEstimator`. Poses are ``T_robot_object`` with
robot = the pelvis at the time of the observation.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Protocol

from praxis_cli.geometry import SE3


@dataclass(frozen=True)
class ObjectEstimate:
    """The latest estimate of every object seen so far.

    Attributes:
        t_s: Time of the newest observation in it [s].
        poses: Object name -> ``T_robot_object``.
        stamps: Object name -> time that object was last observed [s].
        fresh: Whether this estimate came from a new observation (False: the cached one was returned).
    """

    t_s: float
    poses: Mapping[str, SE3] = field(default_factory=dict)
    stamps: Mapping[str, float] = field(default_factory=dict)
    fresh: bool = True

    def __post_init__(self) -> None:
        object.__setattr__(self, "poses", MappingProxyType(dict(self.poses)))
        object.__setattr__(self, "stamps", MappingProxyType(dict(self.stamps)))

    def age(self, name: str, now_s: float) -> float:
        """How old the named object's pose is at ``now_s`` [s]; infinite if never seen."""
        return now_s - self.stamps[name] if name in self.stamps else float("inf")

    def merged(self, newer: Mapping[str, SE3], t_s: float) -> ObjectEstimate:
        """This estimate updated with the objects observed at ``t_s``."""
        poses, stamps = dict(self.poses), dict(self.stamps)
        poses.update(newer)
        stamps.update({name: t_s for name in newer})
        return ObjectEstimate(t_s, poses, stamps, fresh=True)


class ObjectPoseEstimator(Protocol):
    """Estimates task-object poses; called every control tick, observes at its own rate."""

    name: str

    def estimate(self, t_s: float) -> ObjectEstimate:
        """The estimate at ``t_s`` [s]: a new observation when one is due, else the cached one."""
        ...

    def reset(self) -> None:
        """Forget every estimate (force a fresh observation at the next call)."""


class RateGate:
    """Decides when an estimator running at ``rate_hz`` is due for a new observation."""

    def __init__(self, rate_hz: float) -> None:
        self.period_s = 1.0 / rate_hz if rate_hz > 0 else 0.0
        self.last_s: float | None = None

    def due(self, t_s: float) -> bool:
        """True (and the gate re-armed) when a period has passed since the last observation."""
        if self.last_s is not None and t_s - self.last_s < self.period_s - 1e-9:
            return False
        self.last_s = t_s
        return True

    def reset(self) -> None:
        """Make the next call due."""
        self.last_s = None


__all__ = ["ObjectEstimate", "ObjectPoseEstimator", "RateGate"]

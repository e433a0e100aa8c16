"""Results of checking a skill: per keyframe, per path segment, and for the whole skill."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any


@dataclass(frozen=True)
class KeyframeResult:
    """The checks of one keyframe of one arm.

    Attributes:
        side: ``left`` or ``right``.
        index: Position of the keyframe in its arm's list.
        t_s: Keyframe time [s].
        step: Task step name.
        reached: IK converged to the EE pose within tolerance.
        position_error_m: IK position residual [m].
        rotation_error_rad: IK rotation residual [rad].
        within_limits: Arm joints and hand angles inside their limits.
        collision_free: No self-collision with both arms and hands at this instant.
        min_clearance_m: Smallest distance between checked body pairs [m] (negative: penetration).
        hand_ok: Motor commands, mimic relations and rate limits hold.
        q_arm: The arm's solved joint angles [rad] (``joint_names`` order).
        joint_names: Names of ``q_arm``'s joints.
        reasons: One line per failed check.
    """

    side: str
    index: int
    t_s: float
    step: str
    reached: bool
    position_error_m: float
    rotation_error_rad: float
    within_limits: bool
    collision_free: bool
    min_clearance_m: float
    hand_ok: bool
    q_arm: tuple[float, ...]
    joint_names: tuple[str, ...]
    reasons: tuple[str, ...] = ()

    @property
    def ok(self) -> bool:
        """Every check passed."""
        return not self.reasons


@dataclass(frozen=True)
class PathResult:
    """Self-collision sampled along the joint-space path between two instants of the skill."""

    t_start_s: float
    t_end_s: float
    collision_free: bool
    min_clearance_m: float
    samples: int
    reasons: tuple[str, ...] = ()


@dataclass(frozen=True)
class SkillReport:
    """Everything ``praxis validate`` found for one skill."""

    source: str
    task: str
    keyframes: tuple[KeyframeResult, ...]
    paths: tuple[PathResult, ...]
    min_clearance_m: float
    failures: tuple[str, ...] = field(default=())

    @property
    def valid(self) -> bool:
        """No keyframe or path failed."""
        return not self.failures

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready summary (radians and metres, as everywhere in praxis)."""
        doc = asdict(self)
        doc["valid"] = self.valid
        return doc

r"""Stage 1: NaVILA text actions, parsed and snapped as NaVILA's evaluation does, executed as NaVILA-Bench does.

Parsing follows NaVILA's official evaluation (``evaluation/vlnce_baselines/navila_trainer.py``, AnjieCheng/NaVILA):
the first of the case-insensitive patterns ``\\bstop\\b``, ``\\bis move forward\\b``, ``\\bis turn left\\b``,
``\\bis turn right\\b`` that matches selects the action; the amount comes from the case-sensitive
``move forward (\\d+) cm`` / ``turn left|right (\\d+) degree`` (25 cm / 15 deg when absent); an amount that is
not a multiple of the step (25 cm, 15 deg) is snapped to the nearest of 25/50/75 cm or 15/30/45 deg, and the
action runs as ``max(1, amount // step)`` steps. The paper's adapted planner adds "move left/right N cm",
parsed the same way. Velocities follow NaVILA-Bench's ``get_vel_command`` (yang-zj1026/NaVILA-Bench): forward
vx = 0.5 m/s for 0.5 s per 25 cm, turns +-pi/6 rad/s for 0.5 s per 15 deg, stop = 0; text matching nothing is
forward for 0.5 s.
"""

from __future__ import annotations

import enum
import math
import re
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from praxis_cli.geometry import SE3


class NavKind(enum.Enum):
    """The planner's action vocabulary."""

    STOP = "stop"
    FORWARD = "move forward"
    TURN_LEFT = "turn left"
    TURN_RIGHT = "turn right"
    LEFT = "move left"
    RIGHT = "move right"
    UNKNOWN = "unknown"


_SELECT = (
    (NavKind.STOP, re.compile(r"\bstop\b", re.IGNORECASE)),
    (NavKind.FORWARD, re.compile(r"\bis move forward\b", re.IGNORECASE)),
    (NavKind.TURN_LEFT, re.compile(r"\bis turn left\b", re.IGNORECASE)),
    (NavKind.TURN_RIGHT, re.compile(r"\bis turn right\b", re.IGNORECASE)),
    (NavKind.LEFT, re.compile(r"\bis move left\b", re.IGNORECASE)),
    (NavKind.RIGHT, re.compile(r"\bis move right\b", re.IGNORECASE)),
)
_AMOUNT = {
    NavKind.FORWARD: re.compile(r"move forward (\d+) cm"),
    NavKind.TURN_LEFT: re.compile(r"turn left (\d+) degree"),
    NavKind.TURN_RIGHT: re.compile(r"turn right (\d+) degree"),
    NavKind.LEFT: re.compile(r"move left (\d+) cm"),
    NavKind.RIGHT: re.compile(r"move right (\d+) cm"),
}
_STEP = {NavKind.FORWARD: 25, NavKind.LEFT: 25, NavKind.RIGHT: 25, NavKind.TURN_LEFT: 15, NavKind.TURN_RIGHT: 15}


@dataclass(frozen=True)
class NavAction:
    """One parsed action.

    Attributes:
        kind: What to do.
        amount: Snapped distance [cm] or angle [deg]; 0 for stop and unknown.
        steps: Number of unit steps (25 cm or 15 deg) it executes as.
        text: The planner's raw text.
    """

    kind: NavKind
    amount: int
    steps: int
    text: str


def snap(amount: int, step: int) -> int:
    """NaVILA's snapping: a multiple of ``step`` is kept, anything else goes to the nearest of 1-3 steps."""
    if amount % step == 0:
        return amount
    return min((step, 2 * step, 3 * step), key=lambda x: abs(x - amount))


def parse_action(text: str) -> NavAction:
    """Parse a planner's text as NaVILA's evaluation does (see the module docstring)."""
    kind = next((k for k, pattern in _SELECT if pattern.search(text)), NavKind.UNKNOWN)
    if kind in (NavKind.STOP, NavKind.UNKNOWN):
        return NavAction(kind, 0, 0 if kind is NavKind.STOP else 1, text)
    step = _STEP[kind]
    match = _AMOUNT[kind].search(text)
    amount = snap(int(match.group(1)), step) if match else step
    return NavAction(kind, amount, max(1, amount // step), text)


@dataclass(frozen=True)
class VelocityConfig:
    """NaVILA-Bench's text-to-velocity mapping, plus the paper's lateral moves.

    Attributes:
        forward_mps: Forward speed [m/s] (NaVILA-Bench 0.5).
        turn_radps: Turn rate [rad/s] (NaVILA-Bench pi/6).
        lateral_mps: Lateral speed of move left/right [m/s] (our choice, within HOMIE's +-0.5).
        step_s: Duration of one 25 cm / 15 deg step at those speeds [s] (NaVILA-Bench 0.5).
        lateral_step_s: Duration of one 25 cm lateral step [s].
    """

    forward_mps: float = 0.5
    turn_radps: float = math.pi / 6.0
    lateral_mps: float = 0.25
    step_s: float = 0.5
    lateral_step_s: float = 1.0


@dataclass(frozen=True)
class VelocityPlan:
    """A constant base velocity held for a duration.

    Attributes:
        vx: Forward velocity [m/s].
        vy: Lateral velocity, left positive [m/s].
        yaw_rate: Yaw rate, counter-clockwise positive [rad/s].
        duration_s: How long to hold it [s].
    """

    vx: float
    vy: float
    yaw_rate: float
    duration_s: float


def velocity_plan(action: NavAction, config: VelocityConfig = VelocityConfig()) -> VelocityPlan:
    """The base velocity and duration that execute ``action`` (NaVILA-Bench's mapping)."""
    c, n = config, action.steps
    plans = {
        NavKind.STOP: VelocityPlan(0.0, 0.0, 0.0, 0.0),
        NavKind.UNKNOWN: VelocityPlan(c.forward_mps, 0.0, 0.0, c.step_s),
        NavKind.FORWARD: VelocityPlan(c.forward_mps, 0.0, 0.0, n * c.step_s),
        NavKind.TURN_LEFT: VelocityPlan(0.0, 0.0, c.turn_radps, n * c.step_s),
        NavKind.TURN_RIGHT: VelocityPlan(0.0, 0.0, -c.turn_radps, n * c.step_s),
        NavKind.LEFT: VelocityPlan(0.0, c.lateral_mps, 0.0, n * c.lateral_step_s),
        NavKind.RIGHT: VelocityPlan(0.0, -c.lateral_mps, 0.0, n * c.lateral_step_s),
    }
    return plans[action.kind]


@dataclass(frozen=True)
class NavigationView:
    """What a planner sees at one decision.

    Attributes:
        t_s: Time [s].
        target_robot: (3,) perceived target position in the robot frame [m], or None if not seen.
        T_world_pelvis: Odometry pose.
    """

    t_s: float
    target_robot: np.ndarray | None
    T_world_pelvis: SE3


class Planner(Protocol):
    """A navigation planner emitting NaVILA-style text ("The next action is move forward 75 cm.")."""

    def reset(self, instruction: str) -> None:
        """Start a new episode with a language instruction."""

    def next_action(self, view: NavigationView) -> str:
        """The text of the next action."""
        ...


@dataclass(frozen=True)
class StoppingRegion:
    """The pre-manipulation stopping region, in the robot frame, for the target point.

    Attributes:
        x_stop_m: Stop once the target is at most this far ahead [m].
        x_near_m: A forward step never aims closer than this [m]; where even one 25 cm step would, the robot
            stops short and calibration closes the rest. The G1's pelvis touches the table's edge 7 cm in front
            of it: a last step from 0.62 m had left the target 0.34 m ahead, and lowering the pelvis there
            pitched the torso onto Pour Water's bottle.
        x_min_m: Never closer than this [m] (too close: stop anyway, calibration backs off).
        y_tol_m: Lateral tolerance before sidestepping [m].
        heading_tol_rad: Bearing tolerance before turning [rad].
    """

    x_stop_m: float = 0.6
    x_near_m: float = 0.45
    x_min_m: float = 0.25
    y_tol_m: float = 0.12
    heading_tol_rad: float = math.radians(10.0)

    def contains(self, target_robot: np.ndarray) -> bool:
        """Whether a target point puts the robot in the region (or as near it as a whole step allows)."""
        x, y = float(target_robot[0]), float(target_robot[1])
        return self.x_min_m <= x <= max(self.x_stop_m, self.x_near_m + STEP_M) and abs(y) <= self.y_tol_m


class TargetSeekingPlanner:
    """Built-in planner: turn toward the perceived target, walk up to it, sidestep, stop in the region.

    Emits the same text a NaVILA model would, so its output goes through the same parser. Amounts are
    chosen so that the snapped action does not overshoot the region.

    Args:
        region: The stopping region.
        lost_turn_deg: Turn used to search when the target is not seen [deg].
    """

    def __init__(self, region: StoppingRegion = StoppingRegion(), lost_turn_deg: int = 30) -> None:
        self.region = region
        self.lost_turn_deg = lost_turn_deg

    def reset(self, instruction: str) -> None:
        """Nothing to reset: the planner is memoryless."""
        del instruction

    def next_action(self, view: NavigationView) -> str:
        """The next action toward the stopping region (see the class docstring)."""
        target = view.target_robot
        if target is None:
            return f"The next action is turn left {self.lost_turn_deg} degrees."
        x, y = float(target[0]), float(target[1])
        bearing = math.atan2(y, x)
        if self.region.contains(target):
            return "stop"
        if abs(bearing) > self.region.heading_tol_rad and math.hypot(x, y) > self.region.x_stop_m + 0.3:
            return _turn_text(bearing)  # by distance, not x: a start turned 60-90 deg away sees the table beside it
        if x < self.region.x_min_m:
            return "stop"
        if x > self.region.x_stop_m and x - STEP_M >= self.region.x_near_m:
            return _forward_text(x - self.region.x_stop_m, x - self.region.x_near_m)
        return _side_text(y)


def _units(length: float, step: float) -> int:
    """Whole steps of ``step`` in ``length`` (at least 1, at most 3)."""
    return int(min(3, max(1, math.floor(length / step + 0.5))))


def _turn_text(bearing_rad: float) -> str:
    deg = 15 * _units(abs(math.degrees(bearing_rad)), 15.0)
    return f"The next action is turn {'left' if bearing_rad > 0 else 'right'} {deg} degrees."


STEP_M = 0.25
"""NaVILA's unit of forward motion [m]."""


def _forward_text(remaining_m: float, allowed_m: float) -> str:
    """At least one step, at most ``allowed_m`` [m], about ``remaining_m`` [m]."""
    units = min(3, max(1, math.floor(remaining_m / STEP_M)), math.floor(allowed_m / STEP_M))
    return f"The next action is move forward {25 * units} cm."


def _side_text(y_m: float) -> str:
    cm = 25 * _units(abs(y_m), 0.25)
    return f"The next action is move {'left' if y_m > 0 else 'right'} {cm} cm."


__all__ = [
    "NavAction",
    "NavKind",
    "NavigationView",
    "Planner",
    "StoppingRegion",
    "TargetSeekingPlanner",
    "VelocityConfig",
    "VelocityPlan",
    "parse_action",
    "snap",
    "velocity_plan",
]

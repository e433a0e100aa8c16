"""Command limits every backend applies: joint ranges, the Revo2 motor range and HOMIE's command ranges.

One function, :func:`clip_command`, turns what the runtime asks for into what a backend may send; the
simulator, the fake and the robot all return its result from ``command``. The robot model
(``praxis_cli.robots``) is the source of the joint ranges.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np

from praxis_cli.errors import InvalidInputError
from praxis_cli.geometry import Side
from praxis_cli.robots import (
    REVO2_MOTOR_JOINTS,
    WAIST_JOINT_NAMES,
    arm_joint_names,
    g1_revo2_model,
    hand_joint_names,
)
from praxis_cli.runtime.interface import BaseCommand, Command

MOTOR_MAX = 1000
"""Fully closed Revo2 motor command; 0 is fully open."""

VX_RANGE_MPS = (-0.8, 1.2)
VY_RANGE_MPS = (-0.5, 0.5)
YAW_RATE_RANGE_RADPS = (-0.8, 0.8)
"""HOMIE's training command ranges (robot-facts.md §5, ``g1_29dof_config.py``)."""

HEIGHT_RANGE_M = (0.60, 0.80)
"""Pelvis heights a standing G1 accepts [m]. HOMIE trains 0.24..0.74 m (squatting included); praxis's model
stands at 0.793 m with straight legs, so commands are clamped to this band around it (docs/SIMULATOR.md)."""


@dataclass(frozen=True)
class JointRange:
    """Position range [rad], velocity limit [rad/s] and effort limit [N m] of one joint."""

    lower: float
    upper: float
    velocity: float
    effort: float


@cache
def joint_ranges() -> dict[str, JointRange]:
    """Joint name -> range, for every revolute joint of the praxis G1 + Revo2 model."""
    out = {}
    for j in g1_revo2_model().joints:
        if j.limits is not None:
            lim = j.limits
            out[j.name] = JointRange(lim.lower, lim.upper, lim.velocity, lim.effort)
    return out


def motor_joint_names(side: Side) -> tuple[str, ...]:
    """The 6 actuated hand joints of ``side``, in SDK motor order."""
    return tuple(f"{side.value}_{name}_joint" for name in REVO2_MOTOR_JOINTS)


def hand_joints(side: Side) -> tuple[str, ...]:
    """The 11 hand joints of ``side`` (CONVENTIONS order)."""
    return hand_joint_names(side.value)


def arm_joints(side: Side) -> tuple[str, ...]:
    """The 7 arm joints of ``side`` (CONVENTIONS per-arm order)."""
    return arm_joint_names(side.value)


def body_targets(sent: Command) -> dict[str, float]:
    """Joint name -> target [rad] of the arm and waist joints a (clipped) command sets."""
    targets: dict[str, float] = {}
    for side, q in sent.arm_q.items():
        targets.update(zip(arm_joints(side), q.tolist(), strict=True))
    if sent.waist_q is not None:
        targets.update(zip(WAIST_JOINT_NAMES, sent.waist_q.tolist(), strict=True))
    return targets


def motor_upper_rad(side: Side) -> np.ndarray:
    """(6,) joint angle [rad] at motor command 1000, per motor (0 maps to 0 rad)."""
    ranges = joint_ranges()
    return np.array([ranges[n].upper for n in motor_joint_names(side)])


def angles_from_motor_commands(side: Side, motors: np.ndarray) -> np.ndarray:
    """(6,) actuated joint angles [rad] for (6,) motor commands (linear, as ``kinematics.hand``)."""
    return np.clip(np.asarray(motors, float), 0, MOTOR_MAX) / MOTOR_MAX * motor_upper_rad(side)


def motor_positions_from_angles(side: Side, angles_rad: np.ndarray) -> np.ndarray:
    """(6,) measured motor positions 0..1000 (float) for (6,) actuated joint angles [rad]."""
    return np.clip(np.asarray(angles_rad, float) / motor_upper_rad(side), 0.0, 1.0) * MOTOR_MAX


def _clip_joints(names: tuple[str, ...], q: np.ndarray, what: str) -> np.ndarray:
    q = np.asarray(q, dtype=float)
    if q.shape != (len(names),):
        raise InvalidInputError(f"{what} has shape {q.shape}, expected ({len(names)},)")
    if not np.all(np.isfinite(q)):
        raise InvalidInputError(f"{what} has non-finite values {q.tolist()}, expected finite angles")
    ranges = joint_ranges()
    lo = np.array([ranges[n].lower for n in names])
    hi = np.array([ranges[n].upper for n in names])
    out = np.clip(q, lo, hi)
    out.setflags(write=False)
    return out


def _clip_motors(motors: np.ndarray, what: str) -> np.ndarray:
    m = np.asarray(motors, dtype=float)
    if m.shape != (6,) or not np.all(np.isfinite(m)):
        raise InvalidInputError(f"{what} is {m.tolist()}, expected 6 finite motor commands")
    out = np.clip(np.rint(m), 0, MOTOR_MAX).astype(int)
    out.setflags(write=False)
    return out


def clip_base(base: BaseCommand) -> BaseCommand:
    """``base`` with every field clamped to HOMIE's ranges and the standing height band."""
    values = (base.vx, base.vy, base.yaw_rate, base.height_m)
    if not np.all(np.isfinite(values)):
        raise InvalidInputError(f"base command is {values}, expected finite values")
    return BaseCommand(
        vx=float(np.clip(base.vx, *VX_RANGE_MPS)),
        vy=float(np.clip(base.vy, *VY_RANGE_MPS)),
        yaw_rate=float(np.clip(base.yaw_rate, *YAW_RATE_RANGE_RADPS)),
        height_m=float(np.clip(base.height_m, *HEIGHT_RANGE_M)),
    )


def clip_command(command: Command) -> Command:
    """What a backend may send for ``command``.

    Joint targets inside their ranges, motors integers in 0..1000, base commands inside HOMIE's ranges.
    Absent fields stay absent.

    Raises:
        InvalidInputError: a field has the wrong shape or non-finite values.
    """
    arm = {
        Side(s): _clip_joints(arm_joints(Side(s)), q, f"{Side(s).value} arm target")
        for s, q in command.arm_q.items()
    }
    waist = (
        None if command.waist_q is None else _clip_joints(WAIST_JOINT_NAMES, command.waist_q, "waist target")
    )
    hands = {
        Side(s): _clip_motors(m, f"{Side(s).value} hand command") for s, m in command.hand_motors.items()
    }
    base = None if command.base is None else clip_base(command.base)
    return Command(arm_q=arm, waist_q=waist, hand_motors=hands, base=base)

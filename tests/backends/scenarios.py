"""Scripted motions shared by the backend tests: joint-space reaches and a side grasp of the 8 cm paper cup."""

from __future__ import annotations

import dataclasses

import numpy as np

from praxis_cli.backends.limits import arm_joints
from praxis_cli.geometry import SE3, SO3, Side
from praxis_cli.kinematics import ArmKinematics
from praxis_cli.runtime.interface import Backend, Command
from praxis_cli.runtime.tactile import FINGER_MOTOR
from praxis_cli.tasks import Layout, TaskDefinition, get_task
from praxis_cli.tasks.common import paper_cup
from praxis_cli.tasks.fixtures import TABLE_TOP_Z

OPEN_THUMB_OPPOSED = np.array([0, 1000, 0, 0, 0, 0])
"""Fingers open, thumb metacarpal rotated into opposition (SDK motor order)."""
CLOSED = np.array([1000, 1000, 1000, 1000, 1000, 1000])

# Right-hand side grasp of the upright cup, found by a small search (see docs/SIMULATOR.md): palm facing
# the cup and rolled 75 deg palm-down, the cup axis 8 cm along the fingers and 4.5 cm off the palm
# frame, 4 cm above the table.
GRASP_ROLL_RAD = np.deg2rad(75.0)
GRASP_DEPTH_M, GRASP_PALM_M, GRASP_HEIGHT_M = 0.08, 0.045, 0.04


def short_cup_task() -> TaskDefinition:
    """Hand Over's scene with the 8 cm paper cup (Pour Water's) in place of its tall one: the cup the scripted
    grasp below was found for, where the right arm reaches it at the stand height."""
    task = get_task("hand_over")
    objects = tuple(paper_cup(2) if o.name == "cup" else o for o in task.objects)
    return dataclasses.replace(task, objects=objects)


def hold(backend: Backend, seconds: float, command: Command | None = None) -> None:
    """Tick for ``seconds`` [s], sending ``command`` (or nothing) every tick."""
    for _ in range(round(seconds / 0.02)):
        if command is not None:
            backend.command(command)
        backend.tick()


def move_arm(backend: Backend, side: Side, q_from: np.ndarray, q_to: np.ndarray, seconds: float) -> None:
    """Smoothstep joint-space move of one arm over ``seconds`` [s]."""
    n = round(seconds / 0.02)
    for i in range(1, n + 1):
        s = i / n
        s = 3 * s * s - 2 * s**3
        backend.command(Command({side: (1 - s) * q_from + s * q_to}, None, {}, None))
        backend.tick()


def cup_grasp_waypoints(layout: Layout) -> list[np.ndarray]:
    """Right-arm joint targets (7,) [rad]: pre-grasp 10 cm and 5 cm out, grasp, lifted 10 cm, 10 cm above the
    first pre-grasp (where the reach starts, so the hand comes down onto the pre-grasp clear of the cup)."""
    cup = layout["cup"].translation
    c, s = np.cos(GRASP_ROLL_RAD), np.sin(GRASP_ROLL_RAD)
    x, z = np.array([1.0, 0.0, 0.0]), np.array([0.0, c, -s])
    R = SO3.from_matrix(np.stack([x, np.cross(z, x), z], axis=1))
    axis = np.array([cup[0], cup[1], TABLE_TOP_Z + GRASP_HEIGHT_M])
    grasp = SE3.from_rotation_translation(R, axis - GRASP_DEPTH_M * x - GRASP_PALM_M * z)
    targets = [SE3.from_translation(-off * z) @ grasp for off in (0.10, 0.05, 0.0)]
    targets.append(SE3.from_translation((0.0, 0.0, 0.10)) @ grasp)
    targets.append(SE3.from_translation((0.0, 0.0, 0.10)) @ targets[0])
    kin, q, out = ArmKinematics(), None, []
    for T in targets:
        result = kin.solve_ik(T, "right", q_init=q)
        assert result.success, T
        q = np.array(result.q)
        out.append(q)
    return out


def close_to_contact(
    backend: Backend, side: Side, thumb_aux: int, *, tau_n: float = 0.3, squeeze: int = 50, seconds: float = 2.0
) -> None:
    """Close every finger at 600 units/s until its pad reads more than ``tau_n`` [N], then hold it ``squeeze``
    units past the position where it touched (the tactile stop a real Revo2 grasp of a paper cup needs)."""
    cmd = np.array([0, thumb_aux, 0, 0, 0, 0], dtype=float)
    touched = [False] * 5
    for _ in range(round(seconds / 0.02)):
        obs = backend.observe()
        force, measured = obs.tactile[side].normal_force_n, obs.hand_motors[side]
        for finger, motor in enumerate(FINGER_MOTOR):
            if not touched[finger] and force[finger] > tau_n:
                touched[finger] = True
                cmd[motor] = min(1000.0, measured[motor] + squeeze)
            elif not touched[finger]:
                cmd[motor] = min(1000.0, cmd[motor] + 600.0 * 0.02)
        backend.command(Command({}, None, {side: np.round(cmd).astype(int)}, None))
        backend.tick()


def close_on_cup(backend: Backend, waypoints: list[np.ndarray]) -> None:
    """Reach the cup with the hand open and the thumb opposed, then close to contact (2.5 + 1.6 + 2.0 s)."""
    backend.command(Command({}, None, {Side.RIGHT: OPEN_THUMB_OPPOSED}, None))
    q_start = np.array([backend.observe().q[n] for n in arm_joints(Side.RIGHT)])
    move_arm(backend, Side.RIGHT, q_start, waypoints[4], 1.5)
    move_arm(backend, Side.RIGHT, waypoints[4], waypoints[0], 1.0)
    move_arm(backend, Side.RIGHT, waypoints[0], waypoints[1], 0.8)
    move_arm(backend, Side.RIGHT, waypoints[1], waypoints[2], 0.8)
    close_to_contact(backend, Side.RIGHT, int(OPEN_THUMB_OPPOSED[1]))


def press_fingertips_on_table(backend: Backend, xy: tuple[float, float] = (0.22, -0.26)) -> None:
    """Lower the open right hand, palm down and fingers pitched 20 deg down, until its fingertips press the table.

    The extended distal pads reach 7.5 cm below the EE at that pitch, the palm's lowest corner 4.2 cm: with the
    EE 7 cm above the table only the fingertips touch it, about 5 mm deep.
    """
    p = np.deg2rad(20.0)
    x, z = np.array([np.cos(p), 0.0, -np.sin(p)]), np.array([-np.sin(p), 0.0, -np.cos(p)])
    R = SO3.from_matrix(np.stack([x, np.cross(z, x), z], axis=1))
    height = TABLE_TOP_Z  # robot frame, at the stand height
    kin, q, out = ArmKinematics(), None, []
    for dz in (0.12, 0.07):
        result = kin.solve_ik(SE3.from_rotation_translation(R, (xy[0], xy[1], height + dz)), "right", q_init=q)
        assert result.success, dz
        q = np.array(result.q)
        out.append(q)
    move_arm(backend, Side.RIGHT, np.zeros(7), out[0], 1.5)
    move_arm(backend, Side.RIGHT, out[0], out[1], 1.0)
    hold(backend, 0.5)

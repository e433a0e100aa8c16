"""The tactile regulator in closed loop with MuJoCo's Revo2: a held cup, a still arm, the fingers regulated."""

from __future__ import annotations

import numpy as np

from praxis_cli.backends import MujocoSimBackend, SimOptions, scaled_intrinsics
from praxis_cli.geometry import Side
from praxis_cli.runtime.interface import CONTROL_DT_S, Command
from praxis_cli.runtime.tactile import TactileConfig, TactileRegulator
from tests.backends.scenarios import close_on_cup, cup_grasp_waypoints, move_arm, short_cup_task

TASK = short_cup_task()
FINGERS = [1, 2, 3]
"""Index, middle and ring: the fingers the scripted side grasp closes on the cup (the thumb opposes them)."""


def _regulated_hold(config: TactileConfig, seconds: float = 3.0, still_s: float = 1.0) -> tuple[np.ndarray, float]:
    """Lift the cup with the scripted grasp, then regulate the still hand for ``seconds`` [s].

    Returns the fingertip normal forces per tick (T, 5) [N] and how far the cup turned in the last
    ``still_s`` [s] [deg].
    """
    waypoints = cup_grasp_waypoints(TASK.default_layout())
    with MujocoSimBackend(TASK, options=SimOptions(intrinsics=scaled_intrinsics(160, 120))) as b:
        close_on_cup(b, waypoints)
        move_arm(b, Side.RIGHT, waypoints[2], waypoints[3], 0.75)
        feedforward, regulator, forces = b.observe().hand_motors[Side.RIGHT], TactileRegulator(config), []
        for i in range(round(seconds / CONTROL_DT_S)):
            if i == round((seconds - still_s) / CONTROL_DT_S):
                before = b.object_poses()["cup"].rotation
            obs = b.observe()
            out = regulator.step(feedforward, obs.tactile[Side.RIGHT], True, CONTROL_DT_S, obs.hand_motors[Side.RIGHT])
            b.command(Command({}, None, {Side.RIGHT: out.motors}, None))
            b.tick()
            forces.append(obs.tactile[Side.RIGHT].normal_force_n)
        turn = before.inverse() @ b.object_poses()["cup"].rotation
        return np.array(forces), float(np.rad2deg(np.linalg.norm(turn.log())))


def test_the_regulated_grip_settles_at_its_target_and_keeps_the_cup_still():
    """Over the last second every finger stays in contact at a steady force near f*, and the cup keeps still.

    The regulator's opening gain is the lower one: at 60 units/(N s) both ways the fingers limit-cycled between 0
    and 25 N in Pour Water and walked its cup 65 deg round in a still hand (``runtime/tactile.py``).
    """
    cfg = TactileConfig()
    forces, turn_deg = _regulated_hold(cfg)
    last = forces[-round(1.0 / CONTROL_DT_S):, FINGERS]
    assert last.min() > cfg.tau_n, last.min(axis=0)
    assert np.ptp(last, axis=0).max() < 1.5, np.ptp(last, axis=0)
    assert np.abs(np.median(last, axis=0) - cfg.f_max).max() < 2.0, np.median(last, axis=0)
    assert turn_deg < 2.0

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


HOLD_S, STILL_S = 3.0, 1.0
"""How long the still hand is regulated [s], and the last part of it that is checked [s]."""


def _regulated_hold(config: TactileConfig) -> tuple[np.ndarray, float]:
    """Lift the cup with the scripted grasp, then regulate the still hand for ``HOLD_S``.

    Returns the fingertip normal forces per tick (T, 5) [N] and how far the cup turned in the last ``STILL_S``
    [deg].
    """
    waypoints = cup_grasp_waypoints(TASK.default_layout())
    with MujocoSimBackend(TASK, options=SimOptions(intrinsics=scaled_intrinsics(160, 120))) as b:
        close_on_cup(b, waypoints)
        move_arm(b, Side.RIGHT, waypoints[2], waypoints[3], 0.75)
        feedforward, regulator, forces = b.observe().hand_motors[Side.RIGHT], TactileRegulator(config), []

        def regulate(seconds: float) -> None:
            for _ in range(round(seconds / CONTROL_DT_S)):
                obs = b.observe()
                out = regulator.step(feedforward, obs.tactile[Side.RIGHT], True, CONTROL_DT_S,
                                     obs.hand_motors[Side.RIGHT])
                b.command(Command({}, None, {Side.RIGHT: out.motors}, None))
                b.tick()
                forces.append(obs.tactile[Side.RIGHT].normal_force_n)

        regulate(HOLD_S - STILL_S)
        before = b.object_poses()["cup"].rotation
        regulate(STILL_S)
        turn = before.inverse() @ b.object_poses()["cup"].rotation
        return np.array(forces), float(np.rad2deg(np.linalg.norm(turn.log())))


def _steady_and_still(config: TactileConfig) -> np.ndarray:
    """Regulate the hold; assert every finger stays in contact, steady within 1.5 N, and the cup turns < 2 deg.

    Returns the checked fingers' normal forces over the last ``STILL_S`` (T, 3) [N].
    """
    forces, turn_deg = _regulated_hold(config)
    last = forces[-round(STILL_S / CONTROL_DT_S):, FINGERS]
    assert last.min() > config.tau_n, last.min(axis=0)
    assert np.ptp(last, axis=0).max() < 1.5, np.ptp(last, axis=0)
    assert turn_deg < 2.0, turn_deg
    return last


def test_the_regulated_grip_settles_at_its_target_and_keeps_the_cup_still():
    """Over the last ``STILL_S`` every finger stays in contact at a steady force near f*, and the cup keeps still.

    The regulator's opening gain is the lower one: at 60 units/(N s) both ways the fingers limit-cycled between 0
    and 25 N in Pour Water and walked its cup 65 deg round in a still hand (``runtime/tactile.py``). The fingers'
    stop on a yielding thumb is off here: in this grasp the thumb's rotation gives 60 units (951 -> 888) as the
    fingers reach f*, and the law's settling is what is checked.
    """
    cfg = TactileConfig(thumb_give_units=np.inf)
    last = _steady_and_still(cfg)
    assert np.abs(np.median(last, axis=0) - cfg.f_max).max() < 2.0, np.median(last, axis=0)


def test_with_the_fingers_stopped_by_the_yielding_thumb_the_grip_still_holds_the_cup_still():
    """The runner's regulator: the thumb's rotation is pushed back past ``thumb_give_units`` early in this grasp,
    so the fingers stop short of f*; they stay in contact, steady, and the cup keeps still."""
    cfg = TactileConfig()
    last = _steady_and_still(cfg)
    assert np.median(last, axis=0).max() < cfg.f_max - 1.0  # stopped short: the thumb's limit, not f*

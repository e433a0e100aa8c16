"""The simulator's Revo2 target slew: velocity-limited steps toward the command, skipped once it is reached."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from praxis_cli.backends.limits import joint_ranges, motor_joint_names
from praxis_cli.backends.sim.backend import _HandSlew
from praxis_cli.geometry import Side

DT = 0.002
NAMES = motor_joint_names(Side.LEFT)
IDS = {name: 3 + i for i, name in enumerate(NAMES)}  # hand actuators somewhere in a longer control vector


def _plain_step(ctrl: np.ndarray, command: np.ndarray) -> None:
    limit = np.array([joint_ranges()[n].velocity for n in NAMES]) * DT
    ids = np.array(list(IDS.values()))
    ctrl[ids] = ctrl[ids] + np.clip(command - ctrl[ids], -limit, limit)


@settings(max_examples=20, deadline=None)
@given(st.lists(st.tuples(st.lists(st.floats(0.0, 1.5), min_size=6, max_size=6), st.integers(1, 400)),
                min_size=1, max_size=4))
def test_the_slew_is_the_plain_velocity_limited_step_to_the_last_bit(commands):
    """Reached commands are skipped without changing a bit; a new command moves the targets again."""
    slew, fast, plain = _HandSlew(Side.LEFT, DT, IDS), np.zeros(12), np.zeros(12)
    for values, steps in commands:
        command = np.array(values)
        for _ in range(steps):
            slew.step(fast, command)
            _plain_step(plain, command)
            assert fast.tobytes() == plain.tobytes()
    assert np.all(fast[:3] == 0.0) and np.all(fast[9:] == 0.0)


def test_the_targets_reach_the_command_at_the_joints_velocity_limits():
    slew, ctrl = _HandSlew(Side.LEFT, DT, IDS), np.zeros(12)
    command = np.full(6, 1.0)
    limit = np.array([joint_ranges()[n].velocity for n in NAMES]) * DT
    slew.step(ctrl, command)
    assert np.allclose(ctrl[3:9], np.minimum(limit, 1.0))
    for _ in range(2000):
        slew.step(ctrl, command)
    assert np.array_equal(ctrl[3:9], command)

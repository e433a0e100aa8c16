"""The floating-base writer reuses what it derived from a pose only while it is handed the same pose object."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from praxis_cli.backends.sim.state import BaseWriter
from praxis_cli.geometry import SE3
from praxis_cli.runtime.interface import BaseState


class _Index:
    base_qpos, base_dof = 2, 1


class _Data:
    def __init__(self):
        self.qpos, self.qvel = np.zeros(10), np.zeros(8)


def _expected(state):
    quat, pos = state.T_world_pelvis.as_quat_wxyz_xyz()
    R = state.T_world_pelvis.rotation.as_matrix()
    vx, vy, wz = state.velocity
    return np.concatenate([pos, quat]), np.concatenate([R @ np.array([vx, vy, 0.0]), [0.0, 0.0, wz]])


_values = st.floats(-3.0, 3.0, allow_nan=False)


@settings(max_examples=100, deadline=None)
@given(st.lists(st.tuples(_values, _values, _values, _values, st.booleans()), min_size=1, max_size=6))
def test_every_write_sets_the_states_pose_and_velocities(steps):
    writer, data, T = BaseWriter(_Index()), _Data(), SE3.identity()
    for x, yaw, vx, wz, same in steps:
        T = T if same else SE3.from_rpy_xyz((0.0, 0.0, yaw), (x, -x, 0.7))
        state = BaseState(T, np.array([vx, -vx, wz]), 0.7)
        writer.write(data, state)
        qpos, qvel = _expected(state)
        assert np.array_equal(data.qpos[2:9], qpos) and np.array_equal(data.qvel[1:7], qvel)

"""Command clipping shared by every backend, and the backend registry."""

from __future__ import annotations

import numpy as np
import pytest

from praxis_cli.backends import BACKEND_NAMES, FakeBackend, MujocoSimBackend, create_backend
from praxis_cli.backends.limits import angles_from_motor_commands, clip_command, motor_positions_from_angles
from praxis_cli.errors import InvalidInputError, UnknownNameError
from praxis_cli.geometry import Side
from praxis_cli.kinematics import angles_from_motors
from praxis_cli.runtime.interface import Command
from praxis_cli.tasks import get_task


def test_motor_map_matches_the_kinematics_hand_map():
    motors = np.array([100, 900, 250, 500, 750, 1000])
    angles_deg = angles_from_motors(motors)  # 11 joints, CONVENTIONS order
    actuated = np.degrees(angles_from_motor_commands(Side.LEFT, motors))
    assert actuated[0] == pytest.approx(angles_deg[1])  # thumb_proximal
    assert actuated[1] == pytest.approx(angles_deg[0])  # thumb_metacarpal
    assert actuated[2] == pytest.approx(angles_deg[3])  # index_proximal
    assert motor_positions_from_angles(Side.LEFT, np.radians(actuated)) == pytest.approx(motors)


def test_rejects_wrong_shapes_and_non_finite_values():
    with pytest.raises(InvalidInputError, match="expected \\(7,\\)"):
        clip_command(Command({Side.LEFT: np.zeros(6)}, None, {}, None))
    with pytest.raises(InvalidInputError):
        clip_command(Command({}, np.array([np.nan, 0, 0]), {}, None))
    with pytest.raises(InvalidInputError):
        clip_command(Command({}, None, {Side.RIGHT: np.zeros(5)}, None))


def test_clipped_arrays_are_read_only():
    sent = clip_command(Command({Side.LEFT: np.zeros(7)}, None, {Side.LEFT: np.zeros(6)}, None))
    assert not sent.arm_q[Side.LEFT].flags.writeable and not sent.hand_motors[Side.LEFT].flags.writeable


def test_registry_builds_each_backend_by_name():
    task = get_task("hand_over")
    assert BACKEND_NAMES == ("sim", "fake")
    assert isinstance(create_backend("sim", task), MujocoSimBackend)
    assert isinstance(create_backend("fake", task), FakeBackend)
    with pytest.raises(UnknownNameError, match="valid: fake, sim"):
        create_backend("robt", task)

"""The kinematic base controller: tracking lag, acceleration limits, seeded noise, no drift at rest."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from praxis_cli.backends.wbc import KinematicBaseController, KinematicBaseOptions, WholeBodyController
from praxis_cli.errors import InvalidInputError
from praxis_cli.geometry import SE3
from praxis_cli.runtime.interface import BaseCommand

START = SE3.from_translation((0.0, 0.0, 0.793))


def _run(
    controller: KinematicBaseController, command: BaseCommand | None, seconds: float, dt: float = 0.002
) -> None:
    for _ in range(round(seconds / dt)):
        controller.update(command, dt)


def _quiet() -> KinematicBaseController:
    c = KinematicBaseController(KinematicBaseOptions(noise_fraction=0.0, noise_floor=0.0))
    c.reset(START)
    return c


def test_is_a_whole_body_controller():
    assert isinstance(KinematicBaseController(), WholeBodyController)


def test_velocity_lags_behind_a_step_with_its_time_constant():
    c = _quiet()
    _run(c, BaseCommand(0.2, 0.0, 0.0, 0.793), 0.2)
    assert c.state().velocity[0] == pytest.approx(0.2 * (1 - np.exp(-1)), abs=0.01)
    _run(c, BaseCommand(0.2, 0.0, 0.0, 0.793), 1.0)
    assert c.state().velocity[0] == pytest.approx(0.2, abs=1e-3)


def test_acceleration_is_limited():
    c = _quiet()
    _run(c, BaseCommand(1.2, 0.0, 0.0, 0.793), 0.1)
    assert c.state().velocity[0] <= 1.5 * 0.1 + 1e-9


def test_standing_still_does_not_drift():
    c = KinematicBaseController()
    c.reset(START)
    _run(c, None, 5.0)
    assert c.state().T_world_pelvis.translation == pytest.approx([0.0, 0.0, 0.793], abs=1e-12)


def test_noise_is_seeded():
    def final(seed: int) -> np.ndarray:
        c = KinematicBaseController(KinematicBaseOptions(seed=seed))
        c.reset(START)
        _run(c, BaseCommand(0.5, 0.0, 0.0, 0.793), 1.0)
        return c.state().T_world_pelvis.translation

    assert np.array_equal(final(1), final(1))
    assert not np.array_equal(final(1), final(2))


@settings(max_examples=30, deadline=None)
@given(st.floats(-0.5, 0.5), st.floats(-0.5, 0.5), st.floats(-0.8, 0.8))
def test_moves_in_the_heading_frame(vx, vy, yaw_rate):
    c = _quiet()
    c.reset(SE3.from_rpy_xyz((0.0, 0.0, np.pi / 2), (0.0, 0.0, 0.793)))
    _run(c, BaseCommand(vx, vy, 0.0, 0.793), 2.0, dt=0.02)
    x, y, _ = c.state().T_world_pelvis.translation
    assert np.sign(round(y, 6)) == np.sign(round(vx, 6)) or abs(vx) < 1e-3  # facing +y, forward is +y
    assert np.sign(round(-x, 6)) == np.sign(round(vy, 6)) or abs(vy) < 1e-3


def test_height_follows_the_command_at_a_limited_rate():
    c = _quiet()
    _run(c, BaseCommand(0.0, 0.0, 0.0, 0.65), 0.5)
    assert 0.793 - c.state().height_m <= 0.15 * 0.5 + 1e-9
    _run(c, BaseCommand(0.0, 0.0, 0.0, 0.65), 3.0)
    assert c.state().height_m == pytest.approx(0.65, abs=1e-3)


def test_rejects_non_positive_time_constant():
    with pytest.raises(InvalidInputError):
        KinematicBaseOptions(time_constant_s=0.0)


def test_a_standing_base_reports_one_pose_object_and_a_moving_one_a_new_pose_each_step():
    c = _quiet()
    first, again = c.state().T_world_pelvis, c.state().T_world_pelvis
    assert first is again
    c.update(BaseCommand(0.2, 0.0, 0.1, 0.793), 0.002)
    moved = c.state().T_world_pelvis
    assert moved is not first and not np.allclose(moved.translation, first.translation, atol=0.0, rtol=0.0)
    expected = SE3.from_rpy_xyz((0.0, 0.0, c._pose[2]), (c._pose[0], c._pose[1], c._height))
    assert np.array_equal(moved.as_matrix(), expected.as_matrix())

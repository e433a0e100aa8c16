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


def _reference_poses(options: KinematicBaseOptions, commands: list[BaseCommand | None], dt: float) -> list:
    """The controller's model written plainly with numpy vectors, three normal draws per step."""
    o, rng = options, np.random.default_rng(options.seed)
    pose, height, target_height = np.array([0.0, 0.0, 0.0]), 0.793, 0.793
    velocity, noise, out = np.zeros(3), np.zeros(3), []
    for command in commands:
        target = np.zeros(3) if command is None else np.array([command.vx, command.vy, command.yaw_rate])
        if command is not None:
            target_height = command.height_m
        limit = np.array([o.max_linear_accel, o.max_linear_accel, o.max_yaw_accel]) * dt
        velocity = velocity + np.clip((target - velocity) * min(dt / o.time_constant_s, 1.0), -limit, limit)
        sigma = (o.noise_fraction * np.abs(target) + o.noise_floor) if np.any(target != 0.0) else np.zeros(3)
        decay = np.exp(-dt / o.noise_time_s)
        noise = decay * noise + sigma * np.sqrt(1.0 - decay**2) * rng.standard_normal(3)
        v = velocity + noise
        c, s = np.cos(pose[2]), np.sin(pose[2])
        pose = pose + dt * np.array([c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]])
        dh = (target_height - height) * min(dt / o.time_constant_s, 1.0)
        height += float(np.clip(dh, -o.max_height_rate * dt, o.max_height_rate * dt))
        out.append((*pose.tolist(), height, *v.tolist()))
    return out


@settings(max_examples=10, deadline=None)
@given(st.integers(0, 2**31 - 1), st.lists(st.tuples(st.floats(-0.8, 1.2), st.floats(-0.5, 0.5),
                                                     st.floats(-0.8, 0.8), st.floats(0.6, 0.8), st.booleans()),
                                           min_size=6, max_size=8))
def test_the_controller_is_its_model_to_the_last_bit(seed, segments):
    """Scalar arithmetic and block-drawn noise (600-800 steps: two blocks of draws) reproduce the plain vector model."""
    options = KinematicBaseOptions(seed=seed)
    commands = [None if idle else BaseCommand(vx, vy, w, h) for vx, vy, w, h, idle in segments for _ in range(100)]
    c = KinematicBaseController(options)
    c.reset(START)
    got = []
    for command in commands:
        c.update(command, 0.002)
        state = c.state()
        yaw = float(np.arctan2(state.T_world_pelvis.rotation.matrix[1, 0], state.T_world_pelvis.rotation.matrix[0, 0]))
        got.append((c._pose[0], c._pose[1], c._pose[2], state.height_m, *state.velocity.tolist()))
        assert yaw == pytest.approx(c._pose[2], abs=1e-12)
    assert got == _reference_poses(options, commands, 0.002)

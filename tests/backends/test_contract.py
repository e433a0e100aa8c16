"""The Backend contract, run against every implementation (FakeBackend, MujocoSimBackend on Hand Over)."""

from __future__ import annotations

import numpy as np
import pytest

from praxis_cli.backends import (
    FakeBackend,
    FakeOptions,
    MujocoSimBackend,
    SimOptions,
    closing_contact,
    scaled_intrinsics,
)
from praxis_cli.errors import BackendUnavailableError
from praxis_cli.geometry import Side
from praxis_cli.robots import FULL_JOINT_NAMES, LEFT_ARM_JOINT_NAMES
from praxis_cli.runtime.interface import Backend, BaseCommand, Command, GroundTruth
from praxis_cli.tasks import get_task
from tests.backends.scenarios import CLOSED, hold, press_fingertips_on_table

TASK = get_task("hand_over")
SMALL = scaled_intrinsics(160, 120)


def _fake() -> FakeBackend:
    poses = dict(TASK.default_layout().poses)
    return FakeBackend(
        FakeOptions(object_poses=poses, contacts=closing_contact(Side.RIGHT), intrinsics=SMALL)
    )


def _press_fake(backend: Backend) -> None:
    backend.command(Command({}, None, {Side.RIGHT: CLOSED}, None))
    hold(backend, 1.0)


def _press_sim(backend: Backend) -> None:
    press_fingertips_on_table(backend)


IMPLEMENTATIONS = {
    "fake": (_fake, _press_fake),
    "sim": (lambda: MujocoSimBackend(TASK, options=SimOptions(intrinsics=SMALL)), _press_sim),
}


@pytest.fixture(params=sorted(IMPLEMENTATIONS))
def impl(request):
    make, press = IMPLEMENTATIONS[request.param]
    return make, press


@pytest.fixture
def backend(impl):
    with impl[0]() as b:
        yield b


def _empty(**fields) -> Command:
    return Command(**{"arm_q": {}, "waist_q": None, "hand_motors": {}, "base": None, **fields})


def test_context_manager_connects_and_closes(impl):
    b = impl[0]()
    assert isinstance(b, Backend) and isinstance(b, GroundTruth)
    with b as connected:
        connected.connect()  # idempotent
        assert connected.observe().t_s == 0.0
    with pytest.raises(BackendUnavailableError):
        b.observe()
    b.close()  # idempotent


def test_observe_has_every_joint_and_both_hands(backend):
    obs = backend.observe()
    assert set(obs.q) == set(FULL_JOINT_NAMES) == set(obs.dq)
    assert set(obs.hand_motors) == set(Side) == set(obs.tactile)
    assert all(m.shape == (6,) for m in obs.hand_motors.values())
    assert obs.base.height_m == pytest.approx(0.793, abs=1e-3)


def test_command_clips_to_limits_and_returns_what_was_sent(backend):
    elbow_beyond = np.array([0.0, 0.0, 0.0, 9.0, 0.0, 0.0, 0.0])
    sent = backend.command(
        _empty(
            arm_q={Side.LEFT: elbow_beyond},
            hand_motors={Side.RIGHT: np.array([1200, -5, 500, 500, 500, 500])},
            base=BaseCommand(vx=3.0, vy=-2.0, yaw_rate=5.0, height_m=0.2),
        )
    )
    assert sent.arm_q[Side.LEFT][3] == pytest.approx(2.0944, abs=1e-3)  # elbow upper limit
    assert sent.hand_motors[Side.RIGHT].tolist() == [1000, 0, 500, 500, 500, 500]
    assert (sent.base.vx, sent.base.vy, sent.base.yaw_rate) == (1.2, -0.5, 0.8)
    assert sent.base.height_m == 0.60
    assert Side.RIGHT not in sent.arm_q and sent.waist_q is None


def test_tick_advances_20_ms(backend):
    times = [backend.tick() for _ in range(3)]
    assert times == pytest.approx([0.02, 0.04, 0.06], abs=1e-9)
    assert backend.observe().t_s == pytest.approx(0.06, abs=1e-9)


def test_arm_tracks_a_step_command_within_one_second(backend):
    target = np.array([-0.4, 0.3, 0.0, 0.3, 0.0, 0.0, 0.0])
    hold(backend, 1.0, _empty(arm_q={Side.LEFT: target}))
    q = backend.observe().q
    reached = np.array([q[n] for n in LEFT_ARM_JOINT_NAMES])
    assert np.max(np.abs(reached - target)) < 0.05


def test_base_command_moves_the_base(backend):
    hold(backend, 1.0, _empty(base=BaseCommand(vx=-0.3, vy=0.0, yaw_rate=0.4, height_m=0.793)))
    base = backend.observe().base
    assert base.T_world_pelvis.translation[0] < -0.1
    assert base.velocity[0] == pytest.approx(-0.3, abs=0.05)
    yaw = np.arctan2(*base.T_world_pelvis.rotation.as_matrix()[[1, 0], 0])
    assert yaw > 0.2


def test_object_poses_follow_the_robot_frame(backend):
    before = backend.object_poses()["cup"].translation
    hold(backend, 1.0, _empty(base=BaseCommand(vx=-0.3, vy=0.0, yaw_rate=0.0, height_m=0.793)))
    after = backend.object_poses()["cup"].translation
    assert after[0] - before[0] > 0.1  # the robot backed off, so the cup is farther ahead


def test_tactile_zero_without_contact_and_positive_when_pressing(impl):
    make, press = impl
    with make() as b:
        for reading in b.observe().tactile.values():
            assert not np.any(reading.normal_force_n) and not np.any(reading.indentation_m)
        press(b)
        right = b.observe().tactile[Side.RIGHT]
        assert np.max(right.normal_force_n) > 0.5
        assert np.max(right.indentation_m) > 0.0
        assert not np.any(b.observe().tactile[Side.LEFT].normal_force_n)


def test_capture_returns_rgb_and_depth_of_the_configured_size(backend):
    frame = backend.capture()
    assert frame.color_rgb.shape == (120, 160, 3) and frame.color_rgb.dtype == np.uint8
    assert frame.depth_mm.shape == (120, 160) and frame.depth_mm.dtype == np.uint16
    assert frame.intrinsics.width == 160
    assert frame.T_robot_camera.translation == pytest.approx([0.05366, 0.01753, 0.47387], abs=2e-3)

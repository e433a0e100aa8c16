"""MuJoCo-specific behaviour of the simulator backend: the scene, grasping, the camera, determinism."""

from __future__ import annotations

import numpy as np
import pytest

from praxis_cli.backends import MujocoSimBackend, SimOptions, scaled_intrinsics
from praxis_cli.backends.limits import arm_joints, motor_joint_names
from praxis_cli.errors import InvalidInputError, UnknownNameError
from praxis_cli.geometry import Side
from praxis_cli.recording import Intrinsics
from praxis_cli.runtime.interface import BaseCommand, Command
from praxis_cli.tasks import get_task
from praxis_cli.tasks.camera import project
from praxis_cli.tasks.fixtures import TABLE_TOP_Z
from tests.backends.scenarios import close_on_cup, cup_grasp_waypoints, hold, move_arm, short_cup_task

TASK = short_cup_task()
SMALL = scaled_intrinsics(160, 120)


def _sim(**options) -> MujocoSimBackend:
    return MujocoSimBackend(TASK, options=SimOptions(**{"intrinsics": SMALL, **options}))


def _warnings(backend: MujocoSimBackend) -> dict[int, int]:
    return {i: int(w.number) for i, w in enumerate(backend.data.warning) if w.number}


def test_scene_steps_two_seconds_without_warnings_and_the_robot_stays_up():
    with _sim() as b:
        hold(b, 2.0)
        obs = b.observe()
        assert _warnings(b) == {}
        assert obs.base.height_m == pytest.approx(0.793, abs=1e-4)
        assert obs.base.T_world_pelvis.rotation.log() == pytest.approx(np.zeros(3), abs=1e-6)
        assert max(abs(obs.q[n]) for n in obs.q if "knee" in n or "hip" in n) < 0.02
        cup = b.object_poses()["cup"]
        assert cup.translation == pytest.approx(TASK.default_layout()["cup"].translation, abs=2e-3)


def _tilt_deg(backend: MujocoSimBackend, name: str) -> float:
    z = backend.object_poses()[name].rotation.as_matrix()[:, 2]
    return float(np.rad2deg(np.arccos(np.clip(z[2], -1.0, 1.0))))


def test_lifted_cup_stays_upright():
    """The scripted grasp must lift the cup 8 cm without tipping it (tilt < 15 deg), held by >= 2 fingertips.

    Until the arm tracked its targets this grasp lifted the cup 10 cm, tipped over 90 deg: the hand floated
    2 cm above its IK pose (body gravity compensation against the free-falling kinematic base).
    """
    waypoints = cup_grasp_waypoints(TASK.default_layout())
    with _sim() as b:
        close_on_cup(b, waypoints)
        z_grasped = b.object_poses()["cup"].translation[2]
        tilts = []
        for q_from, q_to in ((waypoints[2], waypoints[3]), (waypoints[3], waypoints[3])):
            move_arm(b, Side.RIGHT, q_from, q_to, 0.75)
            tilts.append(_tilt_deg(b, "cup"))
        assert b.object_poses()["cup"].translation[2] - z_grasped > 0.08
        assert np.count_nonzero(b.observe().tactile[Side.RIGHT].normal_force_n > 0.5) >= 2
        assert max(tilts) < 15.0, tilts
        assert _warnings(b) == {}


def _held_still_creep_deg(**options) -> float:
    """How far [deg] the lifted cup turns in 3 s of a still, closed hand (the scripted grasp of the test above)."""
    waypoints = cup_grasp_waypoints(TASK.default_layout())
    with _sim(**options) as b:
        close_on_cup(b, waypoints)
        move_arm(b, Side.RIGHT, waypoints[2], waypoints[3], 0.75)
        hold(b, 0.5)
        before = b.object_poses()["cup"].rotation
        hold(b, 3.0)
        return float(np.rad2deg(np.linalg.norm((before.inverse() @ b.object_poses()["cup"].rotation).log())))


def test_a_held_cup_does_not_creep_in_a_still_hand():
    """With MuJoCo's default impratio of 1 the soft friction lets a held object turn slowly about its contacts."""
    assert _held_still_creep_deg() < 0.5
    assert _held_still_creep_deg(friction_impratio=1.0) > 2.0  # 4 deg (docs/SIMULATOR.md, "Friction")
    with pytest.raises(InvalidInputError, match="friction_impratio is 0.5, expected a ratio >= 1"):
        SimOptions(friction_impratio=0.5)


def test_the_liquid_is_frictionless():
    with MujocoSimBackend(get_task("pour_water"), options=SimOptions(intrinsics=SMALL)) as b:
        m = b.model
        liquid = [g for g in range(m.ngeom) if "_liquid_" in m.body(m.geom_bodyid[g]).name]
        assert len(liquid) == 30 and all(m.geom_condim[g] == 1 and m.geom_priority[g] == 2 for g in liquid)


ARM_Q = np.array([-0.3, -0.5, 0.3, 0.0, 0.0, 0.0, 0.0])
"""A right-arm posture in free space (nothing touched) [rad]."""


@pytest.mark.parametrize("compensation", [None, False])
def test_arm_reaches_its_position_target(compensation):
    """With the kinematic base the arm is weightless relative to the pelvis: a held target is reached.

    Body gravity compensation there would lift the arm against the freely falling base (2-3 cm at the hand).
    """
    with _sim(arm_gravity_compensation=compensation) as b:
        hold(b, 1.5, Command({Side.RIGHT: ARM_Q}, None, {}, None))
        q = np.array([b.observe().q[n] for n in arm_joints(Side.RIGHT)])
        assert q == pytest.approx(ARM_Q, abs=2e-3)


def test_gravity_compensation_only_under_a_dynamic_base():
    assert not SimOptions().compensates_gravity(kinematic_base=True)
    assert SimOptions().compensates_gravity(kinematic_base=False)
    assert SimOptions(arm_gravity_compensation=True).compensates_gravity(kinematic_base=True)
    assert not SimOptions(arm_gravity_compensation=False).compensates_gravity(kinematic_base=False)


def test_distal_joints_follow_their_mimic_ratio():
    with _sim() as b:
        hold(b, 1.0, Command({}, None, {Side.LEFT: np.array([500, 300, 600, 600, 600, 600])}, None))
        q = b.observe().q
        assert q["left_index_distal_joint"] == pytest.approx(1.155 * q["left_index_proximal_joint"], abs=0.01)
        assert q["left_thumb_distal_joint"] == pytest.approx(q["left_thumb_proximal_joint"], abs=0.01)
        assert b.observe().hand_motors[Side.LEFT] == pytest.approx([500, 300, 600, 600, 600, 600], abs=10)


def test_hand_motors_move_at_their_speed_limit():
    with _sim() as b:
        b.command(Command({}, None, {Side.LEFT: np.full(6, 1000)}, None))
        hold(b, 0.2)
        q = b.observe().q[motor_joint_names(Side.LEFT)[2]]
        assert 0.2 < q < 0.6  # 2.27 rad/s for 0.2 s, not the full 1.41 rad


def test_height_command_lowers_the_pelvis_and_bends_the_knees():
    with _sim() as b:
        hold(b, 3.0, Command({}, None, {}, BaseCommand(0.0, 0.0, 0.0, 0.70)))
        obs = b.observe()
        assert obs.base.height_m == pytest.approx(0.70, abs=0.01)
        assert obs.q["left_knee_joint"] > 0.5
        sole = b.data.body("left_ankle_roll_link").xpos[2]
        assert sole == pytest.approx(0.036, abs=0.01)  # the ankle stays at its standing height


def test_same_seed_and_commands_give_identical_observations():
    def run(seed: int) -> tuple:
        with _sim(seed=seed) as b:
            hold(
                b,
                0.5,
                Command(
                    {Side.LEFT: np.array([-0.3, 0.2, 0, 0.3, 0, 0, 0])},
                    None,
                    {},
                    BaseCommand(-0.3, 0.1, 0.2, 0.75),
                ),
            )
            o = b.observe()
            return o.base.T_world_pelvis.as_matrix().tobytes(), tuple(o.q.values()), tuple(o.dq.values())

    assert run(3) == run(3)
    assert run(3)[0] != run(4)[0]  # the base noise is seeded


def _back_project(frame) -> tuple[np.ndarray, np.ndarray]:
    """Robot-frame points (N, 3) of the pixels with depth, and their (row, column) indices."""
    K = frame.intrinsics
    v, u = np.mgrid[0 : K.height, 0 : K.width]
    z = frame.depth_mm / 1000.0
    points = np.stack([(u - K.cx) * z / K.fx, (v - K.cy) * z / K.fy, z], axis=-1)
    valid = z > 0
    return frame.T_robot_camera @ points[valid], np.argwhere(valid)


def test_known_points_render_where_the_pinhole_model_projects_them():
    intrinsics = Intrinsics(160, 120, 170.0, 150.0, 70.0, 65.0)  # off-centre, anisotropic
    with _sim(intrinsics=intrinsics) as b:
        frame = b.capture()
    points, pixels = _back_project(frame)
    on_table = np.abs(points[:, 2] - TABLE_TOP_Z) < 0.01
    assert on_table.mean() > 0.3
    assert np.median(np.abs(points[on_table, 2] - TABLE_TOP_Z)) < 1e-3  # depth, fx, fy, cy agree
    rgb = frame.color_rgb[pixels[:, 0], pixels[:, 1]].astype(int)
    tray_pixels = points[rgb[:, 2] > rgb[:, 0] + 60]  # the blue tray
    offset = np.abs(tray_pixels[:, :2] - TASK.default_layout()["tray"].translation[:2])
    inside = np.all(offset < np.array([0.13, 0.10]) + 0.01, axis=1)
    assert len(tray_pixels) > 100 and inside.mean() > 0.95  # cx and fx: it lands on the tray's footprint
    uv, _ = project(
        TASK.default_layout()["tray"].translation, T_robot_camera=frame.T_robot_camera, intrinsics=intrinsics
    )
    row, col = np.rint(uv[0, ::-1]).astype(int)
    assert frame.color_rgb[row, col, 2] > frame.color_rgb[row, col, 0] + 60  # the tray centre is blue


def test_principal_point_shifts_the_image_by_whole_pixels():
    images = []
    for cx in (60.0, 80.0):
        with _sim(intrinsics=Intrinsics(160, 120, 151.25, 151.25, cx, 59.5)) as b:
            images.append(b.capture().depth_mm.astype(int))
    assert np.median(np.abs(images[1][:, 20:] - images[0][:, :-20])) == 0


def test_depth_reads_zero_outside_the_valid_range():
    with _sim(depth_range_m=(0.1, 0.9)) as b:
        depth = b.capture().depth_mm
    assert depth.max() <= 900 and np.count_nonzero(depth == 0) > 0


def test_contact_forces_name_what_touches_an_object_and_how_hard():
    """At rest the cup stands on the table with its weight; closed on, the right hand's fingertips press on it.
    An unknown name is refused with the valid ones listed."""
    waypoints = cup_grasp_waypoints(TASK.default_layout())
    with _sim() as b:
        hold(b, 0.5)
        resting = b.contact_forces("cup")
        cup = b.model.body("cup").id
        weight = float(b.model.body_subtreemass[cup]) * 9.81
        assert set(resting) == {TASK.fixture.name} and resting[TASK.fixture.name] == pytest.approx(weight, rel=0.05)
        close_on_cup(b, waypoints)
        held = b.contact_forces("cup")
        fingertips = {n for n, f in held.items() if n.startswith("right_") and n.endswith("_distal_link") and f > 0.3}
        assert len(fingertips) >= 2
        with pytest.raises(UnknownNameError, match="valid: .*cup"):
            b.contact_forces("mug")

import numpy as np
import pytest

from praxis_cli.errors import InvalidInputError
from praxis_cli.geometry import Side
from praxis_cli.synth import camera as cam
from praxis_cli.synth.frames import FrameState
from praxis_cli.synth.hand_skeleton import HandModel
from praxis_cli.synth.renderer import DemoRenderer, add_demo_elements, plain_table_scene

EMPTY = {}


def _state() -> FrameState:
    from types import MappingProxyType as Frozen

    return FrameState(0, 0, 0.0, Frozen({}), Frozen({}), Frozen({}), None)


def test_head_camera_pose_matches_the_task_definitions():
    from praxis_cli.tasks import T_ROBOT_CAMERA

    assert np.allclose(cam.T_robot_camera(), T_ROBOT_CAMERA.as_matrix(), atol=1e-9)


def test_head_camera_looks_forward_and_down():
    z_axis = cam.T_robot_camera()[:3, 2]
    assert z_axis[0] > 0.6 and z_axis[2] < -0.6 and abs(z_axis[1]) < 1e-9


def test_intrinsics_scale_with_the_image_and_reject_oversize():
    assert cam.head_intrinsics(320, 240).fx == pytest.approx(302.5)
    with pytest.raises(InvalidInputError):
        cam.head_intrinsics(1920, 1080)


def _render_with(add_geoms, width=80, height=60):
    import mujoco

    spec = plain_table_scene()
    T_world_camera = cam.T_world_robot() @ cam.T_robot_camera()
    add_geoms(spec, mujoco, T_world_camera)
    intrinsics = cam.head_intrinsics(width, height)
    add_demo_elements(spec, (), HandModel(), intrinsics, skin_tone="medium", lighting="studio")
    with DemoRenderer(spec, {}, HandModel(), intrinsics) as renderer:
        return renderer.render(_state())


def test_mujoco_depth_is_distance_along_the_optical_axis():
    def wall(spec, mujoco, T):
        from praxis_cli.synth.hand_bodies import quat_wxyz_from_matrix

        center = T[:3, 3] + 0.3 * T[:3, 2]
        spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[3, 3, 0.001], pos=center.tolist(),
                                quat=quat_wxyz_from_matrix(T[:3, :3]).tolist())

    _, depth = _render_with(wall)
    assert np.allclose(depth, 0.3 - 0.001, atol=1e-3)  # corners too: not the ray length 0.3 / cos


def test_a_point_renders_where_the_intrinsics_project_it():
    p_camera = np.array([0.08, 0.03, 0.4])

    def ball(spec, mujoco, T):
        spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.012, 0, 0], rgba=[1, 0, 0, 1],
                                pos=(T[:3, :3] @ p_camera + T[:3, 3]).tolist())

    rgb, _ = _render_with(ball, 160, 120)
    red = rgb[..., 0].astype(int) - rgb[..., 1] > 60
    v, u = np.nonzero(red)
    expected = cam.project(p_camera[None], cam.head_intrinsics(160, 120))[0]
    assert np.hypot(u.mean() + 0.5 - expected[0], v.mean() + 0.5 - expected[1]) < 0.7


def test_camera_rejects_an_off_centre_principal_point():
    import mujoco

    from praxis_cli.recording.types import Intrinsics

    with pytest.raises(InvalidInputError, match="principal"):
        cam.add_camera(mujoco.MjSpec(), "c", np.eye(4), Intrinsics(64, 48, 50.0, 50.0, 30.0, 24.0))


def test_hands_are_mocap_bodies_without_contacts():
    spec = plain_table_scene()
    add_demo_elements(spec, (Side.LEFT, Side.RIGHT), HandModel(), cam.head_intrinsics(64, 48), skin_tone="dark",
                      lighting="dim")
    model = spec.compile()
    hand_geoms = [g for g in range(model.ngeom) if "_hand_" in (model.geom(g).name or "")]
    assert len(hand_geoms) > 40
    assert all(model.geom_contype[g] == 0 and model.geom_conaffinity[g] == 0 for g in hand_geoms)
    assert model.nmocap == 2 * (2 + 15)

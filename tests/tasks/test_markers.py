"""ArUco textures decode, and one head-camera render of Hand Over shows detectable markers."""

from __future__ import annotations

import os

import numpy as np
import pytest

from praxis_cli.errors import UnknownNameError
from praxis_cli.geometry import SE3, SO3
from praxis_cli.tasks import T_ROBOT_CAMERA, build_scene, get_task
from praxis_cli.tasks.markers import marker_image, patch_side_m
from praxis_cli.tasks.scene import ROBOT_PELVIS_IN_WORLD

cv2 = pytest.importorskip("cv2")


def _detect(gray: np.ndarray) -> tuple[list[int], list[np.ndarray]]:
    d = cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_4X4_50)
    corners, ids, _ = cv2.aruco.ArucoDetector(d, cv2.aruco.DetectorParameters()).detectMarkers(gray)
    return ([] if ids is None else ids.ravel().tolist()), list(corners)


def test_marker_image_has_a_white_quiet_zone_and_decodes_to_its_id() -> None:
    img = marker_image("DICT_4X4_50", 7)
    assert img.shape == (96, 96, 3) and img.dtype == np.uint8
    assert (img[:12] == 255).all() and (img[:, -12:] == 255).all()
    ids, _ = _detect(np.pad(img[:, :, 0], 20, constant_values=255))
    assert ids == [7]


def test_patch_side_adds_one_cell_each_side() -> None:
    assert patch_side_m("DICT_4X4_50", 0.06) == pytest.approx(0.08)


def test_unknown_dictionary_is_rejected_with_choices() -> None:
    with pytest.raises(UnknownNameError, match="DICT_4X4_50"):
        marker_image("DICT_4X4_5O", 1)


def _render_head_camera(width: int, height: int) -> np.ndarray:
    mujoco = pytest.importorskip("mujoco")
    task = get_task("hand_over")
    spec = build_scene(task, task.default_layout())
    T_world_camera = ROBOT_PELVIS_IN_WORLD @ T_ROBOT_CAMERA
    # MuJoCo cameras look along -z with y up: the optical frame turned half a turn about x.
    T_world_mjcam = T_world_camera @ SE3.from_rotation_translation(SO3.from_rpy(np.pi, 0.0, 0.0), np.zeros(3))
    q, t = T_world_mjcam.as_quat_wxyz_xyz()
    spec.worldbody.add_camera(
        name="head", pos=t, quat=q, fovy=float(np.rad2deg(2 * np.arctan(240.0 / 605.0)))
    )
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    with mujoco.Renderer(model, height, width) as renderer:
        renderer.update_scene(data, camera="head")
        return renderer.render()


@pytest.mark.skipif(os.environ.get("MUJOCO_GL") not in ("egl", "osmesa", "glfw"), reason="needs MUJOCO_GL")
def test_head_camera_render_of_hand_over_shows_markers_where_the_definition_puts_them() -> None:
    rgb = _render_head_camera(320, 240)
    ids, corners = _detect(cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY))
    assert {0, 1, 3} <= set(ids)
    task = get_task("hand_over")
    marker = task.object("table").markers[0]
    T_camera_marker = T_ROBOT_CAMERA.inverse() @ task.T_robot_fixture @ marker.T_object_marker
    h = marker.size_m / 2.0
    expected = T_camera_marker @ np.array([[-h, h, 0], [h, h, 0], [h, -h, 0], [-h, -h, 0]])
    uv = 0.5 * (605.0 * expected[:, :2] / expected[:, 2:] + [320.0, 240.0])
    found = corners[ids.index(marker.marker_id)].reshape(4, 2)
    assert np.abs(found - uv).max() < 2.5

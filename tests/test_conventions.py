"""docs/CONVENTIONS.md, one test per item. A failure here means a convention changed: fix the code or the doc."""

from __future__ import annotations

import typing

import numpy as np
import pytest

from praxis_cli.geometry import SE3, SO3, Side, quat_wxyz_from_xyzw, quat_xyzw_from_wxyz
from praxis_cli.perception.hands.landmarks import FINGER_CHAINS, LANDMARK_NAMES
from praxis_cli.robots import T_robot_camera, frame_transform
from praxis_cli.robots.assembly import g1_revo2_model
from praxis_cli.robots.g1 import G1_JOINT_NAMES, LEFT_ARM_JOINT_NAMES, RIGHT_ARM_JOINT_NAMES
from praxis_cli.robots.revo2 import REVO2_JOINT_NAMES, REVO2_MIMIC, REVO2_MOTOR_JOINTS
from praxis_cli.schema import Keyframe, Step


def _yaw_quat(angle: float) -> np.ndarray:
    return np.array([np.cos(angle / 2), 0.0, 0.0, np.sin(angle / 2)])


def test_robot_frame_is_x_forward_y_left_z_up() -> None:
    model = g1_revo2_model()
    left_shoulder = frame_transform(model, "left_shoulder_pitch_link", {})[:3, 3]
    right_shoulder = frame_transform(model, "right_shoulder_pitch_link", {})[:3, 3]
    camera = T_robot_camera().translation
    assert left_shoulder[1] > 0.05 > -0.05 > right_shoulder[1]
    assert camera[2] > 0.3 and camera[0] > 0.0  # the head camera sits above the pelvis, in front of it


def test_camera_optical_frame_is_x_right_y_down_z_forward() -> None:
    r = T_robot_camera().rotation.matrix
    x_cam, y_cam, z_cam = r[:, 0], r[:, 1], r[:, 2]
    assert x_cam[1] < -0.99  # image right = robot right (-y)
    assert z_cam[0] > 0.5 and z_cam[2] < -0.5  # looking forward and down (pitched 47.6 deg)
    assert y_cam[2] < -0.5  # image down points down
    assert np.degrees(np.arcsin(-z_cam[2])) == pytest.approx(47.6, abs=0.1)


def test_quaternions_are_wxyz_hamilton() -> None:
    r = SO3.from_quat_wxyz(_yaw_quat(np.pi / 2)).matrix
    np.testing.assert_allclose(r @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], atol=1e-12)
    a, b = np.array([0.9, 0.1, -0.3, 0.2]), np.array([0.5, -0.5, 0.5, 0.5])
    a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
    w1, v1, w2, v2 = a[0], a[1:], b[0], b[1:]
    hamilton = np.concatenate([[w1 * w2 - v1 @ v2], w1 * v2 + w2 * v1 + np.cross(v1, v2)])
    np.testing.assert_allclose(
        (SO3.from_quat_wxyz(a) @ SO3.from_quat_wxyz(b)).matrix,
        SO3.from_quat_wxyz(hamilton).matrix,
        atol=1e-12,
    )


def test_pinocchio_quaternion_coefficients_are_xyzw() -> None:
    import pinocchio as pin

    rot = SO3.from_rpy(0.3, -0.2, 1.1)
    coeffs = pin.Quaternion(np.array(rot.matrix)).coeffs()
    np.testing.assert_allclose(np.abs(coeffs), np.abs(quat_xyzw_from_wxyz(rot.as_quat_wxyz())), atol=1e-12)
    np.testing.assert_allclose(
        quat_wxyz_from_xyzw(quat_xyzw_from_wxyz([1.0, 2.0, 3.0, 4.0])), [1.0, 2.0, 3.0, 4.0]
    )


def test_mujoco_quaternions_are_wxyz() -> None:
    import mujoco

    rot = SO3.from_rpy(0.3, -0.2, 1.1)
    mat = np.zeros(9)
    mujoco.mju_quat2Mat(mat, rot.as_quat_wxyz())
    np.testing.assert_allclose(mat.reshape(3, 3), rot.matrix, atol=1e-12)


def test_rpy_is_urdf_fixed_axis_xyz() -> None:
    import pinocchio as pin

    roll, pitch, yaw = 0.4, -0.7, 2.0
    np.testing.assert_allclose(
        SO3.from_rpy(roll, pitch, yaw).matrix, pin.rpy.rpyToMatrix(roll, pitch, yaw), atol=1e-12
    )


def test_twists_are_linear_then_angular_like_pinocchio_motion() -> None:
    import pinocchio as pin

    v, w = np.array([0.3, -0.1, 0.2]), np.array([0.5, 0.4, -0.6])
    ours = SE3.exp(np.concatenate([v, w])).as_matrix()
    theirs = pin.exp6(pin.Motion(v, w)).homogeneous
    np.testing.assert_allclose(ours, theirs, atol=1e-12)
    np.testing.assert_allclose(SE3.exp(np.array([1.0, 0, 0, 0, 0, 0])).translation, [1.0, 0.0, 0.0])


def test_units_are_in_the_skill_field_names() -> None:
    fields = Keyframe.model_fields
    assert {"t_s", "hand_angles_deg", "motor_commands", "T_robot_ee", "T_object_ee"} <= set(fields)
    assert fields["t_s"].annotation is not int  # skills: float seconds


def test_recording_time_is_integer_nanoseconds() -> None:
    from praxis_cli.recording import RGBDFrame

    hints = typing.get_type_hints(RGBDFrame)
    assert hints["t_ns"] is int and hints["depth_t_ns"] is int


def test_side_names_and_step_arms() -> None:
    assert [s.value for s in Side] == ["left", "right"]
    assert Side.LEFT.letter == "L" and Side.RIGHT.other is Side.LEFT
    assert typing.get_args(Step.model_fields["arm"].annotation) == ("L", "R", "both")


def test_mediapipe_landmark_table_matches_mediapipe() -> None:
    from mediapipe.tasks.python.vision.hand_landmarker import HandLandmark

    assert LANDMARK_NAMES == tuple(lm.name for lm in sorted(HandLandmark, key=int))
    assert [LANDMARK_NAMES[i] for i in FINGER_CHAINS["index"]] == [
        "INDEX_FINGER_MCP",
        "INDEX_FINGER_PIP",
        "INDEX_FINGER_DIP",
        "INDEX_FINGER_TIP",
    ]


def test_revo2_joint_and_motor_orders() -> None:
    assert REVO2_JOINT_NAMES == (
        "thumb_metacarpal",
        "thumb_proximal",
        "thumb_distal",
        "index_proximal",
        "index_distal",
        "middle_proximal",
        "middle_distal",
        "ring_proximal",
        "ring_distal",
        "pinky_proximal",
        "pinky_distal",
    )
    # The SDK's set_finger_positions order: Thumb, ThumbAux, Index, Middle, Ring, Pinky.
    assert REVO2_MOTOR_JOINTS == (
        "thumb_proximal",
        "thumb_metacarpal",
        "index_proximal",
        "middle_proximal",
        "ring_proximal",
        "pinky_proximal",
    )
    assert REVO2_MIMIC["thumb_distal"] == ("thumb_proximal", 1.0)
    assert {ratio for _, ratio in REVO2_MIMIC.values()} == {1.0, 1.155}


def test_g1_joints_are_in_dds_motor_index_order() -> None:
    assert len(G1_JOINT_NAMES) == 29
    assert G1_JOINT_NAMES[0] == "left_hip_pitch_joint" and G1_JOINT_NAMES[12] == "waist_yaw_joint"
    assert G1_JOINT_NAMES[15:22] == LEFT_ARM_JOINT_NAMES and G1_JOINT_NAMES[22:29] == RIGHT_ARM_JOINT_NAMES
    assert (
        LEFT_ARM_JOINT_NAMES[3] == "left_elbow_joint" and RIGHT_ARM_JOINT_NAMES[-1] == "right_wrist_yaw_joint"
    )

"""Camera and end-effector frames: T_robot_camera, the EE convention and its transform from the wrist."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from praxis_cli.geometry import SE3
from praxis_cli.robots import EE_RPY, EE_XYZ, T_robot_camera, g1_revo2_model, shipped_urdf_path
from praxis_cli.robots.frames import frame_transform


def test_camera_pose_at_zero_waist_matches_robot_facts() -> None:
    T_robot_d435 = frame_transform(g1_revo2_model(), "d435_link", {})
    np.testing.assert_allclose(T_robot_d435[:3, 3], (0.0536600, 0.01753, 0.47387), atol=1e-5)
    q_wxyz = SE3.from_matrix(T_robot_d435).rotation.as_quat_wxyz()
    np.testing.assert_allclose(q_wxyz, (0.91496, 0.0, 0.40355, 0.0), atol=1e-5)


def test_camera_optical_axes_are_right_down_forward() -> None:
    R = T_robot_camera().rotation.as_matrix()
    # optical z (forward) points forward and down (47.6 deg pitch); optical x (right) is robot -y.
    assert R[0, 2] > 0.6 and R[2, 2] < -0.7
    np.testing.assert_allclose(R[:, 0], (0.0, -1.0, 0.0), atol=1e-9)


def test_camera_follows_waist_yaw() -> None:
    yawed = T_robot_camera((0.5, 0.0, 0.0)).translation
    zero = T_robot_camera().translation
    assert np.linalg.norm(yawed[:2]) == pytest.approx(np.linalg.norm(zero[:2]), abs=1e-9)
    assert yawed[1] > zero[1]


@pytest.fixture(scope="module")
def pinocchio_model():
    model = pin.buildModelFromUrdf(str(shipped_urdf_path()))
    return model, model.createData()


def _tip_in_ee(pm, pd, side: str, finger: str, closing: float) -> np.ndarray:
    q = pin.neutral(pm)
    for joint, ratio in ((f"{side}_{finger}_proximal_joint", 1.0), (f"{side}_{finger}_distal_joint", 1.155)):
        q[pm.joints[pm.getJointId(joint)].idx_q] = ratio * closing
    pin.framesForwardKinematics(pm, pd, q)
    ee, tip = pd.oMf[pm.getFrameId(f"{side}_ee")], pd.oMf[pm.getFrameId(f"{side}_{finger}_tip")]
    return ee.actInv(tip.translation)


@pytest.mark.parametrize("side", ["left", "right"])
def test_middle_fingertip_lies_along_ee_x(pinocchio_model, side) -> None:
    tip = _tip_in_ee(*pinocchio_model, side, "middle", 0.0)
    assert tip[0] > 0.14 and abs(tip[1]) < 0.02 and abs(tip[2]) < 0.03


@pytest.mark.parametrize("side", ["left", "right"])
def test_closing_index_moves_its_tip_toward_ee_z(pinocchio_model, side) -> None:
    open_tip = _tip_in_ee(*pinocchio_model, side, "index", 0.0)
    closed_tip = _tip_in_ee(*pinocchio_model, side, "index", 0.8)
    motion = closed_tip - open_tip
    assert motion[2] > 0.02 and motion[2] > abs(motion[1]) and motion[0] < 0


@pytest.mark.parametrize("side", ["left", "right"])
def test_thumb_lies_on_ee_plus_y_for_left_minus_y_for_right(pinocchio_model, side) -> None:
    tip = _tip_in_ee(*pinocchio_model, side, "thumb", 0.0)
    assert np.sign(tip[1]) == (1 if side == "left" else -1)


def test_ee_transform_from_wrist_is_pinned() -> None:
    assert EE_XYZ == (0.0591, 0.0, 0.0)
    assert EE_RPY["left"] == pytest.approx((np.pi / 2, 0.0, 0.0))
    assert EE_RPY["right"] == pytest.approx((-np.pi / 2, 0.0, 0.0))

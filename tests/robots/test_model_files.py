"""The URDF and MJCF generated from the one Python description agree, compile, and are shipped up to date."""

from __future__ import annotations

import re

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from praxis_cli.robots import (
    FULL_JOINT_NAMES,
    REQUIRED_FRAMES,
    g1_revo2_model,
    mjcf_text,
    shipped_mjcf_path,
    shipped_urdf_path,
    urdf_text,
)
from praxis_cli.robots.files import model_files_text
from praxis_cli.robots.revo2 import FINGERS


@pytest.fixture(scope="module")
def models() -> tuple[pin.Model, mujoco.MjModel]:
    return pin.buildModelFromXML(urdf_text(g1_revo2_model())), mujoco.MjModel.from_xml_string(
        mjcf_text(g1_revo2_model())
    )


def _mujoco_poses(mj: mujoco.MjModel, q_full: np.ndarray) -> mujoco.MjData:
    data = mujoco.MjData(mj)
    data.qpos[3:7] = (1.0, 0.0, 0.0, 0.0)
    for name, v in zip(FULL_JOINT_NAMES, q_full, strict=True):
        data.qpos[mj.joint(name).qposadr[0]] = v
    mujoco.mj_kinematics(mj, data)
    return data


def test_urdf_and_mjcf_forward_kinematics_agree_to_1e_9_m(models) -> None:
    pm, mj = models
    pd = pm.createData()
    rng = np.random.default_rng(0)
    lo = np.array([g1_revo2_model().joint(n).limits.lower for n in FULL_JOINT_NAMES])
    hi = np.array([g1_revo2_model().joint(n).limits.upper for n in FULL_JOINT_NAMES])
    bodies = [mj.body(i).name for i in range(1, mj.nbody)]
    sites = [mj.site(i).name for i in range(mj.nsite)]
    worst = 0.0
    for _ in range(100):
        q_full = rng.uniform(lo, hi)
        q = pin.neutral(pm)
        for name, v in zip(FULL_JOINT_NAMES, q_full, strict=True):
            q[pm.joints[pm.getJointId(name)].idx_q] = v
        pin.framesForwardKinematics(pm, pd, q)
        data = _mujoco_poses(mj, q_full)
        root = data.xpos[mj.body("pelvis").id]
        for name, xpos, xmat in [(b, data.xpos[mj.body(b).id], data.xmat[mj.body(b).id]) for b in bodies] + [
            (s, data.site_xpos[mj.site(s).id], data.site_xmat[mj.site(s).id]) for s in sites
        ]:
            placement = pd.oMf[pm.getFrameId(name)]
            worst = max(worst, np.linalg.norm(xpos - root - placement.translation))
            np.testing.assert_allclose(xmat.reshape(3, 3), placement.rotation, atol=1e-9)
    assert worst < 1e-9


def test_required_frames_exist_in_urdf_and_mjcf(models) -> None:
    pm, mj = models
    sided = [f"{s}_{f}_{kind}" for s in ("left", "right") for f in FINGERS for kind in ("tip", "touch")]
    for name in REQUIRED_FRAMES + tuple(sided):
        assert pm.existFrame(name), name
        assert (
            mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_BODY, name) >= 0
            or mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_SITE, name) >= 0
        ), name


def test_shipped_mjcf_compiles_and_steps_one_second_without_warnings() -> None:
    mj = mujoco.MjModel.from_xml_path(str(shipped_mjcf_path()))
    data = mujoco.MjData(mj)
    rng = np.random.default_rng(0)
    for _ in range(int(round(1.0 / mj.opt.timestep))):
        data.qfrc_applied[6:] = rng.normal(0.0, 0.05, mj.nv - 6)
        mujoco.mj_step(mj, data)
    assert data.time == pytest.approx(1.0)
    assert np.all(data.warning.number == 0), data.warning.number
    assert np.all(np.isfinite(data.qpos))


def test_mjcf_mimic_equalities_hold_after_stepping() -> None:
    mj = mujoco.MjModel.from_xml_path(str(shipped_mjcf_path()))
    data = mujoco.MjData(mj)
    data.qpos[mj.joint("left_index_proximal_joint").qposadr[0]] = 0.8
    for _ in range(500):
        mujoco.mj_step(mj, data)
    prox = data.qpos[mj.joint("left_index_proximal_joint").qposadr[0]]
    dist = data.qpos[mj.joint("left_index_distal_joint").qposadr[0]]
    assert dist == pytest.approx(1.155 * prox, abs=0.02)


_NUMBER = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?")


def _same_up_to_last_digits(shipped: str, fresh: str, rel: float = 1e-12) -> bool:
    """Equal text, numbers equal to ``rel`` (a rotation's Euler angles differ in the 16th digit between numpy
    builds: the camera site's -2.4015730507441972 against ...977)."""
    if _NUMBER.split(shipped) != _NUMBER.split(fresh):
        return False
    a = np.array([float(v) for v in _NUMBER.findall(shipped)])
    b = np.array([float(v) for v in _NUMBER.findall(fresh)])
    return a.shape == b.shape and bool(np.allclose(a, b, rtol=rel, atol=1e-15))


def test_shipped_files_equal_a_fresh_generation() -> None:
    texts = model_files_text()
    for path in (shipped_urdf_path(), shipped_mjcf_path()):
        assert _same_up_to_last_digits(path.read_text(), texts[path.name]), path.name


def test_the_comparison_of_generated_files_sees_a_changed_digit_or_word() -> None:
    text = '<site name="a" pos="0.0576235 0.01753" euler="-2.4015730507441972 4.5e-17"/>'
    assert _same_up_to_last_digits(text, text.replace("7441972", "7441977"))
    assert not _same_up_to_last_digits(text, text.replace("0.01753", "0.01754"))
    assert not _same_up_to_last_digits(text, text.replace('"a"', '"b"'))


def test_model_has_29_body_joints_and_11_joints_per_hand(models) -> None:
    pm, mj = models
    assert pm.nq == 29 + 22
    assert mj.nq == 7 + 29 + 22
    assert mj.neq == 10


def test_joint_limits_match_robot_facts_including_mirrored_right_side() -> None:
    model = g1_revo2_model()
    expected = {
        "left_hip_roll_joint": (-0.5236, 2.9671),
        "right_hip_roll_joint": (-2.9671, 0.5236),
        "left_shoulder_roll_joint": (-1.5882, 2.2515),
        "right_shoulder_roll_joint": (-2.2515, 1.5882),
        "right_shoulder_yaw_joint": (-2.618, 2.618),
        "right_wrist_roll_joint": (-1.972222054, 1.972222054),
        "right_wrist_yaw_joint": (-1.614429558, 1.614429558),
        "waist_roll_joint": (-0.52, 0.52),
        "right_knee_joint": (-0.087267, 2.8798),
    }
    for name, (lo, hi) in expected.items():
        limits = model.joint(name).limits
        assert (limits.lower, limits.upper) == pytest.approx((lo, hi)), name
    assert all(j.limits.lower < j.limits.upper for j in model.movable_joints)

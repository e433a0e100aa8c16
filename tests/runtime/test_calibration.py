import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from praxis_cli.geometry import SE3
from praxis_cli.runtime.calibration import (
    CalibrationConfig,
    CalibrationPhase,
    PostureCalibrator,
    calibration_feature,
    heading_error,
    heading_rate,
)


def test_feature_uses_largest_abs_x_and_means():
    f = calibration_feature({"a": np.array([0.3, 0.1, -0.05]), "b": np.array([-0.6, -0.3, 0.05])})
    assert (f.x, f.y, f.z) == pytest.approx((-0.6, -0.1, 0.0))


def _closed_loop(cfg, obj, height=0.79, seconds=20.0):
    """Kinematic plant: commanded velocities move the robot; the object moves the opposite way in its frame."""
    cal, dt = PostureCalibrator(cfg, height), 1.0 / cfg.rate_hz
    obj = np.array(obj, float)
    trace = []
    for _ in range(int(seconds / dt)):
        z = obj[2] + (height - cal.height_cmd_m)
        out = cal.update(calibration_feature({"o": np.array([obj[0], obj[1], z])}), dt)
        trace.append(out)
        obj[:2] -= np.array([out.vx, out.vy]) * dt
        if out.phase is CalibrationPhase.READY:
            break
    return trace, obj, cal


def test_converges_into_deadbands_with_clipped_speeds():
    cfg = CalibrationConfig(z_ref_m=-0.03)
    trace, obj, cal = _closed_loop(cfg, (1.0, -0.25, -0.06))
    assert trace[-1].phase is CalibrationPhase.READY
    assert abs(obj[0] - 0.4) <= cfg.eps_x_m and abs(obj[1]) <= cfg.eps_y_m
    assert max(abs(t.vx) for t in trace) <= cfg.v_max_x_mps + 1e-12
    assert max(abs(t.vy) for t in trace) <= cfg.v_max_y_mps + 1e-12
    assert cal.height_cmd_m == pytest.approx(0.79 - 0.03, abs=cfg.eps_z_m + 1e-6)
    first_planar = next(i for i, t in enumerate(trace) if t.vx or t.vy)
    assert all(t.phase is CalibrationPhase.HEIGHT or i >= first_planar - 1 for i, t in enumerate(trace[:first_planar]))


def test_inside_deadband_issues_no_motion():
    cal = PostureCalibrator(CalibrationConfig(), 0.79)
    out = cal.update(calibration_feature({"o": np.array([0.41, -0.015, 0.0])}), 0.1)
    assert (out.vx, out.vy) == (0.0, 0.0)


_yaws = st.floats(-math.pi, math.pi, allow_nan=False)


def _table(yaw):
    return SE3.from_rpy_xyz((0.0, 0.0, yaw), (0.6, 0.1, -0.05))


@settings(max_examples=200, deadline=None)
@given(_yaws)
def test_the_heading_error_is_the_tables_yaw_to_the_nearest_quarter_turn(yaw):
    e = heading_error(_table(yaw))
    assert -math.pi / 4 - 1e-9 <= e < math.pi / 4 + 1e-9
    assert math.isclose(math.remainder(yaw - e, math.pi / 2), 0.0, abs_tol=1e-9)
    for k in (1, 2, 3):  # any side of the table
        turned = heading_error(_table(yaw + k * math.pi / 2))
        assert math.isclose(math.remainder(turned - e, math.pi / 2), 0.0, abs_tol=1e-9)


@settings(max_examples=100, deadline=None)
@given(st.floats(-0.7, 0.7), st.floats(-0.5, 0.5))
def test_turning_the_robot_by_the_heading_error_faces_the_table(yaw, tilt):
    # The robot turns about its own z by e: the table's pose in the new robot frame is Rz(-e) T.
    T = SE3.from_rpy_xyz((0.0, tilt, yaw), (0.6, 0.1, -0.05))
    e = heading_error(T)
    after = SE3.from_rpy_xyz((0.0, 0.0, -e), (0.0, 0.0, 0.0)) @ T
    assert abs(heading_error(after)) < 1e-9


def test_heading_rate_has_a_deadband_a_sign_and_a_clip():
    cfg = CalibrationConfig()
    assert heading_rate(0.9 * cfg.eps_yaw_rad, cfg) == 0.0
    assert heading_rate(-0.9 * cfg.eps_yaw_rad, cfg) == 0.0
    assert heading_rate(0.1, cfg) == pytest.approx(cfg.k_yaw * 0.1) and heading_rate(-0.1, cfg) < 0.0
    assert heading_rate(0.7, cfg) == cfg.yaw_rate_max_radps and heading_rate(-0.7, cfg) == -cfg.yaw_rate_max_radps

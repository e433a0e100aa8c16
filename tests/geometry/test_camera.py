import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from praxis_cli.geometry import Intrinsics

CAMERA = Intrinsics(width=640, height=480, fx=605.0, fy=600.0, cx=318.5, cy=241.0)


def test_optical_axis_projects_to_the_principal_point() -> None:
    uv, z = CAMERA.project(np.array([[0.0, 0.0, 1.7]]))
    np.testing.assert_allclose(uv, [[318.5, 241.0]])
    np.testing.assert_allclose(z, [1.7])


@given(st.floats(-0.5, 0.5), st.floats(-0.4, 0.4), st.floats(0.2, 3.0))
def test_projection_inverts_the_pinhole_back_projection(x: float, y: float, z: float) -> None:
    uv, depth = CAMERA.project(np.array([[x, y, z]]))
    back = np.linalg.inv(CAMERA.K) @ np.array([uv[0, 0], uv[0, 1], 1.0]) * depth[0]
    np.testing.assert_allclose(back, [x, y, z], atol=1e-9)


def test_points_behind_the_camera_have_no_pixel() -> None:
    uv, _ = CAMERA.project(np.array([[0.1, 0.0, -1.0]]))
    assert np.all(np.isnan(uv))

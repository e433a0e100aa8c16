import numpy as np
from hypothesis import given

from praxis_cli.geometry import SE3, SO3, body_twist, mirror_sagittal, mirror_twist
from tests.geometry.strategies import assert_same_pose, poses


@given(poses())
def test_mirror_twice_is_identity(t: SE3) -> None:
    assert_same_pose(mirror_sagittal(mirror_sagittal(t)), t, atol=1e-12)


@given(poses())
def test_mirror_negates_y_and_keeps_a_proper_rotation(t: SE3) -> None:
    m = mirror_sagittal(t)
    np.testing.assert_allclose(m.translation, t.translation * [1.0, -1.0, 1.0])
    assert np.isclose(np.linalg.det(m.rotation.matrix), 1.0)


@given(poses(), poses())
def test_mirror_commutes_with_composition(a: SE3, b: SE3) -> None:
    assert_same_pose(mirror_sagittal(a @ b), mirror_sagittal(a) @ mirror_sagittal(b), atol=1e-9)


def test_mirror_reflects_x_and_z_axes_and_keeps_the_frame_right_handed() -> None:
    # A left-hand EE frame: fingers forward-right (x), palm facing right (z) -> a right-hand frame with
    # fingers forward-left and palm facing left.
    x = np.array([1.0, -1.0, 0.0]) / np.sqrt(2)
    z = np.array([1.0, 1.0, 0.0]) / np.sqrt(2)
    t = SE3(SO3.from_matrix(np.column_stack([x, np.cross(z, x), z])), np.array([0.4, 0.2, 0.0]))
    m = mirror_sagittal(t).rotation.matrix
    np.testing.assert_allclose(m[:, 0], x * [1, -1, 1], atol=1e-12)
    np.testing.assert_allclose(m[:, 2], z * [1, -1, 1], atol=1e-12)
    np.testing.assert_allclose(np.cross(m[:, 2], m[:, 0]), m[:, 1], atol=1e-12)


@given(poses(), poses())
def test_mirror_maps_body_twists_consistently(a: SE3, b: SE3) -> None:
    xi = body_twist(a, b, 0.1)
    mirrored = body_twist(mirror_sagittal(a), mirror_sagittal(b), 0.1)
    if np.linalg.norm(xi[3:]) < np.pi * 10 - 1e-3:  # away from the pi branch cut (dt scales it by 10)
        np.testing.assert_allclose(mirrored, mirror_twist(xi), atol=1e-6)

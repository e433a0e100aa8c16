import numpy as np
import pytest
from hypothesis import given

from praxis_cli.errors import InvalidInputError
from praxis_cli.geometry import SE3, SO3
from tests.geometry.strategies import assert_same_pose, poses, vectors3


@given(poses())
def test_exp_of_log_is_identity(t: SE3) -> None:
    assert_same_pose(SE3.exp(t.log()), t, atol=1e-8)


@given(poses(), poses(), poses())
def test_composition_is_associative(a: SE3, b: SE3, c: SE3) -> None:
    assert_same_pose((a @ b) @ c, a @ (b @ c), atol=1e-9)


@given(poses())
def test_inverse_composes_to_identity(t: SE3) -> None:
    assert_same_pose(t @ t.inverse(), SE3.identity(), atol=1e-12)
    assert_same_pose(t.inverse() @ t, SE3.identity(), atol=1e-12)


@given(poses(), vectors3)
def test_action_on_points_matches_the_homogeneous_matrix(t: SE3, p: np.ndarray) -> None:
    expected = (t.as_matrix() @ np.append(p, 1.0))[:3]
    np.testing.assert_allclose(t @ p, expected, atol=1e-12)
    np.testing.assert_allclose(t @ np.stack([p, p]), np.stack([expected, expected]), atol=1e-12)


@given(poses())
def test_matrix_round_trip(t: SE3) -> None:
    assert_same_pose(SE3.from_matrix(t.as_matrix()), t, atol=1e-12)


@given(poses(), poses())
def test_adjoint_transports_twists(a: SE3, b: SE3) -> None:
    xi = b.log()
    lhs = (a @ SE3.exp(xi) @ a.inverse()).log()
    rhs = a.adjoint() @ xi
    # Equal as group elements (the log may pick another branch only at |w| = pi).
    assert_same_pose(SE3.exp(lhs), SE3.exp(rhs), atol=1e-8)


def test_log_is_stable_near_pi() -> None:
    for eps in (0.0, 1e-10, 1e-6, 1e-3):
        t = SE3(SO3.exp(np.array([0.0, 0.0, np.pi - eps])), np.array([0.3, -0.2, 0.1]))
        assert_same_pose(SE3.exp(t.log()), t, atol=1e-9)


def test_log_is_stable_near_zero() -> None:
    for eps in (0.0, 1e-12, 1e-8, 1e-6, 1e-5):
        xi = np.array([0.1, 0.2, -0.3, eps, -eps, 0.5 * eps])
        np.testing.assert_allclose(SE3.exp(xi).log(), xi, atol=1e-12)


def test_known_screw_motion() -> None:
    # A quarter turn about z while advancing 1 m along z is a helix: the origin ends on the z axis.
    t = SE3.exp(np.array([0.0, 0.0, 1.0, 0.0, 0.0, np.pi / 2]))
    np.testing.assert_allclose(t.translation, [0.0, 0.0, 1.0], atol=1e-12)


def test_non_rigid_matrix_is_rejected() -> None:
    m = np.eye(4)
    m[3, 0] = 1.0
    with pytest.raises(InvalidInputError, match="last row"):
        SE3.from_matrix(m)


def test_nan_translation_is_rejected() -> None:
    with pytest.raises(InvalidInputError, match="non-finite"):
        SE3.from_translation([0.0, float("nan"), 0.0])


def test_translation_is_read_only() -> None:
    t = SE3.from_translation([1.0, 2.0, 3.0])
    with pytest.raises(ValueError):
        t.translation[0] = 0.0


@given(poses(), poses())
def test_composition_and_inverse_are_read_only_and_equal_to_the_checked_constructor(a: SE3, b: SE3) -> None:
    composed = SE3(SO3(a.rotation.matrix @ b.rotation.matrix), a.rotation.matrix @ b.translation + a.translation)
    inverse = SE3(SO3(a.rotation.matrix.T), -(a.rotation.matrix.T @ a.translation))
    for fast, checked in ((a @ b, composed), (a.inverse(), inverse)):
        assert not fast.translation.flags.writeable and not fast.rotation.matrix.flags.writeable
        assert fast.as_matrix().tobytes() == checked.as_matrix().tobytes()

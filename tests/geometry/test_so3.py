import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from praxis_cli.errors import InvalidInputError
from praxis_cli.geometry import SO3
from tests.geometry.strategies import rotations


@given(rotations())
def test_exp_of_log_is_identity(r: SO3) -> None:
    np.testing.assert_allclose(SO3.exp(r.log()).matrix, r.matrix, atol=1e-9)


@given(rotations(), rotations(), rotations())
def test_composition_is_associative(a: SO3, b: SO3, c: SO3) -> None:
    np.testing.assert_allclose(((a @ b) @ c).matrix, (a @ (b @ c)).matrix, atol=1e-12)


@given(rotations())
def test_inverse_composes_to_identity(r: SO3) -> None:
    np.testing.assert_allclose((r @ r.inverse()).matrix, np.eye(3), atol=1e-12)


@given(rotations())
def test_quaternion_round_trip_has_nonnegative_w(r: SO3) -> None:
    q = r.as_quat_wxyz()
    assert q[0] >= 0.0
    assert np.isclose(np.linalg.norm(q), 1.0)
    np.testing.assert_allclose(SO3.from_quat_wxyz(q).matrix, r.matrix, atol=1e-12)


@given(rotations())
def test_rpy_round_trip(r: SO3) -> None:
    rpy = r.as_rpy()
    # Near pitch = +-90 deg roll and yaw are nearly the same axis and the extraction loses ~1e-8 (measured
    # 4e-8 on the worst example hypothesis found); everywhere else the round trip is exact to 1e-15.
    np.testing.assert_allclose(SO3.from_rpy(*rpy).matrix, r.matrix, atol=1e-7)


@pytest.mark.parametrize("eps", [0.0, 1e-12, 1e-9, 1e-7, 1e-5, 1e-3])
@pytest.mark.parametrize("axis", [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, -2.0, 0.5]])
def test_log_is_accurate_near_pi(eps: float, axis: list[float]) -> None:
    k = np.array(axis) / np.linalg.norm(axis)
    omega = (np.pi - eps) * k
    r = SO3.exp(omega)
    np.testing.assert_allclose(SO3.exp(r.log()).matrix, r.matrix, atol=1e-9)
    assert abs(np.linalg.norm(r.log()) - (np.pi - eps)) < 1e-7


@given(st.floats(min_value=0.0, max_value=1e-6))
def test_log_is_accurate_near_zero(angle: float) -> None:
    omega = angle * np.array([0.6, 0.0, 0.8])
    np.testing.assert_allclose(SO3.exp(omega).log(), omega, atol=1e-15)


def test_from_matrix_rejects_a_reflection() -> None:
    with pytest.raises(InvalidInputError, match="not a rotation"):
        SO3.from_matrix(np.diag([1.0, -1.0, 1.0]))


def test_rotation_matrix_is_read_only() -> None:
    r = SO3.identity()
    with pytest.raises(ValueError):
        r.matrix[0, 0] = 2.0


def test_zero_quaternion_is_rejected() -> None:
    with pytest.raises(InvalidInputError, match="zero norm"):
        SO3.from_quat_wxyz([0.0, 0.0, 0.0, 0.0])


@given(rotations(), st.floats(0.01, 0.3))
def test_the_chordal_mean_of_symmetric_turns_is_the_centre(R, angle):
    from praxis_cli.geometry import chordal_mean

    centre = R.as_matrix()
    turns = [centre @ SO3.exp(np.array(v) * angle).as_matrix()
             for v in ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0))]
    mean = chordal_mean(np.stack(turns))
    assert np.allclose(mean, centre, atol=1e-9)
    assert np.allclose(chordal_mean(np.stack([centre] * 3)), centre, atol=1e-12)
    assert np.linalg.det(chordal_mean(np.stack(turns[:1] + [centre]))) == pytest.approx(1.0)


@given(rotations(), st.floats(-np.pi, np.pi), st.floats(0.0, np.pi))
def test_tilt_is_blind_to_a_spin_about_z_and_measures_a_turn_about_x(r: SO3, spin: float, tilt: float) -> None:
    assert r.tilt_to(r @ SO3.from_rpy(0.0, 0.0, spin)) == pytest.approx(0.0, abs=1e-6)
    assert r.tilt_to(r @ SO3.from_rpy(tilt, 0.0, 0.0)) == pytest.approx(tilt, abs=1e-6)


@given(st.one_of(st.floats(min_value=-7.0, max_value=7.0), st.floats(min_value=-1e-7, max_value=1e-7)))
def test_about_z_is_from_rpy_to_the_last_bit(yaw: float) -> None:
    assert SO3.about_z(yaw).matrix.tobytes() == SO3.from_rpy(0.0, 0.0, yaw).matrix.tobytes()


@given(rotations(), rotations())
def test_composition_and_inverse_give_read_only_rotations_equal_to_the_checked_constructor(a: SO3, b: SO3) -> None:
    for fast, checked in ((a @ b, SO3(a.matrix @ b.matrix)), (a.inverse(), SO3(a.matrix.T))):
        assert not fast.matrix.flags.writeable
        assert fast.matrix.tobytes() == checked.matrix.tobytes()

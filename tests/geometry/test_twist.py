import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from praxis_cli.errors import InvalidInputError
from praxis_cli.geometry import SE3, body_twist, body_twists, interpolate, screw_interpolate
from tests.geometry.strategies import assert_same_pose, poses

fractions = st.floats(min_value=0.0, max_value=1.0)


def test_body_twist_is_expressed_in_the_earlier_frame() -> None:
    # The earlier frame is yawed +90 deg; moving 1 m along world +y is moving along its own +x.
    prev = SE3.exp(np.array([0.0, 0.0, 0.0, 0.0, 0.0, np.pi / 2]))
    nxt = SE3.from_rotation_translation(prev.rotation, [0.0, 0.5, 0.0])
    np.testing.assert_allclose(body_twist(prev, nxt, 0.5), [1.0, 0.0, 0.0, 0.0, 0.0, 0.0], atol=1e-12)


def test_body_twist_integrates_back_to_the_next_pose() -> None:
    prev = SE3.exp(np.array([0.1, 0.2, 0.3, 0.3, -0.2, 0.1]))
    nxt = SE3.exp(np.array([0.2, 0.1, 0.35, 0.25, -0.1, 0.3]))
    dt = 1.0 / 15.0
    assert_same_pose(prev @ SE3.exp(body_twist(prev, nxt, dt) * dt), nxt)


def test_body_twist_rejects_non_positive_dt() -> None:
    with pytest.raises(InvalidInputError, match="dt"):
        body_twist(SE3.identity(), SE3.identity(), 0.0)


def test_body_twists_has_one_row_per_interval() -> None:
    traj = [SE3.from_translation([0.1 * i, 0.0, 0.0]) for i in range(5)]
    twists = body_twists(traj, 0.1)
    assert twists.shape == (4, 6)
    np.testing.assert_allclose(twists[:, 0], 1.0)


@pytest.mark.parametrize("interp", [interpolate, screw_interpolate])
@given(a=poses(), b=poses())
def test_interpolation_endpoints(interp, a: SE3, b: SE3) -> None:
    assert_same_pose(interp(a, b, 0.0), a, atol=1e-9)
    assert_same_pose(interp(a, b, 1.0), b, atol=1e-8)


@given(a=poses(), b=poses(), s=fractions)
def test_decoupled_interpolation_has_constant_speed(a: SE3, b: SE3, s: float) -> None:
    mid = interpolate(a, b, s)
    d_pos, d_rot = a.distance_to(b)
    pos_a, rot_a = a.distance_to(mid)
    assert pos_a == pytest.approx(s * d_pos, abs=1e-9)
    if d_rot < np.pi - 1e-6:
        assert rot_a == pytest.approx(s * d_rot, abs=1e-7)


@given(a=poses(), b=poses(), s=fractions)
def test_screw_interpolation_has_constant_body_twist(a: SE3, b: SE3, s: float) -> None:
    xi = (a.inverse() @ b).log()
    step = 0.25 * (1.0 - s)
    here, there = screw_interpolate(a, b, s), screw_interpolate(a, b, s + step)
    np.testing.assert_allclose((here.inverse() @ there).log(), step * xi, atol=1e-7)

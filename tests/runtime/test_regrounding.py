import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from praxis_cli.geometry import SE3, SO3
from praxis_cli.runtime.regrounding import mirror_skill, reground, relative_pose
from tests.skill_builder import build_skill

vec = st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3)


@settings(max_examples=50, deadline=None)
@given(vec, vec, vec, vec)
def test_reground_follows_the_object(wo, po, wm, pm):
    T_o = SE3.from_rotation_translation(SO3.exp(np.array(wo)), po)
    T_a = SE3.from_rpy_xyz((0.1, 0.2, 0.3), (0.4, 0.1, 0.0))
    motion = SE3.from_rotation_translation(SO3.exp(np.array(wm)), pm)
    delta = relative_pose(T_o, T_a)
    T_o_hat = motion @ T_o
    T_a_hat = reground(T_o_hat, delta)
    assert np.allclose((T_o_hat.inverse() @ T_a_hat).as_matrix(), delta.as_matrix(), atol=1e-9)
    assert np.allclose(T_a_hat.as_matrix(), (motion @ T_a).as_matrix(), atol=1e-9)


def test_mirror_twice_is_identity_and_swaps_hands():
    skill = build_skill(n_per_arm=3, seed=1, sides=("right",))
    once = mirror_skill(skill)
    assert not once.arms.right and len(once.arms.left) == 3
    y = once.arms.left[0].T_robot_ee.position_m[1]
    assert y == -skill.arms.right[0].T_robot_ee.position_m[1]
    twice = mirror_skill(once)
    for a, b in zip(twice.arms.right, skill.arms.right, strict=False):
        assert np.allclose(a.T_robot_ee.to_se3().as_matrix(), b.T_robot_ee.to_se3().as_matrix(), atol=1e-9)
        assert np.allclose(a.ik.positions_rad, b.ik.positions_rad) and a.ik.joint_names == b.ik.joint_names

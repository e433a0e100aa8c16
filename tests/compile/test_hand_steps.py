import numpy as np

from praxis_cli.compile.assemble import gap_bridges
from praxis_cli.compile.hand_steps import restore_hand_steps
from tests.skill_builder import build_skill


def _with_motors(kf, value):
    return kf.model_copy(update={"motor_commands": [value] * 6})


def test_a_dropped_keyframe_comes_back_hand_only_between_its_neighbours():
    a, b, c = build_skill(n_per_arm=3, seed=1, sides=("right",)).arms.right
    a, b, c = _with_motors(a, 0), _with_motors(b, 400), _with_motors(c, 800)
    out = restore_hand_steps([a, c], [b], max_step=400)
    assert [k.t_s for k in out] == [a.t_s, b.t_s, c.t_s]
    restored = out[1]
    assert restored.motor_commands == b.motor_commands and restored.verification.repaired
    mid = (a.T_robot_ee.to_se3().translation + c.T_robot_ee.to_se3().translation) / 2
    assert np.allclose(restored.T_robot_ee.to_se3().translation, mid, atol=1e-9)
    T_cup = restored.object_poses["cup"].to_se3()
    assert np.allclose((T_cup @ restored.T_object_ee.to_se3()).as_matrix(), restored.T_robot_ee.to_se3().as_matrix())


def test_nothing_is_restored_when_the_hand_steps_are_small():
    a, b, c = build_skill(n_per_arm=3, seed=1, sides=("right",)).arms.right
    assert restore_hand_steps([a, c], [b], max_step=400) == [a, c]


def test_gaps_with_a_large_motor_jump_get_evenly_spaced_rows():
    rows = np.array([0, 1, 2, 12, 13])
    motors = np.array([[0] * 6, [0] * 6, [0] * 6, [900] * 6, [900] * 6])
    (a, inner), = gap_bridges(rows, motors, 350)
    assert a == 2 and np.all((inner > 2) & (inner < 12))
    assert len(inner) == int(np.ceil(900 / 280)) - 1
    assert gap_bridges(rows, np.zeros((5, 6)), 350) == []

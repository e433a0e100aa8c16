import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from praxis_cli.geometry import SE3, SO3, Side
from praxis_cli.runtime.regrounding import (
    CLOSED_FRACTION,
    CLOSED_SUM,
    HOLD_PERCENTILE,
    align_spin,
    anchors,
    closed_flags,
    closed_sum,
    hold_closure,
    hysteresis,
    mirror_skill,
    reground,
    relative_pose,
)
from praxis_cli.runtime.schedule import build_schedule
from tests.runtime.fakes import task_skill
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


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(-3, 3), min_size=3, max_size=3), st.floats(-np.pi, np.pi), st.floats(-0.3, 0.3))
def test_align_spin_undoes_a_spin_and_keeps_the_axis(rpy, spin, tilt):
    T_ref = SE3.from_rpy_xyz(tuple(rpy), (0.4, -0.1, 0.05))
    spun = T_ref @ SE3.from_rpy_xyz((0.0, 0.0, spin), (0.0, 0.0, 0.0))
    assert align_spin(spun, T_ref).distance_to(T_ref)[1] < 1e-9
    tilted = spun @ SE3.from_rpy_xyz((tilt, 0.0, 0.0), (0.0, 0.0, 0.0))
    out = align_spin(tilted, T_ref)
    z = lambda T: T.rotation.as_matrix()[:, 2]  # noqa: E731
    assert np.allclose(z(out), z(tilted)) and np.allclose(out.translation, tilted.translation)


def test_a_cup_held_still_in_the_air_is_anchored_where_it_was_picked():
    skill = task_skill("pour_water")
    keyframes = list(skill.arms.left)
    table_z = keyframes[0].object_poses["cup"].to_se3().translation[2]
    lifted = 0
    for kf, anchor in zip(keyframes, anchors(keyframes), strict=True):
        if anchor.object != "cup":
            continue
        lifted += kf.object_poses["cup"].to_se3().translation[2] > table_z + 0.02
        assert abs(keyframes[anchor.anchor_index].object_poses["cup"].to_se3().translation[2] - table_z) < 0.005
    assert lifted >= 3  # lifted, waiting while the bottle is picked, meeting, pouring


def _with_sums(keyframes, sums):
    out = []
    for kf, total in zip(keyframes, sums, strict=True):
        m = np.asarray(kf.motor_commands, float)
        out.append(kf.model_copy(update={"motor_commands": [int(v) for v in np.floor(m * total / max(m.sum(), 1))]}))
    return out


def test_a_grip_estimated_firmer_for_a_moment_relaxes_without_letting_go():
    """MediaPipe's right hand on Pour Water's bottle: 5149 units against the arm's 3895 hold, back over 1 s."""
    skill = task_skill("pour_water")
    right = list(skill.arms.right)
    closed = [i for i, kf in enumerate(right) if sum(kf.motor_commands) > 3000]
    peak = closed[len(closed) // 2]
    right[peak] = _with_sums([right[peak]], [5100])[0]
    schedule = build_schedule(skill.model_copy(update={"arms": skill.arms.model_copy(update={"right": right})}))
    k = next(k for k, knot in enumerate(schedule.knots) if knot.keyframes.get(Side.RIGHT) == peak)
    assert schedule.hold_units[Side.RIGHT] < 4000 and schedule.hand_closed_after(Side.RIGHT, k)
    opens = [k for k in range(1, len(schedule.knots))
             if schedule.hand_closed_after(Side.RIGHT, k - 1) and not schedule.hand_closed_after(Side.RIGHT, k)]
    assert [schedule.knots[k].step for k in opens] == ["place bottle"]  # it lets go once, where it did


def test_the_hold_closure_is_the_upper_quartile_of_the_arms_closures():
    left = list(task_skill("pour_water").arms.left)
    sums = [sum(kf.motor_commands) for kf in left]
    assert hold_closure(left) == np.percentile(sums, HOLD_PERCENTILE)
    assert closed_sum(left) == max(CLOSED_SUM, CLOSED_FRACTION * hold_closure(left)) and hold_closure([]) == 0.0


def test_a_hand_closes_at_half_its_hold_and_opens_below_the_floor():
    """Hand Over's left, 1782 both as MediaPipe's pre-shape before the cup and as the recorded track's hand
    still holding the cup on the tray as it opens (3889 -> 2731 -> 1782 -> 418)."""
    sums = [500, 1782, 2675, 3900, 3900, 3889, 2731, 1782, 418]
    assert hysteresis(sums, 1950) == [False, False, True, True, True, True, True, True, False]
    assert hysteresis([1400, 1600, 1400], 1500) == [False, True, False]
    left = _with_sums(list(task_skill("hand_over").arms.left)[:9], sums)
    assert closed_flags(left) == hysteresis(sums, closed_sum(left)) and closed_sum(left) > 1782

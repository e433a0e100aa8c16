"""The human-to-Revo2 grasp mapping (runtime/grasp_mapping.py) and the grasp's hand feed-forward."""

import numpy as np
import pytest

from praxis_cli.geometry import SE3, Side
from praxis_cli.runtime.clearance import PALM_CENTRE_EE, object_bounds
from praxis_cli.runtime.grasp_mapping import (
    RIM_MARGIN_M,
    THUMB_OPPOSITION_UNITS,
    _axis_point,
    _open_hand_clear,
    _rolled,
    grasp_episode,
    grasp_feedforward,
    is_wrap,
    mapped_target,
    releasing,
    unrolled,
    upright_roll,
)
from praxis_cli.runtime.schedule import build_schedule
from praxis_cli.tasks import get_task
from tests.runtime.fakes import task_skill


def test_a_wrap_is_five_fingers_closed_alike_with_the_thumb_turned_in():
    assert is_wrap([508, 667, 681, 681, 681, 681])  # POWER around the cup
    assert not is_wrap([593, 611, 557, 248, 186, 186])  # PINCH: ring and pinky barely closed
    assert not is_wrap([200, 220, 700, 700, 700, 700])  # HOOK: thumb beside the fingers
    assert not is_wrap([85, 56, 62, 62, 62, 62])  # open


def test_the_episode_runs_from_the_approach_to_the_closure():
    right = list(task_skill("hand_over").arms.right)  # 2 pre-grasp, 3 arrives open, 4 waits, 5 closes, 6 lifts
    assert [grasp_episode(right, i) for i in range(8)] == [None, None, None, 5, 5, 5, None, None]


@pytest.mark.parametrize("i, moved", [(2, False), (3, True), (5, True), (6, False)])
def test_only_the_wrap_episode_moves_back_along_the_fingers_and_off_the_palm(i, moved):
    right = list(task_skill("hand_over").arms.right)
    T = right[i].T_robot_ee.to_se3()
    out = mapped_target(T, right, i, 0.04, 0.01)
    offset = (T.inverse() @ out).translation
    assert offset == pytest.approx([-0.04, 0.0, -0.01] if moved else [0.0, 0.0, 0.0], abs=1e-12)
    assert np.allclose(out.rotation.as_matrix(), T.rotation.as_matrix())
    assert mapped_target(T, right, i, 0.0, 0.0).as_matrix() == pytest.approx(T.as_matrix())


def test_a_grasping_hand_opens_its_fingers_and_opposes_its_thumb_until_it_closes():
    pregrasp = np.array([169, 334, 186, 186, 186, 186])
    assert grasp_feedforward(pregrasp, in_grasp=False).tolist() == pregrasp.tolist()  # shaped away from objects
    assert grasp_feedforward(pregrasp, in_grasp=True).tolist() == [0, THUMB_OPPOSITION_UNITS, 0, 0, 0, 0]
    closed = np.array([508, 667, 681, 681, 681, 681])
    assert grasp_feedforward(closed, in_grasp=True).tolist() == [508, THUMB_OPPOSITION_UNITS, 681, 681, 681, 681]
    assert grasp_feedforward(closed, in_grasp=False)[1] == THUMB_OPPOSITION_UNITS  # a held grasp keeps it


def test_a_releasing_hand_holds_its_thumb_rotation_until_the_next_knot():
    """The knot that opens the hand opens the fingers and the thumb's flexion, not its rotation."""
    opened = np.array([85, 56, 62, 62, 62, 62])
    assert grasp_feedforward(opened, in_grasp=False, thumb_hold=679.0).tolist() == [85, 679, 62, 62, 62, 62]
    assert grasp_feedforward(opened, in_grasp=False).tolist() == opened.tolist()


def test_each_hand_releases_once_in_its_place_step():
    schedule = build_schedule(task_skill("pour_water"))
    for side, step in ((Side.RIGHT, "place bottle"), (Side.LEFT, "place cup")):
        knots = [k for k in range(len(schedule.knots)) if releasing(schedule, side, k)]
        assert [schedule.knots[k].step for k in knots] == [step]


def _mapped_side_grasp(task_name: str, obj: str, grasp: str):  # noqa: ANN202
    task = get_task(task_name)
    T_object = task.default_layout()[obj]
    T = T_object @ task.object(obj).grasp(grasp) @ SE3.from_translation((-0.04, 0.0, -0.02))
    return T, T_object, object_bounds(task)[obj]


def test_a_tilted_palm_over_the_tall_bottle_is_rolled_until_the_hand_clears_it():
    T, T_bottle, bounds = _mapped_side_grasp("pour_water", "bottle", "side_right")
    assert not _open_hand_clear(T, T_bottle, bounds)  # the 45 deg palm cuts into the bottle above the grasp
    U = unrolled(T, T_bottle, bounds)
    assert _open_hand_clear(U, T_bottle, bounds) and 0.0 < np.rad2deg(T.rotation.angle_to(U.rotation)) <= 45.0
    assert np.allclose(U.rotation.as_matrix()[:, 0], T.rotation.as_matrix()[:, 0])  # fingers still point forward
    axis, c = T_bottle.rotation.as_matrix()[:, 2], _axis_point(T, T_bottle)
    along = float(axis @ (U.translation - _rolled(T, upright_roll(T, T_bottle), c).translation))
    palm = lambda P: P @ PALM_CENTRE_EE  # noqa: E731  the roll keeps the palm's distance from the axis point
    assert np.linalg.norm(palm(U) - along * axis - c) == pytest.approx(np.linalg.norm(palm(T) - c))


def test_a_rolled_wrap_goes_back_up_the_axis_to_its_demonstrated_height_below_the_rim():
    """A wrap over the rim comes down the cup as it rolls upright; it goes back up to its demonstrated height, at
    most RIM_MARGIN_M below the rim, and never down (Hand Over's MediaPipe left wrap held the cup 5-8 cm up)."""
    T, T_cup, bounds = _mapped_side_grasp("hand_over", "cup", "side_left")
    axis, o, top = T_cup.rotation.as_matrix()[:, 2], T_cup.translation, bounds.z_max_m - RIM_MARGIN_M
    height = lambda P: float(axis @ (P.translation - o))  # noqa: E731
    seen_capped = False
    for drop in np.arange(0.0, 0.08, 0.01):  # the scripted wrap (15.5 cm up) moved down the cup
        low = SE3.from_translation(-drop * axis) @ T
        plain = _rolled(low, upright_roll(low, T_cup), _axis_point(low, T_cup))
        assert not _open_hand_clear(low, T_cup, bounds) and height(plain) < height(low)
        assert height(unrolled(low, T_cup, bounds)) == pytest.approx(max(height(plain), min(height(low), top)))
        seen_capped |= height(plain) < top < height(low)
    assert seen_capped


@pytest.mark.parametrize("rpy_deg", [(-8, 0, 0), (-4, 0, 0), (0, 0, 0), (4, 0, 0), (8, 0, 0), (0, -4, 0), (0, 4, 0),
                                     (0, 0, -4), (0, 0, 4)])
def test_a_wrap_over_the_rim_is_rolled_to_the_upright_palm(rpy_deg):
    """Hand Over's left wrap, rolled 60 deg over the rim, turned a few degrees (MediaPipe's fingers were 6 deg
    off square to the cup's axis). Rolled only as far as the open hand first cleared the cup, the palm stayed
    10-25 deg over the rim, and in simulation the Revo2 fingers closed on the rim and lost the cup."""
    T, T_cup, bounds = _mapped_side_grasp("hand_over", "cup", "side_left")
    T = T @ SE3.from_rpy_xyz(tuple(np.deg2rad(rpy_deg)), (0.0, 0.0, 0.0))
    assert not _open_hand_clear(T, T_cup, bounds)
    U = unrolled(T, T_cup, bounds)
    axis, normal = T_cup.rotation.as_matrix()[:, 2], U.rotation.as_matrix()[:, 2]
    assert abs(float(normal @ axis)) < 1e-9 and _open_hand_clear(U, T_cup, bounds)
    assert np.allclose(U.rotation.as_matrix()[:, 0], T.rotation.as_matrix()[:, 0])
    assert abs(upright_roll(T, T_cup)) == pytest.approx(T.rotation.angle_to(U.rotation))


def test_a_grasp_from_above_has_no_upright_roll():
    T_cup = SE3.from_translation((0.4, 0.0, 0.8))
    T = T_cup @ SE3.from_rpy_xyz((0.0, np.pi / 2, 0.0), (0.0, 0.0, 0.2))  # fingers down the axis
    assert upright_roll(T, T_cup) is None


def test_a_cup_wrap_that_clears_stays_as_mapped():
    T, T_cup, bounds = _mapped_side_grasp("pour_water", "cup", "side_left")
    assert unrolled(T, T_cup, bounds) is T


def test_a_hand_opening_over_several_keyframes_opens_where_it_began():
    """A compiled release has partly open keyframes before the open one (motor sums 3889 -> 2731 -> 1782)."""
    from praxis_cli.runtime.grasp_mapping import opening_start

    left = list(task_skill("hand_over").arms.left)
    closed = next(i for i in range(1, len(left)) if sum(left[i].motor_commands) >= 1500
                  and sum(left[i + 1].motor_commands) < 1500)  # the place: closed, then open at the same pose
    assert [i for i in range(len(left)) if opening_start(left, i) is not None] == []  # scripted: opens at once
    full = np.array(left[closed].motor_commands, dtype=float)
    partly = [left[closed].model_copy(update={"t_s": left[closed].t_s + 0.1 * (n + 1),
                                              "motor_commands": [int(v) for v in full * share]})
              for n, share in enumerate((0.7, 0.45))]
    keyframes = left[: closed + 1] + partly + left[closed + 1 :]
    assert [opening_start(keyframes, closed + n) for n in (1, 2)] == [closed, closed]
    assert opening_start(keyframes, closed + 3) is None  # open: the release, handled as a release
    assert opening_start(keyframes, closed) is None

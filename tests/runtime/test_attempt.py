import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from praxis_cli.geometry import SE3, Side
from praxis_cli.runtime.attempt import (
    FALLEN_RAD,
    HOLD_TILT_RAD,
    HOLD_TOLERANCE_M,
    AttemptState,
    fallen_objects,
    holds_intact,
    step_start,
)
from praxis_cli.runtime.schedule import build_schedule
from tests.runtime.fakes import task_skill


@pytest.fixture(scope="module")
def schedule():
    return build_schedule(task_skill("pour_water"))


def test_step_start_is_the_first_knot_of_the_same_step(schedule):
    for k, knot in enumerate(schedule.knots):
        first = step_start(schedule, k)
        assert first <= k and schedule.knots[first].step == knot.step
        assert first == 0 or schedule.knots[first - 1].step != knot.step


def _first_knot(schedule, step):
    return next(k for k, knot in enumerate(schedule.knots) if knot.step == step)


def test_a_step_restart_keeps_the_holds_of_closed_hands_and_earlier_targets(schedule):
    k = _first_knot(schedule, "pick bottle")
    assert schedule.hand_closed_after(Side.LEFT, k - 1) and not schedule.hand_closed_after(Side.RIGHT, k - 1)
    hold = ("cup", SE3.from_translation((0.08, -0.02, 0.10)))
    late = len(schedule.keyframes[Side.RIGHT]) - 1
    state = AttemptState(in_hand={Side.LEFT: hold, Side.RIGHT: ("bottle", SE3.identity())},
                         solved={Side.LEFT: {0: np.zeros(7)}, Side.RIGHT: {0: np.zeros(7), late: np.ones(7)}},
                         grounded={(Side.LEFT, 0): SE3.identity(), (Side.RIGHT, late): SE3.identity()})
    resumed = state.resumed(schedule, k)
    assert resumed.in_hand == {Side.LEFT: hold}
    assert set(resumed.solved[Side.RIGHT]) == {0} and set(resumed.grounded) == {(Side.LEFT, 0)}
    assert not state.resumed(schedule, 0).in_hand


def test_holds_intact_checks_the_held_object_is_where_the_grasp_puts_it(schedule):
    k = _first_knot(schedule, "pick bottle")
    T_ee = {Side.LEFT: SE3.from_translation((0.3, 0.2, 0.1)), Side.RIGHT: SE3.identity()}
    T_ee_cup = SE3.from_translation((0.08, -0.02, 0.10))
    state = AttemptState(in_hand={Side.LEFT: ("cup", T_ee_cup)})
    where = T_ee[Side.LEFT] @ T_ee_cup
    assert holds_intact(state, schedule, k, T_ee, {"cup": where})
    dropped = SE3.from_translation(where.translation + (0.0, 0.0, -2 * HOLD_TOLERANCE_M))
    assert not holds_intact(state, schedule, k, T_ee, {"cup": dropped})
    tipped = where @ SE3.from_rpy_xyz((0.0, 1.2 * HOLD_TILT_RAD, 0.0), (0.0, 0.0, 0.0))
    assert not holds_intact(state, schedule, k, T_ee, {"cup": tipped})
    assert not holds_intact(AttemptState(), schedule, k, T_ee, {"cup": where})  # the hand never held it
    assert holds_intact(AttemptState(), schedule, 0, T_ee, {})  # nothing is held at the first knot


@given(spin=st.floats(-np.pi, np.pi), tilt=st.floats(0.0, np.pi))
def test_an_object_has_fallen_when_its_axis_turned_past_the_bound_whatever_its_spin(spin, tilt):
    first = {"cup": SE3.from_rpy_xyz((0.0, 0.0, 0.3), (0.4, -0.2, 0.05))}
    now = first["cup"] @ SE3.from_rpy_xyz((0.0, 0.0, spin), (0.0, 0.0, 0.0)) @ SE3.from_rpy_xyz((tilt, 0.0, 0.0),
                                                                                                 (0.1, 0.0, 0.0))
    assume(abs(tilt - FALLEN_RAD) > 1e-6)
    fallen = fallen_objects(first, {"cup": now, "unknown": SE3.identity()})
    assert set(fallen) == ({"cup"} if tilt > FALLEN_RAD else set())
    if fallen:
        assert fallen["cup"] == pytest.approx(tilt, abs=1e-6)

import math

import numpy as np
import pytest

from praxis_cli.geometry import SE3
from praxis_cli.runtime.navigation import (
    NavigationView,
    NavKind,
    StoppingRegion,
    TargetSeekingPlanner,
    parse_action,
    snap,
    velocity_plan,
)


@pytest.mark.parametrize(
    "text,kind,amount,steps",
    [
        ("The next action is move forward 75 cm.", NavKind.FORWARD, 75, 3),
        ("The next action is move forward 60 cm.", NavKind.FORWARD, 50, 2),
        ("The next action is move forward 100 cm.", NavKind.FORWARD, 100, 4),  # multiples of 25 are kept
        ("The next action is move forward 0 cm.", NavKind.FORWARD, 0, 1),
        ("The next action is move forward.", NavKind.FORWARD, 25, 1),
        ("The next action is Move Forward 75 CM.", NavKind.FORWARD, 25, 1),  # amount regex is case-sensitive
        ("The next action is turn left 30 degrees.", NavKind.TURN_LEFT, 30, 2),
        ("The next action is turn right 40 degree.", NavKind.TURN_RIGHT, 45, 3),
        ("The next action is move left 50 cm.", NavKind.LEFT, 50, 2),
        ("stop", NavKind.STOP, 0, 0),
        ("The next action is move forward 25 cm, then stop.", NavKind.STOP, 0, 0),  # stop is checked first
        ("dance", NavKind.UNKNOWN, 0, 1),
    ],
)
def test_parse_matches_navila_evaluation(text, kind, amount, steps):
    a = parse_action(text)
    assert (a.kind, a.amount, a.steps) == (kind, amount, steps)


def test_snap_ties_go_to_the_smaller():
    assert snap(37, 25) == 25 and snap(38, 25) == 50 and snap(22, 15) == 15 and snap(90, 15) == 90


def test_velocity_mapping_is_navila_bench():
    assert velocity_plan(parse_action("The next action is move forward 75 cm.")).__dict__ == {
        "vx": 0.5,
        "vy": 0.0,
        "yaw_rate": 0.0,
        "duration_s": 1.5,
    }
    turn = velocity_plan(parse_action("The next action is turn right 15 degrees."))
    assert turn.yaw_rate == pytest.approx(-math.pi / 6) and turn.duration_s == 0.5
    unknown = velocity_plan(parse_action("hmm"))
    assert (unknown.vx, unknown.duration_s) == (0.5, 0.5)
    assert velocity_plan(parse_action("stop")).duration_s == 0.0


def test_planner_turns_then_walks_then_stops():
    p = TargetSeekingPlanner(StoppingRegion())
    view = lambda xy: NavigationView(0.0, np.array([*xy, 0.0]), SE3.identity())  # noqa: E731
    assert "turn left" in p.next_action(view((1.0, 2.0)))
    assert "move forward 75 cm" in p.next_action(view((3.0, 0.0)))
    assert p.next_action(view((0.45, 0.0))) == "stop"
    assert "move right" in p.next_action(view((0.5, -0.3)))
    assert "turn" in p.next_action(NavigationView(0.0, None, SE3.identity()))
    # started turned away: the table is beside the robot, not too close in front of it
    assert "turn left" in p.next_action(view((0.1, 5.0))) and "turn right" in p.next_action(view((0.62, -4.0)))


@pytest.mark.parametrize("x", np.linspace(0.62, 3.0, 40))
def test_planner_never_steps_closer_than_the_near_limit(x):
    region = StoppingRegion()
    action = parse_action(TargetSeekingPlanner(region).next_action(NavigationView(0.0, np.array([x, 0.0, 0.0]),
                                                                                  SE3.identity())))
    if action.kind.value == "stop":
        assert x <= region.x_near_m + 0.25  # one step would have gone too near
    else:
        assert action.kind.value == "move forward" and x - action.amount / 100.0 >= region.x_near_m - 1e-9

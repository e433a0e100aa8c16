"""Empty-hand transits: the routes over a target keep clear of the objects, as far as their own ends allow."""

import numpy as np

from praxis_cli.geometry import SE3, Side
from praxis_cli.kinematics import ArmKinematics, IKOptions
from praxis_cli.runtime.clearance import ObjectBounds, hand_clearance
from praxis_cli.runtime.vias import RISE_SLACK_M, TRANSIT_CLEARANCE_M, WAIT_LIFTS_M, ViaPlanner

_DOWN = SE3.from_rpy_xyz((np.pi, 0.0, 0.0), (0.0, 0.0, 0.0)).rotation  # palm down, fingers along robot x


def _posture(kin: ArmKinematics, xyz: tuple[float, float, float]) -> np.ndarray:
    result = kin.solve_ik(SE3(_DOWN, np.array(xyz)), "left", None, IKOptions())
    assert result.success
    return np.array(result.q)


def _scene(kin: ArmKinematics) -> tuple[np.ndarray, np.ndarray, dict[str, tuple[SE3, ObjectBounds]]]:
    """The left hand beside a tray, its next target 30 cm to its right, a cup in between."""
    q_now, q_target = _posture(kin, (0.30, 0.30, 0.12)), _posture(kin, (0.30, 0.0, 0.12))
    mid = kin.forward(0.5 * (q_now + q_target), "left").translation
    objects = {"cup": (SE3.from_translation((mid[0] + 0.08, mid[1], 0.0)), ObjectBounds(0.025, 0.0, 0.14)),
               "tray": (SE3.from_translation((0.30, 0.30, 0.0)), ObjectBounds(0.10, 0.0, 0.13))}
    return q_now, q_target, objects


def test_a_move_through_an_object_is_routed_over_its_target_and_the_route_keeps_clear():
    """The direct move passes through the cup; the route found keeps the transit clearance from it."""
    kin = ArmKinematics()
    planner = ViaPlanner(kin, IKOptions())
    q_now, q_target, objects = _scene(kin)
    cup = {"cup": objects["cup"]}
    route, clearance, name = planner.transit(Side.LEFT, q_now, q_target, cup, 0.0)
    assert name == "cup" and clearance < 0.0 and route is not None
    assert planner._route_clearance(Side.LEFT, (q_now, *route, q_target), cup, 0.0) >= TRANSIT_CLEARANCE_M
    assert hand_clearance(kin.forward(route[0], "left"), cup, "left")[0] >= TRANSIT_CLEARANCE_M


def test_a_clear_move_is_not_routed():
    kin = ArmKinematics()
    q_now, q_target, objects = _scene(kin)
    far = {n: (SE3.from_translation((2.0, 0.0, 0.0)) @ T, b) for n, (T, b) in objects.items()}
    route, clearance, name = ViaPlanner(kin, IKOptions()).transit(Side.LEFT, q_now, q_target, far, 0.0)
    assert route is None and name == "" and clearance > 1.0


def test_a_hand_starting_beside_an_object_rises_straight_out_then_passes_over():
    """Fingertips 5 mm from a cup, the next target over it: no leg can keep the transit clearance from the start,
    so the hand rises vertically, never nearer the cup than it started, and the legs after the rise keep it."""
    kin = ArmKinematics()
    planner = ViaPlanner(kin, IKOptions())
    cup = {"cup": (SE3.from_translation((0.42, 0.20, 0.0)), ObjectBounds(0.025, 0.0, 0.14))}
    q_now, q_target = _posture(kin, (0.233, 0.20, 0.10)), _posture(kin, (0.30, 0.20, 0.20))
    at_start = hand_clearance(kin.forward(q_now, "left"), cup, "left")[0]
    assert 0.0 < at_start < 0.01
    route, clearance, name = planner.transit(Side.LEFT, q_now, q_target, cup, 0.0)
    assert name == "cup" and clearance < 0.0 and route is not None
    rise = route[0]
    assert rise.ndim == 2 and np.allclose(rise[0], q_now)
    T0 = kin.forward(q_now, "left")
    for q in rise[1:]:
        T = kin.forward(q, "left")
        assert np.allclose(T.translation[:2], T0.translation[:2], atol=1e-3)
        assert T.rotation.angle_to(T0.rotation) < 0.01
        assert hand_clearance(T, cup, "left")[0] >= at_start - RISE_SLACK_M
    assert kin.forward(rise[-1], "left").translation[2] > T0.translation[2] + 0.05
    need = min(TRANSIT_CLEARANCE_M, hand_clearance(kin.forward(q_target, "left"), cup, "left")[0] - 1e-3)
    assert planner._route_clearance(Side.LEFT, (rise[-1], *route[1:], q_target), cup, 0.0) >= need


def test_a_waiting_hand_beside_an_object_is_raised_clear_and_a_clear_one_is_left():
    kin = ArmKinematics()
    planner = ViaPlanner(kin, IKOptions())
    cup = {"cup": (SE3.from_translation((0.42, 0.20, 0.0)), ObjectBounds(0.025, 0.0, 0.14))}
    q_beside = _posture(kin, (0.233, 0.20, 0.10))  # fingertips 5 mm from the cup
    raised = planner.clear_of(Side.LEFT, q_beside, cup, 0.0)
    assert raised is not None
    T0, T1 = kin.forward(q_beside, "left"), kin.forward(raised, "left")
    assert hand_clearance(T1, cup, "left")[0] >= TRANSIT_CLEARANCE_M
    assert np.allclose(T1.translation[:2], T0.translation[:2], atol=2e-3) and T1.translation[2] > T0.translation[2]
    assert T1.translation[2] - T0.translation[2] <= max(WAIT_LIFTS_M) + 2e-3
    q_far = _posture(kin, (0.25, 0.20, 0.30))
    assert planner.clear_of(Side.LEFT, q_far, cup, 0.0) is None

"""Empty-hand transits: the routes over a target keep clear of the objects, as far as their own ends allow."""

import numpy as np

from praxis_cli.geometry import SE3, Side
from praxis_cli.kinematics import ArmKinematics, IKOptions
from praxis_cli.runtime.clearance import ObjectBounds, hand_clearance
from praxis_cli.runtime.vias import TRANSIT_CLEARANCE_M, ViaPlanner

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

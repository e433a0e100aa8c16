"""Empty-hand transits: the routes over a target keep clear of the objects, as far as their own ends allow."""

import numpy as np
import pytest

from praxis_cli.geometry import SE3, Side
from praxis_cli.kinematics import ArmKinematics, IKOptions
from praxis_cli.runtime import vias
from praxis_cli.runtime.clearance import ObjectBounds, hand_clearance
from praxis_cli.runtime.vias import (
    RISE_SLACK_M,
    RISE_STEP_M,
    SLIDE_OUT_M,
    TRANSIT_CLEARANCE_M,
    WAIT_LIFTS_M,
    WITHDRAW_M,
    ViaPlanner,
    _away,
    _withdrawals,
)

_DOWN = SE3.from_rpy_xyz((np.pi, 0.0, 0.0), (0.0, 0.0, 0.0)).rotation  # palm down, fingers along robot x


def _posture(kin: ArmKinematics, xyz: tuple[float, float, float]) -> np.ndarray:
    return _solved(kin, SE3(_DOWN, np.array(xyz)))


def _solved(kin: ArmKinematics, T: SE3) -> np.ndarray:
    result = kin.solve_ik(T, "left", None, IKOptions())
    assert result.success
    return np.array(result.q)


def _wrap_scene(kin: ArmKinematics) -> tuple[np.ndarray, np.ndarray, dict[str, tuple[SE3, ObjectBounds]]]:
    """The scripted Pour Water release: the left palm faces down and in (normal (0, -.64, -.77)), 22 mm inside the
    cup it wrapped by the clearance model; its next target 15 cm up and away."""
    rotation = SE3.from_rpy_xyz((np.radians(140.0), 0.0, 0.0), (0.0, 0.0, 0.0)).rotation
    p = np.array((0.30, 0.22, 0.08))
    cup = {"cup": (SE3.from_translation(p + (0.045, -0.030, -0.069)), ObjectBounds(0.0337, 0.0, 0.08))}
    q_now, q_target = (_solved(kin, SE3(rotation, xyz)) for xyz in (p, p + (0.0, 0.065, 0.136)))
    return q_now, q_target, cup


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


def test_a_hand_opened_round_a_cup_backs_out_level_then_rises():
    """The scripted Pour Water release: the palm faces down and in, toward the cup it wrapped, 22 mm inside it by
    the clearance model. The exit first backs out level, against the palm normal's horizontal part, by the first
    of ``SLIDE_OUT_M`` that ends clear of the cup, then rises vertically, never nearer than it started, the
    hand's rotation kept."""
    kin = ArmKinematics()
    planner = ViaPlanner(kin, IKOptions())
    q_now, q_target, cup = _wrap_scene(kin)
    T0 = kin.forward(q_now, "left")
    at_start = hand_clearance(T0, cup, "left")[0]
    assert at_start < TRANSIT_CLEARANCE_M
    route, _, name = planner.transit(Side.LEFT, q_now, q_target, cup, 0.0)
    assert name == "cup" and route is not None and route[0].ndim == 2
    moves = [kin.forward(q, "left").translation - T0.translation for q in route[0]]
    clear = [hand_clearance(SE3.from_translation(b) @ T0, cup, "left")[0] >= 0.0
             for b in _withdrawals(T0, SLIDE_OUT_M)[:-1]]
    back = SLIDE_OUT_M[clear.index(True)]
    out = int(np.ceil(back / RISE_STEP_M))
    for j in range(1, out + 1):  # level, away from where the palm faces (+y here) ...
        assert np.allclose(moves[j], (0.0, back * j / out, 0.0), atol=1e-3)
    for m in moves[out + 1:]:  # ... then straight up
        assert np.allclose(m[:2], moves[out][:2], atol=1e-3) and m[2] > 0.0
    assert np.linalg.norm(moves[-1][:2]) >= 0.02  # it left the cup sideways, not only up
    for q in route[0][1:]:
        T = kin.forward(q, "left")
        assert T.rotation.angle_to(T0.rotation) < 0.01
        assert hand_clearance(T, cup, "left")[0] >= at_start - RISE_SLACK_M


def test_a_palm_facing_down_rises_without_withdrawal():
    kin = ArmKinematics()
    assert [b.tolist() for b in _withdrawals(kin.forward(_posture(kin, (0.3, 0.2, 0.1)), "left"))] == [[0.0] * 3]


def test_an_exit_that_cannot_keep_the_clearance_is_taken_only_if_it_beats_the_straight_move(monkeypatch):
    """No exit's later legs keep the transit clearance: the best is taken if it is at most ``RISE_SLACK_M`` inside
    the objects and keeps more than the straight joint-space segment does, else the hand goes straight (no
    route)."""
    kin = ArmKinematics()
    planner = ViaPlanner(kin, IKOptions())
    q_now, q_target, cup = _wrap_scene(kin)
    for direct in (0.01, -0.02):  # the straight segment's clearance [m]
        monkeypatch.setattr(vias, "segment_clearance", lambda *args, direct=direct, **kw: (direct, "cup"))
        for legs, taken in ((max(direct, -RISE_SLACK_M) + 0.002, True), (direct - 0.005, False),
                            (-RISE_SLACK_M - 0.003, False)):
            monkeypatch.setattr(planner, "_route_clearance", lambda *args, legs=legs: legs)
            route = planner.transit(Side.LEFT, q_now, q_target, cup, 0.0)[0]
            assert (route is not None and route[0].ndim == 2) == taken, (direct, legs)


def test_a_hand_inside_an_object_slides_out_level_until_clear_before_it_rises():
    """Hand Over layout 30: the giving hand's thumb, opposed along the palm normal, lay between the cup and the
    taking hand; 3 cm back it was still inside the cup by the clearance model and the rise lifted the cup out
    of the other hand. A hand that starts inside an object now backs out level by the first of
    ``SLIDE_OUT_M`` that ends clear (in this scene 3 cm ends inside: the old exit's), then rises."""
    kin = ArmKinematics()
    planner = ViaPlanner(kin, IKOptions())
    palm_minus_y = SE3.from_rpy_xyz((np.radians(90.0), 0.0, 0.0), (0.0, 0.0, 0.0)).rotation
    T0 = SE3(palm_minus_y, np.array((0.30, 0.25, 0.10)))
    axis = T0 @ np.array((0.075, 0.0, 0.07))  # beside the opposed thumb, in front of the palm
    cup = {"cup": (SE3.from_translation((axis[0], axis[1], 0.05)), ObjectBounds(0.0337, 0.0, 0.10))}
    back = [hand_clearance(SE3.from_translation((0.0, d, 0.0)) @ T0, cup, "left", 1000.0)[0] for d in SLIDE_OUT_M]
    first_clear = next(j for j, c in enumerate(back) if c >= 0.0)
    assert first_clear >= 1
    q_now = _solved(kin, T0)
    q_target = _solved(kin, SE3(palm_minus_y, T0.translation + (0.0, 0.12, 0.15)))
    route, _, name = planner.transit(Side.LEFT, q_now, q_target, cup, 1000.0)
    assert name == "cup" and route is not None and route[0].ndim == 2
    moves = [kin.forward(q, "left").translation - T0.translation for q in route[0]]
    level = [m for m in moves if abs(m[2]) < 1e-3]
    assert abs(level[-1][1] - SLIDE_OUT_M[first_clear]) < 1e-3 and all(abs(m[0]) < 1e-3 for m in level)
    assert hand_clearance(kin.forward(route[0][len(level) - 1], "left"), cup, "left", 1000.0)[0] >= 0.0
    assert all(m[2] > 0.0 for m in moves[len(level):])  # then straight up


def _thumb_beside_cup(kin: ArmKinematics) -> tuple[SE3, dict[str, tuple[SE3, ObjectBounds]]]:
    """The left palm facing -y, its thumb opposed, a cup in front of the palm toward the fingertips."""
    palm_minus_y = SE3.from_rpy_xyz((np.radians(90.0), 0.0, 0.0), (0.0, 0.0, 0.0)).rotation
    T0 = SE3(palm_minus_y, np.array((0.30, 0.25, 0.10)))
    axis = T0 @ np.array((0.075, 0.0, 0.07))
    return T0, {"cup": (SE3.from_translation((axis[0], axis[1], 0.05)), ObjectBounds(0.0337, 0.0, 0.10))}


def test_the_away_withdrawals_lead_level_and_straight_from_the_nearest_axis():
    kin = ArmKinematics()
    T0, cup = _thumb_beside_cup(kin)
    backs = _away(T0, cup, Side.LEFT, 1000.0)
    radial = T0.translation[:2] - cup["cup"][0].translation[:2]
    assert [float(np.linalg.norm(b)) for b in backs] == pytest.approx(list(SLIDE_OUT_M))
    for b in backs:
        assert b[2] == 0.0 and abs(b[0] * radial[1] - b[1] * radial[0]) < 1e-9 and b[:2] @ radial > 0.0
    over = {"cup": (SE3.from_translation((*T0.translation[:2], 0.0)), ObjectBounds(0.03, 0.0, 0.05))}
    assert _away(T0, over, Side.LEFT, 1000.0) == [] and _away(T0, {}, Side.LEFT, 1000.0) == []


def test_where_no_exit_keeps_the_clearance_the_one_whose_rise_keeps_most_is_taken(monkeypatch):
    """Hand Over layout 11: every exit's later legs kept 25-27 mm against the 30 mm needed, and the first of the
    tied ones, 3 cm back against the palm normal, rose with the opposed thumb on the cup and lifted it out of
    the other hand. The exit taken is the one whose rise keeps most (its legs being alike); in this scene the
    rise after 3 cm back starts inside the cup by the model."""
    kin = ArmKinematics()
    planner = ViaPlanner(kin, IKOptions())
    T0, cup = _thumb_beside_cup(kin)
    assert hand_clearance(SE3.from_translation((0.0, 0.03, 0.0)) @ T0, cup, "left", 1000.0)[0] < 0.0
    q_now = _solved(kin, T0)
    q_target = _solved(kin, SE3(T0.rotation, T0.translation + (0.0, 0.12, 0.15)))
    monkeypatch.setattr(vias, "segment_clearance", lambda *args, **kw: (-0.02, "cup"))
    monkeypatch.setattr(planner, "_route_clearance", lambda *args: 0.027)
    route, _, name = planner.transit(Side.LEFT, q_now, q_target, cup, 1000.0)
    assert name == "cup" and route is not None and route[0].ndim == 2
    moves = [kin.forward(q, "left").translation - T0.translation for q in route[0]]
    level = next(j for j, m in enumerate(moves) if m[2] > 1e-3) - 1  # the last posture of the withdrawal
    rise = min(hand_clearance(kin.forward(q, "left"), cup, "left", 1000.0)[0] for q in route[0][level:])
    starts = [hand_clearance(SE3.from_translation(b) @ T0, cup, "left", 1000.0)[0]
              for b in _withdrawals(T0, WITHDRAW_M) + _away(T0, cup, Side.LEFT, 1000.0)]
    assert rise >= min(0.027, max(starts)) - 2e-3 and rise > 0.01


def test_a_hand_done_with_the_objects_waits_raised_clear_else_where_it_is(monkeypatch):
    """Pour Water layout 8: the right's demonstrated waiting pose was 4 mm from the bottle it had put down, no
    raised posture reached, and the straight move there knocked the bottle over. A hand done with the objects
    waits raised clear of them; where no raised posture is clear, it stays where it is if that is clear; it goes
    on where its target is clear, or where it is no clearer itself."""
    kin = ArmKinematics()
    planner = ViaPlanner(kin, IKOptions())
    q_far = _posture(kin, (0.25, 0.20, 0.30))
    q_beside = _posture(kin, (0.30, 0.25, 0.12))
    cup = {"cup": (SE3.from_translation((0.30 + 0.06, 0.25, 0.0)), ObjectBounds(0.03, 0.0, 0.14))}
    assert planner.clearance(Side.LEFT, q_beside, cup, 0.0) < TRANSIT_CLEARANCE_M
    assert planner.clearance(Side.LEFT, q_far, cup, 0.0) >= TRANSIT_CLEARANCE_M
    raised, note = planner.waiting(Side.LEFT, q_far, q_beside, cup, 0.0)
    assert raised is not None and note == "waits raised clear of the objects"
    assert planner.clearance(Side.LEFT, raised, cup, 0.0) >= TRANSIT_CLEARANCE_M
    monkeypatch.setattr(planner, "clear_of", lambda *args: None)  # no raised posture reaches clear
    stay, note = planner.waiting(Side.LEFT, q_far, q_beside, cup, 0.0)
    assert stay is not None and np.array_equal(stay, q_far) and note.startswith("waits where it is")
    assert planner.waiting(Side.LEFT, q_beside, q_beside, cup, 0.0) == (None, "")  # not clear where it is
    assert planner.waiting(Side.LEFT, q_beside, q_far, cup, 0.0) == (None, "")  # its target is clear

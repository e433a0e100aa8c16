"""GeometricVerifier on carried objects: following the hand, tilting in it, staying behind at rest."""

import numpy as np
import pytest

from praxis_cli.geometry import SE3, Side
from praxis_cli.runtime.verifier import Expectation, GeometricVerifier, Verdict, VerifierQuery

REST = SE3.from_translation((0.40, -0.16, 0.0))
T_EE_CUP = SE3.from_translation((0.0, 0.0, 0.07))


def _verdict(T_robot_ee: SE3, T_cup: SE3) -> Verdict:
    e = Expectation(Side.RIGHT, "cup", True, T_EE_CUP, REST)
    q = VerifierQuery(0.0, "pick cup", 3, (e,), {Side.RIGHT: T_robot_ee}, {"cup": T_cup}, {"cup": 0.0})
    return GeometricVerifier().verify(q).verdict


def _ee_at_rest(lift_m: float = 0.0) -> SE3:
    """The EE that holds the cup at its resting pose, raised by ``lift_m``."""
    return SE3.from_translation((0.0, 0.0, lift_m)) @ REST @ T_EE_CUP.inverse()


def test_a_cup_that_follows_the_hand_upright_passes():
    T_ee = _ee_at_rest(0.06)
    assert _verdict(T_ee, T_ee @ T_EE_CUP) is Verdict.SUCCESS


@pytest.mark.parametrize("spin_deg", [30.0, 90.0, 170.0])
def test_a_cup_spinning_about_its_own_axis_still_passes(spin_deg):
    T_ee = _ee_at_rest(0.06)
    spun = T_ee @ T_EE_CUP @ SE3.from_rpy_xyz((0.0, 0.0, np.deg2rad(spin_deg)), (0.0, 0.0, 0.0))
    assert _verdict(T_ee, spun) is Verdict.SUCCESS


def test_a_cup_tilted_in_the_hand_fails_even_near_its_expected_position():
    T_ee = _ee_at_rest(0.06)
    tilted = T_ee @ T_EE_CUP @ SE3.from_rpy_xyz((np.deg2rad(60.0), 0.0, 0.0), (0.0, 0.0, 0.0))
    assert _verdict(T_ee, SE3.from_translation((0.0, 0.01, 0.0)) @ tilted) is Verdict.FAILURE
    slight = T_ee @ T_EE_CUP @ SE3.from_rpy_xyz((np.deg2rad(20.0), 0.0, 0.0), (0.0, 0.0, 0.0))
    assert _verdict(T_ee, slight) is Verdict.UNCERTAIN


def test_a_cup_left_on_the_table_under_a_6cm_lift_fails():
    """6 cm from the hand is only 'uncertain' by distance; staying at its resting pose makes it a failure."""
    assert _verdict(_ee_at_rest(0.06), REST) is Verdict.FAILURE
    assert _verdict(_ee_at_rest(0.06), SE3.from_translation((0.0, 0.0, 0.01)) @ REST) is Verdict.FAILURE


def test_a_cup_still_at_rest_while_the_hand_is_there_passes():
    """At the grasp knot itself the hand is where the cup rests: not 'left behind'."""
    assert _verdict(_ee_at_rest(0.0), REST) is Verdict.SUCCESS


def test_a_cup_tipped_while_grasped_fails_against_the_demonstrated_upright_cup():
    """Tipped during the closure, it sits where the measured grasp holds it; the demonstration had it upright."""
    T_ee = _ee_at_rest(0.06)
    grasp_tipped = T_EE_CUP @ SE3.from_rpy_xyz((np.deg2rad(80.0), 0.0, 0.0), (0.0, 0.0, 0.0))  # as measured
    T_cup = T_ee @ grasp_tipped

    def verdict(up):
        e = Expectation(Side.RIGHT, "cup", True, grasp_tipped, REST, up)
        q = VerifierQuery(0.0, "pick cup", 5, (e,), {Side.RIGHT: T_ee}, {"cup": T_cup}, {"cup": 0.0})
        return GeometricVerifier().verify(q).verdict

    assert verdict(None) is Verdict.SUCCESS  # relative to the grasp only: nothing moved
    assert verdict(np.array([0.0, 0.0, 1.0])) is Verdict.FAILURE
    bottle_pour = T_cup.rotation.as_matrix()[:, 2]  # a demonstration tilted the same way (pouring)
    assert verdict(bottle_pour) is Verdict.SUCCESS


@pytest.mark.parametrize(("tilt_deg", "verdict"), [(0.0, Verdict.SUCCESS), (30.0, Verdict.SUCCESS),
                                                   (50.0, Verdict.FAILURE), (90.0, Verdict.FAILURE)])
def test_a_cup_at_rest_fails_when_it_lies_over_however_near_it_stays(tilt_deg, verdict):
    """15 mm from where it was put (well inside ``rest_ok_m``), tipped past ``rest_fail_rad`` it has fallen."""
    e = Expectation(Side.LEFT, "cup", False, None, REST)
    tipped = REST @ SE3.from_rpy_xyz((np.deg2rad(tilt_deg), 0.0, 0.0), (0.015, 0.0, 0.0))
    q = VerifierQuery(0.0, "place cup", 3, (e,), {Side.LEFT: SE3.identity()}, {"cup": tipped}, {"cup": 0.0})
    decision = GeometricVerifier().verify(q)
    assert decision.verdict is verdict
    assert ("deg over" in decision.reason) == (verdict is Verdict.FAILURE)


def test_a_cup_grounded_after_it_fell_still_fails_against_the_demonstrated_upright_cup():
    lying = REST @ SE3.from_rpy_xyz((np.pi / 2, 0.0, 0.0), (0.0, 0.0, 0.0))
    e = Expectation(Side.LEFT, "cup", False, None, lying, (0.0, 0.0, 1.0))
    q = VerifierQuery(0.0, "place cup", 3, (e,), {Side.LEFT: SE3.identity()}, {"cup": lying}, {"cup": 0.0})
    assert GeometricVerifier().verify(q).verdict is Verdict.FAILURE


@pytest.mark.parametrize("touching, carried, verdict", [
    (0, True, Verdict.FAILURE), (1, True, Verdict.FAILURE), (2, True, Verdict.UNCERTAIN), (5, True, Verdict.UNCERTAIN),
    (None, True, Verdict.UNCERTAIN), (0, False, Verdict.UNCERTAIN)])
def test_an_unseen_carried_object_fails_only_where_its_hand_holds_nothing(touching, carried, verdict):
    """Not perceived: uncertain while the hand touches with >= 2 fingertips (or without tactile sensing, or at rest),
    a failure where the hand that should carry it holds nothing."""
    e = Expectation(Side.LEFT, "cup", carried, T_EE_CUP, REST)
    contacts = {} if touching is None else {Side.LEFT: touching, Side.RIGHT: 5}
    q = VerifierQuery(0.0, "move to tray", 9, (e,), {Side.LEFT: _ee_at_rest(0.06)}, {}, {}, contacts)
    decision = GeometricVerifier().verify(q)
    assert decision.verdict is verdict
    if verdict is Verdict.FAILURE:
        assert decision.reason == (f"cup not perceived recently and not in the left hand: {touching} fingertips in "
                                   "contact (a hold needs >= 2)")


@pytest.mark.parametrize(("tilt_deg", "verdict"), [(0.0, Verdict.UNCERTAIN), (20.0, Verdict.UNCERTAIN),
                                                  (60.0, Verdict.FAILURE)])
def test_an_unseen_object_the_hand_holds_fails_where_its_hold_tips_it(tilt_deg, verdict):
    """Hand Over with camera perception, layout 7: the left turned the unseen cup 59-77 deg in the hand on the
    way onto the tray and every later keyframe advanced as uncertain. Held by >= 2 fingertips, the object is where
    the hold puts it; tipped there beyond ``carry_fail_rad`` (30 deg) from the demonstrated upright attitude, it
    fails, else it stays uncertain."""
    e = Expectation(Side.LEFT, "cup", True, T_EE_CUP, REST, np.array([0.0, 0.0, 1.0]))
    turned = _ee_at_rest(0.06) @ SE3.from_rpy_xyz((np.deg2rad(tilt_deg), 0.0, 0.0), (0.0, 0.0, 0.0))
    q = VerifierQuery(0.0, "place cup", 9, (e,), {Side.LEFT: turned}, {}, {}, {Side.LEFT: 4})
    decision = GeometricVerifier().verify(q)
    assert decision.verdict is verdict
    if verdict is Verdict.FAILURE:
        assert decision.reason == ("cup not perceived recently; where the left hand's hold puts it, 60 deg over "
                                   "(fails > 30 deg)")


@pytest.mark.parametrize(("tilt_deg", "age_s", "verdict"), [(10.0, 0.0, Verdict.SUCCESS), (60.0, 0.0, Verdict.FAILURE),
                                                            (60.0, 5.0, Verdict.SUCCESS)])
def test_an_object_no_keyframe_checks_fails_once_seen_lying_over(tilt_deg, age_s, verdict):
    """Pour Water's bottle fell after the right arm's last keyframe, while only the left's (the cup's) followed.
    An object that stands in ``standing`` fails when freshly seen lying over, whichever arm's keyframe it is;
    the keyframe's own object passing does not hide it, and a stale sighting is not evidence."""
    T_ee = _ee_at_rest(0.06)
    lying = REST @ SE3.from_rpy_xyz((np.deg2rad(tilt_deg), 0.0, 0.0), (0.0, 0.0, 0.0))
    e = Expectation(Side.RIGHT, "cup", True, T_EE_CUP, REST)
    q = VerifierQuery(0.0, "place cup", 9, (e,), {Side.RIGHT: T_ee}, {"cup": T_ee @ T_EE_CUP, "bottle": lying},
                      {"cup": 0.0, "bottle": age_s}, standing={"bottle": np.array([0.0, 0.0, 1.0])})
    decision = GeometricVerifier().verify(q)
    assert decision.verdict is verdict
    assert ("bottle fallen over" in decision.reason) == (verdict is Verdict.FAILURE)


@pytest.mark.parametrize(("tilt_deg", "verdict"), [(10.0, Verdict.SUCCESS), (60.0, Verdict.FAILURE)])
def test_an_unseen_held_object_is_judged_standing_where_its_hold_puts_it(tilt_deg, verdict):
    """Hand Over with camera perception, layout 7: the keyframes onto the tray check the tray, and the unseen cup
    the left had turned 59-77 deg in the hand passed. An object held upright in the demonstration, unseen, is
    judged where its hand's hold puts it; a stale sighting does not stand in for that."""
    tray = Expectation(Side.LEFT, "tray", False, T_EE_CUP, REST)
    held = REST @ SE3.from_rpy_xyz((np.deg2rad(tilt_deg), 0.0, 0.0), (0.0, 0.0, 0.0))
    q = VerifierQuery(0.0, "place cup", 9, (tray,), {Side.LEFT: _ee_at_rest(0.0)}, {"tray": REST, "cup": REST},
                      {"tray": 0.0, "cup": 5.0}, {Side.LEFT: 4}, standing={"cup": np.array([0.0, 0.0, 1.0])},
                      held={"cup": held})
    decision = GeometricVerifier().verify(q)
    assert decision.verdict is verdict
    if verdict is Verdict.FAILURE:
        assert decision.reason.startswith("cup fallen over where its hand's hold puts it: 60 deg")

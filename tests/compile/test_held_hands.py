"""compile/held_hands.py: a hand hidden behind the object it carries is completed from the object's track."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from praxis_cli.compile import held_frames as hf
from praxis_cli.compile import held_hands as hh
from praxis_cli.geometry import SE3, SO3, Side
from praxis_cli.perception.hands.track import HandTrack
from praxis_cli.perception.objects import ObjectObservations
from praxis_cli.tasks import OPEN, POWER, PREGRASP, get_task
from praxis_cli.tasks.bounds import ObjectBounds, object_bounds

N, DT = 110, 1.0 / 15.0
T_RC = SE3.from_rpy_xyz((-2.2, 0.0, -1.57), (0.08, 0.0, 0.45)).as_matrix()  # a camera looking down and forward
CUP = object_bounds(get_task("hand_over"))["cup"]


def _track(side: Side, valid: np.ndarray, T_camera_wrist: np.ndarray, angles: np.ndarray) -> HandTrack:
    n = len(valid)
    return HandTrack(side, np.arange(n) * DT, np.arange(n), valid.copy(), valid.copy(), T_camera_wrist,
                     np.zeros((n, 21, 3)), angles, np.where(valid, 0.9, 0.0), np.full(20, 0.04))


def _cup_path(frames: np.ndarray) -> np.ndarray:
    """(M, 4, 4) camera-frame cup poses: at rest until frame 40, lifted and carried to frame 80, then at rest."""
    s = np.clip((frames - 40) / 40.0, 0.0, 1.0)
    out = []
    for u in s:
        T_robot = SE3.from_rpy_xyz((0.0, 0.0, 0.3), (0.40, -0.16 + 0.2 * u, -0.05 + 0.1 * np.sin(np.pi * u)))
        out.append(np.linalg.inv(T_RC) @ T_robot.as_matrix())
    return np.stack(out)


def _scene(right_seen_holding: bool = False):
    seen = np.arange(0, N, 2)
    obs = ObjectObservations({"cup": seen}, {"cup": _cup_path(seen)})
    far = np.linalg.inv(T_RC) @ SE3.from_translation((0.25, 0.30, 0.10)).as_matrix()  # the left, away and open
    left = _track(Side.LEFT, np.ones(N, bool), np.repeat(far[None], N, 0), np.tile(OPEN, (N, 1)))
    hands = {Side.LEFT: left}
    if right_seen_holding:
        grasp = hh.wrap_prior(Side.RIGHT, T_RC @ _cup_path(np.array([0]))[0], CUP)
        right = _track(Side.RIGHT, np.ones(N, bool), _cup_path(np.arange(N)) @ grasp, np.tile(POWER, (N, 1)))
        hands[Side.RIGHT] = right
    return hands, obs


def test_an_object_that_never_leaves_its_pose_is_not_carried():
    frames = np.arange(0, N, 3)
    still = np.repeat(_cup_path(np.array([0])), len(frames), 0)
    assert hh.carry_span(ObjectObservations({"cup": frames}, {"cup": still}), "cup", T_RC, np.arange(N) * DT) is None


def test_a_carry_spans_the_objects_motion_widened_by_the_grasp_time():
    _, obs = _scene()
    first, last = hh.carry_span(obs, "cup", T_RC, np.arange(N) * DT)
    pad = round(hh.GRASP_S / DT)
    assert 40 - pad <= first <= 44 - pad and 76 + pad <= last <= 80 + pad


def test_a_carry_no_seen_hand_accounts_for_is_completed_on_the_unseen_side():
    hands, obs = _scene()
    tracks, held = hh.complete_held_hands(hands, obs, get_task("hand_over"), (Side.LEFT, Side.RIGHT), T_RC)
    assert [(h.side, h.object, h.source) for h in held] == [(Side.RIGHT, "cup", "wrap prior")]
    right, (a, b) = tracks[Side.RIGHT], held[0].frames
    assert tracks[Side.LEFT] is hands[Side.LEFT]
    assert right.valid[a:b + 1].all() and not right.detected.any()
    np.testing.assert_allclose(right.confidence[held[0].completed], hf.COMPLETED_CONFIDENCE)
    for f in range(a, b + 1):  # the wrist rides with the cup at a fixed grasp
        rel = np.linalg.inv(obs.pose_at("cup", f, 0) if f % 2 == 0 else hh.object_path(obs, "cup", np.array([f]))[0])
        np.testing.assert_allclose(rel @ right.T_camera_wrist[f], held[0].T_object_wrist, atol=1e-9)
    np.testing.assert_allclose(right.angles_deg[a:b + 1], np.tile(POWER, (b - a + 1, 1)))
    before = held[0].completed[0]
    np.testing.assert_allclose(right.angles_deg[before], PREGRASP)  # the reach comes pre-shaped ...
    pre = T_RC @ right.T_camera_wrist[before]
    grasp = T_RC @ right.T_camera_wrist[a]
    back = (pre[:3, 3] - grasp[:3, 3]) @ grasp[:3, 2]  # ... from behind the palm
    assert back == pytest.approx(-hf.PREGRASP_M[0], abs=1e-6)
    assert not right.valid[: before].any() and not right.valid[held[0].completed[-1] + 1 :].any()
    np.testing.assert_allclose(right.angles_deg[held[0].completed[-1]], OPEN)  # and withdraws open


def test_a_sighting_during_the_completed_reach_is_replaced_by_it():
    """Pour Water's right hand was seen for two frames on its way down onto the bottle, then hidden behind it."""
    hands, obs = _scene()
    _, held = hh.complete_held_hands(hands, obs, get_task("hand_over"), (Side.LEFT, Side.RIGHT), T_RC)
    reach = held[0].completed[: held[0].completed.tolist().index(held[0].frames[0])]
    high = np.linalg.inv(T_RC) @ SE3.from_translation((0.40, -0.20, 0.15)).as_matrix()  # above the cup
    valid = np.zeros(N, bool)
    valid[reach[3:5]] = True
    hands[Side.RIGHT] = _track(Side.RIGHT, valid, np.repeat(high[None], N, 0), np.tile(OPEN, (N, 1)))
    tracks, again = hh.complete_held_hands(hands, obs, get_task("hand_over"), (Side.LEFT, Side.RIGHT), T_RC)
    assert again[0].frames == held[0].frames and np.array_equal(again[0].completed, held[0].completed)
    np.testing.assert_allclose(tracks[Side.RIGHT].angles_deg[reach[3:5]], np.tile(PREGRASP, (2, 1)))
    assert not np.allclose(tracks[Side.RIGHT].T_camera_wrist[reach[3]], high)


def test_a_run_the_side_is_seen_holding_right_before_gets_no_reach():
    run = np.arange(50, 60)
    T_co = _cup_path(run)
    grasp = hh.wrap_prior(Side.RIGHT, T_RC @ T_co[0], CUP)
    frames, poses, angles = hf.completed_frames(run, T_co, grasp, T_RC, DT, reach=False)
    assert frames[0] == run[0] and len(frames) == len(run) + round(hf.OPEN_S / DT) + round(hf.WITHDRAW_S / DT)
    np.testing.assert_allclose(angles[: len(run)], np.tile(POWER, (len(run), 1)))
    frames, _, _ = hf.completed_frames(run, T_co, grasp, T_RC, DT, reach=False, withdraw=False)
    assert np.array_equal(frames, run)


def test_a_hand_seen_holding_is_left_as_it_is():
    hands, obs = _scene(right_seen_holding=True)
    tracks, held = hh.complete_held_hands(hands, obs, get_task("hand_over"), (Side.LEFT, Side.RIGHT), T_RC)
    assert held == () and tracks[Side.RIGHT] is hands[Side.RIGHT]


def test_a_hand_lost_inside_its_own_hold_is_completed_from_its_own_sightings():
    hands, obs = _scene(right_seen_holding=True)
    lost = np.array(hands[Side.RIGHT].valid)
    lost[50:70] = False  # 1.3 s behind the cup, seen holding before and after
    seen = hands[Side.RIGHT]
    hands[Side.RIGHT] = _track(Side.RIGHT, lost, np.array(seen.T_camera_wrist), np.tile(POWER, (N, 1)))
    tracks, held = hh.complete_held_hands(hands, obs, get_task("hand_over"), (Side.LEFT, Side.RIGHT), T_RC)
    assert [(h.side, h.frames, h.source) for h in held] == [(Side.RIGHT, (50, 69), "sightings")]
    np.testing.assert_allclose(tracks[Side.RIGHT].T_camera_wrist[50:70], np.asarray(seen.T_camera_wrist)[50:70],
                               atol=1e-3)  # the cup between its sightings (every other frame) is interpolated
    assert tracks[Side.LEFT] is hands[Side.LEFT]


def test_a_frame_or_two_lost_inside_a_hold_is_bridged_not_completed():
    hands, obs = _scene(right_seen_holding=True)
    lost = np.array(hands[Side.RIGHT].valid)
    lost[60:64] = False
    hands[Side.RIGHT] = _track(Side.RIGHT, lost, np.array(hands[Side.RIGHT].T_camera_wrist), np.tile(POWER, (N, 1)))
    assert hh.complete_held_hands(hands, obs, get_task("hand_over"), (Side.LEFT, Side.RIGHT), T_RC)[1] == ()


def test_completion_can_be_switched_off_in_compile():
    from praxis_cli.compile import CompileOptions
    from praxis_cli.compile.perceive import Perception
    from praxis_cli.compile.pipeline import _with_held_hands

    hands, obs = _scene()
    perception = Perception(hands, obs, None, N, T_RC, None, "camera")
    task = get_task("hand_over")
    off, held_off = _with_held_hands(task, perception, CompileOptions(task="hand_over", held_hands=False))
    on, held_on = _with_held_hands(task, perception, CompileOptions(task="hand_over"))
    assert off is perception and held_off == ()
    assert Side.RIGHT in on.hands and len(held_on) == 1
    assert CompileOptions(task="hand_over", held_hands=False).settings()["held_hands"] is False


@pytest.mark.parametrize(("seen", "around", "y", "expected"), [
    ({Side.LEFT: 30, Side.RIGHT: 0}, (None, None), 0.1, Side.RIGHT),  # the left is seen elsewhere
    ({Side.LEFT: 0, Side.RIGHT: 0}, (None, None), 0.1, Side.LEFT),  # neither seen: the object's side
    ({Side.LEFT: 0, Side.RIGHT: 0}, (None, None), -0.1, Side.RIGHT),
    ({Side.LEFT: 40, Side.RIGHT: 40}, (None, None), 0.1, None),  # both seen elsewhere: no hidden hand
    ({Side.LEFT: 40, Side.RIGHT: 0}, (Side.LEFT, Side.LEFT), 0.1, Side.LEFT),  # the left held on both sides
])
def test_the_hidden_holder(seen, around, y, expected):
    assert hh.hidden_holder(seen, 50, (Side.LEFT, Side.RIGHT), y, around) is expected


def test_a_hand_busy_with_another_object_is_never_the_hidden_holder():
    seen = {Side.LEFT: 0, Side.RIGHT: 7}  # the left's frames completed for the cup count as unseen
    both = (Side.LEFT, Side.RIGHT)
    assert hh.hidden_holder(seen, 39, both, 0.1) is Side.LEFT
    assert hh.hidden_holder(seen, 39, both, 0.1, busy=[Side.LEFT]) is Side.RIGHT
    assert hh.hidden_holder(seen, 39, both, 0.1, (Side.LEFT, Side.LEFT), busy=[Side.LEFT]) is Side.RIGHT
    assert hh.hidden_holder(seen, 39, both, 0.1, busy=both) is None


def test_busy_sides_are_those_whose_earlier_holds_cover_most_of_the_run():
    cup = hh.HeldHand(Side.LEFT, "cup", (103, 191), "sightings", np.eye(4), np.arange(103, 192))
    run = np.arange(124, 163)
    assert hh._busy([cup], run) == [Side.LEFT]
    assert hh._busy([cup], np.arange(60, 120)) == []  # 17 of 60 frames
    assert hh._busy([], run) == []


def test_a_one_armed_task_never_completes_the_other_side():
    assert hh.hidden_holder({Side.LEFT: 0, Side.RIGHT: 0}, 50, (Side.RIGHT,), 0.2) is Side.RIGHT
    assert hh.hidden_holder({Side.RIGHT: 40}, 50, (Side.RIGHT,), 0.2) is None


@settings(max_examples=40, deadline=None)
@given(st.floats(-np.pi, np.pi), st.floats(-0.3, 0.3), st.floats(-0.2, 0.2), st.floats(-0.15, 0.15),
       st.sampled_from(list(Side)))
def test_the_prior_wrap_faces_the_axis_from_the_hands_own_side(yaw, x, y, tilt, side):
    bounds = ObjectBounds(0.035, 0.0, 0.20, True)
    T_ro = SE3.from_rotation_translation(SO3.from_rpy(tilt, 0.0, yaw), (0.4 + x, y, -0.05)).as_matrix()
    T_rw = T_ro @ hh.wrap_prior(side, T_ro, bounds)
    axis, origin = T_ro[:3, 2], T_ro[:3, 3]
    palm = T_rw[:3, :3] @ np.array([0.045, 0.0, 0.0]) + T_rw[:3, 3]
    radial = (palm - origin) - ((palm - origin) @ axis) * axis
    assert np.linalg.norm(radial) == pytest.approx(0.035 + 0.012, abs=1e-6)  # on the surface, palm pad's width out
    assert (palm - origin) @ axis == pytest.approx(hh.WRAP_HEIGHT * 0.20, abs=1e-6)
    assert T_rw[:3, 2] @ (-radial / np.linalg.norm(radial)) == pytest.approx(1.0, abs=1e-6)  # palm faces the axis
    assert T_rw[:3, 2] @ axis == pytest.approx(0.0, abs=1e-6)  # upright palm
    assert np.sign(radial[1]) == (1.0 if side is Side.LEFT else -1.0)  # from the hand's own side
    assert T_rw[0, 0] > 0.9  # fingers forward


def test_the_cli_switch_turns_completion_off(monkeypatch, tmp_path):
    import praxis_cli.compile
    from praxis_cli.cli.app import main
    from praxis_cli.errors import VerificationError

    seen = []

    def fake_compile(path, options, estimator=None, progress=None):
        seen.append(options.held_hands)
        raise VerificationError("stop here")

    monkeypatch.setattr(praxis_cli.compile, "compile_demo", fake_compile)
    (tmp_path / "d.mcap").write_bytes(b"")
    for extra in ([], ["--no-held-hands"]):
        code = main(["compile", str(tmp_path / "d.mcap"), "--task", "hand_over", "--out", str(tmp_path / "s.json"),
                     *extra])
        assert code == 4
    assert seen == [True, False]

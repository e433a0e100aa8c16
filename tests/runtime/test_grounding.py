"""Keyframe targets (runtime/grounding.py): spins on round objects, near reach, clear IK, release-relative."""

import numpy as np

from praxis_cli.geometry import SE3, Side
from praxis_cli.kinematics import IKResult
from praxis_cli.perception.objects.base import ObjectEstimate
from praxis_cli.runtime.attempt import AttemptState
from praxis_cli.runtime.branches import BranchResult
from praxis_cli.runtime.clearance import ObjectBounds
from praxis_cli.runtime.config import RunConfig
from praxis_cli.runtime.grounding import CLEAR_SEARCH_LIMIT, SPIN_TRIES_DEG, KeyframeTargets, _Chosen, _Option
from praxis_cli.runtime.held_targets import (
    HELD_SPINS_DEG,
    HELD_TILT_SHARES,
    held_fallbacks,
    put_down_key,
    record_put_down,
)
from praxis_cli.runtime.schedule import build_schedule
from tests.runtime.fakes import task_skill


def _targets() -> KeyframeTargets:
    obstacles = {"cup": ObjectBounds(0.034, 0.0, 0.08, True), "box": ObjectBounds(0.05, 0.0, 0.1, False)}
    return KeyframeTargets(None, RunConfig(), None, obstacles)  # type: ignore[arg-type]


def test_an_empty_hand_tries_other_spins_of_a_round_object_after_the_chosen_one():
    attempt = AttemptState(spins={(Side.LEFT, "cup"): np.deg2rad(15.0)})
    spins = _targets()._spins((Side.LEFT, "cup"), attempt)
    assert spins[0] == np.deg2rad(15.0) and len(spins) == 1 + len(SPIN_TRIES_DEG)
    assert np.allclose(np.rad2deg(spins[1:]) - 15.0, SPIN_TRIES_DEG)
    assert _targets()._spins((Side.RIGHT, "cup"), attempt)[0] == 0.0


def test_no_other_spin_for_a_shaped_object_or_a_hand_holding_the_round_one():
    t = _targets()
    assert t._spins((Side.LEFT, "box"), AttemptState()) == [0.0]
    holding = AttemptState(in_hand={Side.LEFT: ("cup", SE3.identity())})
    assert t._spins((Side.LEFT, "cup"), holding) == [0.0]


class _Log:
    def __init__(self) -> None:
        self.events: list[str] = []

    def event(self, t_s: float, stage: str, text: str, data: object = None) -> None:
        self.events.append(text)


class _Loop:
    def __init__(self) -> None:
        self.t_s, self.log = 0.0, _Log()


def _ik(position_mm: float, rotation_deg: float) -> IKResult:
    q = np.full(7, position_mm)
    return IKResult(False, q, position_mm / 1000.0, float(np.deg2rad(rotation_deg)), 100, 3)


def test_near_reach_takes_the_closest_unconverged_solution_within_the_slack_and_logs_it():
    loop = _Loop()
    t = KeyframeTargets(loop, RunConfig(reach_slack_m=0.01, reach_slack_deg=5.0), None, {})  # type: ignore[arg-type]
    best = t._near_reach([_ik(14.8, 0.4), _ik(6.2, 0.1), _ik(3.4, 0.2), _ik(2.0, 8.0)], Side.RIGHT, 3, "pick cup")
    assert best is not None and best.position_error_m == 0.0034  # 2 mm at 8 deg is outside the slack
    assert loop.log.events == ["right keyframe 3 (pick cup) reached within 3 mm / 0.2 deg"]
    assert t._near_reach([_ik(14.8, 0.4), _ik(12.0, 1.0)], Side.RIGHT, 3, "pick cup") is None


def _random_pose(rng: np.random.Generator) -> SE3:
    return SE3.exp(np.concatenate([rng.uniform(-0.3, 0.3, 3), rng.uniform(-1.5, 1.5, 3)]))


def test_every_held_object_fallback_still_brings_the_object_to_its_place():
    """Spun about the object's axis (it stays upright) or tilted part of the way: its origin lands on the goal."""
    rng = np.random.default_rng(7)
    for _ in range(20):
        T_centric, T_wrist, T_ee_held = _random_pose(rng), _random_pose(rng), _random_pose(rng)
        goal = T_centric @ T_ee_held
        out = held_fallbacks(T_centric, ("bottle", T_ee_held), T_wrist, round_held=True)
        assert len(out) == len(HELD_SPINS_DEG) + len(HELD_TILT_SHARES)
        for T, note in out:
            placed = T @ T_ee_held
            assert np.allclose(placed.translation, goal.translation, atol=1e-9) and note.startswith("bottle")
        for T, _ in out[: len(HELD_SPINS_DEG)]:
            axis = (T @ T_ee_held).rotation.as_matrix()[:, 2]
            assert np.allclose(axis, goal.rotation.as_matrix()[:, 2], atol=1e-9)
        full = T_centric.rotation.angle_to(T_wrist.rotation)
        for (T, _), share in zip(out[len(HELD_SPINS_DEG):], HELD_TILT_SHARES, strict=True):
            assert np.isclose(T.rotation.angle_to(T_centric.rotation), share * full, atol=1e-6)
    shaped = held_fallbacks(T_centric, ("box", T_ee_held), T_wrist, round_held=False)
    assert len(shaped) == len(HELD_TILT_SHARES)


class _State:
    def __init__(self) -> None:
        self.arm = {Side.LEFT: np.zeros(7), Side.RIGHT: np.ones(7)}


class _Kin:
    def forward(self, q: np.ndarray, side: str) -> SE3:
        return SE3.from_rpy_xyz((0.0, 0.0, 0.5), (0.3, -0.2 if side == "right" else 0.2, 0.1))


def test_an_unseen_object_in_the_hand_is_where_the_hold_puts_it():
    loop = _Loop()
    loop.state = _State()  # type: ignore[attr-defined]
    t = KeyframeTargets(loop, RunConfig(), _Kin(), {})  # type: ignore[arg-type]
    hold = SE3.from_translation((0.08, 0.0, 0.05))
    for attempt in (AttemptState(in_hand={Side.RIGHT: ("bottle", hold)}),
                    AttemptState(releasing={Side.RIGHT: ("bottle", hold)})):
        T = t.poses.held(Side.RIGHT, "bottle", attempt)
        assert T is not None and np.allclose(T.as_matrix(), (_Kin().forward(np.ones(7), "right") @ hold).as_matrix())
    assert t.poses.held(Side.LEFT, "bottle", AttemptState(in_hand={Side.RIGHT: ("bottle", hold)})) is None
    assert t.poses.held(Side.RIGHT, "cup", AttemptState(in_hand={Side.RIGHT: ("bottle", hold)})) is None
    assert loop.log.events == ["bottle not seen: where right's hold puts it"] * 2


def test_an_unseen_object_let_go_of_is_where_the_hand_left_it():
    loop = _Loop()
    t = KeyframeTargets(loop, RunConfig(), _Kin(), {})  # type: ignore[arg-type]
    placed = SE3.from_translation((0.35, -0.2, 0.05))
    assert t.poses.put_down("bottle", AttemptState(put_down={"bottle": placed})) is placed
    assert t.poses.put_down("cup", AttemptState(put_down={"bottle": placed})) is None
    assert loop.log.events == ["bottle not seen: where it was let go of"]


class _ScriptedIK:
    """ClearArmIK stand-in: each target (by its x [m]) gives a scripted (converged, clear) result."""

    def __init__(self, outcomes: dict[float, tuple[bool, bool]]) -> None:
        self.outcomes, self.asked = outcomes, []

    def solve(self, T: SE3, side: Side, q0: np.ndarray) -> BranchResult:
        x = round(float(T.translation[0]), 3)
        self.asked.append(x)
        converged, clear = self.outcomes[x]
        return BranchResult(IKResult(converged, np.full(7, x), 0.0, 0.0, 10, 1), False, clear)


def _options(*xs: float) -> list:
    return [_Option(SE3.from_translation((x, 0.0, 0.0)), f"option {x}", None) for x in xs]


def test_a_target_clear_of_the_body_wins_over_an_earlier_one_that_only_converges_into_it():
    t = _targets()
    t.ik = _ScriptedIK({0.1: (True, False), 0.2: (False, False), 0.3: (True, True), 0.4: (True, True)})
    chosen, tried = t._choose(_options(0.1, 0.2, 0.3, 0.4), Side.RIGHT, np.zeros(7))
    assert chosen.option.note == "option 0.3" and chosen.result.clear
    assert t.ik.asked == [0.1, 0.2, 0.3] and len(tried) == 3


def test_without_a_clear_target_the_first_converged_one_stands_and_the_search_is_bounded():
    t = _targets()
    xs = [round(0.01 * (k + 1), 3) for k in range(CLEAR_SEARCH_LIMIT + 3)]
    t.ik = _ScriptedIK({0.001: (False, False), **{x: (True, False) for x in xs}})
    chosen, tried = t._choose(_options(0.001, *xs), Side.RIGHT, np.zeros(7))
    assert chosen.option.note == f"option {xs[0]}" and not chosen.result.clear
    assert len(tried) == 1 + CLEAR_SEARCH_LIMIT  # stops after the limit of converged-into-the-body targets
    t.ik = _ScriptedIK({0.001: (False, False)})
    assert t._choose(_options(0.001), Side.RIGHT, np.zeros(7))[0] is None


class _EstimateState:
    def __init__(self, estimate: ObjectEstimate) -> None:
        self.estimate, self.arm = estimate, {Side.LEFT: np.zeros(7), Side.RIGHT: np.ones(7)}


class _SeeingLoop(_Loop):
    def __init__(self, estimate: ObjectEstimate) -> None:
        super().__init__()
        self.t_s, self.state = 10.0, _EstimateState(estimate)

    def fresh_estimate(self, timeout_s: float = 1.0) -> ObjectEstimate:
        return self.state.estimate


class _ArmFK:
    def forward(self, q: np.ndarray, side: str) -> SE3:
        return SE3.from_translation((0.3, -0.1 if side == "right" else 0.1, float(q[0])))


def test_an_object_hidden_between_the_hands_is_where_the_other_hands_hold_puts_it():
    """At a hand-over the two hands hide the cup's marker: the receiving hand's keyframe is re-grounded on where
    the giving hand's measured hold puts the cup, rather than stopping on stale perception."""
    stale = ObjectEstimate(10.0, {"cup": SE3.from_translation((0.5, 0.0, 0.0))}, {"cup": 5.0})
    loop = _SeeingLoop(stale)
    t = KeyframeTargets(loop, RunConfig(), _ArmFK(), {})  # type: ignore[arg-type]
    T_ee_cup = SE3.from_translation((0.085, 0.0, 0.0))
    schedule = build_schedule(task_skill("hand_over"))
    attempt = AttemptState(in_hand={Side.RIGHT: ("cup", T_ee_cup)})
    T = t.poses.object_pose(Side.LEFT, "cup", 6, 6, attempt, False, schedule)
    assert T is not None and np.allclose(T.translation, (0.385, -0.1, 1.0))
    assert loop.log.events == ["cup not seen: where right's hold puts it"]
    assert t.poses.object_pose(Side.LEFT, "cup", 6, 6, AttemptState(), False, schedule) is None


def test_a_keyframe_after_a_wait_is_warm_started_from_where_the_arm_waited():
    from praxis_cli.runtime.grounding import _previous

    solved = {0: np.zeros(7), 2: np.full(7, 0.2), 5: np.full(7, 0.5)}
    assert _previous(solved, 0) is None
    assert np.array_equal(_previous(solved, 4), solved[2])  # the keyframe's own solution
    waited = {2: np.full(7, 0.3)}  # held at the robot's pre-grasp over the other arm's knots
    assert np.array_equal(_previous(solved, 4, waited), waited[2])
    assert np.array_equal(_previous(solved, 6, waited), solved[5])


def test_a_put_down_keeps_the_object_where_an_earlier_keyframe_of_it_moved_it():
    """A target that put the held cup down nearer the arm is recorded; the put-down's later keyframes then start
    from there and move it no further (Hand Over layout 23: back to the demonstrated place, the cup pushed the
    tray 39 mm)."""
    schedule = build_schedule(task_skill("hand_over"))
    i = next(j for j, a in enumerate(schedule.anchors[Side.LEFT]) if a.object == "tray")
    loop = _SeeingLoop(ObjectEstimate(10.0, {}, {}))
    t = KeyframeTargets(loop, RunConfig(), _ArmFK(), {"cup": ObjectBounds(0.034, 0.0, 0.14, True)})  # type: ignore[arg-type]
    held, T_tray = ("cup", SE3.from_translation((0.06, 0.0, 0.07))), SE3.from_translation((0.45, 0.15, 0.0))
    fresh = AttemptState(in_hand={Side.LEFT: held})
    plain = t._candidates(schedule, Side.LEFT, i, fresh, T_tray)
    nearer = next(_Option(T, n, None) for T, n in plain if "nearer the arm" in n)
    key = put_down_key(Side.LEFT, held, schedule.anchors[Side.LEFT][i])
    record_put_down(fresh.put_down_shifts, key, plain[0][0], nearer.T_robot_ee, held)
    shift = fresh.put_down_shifts[(Side.LEFT, "cup", "tray")]
    assert 0.019 < np.linalg.norm(shift) < 0.021 and shift[2] == 0.0  # the first shift, 2 cm, level
    kept = t._candidates(schedule, Side.LEFT, i, fresh, T_tray)
    assert np.allclose(kept[0][0].translation, plain[0][0].translation + shift)
    assert not any("nearer the arm" in n for _, n in kept)


def test_a_target_that_tips_the_held_object_yields_to_an_upright_one_just_out_of_reach():
    """The only target that converged turns the held cup's axis 60 deg: the upright one tried before it, 8 mm out
    of reach, is taken instead; a 20 deg turn stands, and so does a tipping target with nothing upright near."""
    t = KeyframeTargets(_Loop(), RunConfig(), None, {})  # type: ignore[arg-type]
    held = ("cup", SE3.from_translation((0.06, 0.0, 0.07)))
    base = SE3.from_translation((0.3, 0.1, 0.2))

    def option(tilt_deg: float) -> _Option:
        return _Option(base @ SE3.from_rpy_xyz((np.deg2rad(tilt_deg), 0.0, 0.0), (0.0, 0.0, 0.0)), "", None)

    def chosen(o: _Option) -> _Chosen:
        return _Chosen(o, BranchResult(IKResult(True, np.zeros(7), 0.0, 0.0, 10, 1), False, True))

    upright, near = option(0.0), _ik(8.0, 0.3)
    for tilt_deg, tried_first, taken in ((60.0, near, near), (20.0, near, None), (60.0, _ik(50.0, 0.3), None)):
        tipping = option(tilt_deg)
        c = chosen(tipping)
        got = t._upright_near(c, [upright, tipping], [tried_first, c.result.ik], held, Side.LEFT, 18, "move to tray")
        assert got is taken, tilt_deg


def test_a_carry_waypoint_whose_only_reachable_target_tips_the_held_object_is_skipped():
    """Hand Over layout 16: at a waypoint of the carry to the tray only the wrist's path converged, turning the
    cup 87 deg in the hand. Such a waypoint is skipped (logged); a 20 deg turn, a put-down on the tray and an
    empty hand are not."""
    from praxis_cli.runtime.held_targets import carry_destination

    schedule = build_schedule(task_skill("hand_over"))
    anchors, kfs = schedule.anchors[Side.LEFT], schedule.keyframes[Side.LEFT]
    waypoint = next(j for j, a in enumerate(anchors) if a.object == "cup" and carry_destination(anchors, kfs, j))
    put_down = next(j for j, a in enumerate(anchors) if a.object == "tray")
    held = ("cup", SE3.from_translation((0.06, 0.0, 0.07)))
    base = SE3.from_translation((0.3, 0.1, 0.2))

    def options(tilt_deg: float) -> list[_Option]:
        tilted = base @ SE3.from_rpy_xyz((np.deg2rad(tilt_deg), 0.0, 0.0), (0.0, 0.0, 0.0))
        return [_Option(base, "", None), _Option(tilted, "the wrist's demonstrated path", None)]

    def chosen(o: _Option) -> _Chosen:
        return _Chosen(o, BranchResult(IKResult(True, np.zeros(7), 0.0, 0.0, 10, 1), False, True))

    loop = _Loop()
    t = KeyframeTargets(loop, RunConfig(), None, {})  # type: ignore[arg-type]
    holding, empty = AttemptState(in_hand={Side.LEFT: held}), AttemptState()
    for tilt_deg, i, attempt, skipped in ((87.0, waypoint, holding, True), (20.0, waypoint, holding, False),
                                          (87.0, put_down, holding, False), (87.0, waypoint, empty, False)):
        o = options(tilt_deg)
        assert t._tipping_waypoint(chosen(o[1]), o, schedule, Side.LEFT, i, attempt) is skipped, (tilt_deg, i)
    assert loop.log.events == [f"left keyframe {waypoint} ({kfs[waypoint].step}) skipped: its one reachable target "
                               "tips the cup, the arm stays at the keyframe before"]

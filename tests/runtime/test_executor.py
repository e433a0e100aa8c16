"""Executor against the fake backend: retries, switches, verifier decisions, CLI exit codes."""

from dataclasses import replace

import numpy as np
import pytest

from praxis_cli.backends.fake import FakeBackend
from praxis_cli.geometry import SE3, Side
from praxis_cli.perception.objects.oracle import OracleConfig, OracleEstimator
from praxis_cli.runtime import thumb
from praxis_cli.runtime.clearance import object_bounds
from praxis_cli.runtime.config import RunConfig
from praxis_cli.runtime.executor import Executor
from praxis_cli.runtime.interface import StartPose
from praxis_cli.runtime.log import NullRunLog
from praxis_cli.runtime.navigation import TargetSeekingPlanner
from praxis_cli.runtime.verifier import AlwaysSucceeds, Decision, Expectation, GeometricVerifier, Verdict, VerifierQuery
from praxis_cli.schema import Pose
from praxis_cli.tasks import get_task
from tests.runtime.fakes import GraspingFake, task_skill

EXACT = OracleConfig(position_noise_m=0.0, rotation_noise_rad=0.0)


class ScriptedVerifier:
    """Fails the n-th call(s), succeeds otherwise; records the calls."""

    def __init__(self, fail_calls=()):
        self.fail_calls, self.calls = set(fail_calls), []

    def verify(self, query):
        self.calls.append(query.keyframe)
        return Decision(Verdict.FAILURE if len(self.calls) in self.fail_calls else Verdict.SUCCESS, "scripted")


class EventLog(NullRunLog):
    """Keeps the text of every logged event."""

    def __init__(self):
        self.texts = []

    def event(self, t_s, stage, text, data=None):
        self.texts.append(text)


def _run(verifier, config, start=StartPose(), tactile=True, task_name="hand_over", log=None):  # noqa: B008
    task = get_task(task_name)
    backend = GraspingFake(task.default_layout().poses, start, tactile=tactile)
    backend.connect()
    perception = OracleEstimator(backend.object_poses, EXACT)
    executor = Executor(backend, perception, TargetSeekingPlanner(), verifier, config, log=log)
    return executor.run([task_skill(task_name)]), backend


@pytest.fixture(scope="module")
def skill():
    return task_skill("hand_over")


def test_failure_restarts_from_the_first_keyframe():
    verifier = ScriptedVerifier(fail_calls={2})
    result, _ = _run(verifier, RunConfig(navigate=False, calibrate=False))
    assert result.retries >= 1
    assert verifier.calls[:3] == [0, 1, 0]


def test_at_most_three_retries():
    verifier = ScriptedVerifier(fail_calls=set(range(1, 1000)))
    result, _ = _run(verifier, RunConfig(navigate=False, calibrate=False))
    assert result.retries == 3 and verifier.calls == [0, 0, 0, 0] and not result.success


def test_navigation_from_3m_then_calibration():
    result, _ = _run(AlwaysSucceeds(), RunConfig(), start=StartPose(3.0, 0.0, 0.0))
    assert result.steps[0].success and result.steps[1].success
    assert sum(1 for e in result.events if e[1] == "navigation") >= 4


def test_no_calibration_changes_behaviour():
    on, _ = _run(AlwaysSucceeds(), RunConfig(navigate=False))
    off, _ = _run(AlwaysSucceeds(), RunConfig(navigate=False, calibrate=False))
    assert any(e[1] == "calibration" for e in on.events)
    assert not any(e[1] == "calibration" for e in off.events) and "skipped" in off.steps[1].detail


class RecordingFake(GraspingFake):
    """GraspingFake that keeps every hand command it was sent."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.hand_commands = []

    def command(self, command):
        self.hand_commands.append({s: np.array(m) for s, m in command.hand_motors.items()})
        return super().command(command)


def _hand_commands(tactile):
    task = get_task("hand_over")
    backend = RecordingFake(task.default_layout().poses)
    backend.connect()
    perception = OracleEstimator(backend.object_poses, EXACT)
    config = RunConfig(navigate=False, tactile=tactile)
    result = Executor(backend, perception, TargetSeekingPlanner(), AlwaysSucceeds(), config).run(
        [task_skill("hand_over")]
    )
    return result, np.array([c[Side.RIGHT] for c in backend.hand_commands if Side.RIGHT in c])


def test_no_tactile_changes_hand_commands():
    on, with_tactile = _hand_commands(True)
    off, without = _hand_commands(False)
    assert with_tactile.shape != without.shape or not np.array_equal(with_tactile, without)
    # tactile closure drives the fingers past the demonstrated (human) closure until they touch
    assert with_tactile[:, 2].max() > without[:, 2].max()


def test_unreachable_keyframe_is_a_failure_with_its_reason():
    """Without calibration the pelvis stays at the demonstrated height, where the table-top grasps are out of reach."""
    result, _ = _run(AlwaysSucceeds(), RunConfig(navigate=False, calibrate=False, max_retries=0))
    failed = [s for s in result.steps if s.stage == 3 and not s.success and s.detail]
    assert failed and "IK did not converge" in failed[0].detail


def test_calibration_lowers_the_pelvis_until_the_keyframes_reach():
    # Pour Water, whose scripted skill the arms reach in full (Hand Over's turned hand-over grasp, which MediaPipe
    # needs, lies at the edge of the left arm's reach). The fake grasps whatever the hand reaches, so the Revo2
    # wrap mapping is off here (docs/RUNTIME.md, Known gaps).
    config = RunConfig(navigate=False, wrap_shift_m=0.0, wrap_clearance_m=0.0)
    result, backend = _run(AlwaysSucceeds(), config, task_name="pour_water")
    reach = [e for e in result.events if e[1] == "calibration" and "below the demonstrated height" in e[2]]
    assert reach and backend.observe().base.height_m < 0.78
    assert all(s.success for s in result.steps), result.steps


def test_geometric_verifier_decisions():
    v = GeometricVerifier()
    T_ee = SE3.from_translation((0.4, 0.0, 0.0))
    rel = SE3.from_translation((0.05, 0.0, 0.0))

    def query(obj_xyz, carried=True, age=0.0):
        e = Expectation(Side.RIGHT, "cup", carried, rel, SE3.from_translation((0.45, 0.0, 0.0)))
        return VerifierQuery(
            0.0, "pick", 0, (e,), {Side.RIGHT: T_ee}, {"cup": SE3.from_translation(obj_xyz)}, {"cup": age}
        )

    assert v.verify(query((0.46, 0.0, 0.0))).verdict is Verdict.SUCCESS
    assert v.verify(query((0.52, 0.0, 0.0))).verdict is Verdict.UNCERTAIN
    assert v.verify(query((0.65, 0.0, 0.0))).verdict is Verdict.FAILURE
    assert v.verify(query((0.46, 0.0, 0.0), age=5.0)).verdict is Verdict.UNCERTAIN
    assert v.verify(query((0.6, 0.0, 0.0), carried=False)).verdict is Verdict.FAILURE


class _SlippingFake(GraspingFake):
    """Objects never follow the hand (every grasp slips)."""

    def tick(self):
        return FakeBackend.tick(self)


def _jittered(skill):
    """The skill with the cup's demonstrated pose shaken by 2 cm between keyframes (a perceived, not scripted,
    demonstration), so that no carried keyframe counts as 'held' by the demonstration's own geometry."""
    right = []
    for n, kf in enumerate(skill.arms.right):
        poses = dict(kf.object_poses)
        if "cup" in poses:
            T = poses["cup"].to_se3()
            poses["cup"] = Pose.from_se3(SE3.from_translation((0.0, 0.02 * (n % 2), 0.0)) @ T)
        right.append(kf.model_copy(update={"object_poses": poses}))
    return skill.model_copy(update={"arms": skill.arms.model_copy(update={"right": right})})


def test_a_cup_left_on_the_table_fails_the_step_even_without_demonstrated_holds():
    task = get_task("hand_over")
    backend = _SlippingFake(task.default_layout().poses)
    backend.connect()
    perception = OracleEstimator(backend.object_poses, EXACT)
    config = RunConfig(navigate=False, max_retries=0)
    result = Executor(backend, perception, TargetSeekingPlanner(), GeometricVerifier(), config).run(
        [_jittered(task_skill("hand_over"))]
    )
    pick = next(s for s in result.steps if s.name == "pick cup")
    assert not pick.success and "left at its resting pose" in pick.detail, pick


def test_each_verified_knot_measures_the_holds_again():
    log = EventLog()
    _run(AlwaysSucceeds(), RunConfig(navigate=False, calibrate=False), task_name="pour_water", log=log)
    retries = [i for i, t in enumerate(log.texts) if t.startswith("retry")]
    first = log.texts[:retries[0]] if retries else log.texts  # the first attempt
    verified = [i for i, t in enumerate(first) if t.startswith("keyframe ") and t.endswith(": success")]
    tracked = [i for i, t in enumerate(first) if t.startswith(("left hold of cup:", "right hold of bottle:"))]
    placing = next(i for i, t in enumerate(first) if "(place cup)" in t)  # the left lets go in this step
    holding = [i for i in verified if first.index("left hand holds cup") < i < placing]
    left = [i for i in tracked if first[i].startswith("left") and i < placing]
    assert [i + 1 for i in holding] == left  # right after each
    assert any(first[i].startswith("right hold of bottle:") for i in tracked)


class RecordingVerifier:
    """Accepts every keyframe and keeps every query."""

    def __init__(self):
        self.queries = []

    def verify(self, query):
        self.queries.append(query)
        return Decision(Verdict.SUCCESS, "recorded")


def test_the_knot_before_a_hand_opens_is_checked_through_the_grasp_it_achieved():
    """The place knot, after which the right hand lets go of the bottle, expects the measured hold."""
    from praxis_cli.runtime.schedule import build_schedule

    verifier = RecordingVerifier()
    _run(verifier, RunConfig(navigate=False, calibrate=False, max_retries=0), task_name="pour_water")
    schedule = build_schedule(task_skill("pour_water"))
    opens = [k for k in range(1, len(schedule.knots))
             if schedule.hand_closed_after(Side.RIGHT, k - 1) and not schedule.hand_closed_after(Side.RIGHT, k)]
    assert [schedule.knots[k].step for k in opens] == ["place bottle"]
    k = opens[0]
    before, at = (next(q for q in verifier.queries if q.keyframe == j) for j in (k - 1, k))
    measured = before.T_robot_ee[Side.RIGHT].inverse() @ before.perceived["bottle"]  # re-measured after k - 1
    expected = next(e.T_ee_object for e in at.expectations if e.side is Side.RIGHT and e.object == "bottle")
    shift = float(np.linalg.norm(expected.translation - measured.translation))
    assert shift < 0.002, f"knot {k} checked through a grasp {1000 * shift:.0f} mm from the measured one"


class UncertainAfter:
    """Succeeds at every keyframe before ``k``, stays uncertain from it on."""

    def __init__(self, k: int) -> None:
        self.k = k

    def verify(self, query):
        if query.keyframe < self.k:
            return Decision(Verdict.SUCCESS, "seen")
        return Decision(Verdict.UNCERTAIN, "cup not perceived recently")


def test_a_run_whose_last_keyframe_passed_on_uncertain_checks_says_so():
    """A keyframe that stays uncertain is passed after ``max_uncertain`` more looks (the paper's "observe again"),
    logged "(advanced unverified)"; a run that ends on one says so in its result, one that ends verified does
    not."""
    from praxis_cli.runtime.schedule import build_schedule

    config = RunConfig(navigate=False, max_retries=0)
    schedule = build_schedule(task_skill("hand_over"))
    last = len(schedule.knots) - 1
    verified, _ = _run(UncertainAfter(last + 1), config)
    assert verified.success and not verified.ends_unverified
    log = EventLog()
    ended, _ = _run(UncertainAfter(last), config, log=log)
    assert ended.success and ended.ends_unverified and ended.as_dict()["ends_unverified"] is True
    advanced = [t for t in log.texts if t.endswith("(advanced unverified)")]
    assert advanced == [f"keyframe {last} ({schedule.knots[last].step}): success (advanced unverified)"]


def test_every_knot_tells_the_verifier_how_the_objects_should_stand():
    """While the right hand holds the bottle, the knots say where its hold puts it, and ask it to stand only
    where the demonstration carries it upright (not while pouring); once both are put down, every later knot
    (the left arm's alone too) has the cup and the bottle standing as demonstrated."""
    from praxis_cli.runtime.expectations import UPRIGHT_RAD
    from praxis_cli.runtime.schedule import build_schedule

    verifier = RecordingVerifier()
    _run(verifier, RunConfig(navigate=False, calibrate=False, max_retries=0), task_name="pour_water")
    schedule = build_schedule(task_skill("pour_water"))
    holding = [q for q in verifier.queries if schedule.hand_closed_after(Side.RIGHT, q.keyframe)
               and schedule.hand_closed_after(Side.RIGHT, q.keyframe - 1)]
    assert holding and all("bottle" in q.held for q in holding)
    upright = [q for q in holding if "bottle" in q.standing]
    assert upright and len(upright) < len(holding)  # the pour's knots do not ask it to stand
    assert all(float(q.standing["bottle"][2]) >= np.cos(UPRIGHT_RAD) for q in upright)
    last = verifier.queries[-1]
    assert {"cup", "bottle"} <= set(last.standing)
    assert all(float(last.standing[n] @ (0.0, 0.0, 1.0)) > np.cos(np.deg2rad(20.0)) for n in ("cup", "bottle"))


def _opening_over_two_keyframes(skill, side: str, step: str):
    """``skill`` with ``side``'s release in ``step`` spread over a partly open keyframe, still closed, 12 mm
    further down with what it holds (a compiled release: a person's hand opens over several frames)."""
    arms = list(getattr(skill.arms, side))
    i = next(i for i, kf in enumerate(arms) if kf.step == step and sum(kf.motor_commands) < 1500
             and i > 0 and sum(arms[i - 1].motor_commands) >= 1500)
    closed, opened = arms[i - 1], arms[i]
    down = SE3.from_translation((0.0, 0.0, -0.012))  # moved on (regrounding.MOVED_M): still carried
    poses = dict(closed.object_poses)
    poses[closed.reference_object] = Pose.from_se3(down @ poses[closed.reference_object].to_se3())
    arms.insert(i, closed.model_copy(update={
        "t_s": 0.5 * (closed.t_s + opened.t_s), "T_robot_ee": Pose.from_se3(down @ closed.T_robot_ee.to_se3()),
        "object_poses": poses, "motor_commands": [int(0.7 * m) for m in closed.motor_commands]}))  # sum >= 1500
    return skill.model_copy(update={"arms": skill.arms.model_copy(update={side: arms})})


def test_a_hand_opening_over_several_keyframes_is_checked_through_the_grasp_it_achieved():
    """At the partly open keyframe, too: through the person's grasp, a cup put down where it had rested read as
    "left at its resting pose" (compiled Pour Water, 6 of 33 layouts)."""
    from praxis_cli.runtime.schedule import build_schedule

    task = get_task("pour_water")
    backend = GraspingFake(task.default_layout().poses)
    backend.connect()
    verifier = RecordingVerifier()
    skill = _opening_over_two_keyframes(task_skill("pour_water"), "right", "place bottle")
    config = RunConfig(navigate=False, calibrate=False, max_retries=0)
    Executor(backend, OracleEstimator(backend.object_poses, EXACT), TargetSeekingPlanner(), verifier, config).run(
        [skill])
    schedule = build_schedule(skill)
    k = next(k for k in range(1, len(schedule.knots))
             if schedule.hand_closed_after(Side.RIGHT, k - 1) and not schedule.hand_closed_after(Side.RIGHT, k))
    partly = k + 1  # closed still, opening from the knot before
    assert sum(schedule.motors(Side.RIGHT, partly)) >= 1500 > sum(schedule.motors(Side.RIGHT, partly + 1))
    before, at = (next(q for q in verifier.queries if q.keyframe == j) for j in (k, partly))
    measured = before.T_robot_ee[Side.RIGHT].inverse() @ before.perceived["bottle"]
    expected = next(e.T_ee_object for e in at.expectations if e.side is Side.RIGHT and e.object == "bottle")
    shift = float(np.linalg.norm(expected.translation - measured.translation))
    assert shift < 0.002, f"knot {partly} checked through a grasp {1000 * shift:.0f} mm from the measured one"


class CommandRecorder(GraspingFake):
    """Keeps every command sent: (arm targets, hand motors) per side."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.sent = []

    def command(self, command):
        sent = super().command(command)
        self.sent.append(sent)
        return sent


def _record_hand_over():
    """The scripted Hand Over on the fake backend at the default layout: (commands sent, logged event texts)."""
    task, log = get_task("hand_over"), EventLog()
    backend = CommandRecorder(task.default_layout().poses, StartPose())
    backend.connect()
    executor = Executor(backend, OracleEstimator(backend.object_poses, EXACT), TargetSeekingPlanner(),
                        AlwaysSucceeds(), RunConfig(navigate=False), log=log, obstacles=object_bounds(task))
    executor.run([task_skill("hand_over")])
    return backend.sent, log.texts


@pytest.fixture(scope="module")
def recorded_hand_over():
    return _record_hand_over()


def test_a_hand_leaving_beside_an_object_opens_its_fingers_in_place_before_it_moves(recorded_hand_over):
    """Hand Over's left hand rises from beside the tray (its first move) and from the cup it put down: each time
    its fingers first go to 0 with the thumb's rotation held and the arm still, then the arm moves."""
    sent, texts = recorded_hand_over
    rises = [t for t in texts if t.startswith("left rises from beside")]
    assert len(rises) == 2
    rows = [(c.arm_q[Side.LEFT], c.hand_motors[Side.LEFT]) for c in sent
            if Side.LEFT in c.arm_q and Side.LEFT in c.hand_motors]
    fingers = [0, 2, 3, 4, 5]
    opened = [n for n in range(1, len(rows) - 10) if rows[n - 1][1][fingers].any() and not rows[n][1][fingers].any()]

    def in_place(n: int) -> bool:  # opened over several ticks, the arm held, the thumb's rotation too; then it moves
        start = next(j for j in range(n, 0, -1) if not np.allclose(rows[j - 1][0], rows[n][0]))
        return n - start >= 5 and rows[n][1][1] == rows[start][1][1] and not np.allclose(rows[n + 10][0], rows[n][0])

    assert sum(in_place(n) for n in opened) == len(rises)


@pytest.mark.parametrize("dip_m, turned", [(0.0, True), (0.02, False)])
def test_a_giving_hand_turns_its_thumb_out_as_it_opens_beside_the_held_cup_unless_that_sweeps_it_into_it(
        monkeypatch, dip_m, turned):
    """At the hand-over the right hand leaves beside the cup the left now holds: in its opening in place the
    thumb's rotation goes to 0 with the fingers where the turn keeps clear of the cup (``thumb_sweep_dip``),
    and is held where it would sweep the thumb 2 cm into it (the left hand's openings beside the tray and the
    cup it put down keep it: ``test_a_hand_leaving_beside_an_object_opens_its_fingers_in_place_before_it_moves``)."""
    monkeypatch.setattr(thumb, "thumb_sweep_dip", lambda *args: dip_m)
    sent, texts = _record_hand_over()
    assert "right rises from beside cup, then passes over" in texts
    hands = np.array([c.hand_motors[Side.RIGHT] for c in sent if Side.RIGHT in c.hand_motors])
    # fully open, the thumb's rotation at 0 too, within 0.5 s of a command with the thumb turned in
    turned_out = [n for n in range(25, len(hands)) if not hands[n].any() and (hands[n - 25:n, 1] >= 500).any()]
    assert bool(turned_out) == turned


def _turned_run(align):
    """A run started 8 deg across the table, the table perceived: the final pelvis yaw from the ready pose [deg]."""
    task = get_task("hand_over")
    layout = {**task.default_layout().poses, task.fixture.name: task.T_robot_fixture}
    backend = GraspingFake(layout, StartPose(0.0, 0.0, np.radians(8.0)))
    backend.connect()
    perception = OracleEstimator(backend.object_poses, EXACT)
    config = RunConfig(navigate=False, max_retries=0,
                       calibration=replace(RunConfig().calibration, align_heading=align))
    log = EventLog()
    Executor(backend, perception, TargetSeekingPlanner(), AlwaysSucceeds(), config, log=log,
             fixture=task.fixture).run([task_skill("hand_over")])
    T_ready_pelvis = backend._T_world_robot0.inverse() @ backend.observe().base.T_world_pelvis
    return np.degrees(T_ready_pelvis.rotation.as_rpy()[2]), log.texts


def test_calibration_turns_the_robot_to_face_the_table_squarely_unless_told_not_to():
    yaw, texts = _turned_run(align=True)
    assert abs(yaw) <= np.degrees(RunConfig().calibration.eps_yaw_rad) + 0.5, yaw
    assert any("turning to face it" in t for t in texts)
    yaw_off, texts_off = _turned_run(align=False)
    assert yaw_off == pytest.approx(8.0, abs=1.0)
    assert not any("turning to face it" in t for t in texts_off)


def test_a_restart_is_not_tried_on_an_object_that_has_fallen_over():
    task = get_task("hand_over")
    backend = GraspingFake(task.default_layout().poses)
    backend.connect()

    class KnocksTheCupOver(ScriptedVerifier):
        def verify(self, query):
            decision = super().verify(query)
            if decision.verdict is Verdict.FAILURE:  # the cup drops on its side, out of every hand's way
                backend.attached.pop("cup", None)
                lying = SE3.from_rpy_xyz((np.pi / 2, 0.0, 0.0), (0.3, 0.0, -0.05))
                backend.world["cup"] = backend.world["cup"] @ lying
            return decision

    log = EventLog()
    perception = OracleEstimator(backend.object_poses, EXACT)
    config = RunConfig(navigate=False, calibrate=False)
    result = Executor(backend, perception, TargetSeekingPlanner(), KnocksTheCupOver(fail_calls={2}), config,
                      log=log).run([task_skill("hand_over")])
    assert result.retries == 0 and not result.success
    assert any(t.startswith("no restart: the cup lies 90 deg over") for t in log.texts)


def test_a_failure_that_leaves_the_objects_standing_is_retried():
    verifier = ScriptedVerifier(fail_calls={2})
    log = EventLog()
    result, _ = _run(verifier, RunConfig(navigate=False, calibrate=False), log=log)
    assert result.retries >= 1 and not any(t.startswith("no restart") for t in log.texts)


def test_a_run_whose_object_lies_over_once_the_arms_are_at_rest_fails_its_last_step():
    task = get_task("hand_over")

    class KnocksTheCupOverAtTheEnd(AlwaysSucceeds):
        def __init__(self, backend, after: int | None) -> None:
            self.backend, self.calls, self.after = backend, 0, after

        def verify(self, query):
            self.calls += 1
            if self.calls == self.after:  # the last check passes; the cup then lies on its side
                self.backend.attached.pop("cup", None)
                over = SE3.from_rpy_xyz((np.pi / 2, 0.0, 0.0), (0.0, 0.0, 0.0))
                self.backend.world["cup"] = self.backend.world["cup"] @ over
            return super().verify(query)

    def run(after, log=None):
        backend = GraspingFake(task.default_layout().poses)
        backend.connect()
        verifier = KnocksTheCupOverAtTheEnd(backend, after)
        executor = Executor(backend, OracleEstimator(backend.object_poses, EXACT), TargetSeekingPlanner(), verifier,
                            RunConfig(navigate=False, max_retries=0), log=log)
        return executor.run([task_skill("hand_over")]), verifier.calls

    standing, calls = run(None)
    assert standing.success
    log = EventLog()
    lying, _ = run(calls, log)
    assert not lying.success and all(r.success for r in lying.steps[:-1])
    assert lying.steps[-1].detail.startswith("after the run: the cup lies 90 deg over")
    assert any(t.startswith("after the run: the cup lies 90 deg over") for t in log.texts)

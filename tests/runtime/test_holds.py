"""Hold bookkeeping (runtime/holds.py): a hold is measured again only from a fresh sight of the object."""

from collections import defaultdict

import numpy as np

from praxis_cli.geometry import SE3, Side
from praxis_cli.perception.objects.base import ObjectEstimate
from praxis_cli.runtime.attempt import AttemptState
from praxis_cli.runtime.holds import SEEN_S, HoldTracker, grasping_keyframe
from praxis_cli.runtime.schedule import build_schedule
from tests.runtime.fakes import task_skill


class _Log:
    def event(self, t_s, stage, text, data=None):  # noqa: ANN001, ANN201
        pass


class _Obs:
    q = defaultdict(float)


class _Loop:
    """Just what the tracker reads: the time, an estimate, the measured arms and a log."""

    def __init__(self, estimate: ObjectEstimate) -> None:
        self.t_s, self.estimate, self.log, self.obs = 10.0, estimate, _Log(), _Obs()

    def fresh_estimate(self, timeout_s: float = 1.0) -> ObjectEstimate:
        return self.estimate


class _Kin:
    def forward(self, q, side):  # noqa: ANN001, ANN201
        return SE3.identity()


class _Grounding:
    def unspun(self, name, T, kf):  # noqa: ANN001, ANN201
        return T


def _tracked(age_s: float) -> SE3:
    """The right hand's hold of the bottle after ``track`` with the bottle last seen ``age_s`` ago, 5 cm away."""
    schedule = build_schedule(task_skill("pour_water"))
    T_seen = SE3.from_translation((0.05, 0.0, 0.0))
    loop = _Loop(ObjectEstimate(10.0, {"bottle": T_seen}, {"bottle": 10.0 - age_s}))
    tracker = HoldTracker(loop, _Kin(), _Grounding(), {})  # type: ignore[arg-type]
    attempt = AttemptState(in_hand={Side.RIGHT: ("bottle", SE3.identity())})
    k = next(k for k, knot in enumerate(schedule.knots) if knot.step == "pour water")
    tracker.track(schedule, k, attempt)
    return attempt.in_hand[Side.RIGHT][1]


def test_a_hold_is_measured_again_from_a_fresh_sight():
    assert np.allclose(_tracked(0.0).translation, (0.05, 0.0, 0.0))


def test_a_hold_is_kept_when_the_object_was_last_seen_before_the_carry():
    """The bottle's last pose from before it turned its marker away would put the hold where the hand was."""
    assert np.allclose(_tracked(SEEN_S + 0.5).translation, 0.0)


def test_a_hand_that_let_go_remembers_where_it_opened_until_it_closes_again():
    """``drop`` at the knot after the opening records the measured EE, that keyframe's demonstrated pose and
    where the object was let go of;
    the next hold of that hand forgets it."""
    schedule = build_schedule(task_skill("pour_water"))
    opening = next(k for k in range(1, len(schedule.knots)) if schedule.hand_closed_after(Side.RIGHT, k - 1)
                   and not schedule.hand_closed_after(Side.RIGHT, k))
    tracker = HoldTracker(_Loop(ObjectEstimate(10.0, {}, {})), _Kin(), _Grounding(), {})  # type: ignore[arg-type]
    attempt = AttemptState(in_hand={Side.RIGHT: ("bottle", SE3.from_translation((0.0, 0.0, 0.1)))})
    tracker.drop(schedule, opening, attempt)
    assert Side.RIGHT in attempt.releasing and not attempt.released
    tracker.drop(schedule, opening + 1, attempt)
    name, T_open, T_open_demo, step, T_object = attempt.released[Side.RIGHT]
    kf = grasping_keyframe(schedule, Side.RIGHT, opening + 1)
    assert name == "bottle" and step == kf.step and T_open.distance_to(SE3.identity())[0] == 0.0
    assert T_open_demo.distance_to(kf.T_robot_ee.to_se3())[0] == 0.0
    assert np.allclose(attempt.put_down["bottle"].translation, (0.0, 0.0, 0.1))
    assert np.allclose(T_object.translation, (0.0, 0.0, 0.1))
    closing = next(k for k in range(len(schedule.knots)) if schedule.hand_closed_after(Side.RIGHT, k))
    tracker.loop.estimate = ObjectEstimate(10.0, {"bottle": SE3.identity()}, {"bottle": 10.0})
    attempt.in_hand = {}
    tracker.update(schedule, closing, attempt)
    assert Side.RIGHT in attempt.in_hand and Side.RIGHT not in attempt.released

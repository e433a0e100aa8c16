"""Hold bookkeeping (runtime/holds.py): a hold is measured again only from a fresh sight of the object."""

from collections import defaultdict

import numpy as np

from praxis_cli.geometry import SE3, Side
from praxis_cli.perception.objects.base import ObjectEstimate
from praxis_cli.runtime.attempt import AttemptState
from praxis_cli.runtime.holds import SEEN_S, HoldTracker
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

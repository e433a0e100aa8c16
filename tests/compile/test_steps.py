import numpy as np

from praxis_cli.compile.steps import ArmActivity, StepKeyframe, segment_steps, step_of

STEPS = [("pick cup", "R"), ("close to left hand", "R"), ("hand over", "both"), ("move to tray", "L"), ("place cup", "L")]


def _activity(active: list[tuple[float, float]]) -> ArmActivity:
    t = np.arange(0, 16, 0.1)
    m = np.zeros_like(t)
    for a, b in active:
        m[(t >= a) & (t < b)] = 0.2
    return ArmActivity(t, m)


def test_hand_over_events_segment_into_the_five_steps() -> None:
    kfs = [StepKeyframe("right", t, k) for t, k in [(1.0, "motion"), (3.8, "contact"), (4.6, "motion"), (6.4, "motion"),
                                                    (7.7, "release"), (9.0, "motion")]]
    kfs += [StepKeyframe("left", t, k) for t, k in [(6.4, "motion"), (7.7, "contact"), (10.4, "motion"),
                                                   (12.2, "motion"), (13.6, "release"), (15.0, "motion")]]
    activity = {"right": _activity([(1.0, 3.8), (4.6, 6.4), (7.7, 9.0)]),
                "left": _activity([(6.4, 7.7), (10.4, 12.2), (12.2, 13.6), (13.6, 15.0)])}
    starts = segment_steps(STEPS, kfs, activity, 16.0)
    names = [s for s, _ in STEPS]
    assert len(starts) == 4 and list(starts) == sorted(starts)
    assert step_of(3.8, names, starts) == "pick cup"
    assert step_of(7.7, names, starts) == "hand over"
    assert step_of(13.6, names, starts) == "place cup"
    assert step_of(11.0, names, starts) == "move to tray"

import numpy as np
import pytest

from praxis_cli.compile.steps import ArmActivity, StepKeyframe, segment_steps, step_of
from praxis_cli.tasks import TASK_NAMES

STEPS = [
    ("pick cup", "R"),
    ("close to left hand", "R"),
    ("hand over", "both"),
    ("move to tray", "L"),
    ("place cup", "L"),
]


def _activity(active: list[tuple[float, float]]) -> ArmActivity:
    t = np.arange(0, 16, 0.1)
    m = np.zeros_like(t)
    for a, b in active:
        m[(t >= a) & (t < b)] = 0.2
    return ArmActivity(t, m)


def test_a_pick_ends_after_the_lift_and_a_transport_where_the_other_arm_starts() -> None:
    kfs = [
        StepKeyframe("right", t, k)
        for t, k in [
            (1.0, "motion"),
            (3.8, "contact"),
            (4.6, "motion"),
            (6.4, "motion"),
            (7.7, "release"),
            (9.0, "motion"),
        ]
    ]
    kfs += [
        StepKeyframe("left", t, k)
        for t, k in [
            (6.4, "motion"),
            (7.7, "contact"),
            (10.4, "motion"),
            (12.2, "motion"),
            (13.6, "release"),
            (15.0, "motion"),
        ]
    ]
    activity = {
        "right": _activity([(1.0, 3.8), (3.8, 6.4), (7.7, 9.0)]),
        "left": _activity([(6.4, 7.7), (10.4, 13.6), (13.6, 15.0)]),
    }
    starts = segment_steps(STEPS, kfs, activity, 16.0)
    names = [s for s, _ in STEPS]
    assert starts[0] == 4.6  # the first right keyframe 0.3 s after the contact
    assert starts[1] == 6.4  # the left arm starts to move
    assert step_of(7.7, names, starts) == "hand over"
    assert step_of(13.6, names, starts) == "place cup"


def _scripted_arms(task_name: str):  # noqa: ANN202 - (perception, script, task, arms, starts)
    """Compile's per-arm keyframes and step starts on a task's scripted (exact) perception."""
    from praxis_cli.compile import assemble, checks
    from praxis_cli.compile import objects as obj
    from praxis_cli.compile.options import CompileOptions
    from praxis_cli.tasks import get_task
    from tests.compile.script_perception import script_perception

    perception, script = script_perception(task_name)
    task, options = get_task(task_name), CompileOptions(task=task_name)
    arms = {}
    for side in checks.usable_sides(perception, options):
        traj = assemble.arm_trajectory(perception.hands[side], perception.T_robot_camera, options)
        points = obj.object_points(perception.objects, traj.frame_index, perception.T_robot_camera, task)
        arms[side.value] = assemble.arm_keyframes(traj, points, options)
    return perception, script, task, arms, assemble.step_starts(task, arms, script.duration_s, options)


@pytest.mark.parametrize("task_name", TASK_NAMES)
def test_step_boundaries_of_each_scripted_demo_are_within_half_a_second_of_ground_truth(task_name: str) -> None:
    _, script, _, _, starts = _scripted_arms(task_name)
    truth = [t0 for t0, _, _ in script.steps[1:]]
    np.testing.assert_allclose(starts, truth, atol=0.5)


def test_a_carried_object_is_the_reference_until_it_nears_where_it_is_put() -> None:
    """Hand Over's left carries the cup to the tray: relative to the cup on the way, to the tray at the place."""
    from praxis_cli.compile import assemble
    from praxis_cli.compile.events import PALM_IN_HAND_M
    from praxis_cli.compile.robot_frame import palm_points

    perception, _, task, arms, starts = _scripted_arms("hand_over")
    left = assemble.draft_keyframes("left", arms["left"], task, starts, perception.objects, perception.T_robot_camera,
                                    [arms["right"]])
    contact = next(i for i, kf in enumerate(left) if kf.interaction == "contact")
    release = next(i for i, kf in enumerate(left) if kf.interaction == "release")
    carrying = left[contact + 1 : release]
    refs = []
    for kf in carrying:
        palm = palm_points(kf.T_robot_ee.to_se3().as_matrix()[None], PALM_IN_HAND_M)[0]
        tray = np.linalg.norm(kf.object_poses["tray"].to_se3().translation - palm)
        assert kf.reference_object == ("tray" if tray < assemble.DESTINATION_RADIUS_M else "cup")
        refs.append(kf.reference_object)
    assert "cup" in refs and "tray" in refs
    assert any(kf.step == "move to tray" and kf.reference_object == "cup" for kf in carrying)

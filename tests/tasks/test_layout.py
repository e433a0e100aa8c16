"""Random layouts: seeded, far enough from the previous one, separated, in view; their scenes still step."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from praxis_cli.tasks import TASK_NAMES, build_scene, get_task, layout_sequence, random_layout
from praxis_cli.tasks.layout import MIN_SHIFT_M, MIN_TURN_DEG, markers_visible

mujoco = pytest.importorskip("mujoco")


@pytest.mark.parametrize("name", TASK_NAMES)
def test_same_seed_gives_the_same_layout(name: str) -> None:
    task = get_task(name)
    a, b = (random_layout(task, np.random.default_rng(11)) for _ in range(2))
    for obj in a.poses:
        assert np.array_equal(a[obj].as_matrix(), b[obj].as_matrix())


@pytest.mark.parametrize("name", TASK_NAMES)
def test_consecutive_layouts_differ_by_3_cm_and_10_degrees_and_stay_visible(name: str) -> None:
    task, rng = get_task(name), np.random.default_rng(5)
    previous = task.default_layout()
    for _ in range(4):
        layout = random_layout(task, rng, previous)
        for obj in (o for o in task.objects if o.rests_on is None):
            shift, turn = layout[obj.name].distance_to(previous[obj.name])
            assert shift >= MIN_SHIFT_M and np.rad2deg(turn) >= MIN_TURN_DEG
        assert markers_visible(task, layout)
        previous = layout


@pytest.mark.parametrize("name", TASK_NAMES)
def test_resting_objects_keep_their_place_on_their_support(name: str) -> None:
    task = get_task(name)
    base, layout = task.default_layout(), random_layout(task, np.random.default_rng(2))
    for obj in (o for o in task.objects if o.rests_on):
        before = base[obj.rests_on].inverse() @ base[obj.name]
        after = layout[obj.rests_on].inverse() @ layout[obj.name]
        assert np.allclose(before.as_matrix(), after.as_matrix())


@pytest.mark.parametrize("name", TASK_NAMES)
def test_random_layout_scene_steps_without_warnings(name: str) -> None:
    task = get_task(name)
    model = build_scene(task, random_layout(task, np.random.default_rng(7))).compile()
    data = mujoco.MjData(model)
    for _ in range(250):
        mujoco.mj_step(model, data)
    assert [w.number for w in data.warning] == [0] * len(data.warning)


def test_scene_with_robot_attaches_the_g1_at_pelvis_height() -> None:
    task = get_task("hand_over")
    model = build_scene(task, task.default_layout(), with_robot=True).compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    assert data.body("g1/pelvis").xpos == pytest.approx([0.0, 0.0, 0.793])


def test_the_layout_sequence_draws_each_layout_against_the_one_before():
    """Item i of ``layout_sequence`` is the bench's trial i: the chain of ``random_layout`` on one seeded rng."""
    task = get_task("hand_over")
    rng, previous, chain = np.random.default_rng(0), None, []
    for _ in range(4):
        previous = random_layout(task, rng, previous)
        chain.append(previous)
    drawn = list(itertools.islice(layout_sequence(task), 4))
    def matrices(layouts: list) -> list:
        return [{n: T.as_matrix().tolist() for n, T in lay.poses.items()} for lay in layouts]

    assert matrices(drawn) == matrices(chain)
    assert matrices([next(layout_sequence(task, seed=1))]) != matrices(drawn[:1])

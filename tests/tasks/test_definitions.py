"""Task definitions: the paper's step lists, registry behaviour, markers, and the head camera's view."""

from __future__ import annotations

import numpy as np
import pytest

from praxis_cli.errors import UnknownNameError
from praxis_cli.tasks import TASK_NAMES, get_task
from praxis_cli.tasks.camera import MAX_MARKER_VIEW_ANGLE_RAD, in_view, marker_corners, marker_view_angle

PAPER_STEPS = {
    "hand_over": [
        ("pick cup", "R"),
        ("close to left hand", "R"),
        ("hand over", "both"),
        ("move to tray", "L"),
        ("place cup", "L"),
    ],
    "pour_water": [
        ("pick cup", "L"),
        ("pick bottle", "R"),
        ("close to each other", "both"),
        ("pour water", "R"),
        ("place bottle", "R"),
        ("place cup", "L"),
    ],
    "pull_drawer": [("pull drawer", "L"), ("pick block", "R"), ("place block", "R"), ("push drawer", "L")],
    "open_lid": [
        ("lift lid", "R"),
        ("pick toy", "L"),
        ("move lid away", "R"),
        ("place toy in box", "L"),
        ("place lid", "R"),
    ],
    "manipulate_pipette": [
        ("pick pipette", "R"),
        ("press button", "R"),
        ("release button", "R"),
        ("press button", "R"),
        ("release button", "R"),
    ],
}
TITLES = {
    "hand_over": "Hand Over",
    "pour_water": "Pour Water",
    "pull_drawer": "Pull Drawer",
    "open_lid": "Open Lid",
    "manipulate_pipette": "Manipulate Pipette",
}


def test_task_names_are_the_papers_five_in_order() -> None:
    assert TASK_NAMES == tuple(PAPER_STEPS)


@pytest.mark.parametrize("name", TASK_NAMES)
def test_steps_and_title_equal_the_papers_appendix(name: str) -> None:
    task = get_task(name)
    assert [(s.name, s.arm) for s in task.steps] == PAPER_STEPS[name]
    assert task.title == TITLES[name]


def test_unknown_task_lists_the_valid_names() -> None:
    with pytest.raises(UnknownNameError, match="hand_over") as info:
        get_task("hand_overr")
    assert info.value.valid == sorted(TASK_NAMES)


@pytest.mark.parametrize("name", TASK_NAMES)
def test_marker_ids_are_unique_per_task_and_markers_fully_described(name: str) -> None:
    markers = get_task(name).all_markers()
    ids = [(m.dictionary, m.marker_id) for _, m in markers]
    assert len(ids) == len(set(ids))
    owners = {owner for owner, _ in markers}
    assert owners == {o.name for o in get_task(name).objects} | {"table"}
    assert all(0.015 <= m.size_m <= 0.06 and m.dictionary == "DICT_4X4_50" for _, m in markers)


@pytest.mark.parametrize("name", TASK_NAMES)
def test_default_layout_objects_and_markers_are_in_view_and_face_the_camera(name: str) -> None:
    task = get_task(name)
    layout = task.default_layout()
    for obj in task.objects:
        assert in_view(layout[obj.name].translation[None]).all(), obj.name
    for owner, m in task.all_markers():
        T_robot_object = layout.poses.get(owner, task.T_robot_fixture)
        T = T_robot_object @ m.T_object_marker
        assert in_view(marker_corners(T, m.size_m)).all(), (owner, m.marker_id)
        assert marker_view_angle(T) < MAX_MARKER_VIEW_ANGLE_RAD, (owner, m.marker_id)


@pytest.mark.parametrize("name", TASK_NAMES)
def test_objects_have_physical_masses_and_frictions(name: str) -> None:
    for obj in get_task(name).objects:
        assert 0.005 <= obj.mass_kg <= 3.0
        assert 0.3 <= obj.friction <= 1.2
        assert all(s > 0 for g in obj.geoms for s in g.size)


@pytest.mark.parametrize("name", TASK_NAMES)
def test_default_objects_stand_around_x_04_on_the_table(name: str) -> None:
    task = get_task(name)
    xy = np.array([task.default_layout()[o.name].translation[:2] for o in task.objects])
    assert np.all((0.3 <= xy[:, 0]) & (xy[:, 0] <= 0.55))
    assert np.all(np.abs(xy[:, 1]) <= 0.25)

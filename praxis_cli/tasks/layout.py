"""Random initial layouts following the paper's variation protocol.

The paper randomises "the planar position, height relative to the robot, and orientation", at least 3 cm
and 10 degrees (about one axis) from the previous configuration. Here every free-standing object moves up
to ``XY_RANGE_M`` and turns up to ``YAW_RANGE_DEG`` about z from its default pose, the table and
everything on it shift together by up to ``HEIGHT_RANGE_M``, objects resting on another (lid, pipette)
follow it, and a sample is kept only if objects do not overlap, stay in the arms' workspace and every
marker stays in the head camera's view and faces it.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from praxis_cli.errors import InvalidInputError
from praxis_cli.geometry import SE3
from praxis_cli.tasks.base import Layout, ObjectDef, TaskDefinition
from praxis_cli.tasks.camera import MAX_MARKER_VIEW_ANGLE_RAD, in_view, marker_corners, marker_view_angle

XY_RANGE_M = 0.05
YAW_RANGE_DEG = 25.0
HEIGHT_RANGE_M = 0.03
MIN_SHIFT_M = 0.03
MIN_TURN_DEG = 10.0
WORKSPACE_X_M = (0.28, 0.58)
WORKSPACE_Y_M = 0.32
_MAX_TRIES = 500


def footprint_radius(obj: ObjectDef) -> float:
    """Radius [m] of a vertical cylinder about the object's z axis that contains its geoms' footprint."""
    radii = []
    for g in obj.geoms:
        half = g.size[0] if g.shape != "box" else float(np.hypot(g.size[0], g.size[1]))
        radii.append(float(np.linalg.norm(g.T_object_geom.translation[:2])) + half)
    return max(radii)


def _roots(task: TaskDefinition) -> list[ObjectDef]:
    return [o for o in task.objects if o.rests_on is None]


def _sample(task: TaskDefinition, rng: np.random.Generator) -> Layout:
    """One candidate: roots moved and turned, dependents carried, everything raised by a common dz."""
    base = task.default_layout()
    dz = rng.uniform(-HEIGHT_RANGE_M, HEIGHT_RANGE_M)
    poses: dict[str, SE3] = {task.fixture.name: SE3.from_translation((0.0, 0.0, dz)) @ task.T_robot_fixture}
    for obj in _roots(task):
        dx, dy = rng.uniform(-XY_RANGE_M, XY_RANGE_M, size=2)
        yaw = np.deg2rad(rng.uniform(-YAW_RANGE_DEG, YAW_RANGE_DEG))
        T = base[obj.name]
        turn = SE3.from_rpy_xyz((0.0, 0.0, yaw), (0.0, 0.0, 0.0))
        moved = SE3.from_rotation_translation(turn.rotation @ T.rotation, T.translation + (dx, dy, dz))
        poses[obj.name] = moved
    for obj in task.objects:
        if obj.rests_on is not None:
            support = obj.rests_on
            poses[obj.name] = poses[support] @ base[support].inverse() @ base[obj.name]
    return Layout(poses)


def far_enough(layout: Layout, previous: Layout, names: list[str]) -> bool:
    """Every named object moved >= 3 cm and turned >= 10 degrees from ``previous``."""
    for name in names:
        shift, turn = layout[name].distance_to(previous[name])
        if shift < MIN_SHIFT_M or turn < np.deg2rad(MIN_TURN_DEG):
            return False
    return True


def _separated(task: TaskDefinition, layout: Layout) -> bool:
    roots = _roots(task)
    for i, a in enumerate(roots):
        for b in roots[i + 1 :]:
            gap = np.linalg.norm(layout[a.name].translation[:2] - layout[b.name].translation[:2])
            if gap < footprint_radius(a) + footprint_radius(b) + 0.01:
                return False
    return True


def _in_workspace(task: TaskDefinition, layout: Layout) -> bool:
    xy = np.array([layout[o.name].translation[:2] for o in task.objects])
    return bool(
        np.all(
            (xy[:, 0] >= WORKSPACE_X_M[0])
            & (xy[:, 0] <= WORKSPACE_X_M[1])
            & (np.abs(xy[:, 1]) <= WORKSPACE_Y_M)
        )
    )


def markers_visible(task: TaskDefinition, layout: Layout) -> bool:
    """Every marker's corners are in the default head-camera image, its face turned toward the camera."""
    for obj in (*task.objects, task.fixture):
        T_robot_object = layout.poses.get(obj.name, task.T_robot_fixture)
        for m in obj.markers:
            T = T_robot_object @ m.T_object_marker
            if (
                not in_view(marker_corners(T, m.size_m)).all()
                or marker_view_angle(T) > MAX_MARKER_VIEW_ANGLE_RAD
            ):
                return False
    return True


def random_layout(task: TaskDefinition, rng: np.random.Generator, previous: Layout | None = None) -> Layout:
    """A random valid layout of the task (see the module docstring), deterministic for a seeded ``rng``.

    Args:
        task: the task definition.
        rng: the random source, e.g. ``np.random.default_rng(seed)``.
        previous: the previous trial's layout; None compares against the default layout.

    Raises:
        InvalidInputError: if no valid layout is found in 500 samples.
    """
    previous = previous or task.default_layout()
    names = [o.name for o in _roots(task)]
    for _ in range(_MAX_TRIES):
        layout = _sample(task, rng)
        if (
            far_enough(layout, previous, names)
            and _separated(task, layout)
            and _in_workspace(task, layout)
            and markers_visible(task, layout)
        ):
            return layout
    raise InvalidInputError(f"no valid random layout of {task.name} in {_MAX_TRIES} samples")


def layout_sequence(task: TaskDefinition, seed: int = 0) -> Iterator[Layout]:
    """The benchmark's trial layouts in order: each a :func:`random_layout` drawn against the one before.

    Trial ``i`` of ``benchmarks/bench_run.py`` (and of anything else that draws from this) is item ``i``.
    """
    rng, layout = np.random.default_rng(seed), None
    while True:
        layout = random_layout(task, rng, layout)
        yield layout

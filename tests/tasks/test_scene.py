"""Every task scene compiles, steps 2 s without MuJoCo warnings, and keeps its objects on the table."""

from __future__ import annotations

import numpy as np
import pytest

from praxis_cli.tasks import TASK_NAMES, build_scene, get_task

mujoco = pytest.importorskip("mujoco")


def _step(task_name: str, seconds: float = 2.0):
    task = get_task(task_name)
    model = build_scene(task, task.default_layout()).compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    start = {o.name: data.body(o.name).xpos.copy() for o in task.objects}
    for _ in range(int(seconds / model.opt.timestep)):
        mujoco.mj_step(model, data)
    return task, model, data, start


@pytest.mark.parametrize("name", TASK_NAMES)
def test_scene_steps_two_seconds_without_warnings_and_objects_stay_put(name: str) -> None:
    task, model, data, start = _step(name)
    assert [w.number for w in data.warning] == [0] * len(data.warning)
    assert np.isfinite(data.qpos).all()
    for obj in task.objects:
        moved = np.linalg.norm(data.body(obj.name).xpos - start[obj.name])
        assert moved < 0.005, f"{obj.name} moved {moved:.4f} m"


@pytest.mark.parametrize("name", TASK_NAMES)
def test_scene_names_bodies_and_part_joints_after_objects(name: str) -> None:
    task = get_task(name)
    model = build_scene(task, task.default_layout()).compile()
    for obj in task.objects:
        assert model.body(obj.name) is not None
        for joint in obj.joint_names():
            assert int(model.joint(joint).type[0]) in (
                mujoco.mjtJoint.mjJNT_SLIDE,
                mujoco.mjtJoint.mjJNT_HINGE,
            )


def test_bottle_liquid_stays_inside_the_bottle() -> None:
    task, model, data, _ = _step("pour_water")
    bottle = data.body("bottle").xpos
    liquid = task.object("bottle").liquid
    for i in range(liquid.count):
        p = data.body(f"bottle_liquid_{i:02d}").xpos
        assert np.linalg.norm(p[:2] - bottle[:2]) < liquid.inner_radius_m
        assert bottle[2] < p[2] < bottle[2] + 0.2


def test_pipette_button_spring_returns_it_after_a_press() -> None:
    task = get_task("manipulate_pipette")
    model = build_scene(task, task.default_layout()).compile()
    data = mujoco.MjData(model)
    joint = model.joint("pipette_button_joint")
    data.qpos[joint.qposadr[0]] = 0.008
    for _ in range(500):
        mujoco.mj_step(model, data)
    assert data.qpos[joint.qposadr[0]] < 0.001
    assert joint.range.tolist() == [0.0, 0.01]


def test_drawer_slides_open_within_its_range_and_is_damped() -> None:
    task = get_task("pull_drawer")
    model = build_scene(task, task.default_layout()).compile()
    data = mujoco.MjData(model)
    joint = model.joint("cabinet_drawer_joint")
    dof = joint.dofadr[0]
    data.qvel[dof] = 0.3
    for _ in range(1000):
        mujoco.mj_step(model, data)
    q = data.qpos[joint.qposadr[0]]
    assert 0.01 < q <= 0.15 + 1e-3
    assert abs(data.qvel[dof]) < 0.01
    assert model.dof_damping[dof] > 0.0

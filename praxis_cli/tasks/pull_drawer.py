"""Pull Drawer: the left hand opens a drawer by one of its two handles, the right puts a block in it.

Paper appendix: 4 steps: pull drawer (L), pick block (R), place block (R), push drawer (L).
The cabinet is fixed on the table; its drawer slides on ``cabinet_drawer_joint`` (positive = open, toward
the robot, 0..0.15 m, damped).
"""

from __future__ import annotations

import numpy as np

from praxis_cli.geometry import SE3, Side
from praxis_cli.tasks.base import JointDef, Layout, ObjectDef, PartDef, StepDef, TaskDefinition
from praxis_cli.tasks.choreography import CARRY_S, Choreography, lifted, reach_and_grasp, retreat
from praxis_cli.tasks.common import rest_pose
from praxis_cli.tasks.demo import DemoRide, DemoScript
from praxis_cli.tasks.fixtures import T_ROBOT_TABLE, on_table, table
from praxis_cli.tasks.grasps import bar_grasp, top_grasp
from praxis_cli.tasks.presets import HOOK, PINCH
from praxis_cli.tasks.shapes import box, cylinder, facing_up, marker, pose

CABINET = (0.24, 0.30, 0.16)
WALL = 0.01
OPEN_M = 0.12
HANDLE_Y_M = 0.075
HANDLE_Z_M = 0.065
# The left hand's hook of the handle is turned this much [deg] about the vertical through the handle's centre
# (fingers toward -y, across the bar): the head camera then sees the hand from its thumb side, not the back
# of a hand whose fingers point away and curl out of sight (MediaPipe found it in 3 of 23 such frames).
HANDLE_YAW_DEG = -65.0
_FRONT_X = -CABINET[0] / 2.0 - 0.001
_PAINT = (0.93, 0.93, 0.91, 1.0)
_FRONT = (0.32, 0.42, 0.55, 1.0)
_METAL = (0.7, 0.7, 0.72, 1.0)


def _cabinet_shell() -> tuple:
    """Floor, top, two sides and back of a cabinet open toward the robot (-x)."""
    hx, hy, hz, w = CABINET[0] / 2.0, CABINET[1] / 2.0, CABINET[2] / 2.0, WALL / 2.0
    return (
        box((hx, hy, w), (0.0, 0.0, w), _PAINT),
        box((hx, hy, w), (0.0, 0.0, CABINET[2] - w), _PAINT),
        box((hx, w, hz - WALL), (0.0, hy - w, hz), _PAINT),
        box((hx, w, hz - WALL), (0.0, -hy + w, hz), _PAINT),
        box((w, hy - WALL, hz - WALL), (hx - w, 0.0, hz), _PAINT),
    )


def _drawer() -> PartDef:
    """The drawer: front with two bar handles, floor, sides, back; frame at the front's inner face."""
    depth, half_y, side_h = 0.21, 0.133, 0.09
    geoms = [
        box((0.006, CABINET[1] / 2.0 - 0.004, 0.07), (-0.006, 0.0, 0.072), _FRONT),
        box((depth / 2.0, half_y, 0.003), (depth / 2.0, 0.0, 0.005), _PAINT),
        box((depth / 2.0, 0.003, side_h / 2.0), (depth / 2.0, half_y - 0.003, side_h / 2.0 + 0.002), _PAINT),
        box((depth / 2.0, 0.003, side_h / 2.0), (depth / 2.0, -half_y + 0.003, side_h / 2.0 + 0.002), _PAINT),
        box((0.003, half_y, side_h / 2.0), (depth - 0.003, 0.0, side_h / 2.0 + 0.002), _PAINT),
    ]
    for y in (HANDLE_Y_M, -HANDLE_Y_M):
        geoms.append(cylinder(0.006, 0.03, (-0.035, y, HANDLE_Z_M), _METAL, (np.pi / 2.0, 0.0, 0.0)))
        for dy in (0.025, -0.025):
            geoms.append(box((0.0115, 0.004, 0.004), (-0.0235, y + dy, HANDLE_Z_M), _METAL))
    joint = JointDef("slide", (-1.0, 0.0, 0.0), (0.0, 0.15), damping=5.0)
    return PartDef("drawer", pose((_FRONT_X, 0.0, WALL + 0.002)), joint, tuple(geoms), 0.35, 0.5)


def _cabinet() -> ObjectDef:
    """The drawer cabinet (fixed, 24 x 30 x 16 cm, white with a blue drawer front) with a marker on its top.

    The colours keep the hand apart from the cabinet: a beige top and brown front were close to skin.
    """
    m = marker(2, 0.05, facing_up((-0.02, 0.0, CABINET[2] + 0.001)))
    handle = pose((_FRONT_X - 0.035, HANDLE_Y_M, WALL + 0.002 + HANDLE_Z_M))
    turn = SE3.from_rpy_xyz((0.0, 0.0, np.deg2rad(HANDLE_YAW_DEG)), (0.0, 0.0, 0.0))
    grasps = {"left_handle": SE3.from_translation(handle.translation) @ turn @ bar_grasp((0.0, 0.0, 0.0))}
    return ObjectDef(
        "cabinet",
        "drawer cabinet with two handles",
        _cabinet_shell(),
        2.0,
        0.5,
        (m,),
        fixed=True,
        parts=(_drawer(),),
        grasps=grasps,
    )


def _block() -> ObjectDef:
    """A 4 cm wooden building block (30 g) with a marker on its top."""
    geoms = (box((0.02, 0.02, 0.02), (0.0, 0.0, 0.02), (0.9, 0.3, 0.2, 1.0)),)
    m = marker(3, 0.03, facing_up((0.0, 0.0, 0.041)))
    grasps = {"top": top_grasp(0.04, pitch_deg=15.0, yaw_deg=60.0, drop_m=0.02)}
    return ObjectDef("block", "building block", geoms, 0.03, 0.7, (m,), grasps=grasps)


def definition() -> TaskDefinition:
    """The Pull Drawer task."""
    steps = (
        StepDef("pull drawer", "L"),
        StepDef("pick block", "R"),
        StepDef("place block", "R"),
        StepDef("push drawer", "L"),
    )
    poses = {"cabinet": on_table(0.50, 0.08), "block": on_table(0.37, -0.20)}
    return TaskDefinition(
        "pull_drawer", "Pull Drawer", steps, (_cabinet(), _block()), table(), T_ROBOT_TABLE, poses
    )


def demo_script(task: TaskDefinition, layout: Layout, *, speed: float = 1.0) -> DemoScript:
    """Left hooks the left handle and pulls, right moves the block into the drawer, left pushes it shut."""
    cabinet, block = task.object("cabinet"), task.object("block")
    joint = "cabinet_drawer_joint"
    T_cab, T_block = layout["cabinet"], layout["block"]
    axis = T_cab.rotation.as_matrix() @ np.array([-1.0, 0.0, 0.0])
    opened = SE3.from_translation(OPEN_M * axis)
    T_handle = T_cab @ cabinet.grasp("left_handle")
    ch = Choreography(task.name, speed)
    for side in (Side.LEFT, Side.RIGHT):
        ch.start(side, rest_pose(side))
    ch.wait(Side.LEFT, 0.8)

    ch.begin("pull drawer")
    reach_and_grasp(ch, Side.LEFT, "cabinet", T_handle, HOOK, attach=False)
    t_pull = ch.now(Side.LEFT)
    ch.move(Side.LEFT, opened @ T_handle, 1.6)
    ch.drive(joint, OPEN_M, t_start=t_pull)
    ch.end("pull drawer")

    drawer_x = _FRONT_X - OPEN_M + 0.07
    T_in_drawer = T_cab @ SE3.from_translation((drawer_x, -0.06, WALL + 0.002 + 0.008))
    ch.begin("pick block")
    reach_and_grasp(ch, Side.RIGHT, "block", T_block @ block.grasp("top"), PINCH)
    ch.move(Side.RIGHT, lifted(T_block @ block.grasp("top"), 0.08), 0.9)
    ch.end("pick block")

    ch.begin("place block")
    ch.move(Side.RIGHT, lifted(T_in_drawer @ block.grasp("top"), 0.10), CARRY_S)
    ch.move(Side.RIGHT, T_in_drawer @ block.grasp("top"), 0.9)
    retreat(ch, Side.RIGHT, "block", rest_pose(Side.RIGHT))
    t_ride = max(e.t_s for e in ch.events if e.object == "block" and e.kind == "release")
    ch.rides.append(DemoRide(t_ride, "block", joint, tuple(axis)))
    ch.end("place block")

    ch.begin("push drawer")
    t_push = ch.now(Side.LEFT)
    ch.move(Side.LEFT, T_handle, 1.6)
    ch.drive(joint, 0.0, t_start=t_push)
    retreat(ch, Side.LEFT, "cabinet", rest_pose(Side.LEFT))
    ch.end("push drawer")
    return ch.build()

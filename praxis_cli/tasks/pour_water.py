"""Pour Water: the left hand holds a paper cup, the right pours from a bottle of liquid into it.

Paper appendix: 6 steps: pick cup (L), pick bottle (R), close to each other (L&R), pour water (R),
place bottle (R), place cup (L). The liquid is 30 small spheres inside the bottle.
"""

from __future__ import annotations

import numpy as np

from praxis_cli.geometry import SE3, SO3, Side
from praxis_cli.tasks.base import Layout, LiquidDef, ObjectDef, StepDef, TaskDefinition
from praxis_cli.tasks.choreography import CARRY_S, Choreography, lifted, reach_and_grasp, retreat
from praxis_cli.tasks.common import CUP_HEIGHT_M, paper_cup, rest_pose
from praxis_cli.tasks.demo import DemoScript
from praxis_cli.tasks.fixtures import T_ROBOT_TABLE, TABLE_TOP_Z, on_table, table
from praxis_cli.tasks.grasps import side_grasp
from praxis_cli.tasks.presets import POWER
from praxis_cli.tasks.shapes import cylinder, facing_robot, marker, ring_wall

BOTTLE_RADIUS_M = 0.033
BOTTLE_HEIGHT_M = 0.20
POUR_ANGLE_DEG = 105.0
_PLASTIC = (0.75, 0.9, 0.95, 0.55)


def _bottle() -> ObjectDef:
    """A 20 cm open-mouthed plastic bottle (30 g) holding 30 spheres of 8 mm radius (1.5 g each)."""
    geoms = (
        cylinder(BOTTLE_RADIUS_M, 0.0015, (0.0, 0.0, 0.0015), _PLASTIC),
        *ring_wall(BOTTLE_RADIUS_M, 0.002, 0.0, BOTTLE_HEIGHT_M, _PLASTIC),
    )
    m = marker(3, 0.03, facing_robot((-BOTTLE_RADIUS_M - 0.005, 0.0, 0.12), tilt_deg=10.0))
    liquid = LiquidDef(30, 0.008, 0.0015, BOTTLE_RADIUS_M - 0.001, 0.003)
    grasps = {"side_right": side_grasp(Side.RIGHT, BOTTLE_RADIUS_M, 0.085, roll_deg=45.0)}
    return ObjectDef("bottle", "bottle with liquid", geoms, 0.03, 0.7, (m,), liquid=liquid, grasps=grasps,
                     round_about_z=True)


def definition() -> TaskDefinition:
    """The Pour Water task."""
    steps = (
        StepDef("pick cup", "L"),
        StepDef("pick bottle", "R"),
        StepDef("close to each other", "both"),
        StepDef("pour water", "R"),
        StepDef("place bottle", "R"),
        StepDef("place cup", "L"),
    )
    poses = {"cup": on_table(0.40, 0.15), "bottle": on_table(0.43, -0.15)}
    return TaskDefinition(
        "pour_water", "Pour Water", steps, (paper_cup(2), _bottle()), table(), T_ROBOT_TABLE, poses
    )


def _pour_pose(T_robot_cup: SE3, tilt_deg: float) -> SE3:
    """Bottle pose with its mouth 4 cm above the cup's rim, tilted about robot x toward the cup (+y)."""
    R = SO3.from_rpy(-np.deg2rad(tilt_deg), 0.0, 0.0)
    mouth = T_robot_cup @ np.array([0.0, -0.015, CUP_HEIGHT_M + 0.04])
    return SE3.from_rotation_translation(R, mouth - R @ np.array([0.0, 0.0, BOTTLE_HEIGHT_M]))


def demo_script(task: TaskDefinition, layout: Layout, *, speed: float = 1.0) -> DemoScript:
    """Both hands lift their container, meet in the middle, the bottle is tilted over the cup and back."""
    cup, bottle = task.object("cup"), task.object("bottle")
    g_cup, g_bottle = cup.grasp("side_left"), bottle.grasp("side_right")
    ch = Choreography(task.name, speed)
    for side in (Side.LEFT, Side.RIGHT):
        ch.start(side, rest_pose(side))
    ch.wait(Side.LEFT, 0.8)
    T_cup, T_bottle = layout["cup"], layout["bottle"]

    ch.begin("pick cup")
    reach_and_grasp(ch, Side.LEFT, "cup", T_cup @ g_cup, POWER)
    ch.move(Side.LEFT, lifted(T_cup @ g_cup, 0.05), 0.8)
    ch.end("pick cup")

    ch.begin("pick bottle")
    reach_and_grasp(ch, Side.RIGHT, "bottle", T_bottle @ g_bottle, POWER)
    ch.move(Side.RIGHT, lifted(T_bottle @ g_bottle, 0.05), 0.8)
    ch.end("pick bottle")

    T_cup_meet = SE3.from_rotation_translation(T_cup.rotation, (0.37, 0.06, TABLE_TOP_Z + 0.10))
    T_bottle_meet = SE3.from_rotation_translation(T_bottle.rotation, (0.38, -0.10, TABLE_TOP_Z + 0.16))
    ch.begin("close to each other")
    ch.move(Side.LEFT, T_cup_meet @ g_cup, CARRY_S)
    ch.move(Side.RIGHT, T_bottle_meet @ g_bottle, CARRY_S)
    ch.end("close to each other")

    ch.begin("pour water")
    ch.move(Side.RIGHT, _pour_pose(T_cup_meet, 60.0) @ g_bottle, 1.2)
    ch.move(Side.RIGHT, _pour_pose(T_cup_meet, POUR_ANGLE_DEG) @ g_bottle, 1.0)
    ch.wait(Side.RIGHT, 1.5)
    ch.move(Side.RIGHT, T_bottle_meet @ g_bottle, 1.5)
    ch.end("pour water")

    ch.begin("place bottle")
    ch.move(Side.RIGHT, lifted(T_bottle @ g_bottle, 0.03), CARRY_S)
    ch.move(Side.RIGHT, T_bottle @ g_bottle, 0.8)
    retreat(ch, Side.RIGHT, "bottle", rest_pose(Side.RIGHT))
    ch.end("place bottle")

    ch.begin("place cup")
    ch.move(Side.LEFT, lifted(T_cup @ g_cup, 0.03), CARRY_S)
    ch.move(Side.LEFT, T_cup @ g_cup, 0.8)
    retreat(ch, Side.LEFT, "cup", rest_pose(Side.LEFT))
    ch.end("place cup")
    return ch.build()

"""Hand Over: the right hand picks a paper cup, hands it to the left, which places it on a plastic tray.

Paper appendix: 5 steps: pick cup (R), close to left hand (R), hand over (L&R), move to tray (L),
place cup (L).

The cup is a tall (14 cm) paper cup: each hand wraps it from its own side, the right low and the left high.
Two Revo2 hands, each a flat 8.6 x 7.8 cm palm with fingers stacked across it, do not fit on an 8 cm cup at
once: over 33 simulated layouts the 8 cm cup was handed over 17 times and carried to the tray none (the
left's pinch from above closed over the right's fingers, which stayed on the cup). On the 14 cm cup the two
wraps lie one above the other (docs/RUNTIME.md, "Hand Over").
"""

from __future__ import annotations

import numpy as np

from praxis_cli.geometry import SE3, Side
from praxis_cli.tasks.base import Layout, ObjectDef, StepDef, TaskDefinition
from praxis_cli.tasks.choreography import (
    CARRY_S,
    Choreography,
    back_off,
    hand_off,
    lifted,
    reach_and_grasp,
    retreat,
)
from praxis_cli.tasks.common import CUP_RADIUS_M, cup_geoms, cup_marker, rest_pose
from praxis_cli.tasks.demo import DemoScript
from praxis_cli.tasks.fixtures import T_ROBOT_TABLE, TABLE_TOP_Z, on_table, table
from praxis_cli.tasks.grasps import side_grasp
from praxis_cli.tasks.presets import POWER, PREGRASP
from praxis_cli.tasks.shapes import facing_up, marker, open_box

TRAY_SIZE = (0.26, 0.20, 0.03)
TALL_CUP_HEIGHT_M = 0.14
RIGHT_GRASP_HEIGHT_M = 0.045
"""The right hand's wrap, palm upright: its fingers cover the cup from its floor to about 8.5 cm."""
LEFT_GRASP_HEIGHT_M = 0.10
"""The left hand's wrap, rolled 60 deg over the rim (the robot runs it upright: ``grasp_mapping.unrolled``) ..."""
LEFT_TURN_DEG = -40.0
"""... turned about the cup's axis, fingers toward the right hand: seen from behind with its fingers pointing away,
the left hand's back was labelled a right hand in 9 of 41 frames (320x240, 5 fps; 4 of 36 turned so)."""
TRAY_TURN_DEG = 20.0
"""The left hand turns back this far [deg] about the cup on the way to the tray (turned fully, the placement lay
3-6 cm out of the G1 left arm's reach)."""
PICK_APPROACH_M = (0.14, 0.06)
"""The right's pre-grasp, back along the palm normal and up [m]: 10 cm back, the Revo2 thumb turning into
opposition (9.6 cm out of the palm) reached the upright palm's tall cup and knocked it over."""


def _tray() -> ObjectDef:
    """A plastic tray 26 x 20 x 3 cm (150 g) with a marker in its front-right corner."""
    geoms = open_box(TRAY_SIZE, 0.004, (0.25, 0.45, 0.75, 1.0))
    m = marker(3, 0.03, facing_up((-0.085, -0.065, 0.0045)))
    return ObjectDef("tray", "plastic tray", geoms, 0.15, 0.6, (m,))


def turned(T_object_wrist: SE3, deg: float) -> SE3:
    """A grasp turned ``deg`` [deg] about the object's vertical axis (positive: fingers toward +y)."""
    return SE3.from_rpy_xyz((0.0, 0.0, np.deg2rad(deg)), (0.0, 0.0, 0.0)) @ T_object_wrist


def _tall_cup(marker_id: int) -> ObjectDef:
    """A 14 cm paper cup (12 g), ~7 cm across, wrapped low by the right hand and high by the left."""
    grasps = {
        "side_right": side_grasp(Side.RIGHT, CUP_RADIUS_M, RIGHT_GRASP_HEIGHT_M, roll_deg=0.0),
        "side_left": turned(side_grasp(Side.LEFT, CUP_RADIUS_M, LEFT_GRASP_HEIGHT_M, roll_deg=60.0), LEFT_TURN_DEG),
    }
    return ObjectDef("cup", "tall paper cup", cup_geoms(TALL_CUP_HEIGHT_M), 0.012, 0.7, (cup_marker(marker_id),),
                     grasps=grasps, round_about_z=True)


def definition() -> TaskDefinition:
    """The Hand Over task."""
    steps = (
        StepDef("pick cup", "R"),
        StepDef("close to left hand", "R"),
        StepDef("hand over", "both"),
        StepDef("move to tray", "L"),
        StepDef("place cup", "L"),
    )
    poses = {"cup": on_table(0.40, -0.16), "tray": on_table(0.43, 0.17)}
    return TaskDefinition(
        "hand_over", "Hand Over", steps, (_tall_cup(2), _tray()), table(), T_ROBOT_TABLE, poses
    )


def demo_script(task: TaskDefinition, layout: Layout, *, speed: float = 1.0) -> DemoScript:
    """Right picks the cup low from its side and lifts it; left takes it high from its side, puts it on the tray.

    Both hands let go by opening and sliding back along their fingers (``retreat(along_fingers=True)``): the
    Revo2 thumb of a side wrap reaches around behind the cup, and a hand backing off along its palm normal
    pulled the cup with it (out of the left hand that had just taken it; off the tray).
    """
    cup = task.object("cup")
    g_right, g_left = cup.grasp("side_right"), cup.grasp("side_left")
    ch = Choreography(task.name, speed)
    for side in (Side.LEFT, Side.RIGHT):
        ch.start(side, rest_pose(side))
    ch.wait(Side.RIGHT, 0.8)
    T_cup = layout["cup"]
    T_meet = SE3.from_rotation_translation(T_cup.rotation, (0.36, -0.02, TABLE_TOP_Z + 0.14))

    ch.begin("pick cup")
    reach_and_grasp(ch, Side.RIGHT, "cup", T_cup @ g_right, POWER, approach_m=PICK_APPROACH_M)
    ch.move(Side.RIGHT, lifted(T_cup @ g_right, 0.06), 0.8)
    ch.end("pick cup")

    ch.begin("close to left hand")
    ch.move(Side.RIGHT, T_meet @ g_right, CARRY_S)
    ch.move(Side.LEFT, back_off(T_meet @ g_left, lift_m=0.0), CARRY_S, PREGRASP)
    ch.end("close to left hand")

    ch.begin("hand over")
    ch.move(Side.LEFT, T_meet @ g_left, 0.8)
    ch.sync()
    ch.wait(Side.LEFT, 0.2)
    ch.grasp(Side.LEFT, "cup", POWER)
    hand_off(ch, Side.RIGHT, "cup")
    retreat(ch, Side.RIGHT, None, rest_pose(Side.RIGHT), along_fingers=True)
    ch.end("hand over")

    T_on_tray = layout["tray"] @ SE3.from_translation((0.02, 0.0, 0.004))
    g_tray = turned(g_left, TRAY_TURN_DEG)
    ch.begin("move to tray")
    ch.move(Side.LEFT, lifted(T_on_tray @ g_tray, 0.05), CARRY_S)
    ch.end("move to tray")

    ch.begin("place cup")
    ch.move(Side.LEFT, T_on_tray @ g_tray, 0.9)
    retreat(ch, Side.LEFT, "cup", rest_pose(Side.LEFT), along_fingers=True)
    ch.end("place cup")
    return ch.build()

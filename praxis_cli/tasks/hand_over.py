"""Hand Over: the right hand picks a paper cup, hands it to the left, which places it on a plastic tray.

Paper appendix: 5 steps: pick cup (R), close to left hand (R), hand over (L&R), move to tray (L),
place cup (L).
"""

from __future__ import annotations

from praxis_cli.geometry import SE3, Side
from praxis_cli.tasks.base import Layout, ObjectDef, StepDef, TaskDefinition
from praxis_cli.tasks.choreography import (
    CARRY_S,
    Choreography,
    hand_off,
    lifted,
    reach_and_grasp,
    retreat,
)
from praxis_cli.tasks.common import paper_cup, rest_pose
from praxis_cli.tasks.demo import DemoScript
from praxis_cli.tasks.fixtures import T_ROBOT_TABLE, TABLE_TOP_Z, on_table, table
from praxis_cli.tasks.presets import PINCH, POWER
from praxis_cli.tasks.shapes import facing_up, marker, open_box
from praxis_cli.tasks.thumb_side import relaxed_retreat, yawed

TRAY_SIZE = (0.26, 0.20, 0.03)
# The left hand's rim grasp turned so its fingers point to the right (-y): the head camera sees its thumb
# side (seen from the back with the fingers away from it, it was labelled a right palm in 32 of 51 frames).
LEFT_TOP_YAW_DEG = -70.0
# The left hand's approach pose above the meeting point: turned, its fingertips pass over the right hand's
# fingers by 0.6 cm at 7 cm up and 1.1 cm at 10 cm; 8 cm, since at 10 cm the turned wrist lay 6 mm out of the
# G1 arm's reach.
APPROACH_LIFT_M = 0.08
TRAY_YAW_DEG = -35.0
"""The left hand's turn over the tray [deg] (see ``demo_script``)."""


def _tray() -> ObjectDef:
    """A plastic tray 26 x 20 x 3 cm (150 g) with a marker in its front-right corner."""
    geoms = open_box(TRAY_SIZE, 0.004, (0.25, 0.45, 0.75, 1.0))
    m = marker(3, 0.03, facing_up((-0.085, -0.065, 0.0045)))
    return ObjectDef("tray", "plastic tray", geoms, 0.15, 0.6, (m,))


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
        "hand_over", "Hand Over", steps, (paper_cup(2), _tray()), table(), T_ROBOT_TABLE, poses
    )


def demo_script(task: TaskDefinition, layout: Layout, *, speed: float = 1.0) -> DemoScript:
    """Right picks the cup from the side and lifts it; left takes it from above and puts it on the tray.

    The left grips the rim turned toward the right hand and lets go with loosely curled fingers: seen from
    above by its back, a flat left hand pointing away from the camera reads as a right palm.
    """
    cup = task.object("cup")
    g_top = yawed(cup.grasp("top"), LEFT_TOP_YAW_DEG)
    ch = Choreography(task.name, speed)
    for side in (Side.LEFT, Side.RIGHT):
        ch.start(side, rest_pose(side))
    ch.wait(Side.RIGHT, 0.8)
    T_cup = layout["cup"]
    T_meet = SE3.from_translation((0.36, -0.02, TABLE_TOP_Z + 0.14)) @ SE3.from_rotation_translation(
        T_cup.rotation, (0.0, 0.0, 0.0)
    )

    ch.begin("pick cup")
    reach_and_grasp(ch, Side.RIGHT, "cup", T_cup @ cup.grasp("side_right"), POWER)
    ch.move(Side.RIGHT, lifted(T_cup @ cup.grasp("side_right"), 0.06), 0.8)
    ch.end("pick cup")

    ch.begin("close to left hand")
    ch.move(Side.RIGHT, T_meet @ cup.grasp("side_right"), CARRY_S)
    ch.move(
        Side.LEFT, lifted(T_meet @ g_top, APPROACH_LIFT_M), CARRY_S, (30.0, 10.0, 10.0, *[15.0, 17.3] * 4)
    )
    ch.end("close to left hand")

    ch.begin("hand over")
    ch.move(Side.LEFT, T_meet @ g_top, 0.8)
    ch.sync()
    ch.grasp(Side.LEFT, "cup", PINCH)
    hand_off(ch, Side.RIGHT, "cup")
    retreat(ch, Side.RIGHT, None, rest_pose(Side.RIGHT))
    ch.end("hand over")

    T_on_tray = layout["tray"] @ SE3.from_translation((0.02, 0.0, 0.004))
    ch.begin("move to tray")
    # Over the tray the hand turns half back (the cup turns with it about its axis): turned fully, the placement
    # lay 9-13 cm out of the G1 left arm's reach; turned back fully, its back faced the camera again.
    g_tray = yawed(cup.grasp("top"), TRAY_YAW_DEG)
    ch.move(Side.LEFT, lifted(T_on_tray @ g_tray, 0.05), CARRY_S)
    ch.end("move to tray")

    ch.begin("place cup")
    ch.move(Side.LEFT, T_on_tray @ g_tray, 0.9)
    relaxed_retreat(ch, Side.LEFT, "cup", rest_pose(Side.LEFT))
    ch.end("place cup")
    return ch.build()

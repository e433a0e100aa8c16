"""Open Lid: the right hand lifts a box's lid by its ribbon, the left puts a toy in, the lid goes back.

Paper appendix: 5 steps: lift lid (R), pick toy (L), move lid away (R), place toy in box (L), place lid (R).
The lid is a free body resting on the box, with a skirt that keeps it seated.
"""

from __future__ import annotations

from praxis_cli.geometry import SE3, Side
from praxis_cli.tasks.base import GeomDef, Layout, ObjectDef, StepDef, TaskDefinition
from praxis_cli.tasks.choreography import CARRY_S, Choreography, lifted, reach_and_grasp, retreat
from praxis_cli.tasks.common import rest_pose
from praxis_cli.tasks.demo import DemoScript
from praxis_cli.tasks.fixtures import T_ROBOT_TABLE, TABLE_TOP_Z, on_table, table
from praxis_cli.tasks.grasps import top_grasp
from praxis_cli.tasks.presets import PINCH
from praxis_cli.tasks.shapes import box, facing_robot, facing_up, marker, open_box

BOX = (0.16, 0.12, 0.10)
LID_THICKNESS_M = 0.008
SKIRT_M = 0.015
_CARD = (0.85, 0.25, 0.3, 1.0)
_RIBBON = (0.95, 0.85, 0.2, 1.0)
# The left hand's toy grasp: fingers turned toward the right (-y) so the head camera sees its thumb side
# (at -30 deg the back of the hand above the box was read as a right palm).
TOY_YAW_DEG = -50.0
# The right hand's ribbon pinch: fingers turned toward the table's middle (+y), its thumb side to the camera
# (at 35 deg only 27 right-hand frames were fully visible at 320x240, 67 at 55 deg).
RIBBON_YAW_DEG = 55.0


def _box() -> ObjectDef:
    """A cardboard gift box 16 x 12 x 10 cm (150 g), open top, marker on the front."""
    m = marker(2, 0.035, facing_robot((-BOX[0] / 2.0 - 0.001, 0.0, 0.05)))
    return ObjectDef("box", "gift box", open_box(BOX, 0.006, _CARD), 0.15, 0.6, (m,))


def _lid_geoms() -> tuple[GeomDef, ...]:
    """Top plate, a skirt 2 mm outside the box walls, a ribbon loop; frame at the plate's underside."""
    hx, hy, t, gap = BOX[0] / 2.0 + 0.005, BOX[1] / 2.0 + 0.005, LID_THICKNESS_M / 2.0, 0.003
    return (
        box((hx, hy, t), (0.0, 0.0, t), _CARD),
        box((gap / 2.0, hy, SKIRT_M / 2.0), (hx - gap / 2.0, 0.0, -SKIRT_M / 2.0), _CARD),
        box((gap / 2.0, hy, SKIRT_M / 2.0), (-hx + gap / 2.0, 0.0, -SKIRT_M / 2.0), _CARD),
        box((hx - gap, gap / 2.0, SKIRT_M / 2.0), (0.0, hy - gap / 2.0, -SKIRT_M / 2.0), _CARD),
        box((hx - gap, gap / 2.0, SKIRT_M / 2.0), (0.0, -hy + gap / 2.0, -SKIRT_M / 2.0), _CARD),
        box((0.008, 0.03, 0.008), (0.0, 0.0, LID_THICKNESS_M + 0.008), _RIBBON),
    )


def _lid() -> ObjectDef:
    """The lid (50 g), resting on the box, pinched by its ribbon."""
    m = marker(3, 0.03, facing_up((-0.05, 0.0, LID_THICKNESS_M + 0.001)))
    grasps = {"ribbon": top_grasp(LID_THICKNESS_M + 0.016, pitch_deg=15.0, yaw_deg=RIBBON_YAW_DEG, drop_m=0.008)}
    return ObjectDef(
        "lid", "box lid with ribbon", _lid_geoms(), 0.05, 0.6, (m,), grasps=grasps, rests_on="box"
    )


def _toy() -> ObjectDef:
    """A small toy (40 g): a flat-bottomed body and a head sphere, a tag with a marker on its front."""
    geoms = (
        GeomDef("cylinder", (0.026, 0.025), SE3.from_translation((0.0, 0.0, 0.025)), (0.35, 0.7, 0.35, 1.0)),
        GeomDef("sphere", (0.021,), SE3.from_translation((0.0, 0.0, 0.071)), (0.35, 0.7, 0.35, 1.0)),
    )
    # The tag stands 8 mm proud of the body: tilted 20 deg, a flush tag would sink its top edge into it.
    m = marker(4, 0.022, facing_robot((-0.034, 0.0, 0.026), tilt_deg=20.0))
    grasps = {"top": top_grasp(0.092, pitch_deg=15.0, yaw_deg=TOY_YAW_DEG, drop_m=0.03)}
    return ObjectDef("toy", "toy", geoms, 0.04, 0.8, (m,), grasps=grasps)


def definition() -> TaskDefinition:
    """The Open Lid task."""
    steps = (
        StepDef("lift lid", "R"),
        StepDef("pick toy", "L"),
        StepDef("move lid away", "R"),
        StepDef("place toy in box", "L"),
        StepDef("place lid", "R"),
    )
    poses = {
        "box": on_table(0.45, -0.02),
        "lid": on_table(0.45, -0.02) @ SE3.from_translation((0.0, 0.0, BOX[2])),
        "toy": on_table(0.38, 0.20),
    }
    return TaskDefinition(
        "open_lid", "Open Lid", steps, (_box(), _lid(), _toy()), table(), T_ROBOT_TABLE, poses
    )


def demo_script(task: TaskDefinition, layout: Layout, *, speed: float = 1.0) -> DemoScript:
    """Right lifts the lid and holds it aside, left drops the toy in the box, right puts the lid back."""
    lid, toy = task.object("lid"), task.object("toy")
    T_lid, T_toy, T_box = layout["lid"], layout["toy"], layout["box"]
    g_lid, g_toy = lid.grasp("ribbon"), toy.grasp("top")
    T_lid_aside = SE3.from_rotation_translation(T_lid.rotation, (0.36, -0.25, TABLE_TOP_Z + 0.20))
    T_toy_in = T_box @ SE3.from_translation((0.0, 0.0, 0.006))
    ch = Choreography(task.name, speed)
    for side in (Side.LEFT, Side.RIGHT):
        ch.start(side, rest_pose(side))
    ch.wait(Side.RIGHT, 0.8)

    ch.begin("lift lid")
    reach_and_grasp(ch, Side.RIGHT, "lid", T_lid @ g_lid, PINCH)
    ch.move(Side.RIGHT, lifted(T_lid @ g_lid, 0.10), 1.2)
    ch.end("lift lid")

    ch.begin("pick toy")
    reach_and_grasp(ch, Side.LEFT, "toy", T_toy @ g_toy, PINCH)
    ch.move(Side.LEFT, lifted(T_toy @ g_toy, 0.08), 0.9)
    ch.end("pick toy")

    ch.begin("move lid away")
    ch.move(Side.RIGHT, T_lid_aside @ g_lid, CARRY_S)
    ch.end("move lid away")

    ch.begin("place toy in box")
    ch.move(Side.LEFT, lifted(T_toy_in @ g_toy, 0.10), CARRY_S)
    ch.move(Side.LEFT, T_toy_in @ g_toy, 0.9)
    retreat(ch, Side.LEFT, "toy", rest_pose(Side.LEFT))
    ch.end("place toy in box")

    ch.begin("place lid")
    ch.move(Side.RIGHT, lifted(T_lid @ g_lid, 0.06), CARRY_S)
    ch.move(Side.RIGHT, T_lid @ g_lid, 0.9)
    retreat(ch, Side.RIGHT, "lid", rest_pose(Side.RIGHT))
    ch.end("place lid")
    return ch.build()
